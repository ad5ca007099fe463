/*
 * The seeded generator every random choice draws from (xoshiro256**,
 * Gaussian by Box-Muller): a run is its seed.
 */
#include "sodnf/rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void sodnf_rng_seed(sodnf_rng_t *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
    r->has_spare = 0;
    r->spare = 0.0;
}

uint64_t sodnf_rng_u64(sodnf_rng_t *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double sodnf_rng_uniform(sodnf_rng_t *r) { return (double)(sodnf_rng_u64(r) >> 11) * 0x1.0p-53; }

double sodnf_rng_normal(sodnf_rng_t *r)
{
    if (r->has_spare) {
        r->has_spare = 0;
        return r->spare;
    }
    double u1;
    do
        u1 = sodnf_rng_uniform(r);
    while (u1 <= 0.0);
    double u2 = sodnf_rng_uniform(r);
    double m = sqrt(-2.0 * log(u1));
    double a = 6.283185307179586 * u2;
    r->spare = m * sin(a);
    r->has_spare = 1;
    return m * cos(a);
}

uint64_t sodnf_rng_below(sodnf_rng_t *r, uint64_t n)
{
    uint64_t lim = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do
        x = sodnf_rng_u64(r);
    while (x >= lim);
    return x % n;
}
