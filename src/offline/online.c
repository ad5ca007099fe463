/*
 * Online baselines that see the stream in order, as the field does: a
 * Growing When Required network (Marsland et al. 2002) and an online
 * k-means with a fixed k.
 */
#include "sodnf/offline/online.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void sodnf_gwr_params_default(sodnf_gwr_params_t *p, int max_nodes)
{
    p->max_nodes = max_nodes;
    p->activity = 0.6;
    p->firing = 0.1;
    p->eps_b = 0.1;
    p->eps_n = 0.01;
    p->tau_b = 0.3;
    p->tau_n = 0.1;
    p->max_age = 50;
}

/* row t normalised into q; 0 if it cannot be (zero, non-finite) */
static int unit_row(const float *xt, int dim, double *q)
{
    double s = 0;
    for (int i = 0; i < dim; i++) {
        q[i] = xt[i];
        s += q[i] * q[i];
    }
    if (!(s > 0) || !isfinite(s))
        return 0;
    s = 1 / sqrt(s);
    for (int i = 0; i < dim; i++)
        q[i] *= s;
    return 1;
}

static double dist2(const double *a, const double *b, int dim)
{
    double d = 0;
    for (int i = 0; i < dim; i++)
        d += (a[i] - b[i]) * (a[i] - b[i]);
    return d;
}

/* Habituation: the firing counter falls from 1 towards 1 - 1/1.05 with
 * every win (the form GWR implementations commonly use) */
static int has_edge(const int16_t *age, int N, int made, int j)
{
    for (int k = 0; k < made; k++)
        if (k != j && age[(size_t)j * (size_t)N + (size_t)k] >= 0)
            return 1;
    return 0;
}

static double habituate(double h, double tau) { return h + tau * 1.05 * (1 - h) - tau; }

int sodnf_gwr_run(const sodnf_gwr_params_t *p, const float *x, int n, int dim, int *winner, float *weights,
                  int *nodes, char *err, size_t errlen)
{
    int N = p->max_nodes;
    if (N < 2 || N > 1 << 14 || dim < 1 || n < 0 || !(p->activity > 0 && p->activity < 1) ||
        !(p->firing > 0 && p->firing <= 1) || !(p->eps_b > 0 && p->eps_b <= 1) || !(p->eps_n >= 0 && p->eps_n <= 1) ||
        !(p->tau_b > 0 && p->tau_b <= 1) || !(p->tau_n >= 0 && p->tau_n <= 1) || p->max_age < 1) {
        snprintf(err, errlen, "gwr: %d nodes, dim %d, a_T %g, h_T %g, rates %g/%g, habituation %g/%g, age %d: "
                              "not a network", N, dim, p->activity, p->firing, p->eps_b, p->eps_n, p->tau_b, p->tau_n,
                 p->max_age);
        return -1;
    }
    double *w = malloc(sizeof(double) * (size_t)N * (size_t)dim), *q = malloc(sizeof(double) * (size_t)dim);
    double *h = malloc(sizeof(double) * (size_t)N);
    /* edge ages, -1 for none; a node with no edge left is removed */
    int16_t *age = malloc(sizeof(int16_t) * (size_t)N * (size_t)N);
    unsigned char *alive = calloc((size_t)N, 1);
    int made = 0, rc = -1;
    if (!w || !q || !h || !age || !alive) {
        snprintf(err, errlen, "gwr: out of memory (%d nodes x %d)", N, dim);
        goto done;
    }
    for (size_t i = 0; i < (size_t)N * (size_t)N; i++)
        age[i] = -1;
#define AGE(a, b) age[(size_t)(a) * (size_t)N + (size_t)(b)]
    for (int t = 0; t < n; t++) {
        winner[t] = -1;
        if (!unit_row(x + (size_t)t * dim, dim, q))
            continue;
        if (made < 2) {
            /* the first two rows are the first two nodes */
            memcpy(w + (size_t)made * dim, q, sizeof(double) * (size_t)dim);
            h[made] = 1;
            alive[made] = 1;
            if (made == 1)
                AGE(0, 1) = AGE(1, 0) = 0;
            winner[t] = made++;
            continue;
        }
        int b = -1, s = -1;
        double db = INFINITY, ds = INFINITY;
        for (int j = 0; j < made; j++) {
            if (!alive[j])
                continue;
            double d = dist2(w + (size_t)j * dim, q, dim);
            if (d < db) {
                ds = db;
                s = b;
                db = d;
                b = j;
            } else if (d < ds) {
                ds = d;
                s = j;
            }
        }
        winner[t] = b;
        if (s < 0)
            continue; /* one node left: nothing to connect */
        AGE(b, s) = AGE(s, b) = 0;
        double *wb = w + (size_t)b * dim;
        if (exp(-sqrt(db)) < p->activity && h[b] < p->firing && made < N) {
            /* a new node half way between the best and the input */
            int r = made++;
            double *wr = w + (size_t)r * dim;
            for (int i = 0; i < dim; i++)
                wr[i] = 0.5 * (wb[i] + q[i]);
            h[r] = 1;
            alive[r] = 1;
            AGE(r, b) = AGE(b, r) = 0;
            AGE(r, s) = AGE(s, r) = 0;
            AGE(b, s) = AGE(s, b) = -1;
        } else {
            for (int i = 0; i < dim; i++)
                wb[i] += p->eps_b * h[b] * (q[i] - wb[i]);
            for (int j = 0; j < made; j++)
                if (j != b && AGE(b, j) >= 0) {
                    double *wj = w + (size_t)j * dim;
                    for (int i = 0; i < dim; i++)
                        wj[i] += p->eps_n * h[j] * (q[i] - wj[i]);
                }
        }
        /* the best node's edges age, it and its neighbours habituate; a
         * node whose last edge expires goes (only b and its neighbours
         * can lose one) */
        h[b] = habituate(h[b], p->tau_b);
        for (int j = 0; j < made; j++)
            if (j != b && AGE(b, j) >= 0) {
                h[j] = habituate(h[j], p->tau_n);
                if (AGE(b, j) < INT16_MAX)
                    AGE(b, j) = AGE(j, b) = (int16_t)(AGE(b, j) + 1);
                if (AGE(b, j) > p->max_age) {
                    AGE(b, j) = AGE(j, b) = -1;
                    alive[j] = has_edge(age, N, made, j);
                }
            }
        alive[b] = has_edge(age, N, made, b);
    }
#undef AGE
    if (weights)
        for (size_t i = 0; i < (size_t)made * (size_t)dim; i++)
            weights[i] = (float)w[i];
    if (nodes)
        *nodes = made;
    rc = 0;
done:
    free(w);
    free(q);
    free(h);
    free(age);
    free(alive);
    return rc;
}

