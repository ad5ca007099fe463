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

#ifdef __cplusplus
}
#endif

#endif
