/*
 * The hot loops of the step (dot products, Hebbian updates), chosen at
 * run time for the processor, bit-identical whichever runs.
 */
#include "kernels.h"


/* Runtime dispatch: GCC/clang build one copy per listed target and pick at
 * load time (ifunc), so the default build carries no host-specific flags yet
 * uses AVX2 where the robot computer has it. Off for non-x86 targets and
 * when SODNF_NO_CLONES is defined. */
#if defined(__x86_64__) && defined(__has_attribute) && !defined(SODNF_NO_CLONES)
#if __has_attribute(target_clones)
#define CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#define CLONES_ON 1
#endif
#endif
#ifndef CLONES_ON
#define CLONES_ON 0
#endif
#ifndef CLONES
#define CLONES
#endif

/* may_alias and aligned(4): the vectors are views of float arrays at any
 * address (unaligned loads cost nothing extra on aligned data). Passed by pointer only,
 * so no function signature depends on the AVX calling convention. */
typedef float v8f __attribute__((vector_size(32), may_alias, aligned(4)));

#define ld(p) (*(const v8f *)(p))

static inline double reduce(const v8f *a, const v8f *b)
{
    v8f s = *a + *b;
    double t0 = (double)s[0] + s[4], t1 = (double)s[1] + s[5];
    double t2 = (double)s[2] + s[6], t3 = (double)s[3] + s[7];
    return (t0 + t2) + (t1 + t3);
}

CLONES void sodnf_kern_dots(const float *a, size_t stride, int ncols, const float *z, double *out)
{
    int j = 0;
    /* Four columns per pass share each load of z: the loop then issues about
     * 1.25 loads per 8 weights instead of 2, close to the streaming floor. */
    for (; j + 4 <= ncols; j += 4) {
        const float *a0 = a + (size_t)j * stride, *a1 = a0 + stride;
        const float *a2 = a1 + stride, *a3 = a2 + stride;
        v8f p0 = {0}, q0 = {0}, p1 = {0}, q1 = {0}, p2 = {0}, q2 = {0}, p3 = {0}, q3 = {0};
        for (size_t i = 0; i < stride; i += KERN_LANES) {
            v8f zl = ld(z + i), zh = ld(z + i + 8);
            p0 += ld(a0 + i) * zl;
            q0 += ld(a0 + i + 8) * zh;
            p1 += ld(a1 + i) * zl;
            q1 += ld(a1 + i + 8) * zh;
            p2 += ld(a2 + i) * zl;
            q2 += ld(a2 + i + 8) * zh;
            p3 += ld(a3 + i) * zl;
            q3 += ld(a3 + i + 8) * zh;
        }
        out[j] = reduce(&p0, &q0);
        out[j + 1] = reduce(&p1, &q1);
        out[j + 2] = reduce(&p2, &q2);
        out[j + 3] = reduce(&p3, &q3);
    }
    for (; j < ncols; j++) {
        const float *a0 = a + (size_t)j * stride;
        v8f p0 = {0}, q0 = {0};
        for (size_t i = 0; i < stride; i += KERN_LANES) {
            p0 += ld(a0 + i) * ld(z + i);
            q0 += ld(a0 + i + 8) * ld(z + i + 8);
        }
        out[j] = reduce(&p0, &q0);
    }
}

CLONES double sodnf_kern_sum(const float *x, size_t n)
{
    /* eight independent chains: enough to hide the add latency, so this
     * measures the memory system, not the adder */
    v8f p = {0}, q = {0}, r = {0}, s = {0}, t = {0}, u = {0}, v = {0}, w = {0};
    size_t i = 0;
    for (; i + 64 <= n; i += 64) {
        p += ld(x + i);
        q += ld(x + i + 8);
        r += ld(x + i + 16);
        s += ld(x + i + 24);
        t += ld(x + i + 32);
        u += ld(x + i + 40);
        v += ld(x + i + 48);
        w += ld(x + i + 56);
    }
    for (; i < n; i += KERN_LANES) {
        p += ld(x + i);
        q += ld(x + i + 8);
    }
    p += t;
    q += u;
    r += v;
    s += w;
    return reduce(&p, &q) + reduce(&r, &s);
}

