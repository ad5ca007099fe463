#include "sodnf/centroid.h"
#include "sodnf/offline/group.h"

#include <math.h>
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
    r->npop = npop;
    r->pops = calloc((size_t)(npop > 0 ? npop : 1), sizeof *r->pops);
    r->separated = calloc((size_t)(npop > 0 ? npop * npop : 1), 1);
    return r->pops && r->separated ? 0 : -1;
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

int sodnf_group_analyse(const sodnf_group_params_t *p, const sodnf_group_input_t *in, sodnf_group_result_t *r,
                  sodnf_group_band_fn band, void *user)
{
    int P = in->npop, Q = p->Q_window, W = p->eval_window;
    double N = in->field_size;
    if (P < 1 || in->n < 0 || N < 1 || r->npop != P)
        return -1;
    for (int t = 0; t < in->n; t++)
        if (in->pop[t] >= P || (in->valid[t] && !isfinite(in->centre[t])))
            return -1;
    double *ring = calloc((size_t)P * Q, sizeof(double)), *scratch = malloc(sizeof(double) * Q);
    int *cnt = calloc((size_t)P, sizeof(int)), *defined = calloc((size_t)P, sizeof(int));
    double *qd = calloc((size_t)P, sizeof(double)), *ce = calloc((size_t)P, sizeof(double));
    double *lo = calloc((size_t)P, sizeof(double)), *hi = calloc((size_t)P, sizeof(double));
    int *evals = calloc((size_t)P, sizeof(int)), *stab = calloc((size_t)P, sizeof(int));
    int *stable = calloc((size_t)P, sizeof(int));
    uint8_t *hist = calloc((size_t)P * P * W, 1);
    int *hn = calloc((size_t)P * P, sizeof(int)), *hpos = calloc((size_t)P * P, sizeof(int));
    int *parent = malloc(sizeof(int) * (size_t)P);
    if (!ring || !scratch || !cnt || !defined || !qd || !ce || !lo || !hi || !evals || !stab ||
        !stable || !hist || !hn || !hpos || !parent) {
        free(ring), free(scratch), free(cnt), free(defined), free(qd), free(ce), free(lo), free(hi);
        free(evals), free(stab), free(stable), free(hist), free(hn), free(hpos), free(parent);
        return -1;
    }
    memset(r->pops, 0, sizeof(sodnf_group_pop_t) * (size_t)P);
    double qs[2] = {(1 - p->p) / 2, (1 + p->p) / 2};
    int valid = 0;
    r->evaluations = 0;
    for (int t = 0; t < in->n; t++) {
        int i = in->pop[t];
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
        }
        /* evaluate: stability over the defined populations, then pairs */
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
            if (band)
                band(t, k, lo[k], hi[k], stable[k], user);
        }
        for (int a = 0; a < P; a++)
            for (int b = a + 1; b < P; b++) {
                if (!defined[a] || !defined[b] || !stable[a] || !stable[b])
                    continue;
                double d = fabs(ring_diff(ce[a], ce[b], N));
                int apart = d >= p->k_eta * (qd[a] + qd[b]) / 2;
                int idx = a * P + b;
                hist[(size_t)idx * W + hpos[idx]] = (uint8_t)apart;
                hpos[idx] = (hpos[idx] + 1) % W;
                if (hn[idx] < W)
                    hn[idx]++;
            }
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
            int idx = a * P + b, n = hn[idx], apart = 0;
            for (int k = 0; k < n; k++)
                apart += hist[(size_t)idx * W + k];
            int sep = n == 0 || apart >= p->th_eval_window * n;
            r->separated[a * P + b] = r->separated[b * P + a] = (uint8_t)sep;
            if (!sep && !r->pops[a].ignored && !r->pops[b].ignored)
                parent[find(parent, a)] = find(parent, b);
        }
    r->ngroups = 0;
    for (int i = 0; i < P; i++)
        r->pops[i].group = -1;
    for (int i = 0; i < P; i++) { /* number groups in order of first member */
        if (r->pops[i].ignored)
            continue;
        int root = find(parent, i), gid = -1;
        for (int j = 0; j < i && gid < 0; j++)
            if (!r->pops[j].ignored && find(parent, j) == root)
                gid = r->pops[j].group;
        r->pops[i].group = gid >= 0 ? gid : r->ngroups++;
    }
    r->success = in->n ? (double)valid / in->n : 0;
    r->success_ok = r->success >= p->success_rate;
    r->disp_ok = kept >= p->th_disp * P;
    free(ring), free(scratch), free(cnt), free(defined), free(qd), free(ce), free(lo), free(hi);
    free(evals), free(stab), free(stable), free(hist), free(hn), free(hpos), free(parent);
    return 0;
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
