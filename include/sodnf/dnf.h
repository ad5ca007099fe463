#ifndef SODNF_DNF_H
#define SODNF_DNF_H
/*
 * The 1-D Amari field on a ring (SPEC 5, thesis 2.9-2.11):
 *
 *   tau_u du/dt = -u + (w (*) f(u)) + r + s + noise
 *   w(d) = A_w exp(-d^2 / (2 sigma_w^2)) - w_inhib,  d = circular distance
 *
 * The circular convolution uses FFTW (r2c/c2r plans made once, FFTW_ESTIMATE
 * so that the plan, and hence every result, is the same on every run). All
 * buffers are allocated by dnf_create; nothing after it allocates.
 */
#include "sodnf/params.h"
#include "sodnf/rng.h"

typedef struct dnf dnf_t;

/* Uses n_som, k_sigma_w, A_w, w_inhib, tau_u, dt, r, q of p (copied).
 * Returns NULL if p is invalid or memory runs out. */
dnf_t *dnf_create(const sodnf_params_t *p);
void dnf_destroy(dnf_t *d);

int dnf_size(const dnf_t *d);

/* Replace sigma_w (neurons, > 0) and recompute the kernel's transform in
 * the existing buffers. Returns 0, or -1 for a bad sigma. */
int dnf_set_sigma(dnf_t *d, double sigma_w);
double dnf_sigma(const dnf_t *d);

/* w(d) for d = 0..n-1 as stored (index i holds w(min(i, n - i))). */
const double *dnf_kernel(const dnf_t *d);

/* out = w (*) f, circular, length n. f and out may not alias. */
void dnf_convolve(dnf_t *d, const double *f, double *out);

/* u = r everywhere. */
void dnf_reset(dnf_t *d);

/* Activation u, length n: read-only view valid until the next step. */
const double *dnf_u(const dnf_t *d);
/* Overwrite u (length n), for tests and restoring state. */
void dnf_set_u(dnf_t *d, const double *u);

/* One explicit Euler(-Maruyama) step with input s (length n):
 *   u += dt/tau_u (-u + w (*) f(u) + r + s) + q sqrt(dt) N(0, 1).
 * Draws n normals from rng only when q > 0 (rng may be NULL then). */
void dnf_step(dnf_t *d, const double *s, rng_t *rng);

#endif
