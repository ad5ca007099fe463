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
#include "sodnf/offline/novelty_baselines.h"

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

/* The analysis decides every pair of populations (npop^2 / 2 pairs, an
 * npop x npop table, npop stability bits per evaluation): past this many
 * it refuses rather than run for hours or exhaust memory. Labels and
 * places of real recordings are tens to hundreds. */
#define SODNF_GROUP_MAX_POPULATIONS 1024

/* 0, or -1: npop outside 1..SODNF_GROUP_MAX_POPULATIONS (errno
 * SODNF_ECONFIG), or out of memory (ENOMEM). */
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

/* ---- a trial scored against a criterion (src/offline/group_score.c) ----
 * Every readout of the field and every baseline, as one table: methods x
 * metrics, over the presentations [from, to) whose population has a
 * criterion value. */
enum {
    SODNF_SCORE_GROUPS,  /* the field's own groups (above), one cluster for invalid centroids */
    SODNF_SCORE_RING,    /* the ring cut into k arcs (k: the criterion's values) */
    SODNF_SCORE_KMEANS,  /* k-means on the vectors of the scored range (given k) */
    SODNF_SCORE_PLACES,  /* the k-free places: the modes of the centres' density */
    SODNF_SCORE_SOM,     /* a SOM ring of the field's size on every vector in order, cut into k arcs */
    SODNF_SCORE_ONLINE,  /* the daemon's own places, as published */
    SODNF_SCORE_GWR,     /* a GWR network on every vector in order, its winners in k groups */
    SODNF_SCORE_OKMEANS, /* online k-means with fixed k on every vector in order */
    SODNF_SCORE_METHODS
};
enum { SODNF_SCORE_ARI, SODNF_SCORE_NMI, SODNF_SCORE_PURITY, SODNF_SCORE_METRICS };

typedef struct {
    double v[SODNF_SCORE_METHODS][SODNF_SCORE_METRICS];
    int have[SODNF_SCORE_METHODS];  /* groups, ring and places always */
    int count[SODNF_SCORE_METHODS]; /* places found, online ids used, GWR nodes (0 for the rest) */
    double nn_ari, nn_accuracy;     /* the supervised ceiling: 1-NN leaving each subject out */
    int have_nn;
    double auroc_novelty, auroc_distance; /* labels outside `seen`: novelty, place distance */
    int have_auroc;
    double auroc_score;             /* ... the calibrated novelty_score (NaN: the table has none) */
    double novel_fa, novel_hit;     /* the novel flag's share among seen / unseen labels */
    int have_flag;
    double auroc_base[SODNF_NOVB_METHODS]; /* ... the baselines on the vectors (novelty_baselines.h) */
    int have_base;
} sodnf_group_scores_t;

/* k-means of n vectors of dim (k clusters, the best of `attempts`, seeded):
 * labels 0..k-1; 0, or -1. The tools give OpenCV's (the libraries do not
 * link it). */
typedef int (*sodnf_group_kmeans_fn)(const float *x, int n, int dim, int k, int attempts, unsigned long seed,
                                     int *labels);
typedef void (*sodnf_group_note_fn)(void *user, const char *msg);

enum { SODNF_BASELINE_KMEANS = 1, SODNF_BASELINE_SOM = 2, SODNF_BASELINE_GWR = 4, SODNF_BASELINE_OKMEANS = 8 };

struct sodnf_centroids;
typedef struct {
    const struct sodnf_centroids *c; /* the trial's centroid table */
    const float *x;       /* its vectors, c->n x dim, for the baselines and the ceiling (else NULL) */
    int dim;
    const char *const *labels; /* c->n labels, for seen and subjects */
    const int *pop;       /* c->n: each presentation's population, -1 none */
    const int *crit;      /* npop: each population's criterion value 0..nval-1, -1 not scored */
    int nval;
    const int *groups;    /* c->n: each presentation's field group (0..ngroups) */
    int ngroups;          /* their number, the one for invalid centroids included */
    long from, to;        /* the scored range */
    double places_width, places_floor; /* the k-free readout's kernel (x median peak) and floor */
    unsigned long seed;
    int baseline;         /* SODNF_BASELINE_* bits */
    double gwr_activity;  /* the GWR's a_T (0: its default) */
    const struct sodnf_labelmap *subjects; /* label -> subject for the ceiling, or NULL */
    const struct sodnf_labelmap *seen;     /* labels learnt from, for the AUROC, or NULL */
    sodnf_group_kmeans_fn kmeans;          /* NULL: no k-means baseline, no GWR grouping */
    const char *source;                    /* the vectors' file, named in notes */
    sodnf_group_note_fn note;              /* what failed, said (may be NULL) */
    void *user;
    /* the novelty baselines (with seen and x): the vectors learnt from,
     * n_train x dim, and their classes 0..n_train_class-1 (else NULL) */
    const float *train_x;
    const int *train_cls;
    int n_train, n_train_class;
} sodnf_group_score_input_t;

/* Score in against its criterion into out. Never fails: a baseline that
 * cannot run is left out (have 0) and said through note. */
void sodnf_group_score(const sodnf_group_score_input_t *in, sodnf_group_scores_t *out);
/* A method's name in tables ("groups", "ring", "kmeans", "places", "som",
 * "online", "gwr", "okmeans") and a metric's ("ari", "nmi", "purity"). */
const char *sodnf_group_method_name(int m);
const char *sodnf_group_metric_name(int k);

#ifdef __cplusplus
}
#endif

#endif
