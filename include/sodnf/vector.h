#ifndef SODNF_VECTOR_H
#define SODNF_VECTOR_H
/*
 * From a demonstration to the engine's input vector (docs/model.md §4).
 *
 * Each angle in the joint mask is resampled at M equally spaced points of
 * normalised time [0, 1] (or of a mix with normalised path length: path_share) (time from the frames' utime, so dropped frames do
 * not distort it; invalid frames of an angle are skipped and its ends held
 * flat; the trajectory shifted by the multiple of 2 pi that puts its first
 * value in (-pi, pi]), giving raw (n_obs = arms x angles used x M, angle-major: angle a's M
 * samples, then the next angle's; with two arms the right arm's angles, then the left's).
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

#ifdef __cplusplus
extern "C" {
#endif

enum { SODNF_VECTOR_ARM_OWN = 0, SODNF_VECTOR_ARM_SHARED = 1 };

typedef struct {
    int M;          /* samples per angle */
    int mask;       /* bit k: angle k (SODNF_ARM_ALPHA..SODNF_ARM_PSI) is used */
    double min_std; /* rad: smaller standard deviations count as this */
    int centre;     /* subtract the running mean (docs/model.md §4: on) */
    int scale;      /* divide by the per-angle standard deviation (on) */
    double path_share; /* 0..1: where the M samples lie, (1 - share) x
                        * normalised clock time + share x normalised path
                        * (0.75; 0: time alone) */
    double path_floor; /* rad: of each frame-to-frame step, this much is
                        * tracker jitter and not counted as path (0.02) */
    int arm_scale;     /* SODNF_VECTOR_ARM_OWN: each arm's angle divided by
                        * its own spread; _SHARED: by the angle's spread
                        * over both arms' values (side both only) */
    double arm_activity; /* side both: arm s's block times (path_s /
                        * max path)^arm_activity, path_s its resampled
                        * trajectory's length in this vector (0: off) */
    int arms;          /* arm slots of the frames: 1, or 2 (side both: the
                        * mask's angles of the right arm, then of the left);
                        * not a key: the pipeline sets it from the side */
} sodnf_vector_params_t;

/* The path is the distance travelled in the space of the used angles (rad,
 * Euclidean, summed over consecutive frames where both are valid, each
 * step less path_floor and never below 0), so with
 * share 1 a movement made slower in its middle gives the same vector; a
 * demonstration that does not move (less than 1e-6 rad in all) is placed
 * by time alone. */

typedef enum {
    SODNF_VECTOR_OK = 0,
    SODNF_VECTOR_REJECT_FRAMES,     /* fewer than 2 frames, or utime not increasing */
    SODNF_VECTOR_REJECT_UNOBSERVED, /* an angle of the mask is valid in no frame */
    SODNF_VECTOR_REJECT_COUNT
} sodnf_vector_reject_t;

typedef struct sodnf_vector sodnf_vector_t;

/* M 50, mask alpha|beta|eps (11), min_std 1e-3, centre and scale on. */
void sodnf_vector_params_default(sodnf_vector_params_t *p);
int sodnf_vector_params_validate(const sodnf_vector_params_t *p, char *err, size_t errlen);
const sodnf_config_key_t *sodnf_vector_params_keys(size_t *n);

sodnf_vector_t *sodnf_vector_create(const sodnf_vector_params_t *p, char *err, size_t errlen);
void sodnf_vector_destroy(sodnf_vector_t *v);

int sodnf_vector_n_obs(const sodnf_vector_t *v);
int sodnf_vector_m(const sodnf_vector_t *v); /* samples per block */

/* Resample d into raw (n_obs doubles). Returns SODNF_VECTOR_OK or a reject
 * reason; pure: no statistics change. With two arms, an arm seen in no
 * frame of d (the other seen whole) gives a block of NaN, which apply
 * turns into 0: the movement is read from the arm that was seen. */
int sodnf_vector_resample(const sodnf_vector_t *v, const sodnf_segment_demo_t *d, double *raw);

/* The whole path: resample, update online statistics, scale and centre
 * into out (n_obs floats). Returns SODNF_VECTOR_OK, or a reason with nothing
 * changed. */
int sodnf_vector_build(sodnf_vector_t *v, const sodnf_segment_demo_t *d, float *out);

/* Statistics. count: vectors seen. */
int64_t sodnf_vector_count(const sodnf_vector_t *v);
/* std of angle k (of the mask) as used now (>= min_std); 1 before any data. */
double sodnf_vector_std(const sodnf_vector_t *v, int k);
const double *sodnf_vector_mean(const sodnf_vector_t *v); /* n_obs */
int sodnf_vector_frozen(const sodnf_vector_t *v);

/* 1 if raw (n_obs) is a vector this layout can hold: every value finite,
 * except, with two arms, one arm's block all NaN (that arm was not seen);
 * else 0. */
int sodnf_vector_raw_valid(const sodnf_vector_t *v, const double *raw);

/* Add raw (n_obs) to the online statistics (an arm's NaN block adds
 * nothing to that arm's). */
void sodnf_vector_observe(sodnf_vector_t *v, const double *raw);
/* out = (raw - mean) / std with the current statistics (times each arm's
 * activity weight). */
void sodnf_vector_apply(const sodnf_vector_t *v, const double *raw, float *out);
/* A partial demonstration read as the first `share` (0..1] of a whole
 * one: raw is its own resampling (sodnf_vector_resample: the prefix over
 * M samples); sample m of each block is centred on the mean at m x share
 * of the way (linear between the mean's samples) and scaled as apply
 * scales. share 1 is apply. Nothing changes, nothing is allocated. */
void sodnf_vector_apply_prefix(const sodnf_vector_t *v, const double *raw, double share, float *out);
/* The arms' activity weights of raw (all 1 with one arm or arm_activity 0). */
void sodnf_vector_arm_weights(const sodnf_vector_t *v, const double *raw, double w[SODNF_ARM_MAX_ARMS]);

/* Statistics file (docs/programs.md, sodnf-angles): written from the current statistics;
 * loading one freezes them. Both return 0 or -1 with a message in err
 * (a file for other M or mask, or malformed, is refused). */
int sodnf_vector_save_stats(const sodnf_vector_t *v, const char *path, const char *source, char *err,
                      size_t errlen);
int sodnf_vector_load_stats(sodnf_vector_t *v, const char *path, char *err, size_t errlen);

/* The online state as doubles, for checkpoints: sodnf_vector_state_len() values. */
size_t sodnf_vector_state_len(const sodnf_vector_t *v);
void sodnf_vector_state_get(const sodnf_vector_t *v, double *out);
int sodnf_vector_state_set(sodnf_vector_t *v, const double *in);

const char *sodnf_vector_reject_name(int r);

#ifdef __cplusplus
}
#endif

#endif
