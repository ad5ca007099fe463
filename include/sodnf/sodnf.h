#ifndef SODNF_SODNF_H
#define SODNF_SODNF_H
/*
 * The Self-Organizing Dynamic Neural Field: one SOL feeding one DNF layer,
 * presented one input vector at a time (docs/model.md §5, §6).
 *
 * sodnf_present: Q^ = Q / ||Q||; u reset to r; then c_T explicit Euler steps,
 * each evaluating every right-hand side on the state at the start of the
 * step and then updating u and the weights; then the centroid of the
 * active region. Everything is allocated by sodnf_create.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/centroid.h"
#include "sodnf/dnf.h"
#include "sodnf/params.h"
#include "sodnf/rng.h"
#include "sodnf/sol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sodnf sodnf_t;

/* Called after every Euler step of a presentation (step = 1..c_T) with the
 * new activation (n_som values), e.g. to publish field snapshots. */
typedef void (*sodnf_step_fn)(int step, const double *u, int n, void *user);

/* Validates and copies p, allocates everything, seeds the RNG with p->seed
 * and initialises the weights. NULL on failure with the reason in err. */
sodnf_t *sodnf_create(const sodnf_params_t *p, char *err, size_t errlen);
void sodnf_destroy(sodnf_t *s);

const sodnf_params_t *sodnf_get_params(const sodnf_t *s);

/* Present q (n_obs values, any scale: it is energy-normalised here; a zero
 * vector gives no input drive). Returns 0, or -1 without changing any state
 * if q holds a NaN or infinity. */
int sodnf_present(sodnf_t *s, const float *q, sodnf_peak_t *out);
/* The same presentation without learning (recognition): the field's
 * dynamics and centroid as sodnf_present would give them, but the weights,
 * the presentation count (the schedules) and the gram engine's G do not
 * change. The noise, if q > 0, still draws from the generator. */
int sodnf_recognise(sodnf_t *s, const float *q, sodnf_peak_t *out);

void sodnf_set_step_hook(sodnf_t *s, sodnf_step_fn fn, void *user);

/* Rebuild the state derived from the weights (the gram engine's G = a^T a,
 * exactly) as an engine given these weights would have it; nothing when
 * nothing was presented since the last rebuild, or with the direct
 * engine. Checkpoint saves call it so that a resumed run is bit-identical. */
void sodnf_resync(sodnf_t *s);

/* Presentations so far: this drives the annealing schedules. */
int64_t sodnf_presentations(const sodnf_t *s);
/* Restore the count (checkpoint load); the schedules follow it. */
void sodnf_set_presentations(sodnf_t *s, int64_t n);

/* sigma_w (neurons) and learning rate eta = dt/tau_a x schedule that the
 * next presentation will use (with use_anneal the schedule is each
 * neuron's, sodnf_use, and eta_for gives dt/tau_a). */
double sodnf_sigma_for(const sodnf_t *s, int64_t presentation);
double sodnf_eta_for(const sodnf_t *s, int64_t presentation);

/* use_anneal's state: each neuron's use so far (n_som values; NULL when
 * use_anneal is 0). _check: 0 if use (n values) is a state this engine can
 * take (use_anneal on, n = n_som, every value in 0..1e15), else -1; _set
 * checks, then copies and recomputes the rates (-1 and nothing changed). */
const double *sodnf_use(const sodnf_t *s);
int sodnf_use_check(const sodnf_t *s, const double *use, int n);
int sodnf_use_set(sodnf_t *s, const double *use, int n);

/* Learning that follows novelty (sodnf/novelty.h): the neurons active at
 * the end of the last presentation lose share (0..1) of their use, so
 * their use_anneal rate goes back towards the early one and decays again
 * as they are used. Returns how many neurons it turned back (0: none
 * active), or -1 without use_anneal or for a share outside 0..1. */
int sodnf_restart(sodnf_t *s, double share);

/* The parts, for checkpoints, tests and tools. Owned by s. */
sodnf_sol_t *sodnf_sol(sodnf_t *s);
sodnf_dnf_t *sodnf_dnf(sodnf_t *s);
sodnf_rng_t *sodnf_rng(sodnf_t *s);

#ifdef __cplusplus
}
#endif

#endif
