#ifndef SODNF_OFFLINE_NOVELTY_BASELINES_H
#define SODNF_OFFLINE_NOVELTY_BASELINES_H
/*
 * What the field's novelty is measured against (make eval-novelty): four
 * detectors of inputs unlike the training set, on the same vectors, each
 * made unit length first (the field's own input is q / |q|):
 *   nn1          1 - the largest cosine to a training vector;
 *   nn5          1 - the mean of the five largest (all of them when fewer);
 *   class_mean   1 - the largest cosine to a training class's mean direction;
 *   mahalanobis  the smallest squared Mahalanobis distance to a class mean
 *                under one covariance shared by the classes (within-class
 *                scatter, shrunk towards a multiple of the identity by
 *                Ledoit and Wolf's rule, so that it inverts with fewer
 *                vectors than dimensions): the class-conditional Gaussian
 *                detector, a Gaussian mixture with one component per class.
 * Higher is newer for all four.
 */
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { SODNF_NOVB_NN1, SODNF_NOVB_NN5, SODNF_NOVB_CLASS_MEAN, SODNF_NOVB_MAHALANOBIS, SODNF_NOVB_METHODS };

/* "nn1", "nn5", "class_mean", "mahalanobis"; NULL out of range. */
const char *sodnf_novb_name(int m);

/* train: n_train x dim (row-major), cls[i] in 0..n_class-1 its class;
 * test: n_test x dim. score[m] (n_test each, the caller's) gets every
 * method's score of every test vector. Returns 0, or -1 with the reason
 * in err (no training vector, a class out of range, out of memory, or a
 * training set with no spread at all); on -1 the scores are not set. */
int sodnf_novelty_baselines(const float *train, const int *cls, int n_train, int n_class, const float *test,
                            int n_test, int dim, double *const score[SODNF_NOVB_METHODS], char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
