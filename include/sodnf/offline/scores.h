#ifndef SODNF_SCORES_H
#define SODNF_SCORES_H

#ifdef __cplusplus
extern "C" {
#endif
/*
 * Chance-corrected agreement of two clusterings of the same items, from
 * their contingency table: adjusted Rand index (Hubert & Arabie), normalised
 * mutual information (arithmetic-mean normalisation, as scikit-learn's
 * default) and purity. Labels are small non-negative integers.
 */

/* ka, kb: label ranges (a[i] < ka, b[i] < kb). Return the score; for a
 * degenerate input (n < 2, or both clusterings a single cluster) ARI and
 * NMI are 1 when the clusterings are identical, else 0. */
double sodnf_scores_ari(const int *a, const int *b, int n, int ka, int kb);
double sodnf_scores_nmi(const int *a, const int *b, int n, int ka, int kb);
/* purity of clustering c against truth t: sum over clusters of the
 * largest truth class, over n */
double sodnf_scores_purity(const int *c, const int *t, int n, int kc, int kt);

/* k-means of the angles on a ring of size n (points on the unit circle at
 * 2 pi x / n): k arcs, deterministic (k-means++ seeded by seed, restarts
 * runs, the lowest inertia kept). assign[i] in 0..k-1. Returns 0 or -1. */
int sodnf_scores_ring_kmeans(const double *x, int m, double n, int k, int restarts, unsigned long seed,
                       int *assign);

/* The field's places read from the centroids alone, without being told k:
 * the modes of a circular density of the positions x[0..m) on a ring of n
 * neurons (a Gaussian kernel of sd h neurons: tie h to the field's own
 * peak width); modes below min_frac of the highest are noise. Each position
 * joins its nearest place: assign[i] in 0..k-1, modes[0..k) the places'
 * positions (at most max_modes). Returns k (1 when the density is flat, 0
 * for no positions), or -1 without memory. */
int sodnf_scores_ring_modes(const double *x, int m, int n, double h, double min_frac, int *assign,
                            double *modes, int max_modes);

/* Area under the ROC curve of score for telling pos[i] = 1 from pos[i] =
 * 0 (higher score: more likely positive): the Mann-Whitney statistic, ties
 * counted half. Items with a NaN score are left out. NaN when either side
 * is empty; -1 without memory (never otherwise). */
double sodnf_scores_auroc(const double *score, const int *pos, int n);

#ifdef __cplusplus
}
#endif

#endif
