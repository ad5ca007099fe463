#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/rng.h"
#include "sodnf/segment.h"

#define HZ 30
#define DT_US (1000000 / HZ)

/* The hand-worked cases use the plain frame-to-frame speed and fixed
 * thresholds, so each frame's speed is a number worked by hand. */
static void raw_params(sodnf_segment_params_t *p)
{
    sodnf_segment_params_default(p);
    p->speed_window = 1;
    p->speed_smooth = 1;
    p->noise_on = 0;
    p->noise_off = 0;
    p->speed_on = 0.25; /* the thresholds the cases were worked with */
    p->speed_off = 0.10;
    p->back_frames = 0; /* the raw mechanics: onsets and ends where crossed */
    p->trim_frames = 0;
}

static sodnf_segment_t *make(int mode, int pad)
{
    sodnf_segment_params_t p;
    raw_params(&p);
    p.mode = mode;
    p.pad_frames = pad;
    char err[128];
    sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
    if (!s)
        fail_msg("%s", err);
    return s;
}

static sodnf_arm_result_t frame_at(double x)
{
    sodnf_arm_result_t r;
    memset(&r, 0, sizeof r);
    r.valid = 0x7f;
    r.theta[0] = x;
    r.arms = 1;
    r.hands = 1;
    r.hand[0][0] = x;
    return r;
}

/* Feed a hand position profile; record every emitted demonstration's first
 * and last frame index. */
typedef struct {
    int n;
    int first[16], last[16];
    char label[16][SODNF_SEGMENT_LABEL_MAX];
} got_t;

static void feed(sodnf_segment_t *s, const double *x, int n, int64_t body, got_t *g)
{
    for (int i = 0; i < n; i++) {
        sodnf_arm_result_t r = frame_at(x[i]);
        sodnf_segment_demo_t d;
        if (sodnf_segment_frame(s, (int64_t)i * DT_US, body, &r, &d)) {
            g->first[g->n] = (int)(d.utime[0] / DT_US);
            g->last[g->n] = (int)(d.utime[d.n - 1] / DT_US);
            assert_int_equal(d.n, g->last[g->n] - g->first[g->n] + 1);
            /* the frames are the ones given, in order */
            for (int k = 0; k < d.n; k++)
                assert_close(d.theta[k * SODNF_ARM_FRAME_ANGLES], x[g->first[g->n] + k], 0);
            g->n++;
        }
    }
}

/* A segmenter with p, fed x; the caller reads g and destroys it. */
static sodnf_segment_t *feed_new(const sodnf_segment_params_t *p, const double *x, int n, got_t *g)
{
    char err[128];
    sodnf_segment_t *s = sodnf_segment_create(p, err, sizeof err);
    if (!s)
        fail_msg("%s", err);
    memset(g, 0, sizeof *g);
    feed(s, x, n, 1, g);
    return s;
}

/* A hand still, then moving at `speed` over [on, off), then still. */
static void profile(double *x, int n, int on, int off, double speed)
{
    double pos = 0;
    for (int i = 0; i < n; i++) {
        if (i >= on && i < off)
            pos += speed / HZ;
        x[i] = pos;
    }
}

static void test_speed_onset_offset(void **state)
{
    (void)state;
    double x[200];
    profile(x, 200, 40, 90, 0.6); /* speed > 0 at frames 40..89: frame i moved from i-1 */
    sodnf_segment_t *s = make(SODNF_SEGMENT_SPEED, 0);
    got_t g = {0};
    feed(s, x, 200, 1, &g);
    assert_int_equal(g.n, 1);
    /* onset: the first fast frame (40); offset: the first slow frame (90) */
    assert_true(abs(g.first[0] - 40) <= 1);
    assert_true(abs(g.last[0] - 90) <= 1);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_EMITTED), 1);
    sodnf_segment_destroy(s);

    /* with padding 3 the demonstration grows by 3 frames at each end */
    s = make(SODNF_SEGMENT_SPEED, 3);
    memset(&g, 0, sizeof g);
    feed(s, x, 200, 1, &g);
    assert_int_equal(g.n, 1);
    assert_true(abs(g.first[0] - 37) <= 1);
    assert_true(abs(g.last[0] - 93) <= 1);
    sodnf_segment_destroy(s);
}

/* Two arms: the still right hand does not hide the left hand's movement;
 * the demonstration is where the left hand moved, with the defaults'
 * smoothed speed too, and a frame that lost the left arm (its hand
 * unknown) adds no speed. */
