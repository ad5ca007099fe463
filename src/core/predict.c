/*
 * Partial reads of an open demonstration (include/sodnf/predict.h).
 */
#include "sodnf/predict.h"

#include <math.h>

/* Weight column w at fraction pos/(M-1) of block a's samples, linearly
 * between neighbours: the first share of the learnt trajectory stretched
 * over the prefix's M samples. */
static double weight_at(const float *w, int a, int M, double pos)
{
    int k = (int)pos;
    double t = pos - k;
    const float *b = w + (size_t)a * (size_t)M;
    return k + 1 < M ? b[k] * (1 - t) + b[k + 1] * t : b[M - 1];
}

/* The id published for a place: its type, or itself without types. */
static int32_t named(const sodnf_types_t *types, int32_t id) { return types ? sodnf_types_of(types, id) : id; }

int sodnf_predict_read(const sodnf_vector_t *v, const sodnf_segment_demo_t *d, const sodnf_sol_t *sol,
                       const sodnf_places_t *places, const sodnf_types_t *types, double *scratch, float *q,
                       sodnf_predict_out_t *out)
{
    *out = (sodnf_predict_out_t){-1, NAN, -1, NAN, NAN};
    int np = places ? sodnf_places_count(places) : 0;
    if (!sol || np == 0 || d->n < 2 || sodnf_vector_resample(v, d, scratch) != SODNF_VECTOR_OK ||
        !sodnf_vector_raw_valid(v, scratch))
        return 0;
    const sodnf_place_t *pt = sodnf_places_table(places);
    int n_obs = sodnf_vector_n_obs(v), n_som = sodnf_sol_n_som(sol), M = sodnf_vector_m(v);
    int blocks = n_obs / M;
    if (np > SODNF_PLACES_CAPACITY_MAX)
        np = SODNF_PLACES_CAPACITY_MAX;
    if ((double)np * SODNF_PREDICT_SHARES * (double)n_obs > SODNF_PREDICT_WORK_MAX)
        return -1; /* deterministic: the same reads skipped in every replay */
    /* each place's best match over the shares (on the stack: the table's
     * capacity is bounded) */
    double score[SODNF_PLACES_CAPACITY_MAX], at[SODNF_PLACES_CAPACITY_MAX];
    for (int p = 0; p < np; p++)
        score[p] = -INFINITY, at[p] = NAN;
    for (int g = 0; g < SODNF_PREDICT_SHARES; g++) {
        double share = 0.2 + 0.1 * g;
        sodnf_vector_apply_prefix(v, scratch, share, q);
        double xx = 0;
        for (int i = 0; i < n_obs; i++)
            xx += (double)q[i] * q[i];
        if (!(xx > 0))
            continue;
        for (int p = 0; p < np; p++) {
            int c = (int)lround(pt[p].centre) % n_som;
            const float *w = sodnf_sol_column(sol, c < 0 ? c + n_som : c);
            double xy = 0, yy = 0;
            for (int a = 0; a < blocks; a++)
                for (int m = 0; m < M; m++) {
                    double y = weight_at(w, a, M, m * share), x = q[a * M + m];
                    xy += x * y;
                    yy += y * y;
                }
            double cs = yy > 0 ? xy / sqrt(xx * yy) : -INFINITY;
            if (cs > score[p]) {
                score[p] = cs;
                at[p] = share;
            }
        }
    }
    /* the best place, then the best of another type (types: the ids
     * published; without them each place is its own) */
    int who[2] = {-1, -1};
    for (int p = 0; p < np; p++)
        if (score[p] > -INFINITY && (who[0] < 0 || score[p] > score[who[0]]))
            who[0] = p;
    if (who[0] < 0)
        return 0;
    int32_t best = named(types, pt[who[0]].id);
    for (int p = 0; p < np; p++) {
        if (score[p] > -INFINITY && named(types, pt[p].id) != best && (who[1] < 0 || score[p] > score[who[1]]))
            who[1] = p;
    }
    out->place = best;
    out->confidence = score[who[0]];
    out->share = at[who[0]];
    if (who[1] >= 0) {
        out->runner_up = named(types, pt[who[1]].id);
        out->runner_up_confidence = score[who[1]];
    }
    return 1;
}
