#ifndef SODNF_SEGMENT_H
#define SODNF_SEGMENT_H
/*
 * Demonstration boundaries (docs/model.md §4): from marker messages, or, without
 * markers, from the hand's speed with hysteresis (with two arms, the faster
 * hand's: a movement of either hand is found).
 *
 * Modes: "markers" uses only START/END markers; "speed" only the hand
 * speed; "auto" segments by speed until the first START arrives and by
 * markers from then on (a tracker bridge that sends markers is trusted;
 * a stray END before any START changes nothing).
 *
 * Fixed capacity: the buffer holds max_frames frames (plus the speed
 * detector's look-back) and is allocated once. Every odd event has one
 * outcome and one counter (sodnf_segment_reason_t); nothing is grown into.
 *
 * Outcomes:
 *   START while a demonstration is open: the open one is dropped
 *     (start_while_open) and a new one starts.
 *   END with none open: ignored (end_without_start); never a change of mode.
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
 *   the input ends with one open: sodnf_segment_finish drops it (unfinished).
 *   a frame with the same utime as the previous one: ignored (duplicate).
 *   a label longer than SODNF_SEGMENT_LABEL_MAX - 1 bytes: cut (label_truncated).
 * In speed mode markers are ignored.
 * A demonstration dropped while markers are in charge swallows its END.
 */
#include <stdint.h>

#include "sodnf/arm.h"
#include "sodnf/config.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { SODNF_SEGMENT_AUTO = 0, SODNF_SEGMENT_MARKERS = 1, SODNF_SEGMENT_SPEED = 2 };
/* CANCEL: the person at the robot takes the open demonstration back (it is
 * dropped and counted, nothing is presented) */
enum { SODNF_SEGMENT_MARK_START = 1, SODNF_SEGMENT_MARK_END = 2, SODNF_SEGMENT_MARK_CANCEL = 3 };

typedef enum {
    SODNF_SEGMENT_EMITTED = 0,
    SODNF_SEGMENT_TOO_SHORT,
    SODNF_SEGMENT_TOO_LONG,
    SODNF_SEGMENT_END_WITHOUT_START,
    SODNF_SEGMENT_START_WHILE_OPEN,
    SODNF_SEGMENT_BODY_LOST,
    SODNF_SEGMENT_GAP,
    SODNF_SEGMENT_SUPERSEDED,
    SODNF_SEGMENT_UNFINISHED,
    SODNF_SEGMENT_LABEL_TRUNCATED,
    SODNF_SEGMENT_DUPLICATE,
    SODNF_SEGMENT_JUMP, /* speed only: the "movement" was one jump of the tracked hand */
    SODNF_SEGMENT_CANCELLED, /* a CANCEL marker took the open demonstration back */
    SODNF_SEGMENT_REASON_COUNT
} sodnf_segment_reason_t;

#define SODNF_SEGMENT_LABEL_MAX 128
#define SODNF_SEGMENT_MAX_WINDOW 32
#define SODNF_SEGMENT_NOISE_MAX 256 /* frames of speed the noise floor is taken over, at most */

