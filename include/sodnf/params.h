#ifndef SODNF_PARAMS_H
#define SODNF_PARAMS_H
/*
 * Engine parameters of the SODNF (docs/model.md §5). Time is in the model's own time
 * units (tau_u, tau_a, dt share them); positions and widths are in neurons.
 * The struct is copied at create: changing it afterwards has no effect.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { SODNF_INIT_UNIFORM = 0, SODNF_INIT_GAUSSIAN = 1 } sodnf_init_t;
/* How a presentation is computed: the same model either way. AUTO picks
 * at create, by size: gram when 4 n_obs >= n_som (there the weights are the
 * larger read), direct otherwise (the rows of G a step reads, and their
 * write-back, outweigh the weights: docs/performance.md). */
typedef enum { SODNF_ENGINE_DIRECT = 0, SODNF_ENGINE_GRAM = 1, SODNF_ENGINE_AUTO = 2 } sodnf_engine_t;

/* The engine AUTO stands for at these sizes (any other value is returned). */
int sodnf_engine_resolve(int engine, int n_obs, int n_som);

typedef struct {
    int n_som;          /* field neurons on the ring */
    int n_obs;          /* input vector length (angles used x M) */
    double k_sigma_w;   /* sigma_w = n_som / k_sigma_w, neurons (4.1) */
    double A_w;         /* kernel amplitude (2.11) */
    double w_inhib;     /* global inhibition (2.11) */
    double tau_u;       /* field time constant, time units */
    double dt;          /* Euler step, time units */
    double r;           /* resting level */
    double C_som;       /* gain of the SOL->DNFL drive (3.7) */
    double k_bp;        /* back-propagation gain (3.1) */
    double tau_a;       /* SOL time constant, time units (2.13) */
    int c_T;            /* Euler steps per presentation, Tp = c_T dt (4.2) */
    double q;           /* noise amplitude, per sqrt(time unit) */
    int l_min;          /* shortest active region that is a valid peak, neurons */
    uint64_t seed;      /* seeds initial weights and noise */
    int init;           /* sodnf_init_t; GAUSSIAN is an extension */
    int anneal_sigma;   /* extension: sigma_w from anneal_sigma_start x wider */
    double anneal_sigma_start;
    int anneal_lr;      /* extension: 1/tau_a from anneal_lr_start x faster */
    double anneal_lr_start;
    int T_anneal;       /* presentations over which both anneal, geometric */
    int engine;         /* sodnf_engine_t: direct (reads the weights every step),
                         * gram (the step in Gram space; docs/performance.md)
                         * or auto (the default: the faster for the sizes) */
    int gram_refresh;   /* presentations between exact refreshes of G = a^T a */
    /* extension (docs/model.md §5b): each neuron's learning rate follows
     * the anneal_lr schedule on its own clock, its use (the presentations
     * it was active in at the end, each weighted by its share of the
     * peak's height), over use_anneal uses, instead of the global clock;
     * 0 = off (the faithful and thesis presets). Needs anneal_lr. */
    double use_anneal;
    /* extension (docs/model.md §5b): novel inputs recruit fresh neurons.
     * Every step adds C_som x recruit x (f_j - mean f) to the drive, f_j
     * = 1 - use_j / use_anneal clipped to 0..1 (1: never used, 0: worn): a
     * familiar input still drives its worn place hardest, one that
     * matches nothing well lands where nothing was learnt. 0 = off; needs
     * use_anneal. */
    double recruit;
} sodnf_params_t;

/* The defaults: the measured single-peak field (docs/model.md §5) with the three
 * opt-in extensions on (zero-mean Gaussian initial weights, sigma_w and the
 * learning rate annealed over the first 300 presentations) and k_bp 0.5,
 * which group best on the real recordings (docs/results.md). n_obs is left
 * at 150 (3 angles x M 50); callers set it from their vectors. */
void sodnf_params_default(sodnf_params_t *p);

/* The faithful model: the same field, extensions off, k_bp 0.7 (docs/model.md §5's
 * measured single-peak set as it stands). */
void sodnf_params_faithful(sodnf_params_t *p);

/* The thesis's Table 4.1 values with the field parameters of the
 * independent thesis-like measurement (docs/parameters.md). */
void sodnf_params_thesis(sodnf_params_t *p);

/* Fill p from a preset name: "default", "faithful" or "thesis". 0 or -1. */
int sodnf_params_preset(sodnf_params_t *p, const char *name);

/* 0 if every value is possible, else -1 with a message naming the
 * parameter in err. */
int sodnf_params_validate(const sodnf_params_t *p, char *err, size_t errlen);

/* The key table for config files and command lines. */
const sodnf_config_key_t *sodnf_params_keys(size_t *n);

/* Stable 64-bit hash (FNV-1a) of every parameter that changes the state's
 * meaning, for checkpoint headers. */
uint64_t sodnf_params_hash(const sodnf_params_t *p);

#ifdef __cplusplus
}
#endif

#endif
