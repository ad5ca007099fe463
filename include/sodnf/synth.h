#ifndef SODNF_SYNTH_H
#define SODNF_SYNTH_H
/*
 * Synthetic clustered input vectors: K prototypes with zero mean across
 * classes (so the set is centred, as SPEC 4 requires of real vectors), each
 * of unit length, and noisy samples around them. Used by the engine tests,
 * the benchmark and the engine-only demo.
 */
#include "sodnf/rng.h"

/* protos: k * n_obs floats, row per class. Gaussian directions, the class
 * mean subtracted, each row normalised. */
void synth_prototypes(float *protos, int k, int n_obs, rng_t *r);

/* out = proto + noise * N(0, 1/n_obs) per component (noise is relative to
 * the prototype's unit length). */
void synth_sample(const float *proto, int n_obs, double noise, rng_t *r, float *out);

/* Fisher-Yates shuffle of idx[0..n). */
void synth_shuffle(int *idx, int n, rng_t *r);

#endif
