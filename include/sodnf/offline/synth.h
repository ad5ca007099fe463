#ifndef SODNF_SYNTH_H
#define SODNF_SYNTH_H
/*
 * Synthetic clustered input vectors: K prototypes with zero mean across
 * classes (so the set is centred, as docs/model.md §4 requires of real vectors), each
 * of unit length, and noisy samples around them. Used by the engine tests,
 * the benchmark and the engine-only demo.
 */
#include "sodnf/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/* protos: k * n_obs floats, row per class. Gaussian directions, the class
 * mean subtracted, each row normalised. */
void sodnf_synth_prototypes(float *protos, int k, int n_obs, sodnf_rng_t *r);

/* out = proto + noise * N(0, 1/n_obs) per component (noise is relative to
 * the prototype's unit length). */
void sodnf_synth_sample(const float *proto, int n_obs, double noise, sodnf_rng_t *r, float *out);

/* Fisher-Yates shuffle of idx[0..n). */
void sodnf_synth_shuffle(int *idx, int n, sodnf_rng_t *r);

#ifdef __cplusplus
}
#endif

#endif
