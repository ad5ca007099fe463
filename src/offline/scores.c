/*
 * Scores of a clustering against labels: adjusted Rand index, normalised
 * mutual information, purity, k-means on a ring; the numbers every table
 * reports.
 */
#include "sodnf/offline/scores.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/rng.h"

#define PI 3.14159265358979323846

static double comb2(double x) { return x * (x - 1) / 2; }

/* Contingency table: ka x kb counts. NULL when out of memory. */
static long *table(const int *a, const int *b, int n, int ka, int kb)
{
    long *t = calloc((size_t)ka * kb, sizeof(long));
    if (!t)
        return NULL;
    for (int i = 0; i < n; i++)
        t[a[i] * kb + b[i]]++;
    return t;
}

static int identical(const int *a, const int *b, int n, int ka, int kb)
{
    /* the same partition up to renaming */
    int *map = malloc(sizeof(int) * (size_t)ka), *back = malloc(sizeof(int) * (size_t)kb), ok = 1;
    for (int i = 0; i < ka; i++)
        map[i] = -1;
    for (int i = 0; i < kb; i++)
        back[i] = -1;
    for (int i = 0; i < n && ok; i++) {
        if (map[a[i]] < 0 && back[b[i]] < 0) {
            map[a[i]] = b[i];
            back[b[i]] = a[i];
        } else if (map[a[i]] != b[i] || back[b[i]] != a[i])
            ok = 0;
    }
    free(map);
    free(back);
    return ok;
}

double sodnf_scores_ari(const int *a, const int *b, int n, int ka, int kb)
{
    long *t = table(a, b, n, ka, kb);
    if (!t)
        return NAN;
    double sij = 0, sa = 0, sb = 0;
    for (int i = 0; i < ka; i++) {
        long row = 0;
        for (int j = 0; j < kb; j++) {
            sij += comb2((double)t[i * kb + j]);
            row += t[i * kb + j];
        }
        sa += comb2((double)row);
    }
    for (int j = 0; j < kb; j++) {
        long col = 0;
        for (int i = 0; i < ka; i++)
            col += t[i * kb + j];
        sb += comb2((double)col);
    }
    free(t);
    double expected = n > 1 ? sa * sb / comb2(n) : 0, maxi = (sa + sb) / 2;
    if (maxi - expected == 0)
        return identical(a, b, n, ka, kb) ? 1.0 : 0.0;
    return (sij - expected) / (maxi - expected);
}

double sodnf_scores_nmi(const int *a, const int *b, int n, int ka, int kb)
{
    long *t = table(a, b, n, ka, kb);
    if (!t || n == 0) {
        free(t);
        return NAN;
    }
    double *pa = calloc((size_t)ka, sizeof(double)), *pb = calloc((size_t)kb, sizeof(double));
    for (int i = 0; i < ka; i++)
        for (int j = 0; j < kb; j++) {
            pa[i] += (double)t[i * kb + j] / n;
            pb[j] += (double)t[i * kb + j] / n;
        }
    double mi = 0, ha = 0, hb = 0;
    for (int i = 0; i < ka; i++)
        for (int j = 0; j < kb; j++) {
            double pij = (double)t[i * kb + j] / n;
            if (pij > 0)
                mi += pij * log(pij / (pa[i] * pb[j]));
        }
    for (int i = 0; i < ka; i++)
        if (pa[i] > 0)
            ha -= pa[i] * log(pa[i]);
    for (int j = 0; j < kb; j++)
        if (pb[j] > 0)
            hb -= pb[j] * log(pb[j]);
    free(t);
    free(pa);
    free(pb);
    double den = (ha + hb) / 2;
    if (den <= 0)
        return identical(a, b, n, ka, kb) ? 1.0 : 0.0;
    double v = mi / den;
    return v < 0 ? 0 : v > 1 ? 1 : v;
}

double sodnf_scores_purity(const int *c, const int *tr, int n, int kc, int kt)
{
    long *t = table(c, tr, n, kc, kt);
    if (!t || n == 0) {
        free(t);
        return NAN;
    }
    long s = 0;
    for (int i = 0; i < kc; i++) {
        long best = 0;
        for (int j = 0; j < kt; j++)
            if (t[i * kt + j] > best)
                best = t[i * kt + j];
        s += best;
    }
    free(t);
    return (double)s / n;
}

typedef struct {
    double x;
    int i;
} xi_t;

static int cmp_xi(const void *a, const void *b)
{
    double p = ((const xi_t *)a)->x, q = ((const xi_t *)b)->x;
    return p < q ? -1 : p > q;
}

/* Lloyd's k-means on the ring (points as unit vectors), k-means++ starts.
 * Centroid positions repeat (a field's peak sits on a half-neuron grid),
 * so each distinct position is assigned once and its points take that
 * answer; every sum still runs over the points in their order, so the
 * result is the plain algorithm's to the bit, in O(u k + m) a step for u
 * distinct positions instead of O(m k). */