CLONES double sodnf_kern_sumsq(const float *x, size_t n)
{
    v8f p = {0}, q = {0};
    for (size_t i = 0; i < n; i += KERN_LANES) {
        v8f a = ld(x + i), b = ld(x + i + 8);
        p += a * a;
        q += b * b;
    }
    return reduce(&p, &q);
}

CLONES void sodnf_kern_gather(float *c, float alpha, const float *a, const float *q, size_t n,
                        double *dq, double *aa)
{
    v8f p = {0}, pp = {0}, r = {0}, rr = {0};
    v8f al = {alpha, alpha, alpha, alpha, alpha, alpha, alpha, alpha};
    for (size_t i = 0; i < n; i += KERN_LANES) {
        v8f x = ld(a + i), y = ld(a + i + 8);
        *(v8f *)(c + i) = ld(c + i) + al * x;
        *(v8f *)(c + i + 8) = ld(c + i + 8) + al * y;
        p += x * ld(q + i);
        pp += y * ld(q + i + 8);
        r += x * x;
        rr += y * y;
    }
    *dq = reduce(&p, &pp);
    *aa = reduce(&r, &rr);
}

CLONES void sodnf_kern_gather4(float *c, const float *alpha, const float *a, size_t stride,
                         const float *q, size_t n, double *dq, double *aa)
{
    const float *a0 = a, *a1 = a + stride, *a2 = a1 + stride, *a3 = a2 + stride;
    v8f al0 = {0}, al1 = {0}, al2 = {0}, al3 = {0};
    for (int k = 0; k < 8; k++) {
        al0[k] = alpha[0];
        al1[k] = alpha[1];
        al2[k] = alpha[2];
        al3[k] = alpha[3];
    }
    v8f d0 = {0}, d1 = {0}, d2 = {0}, d3 = {0}, s0 = {0}, s1 = {0}, s2 = {0}, s3 = {0};
    v8f e0 = {0}, e1 = {0}, e2 = {0}, e3 = {0}, t0 = {0}, t1 = {0}, t2 = {0}, t3 = {0};
    for (size_t i = 0; i < n; i += KERN_LANES) {
        v8f ql = ld(q + i), qh = ld(q + i + 8);
        v8f x0 = ld(a0 + i), x1 = ld(a1 + i), x2 = ld(a2 + i), x3 = ld(a3 + i);
        v8f y0 = ld(a0 + i + 8), y1 = ld(a1 + i + 8), y2 = ld(a2 + i + 8), y3 = ld(a3 + i + 8);
        *(v8f *)(c + i) = ld(c + i) + ((al0 * x0 + al1 * x1) + (al2 * x2 + al3 * x3));
        *(v8f *)(c + i + 8) = ld(c + i + 8) + ((al0 * y0 + al1 * y1) + (al2 * y2 + al3 * y3));
        d0 += x0 * ql;
        e0 += y0 * qh;
        d1 += x1 * ql;
        e1 += y1 * qh;
        d2 += x2 * ql;
        e2 += y2 * qh;
        d3 += x3 * ql;
        e3 += y3 * qh;
        s0 += x0 * x0;
        t0 += y0 * y0;
        s1 += x1 * x1;
        t1 += y1 * y1;
        s2 += x2 * x2;
        t2 += y2 * y2;
        s3 += x3 * x3;
        t3 += y3 * y3;
    }
    dq[0] = reduce(&d0, &e0);
    dq[1] = reduce(&d1, &e1);
    dq[2] = reduce(&d2, &e2);
    dq[3] = reduce(&d3, &e3);
    aa[0] = reduce(&s0, &t0);
    aa[1] = reduce(&s1, &t1);
    aa[2] = reduce(&s2, &t2);
    aa[3] = reduce(&s3, &t3);
}