int sodnf_okmeans_run(const float *x, int n, int dim, int k, int *winner, char *err, size_t errlen)
{
    if (k < 1 || dim < 1 || n < 0) {
        snprintf(err, errlen, "online k-means: k %d, dim %d: not a clustering", k, dim);
        return -1;
    }
    double *c = calloc((size_t)k * (size_t)dim, sizeof(double)), *q = malloc(sizeof(double) * (size_t)dim);
    long *cnt = calloc((size_t)k, sizeof(long));
    if (!c || !q || !cnt) {
        free(c);
        free(q);
        free(cnt);
        snprintf(err, errlen, "online k-means: out of memory (k %d x %d)", k, dim);
        return -1;
    }
    int have = 0;
    for (int t = 0; t < n; t++) {
        winner[t] = -1;
        if (!unit_row(x + (size_t)t * dim, dim, q))
            continue;
        if (have < k) {
            memcpy(c + (size_t)have * dim, q, sizeof(double) * (size_t)dim);
            cnt[have] = 1;
            winner[t] = have++;
            continue;
        }
        int best = 0;
        double bc = -INFINITY;
        for (int j = 0; j < k; j++) {
            const double *cj = c + (size_t)j * dim;
            double d = 0, nn = 0;
            for (int i = 0; i < dim; i++) {
                d += cj[i] * q[i];
                nn += cj[i] * cj[i];
            }
            d = nn > 0 ? d / sqrt(nn) : -1;
            if (d > bc) {
                bc = d;
                best = j;
            }
        }
        winner[t] = best;
        double *cb = c + (size_t)best * dim;
        cnt[best]++;
        for (int i = 0; i < dim; i++)
            cb[i] += (q[i] - cb[i]) / (double)cnt[best];
    }
    free(c);
    free(q);
    free(cnt);
    return 0;
}