int sodnf_scores_ring_kmeans(const double *x, int m, double n, int k, int restarts, unsigned long seed,
                       int *assign)
{
    if (m < 1 || k < 1)
        return -1;
    double *px = malloc(sizeof(double) * (size_t)m), *py = malloc(sizeof(double) * (size_t)m);
    double *cx = malloc(sizeof(double) * (size_t)k), *cy = malloc(sizeof(double) * (size_t)k);
    double *sx = malloc(sizeof(double) * (size_t)k), *sy = malloc(sizeof(double) * (size_t)k);
    int *sc = malloc(sizeof(int) * (size_t)k);
    double *d2 = malloc(sizeof(double) * (size_t)m), *ubd = malloc(sizeof(double) * (size_t)m);
    int *as = malloc(sizeof(int) * (size_t)m), *uid = malloc(sizeof(int) * (size_t)m);
    int *ubj = malloc(sizeof(int) * (size_t)m), *urep = malloc(sizeof(int) * (size_t)m);
    xi_t *ord = malloc(sizeof(xi_t) * (size_t)m);
    double *lb = malloc(sizeof(double) * (size_t)m), *mv = malloc(sizeof(double) * (size_t)k),
           *half = malloc(sizeof(double) * (size_t)k);
    int rc = -1;
    if (!px || !py || !cx || !cy || !sx || !sy || !sc || !d2 || !ubd || !as || !uid || !ubj || !urep || !ord || !lb ||
        !mv || !half)
        goto done;
    for (int i = 0; i < m; i++) {
        px[i] = cos(2 * PI * x[i] / n);
        py[i] = sin(2 * PI * x[i] / n);
        ord[i] = (xi_t){x[i], i};
    }
    qsort(ord, (size_t)m, sizeof *ord, cmp_xi);
    int u = 0;
    for (int r0 = 0; r0 < m; r0++) {
        if (r0 == 0 || ord[r0].x != ord[r0 - 1].x)
            urep[u++] = ord[r0].i; /* a point standing for its position */
        uid[ord[r0].i] = u - 1;
    }
    sodnf_rng_t r;
    sodnf_rng_seed(&r, seed);
    double best = INFINITY;
    for (int run = 0; run < (restarts > 0 ? restarts : 1); run++) {
        /* k-means++: each point's distance to the nearest centre so far,
         * updated with each new centre */
        int c0 = (int)sodnf_rng_below(&r, (uint64_t)m);
        cx[0] = px[c0];
        cy[0] = py[c0];
        for (int i = 0; i < m; i++)
            d2[i] = INFINITY;
        for (int c = 1; c < k; c++) {
            double sum = 0;
            for (int i = 0; i < m; i++) {
                double dd = (px[i] - cx[c - 1]) * (px[i] - cx[c - 1]) + (py[i] - cy[c - 1]) * (py[i] - cy[c - 1]);
                d2[i] = dd < d2[i] ? dd : d2[i];
                sum += d2[i];
            }
            int pick = (int)sodnf_rng_below(&r, (uint64_t)m);
            if (sum > 0) {
                double uu = sodnf_rng_uniform(&r) * sum;
                for (pick = 0; pick < m - 1 && (uu -= d2[pick]) > 0; pick++)
                    ;
            }
            cx[c] = px[pick];
            cy[c] = py[pick];
        }
        double inertia = 0;
        /* Hamerly's bounds on the distinct positions: an upper bound on
         * the distance to its centre, a lower bound on the second
         * nearest; a position is scanned only when they do not settle it.
         * Settled means strictly (a tie would go to the lower index in a
         * full scan) with a margin for rounding, so the assignments are
         * the full scan's; the distance to the assigned centre is always
         * computed exactly (the inertia sums it). */
        for (int it = 0; it < 100; it++) {
            if (it > 0) {
                double dmax = 0;
                for (int j = 0; j < k; j++)
                    dmax = mv[j] > dmax ? mv[j] : dmax;
                for (int j = 0; j < k; j++) { /* half the distance to the nearest other centre */
                    double s = INFINITY;
                    for (int j2 = 0; j2 < k; j2++)
                        if (j2 != j) {
                            double dd = (cx[j] - cx[j2]) * (cx[j] - cx[j2]) + (cy[j] - cy[j2]) * (cy[j] - cy[j2]);
                            s = dd < s ? dd : s;
                        }
                    half[j] = 0.5 * sqrt(s);
                }
                for (int q = 0; q < u; q++)
                    lb[q] -= dmax;
            }
            for (int q = 0; q < u; q++) {
                int i = urep[q];
                if (it > 0) {
                    int a = ubj[q];
                    double dd = (px[i] - cx[a]) * (px[i] - cx[a]) + (py[i] - cy[a]) * (py[i] - cy[a]);
                    double ub = sqrt(dd), bound = lb[q] > half[a] ? lb[q] : half[a];
                    if (ub * (1 + 1e-9) + 1e-12 < bound) {
                        ubd[q] = dd;
                        continue;
                    }
                }
                int bj = 0;
                double bd = INFINITY, second = INFINITY;
                for (int j = 0; j < k; j++) {
                    double dd = (px[i] - cx[j]) * (px[i] - cx[j]) + (py[i] - cy[j]) * (py[i] - cy[j]);
                    if (dd < bd) {
                        second = bd;
                        bd = dd;
                        bj = j;
                    } else if (dd < second)
                        second = dd;
                }
                ubj[q] = bj;
                ubd[q] = bd;
                lb[q] = sqrt(second);
            }
            int changed = 0;
            inertia = 0;
            for (int i = 0; i < m; i++) {
                int bj = ubj[uid[i]];
                changed += it == 0 || as[i] != bj;
                as[i] = bj;
                inertia += ubd[uid[i]];
            }
            if (!changed)
                break;
            for (int j = 0; j < k; j++) {
                sx[j] = sy[j] = 0;
                sc[j] = 0;
            }
            for (int i = 0; i < m; i++) {
                sx[as[i]] += px[i];
                sy[as[i]] += py[i];
                sc[as[i]]++;
            }
            for (int j = 0; j < k; j++) {
                mv[j] = 0;
                if (sc[j]) {
                    double nx = sx[j] / sc[j], ny = sy[j] / sc[j];
                    mv[j] = sqrt((nx - cx[j]) * (nx - cx[j]) + (ny - cy[j]) * (ny - cy[j]));
                    cx[j] = nx;
                    cy[j] = ny;
                }
            }
        }
        if (inertia < best) {
            best = inertia;
            memcpy(assign, as, sizeof(int) * (size_t)m);
        }
    }
    rc = 0;
done:
    free(px), free(py), free(cx), free(cy), free(sx), free(sy), free(sc), free(d2), free(ubd);
    free(as), free(uid), free(ubj), free(urep), free(ord), free(lb), free(mv), free(half);
    return rc;
}