CLONES void sodnf_kern_dot_update(float *a, const float *z, float g, const float *q, float inv, size_t n,
                            double *out)
{
    v8f p0 = {0}, q0 = {0}, gv = {0}, iv = {0};
    for (int k = 0; k < 8; k++) {
        gv[k] = g;
        iv[k] = inv;
    }
    for (size_t i = 0; i < n; i += KERN_LANES) {
        v8f x = ld(a + i), y = ld(a + i + 8);
        p0 += x * ld(z + i);
        q0 += y * ld(z + i + 8);
        *(v8f *)(a + i) = (x + gv * ld(q + i)) * iv;
        *(v8f *)(a + i + 8) = (y + gv * ld(q + i + 8)) * iv;
    }
    *out = reduce(&p0, &q0);
}

CLONES void sodnf_kern_scale(float *x, float alpha, size_t n)
{
    for (size_t i = 0; i < n; i++)
        x[i] *= alpha;
}

typedef double v4d __attribute__((vector_size(32), may_alias, aligned(8)));

#define ldd(p) (*(const v4d *)(p))

/* macros, not functions: no signature may depend on the AVX convention */
#define widen(p) ((v4d){(p)[0], (p)[1], (p)[2], (p)[3]})

static inline double reduce_d(const v4d *a, const v4d *b)
{
    v4d s = *a + *b;
    return (s[0] + s[2]) + (s[1] + s[3]);
}

CLONES void sodnf_kern_dots_exact(const float *a, size_t stride, int ncols, const float *z, double *out)
{
    /* products and sums in double: the Gram matrix's exact refresh, whose
     * error must stay far below the drift it measures */
    for (int j = 0; j < ncols; j++) {
        const float *x = a + (size_t)j * stride;
        v4d p = {0}, q = {0}, r = {0}, t = {0};
        for (size_t i = 0; i < stride; i += KERN_LANES) {
            p += widen(x + i) * widen(z + i);
            q += widen(x + i + 4) * widen(z + i + 4);
            r += widen(x + i + 8) * widen(z + i + 8);
            t += widen(x + i + 12) * widen(z + i + 12);
        }
        out[j] = reduce_d(&p, &q) + reduce_d(&r, &t);
    }
}

CLONES void sodnf_kern_dots_exact4(const float *a, size_t stride, int ncols, const float *z,
                                   double *out)
{
    /* four z (z, z + stride, ...) per pass over a: a is read once for four
     * rows of the Gram matrix; out is 4 x ncols */
    const float *z0 = z, *z1 = z + stride, *z2 = z1 + stride, *z3 = z2 + stride;
    for (int j = 0; j < ncols; j++) {
        const float *x = a + (size_t)j * stride;
        v4d p0 = {0}, p1 = {0}, p2 = {0}, p3 = {0}, q0 = {0}, q1 = {0}, q2 = {0}, q3 = {0};
        for (size_t i = 0; i < stride; i += 8) {
            v4d xl = widen(x + i), xh = widen(x + i + 4);
            p0 += xl * widen(z0 + i);
            q0 += xh * widen(z0 + i + 4);
            p1 += xl * widen(z1 + i);
            q1 += xh * widen(z1 + i + 4);
            p2 += xl * widen(z2 + i);
            q2 += xh * widen(z2 + i + 4);
            p3 += xl * widen(z3 + i);
            q3 += xh * widen(z3 + i + 4);
        }
        out[j] = reduce_d(&p0, &q0);
        out[ncols + j] = reduce_d(&p1, &q1);
        out[2 * ncols + j] = reduce_d(&p2, &q2);
        out[3 * ncols + j] = reduce_d(&p3, &q3);
    }
}

/* y[i] (+)= sum of m <= 8 rows' c[r] x[r][i], summed in float; the
 * full group is its own loop so the compiler unrolls it without branches */
