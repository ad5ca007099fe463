#ifndef SODNF_KERNELS_H
#define SODNF_KERNELS_H
/*
 * The memory-bound loops of the engine, private to the library.
 *
 * Vectors are float32, 64-byte aligned, and their length n is a multiple of
 * KERN_LANES (callers pad with zeros). Every function fixes its order of
 * summation in the source (KERN_LANES independent lanes, then a fixed tree),
 * so results are the same on every run. The AVX2 variant contracts a*b+c
 * into FMA (about 20 % faster on the step), so it differs in the last bits
 * from the portable one: build with -DSODNF_NO_CLONES where bit-identical
 * results across different CPUs matter more than speed.
 */
#include <stddef.h>

/* not part of the shared library's interface */
#pragma GCC visibility push(hidden)

#define KERN_LANES 16
#define KERN_ALIGN 64

/* out[j] = sum_i a[j*stride + i] * z[i] for j < ncols. */
void sodnf_kern_dots(const float *a, size_t stride, int ncols, const float *z, double *out);

/* sum of x[0..n): the benchmark's floor, one streaming read. */
double sodnf_kern_sum(const float *x, size_t n);

/* sum of x[i]^2. */
double sodnf_kern_sumsq(const float *x, size_t n);

/* One read of an active column a: c += alpha a, and returns a.q in *dq and
 * a.a in *aa (what the Hebbian renormalisation needs, without a second read). */
void sodnf_kern_gather(float *c, float alpha, const float *a, const float *q, size_t n, double *dq,
                 double *aa);

/* sodnf_kern_gather for the four columns a, a + stride, a + 2 stride, a + 3
 * stride at once (c is read and written once for the four). */
void sodnf_kern_gather4(float *c, const float *alpha, const float *a, size_t stride, const float *q,
                  size_t n, double *dq, double *aa);

/* *out = a.z on a's old values, then a = (a + g q) * inv: the drive and the
 * Hebbian update of an active column in one pass over it. The dot is the
 * same bits as sodnf_kern_dots gives. */
void sodnf_kern_dot_update(float *a, const float *z, float g, const float *q, float inv, size_t n,
                     double *out);

/* out[j] = sum_i a[j*stride + i] * z[i] for j < ncols, products and sums
 * in double (slower than sodnf_kern_dots; for exact Gram refreshes). */
void sodnf_kern_dots_exact(const float *a, size_t stride, int ncols, const float *z, double *out);
/* The same for the four vectors z, z + stride, z + 2 stride, z + 3 stride
 * in one pass over a; out holds 4 rows of ncols. */
void sodnf_kern_dots_exact4(const float *a, size_t stride, int ncols, const float *z, double *out);

/* y[0..n) += c[0] x0 + c[1] x1 + c[2] x2 + c[3] x3, x_k = x + k rowstride
 * (four rows of the Gram matrix in one pass over y); doubles. */
void sodnf_kern_axpy4d(double *y, const double *c, const double *x, size_t rowstride, size_t n);
/* The same with x in single precision, every product and sum in double. */
void sodnf_kern_axpy4f(double *y, const double *c, const float *x, size_t rowstride, size_t n);
void sodnf_kern_axpyf(double *y, double c, const float *x, size_t n);
/* The Gram matrix's row updates, y in double and its float copy yf:
 * y[i] = a[i] y[i] + b[i] c, and y[i] = a y[i] + b x[i]; yf[i] = y[i]. */
void sodnf_kern_scale_add(double *y, float *yf, const double *a, const double *b, double c,
                          size_t n);
void sodnf_kern_axpby(double *y, float *yf, double a, double b, const double *x, size_t n);
/* The Gram-space drive of every neuron (docs/performance.md):
 * s[i] = gam_i p0_i + del_i qq - g (gam_i (gw_i + p0_i D) + del_i EqD);
 * returns sum s[i]. */
double sodnf_kern_gram_drive(double *s, const double *gam, const double *del, const double *p0,
                             const double *gw, double D, double EqD, double qq, double g,
                             size_t n);
/* a = g a + d q, computed in double, stored as float */
void sodnf_kern_combine(float *a, double g, double d, const float *q, size_t n);
/* y[0..n) += c x */
void sodnf_kern_axpyd(double *y, double c, const double *x, size_t n);

/* x *= alpha */
void sodnf_kern_scale(float *x, float alpha, size_t n);

/* The variant the dispatcher picked on this machine, for the benchmark. */
const char *sodnf_kern_variant(void);

#pragma GCC visibility pop

#endif
