/*
 * The grouping analysis of docs/model.md §7: populations' dispersion areas
 * on the ring, their stability, and the groups formed by transitive closure.
 */
#include "sodnf/centroid.h"
#include "sodnf/error.h"
#include "sodnf/offline/group.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

#define K(name, type, lo, hi, doc) {#name, type, offsetof(sodnf_group_params_t, name), lo, hi, "", doc, NULL}
static const sodnf_config_key_t keys[] = {
    K(p, SODNF_CONFIG_DOUBLE, 0.01, 0.999, "probability of the dispersion area (0.5: the IQR)"),
    K(k_eta, SODNF_CONFIG_DOUBLE, 0, 100, "separation factor: apart if further than k_eta x mean width"),
    K(k_disp, SODNF_CONFIG_DOUBLE, 0, 100, "stable if width <= mean + k_disp std of the widths"),
    K(Q_window, SODNF_CONFIG_INT, 2, 1 << 20, "positions per population for its quantiles"),
    K(eval_window, SODNF_CONFIG_INT, 1, 1 << 20, "evaluations looked back on for separation"),
    K(th_eval_window, SODNF_CONFIG_DOUBLE, 0, 1, "fraction of them in which two populations must be apart"),
    K(success_rate, SODNF_CONFIG_DOUBLE, 0, 1, "fraction of valid centroids a trial needs"),
    K(th_disp, SODNF_CONFIG_DOUBLE, 0, 1, "fraction of populations that must not be ignored"),
    K(th_ignored, SODNF_CONFIG_DOUBLE, 0, 1, "fraction of evaluations a population must be stable in"),
};
#undef K

const sodnf_config_key_t *sodnf_group_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_group_params_default(sodnf_group_params_t *p)
{
    p->p = 0.5;
    p->k_eta = 1.0;
    p->k_disp = 1.0;
    p->Q_window = 20;
    p->eval_window = 20;
    p->th_eval_window = 0.8;
    p->success_rate = 0.7;
    p->th_disp = 0.7;
    p->th_ignored = 0.5;
}

int sodnf_group_params_validate(const sodnf_group_params_t *p, char *err, size_t errlen)
{
    return sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen);
}

int sodnf_group_alloc(sodnf_group_result_t *r, int npop)
{
    memset(r, 0, sizeof *r);
    if (npop < 1 || npop > SODNF_GROUP_MAX_POPULATIONS) {
        errno = SODNF_ECONFIG;
        return -1;
    }
    r->npop = npop;
    r->pops = calloc((size_t)npop, sizeof *r->pops);
    r->separated = calloc((size_t)npop * (size_t)npop, 1);
    if (r->pops && r->separated)
        return 0;
    sodnf_group_free(r);
    errno = ENOMEM;
    return -1;
}

void sodnf_group_free(sodnf_group_result_t *r)
{
    free(r->pops);
    free(r->separated);
    memset(r, 0, sizeof *r);
}

#define ring_diff sodnf_centroid_ring_diff

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

void sodnf_group_circular_quantiles(const double *x, int m, double n, const double *q, int nq,
                              double *out, double *s)
{
    double sx = 0, sy = 0;
    for (int i = 0; i < m; i++) {
        sx += cos(2 * PI * x[i] / n);
        sy += sin(2 * PI * x[i] / n);
    }
    /* points spread evenly round the ring have no mean: unwrap round the
     * first one, a choice as good as any */
    double mu = (sx * sx + sy * sy > 1e-18) ? atan2(sy, sx) * n / (2 * PI) : x[0];
    for (int i = 0; i < m; i++)
        s[i] = mu + ring_diff(mu, x[i], n);
    qsort(s, (size_t)m, sizeof *s, cmp_d);
    for (int k = 0; k < nq; k++) {
        double h = (m - 1) * q[k];
        int lo = (int)floor(h);
        if (lo >= m - 1)
            out[k] = s[m - 1];
        else
            out[k] = s[lo] + (h - lo) * (s[lo + 1] - s[lo]);
    }
}

static int find(int *parent, int i)
{
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}

/* The last update of population k at or before time t (its ce, qd then):
 * upd[off[k] .. off[k+1]) holds its update times in order. */
static int last_update(const int *ut, int lo, int hi, int t)
{
    int ans = -1;
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (ut[mid] <= t) {
            ans = mid;
            lo = mid + 1;
        } else
            hi = mid;
    }
    return ans;
}

/*
 * The thesis's analysis evaluates every pair of populations after every
 * presentation: O(n P^2) done as written, an hour for 100,000 rows of 500
 * labels. The same decisions, computed lazily: a pair's entry at an
 * evaluation depends only on the two populations' areas then, which
 * change only when one of them is presented, and on both being stable
 * then. So the forward pass records each population's updates and, per
 * evaluation, which populations are stable (one bit each: O(n P) bits);
 * at the end each pair finds its last W evaluations with both stable in
 * those bits (64 at a time) and looks the two areas up (binary search).
 * Every quantity is computed as the direct version computes it, so the
 * decisions are identical (tests/test_group.c compares both).
 */