int sodnf_scores_ring_modes(const double *x, int m, int n, double h, double min_frac, int *assign,
                            double *modes, int max_modes)
{
    if (m <= 0 || n <= 0)
        return 0;
    if (h < 0.5)
        h = 0.5;
    double *d = calloc((size_t)n, sizeof *d);
    if (!d)
        return -1;
    /* a kernel wider than the ring reaches every bin once: cutting it at
     * half the ring would leave a step there, and a step is a false mode */
    int reach = (int)ceil(4 * h), whole = 2 * reach + 1 >= n;
    for (int i = 0; i < m; i++) {
        int c = (int)floor(x[i]);
        for (int k = whole ? 0 : -reach; whole ? k < n : k <= reach; k++) {
            int b = ((c + k) % n + n) % n;
            double e = fabs(b - x[i]);
            if (e > n / 2.0)
                e = n - e;
            d[b] += exp(-e * e / (2 * h * h));
        }
    }
    double top = 0;
    for (int b = 0; b < n; b++)
        if (d[b] > top)
            top = d[b];
    /* the density's local maxima (a plateau counts once, at its left end) */
    int k = 0;
    for (int b = 0; b < n && k < max_modes; b++) {
        double l = d[(b + n - 1) % n], r = d[(b + 1) % n];
        if (d[b] > l && d[b] >= r && d[b] >= min_frac * top)
            modes[k++] = b;
    }
    if (k == 0) /* a flat density: one place */
        modes[k++] = 0;
    for (int i = 0; i < m; i++) {
        int best = 0;
        double bd = 1e300;
        for (int j = 0; j < k; j++) {
            double e = fabs(modes[j] - x[i]);
            if (e > n / 2.0)
                e = n - e;
            if (e < bd) {
                bd = e;
                best = j;
            }
        }
        assign[i] = best;
    }
    free(d);
    return k;
}

typedef struct {
    double s;
    int pos;
} scored_t;

static int cmp_scored(const void *a, const void *b)
{
    double x = ((const scored_t *)a)->s, y = ((const scored_t *)b)->s;
    return x < y ? -1 : x > y;
}

double sodnf_scores_auroc(const double *score, const int *pos, int n)
{
    scored_t *v = malloc(sizeof *v * (size_t)(n > 0 ? n : 1));
    if (!v)
        return -1;
    int m = 0;
    double np = 0, nn = 0;
    for (int i = 0; i < n; i++)
        if (!isnan(score[i])) {
            v[m++] = (scored_t){score[i], pos[i] != 0};
            np += pos[i] != 0;
            nn += pos[i] == 0;
        }
    if (np == 0 || nn == 0) {
        free(v);
        return NAN;
    }
    qsort(v, (size_t)m, sizeof *v, cmp_scored);
    /* the positives' rank sum, ties at their mean rank */
    double rank_sum = 0;
    for (int i = 0; i < m;) {
        int j = i;
        while (j < m && v[j].s == v[i].s)
            j++;
        double mean_rank = (i + 1 + j) / 2.0;
        for (int k = i; k < j; k++)
            if (v[k].pos)
                rank_sum += mean_rank;
        i = j;
    }
    free(v);
    return (rank_sum - np * (np + 1) / 2) / (np * nn);
}