static void test_two_hands_left_only(void **state)
{
    (void)state;
    double x[200];
    profile(x, 200, 40, 90, 0.6);
    for (int smoothed = 0; smoothed < 2; smoothed++) {
        sodnf_segment_params_t p;
        if (smoothed)
            sodnf_segment_params_default(&p);
        else
            raw_params(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.pad_frames = 0;
        char err[128];
        sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
        assert_non_null(s);
        int n = 0, first = -1, last = -1;
        for (int i = 0; i < 200; i++) {
            sodnf_arm_result_t r;
            memset(&r, 0, sizeof r);
            r.arms = 2;
            r.valid = 0x3fff;
            r.theta[7] = x[i];
            r.hands = i == 120 ? 1 : 3; /* frame 120: the left arm not read */
            r.hand[0][0] = 0.3;         /* the right hand still */
            r.hand[1][0] = i == 120 ? 0 : -0.3 - x[i];
            sodnf_segment_demo_t d;
            if (sodnf_segment_frame(s, (int64_t)i * DT_US, 1, &r, &d)) {
                n++;
                first = (int)(d.utime[0] / DT_US);
                last = (int)(d.utime[d.n - 1] / DT_US);
                for (int k = 0; k < d.n; k++)
                    assert_close(d.theta[k * SODNF_ARM_FRAME_ANGLES + 7], x[first + k], 0);
            }
        }
        assert_int_equal(n, 1);
        /* hand-worked with the raw speed (frames 40..90 move); with the
         * defaults, what one arm's segmenter finds for the moving hand */
        int want_first = 40, want_last = 90;
        if (smoothed) {
            sodnf_segment_t *one = sodnf_segment_create(&p, err, sizeof err);
            want_first = want_last = -1;
            for (int i = 0; i < 200; i++) {
                sodnf_arm_result_t r = frame_at(x[i]);
                sodnf_segment_demo_t d;
                if (sodnf_segment_frame(one, (int64_t)i * DT_US, 1, &r, &d)) {
                    want_first = (int)(d.utime[0] / DT_US);
                    want_last = (int)(d.utime[d.n - 1] / DT_US);
                }
            }
            sodnf_segment_destroy(one);
            assert_true(abs(want_first - 40) <= 6 && abs(want_last - 90) <= 6);
        }
        assert_int_equal(first, want_first);
        assert_int_equal(last, want_last);
        sodnf_segment_destroy(s);
    }
}

/* The onset walks back over a slow start (between the two thresholds),
 * at most back_frames; trim_frames pulls the end in. */
static void test_onset_walked_back_end_trimmed(void **state)
{
    (void)state;
    double x[200], pos = 0;
    for (int i = 0; i < 200; i++) {
        if (i >= 40 && i < 50)
            pos += 0.15 / HZ; /* above speed_off 0.10, below speed_on 0.25 */
        else if (i >= 50 && i < 90)
            pos += 0.6 / HZ;
        x[i] = pos;
    }
    int backs[] = {0, 4, 15}, want[] = {50, 46, 40};
    for (int k = 0; k < 3; k++) {
        sodnf_segment_params_t p;
        raw_params(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.pad_frames = 0;
        p.back_frames = backs[k];
        p.trim_frames = k == 2 ? 3 : 0;
        char err[128];
        sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
        got_t g = {0};
        feed(s, x, 200, 1, &g);
        assert_int_equal(g.n, 1);
        if (abs(g.first[0] - want[k]) > 0)
            fail_msg("back_frames %d: onset %d, want %d", backs[k], g.first[0], want[k]);
        assert_int_equal(g.last[0], k == 2 ? 87 : 90);
        sodnf_segment_destroy(s);
    }
}

/* A windowed speed finds an end frames after it: the frames after the end
 * stay as the look-back of the next movement, whose onset may lie there. */
static void test_next_onset_in_the_last_ends_tail(void **state)
{
    (void)state;
    double x[300], pos = 0;
    for (int i = 0; i < 300; i++) {
        if ((i >= 30 && i < 80) || (i >= 91 && i < 150))
            pos += 0.6 / HZ;
        x[i] = pos;
    }
    sodnf_segment_params_t p;
    raw_params(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    p.pad_frames = 0;
    p.speed_window = 9; /* the speed of frame i is centred at i - 4 */
    char err[128];
    sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
    got_t g = {0};
    feed(s, x, 300, 1, &g);
    assert_int_equal(g.n, 2);
    /* worked by hand (speed_off 0.10, speed_on 0.25, 0.02 m per moving
     * frame, speed = |x_i - x_{i-9}| / 0.3 s): the first is slow from frame
     * 87 (centre 83) and found at frame 91, five slow frames on, so it ends
     * at 83; the second moves from frame 91, is fast from frame 94 (four
     * steps in the window), centre 90: before frame 92, where the buffer
     * would start had the first's tail been dropped */
    assert_int_equal(g.last[0], 83);
    if (g.first[1] != 90)
        fail_msg("second onset %d, want 90 (92 would mean the tail was lost)", g.first[1]);
    sodnf_segment_destroy(s);
}

static void test_speed_hysteresis_and_sequence(void **state)
{
    (void)state;
    double x[400], pos = 0;
    for (int i = 0; i < 400; i++) {
        double v = 0;
        if ((i >= 30 && i < 80) || (i >= 200 && i < 260))
            v = 0.5;
        if (i >= 50 && i < 60)
            v = 0.15; /* between speed_off and speed_on: still moving */
        if (i >= 130 && i < 133)
            v = 0.4;  /* a twitch of 3 frames: 0.1 s < min_duration */
        pos += v / HZ;
        x[i] = pos;
    }
    sodnf_segment_t *s = make(SODNF_SEGMENT_SPEED, 0);
    got_t g = {0};
    feed(s, x, 400, 1, &g);
    assert_int_equal(g.n, 2);
    assert_true(abs(g.first[0] - 30) <= 1 && abs(g.last[0] - 80) <= 1);
    assert_true(abs(g.first[1] - 200) <= 1 && abs(g.last[1] - 260) <= 1);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_TOO_SHORT), 1);
    sodnf_segment_destroy(s);
}

/* A pause inside a movement: the hand still for 9 frames (0.3 s at 30 Hz)
 * between two strokes. With off_frames alone (5) the pause ends the
 * movement: two demonstrations. With min_rest 0.4 s a pause of 0.3 s is no
 * end: one demonstration from the first stroke's onset to the second's
 * end; and a rest of 0.5 s still ends it. */
static void test_min_rest_keeps_a_pause_inside(void **state)
{
    (void)state;
    double x[300], pos = 0;
    for (int i = 0; i < 300; i++) {
        if ((i >= 30 && i < 70) || (i >= 79 && i < 120) || (i >= 135 && i < 170))
            pos += 0.5 / HZ; /* strokes; still 70..78 (9 frames) and 120..134 (15) */
        x[i] = pos;
    }
    sodnf_segment_params_t p;
    raw_params(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    p.pad_frames = 0;
    got_t g;
    sodnf_segment_t *s = feed_new(&p, x, 300, &g);
    assert_int_equal(g.n, 3);
    sodnf_segment_destroy(s);
    p.min_rest = 0.4;
    s = feed_new(&p, x, 300, &g);
    assert_int_equal(g.n, 2);
    assert_true(abs(g.first[0] - 30) <= 1);
    assert_true(abs(g.last[0] - 120) <= 1); /* the end at the first slow frame of the 0.5 s rest */
    assert_true(abs(g.first[1] - 135) <= 1 && abs(g.last[1] - 170) <= 1);
    sodnf_segment_destroy(s);
}

static void test_speed_too_long(void **state)
{
    (void)state;
    sodnf_segment_params_t p;
    raw_params(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    p.max_frames = 60;
    p.pad_frames = 0;
    char err[128];
    sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
    double x[400], pos = 0;
    for (int i = 0; i < 400; i++) {
        if ((i >= 20 && i < 150) || (i >= 250 && i < 290))
            pos += 0.5 / HZ;
        x[i] = pos;
    }
    got_t g = {0};
    feed(s, x, 400, 1, &g);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_TOO_LONG), 1);
    assert_int_equal(g.n, 1); /* the second, 40-frame movement */
    assert_true(abs(g.first[0] - 250) <= 1 && abs(g.last[0] - 290) <= 1);
    sodnf_segment_destroy(s);
}

static int marker(sodnf_segment_t *s, int64_t t, int ev, const char *label, sodnf_segment_demo_t *d)
{
    return sodnf_segment_marker(s, t, ev, label, d);
}

static int frames(sodnf_segment_t *s, int from, int n, int64_t body, sodnf_segment_demo_t *d)
{
    int done = 0;
    for (int i = from; i < from + n; i++) {
        sodnf_arm_result_t r = frame_at(i * 0.001);
        done += sodnf_segment_frame(s, (int64_t)i * DT_US, body, &r, d);
    }
    return done;
}

static void test_markers(void **state)
{
    (void)state;
    sodnf_segment_t *s = make(SODNF_SEGMENT_MARKERS, 3);
    sodnf_segment_demo_t d;
    /* the plain case */
    frames(s, 0, 10, 1, &d);
    assert_int_equal(marker(s, 10 * DT_US, SODNF_SEGMENT_MARK_START, "reach-a", &d), 0);
    assert_int_equal(frames(s, 10, 20, 1, &d), 0);
    assert_int_equal(marker(s, 30 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_int_equal(d.n, 20);
    assert_string_equal(d.label, "reach-a");
    assert_true(d.by_marker);
    assert_true(d.utime[0] == 10 * DT_US);
    /* END without START */
    assert_int_equal(marker(s, 31 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), 1);
    /* START while open: the first is dropped, the second kept */
    marker(s, 32 * DT_US, SODNF_SEGMENT_MARK_START, "x", &d);
    frames(s, 32, 10, 1, &d);
    marker(s, 42 * DT_US, SODNF_SEGMENT_MARK_START, "y", &d);
    frames(s, 42, 10, 1, &d);
    assert_int_equal(marker(s, 52 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_string_equal(d.label, "y");
    assert_int_equal(d.n, 10);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_START_WHILE_OPEN), 1);
    /* too short */
    marker(s, 60 * DT_US, SODNF_SEGMENT_MARK_START, "z", &d);
    frames(s, 60, 2, 1, &d);
    assert_int_equal(marker(s, 62 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_TOO_SHORT), 1);
    /* the body disappears mid-movement: dropped, its END swallowed */
    marker(s, 70 * DT_US, SODNF_SEGMENT_MARK_START, "b", &d);
    frames(s, 70, 10, 1, &d);
    frames(s, 80, 5, 2, &d);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_BODY_LOST), 1);
    assert_int_equal(marker(s, 85 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), 1);
    /* a gap in the frames */
    marker(s, 100 * DT_US, SODNF_SEGMENT_MARK_START, "g", &d);
    frames(s, 100, 10, 2, &d);
    frames(s, 200, 10, 2, &d); /* 3 s later */
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_GAP), 1);
    marker(s, 210 * DT_US, SODNF_SEGMENT_MARK_END, "", &d);
    /* a START after a long pause is not a gap: the demo starts fresh */
    marker(s, 400 * DT_US, SODNF_SEGMENT_MARK_START, "late", &d);
    frames(s, 400, 10, 2, &d);
    assert_int_equal(marker(s, 410 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    /* unknown events change nothing */
    assert_int_equal(marker(s, 411 * DT_US, 7, "", &d), -1);
    /* unfinished at the end of the input */
    marker(s, 420 * DT_US, SODNF_SEGMENT_MARK_START, "u", &d);
    frames(s, 420, 10, 2, &d);
    assert_true(sodnf_segment_is_open(s));
    sodnf_segment_finish(s);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_UNFINISHED), 1);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_EMITTED), 3);
    /* CANCEL takes the open demonstration back: its END presents nothing */
    marker(s, 500 * DT_US, SODNF_SEGMENT_MARK_START, "c", &d);
    frames(s, 500, 10, 2, &d);
    assert_int_equal(marker(s, 510 * DT_US, SODNF_SEGMENT_MARK_CANCEL, "", &d), 0);
    assert_false(sodnf_segment_is_open(s));
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_CANCELLED), 1);
    uint64_t ews = sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START);
    assert_int_equal(marker(s, 511 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), ews + 1);
    /* and a cancel with nothing open is a stray end */
    assert_int_equal(marker(s, 512 * DT_US, SODNF_SEGMENT_MARK_CANCEL, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), ews + 2);
    assert_string_equal(sodnf_segment_reason_name(SODNF_SEGMENT_CANCELLED), "cancelled");
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_EMITTED), 3);
    sodnf_segment_destroy(s);
}

