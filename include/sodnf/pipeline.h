#ifndef SODNF_PIPELINE_H
#define SODNF_PIPELINE_H
/*
 * The one path of a skeleton frame (docs/architecture.md): body selection ->
 * arm angles -> segmentation -> input vector -> engine -> centroid. The
 * daemon, log replay and the tools all feed it, so none of them can drift
 * from the others. No LCM in here: callers decode messages into
 * sodnf_joints_frame_t and markers into (event, label).
 *
 * Multiple bodies in view: one body is followed. It stays followed until
 * no accepted frame of it came for body_timeout seconds (of the frames'
 * own time; frames of it that arrive out of order or twice are still its
 * frames and never hand the follow to another); only then does another
 * take over, by policy:
 *   first   the first other body with a frame after that;
 *   nearest of the bodies seen within the last body_timeout, the one
 *           nearest to the camera (its spine), on its next frame;
 *   id      only the body with body_id == follow_id, whenever it is there.
 * A clock that jumps back by more than body_timeout (a new recording) also
 * frees the follow.
 * Re-identification (not with follow = id): a tracker that loses the one
 * person in view and finds them again gives them a new id. A frame of a
 * body not seen within body_timeout, after the followed body has been
 * silent for reid_gap and with no third body seen within body_timeout, is
 * that person: it is followed at once, the arm's continuity and the open
 * demonstration kept (the segmenter goes on with the person's first id),
 * counted as reidentified, not as a lost body.
 * Frames of other bodies are counted (other_body) and otherwise ignored.
 */
#include <stdint.h>

#include "sodnf/arm.h"
#include "sodnf/centroid.h"
#include "sodnf/config.h"
#include "sodnf/params.h"
#include "sodnf/novelty.h"
#include "sodnf/places.h"
#include "sodnf/predict.h"
#include "sodnf/segment.h"
#include "sodnf/sodnf.h"
#include "sodnf/vector.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { SODNF_FOLLOW_FIRST = 0, SODNF_FOLLOW_NEAREST = 1, SODNF_FOLLOW_ID = 2 };

typedef struct {
    int follow;          /* FOLLOW_* */
    uint64_t follow_id;  /* body id for SODNF_FOLLOW_ID */
    double body_timeout; /* s */
    int learn;           /* 0: angles, segments and vectors only (no engine) */
    int adapt;           /* 0: recognise only: present and read out (place,
                          * novelty), but the weights, the schedules, the
                          * vector statistics and the places do not change */
    double reid_gap;     /* s: a new body id, after the followed body has been
                          * silent this long and with nobody else seen within
                          * body_timeout, is the same person found again by
                          * the tracker (0: never) */
    double predict_every; /* s of the open demonstration between partial
                          * reads (sodnf/predict.h; 0: none) */
    double places_join;  /* cosine: places whose weight columns are this
                          * alike are one type, published under its oldest
                          * place's id (sodnf/types.h; 0: none joined) */
    double vector_share; /* (0, 1]: the first share of each demonstration's
                          * duration its vector is made of (analysis: what a
                          * prediction at that share sees; 1: all of it) */
} sodnf_pipeline_opts_t;

typedef struct {
    sodnf_pipeline_opts_t opts;
    sodnf_arm_params_t arm;
    sodnf_segment_params_t seg;
    sodnf_vector_params_t vec;
    sodnf_params_t eng; /* n_obs is set from the vector layout */
    sodnf_places_params_t places;
    sodnf_novelty_params_t novelty;
} sodnf_pipeline_params_t;

/* What one input produced. */
typedef struct {
    int followed;          /* the frame was of the followed body */
    int accepted;          /* ... and its angles were computed (angles valid) */
    sodnf_arm_result_t angles;
    int demo;              /* a demonstration finished */
    int vector_reject;     /* SODNF_VECTOR_OK, or why the demonstration gave no vector */
    int presented;         /* it was presented: centroid is valid */
    sodnf_peak_t centroid;
    int64_t demo_index;    /* 0-based presentation count */
    int64_t demo_utime;    /* utime of the demonstration's last frame */
    int64_t demo_start;    /* ... and of its first */
    int demo_frames;
    int64_t demo_body;
    const char *label;     /* the demonstration's label (valid until the next call) */
    const float *vector;   /* the input vector (n_obs), valid until the next call */
    const double *raw;     /* ... and the resampled one before scaling and centring */
    int skipped;           /* a vector the resumed checkpoint already holds */
    int32_t place;         /* presented: its place id (sodnf/places.h), -1 none */
    double novelty;        /* presented: 1 - centroid.fit, the fit of the weights before this
                            * presentation learnt (0: held exactly; 1: nothing answered) */
    double place_distance; /* presented: peak widths to the nearest known place; NaN: none yet */
    double novelty_score;  /* presented: novelty against the field's recent reads, in their
                            * spreads (sodnf/novelty.h); NaN: too few reads yet (young) */
    int novel;             /* presented: novelty_score above novelty_threshold, or young */
    int restarted;         /* presented, novel, and novelty_restart gave its neurons back
                            * their plasticity (sodnf_restart) */
    int places_changed;    /* presented, and the place table changed */
    int predicted;         /* a partial read of the open demonstration was due and made */
    int predict_skipped;   /* one was due and skipped: over SODNF_PREDICT_WORK_MAX */
    sodnf_predict_out_t prediction; /* predicted: what it said */
    int64_t predict_start; /* predicted: the open demonstration's first frame time, us */
    int64_t predict_index; /* predicted: the index its presentation will have */
} sodnf_pipeline_out_t;