typedef struct {
    int mode;            /* SODNF_SEGMENT_AUTO, _MARKERS, _SPEED */
    int max_frames;      /* capacity: the longest demonstration, frames */
    int min_frames;      /* fewest frames of a demonstration */
    double min_duration; /* s */
    double max_duration; /* s */
    double max_gap;      /* s between consecutive frames of an open demonstration */
    double speed_on;     /* m/s: the hand faster than this starts a movement */
    double speed_off;    /* m/s: slower than this ends it (< speed_on) */
    int on_frames;       /* consecutive frames above speed_on to start */
    int off_frames;      /* consecutive frames below speed_off to end */
    double min_rest;     /* s: and the hand slow for this long (a pause inside a
                          * movement is no end; in seconds, whatever the rate) */
    int pad_frames;      /* frames kept before the onset and after the offset */
    /* The speed crosses speed_on well after the hand started (a movement
     * starts slowly): the onset is walked back over at most back_frames
     * frames while the speed is still above the end threshold. */
    int back_frames;
    /* A windowed speed falls below the end threshold about half a window
     * after the hand stopped: the end is pulled in by trim_frames (the
     * onset needs no trim once walked back). */
    int trim_frames;
    int speed_window;    /* hand speed over this many frames (1: frame to frame) */
    int speed_smooth;    /* ... between means of this many positions (1: none) */
    /* The noise floor: the 20th percentile of the hand speeds of the last
     * noise_window frames (rests and the slow ends of movements dominate
     * it). The thresholds used are max(speed_on, noise_on * floor) and
     * max(speed_off, noise_off * floor); 0 leaves the fixed ones. */
    double noise_on;
    double noise_off;
    int noise_window;    /* frames */
    /* A speed demonstration whose largest frame-to-frame hand step is more
     * than this share of its whole hand path is a tracker jump (the skeleton
     * snapping to another pose), not a movement: dropped (1: keep all).
     * The path is one a camera's jitter does not grow (the larger of the
     * steps less the tracker's typical step, the 70th percentile of the
     * last noise_window steps, and the windowed speed's path): summed raw
     * steps grow with every jittered frame and hide the one step a jump
     * is. A demonstration with at least jump_min_path (m) of path besides
     * its largest step is a movement that holds a jump, and is kept. */
    double max_jump_share;
    double jump_min_path;
    /* 1: no speed until the look-back holds the whole window (speed_window
     * + speed_smooth frames): after a start, a gap or a new body, a
     * shorter window measures the tracker's frame-to-frame noise, which is
     * fast on a camera; 0: whatever part of it there is */
    int speed_full_window;
    /* Hz: the rate speed_window and speed_smooth are counted at. The
     * tracker's own rate is measured from its first eight frame intervals
     * (their median) and the two are scaled to hold the same time at it,
     * so one default serves a 15 Hz recording and a 30 Hz camera (0: the
     * frame counts as given, whatever the rate). */
    double speed_rate;
} sodnf_segment_params_t;

/* A finished demonstration: views into the segmenter's buffer, valid until
 * the next call on it. */
typedef struct {
    int n;                 /* frames */
    const int64_t *utime;  /* n capture times, microseconds, increasing */
    const double *theta;   /* n x SODNF_ARM_FRAME_ANGLES radians (arm slot s at s * 7) */
    const unsigned *valid; /* n validity masks (sodnf_arm_result_t.valid) */
    const char *label;     /* the START marker's label; "" for speed segments */
    int by_marker;         /* 1 if markers delimited it */
    int64_t body_id;
} sodnf_segment_demo_t;

typedef struct sodnf_segment sodnf_segment_t;

void sodnf_segment_params_default(sodnf_segment_params_t *p);
int sodnf_segment_params_validate(const sodnf_segment_params_t *p, char *err, size_t errlen);
const sodnf_config_key_t *sodnf_segment_params_keys(size_t *n);

sodnf_segment_t *sodnf_segment_create(const sodnf_segment_params_t *p, char *err, size_t errlen);
void sodnf_segment_destroy(sodnf_segment_t *s);

/* An accepted frame of the followed body. Returns 1 and fills out when it
 * completes a demonstration (speed mode), else 0. */
int sodnf_segment_frame(sodnf_segment_t *s, int64_t utime, int64_t body_id, const sodnf_arm_result_t *r,
                  sodnf_segment_demo_t *out);

/* A marker: SODNF_SEGMENT_MARK_START, _END or _CANCEL. Returns 1 and fills
 * out when an END completes a demonstration, 0 otherwise, -1 for any other
 * event (nothing changes). */
int sodnf_segment_marker(sodnf_segment_t *s, int64_t utime, int event, const char *label,
                   sodnf_segment_demo_t *out);

/* The input ended: an open demonstration is dropped (unfinished). */
void sodnf_segment_finish(sodnf_segment_t *s);

/* 1 while a demonstration is being collected. */
int sodnf_segment_is_open(const sodnf_segment_t *s);
/* While one is open with at least two frames: a view of its frames so far
 * (as a finished one's, valid until the next call on s), 1; else 0. */
int sodnf_segment_open_view(const sodnf_segment_t *s, sodnf_segment_demo_t *out);
/* 1 once markers cut the demonstrations (segment_mode markers, or auto
 * after its first START). */
int sodnf_segment_by_markers(const sodnf_segment_t *s);

uint64_t sodnf_segment_count(const sodnf_segment_t *s, int reason);
const char *sodnf_segment_reason_name(int reason);

#ifdef __cplusplus
}
#endif

#endif
