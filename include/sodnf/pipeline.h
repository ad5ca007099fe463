#ifndef SODNF_PIPELINE_H
#define SODNF_PIPELINE_H
/*
 * The one path of a skeleton frame (ARCHITECTURE.md): body selection ->
 * arm angles -> segmentation -> input vector -> engine -> centroid. The
 * daemon, log replay and the tools all feed it, so none of them can drift
 * from the others. No LCM in here: callers decode messages into
 * joints_frame_t and markers into (event, label).
 *
 * Multiple bodies in view: one body is followed, by policy
 *   first   the first body with an accepted frame, kept until no accepted
 *           frame of it came for body_timeout seconds;
 *   nearest like first, but another body closer to the camera (its spine)
 *           by more than 0.2 m takes over whenever no demonstration is open;
 *   id      only the body with body_id == follow_id.
 * Frames of other bodies are counted (other_body) and otherwise ignored.
 */
#include <stdint.h>

#include "sodnf/arm.h"
#include "sodnf/centroid.h"
#include "sodnf/config.h"
#include "sodnf/params.h"
#include "sodnf/segment.h"
#include "sodnf/sodnf.h"
#include "sodnf/vector.h"

enum { FOLLOW_FIRST = 0, FOLLOW_NEAREST = 1, FOLLOW_ID = 2 };

typedef struct {
    int follow;          /* FOLLOW_* */
    uint64_t follow_id;  /* body id for FOLLOW_ID */
    double body_timeout; /* s */
    int learn;           /* 0: angles, segments and vectors only (no engine) */
} pipeline_opts_t;

typedef struct {
    pipeline_opts_t opts;
    arm_params_t arm;
    segment_params_t seg;
    vector_params_t vec;
    sodnf_params_t eng; /* n_obs is set from the vector layout */
} pipeline_params_t;

/* What one input produced. */
typedef struct {
    int followed;          /* the frame was of the followed body */
    int accepted;          /* ... and its angles were computed (angles valid) */
    arm_result_t angles;
    int demo;              /* a demonstration finished */
    int vector_reject;     /* VECTOR_OK, or why the demonstration gave no vector */
    int presented;         /* it was presented: centroid is valid */
    centroid_t centroid;
    int64_t demo_index;    /* 0-based presentation count */
    int64_t demo_utime;    /* utime of the demonstration's last frame */
    int64_t demo_start;    /* ... and of its first */
    int demo_frames;
    int64_t demo_body;
    const char *label;     /* the demonstration's label (valid until the next call) */
    const float *vector;   /* the input vector (n_obs), valid until the next call */
    const double *raw;     /* ... and the resampled one before scaling and centring */
    int skipped;           /* a vector the resumed checkpoint already holds */
} pipeline_out_t;

typedef enum {
    PIPE_FRAMES = 0,   /* frames received */
    PIPE_ACCEPTED,     /* of the followed body, angles computed */
    PIPE_REJECTED,     /* of the followed body, rejected by the arm module */
    PIPE_OTHER_BODY,   /* of a body not followed */
    PIPE_MARKERS,      /* markers received */
    PIPE_BAD_MARKERS,  /* markers with an unknown event */
    PIPE_DEMOS,        /* demonstrations completed */
    PIPE_VECTOR_REJECTED,
    PIPE_PRESENTATIONS,
    PIPE_COUNT
} pipeline_counter_t;

typedef struct pipeline pipeline_t;

void pipeline_params_default(pipeline_params_t *p);
const config_key_t *pipeline_opts_keys(size_t *n);

/* Config groups over p: opts, arm, segment, vector, engine (5 groups). */
#define PIPELINE_GROUPS 5
void pipeline_config_groups(pipeline_params_t *p, config_group_t g[PIPELINE_GROUPS]);

pipeline_t *pipeline_create(const pipeline_params_t *p, char *err, size_t errlen);
void pipeline_destroy(pipeline_t *pl);

int pipeline_frame(pipeline_t *pl, const joints_frame_t *f, pipeline_out_t *out);
/* event: SEGMENT_MARK_START / _END. Returns 0, or -1 for an unknown event
 * (counted, nothing else changes). */
int pipeline_marker(pipeline_t *pl, int64_t utime, int event, const char *label,
                    pipeline_out_t *out);
/* End of input: an open demonstration is dropped (counted). */
void pipeline_finish(pipeline_t *pl);

uint64_t pipeline_count(const pipeline_t *pl, int counter);
const char *pipeline_counter_name(int counter);

const pipeline_params_t *pipeline_params(const pipeline_t *pl);
arm_t *pipeline_arm(pipeline_t *pl);
segment_t *pipeline_segment(pipeline_t *pl);
vector_t *pipeline_vector(pipeline_t *pl);
sodnf_t *pipeline_engine(pipeline_t *pl); /* NULL when learn = 0 */

/* Presentations so far (restored from a checkpoint together with the engine). */
int64_t pipeline_demo_index(const pipeline_t *pl);
void pipeline_set_demo_index(pipeline_t *pl, int64_t n);

/* Skip the next n vectors (replay after a checkpoint, which already holds
 * them): neither their statistics nor the engine see them again, and no
 * centroid is produced. */
void pipeline_skip(pipeline_t *pl, int64_t n);
int64_t pipeline_skipping(const pipeline_t *pl);

void pipeline_counts_get(const pipeline_t *pl, uint64_t out[PIPE_COUNT]);
void pipeline_counts_set(pipeline_t *pl, const uint64_t in[PIPE_COUNT]);

#endif