int sodnf_group_analyse(const sodnf_group_params_t *p, const sodnf_group_input_t *in, sodnf_group_result_t *r,
                  sodnf_group_band_fn band, void *user)
{
    int P = in->npop, Q = p->Q_window, W = p->eval_window;
    double N = in->field_size;
    if (P < 1 || P > SODNF_GROUP_MAX_POPULATIONS || in->n < 0 || N < 1 || r->npop != P || !r->separated)
        return -1;
    for (int t = 0; t < in->n; t++)
        if (in->pop[t] >= P || (in->valid[t] && !isfinite(in->centre[t])))
            return -1;
    int n = in->n, words = (n + 63) / 64 + 1;
    double *ring = calloc((size_t)P * Q, sizeof(double)), *scratch = malloc(sizeof(double) * Q);
    int *cnt = calloc((size_t)P, sizeof(int)), *defined = calloc((size_t)P, sizeof(int));
    double *qd = calloc((size_t)P, sizeof(double)), *ce = calloc((size_t)P, sizeof(double));
    double *lo = calloc((size_t)P, sizeof(double)), *hi = calloc((size_t)P, sizeof(double));
    int *evals = calloc((size_t)P, sizeof(int)), *stab = calloc((size_t)P, sizeof(int));
    int *stable = calloc((size_t)P, sizeof(int));
    int *parent = malloc(sizeof(int) * (size_t)P);
    /* per presentation: the population it updated (-1 none) and its area
     * after; per evaluation: its presentation and the stable bits */
    int *up = malloc(sizeof(int) * (size_t)(n + 1)), *eval_t = malloc(sizeof(int) * (size_t)(n + 1));
    double *up_ce = malloc(sizeof(double) * (size_t)(n + 1)), *up_qd = malloc(sizeof(double) * (size_t)(n + 1));
    uint64_t *bits = calloc((size_t)P * (size_t)words, sizeof(uint64_t));
    int *off = calloc((size_t)P + 1, sizeof(int)), *ut = malloc(sizeof(int) * (size_t)(n + 1));
    double *uce = malloc(sizeof(double) * (size_t)(n + 1)), *uqd = malloc(sizeof(double) * (size_t)(n + 1));
    int *fill = calloc((size_t)P, sizeof(int));
    int rc = -1;
    if (!ring || !scratch || !cnt || !defined || !qd || !ce || !lo || !hi || !evals || !stab || !stable ||
        !parent || !up || !eval_t || !up_ce || !up_qd || !bits || !off || !ut || !uce || !uqd || !fill)
        goto done;
    memset(r->pops, 0, sizeof(sodnf_group_pop_t) * (size_t)P);
    double qs[2] = {(1 - p->p) / 2, (1 + p->p) / 2};
    int valid = 0, E = 0;
    r->evaluations = 0;
    for (int t = 0; t < n; t++) {
        int i = in->pop[t];
        up[t] = -1;
        valid += in->valid[t] != 0;
        if (i < 0)
            continue;
        r->pops[i].inputs++;
        if (!in->valid[t])
            continue;
        ring[i * Q + cnt[i] % Q] = in->centre[t];
        cnt[i]++;
        int m = cnt[i] < Q ? cnt[i] : Q;
        if (m >= 2) { /* only population i's area changed */
            double out[2];
            sodnf_group_circular_quantiles(ring + i * Q, m, N, qs, 2, out, scratch);
            lo[i] = out[0];
            hi[i] = out[1];
            qd[i] = out[1] - out[0];
            ce[i] = fmod(fmod((out[0] + out[1]) / 2, N) + N, N);
            defined[i] = 1;
            up[t] = i;
            up_ce[t] = ce[i];
            up_qd[t] = qd[i];
        }
        /* evaluate: stability over the defined populations */
        int nd = 0;
        double mean = 0, var = 0;
        for (int k = 0; k < P; k++)
            if (defined[k]) {
                nd++;
                mean += qd[k];
            }
        if (nd == 0)
            continue;
        mean /= nd;
        for (int k = 0; k < P; k++)
            if (defined[k])
                var += (qd[k] - mean) * (qd[k] - mean);
        double sd = nd > 1 ? sqrt(var / nd) : 0, lim = mean + p->k_disp * sd;
        r->evaluations++;
        for (int k = 0; k < P; k++) {
            if (!defined[k])
                continue;
            stable[k] = qd[k] <= lim + 1e-12;
            evals[k]++;
            stab[k] += stable[k];
            if (stable[k])
                bits[(size_t)k * words + E / 64] |= 1ULL << (E % 64);
            if (band)
                band(t, k, lo[k], hi[k], stable[k], user);
        }
        eval_t[E++] = t;
    }
    /* each population's updates, in time order */
    for (int t = 0; t < n; t++)
        if (up[t] >= 0)
            off[up[t] + 1]++;
    for (int k = 0; k < P; k++)
        off[k + 1] += off[k];
    for (int t = 0; t < n; t++)
        if (up[t] >= 0) {
            int k = up[t], at = off[k] + fill[k]++;
            ut[at] = t;
            uce[at] = up_ce[t];
            uqd[at] = up_qd[t];
        }
    /* final decisions */
    int kept = 0;
    for (int i = 0; i < P; i++) {
        sodnf_group_pop_t *g = &r->pops[i];
        g->count = cnt[i];
        g->stable_frac = evals[i] ? (double)stab[i] / evals[i] : 0;
        g->ignored = evals[i] == 0 || g->stable_frac < p->th_ignored;
        g->stable_end = defined[i] && stable[i];
        g->qdist = defined[i] ? qd[i] : NAN;
        g->centre = defined[i] ? ce[i] : NAN;
        int m = cnt[i] < Q ? cnt[i] : Q;
        if (m >= 1) {
            double qq[3] = {0.25, 0.5, 0.75}, out[3];
            sodnf_group_circular_quantiles(ring + i * Q, m, N, qq, 3, out, scratch);
            g->median = fmod(fmod(out[1], N) + N, N);
            g->iqr = out[2] - out[0];
        } else
            g->median = g->iqr = NAN;
        kept += !g->ignored;
        parent[i] = i;
    }
    for (int a = 0; a < P; a++)
        for (int b = 0; b < P; b++)
            r->separated[a * P + b] = a != b;
    for (int a = 0; a < P; a++)
        for (int b = a + 1; b < P; b++) {
            /* the pair's last W evaluations with both stable, newest first */
            const uint64_t *ba = bits + (size_t)a * words, *bb = bits + (size_t)b * words;
            int found = 0, apart = 0;
            for (int w = (E - 1) / 64; w >= 0 && found < W && E > 0; w--) {
                uint64_t both = ba[w] & bb[w];
                while (both && found < W) {
                    int bit = 63 - __builtin_clzll(both);
                    both &= ~(1ULL << bit);
                    int t = eval_t[w * 64 + bit];
                    int ia = last_update(ut, off[a], off[a + 1], t), ib = last_update(ut, off[b], off[b + 1], t);
                    if (ia < 0 || ib < 0)
                        continue; /* cannot happen: stable means defined */
                    double d = fabs(ring_diff(uce[ia], uce[ib], N));
                    apart += d >= p->k_eta * (uqd[ia] + uqd[ib]) / 2;
                    found++;
                }
            }
            int sep = found == 0 || apart >= p->th_eval_window * found;
            r->separated[a * P + b] = r->separated[b * P + a] = (uint8_t)sep;
            if (!sep && !r->pops[a].ignored && !r->pops[b].ignored)
                parent[find(parent, a)] = find(parent, b);
        }
    r->ngroups = 0;
    for (int i = 0; i < P; i++)
        r->pops[i].group = -1;
    /* number groups in order of first member: a root's group is given by
     * its first member */
    int *root_group = fill; /* reused: P ints */
    for (int i = 0; i < P; i++)
        root_group[i] = -1;
    for (int i = 0; i < P; i++) {
        if (r->pops[i].ignored)
            continue;
        int root = find(parent, i);
        if (root_group[root] < 0)
            root_group[root] = r->ngroups++;
        r->pops[i].group = root_group[root];
    }
    r->success = n ? (double)valid / n : 0;
    r->success_ok = r->success >= p->success_rate;
    r->disp_ok = kept >= p->th_disp * P;
    rc = 0;
done:
    free(ring), free(scratch), free(cnt), free(defined), free(qd), free(ce), free(lo), free(hi);
    free(evals), free(stab), free(stable), free(parent), free(up), free(eval_t), free(up_ce), free(up_qd);
    free(bits), free(off), free(ut), free(uce), free(uqd), free(fill);
    return rc;
}

double sodnf_group_agreement(const sodnf_group_result_t *r, const int *crit, int *exact)
{
    int agree = 0, pairs = 0, ignored = 0;
    for (int a = 0; a < r->npop; a++) {
        ignored += r->pops[a].ignored;
        for (int b = a + 1; b < r->npop; b++) {
            if (r->pops[a].ignored || r->pops[b].ignored)
                continue;
            pairs++;
            agree += (r->pops[a].group == r->pops[b].group) == (crit[a] == crit[b]);
        }
    }
    if (exact)
        *exact = ignored == 0 && agree == pairs;
    return pairs ? (double)agree / pairs : 1.0;
}