static void test_marker_limits(void **state)
{
    (void)state;
    sodnf_segment_params_t p;
    raw_params(&p);
    p.mode = SODNF_SEGMENT_MARKERS;
    p.max_frames = 30;
    char err[128];
    sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
    sodnf_segment_demo_t d;
    marker(s, 0, SODNF_SEGMENT_MARK_START, "long", &d);
    frames(s, 0, 40, 1, &d);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_TOO_LONG), 1);
    assert_int_equal(marker(s, 40 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), 0);
    /* exactly the capacity fits */
    marker(s, 50 * DT_US, SODNF_SEGMENT_MARK_START, "fits", &d);
    frames(s, 50, 30, 1, &d);
    assert_int_equal(marker(s, 80 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_int_equal(d.n, 30);
    /* a label too long is cut and counted */
    char big[300];
    memset(big, 'L', sizeof big - 1);
    big[sizeof big - 1] = 0;
    marker(s, 90 * DT_US, SODNF_SEGMENT_MARK_START, big, &d);
    frames(s, 90, 10, 1, &d);
    assert_int_equal(marker(s, 100 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_int_equal(strlen(d.label), SODNF_SEGMENT_LABEL_MAX - 1);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_LABEL_TRUNCATED), 1);
    /* a duplicate frame is ignored */
    marker(s, 110 * DT_US, SODNF_SEGMENT_MARK_START, "dup", &d);
    frames(s, 110, 10, 1, &d);
    frames(s, 119, 1, 1, &d);
    assert_int_equal(marker(s, 120 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_int_equal(d.n, 10);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_DUPLICATE), 1);
    sodnf_segment_destroy(s);
}

static void test_auto_mode(void **state)
{
    (void)state;
    sodnf_segment_t *s = make(SODNF_SEGMENT_AUTO, 0);
    double x[200];
    profile(x, 200, 40, 90, 0.6);
    got_t g = {0};
    feed(s, x, 200, 1, &g);
    assert_int_equal(g.n, 1); /* by speed, before any marker */
    /* a stray END changes nothing: the speed still segments */
    sodnf_segment_demo_t d;
    assert_int_equal(marker(s, 230 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 0);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_END_WITHOUT_START), 1);
    memset(&g, 0, sizeof g);
    double z[200];
    profile(z, 200, 40, 90, 0.6);
    for (int i = 0; i < 200; i++) {
        sodnf_arm_result_t r = frame_at(z[i]);
        g.n += sodnf_segment_frame(s, (int64_t)(240 + i) * DT_US, 1, &r, &d) == 1;
    }
    assert_int_equal(g.n, 1);
    /* a speed demonstration open when the first START comes is superseded */
    for (int i = 440; i < 450; i++) {
        sodnf_arm_result_t r = frame_at(z[199] + (i - 439) * 0.02);
        sodnf_segment_frame(s, (int64_t)i * DT_US, 1, &r, &d);
    }
    assert_true(sodnf_segment_is_open(s));
    /* the START hands the boundaries to the markers */
    marker(s, 450 * DT_US, SODNF_SEGMENT_MARK_START, "m", &d);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_SUPERSEDED), 1);
    frames(s, 450, 10, 1, &d);
    assert_int_equal(marker(s, 460 * DT_US, SODNF_SEGMENT_MARK_END, "", &d), 1);
    assert_string_equal(d.label, "m");
    /* from now on, speed alone no longer segments */
    memset(&g, 0, sizeof g);
    double y[200];
    profile(y, 200, 40, 90, 0.6);
    for (int i = 0; i < 200; i++) {
        sodnf_arm_result_t r = frame_at(y[i]);
        assert_int_equal(sodnf_segment_frame(s, (int64_t)(500 + i) * DT_US, 1, &r, &d), 0);
    }
    sodnf_segment_destroy(s);
}

