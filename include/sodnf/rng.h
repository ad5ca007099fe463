#ifndef SODNF_RNG_H
#define SODNF_RNG_H
/*
 * Seeded pseudo-random numbers (xoshiro256**, seeded by splitmix64).
 * A plain value type so that its whole state can be checkpointed and
 * restored: the same seed always gives the same sequence on every machine.
 */
#include <stdint.h>

typedef struct {
    uint64_t s[4];
    int has_spare;   /* Box-Muller produces normals in pairs */
    double spare;
} rng_t;

void rng_seed(rng_t *r, uint64_t seed);
uint64_t rng_u64(rng_t *r);
/* Uniform in [0, 1) with 53 random bits. */
double rng_uniform(rng_t *r);
/* Standard normal N(0, 1). */
double rng_normal(rng_t *r);
/* Uniform integer in [0, n), n > 0, without modulo bias. */
uint64_t rng_below(rng_t *r, uint64_t n);

#endif
