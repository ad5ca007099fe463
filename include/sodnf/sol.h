#ifndef SODNF_SOL_H
#define SODNF_SOL_H
/*
 * The Self-Organizing Layer (docs/model.md §5, thesis 2.13-2.20, 3.1, 3.7, 3.8):
 * weights a (n_obs x n_som), one unit-L2-norm column per field neuron.
 *
 * Storage is float32, column-major (each neuron's weights contiguous), each
 * column padded with zeros to a multiple of 16 floats and 64-byte aligned:
 * the product over all columns then streams the matrix once, and the
 * products over active columns touch only those columns.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sodnf_sol sodnf_sol_t;

/* Returns NULL on bad sizes or no memory. Weights start at zero: call an
 * init function. */
sodnf_sol_t *sodnf_sol_create(int n_obs, int n_som);
void sodnf_sol_destroy(sodnf_sol_t *s);

int sodnf_sol_n_obs(const sodnf_sol_t *s);
int sodnf_sol_n_som(const sodnf_sol_t *s);
/* Floats between consecutive columns (n_obs rounded up to 16). */
size_t sodnf_sol_stride(const sodnf_sol_t *s);

/* Seeded uniform positive weights in [0, 1), columns normalised (thesis). */
void sodnf_sol_init_uniform(sodnf_sol_t *s, sodnf_rng_t *rng);
/* Seeded zero-mean Gaussian weights, columns normalised (extension). */
void sodnf_sol_init_gaussian(sodnf_sol_t *s, sodnf_rng_t *rng);

/* Column j: n_obs floats (read-only view). */
const float *sodnf_sol_column(const sodnf_sol_t *s, int j);
/* Copy all weights out or in as a[i + j*n_obs] (unpadded, column-major).
 * sodnf_sol_set_weights renormalises nothing: it restores exactly. */
void sodnf_sol_get_weights(const sodnf_sol_t *s, float *out);
void sodnf_sol_set_weights(sodnf_sol_t *s, const float *in);

/*
 * One step of the layer, on the weights at the start of the step:
 *   c  = sum over active j of up[j] a_j          (2.20)
 *   c^ = c / ||c||, or 0 when ||c|| = 0
 *   z  = qhat - k_bp c^                          (3.1)
 *   s' = C_som a^T z,  s = s' - mean(s')         (3.7, 3.8)   -> s_out
 * then, if eta > 0, the Hebbian update of the active columns:
 *   a_j += eta up[j] qhat, renormalised to unit length (2.13, 2.14).
 * eta = dt / tau_a (times a schedule). A column that the update cancels
 * exactly becomes qhat's direction.
 * qhat: n_obs floats, zero padded to sodnf_sol_stride(). up: [u]+ per neuron;
 * active: the n_active ascending indices where up > 0. s_out: n_som values.
 */
void sodnf_sol_step(sodnf_sol_t *s, const float *qhat, const double *up, const int *active, int n_active,
              double k_bp, double C_som, double eta, double *s_out);

/* Per-neuron factors of the learning rate (n_som values, read by every
 * later step of both engines: h = eta up[j] rate[j]); NULL (the start)
 * means 1 for all. Not copied: the caller keeps them alive and may change
 * them between presentations (sodnf.c's use_anneal). */
void sodnf_sol_set_rates(sodnf_sol_t *s, const double *rate);

/* The last z computed by sodnf_sol_step (sodnf_sol_stride floats), for tests. */
const float *sodnf_sol_last_z(const sodnf_sol_t *s);

/*
 * The presentation in Gram space: the same step as sodnf_sol_step, exactly
 * in real arithmetic, without reading the weights. Within a presentation
 * the input q is fixed and the Hebbian update keeps every column in the
 * span of its start value a0_j and q, so column j is gam_j a0_j + del_j q
 * and everything a step needs follows from G = a0^T a0 (kept across
 * presentations, double) and p0 = a0^T q (one read of the weights per
 * presentation). A step costs O(n_active x n_som), independent of n_obs.
 *
 * sodnf_sol_gram_enable allocates G and its buffers (once, at create; -1 on
 * no memory or refresh_every < 1). Per presentation: _begin (p0, and a
 * slice of the exact refresh G = a^T a: rows from where the last slice
 * ended, about 1/refresh_every of the pairs, so every pair is refreshed
 * once every refresh_every presentations and no presentation pays for a
 * whole refresh), c_T x _step (arguments and s_out as sodnf_sol_step),
 * _end (the touched columns written back, G brought up to date). Changing
 * the weights otherwise (init, set_weights) makes G stale: rebuild it at
 * once with _build (create and checkpoint loads do), or the next _begin
 * does it.
 */
int sodnf_sol_gram_enable(sodnf_sol_t *s, int refresh_every);
void sodnf_sol_gram_begin(sodnf_sol_t *s, const float *qhat);
void sodnf_sol_gram_step(sodnf_sol_t *s, const double *up, const int *active, int n_active, double k_bp,
                         double C_som, double eta, double *s_out);
void sodnf_sol_gram_end(sodnf_sol_t *s, const float *qhat);
/* Refresh now; returns max |G - a^T a| it corrected (0 if G was stale). */
double sodnf_sol_gram_refresh(sodnf_sol_t *s);
/* Refresh if a presentation changed G since the last refresh (see
 * sodnf_resync). */
void sodnf_sol_gram_resync(sodnf_sol_t *s);
/* Build G now if it is stale (a whole refresh; nothing otherwise). */
void sodnf_sol_gram_build(sodnf_sol_t *s);
/* G and the refresh's place, for checkpoints, so that a resumed run goes
 * on with the very G the saving run had (no refresh at a save): size 0
 * when there is none (direct engine, or stale); check refuses a state of
 * another size, out-of-range counters or a non-finite entry (-1); set
 * checks, then copies (-1 and nothing changed on a bad state). */
size_t sodnf_sol_gram_state_size(const sodnf_sol_t *s);
size_t sodnf_sol_gram_state_size_max(const sodnf_sol_t *s); /* 0 for the direct engine */
/* Keep the large buffers that learning writes (the weights, G and its
 * float copy) out of forked children (Linux MADV_DONTFORK; nothing
 * elsewhere), or put them back (on 0): a child that writes a snapshot
 * made before it forked then costs the parent no copy-on-write faults
 * while it runs. The child must not touch them. */
void sodnf_sol_keep_from_children(sodnf_sol_t *s, int on);
void sodnf_sol_gram_state_get(const sodnf_sol_t *s, unsigned char *out);
int sodnf_sol_gram_state_check(const sodnf_sol_t *s, const unsigned char *in, size_t len);
int sodnf_sol_gram_state_set(sodnf_sol_t *s, const unsigned char *in, size_t len);
/* The drift corrected by the last refresh and the largest so far, and the
 * number of refreshes (any may be NULL). */
void sodnf_sol_gram_stats(const sodnf_sol_t *s, double *last_drift, double *max_drift,
                          int64_t *refreshes);

/* For benchmarks: the sum of x[0..n) with the same vector kernels the
 * step uses (one streaming read: the floor a step is measured against),
 * and the name of the kernel variant dispatched on this CPU. */
double sodnf_sol_stream_sum(const float *x, size_t n);
const char *sodnf_sol_kernel_variant(void);

#ifdef __cplusplus
}
#endif

#endif
