#ifndef SODNF_OFFLINE_ONLINE_H
#define SODNF_OFFLINE_ONLINE_H
/*
 * Learners that grow or move as the data come, the baselines of open-ended
 * learning (make eval-openended, sodnf-group --baseline gwr,okmeans): a
 * Grow When Required network (Marsland, Shapiro and Nehmzow 2002) and
 * MacQueen's online k-means with a fixed k. Both see each row once, in
 * order, normalised to unit length (a zero or non-finite row is skipped:
 * winner -1), and write for each row the unit that won it at its
 * presentation, before the update (the response as it happened, as the
 * field's centroid is). Deterministic: no seed is needed.
 */
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int max_nodes;     /* nodes ever made (ids are never reused) */
    double activity;   /* a_T: a node is added when exp(-|x - w_best|) is below it ... */
    double firing;     /* h_T: ... and the best node's firing counter is below this */
    double eps_b, eps_n; /* learning rates of the best node and its neighbours */
    double tau_b, tau_n; /* habituation rates of the same */
    int max_age;       /* an edge older than this (in the best node's wins) goes */
} sodnf_gwr_params_t;

/* Marsland's rates and habituation, a_T 0.6 (chosen on MSR Action3D and
 * UTKinect: docs/results.md), at most max_nodes nodes. */
void sodnf_gwr_params_default(sodnf_gwr_params_t *p, int max_nodes);

/* Runs the network over the n rows of x (dim values each). winner: n ids;
 * weights (optional): max_nodes x dim floats, each node's weights at the
 * end (or when it was removed); *nodes: how many were made. 0, or -1 with
 * the reason in err (bad sizes or parameters, no memory). */
int sodnf_gwr_run(const sodnf_gwr_params_t *p, const float *x, int n, int dim, int *winner, float *weights,
                  int *nodes, char *err, size_t errlen);

/* Online k-means: the first k usable rows are the centres, then each row
 * goes to the centre of the largest cosine, which moves to the running
 * mean of its rows. winner: n centre indices (0..k-1, or -1). 0 or -1. */
int sodnf_okmeans_run(const float *x, int n, int dim, int k, int *winner, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
