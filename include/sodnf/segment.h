#ifndef SODNF_SEGMENT_H
#define SODNF_SEGMENT_H
/*
 * Demonstration boundaries (SPEC 4): from marker messages, or, without
 * markers, from the hand's speed with hysteresis.
 *
 * Modes: "markers" uses only START/END markers; "speed" only the hand
 * speed; "auto" segments by speed until the first marker arrives and by
 * markers from then on (a tracker bridge that sends markers is trusted).
 *
 * Fixed capacity: the buffer holds max_frames frames (plus the speed
 * detector's look-back) and is allocated once. Every odd event has one
 * outcome and one counter (segment_reason_t); nothing is grown into.
 *
 * Outcomes:
 *   START while a demonstration is open: the open one is dropped
 *     (start_while_open) and a new one starts.
 *   END with none open: ignored (end_without_start).
 *   more than max_frames frames, or longer than max_duration: dropped
 *     (too_long); frames are ignored until its END (markers) or until the
 *     speed falls (speed).
 *   fewer than min_frames frames or shorter than min_duration: dropped
 *     (too_short).
 *   a frame of another body while open: dropped (body_lost), and the new
 *     body's frame is taken as the start of what follows.
 *   a gap of more than max_gap seconds between frames while open, or time
 *     going backwards: dropped (gap).
 *   a speed demonstration open when the first marker arrives (auto mode):
 *     dropped (superseded).
 *   the input ends with one open: segment_finish drops it (unfinished).
 *   a frame with the same utime as the previous one: ignored (duplicate).
 *   a label longer than SEGMENT_LABEL_MAX - 1 bytes: cut (label_truncated).
 * In speed mode markers are ignored.
 * A demonstration dropped while markers are in charge swallows its END.
 */
#include <stdint.h>

#include "sodnf/arm.h"
#include "sodnf/config.h"

enum { SEGMENT_AUTO = 0, SEGMENT_MARKERS = 1, SEGMENT_SPEED = 2 };
enum { SEGMENT_MARK_START = 1, SEGMENT_MARK_END = 2 };

typedef enum {
    SEGMENT_EMITTED = 0,
    SEGMENT_TOO_SHORT,
    SEGMENT_TOO_LONG,
    SEGMENT_END_WITHOUT_START,
    SEGMENT_START_WHILE_OPEN,
    SEGMENT_BODY_LOST,
    SEGMENT_GAP,
    SEGMENT_SUPERSEDED,
    SEGMENT_UNFINISHED,
    SEGMENT_LABEL_TRUNCATED,
    SEGMENT_DUPLICATE,
    SEGMENT_REASON_COUNT
} segment_reason_t;

#define SEGMENT_LABEL_MAX 128
#define SEGMENT_MAX_WINDOW 32

typedef struct {
    int mode;            /* SEGMENT_AUTO, _MARKERS, _SPEED */
    int max_frames;      /* capacity: the longest demonstration, frames */
    int min_frames;      /* fewest frames of a demonstration */
    double min_duration; /* s */
    double max_duration; /* s */
    double max_gap;      /* s between consecutive frames of an open demonstration */
    double speed_on;     /* m/s: the hand faster than this starts a movement */
    double speed_off;    /* m/s: slower than this ends it (< speed_on) */
    int on_frames;       /* consecutive frames above speed_on to start */
    int off_frames;      /* consecutive frames below speed_off to end */
    int pad_frames;      /* frames kept before the onset and after the offset */
    int speed_window;    /* hand speed over this many frames (1: frame to frame) */
} segment_params_t;

/* A finished demonstration: views into the segmenter's buffer, valid until
 * the next call on it. */
typedef struct {
    int n;                 /* frames */
    const int64_t *utime;  /* n capture times, microseconds, increasing */
    const double *theta;   /* n x ARM_NUM_ANGLES radians */
    const unsigned *valid; /* n validity masks (arm_result_t.valid) */
    const char *label;     /* the START marker's label; "" for speed segments */
    int by_marker;         /* 1 if markers delimited it */
    int64_t body_id;
} segment_demo_t;

typedef struct segment segment_t;

void segment_params_default(segment_params_t *p);
int segment_params_validate(const segment_params_t *p, char *err, size_t errlen);
const config_key_t *segment_params_keys(size_t *n);

segment_t *segment_create(const segment_params_t *p, char *err, size_t errlen);
void segment_destroy(segment_t *s);

/* An accepted frame of the followed body. Returns 1 and fills out when it
 * completes a demonstration (speed mode), else 0. */
int segment_frame(segment_t *s, int64_t utime, int64_t body_id, const arm_result_t *r,
                  segment_demo_t *out);

/* A marker: SEGMENT_MARK_START or SEGMENT_MARK_END. Returns 1 and fills out
 * when an END completes a demonstration, 0 otherwise, -1 for any other
 * event (nothing changes). */
int segment_marker(segment_t *s, int64_t utime, int event, const char *label,
                   segment_demo_t *out);

/* The input ended: an open demonstration is dropped (unfinished). */
void segment_finish(segment_t *s);

/* 1 while a demonstration is being collected. */
int segment_is_open(const segment_t *s);

uint64_t segment_count(const segment_t *s, int reason);
const char *segment_reason_name(int reason);

#endif
