/*
 * Synthetic clustered vectors (prototypes and noisy samples) for the
 * engine's tests, benchmarks and regimes.
 */
#include "sodnf/offline/synth.h"

#include <math.h>

void sodnf_synth_prototypes(float *protos, int k, int n_obs, sodnf_rng_t *r)
{
    for (int c = 0; c < k * n_obs; c++)
        protos[c] = (float)sodnf_rng_normal(r);
    for (int i = 0; i < n_obs; i++) {
        double m = 0;
        for (int c = 0; c < k; c++)
            m += protos[c * n_obs + i];
        m /= k;
        for (int c = 0; c < k; c++)
            protos[c * n_obs + i] -= (float)m;
    }
    for (int c = 0; c < k; c++) {
        double n = 0;
        for (int i = 0; i < n_obs; i++)
            n += (double)protos[c * n_obs + i] * protos[c * n_obs + i];
        n = sqrt(n);
        for (int i = 0; i < n_obs; i++)
            protos[c * n_obs + i] = (float)(protos[c * n_obs + i] / n);
    }
}

void sodnf_synth_sample(const float *proto, int n_obs, double noise, sodnf_rng_t *r, float *out)
{
    double sd = noise / sqrt((double)n_obs);
    for (int i = 0; i < n_obs; i++)
        out[i] = (float)(proto[i] + sd * sodnf_rng_normal(r));
}

void sodnf_synth_shuffle(int *idx, int n, sodnf_rng_t *r)
{
    for (int i = n - 1; i > 0; i--) {
        int j = (int)sodnf_rng_below(r, (uint64_t)i + 1);
        int t = idx[i];
        idx[i] = idx[j];
        idx[j] = t;
    }
}