typedef enum {
    SODNF_PIPE_FRAMES = 0,   /* frames received */
    SODNF_PIPE_ACCEPTED,     /* of the followed body, angles computed */
    SODNF_PIPE_REJECTED,     /* of the followed body, rejected by the arm module */
    SODNF_PIPE_OTHER_BODY,   /* of a body not followed */
    SODNF_PIPE_MARKERS,      /* markers received */
    SODNF_PIPE_BAD_MARKERS,  /* markers with an unknown event */
    SODNF_PIPE_DEMOS,        /* demonstrations completed */
    SODNF_PIPE_VECTOR_REJECTED,
    SODNF_PIPE_PRESENTATIONS,
    SODNF_PIPE_MARKERS_OTHER_BODY, /* markers for a body not followed (ignored) */
    SODNF_PIPE_REIDENTIFIED, /* the followed person found again under a new id */
    SODNF_PIPE_COUNT
} sodnf_pipeline_counter_t;

typedef struct sodnf_pipeline sodnf_pipeline_t;

void sodnf_pipeline_params_default(sodnf_pipeline_params_t *p);
const sodnf_config_key_t *sodnf_pipeline_opts_keys(size_t *n);
/* A named preset (sodnf_params_preset's names) over p: the engine's
 * parameters, and the arms read and the samples per angle (default: both
 * arms, M 25, arm_scale shared; faithful and thesis: the right arm, M 50,
 * own, as the thesis read it). Returns 0, or -1 for an unknown name. */
int sodnf_pipeline_preset(sodnf_pipeline_params_t *p, const char *name);

/* Config groups over p: opts, arm, segment, vector, engine, places,
 * novelty (7 groups). */
#define SODNF_PIPELINE_GROUPS 7
void sodnf_pipeline_config_groups(sodnf_pipeline_params_t *p, sodnf_config_group_t g[SODNF_PIPELINE_GROUPS]);

sodnf_pipeline_t *sodnf_pipeline_create(const sodnf_pipeline_params_t *p, char *err, size_t errlen);
void sodnf_pipeline_destroy(sodnf_pipeline_t *pl);

/* One skeleton frame. Never fails: whatever the frame was (another body,
 * rejected angles, ...) is counted and said in out. */
void sodnf_pipeline_frame(sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f, sodnf_pipeline_out_t *out);
/* event: SODNF_SEGMENT_MARK_START / _END, for body_id: a marker applies
 * only to the followed body; body_id 0 means "the followed body, whichever
 * it is" (for a marker source that does not know the tracker's ids). A
 * marker for another body is counted (markers_other_body) and ignored.
 * Returns 0, or -1 for an unknown event (counted, nothing else changes). */
int sodnf_pipeline_marker(sodnf_pipeline_t *pl, int64_t utime, int64_t body_id, int event, const char *label,
                          sodnf_pipeline_out_t *out);
/* Enter the path at the vector step, with a demonstration's resampled
 * vector (n_obs values, as out->raw gives them): statistics, scaling and
 * centring, then the engine, exactly as for a demonstration cut from
 * frames. For batch trials on precomputed vectors. Returns 0 (out says
 * whether it was presented), or -1 if raw is not one the layout can hold
 * (a NaN or infinity, other than one arm's whole block of NaN: see
 * sodnf_vector_raw_valid; counted as vector_rejected, nothing else changes). */
int sodnf_pipeline_raw(sodnf_pipeline_t *pl, const double *raw, const char *label, int64_t utime,
                       sodnf_pipeline_out_t *out);
/* End of input: an open demonstration is dropped (counted). */
void sodnf_pipeline_finish(sodnf_pipeline_t *pl);

uint64_t sodnf_pipeline_count(const sodnf_pipeline_t *pl, int counter);
const char *sodnf_pipeline_counter_name(int counter);

const sodnf_pipeline_params_t *sodnf_pipeline_params(const sodnf_pipeline_t *pl);
sodnf_arm_t *sodnf_pipeline_arm(sodnf_pipeline_t *pl);
sodnf_segment_t *sodnf_pipeline_segment(sodnf_pipeline_t *pl);
sodnf_vector_t *sodnf_pipeline_vector(sodnf_pipeline_t *pl);
sodnf_t *sodnf_pipeline_engine(sodnf_pipeline_t *pl); /* NULL when learn = 0 */
sodnf_places_t *sodnf_pipeline_places(sodnf_pipeline_t *pl); /* NULL when learn = 0 */
/* The movement type a place id is read as now (sodnf/types.h: its group's
 * oldest id; the id itself without an engine or for an id not in the
 * table), read again first if a checkpoint was loaded since. */
int32_t sodnf_pipeline_type_of(sodnf_pipeline_t *pl, int32_t place);
sodnf_novelty_t *sodnf_pipeline_novelty(sodnf_pipeline_t *pl); /* NULL when learn = 0 */

/* Presentations so far (restored from a checkpoint together with the engine). */
int64_t sodnf_pipeline_demo_index(const sodnf_pipeline_t *pl);
void sodnf_pipeline_set_demo_index(sodnf_pipeline_t *pl, int64_t n);

/* Skip the next n vectors (replay after a checkpoint, which already holds
 * them): neither their statistics nor the engine see them again, and no
 * centroid is produced. */
void sodnf_pipeline_skip(sodnf_pipeline_t *pl, int64_t n);
int64_t sodnf_pipeline_skipping(const sodnf_pipeline_t *pl);

void sodnf_pipeline_counts_get(const sodnf_pipeline_t *pl, uint64_t out[SODNF_PIPE_COUNT]);
void sodnf_pipeline_counts_set(sodnf_pipeline_t *pl, const uint64_t in[SODNF_PIPE_COUNT]);

#ifdef __cplusplus
}
#endif

#endif
