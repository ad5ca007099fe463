#ifndef SODNF_RNG_H
#define SODNF_RNG_H
/*
 * Seeded pseudo-random numbers (xoshiro256**, seeded by splitmix64).
 * A plain value type so that its whole state can be checkpointed and
 * restored: the same seed always gives the same sequence on every machine.
 */
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint64_t s[4];
    int has_spare;   /* Box-Muller produces normals in pairs */
    double spare;
} sodnf_rng_t;

void sodnf_rng_seed(sodnf_rng_t *r, uint64_t seed);
uint64_t sodnf_rng_u64(sodnf_rng_t *r);
/* Uniform in [0, 1) with 53 random bits. */
double sodnf_rng_uniform(sodnf_rng_t *r);
/* Standard normal N(0, 1). */
double sodnf_rng_normal(sodnf_rng_t *r);
/* Uniform integer in [0, n), n > 0, without modulo bias. */
uint64_t sodnf_rng_below(sodnf_rng_t *r, uint64_t n);

#ifdef __cplusplus
}
#endif

#endif
