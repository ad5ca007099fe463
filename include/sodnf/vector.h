#ifndef SODNF_VECTOR_H
#define SODNF_VECTOR_H
/*
 * From a demonstration to the engine's input vector (SPEC 4).
 *
 * Each angle in the joint mask is resampled at M equally spaced points of
 * normalised time [0, 1] (time from the frames' utime, so dropped frames do
 * not distort it; invalid frames of an angle are skipped and its ends held
 * flat; the trajectory shifted by the multiple of 2 pi that puts its first
 * value in (-pi, pi]), giving raw (n_obs = angles used x M, angle-major: angle a's M
 * samples, then the next angle's).
 *
 * Scaling and centring: out = (raw - mean) / std_a, where std_a is the
 * standard deviation of angle a's values pooled over all resampled
 * vectors, and mean the running mean of the raw vectors (so the very first
 * vector becomes zero). Both statistics are "online" (updated with each
 * vector before it is scaled, deterministic for a given order) or "frozen"
 * (loaded from a statistics file, never updated: reproducible batch work).
 * Energy normalisation is the engine's (sodnf_present).
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/config.h"
#include "sodnf/segment.h"

typedef struct {
    int M;          /* samples per angle */
    int mask;       /* bit k: angle k (ARM_ALPHA..ARM_PSI) is used */
    double min_std; /* rad: smaller standard deviations count as this */
    int centre;     /* subtract the running mean (SPEC 4: on) */
    int scale;      /* divide by the per-angle standard deviation (on) */
} vector_params_t;

typedef enum {
    VECTOR_OK = 0,
    VECTOR_REJECT_FRAMES,     /* fewer than 2 frames, or utime not increasing */
    VECTOR_REJECT_UNOBSERVED, /* an angle of the mask is valid in no frame */
    VECTOR_REJECT_COUNT
} vector_reject_t;

typedef struct vector vector_t;

/* M 50, mask alpha|beta|eps (11), min_std 1e-3, centre and scale on. */
void vector_params_default(vector_params_t *p);
int vector_params_validate(const vector_params_t *p, char *err, size_t errlen);
const config_key_t *vector_params_keys(size_t *n);

vector_t *vector_create(const vector_params_t *p, char *err, size_t errlen);
void vector_destroy(vector_t *v);

int vector_n_obs(const vector_t *v);

/* Resample d into raw (n_obs doubles). Returns VECTOR_OK or a reject
 * reason; pure: no statistics change. */
int vector_resample(const vector_t *v, const segment_demo_t *d, double *raw);

/* The whole path: resample, update online statistics, scale and centre
 * into out (n_obs floats). Returns VECTOR_OK, or a reason with nothing
 * changed. */
int vector_build(vector_t *v, const segment_demo_t *d, float *out);

/* Statistics. count: vectors seen. */
int64_t vector_count(const vector_t *v);
/* std of angle k (of the mask) as used now (>= min_std); 1 before any data. */
double vector_std(const vector_t *v, int k);
const double *vector_mean(const vector_t *v); /* n_obs */
int vector_frozen(const vector_t *v);

/* Add raw (n_obs) to the online statistics. */
void vector_observe(vector_t *v, const double *raw);
/* out = (raw - mean) / std with the current statistics. */
void vector_apply(const vector_t *v, const double *raw, float *out);

/* Statistics file (docs in README): written from the current statistics;
 * loading one freezes them. Both return 0 or -1 with a message in err
 * (a file for other M or mask, or malformed, is refused). */
int vector_save_stats(const vector_t *v, const char *path, const char *source, char *err,
                      size_t errlen);
int vector_load_stats(vector_t *v, const char *path, char *err, size_t errlen);

/* The online state as doubles, for checkpoints: vector_state_len() values. */
size_t vector_state_len(const vector_t *v);
void vector_state_get(const vector_t *v, double *out);
int vector_state_set(vector_t *v, const double *in);

const char *vector_reject_name(int r);

#endif
