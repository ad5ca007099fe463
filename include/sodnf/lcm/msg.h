#ifndef SODNF_LCM_MSG_H
#define SODNF_LCM_MSG_H
/*
 * LCM glue shared by the daemon and the tools: message <-> library structs,
 * encoding into caller buffers (no allocation), event logs, and the small
 * things every program prints (progress, config comments).
 */
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdio.h>

#include "sodnf/config.h"
#include "sodnf/joints.h"
#include "sodnf_arm_angles_t.h"
#include "sodnf_centroid_t.h"
#include "sodnf_field_t.h"
#include "sodnf_marker_t.h"
#include "sodnf_place_table_t.h"
#include "sodnf_prediction_t.h"
#include "sodnf_skeleton_t.h"
#include "sodnf_status_t.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_MSG_CH_SKELETON "SKELETON"
#define SODNF_MSG_CH_MARKER "SODNF_MARKER"
#define SODNF_MSG_CH_ANGLES "SODNF_ANGLES"
#define SODNF_MSG_CH_CENTROID "SODNF_CENTROID"
#define SODNF_MSG_CH_FIELD "SODNF_FIELD"
#define SODNF_MSG_CH_STATUS "SODNF_STATUS"
#define SODNF_MSG_CH_PLACES "SODNF_PLACES"
#define SODNF_MSG_CH_PREDICTION "SODNF_PREDICTION"

/* Decode failures and semantic refusals, for counters. */
typedef enum {
    SODNF_MSG_OK = 0,
    SODNF_MSG_BAD_DECODE,      /* truncated, wrong fingerprint, garbage */
    SODNF_MSG_BAD_JOINT_COUNT, /* num_joints outside 0..25 */
    SODNF_MSG_BAD_EVENT,       /* marker event not START, END or CANCEL */
    SODNF_MSG_OVERSIZED,       /* more bytes than any valid message of the type */
    SODNF_MSG_BAD_UTIME,       /* utime negative or beyond 2^53 us (285 years): no clock gives it */
    SODNF_MSG_BAD_COUNT
} sodnf_msg_status_t;

const char *sodnf_msg_status_name(int s);

/* Decode a skeleton message straight into f (skeleton_t has only fixed
 * arrays: no allocation). Returns SODNF_MSG_OK or why not. */
int sodnf_msg_decode_frame(const void *data, int len, sodnf_joints_frame_t *f);

/* Decode a marker; label copied into label[cap] (cut if longer), with
 * every control character (line breaks, escape codes) replaced by '?'.
 * Allocates nothing. */
int sodnf_msg_decode_marker(const void *data, int len, int64_t *utime, int64_t *body_id, int *event,
                      char *label, size_t cap);

/* Encode a frame or a marker into buf (cap bytes). Returns the length or -1. */
int sodnf_msg_encode_frame(const sodnf_joints_frame_t *f, void *buf, int cap);
int sodnf_msg_encode_marker(int64_t utime, int64_t body_id, int event, const char *label, void *buf,
                      int cap);

/* Decode our output messages with lcm-gen's decoders, after checking
 * every string length (LCM 1.3.1's decoder trusts a negative one and
 * asks for ~2^64 bytes). SODNF_MSG_OK (release m with the type's
 * _decode_cleanup) or SODNF_MSG_BAD_DECODE (nothing to release). */
int sodnf_msg_decode_centroid(const void *data, int len, sodnf_centroid_t *m);
/* ... a centroid_t of any layout: the current one; the one before
 * learner_id (*old 3: learner_id 0, unknown); the one before
 * novelty_score and novel (*old 2: score NaN, novel 0); or the one before
 * place, novelty and place_distance (*old 1: place -1, novelty,
 * place_distance and score NaN). *old (may be NULL): 0 for the current. */
int sodnf_msg_decode_centroid_any(const void *data, int len, sodnf_centroid_t *m, int *old);
/* A place table, current or of the layout before types (place_table_v1_t:
 * each place its own type); its array lengths are checked against the
 * bytes first, its ids must be in order and each type must be one of
 * them. */
int sodnf_msg_decode_places(const void *data, int len, sodnf_place_table_t *m);
int sodnf_msg_decode_angles(const void *data, int len, sodnf_arm_angles_t *m);
int sodnf_msg_decode_status(const void *data, int len, sodnf_status_t *m);
/* A prediction_t, every field in its meaning (a place, a cosine in [-1, 1],
 * a share in (0, 1], a finite elapsed time), else SODNF_MSG_BAD_DECODE. */
int sodnf_msg_decode_prediction(const void *data, int len, sodnf_prediction_t *m);
int sodnf_msg_decode_field(const void *data, int len, sodnf_field_t *m);

/* Flush, check and sync a log being written, then close it (always).
 * 0, or -1 if any write to it failed. */
int sodnf_msg_log_finish(lcm_eventlog_t *log);

/* Append one event to a log (timestamp = utime). 0 or -1. */
int sodnf_msg_log_write(lcm_eventlog_t *log, const char *channel, int64_t utime, const void *data,
                  int len);

#ifdef __cplusplus
}
#endif

#endif