/* Tracker noise on a still hand: frame-to-frame speeds cross speed_on, a
 * speed over 8 frames does not, and a real movement is still found. */
static void test_speed_window_smooths_noise(void **state)
{
    (void)state;
    double x[300];
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 4);
    profile(x, 300, 150, 200, 0.6);
    for (int i = 0; i < 300; i++)
        x[i] += 0.008 * sodnf_rng_normal(&r); /* 8 mm: ~0.34 m/s frame to frame */
    int counts[2], first_raw = -1;
    for (int k = 0; k < 2; k++) {
        sodnf_segment_params_t p;
        raw_params(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.pad_frames = 0;
        p.speed_window = k ? 8 : 1;
        got_t g;
        sodnf_segment_t *s = feed_new(&p, x, 300, &g);
        counts[k] = g.n;
        if (!k && g.n)
            first_raw = g.first[0];
        if (k) {
            assert_int_equal(g.n, 1);
            /* found within the window's delay */
            assert_true(g.first[0] >= 145 && g.first[0] <= 155);
            assert_true(g.last[0] >= 195 && g.last[0] <= 210);
        }
        sodnf_segment_destroy(s);
    }
    /* unsmoothed, the noise starts a "movement" long before the real one
     * (or makes several, or one that never ends) */
    assert_true(counts[0] != 1 || first_raw < 140);
}