static inline void rows_group(double *y, const float *const *x, const float *c, int m, size_t n,
                              int first)
{
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        v8f t0, t1 = {0};
        if (m == 8) {
            t0 = c[0] * ld(x[0] + i) + c[1] * ld(x[1] + i) + c[2] * ld(x[2] + i) + c[3] * ld(x[3] + i);
            t1 = c[4] * ld(x[4] + i) + c[5] * ld(x[5] + i) + c[6] * ld(x[6] + i) + c[7] * ld(x[7] + i);
        } else {
            t0 = c[0] * ld(x[0] + i);
            for (int r = 1; r < m; r++)
                t0 += c[r] * ld(x[r] + i);
        }
        t0 += t1;
        v4d lo = {t0[0], t0[1], t0[2], t0[3]}, hi = {t0[4], t0[5], t0[6], t0[7]};
        if (!first) {
            lo += ldd(y + i);
            hi += ldd(y + i + 4);
        }
        *(v4d *)(y + i) = lo;
        *(v4d *)(y + i + 4) = hi;
    }
    for (; i < n; i++) {
        float t = 0;
        for (int r = 0; r < m; r++)
            t += c[r] * x[r][i];
        y[i] = first ? (double)t : y[i] + t;
    }
}

CLONES void sodnf_kern_gram_rows(double *y, const float *G, size_t n, const int *rows,
                                 const double *w, int nrows)
{
    /* Eight rows are summed in single precision, the group's sum is added
     * to y in double: widening each product to double cost one conversion
     * per entry and bound the step; now it is one per eight. The float
     * part carries the relative error of the direct step's own drive
     * (float dots). Rows are read in order, each contiguous. */
    if (nrows == 0) {
        for (size_t i = 0; i < n; i++)
            y[i] = 0;
        return;
    }
    for (int k0 = 0; k0 < nrows; k0 += 8) {
        int m = nrows - k0 < 8 ? nrows - k0 : 8;
        const float *x[8];
        float c[8];
        for (int r = 0; r < m; r++) {
            x[r] = G + (size_t)rows[k0 + r] * n;
            c[r] = (float)w[k0 + r];
        }
        /* the slots a short last group leaves are defined too (a row that
         * exists, weight 0): no path can read an indeterminate value */
        for (int r = m; r < 8; r++) {
            x[r] = x[0];
            c[r] = 0;
        }
        if (m == 8)
            rows_group(y, x, c, 8, n, k0 == 0);
        else
            rows_group(y, x, c, m, n, k0 == 0);
    }
}

CLONES void sodnf_kern_scale_add_t(double *y, float *yf, float *yt, size_t tstride, const double *a,
                                   const double *b, double c, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        y[i] = a[i] * y[i] + b[i] * c;
        yf[i] = yt[i * tstride] = (float)y[i];
    }
}

CLONES void sodnf_kern_axpby_t(double *y, float *yf, float *yt, size_t tstride, double a, double b,
                               const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        y[i] = a * y[i] + b * x[i];
        yf[i] = yt[i * tstride] = (float)y[i];
    }
}

CLONES double sodnf_kern_gram_drive(double *s, const double *gam, const double *del, const double *p0,
                                    const double *gw, double D, double EqD, double qq, double g,
                                    size_t n)
{
    /* four lanes of the sum: a single running sum in strict order keeps
     * the loop scalar (the compiler may not reorder it) */
    v4d acc = {0, 0, 0, 0};
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        v4d gm = ldd(gam + i), dl = ldd(del + i), p = ldd(p0 + i);
        v4d aq = gm * p + dl * qq;
        v4d ac = gm * (ldd(gw + i) + p * D) + dl * EqD;
        v4d v = aq - g * ac;
        *(v4d *)(s + i) = v;
        acc += v;
    }
    double mean = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (; i < n; i++) {
        double aq = gam[i] * p0[i] + del[i] * qq;
        double ac = gam[i] * (gw[i] + p0[i] * D) + del[i] * EqD;
        s[i] = aq - g * ac;
        mean += s[i];
    }
    return mean;
}

CLONES void sodnf_kern_combine(float *a, double g, double d, const float *q, size_t n)
{
    for (size_t i = 0; i < n; i++)
        a[i] = (float)(g * a[i] + d * q[i]);
}

#if defined(__x86_64__) && defined(__GNUC__)
const char *sodnf_kern_variant(void)
{
    __builtin_cpu_init();
    return CLONES_ON && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")
               ? "x86-64-v3 (avx2+fma)"
               : "default";
}
#else
const char *sodnf_kern_variant(void) { return "portable"; }
#endif
