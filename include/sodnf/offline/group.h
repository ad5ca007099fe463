#ifndef SODNF_GROUP_H
#define SODNF_GROUP_H
/*
 * Offline grouping analysis of centroid tracks (docs/model.md §7, thesis 4.2).
 *
 * Input: the presentations in order, each with its population (the label's
 * index; -1 for an unlabelled one), whether its centroid was valid and its
 * centre on a ring of field_size neurons. For population i only the
 * positions recorded right after an input of i count.
 *
 * After every presentation t the analysis evaluates, for each population
 * with at least 2 valid positions, the circular quantiles of its last
 * Q_window positions (unwrapped around their circular mean):
 *   Qdist(i) = Qf(i,(1+p)/2) - Qf(i,(1-p)/2)            width of the central-p area
 *   centre(i) = (Qf(i,(1+p)/2) + Qf(i,(1-p)/2)) / 2
 *   stable(i) : Qdist(i) <= mean_x Qdist(x) + k_disp std_x Qdist(x)
 *   apart(a,b): both stable and cdist(centre(a), centre(b)) >= k_eta (Qdist(a)+Qdist(b))/2
 * Over the whole trial:
 *   ignored(i): stable in fewer than th_ignored of the evaluations where i
 *               was evaluated (or never evaluated);
 *   separated(a,b): apart in at least th_eval_window of the last
 *               eval_window evaluations in which both were stable (never
 *               both stable: separated);
 *   groups: the transitive closure of "not separated" over populations
 *               that are not ignored (4.4-4.6);
 *   success: the fraction of presentations with a valid centroid, which
 *               must reach success_rate; disp_ok: at least th_disp of the
 *               populations are not ignored.
 */
#include <stdint.h>

#include "sodnf/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double p;              /* probability of the dispersion area (0.5: the IQR) */
    double k_eta;          /* separation factor (4.10) */
    double k_disp;         /* stability factor (4.13) */
    int Q_window;          /* positions per population for its quantiles */
    int eval_window;       /* evaluations looked back on for separation */
    double th_eval_window; /* fraction of them that must be apart */
    double success_rate;   /* fraction of valid centroids a trial needs */
    double th_disp;        /* fraction of populations that must not be ignored */
    double th_ignored;     /* fraction of evaluations a population must be stable in */
} sodnf_group_params_t;

typedef struct {
    int n;                /* presentations */
    const int *pop;       /* n population indices, -1: none */
    const int *valid;     /* n */
    const double *centre; /* n, neurons */
    int npop;
    int field_size;
} sodnf_group_input_t;

typedef struct {
    int count;       /* valid positions after its inputs */
    int inputs;      /* presentations of it */
    double median;   /* circular median of the last Q_window positions, neurons */
    double iqr;      /* their circular interquartile range, neurons */
    double qdist;    /* width of the central-p area at the end */
    double centre;   /* centre of that area at the end, neurons */
    double stable_frac; /* fraction of its evaluations in which it was stable */
    int stable_end;  /* stable at the last evaluation */
    int ignored;
    int group;       /* index of its group, -1 if ignored */
} sodnf_group_pop_t;

typedef struct {
    sodnf_group_pop_t *pops; /* npop, owned by the caller (sodnf_group_alloc) */
    int npop;
    int ngroups;
    double success;    /* fraction of presentations with a valid centroid */
    int success_ok, disp_ok;
    int evaluations;
    uint8_t *separated; /* npop x npop final decisions */
} sodnf_group_result_t;

/* Called after each evaluation with the population's dispersion band
 * (unwrapped lo <= hi, neurons, may leave [0, n)); for pictures. */
typedef void (*sodnf_group_band_fn)(int t, int pop, double lo, double hi, int stable, void *user);

void sodnf_group_params_default(sodnf_group_params_t *p);
int sodnf_group_params_validate(const sodnf_group_params_t *p, char *err, size_t errlen);
const sodnf_config_key_t *sodnf_group_params_keys(size_t *n);

int sodnf_group_alloc(sodnf_group_result_t *r, int npop);
void sodnf_group_free(sodnf_group_result_t *r);

/* 0, or -1 on bad input (sizes, centres not finite where valid). */
int sodnf_group_analyse(const sodnf_group_params_t *p, const sodnf_group_input_t *in, sodnf_group_result_t *r,
                  sodnf_group_band_fn band, void *user);

/* Circular q-quantiles (q[k] in [0,1]) of x[0..m) on a ring of n, after
 * unwrapping around their circular mean; linear interpolation between
 * order statistics. out[k] unwrapped (may leave [0, n)). scratch: m. */
void sodnf_group_circular_quantiles(const double *x, int m, double n, const double *q, int nq,
                              double *out, double *scratch);

/* Agreement of the formed groups with a partition of the populations
 * (crit[i] = criterion value of population i): the fraction of pairs of
 * non-ignored populations on which "same group" and "same value" agree
 * (1 when there is no pair). *exact: every population kept and every pair
 * agrees. */
double sodnf_group_agreement(const sodnf_group_result_t *r, const int *crit, int *exact);

#ifdef __cplusplus
}
#endif

#endif