/* Hand-worked: a hand that jitters +-1 cm on alternate frames moves 0.6 m/s
 * frame to frame, but the means of two consecutive positions do not move at
 * all, so speed_smooth 2 sees only the real movement; and a constant
 * velocity is unchanged by the smoothing (the means move as the hand does). */
static void test_speed_smooth_cancels_jitter(void **state)
{
    (void)state;
    double x[300];
    profile(x, 300, 150, 200, 0.6);
    for (int i = 0; i < 300; i++)
        x[i] += (i % 2 ? 0.01 : -0.01);
    for (int k = 0; k < 2; k++) {
        sodnf_segment_params_t p;
        raw_params(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.pad_frames = 0;
        p.speed_smooth = k ? 2 : 1;
        got_t g;
        sodnf_segment_t *s = feed_new(&p, x, 300, &g);
        if (k) {
            assert_int_equal(g.n, 1);
            assert_true(g.first[0] >= 149 && g.first[0] <= 153);
            assert_true(g.last[0] >= 199 && g.last[0] <= 206);
        } else {
            /* the jitter alone is a "movement" from the first frames that
             * never ends, so the real one is never found on its own */
            assert_int_equal(g.n, 0);
        }
        sodnf_segment_destroy(s);
    }
    /* constant 0.6 m/s from frame 0: onset after on_frames, whatever the
     * smoothing (0.6 > speed_on both ways) */
    profile(x, 300, 0, 100, 0.6);
    for (int m = 1; m <= 4; m++) {
        sodnf_segment_params_t p;
        raw_params(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.pad_frames = 0;
        p.speed_smooth = m;
        p.speed_window = 3;
        p.speed_full_window = 0; /* a speed from the second frame on */
        got_t g;
        sodnf_segment_t *s = feed_new(&p, x, 300, &g);
        assert_int_equal(g.n, 1);
        assert_true(g.first[0] <= 1);
        sodnf_segment_destroy(s);
        /* with the whole window asked for, nothing is known before frame
         * w + m - 1: the onset is found no earlier than the speed is */
        p.speed_full_window = 1;
        s = feed_new(&p, x, 300, &g);
        assert_int_equal(g.n, 1);
        print_message("full window, smooth %d: first %d\n", m, g.first[0]);
        assert_true(g.first[0] >= 1 && g.first[0] <= 3 + m - 1);
        /* the end lags by the window and the smoothing, no more */
        assert_true(g.last[0] >= 99 && g.last[0] <= 100 + 3 + m);
        sodnf_segment_destroy(s);
    }
    sodnf_segment_params_t p;
    sodnf_segment_params_default(&p);
    p.speed_smooth = 0;
    char err[128] = "";
    assert_null(sodnf_segment_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "speed_smooth"));
}

/* speed_rate: the window's frame counts are for that rate. At 15 Hz the
 * defaults' 10 and 5 frames become 5 and 3 (the same 0.33 s and 0.17 s,
 * 2.5 rounded away from zero), so a 15 Hz stream gives exactly the
 * segments of speed_rate 0 with those counts; at 30 Hz nothing changes. */
static void test_speed_rate_scales_the_window(void **state)
{
    (void)state;
    enum { N = 300 };
    for (int hz = 15; hz <= 30; hz += 15) {
        int64_t dt = 1000000 / hz;
        got_t g[2];
        for (int k = 0; k < 2; k++) {
            sodnf_segment_params_t p;
            sodnf_segment_params_default(&p);
            p.mode = SODNF_SEGMENT_SPEED;
            if (k) { /* the counts as the rate gives them, unscaled */
                p.speed_rate = 0;
                p.speed_window = hz == 15 ? 5 : 10;
                p.speed_smooth = hz == 15 ? 3 : 5;
            }
            char err[128];
            sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
            assert_non_null(s);
            memset(&g[k], 0, sizeof g[k]);
            double pos = 0;
            for (int i = 0; i < N; i++) {
                /* two reaches of 0.4 m at 0.8 m/s, with rests between */
                double t = (double)i / hz;
                if ((t >= 3 && t < 3.5) || (t >= 8 && t < 8.5))
                    pos += 0.8 / hz;
                sodnf_arm_result_t r = frame_at(pos);
                sodnf_segment_demo_t d;
                if (sodnf_segment_frame(s, (int64_t)i * dt, 1, &r, &d)) {
                    g[k].first[g[k].n] = (int)(d.utime[0] / dt);
                    g[k].last[g[k].n] = (int)(d.utime[d.n - 1] / dt);
                    g[k].n++;
                }
            }
            sodnf_segment_destroy(s);
        }
        assert_int_equal(g[0].n, 2);
        assert_int_equal(g[0].n, g[1].n);
        for (int q = 0; q < g[0].n; q++) {
            assert_int_equal(g[0].first[q], g[1].first[q]);
            assert_int_equal(g[0].last[q], g[1].last[q]);
        }
    }
}

/* Camera-grade jitter (sd 5 and 10 mm per axis, each frame its own draw)
 * on a stream of rests, tracking jumps of 10 cm (the body re-acquired a
 * little elsewhere, or two recordings meeting) and two real movements of 0.5 m at 0.5 m/s: at the defaults
 * the two movements are found and no demonstration lies on a jump.
 * Without the tracker's typical step taken off every step, jitter's path
 * hides the one big step, and each jump is a "movement" of its own. */
static void test_jitter_and_jumps(void **state)
{
    (void)state;
    enum { N = 420 };
    double x[N];
    const int jumps[3] = {60, 210, 360};
    for (int i = 0; i < N; i++) {
        double pos = 0;
        if (i >= 120)
            pos += 0.5 * (i < 150 ? (i - 119) / 30.0 : 1);
        if (i >= 270)
            pos -= 0.5 * (i < 300 ? (i - 269) / 30.0 : 1);
        x[i] = pos;
    }
    const double sd[2] = {0.005, 0.01};
    for (int k = 0; k < 2; k++) {
        double jx[N];
        for (int i = 0; i < N; i++) /* +J at 60, -J at 210, +J at 360 */
            jx[i] = x[i] + 0.1 * ((i >= 60) - (i >= 210) + (i >= 360));
        sodnf_segment_params_t p;
        sodnf_segment_params_default(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        char err[128];
        sodnf_segment_t *s = sodnf_segment_create(&p, err, sizeof err);
        assert_non_null(s);
        sodnf_rng_t r;
        sodnf_rng_seed(&r, 17);
        int nd = 0, first[8], last[8];
        for (int i = 0; i < N; i++) {
            sodnf_arm_result_t f = frame_at(jx[i]);
            for (int c = 0; c < 3; c++)
                f.hand[0][c] += sd[k] * sodnf_rng_normal(&r);
            sodnf_segment_demo_t d;
            if (sodnf_segment_frame(s, (int64_t)i * DT_US, 1, &f, &d) && nd < 8) {
                first[nd] = (int)(d.utime[0] / DT_US);
                last[nd] = (int)(d.utime[d.n - 1] / DT_US);
                nd++;
            }
        }
        print_message("jitter %.0f mm: %d found, %llu jumps dropped\n", sd[k] * 1000, nd,
                      (unsigned long long)sodnf_segment_count(s, SODNF_SEGMENT_JUMP));
        assert_int_equal(nd, 2);
        /* the movements, give or take the speed window's smear */
        assert_true(first[0] >= 105 && first[0] <= 125 && last[0] >= 145 && last[0] <= 165);
        assert_true(first[1] >= 255 && first[1] <= 275 && last[1] >= 295 && last[1] <= 315);
        for (int j = 0; j < 3; j++)
            for (int q = 0; q < nd; q++)
                assert_false(first[q] <= jumps[j] + 5 && last[q] >= jumps[j] - 5);
        sodnf_segment_destroy(s);
    }
}

/* The defaults on a tracker with 2 cm of noise per axis: frame-to-frame
 * that is ~1.5 m/s of apparent speed on a still hand, far above any fixed
 * threshold a real movement would cross; the smoothed speed and the
 * thresholds taken from the noise floor still find each movement, with
 * its ends where the hand really starts and stops. */
static void test_defaults_follow_noise_floor(void **state)
{
    (void)state;
    enum { N = 900 };
    static double x[N];
    int on[3] = {150, 400, 650}, off[3] = {210, 460, 710};
    double pos = 0;
    for (int i = 0; i < N; i++) {
        for (int k = 0; k < 3; k++)
            if (i >= on[k] && i < off[k])
                pos += (k % 2 ? -0.8 : 0.8) / HZ;
        x[i] = pos;
    }
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 11);
    for (int i = 0; i < N; i++)
        x[i] += 0.02 * sodnf_rng_normal(&r);
    sodnf_segment_params_t p;
    sodnf_segment_params_default(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    p.pad_frames = 0;
    got_t g;
    sodnf_segment_t *s = feed_new(&p, x, N, &g);
    sodnf_segment_destroy(s);
    assert_int_equal(g.n, 3);
    for (int k = 0; k < 3; k++) {
        /* within a third of a second (10 frames) of the true ends */
        assert_true(abs(g.first[k] - on[k]) <= 10);
        assert_true(abs(g.last[k] - off[k]) <= 10);
    }
    /* the same stream with the fixed thresholds and no smoothing: the
     * noise is one endless "movement" */
    raw_params(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    got_t g0;
    sodnf_segment_destroy(feed_new(&p, x, N, &g0));
    assert_int_equal(g0.n, 0);
    /* the hysteresis of the floor multiples is checked like the fixed one */
    sodnf_segment_params_default(&p);
    p.noise_off = p.noise_on;
    char err[128];
    assert_null(sodnf_segment_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "noise_off"));
}

/* A tracker jump: the hand still, then 0.3 m away from one frame to the
 * next, then still. The smoothed speed makes a short "movement" of it;
 * its path is one step, so it is dropped and counted, unless
 * max_jump_share is 1. A real movement of the same length is kept. */
static void test_jump_is_not_a_movement(void **state)
{
    (void)state;
    double x[200];
    for (int i = 0; i < 200; i++)
        x[i] = i < 100 ? 0 : 0.3;
    for (int k = 0; k < 2; k++) {
        sodnf_segment_params_t p;
        sodnf_segment_params_default(&p);
        p.mode = SODNF_SEGMENT_SPEED;
        p.max_jump_share = k ? 1 : 0.5;
        got_t g;
        sodnf_segment_t *s = feed_new(&p, x, 200, &g);
        assert_int_equal(g.n, k ? 1 : 0);
        assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_JUMP), k ? 0 : 1);
        sodnf_segment_destroy(s);
    }
    profile(x, 200, 100, 110, 0.9); /* 0.3 m over 10 frames */
    sodnf_segment_params_t p;
    sodnf_segment_params_default(&p);
    p.mode = SODNF_SEGMENT_SPEED;
    got_t g;
    sodnf_segment_t *s = feed_new(&p, x, 200, &g);
    assert_int_equal(g.n, 1);
    assert_int_equal(sodnf_segment_count(s, SODNF_SEGMENT_JUMP), 0);
    sodnf_segment_destroy(s);
}

