/*
 * The engine's parameters: defaults, presets, validation and the keys of
 * the configuration.
 */
#include "sodnf/params.h"
#include "sodnf/hash.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define K(name, type, lo, hi, unit, doc) \
    {#name, type, offsetof(sodnf_params_t, name), lo, hi, unit, doc, NULL}

static const sodnf_config_key_t keys[] = {
    K(n_som, SODNF_CONFIG_INT, 8, 1 << 16, "neurons", "field neurons on the ring"),
    K(n_obs, SODNF_CONFIG_INT, 1, 1 << 20, "values", "input vector length (set from the vector layout)"),
    K(k_sigma_w, SODNF_CONFIG_DOUBLE, 1e-3, 1e6, "", "kernel width divisor: sigma_w = n_som / k_sigma_w"),
    K(A_w, SODNF_CONFIG_DOUBLE, 0, 1e6, "", "lateral excitation amplitude"),
    K(w_inhib, SODNF_CONFIG_DOUBLE, 0, 1e6, "", "global lateral inhibition"),
    K(tau_u, SODNF_CONFIG_DOUBLE, 1e-9, 1e9, "time units", "field time constant"),
    K(dt, SODNF_CONFIG_DOUBLE, 1e-9, 1e9, "time units", "Euler step"),
    K(r, SODNF_CONFIG_DOUBLE, -1e6, 1e6, "", "resting level of the field"),
    K(C_som, SODNF_CONFIG_DOUBLE, 0, 1e6, "", "gain of the weight-layer drive"),
    K(k_bp, SODNF_CONFIG_DOUBLE, 0, 1e6, "", "back-propagation gain"),
    K(tau_a, SODNF_CONFIG_DOUBLE, 1e-9, 1e12, "time units", "weight-layer time constant"),
    K(c_T, SODNF_CONFIG_INT, 1, 1 << 20, "steps", "Euler steps per presentation"),
    K(q, SODNF_CONFIG_DOUBLE, 0, 1e6, "per sqrt(time unit)", "field noise amplitude (0 = deterministic)"),
    K(l_min, SODNF_CONFIG_INT, 1, 1 << 16, "neurons", "shortest active region counted as a peak"),
    K(seed, SODNF_CONFIG_U64, 0, 0, "", "seed of initial weights and noise"),
    {"init", SODNF_CONFIG_ENUM, offsetof(sodnf_params_t, init), 0, 1, "",
     "initial weights: uniform (thesis) or gaussian (zero-mean, extension)", "uniform|gaussian"},
    K(anneal_sigma, SODNF_CONFIG_BOOL, 0, 1, "", "extension: anneal sigma_w from wider"),
    K(anneal_sigma_start, SODNF_CONFIG_DOUBLE, 1, 1e3, "", "initial sigma_w factor when annealing"),
    K(anneal_lr, SODNF_CONFIG_BOOL, 0, 1, "", "extension: anneal the learning rate from faster"),
    K(anneal_lr_start, SODNF_CONFIG_DOUBLE, 1, 1e3, "", "initial learning-rate factor when annealing"),
    K(T_anneal, SODNF_CONFIG_INT, 0, 1 << 30, "presentations", "length of both annealing schedules"),
    {"engine", SODNF_CONFIG_ENUM, offsetof(sodnf_params_t, engine), 0, 2, "",
     "how a step is computed: direct (reads the weights), gram (Gram space) or auto (gram when 4 n_obs >= n_som); the same model",
     "direct|gram|auto"},
    K(gram_refresh, SODNF_CONFIG_INT, 1, 1 << 30, "presentations",
      "gram engine: presentations between exact refreshes of G = a^T a"),
    K(use_anneal, SODNF_CONFIG_DOUBLE, 0, 1e9, "uses",
      "extension: anneal each neuron's learning rate by its own use over this many uses, not by the global "
      "clock (0 = off; needs anneal_lr)"),
    K(recruit, SODNF_CONFIG_DOUBLE, 0, 10, "",
      "extension: drive towards neurons little used, x C_som, so that novel inputs recruit them (0 = off; "
      "needs use_anneal)"),
};

const sodnf_config_key_t *sodnf_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_params_default(sodnf_params_t *p)
{
    /* chosen on MSR Action3D and UTKinect (docs/results.md): the measured
     * single-peak field with the three extensions on, a weaker
     * back-propagation and a ring of 2048 neurons group best there */
    sodnf_params_faithful(p);
    /* a longer ring with a peak of about the same width in neurons holds more places
     * (MSR's 16 actions need more than 600 neurons give: results.md) */
    p->n_som = 2048;
    p->k_sigma_w = 65;
    p->k_bp = 0.5;
    p->init = SODNF_INIT_GAUSSIAN;
    p->anneal_sigma = 1;
    p->anneal_lr = 1;
    p->T_anneal = 300;
}

void sodnf_params_faithful(sodnf_params_t *p)
{
    memset(p, 0, sizeof *p);
    p->n_som = 600;
    p->n_obs = 150;
    p->k_sigma_w = 26;
    p->A_w = 1.5;
    p->w_inhib = 0.92;
    p->tau_u = 2.2;
    p->dt = 0.5;
    p->r = -0.42;
    p->C_som = 15;
    p->k_bp = 0.7;
    p->tau_a = 3600;
    p->c_T = 60;
    p->q = 0;
    p->l_min = 3;
    p->seed = 1;
    p->init = SODNF_INIT_UNIFORM;
    p->anneal_sigma = 0;
    p->anneal_sigma_start = 3;
    p->anneal_lr = 0;
    p->anneal_lr_start = 4;
    p->T_anneal = 0;
    /* the same model either way (eval-engines); which is faster depends on
     * the sizes (docs/performance.md) */
    p->engine = SODNF_ENGINE_AUTO;
    p->gram_refresh = 1000;
}

void sodnf_params_thesis(sodnf_params_t *p)
{
    sodnf_params_faithful(p);
    p->k_sigma_w = 12; /* sigma_w 50 at n_som 600 */
    p->A_w = 0.5;
    p->w_inhib = 0.3;
    p->tau_u = 10;
    p->dt = 1;
    p->r = -0.4;
    p->C_som = 15;
    p->k_bp = 1;
    p->tau_a = 600;
    p->c_T = 30;
}

int sodnf_engine_resolve(int engine, int n_obs, int n_som)
{
    if (engine != SODNF_ENGINE_AUTO)
        return engine;
    /* measured on MSR Action3D's vectors (n_obs 150): gram 1.4x faster at
     * 600 neurons, direct 1.7x at 1024 and 3.5x at 2048; on the thesis's
     * 600 x 700 gram 3-5x faster */
    return 4 * (long)n_obs >= n_som ? SODNF_ENGINE_GRAM : SODNF_ENGINE_DIRECT;
}

int sodnf_params_preset(sodnf_params_t *p, const char *name)
{
    if (strcmp(name, "default") == 0)
        sodnf_params_default(p);
    else if (strcmp(name, "faithful") == 0)
        sodnf_params_faithful(p);
    else if (strcmp(name, "thesis") == 0)
        sodnf_params_thesis(p);
    else
        return -1;
    return 0;
}

int sodnf_params_validate(const sodnf_params_t *p, char *err, size_t errlen)
{
    if (sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen) < 0)
        return -1;
    if (p->l_min > p->n_som) {
        snprintf(err, errlen, "l_min: %d is longer than the field (n_som %d)", p->l_min, p->n_som);
        return -1;
    }
    /* Explicit Euler on -u/tau_u overshoots and oscillates for dt > tau_u. */
    if (p->dt > p->tau_u) {
        snprintf(err, errlen, "dt: %g exceeds tau_u %g, the Euler step would be unstable", p->dt,
                 p->tau_u);
        return -1;
    }
    if (p->dt > p->tau_a) {
        snprintf(err, errlen, "dt: %g exceeds tau_a %g, the weight update would overshoot",
                 p->dt, p->tau_a);
        return -1;
    }
    if (p->init != SODNF_INIT_UNIFORM && p->init != SODNF_INIT_GAUSSIAN) {
        snprintf(err, errlen, "init: %d is not a known initialisation", p->init);
        return -1;
    }
    if ((p->anneal_sigma || p->anneal_lr) && p->T_anneal <= 0) {
        snprintf(err, errlen, "T_anneal: must be > 0 when anneal_sigma or anneal_lr is on");
        return -1;
    }
    if (p->use_anneal > 0 && !p->anneal_lr) {
        snprintf(err, errlen, "use_anneal: needs anneal_lr 1 (it runs the learning-rate schedule on each "
                              "neuron's use)");
        return -1;
    }
    if (p->recruit > 0 && !(p->use_anneal > 0)) {
        snprintf(err, errlen, "recruit: needs use_anneal > 0 (a neuron's use says how fresh it is)");
        return -1;
    }
    if (p->anneal_lr && p->dt * p->anneal_lr_start > p->tau_a) {
        snprintf(err, errlen, "anneal_lr_start: %g x dt exceeds tau_a, the update would overshoot",
                 p->anneal_lr_start);
        return -1;
    }
    return 0;
}

uint64_t sodnf_params_hash(const sodnf_params_t *p)
{
    /* Hash the printed values, not the struct bytes: padding is not stable. */
    uint64_t h = SODNF_FNV_INIT;
    char buf[SODNF_CONFIG_STRING_MAX + 32];
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        /* a key added later is hashed only when on: the states saved
         * before it existed mean the same as its off value */
        if ((strcmp(keys[i].name, "use_anneal") == 0 && p->use_anneal == 0) ||
            (strcmp(keys[i].name, "recruit") == 0 && p->recruit == 0))
            continue;
        sodnf_config_format(&keys[i], p, buf, sizeof buf);
        h = sodnf_fnv1a(h, keys[i].name, strlen(keys[i].name));
        h = sodnf_fnv1a(h, "=", 1);
        h = sodnf_fnv1a(h, buf, strlen(buf));
        h = sodnf_fnv1a(h, "\n", 1);
    }
    return h;
}
