#ifndef SODNF_TOOLS_MSG_H
#define SODNF_TOOLS_MSG_H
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
#include "sodnf_marker_t.h"
#include "sodnf_skeleton_t.h"

#define MSG_CH_SKELETON "SKELETON"
#define MSG_CH_MARKER "SODNF_MARKER"
#define MSG_CH_ANGLES "SODNF_ANGLES"
#define MSG_CH_CENTROID "SODNF_CENTROID"
#define MSG_CH_FIELD "SODNF_FIELD"
#define MSG_CH_STATUS "SODNF_STATUS"

/* Decode failures and semantic refusals, for counters. */
typedef enum {
    MSG_OK = 0,
    MSG_BAD_DECODE,      /* truncated, wrong fingerprint, garbage */
    MSG_BAD_JOINT_COUNT, /* num_joints outside 0..25 */
    MSG_BAD_EVENT,       /* marker event neither START nor END */
    MSG_OVERSIZED,       /* more bytes than any valid message of the type */
    MSG_BAD_UTIME,       /* utime negative or beyond 2^53 us (285 years): no clock gives it */
    MSG_BAD_COUNT
} msg_status_t;

const char *msg_status_name(int s);

/* Decode a skeleton message straight into f (skeleton_t has only fixed
 * arrays: no allocation). Returns MSG_OK or why not. */
int msg_decode_frame(const void *data, int len, joints_frame_t *f);

/* Decode a marker; label copied into label[cap] (cut if longer). Allocates
 * nothing. */
int msg_decode_marker(const void *data, int len, int64_t *utime, int64_t *body_id, int *event,
                      char *label, size_t cap);

/* Encode a frame or a marker into buf (cap bytes). Returns the length or -1. */
int msg_encode_frame(const joints_frame_t *f, void *buf, int cap);
int msg_encode_marker(int64_t utime, int64_t body_id, int event, const char *label, void *buf,
                      int cap);

/* Append one event to a log (timestamp = utime). 0 or -1. */
int msg_log_write(lcm_eventlog_t *log, const char *channel, int64_t utime, const void *data,
                  int len);


/* Progress on stderr, only when it is a terminal, at most 4 times a second. */
typedef struct {
    int tty;
    double last;
    const char *what;
} progress_t;

void progress_init(progress_t *p, const char *what);
/* done so far of total (total <= 0: unknown) */
void progress_update(progress_t *p, double done, double total, const char *unit);
void progress_end(progress_t *p);

double msg_now(void); /* monotonic seconds */

/* Whole numbers from the command line, strictly: the whole text, in range.
 * 0, or -1 (out unchanged). */
int msg_parse_u64(const char *s, uint64_t *out);
int msg_parse_int(const char *s, long lo, long hi, int *out);

#endif