static void test_bad_params(void **state)
{
    (void)state;
    sodnf_segment_params_t p;
    char err[128] = "";
    sodnf_segment_params_default(&p);
    p.speed_off = p.speed_on;
    assert_null(sodnf_segment_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "speed_off"));
    sodnf_segment_params_default(&p);
    p.min_frames = 1000;
    assert_null(sodnf_segment_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "min_frames"));
    sodnf_segment_params_default(&p);
    p.max_frames = 1;
    assert_null(sodnf_segment_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "max_frames"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_speed_onset_offset), cmocka_unit_test(test_speed_hysteresis_and_sequence),
        cmocka_unit_test(test_two_hands_left_only),
        cmocka_unit_test(test_min_rest_keeps_a_pause_inside),
        cmocka_unit_test(test_speed_too_long),     cmocka_unit_test(test_markers),
        cmocka_unit_test(test_marker_limits),      cmocka_unit_test(test_auto_mode),
        cmocka_unit_test(test_speed_window_smooths_noise), cmocka_unit_test(test_speed_smooth_cancels_jitter),
        cmocka_unit_test(test_jitter_and_jumps),
        cmocka_unit_test(test_speed_rate_scales_the_window),
        cmocka_unit_test(test_defaults_follow_noise_floor), cmocka_unit_test(test_jump_is_not_a_movement),
        cmocka_unit_test(test_onset_walked_back_end_trimmed),
        cmocka_unit_test(test_next_onset_in_the_last_ends_tail),
        cmocka_unit_test(test_bad_params),
    };
    return cmocka_run_group_tests_name("segment", tests, NULL, NULL);
}
