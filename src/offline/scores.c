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

int sodnf_scores_ring_kmeans(const double *x, int m, double n, int k, int restarts, unsigned long seed,
                       int *assign)
{
    if (m < 1 || k < 1)
        return -1;
    double *px = malloc(sizeof(double) * (size_t)m), *py = malloc(sizeof(double) * (size_t)m);
    double *cx = malloc(sizeof(double) * (size_t)k), *cy = malloc(sizeof(double) * (size_t)k);
    double *d2 = malloc(sizeof(double) * (size_t)m);
    int *as = malloc(sizeof(int) * (size_t)m);
    if (!px || !py || !cx || !cy || !d2 || !as) {
        free(px), free(py), free(cx), free(cy), free(d2), free(as);
        return -1;
    }
    for (int i = 0; i < m; i++) {
        px[i] = cos(2 * PI * x[i] / n);
        py[i] = sin(2 * PI * x[i] / n);
    }
    sodnf_rng_t r;
    sodnf_rng_seed(&r, seed);
    double best = INFINITY;
    for (int run = 0; run < (restarts > 0 ? restarts : 1); run++) {
        /* k-means++ */
        int c0 = (int)sodnf_rng_below(&r, (uint64_t)m);
        cx[0] = px[c0];
        cy[0] = py[c0];
        for (int c = 1; c < k; c++) {
            double sum = 0;
            for (int i = 0; i < m; i++) {
                double dm = INFINITY;
                for (int j = 0; j < c; j++) {
                    double dd = (px[i] - cx[j]) * (px[i] - cx[j]) + (py[i] - cy[j]) * (py[i] - cy[j]);
                    dm = dd < dm ? dd : dm;
                }
                d2[i] = dm;
                sum += dm;
            }
            int pick = (int)sodnf_rng_below(&r, (uint64_t)m);
            if (sum > 0) {
                double u = sodnf_rng_uniform(&r) * sum;
                for (pick = 0; pick < m - 1 && (u -= d2[pick]) > 0; pick++)
                    ;
            }
            cx[c] = px[pick];
            cy[c] = py[pick];
        }
        double inertia = 0;
        for (int it = 0; it < 100; it++) {
            int changed = 0;
            inertia = 0;
            for (int i = 0; i < m; i++) {
                int bj = 0;
                double bd = INFINITY;
                for (int j = 0; j < k; j++) {
                    double dd = (px[i] - cx[j]) * (px[i] - cx[j]) + (py[i] - cy[j]) * (py[i] - cy[j]);
                    if (dd < bd) {
                        bd = dd;
                        bj = j;
                    }
                }
                changed += it == 0 || as[i] != bj;
                as[i] = bj;
                inertia += bd;
            }
            if (!changed)
                break;
            for (int j = 0; j < k; j++) {
                double sx = 0, sy = 0;
                int c = 0;
                for (int i = 0; i < m; i++)
                    if (as[i] == j) {
                        sx += px[i];
                        sy += py[i];
                        c++;
                    }
                if (c) {
                    cx[j] = sx / c;
                    cy[j] = sy / c;
                }
            }
        }
        if (inertia < best) {
            best = inertia;
            memcpy(assign, as, sizeof(int) * (size_t)m);
        }
    }
    free(px), free(py), free(cx), free(cy), free(d2), free(as);
    return 0;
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
