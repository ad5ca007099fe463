#ifndef SODNF_DNF_H
#define SODNF_DNF_H
/*
 * The 1-D Amari field on a ring (docs/model.md §5, thesis 2.9-2.11):
 *
 *   tau_u du/dt = -u + (w (*) f(u)) + r + s + noise
 *   w(d) = A_w exp(-d^2 / (2 sigma_w^2)) - w_inhib,  d = circular distance
 *
 * The circular convolution uses FFTW (r2c/c2r plans made once, FFTW_ESTIMATE
 * so that the plan, and hence every result, is the same on every run). All
 * buffers are allocated by sodnf_dnf_create; nothing after it allocates.
 */
#include "sodnf/params.h"
#include "sodnf/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sodnf_dnf sodnf_dnf_t;

/* Uses n_som, k_sigma_w, A_w, w_inhib, tau_u, dt, r, q of p (copied).
 * Returns NULL if p is invalid or memory runs out. */
sodnf_dnf_t *sodnf_dnf_create(const sodnf_params_t *p);
void sodnf_dnf_destroy(sodnf_dnf_t *d);

int sodnf_dnf_size(const sodnf_dnf_t *d);

/* Replace sigma_w (neurons, > 0) and recompute the kernel's transform in
 * the existing buffers. Returns 0, or -1 for a bad sigma. */
int sodnf_dnf_set_sigma(sodnf_dnf_t *d, double sigma_w);
double sodnf_dnf_sigma(const sodnf_dnf_t *d);

/* w(d) for d = 0..n-1 as stored (index i holds w(min(i, n - i))). */
const double *sodnf_dnf_kernel(const sodnf_dnf_t *d);

/* out = w (*) f, circular, length n. f and out may not alias. */
void sodnf_dnf_convolve(sodnf_dnf_t *d, const double *f, double *out);

/* u = r everywhere. */
void sodnf_dnf_reset(sodnf_dnf_t *d);

/* Activation u, length n: read-only view valid until the next step. */
const double *sodnf_dnf_u(const sodnf_dnf_t *d);
/* Overwrite u (length n), for tests and restoring state. */
void sodnf_dnf_set_u(sodnf_dnf_t *d, const double *u);

/* One explicit Euler(-Maruyama) step with input s (length n):
 *   u += dt/tau_u (-u + w (*) f(u) + r + s) + q sqrt(dt) N(0, 1).
 * Draws n normals from rng only when q > 0 (rng may be NULL then). */
void sodnf_dnf_step(sodnf_dnf_t *d, const double *s, sodnf_rng_t *rng);

#ifdef __cplusplus
}
#endif

#endif
