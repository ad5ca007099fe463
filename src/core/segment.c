/*
 * Demonstration boundaries (docs/model.md §4): markers, or the faster
 * hand's speed with hysteresis, into a buffer of fixed capacity.
 */
#include "sodnf/segment.h"
#include "select.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { IDLE, OPEN, DISCARD };

struct sodnf_segment {
    sodnf_segment_params_t p;
    int cap, look;    /* buffer frames; speed look-back frames */
    int64_t *utime;
    double *theta;
    unsigned *valid;
    double *step; /* m: the hand's distance from the frame before (0: none) */
    double *vel;  /* m/s: the speed known when the frame came (its centre is
                   * lag frames back); NaN where none */
    int n, state, markers;
    int tail_from, tail_n; /* after a speed end: frames past it, the next look-back */
    /* per hand (arm slot): with two arms the faster hand moves the demonstration */
    double last_hand[SODNF_ARM_MAX_ARMS][3], cur_step, cur_vel;
    unsigned have_hand; /* bit s: last_hand[s] holds a position */
    int have_last;    /* last frame: for speed, body and duplicates */
    int64_t last_utime, body;
    /* the last speed_window hand positions, for a smoothed speed; a hand
     * missing in a frame keeps its last position there; hist_seen[s]:
     * how many of the newest positions are hand s's own */
    double hist_pos[SODNF_SEGMENT_MAX_WINDOW][SODNF_ARM_MAX_ARMS][3];
    int64_t hist_t[SODNF_SEGMENT_MAX_WINDOW];
    int hist_n, hist_i, hist_seen[SODNF_ARM_MAX_ARMS];
    /* the last noise_window speeds, for the noise floor */
    double spd[SODNF_SEGMENT_NOISE_MAX];
    int spd_n, spd_i;
    /* the last noise_window frame-to-frame hand steps (the larger hand's;
     * 0 for a frame without one), for the jump rule's typical step */
    double stp[SODNF_SEGMENT_NOISE_MAX];
    int stp_n, stp_i;
    int lag; /* frames the speed's centre trails the newest frame */
    /* the speed window and smoothing in frames at the tracker's rate
     * (speed_rate): measured from the first intervals, then fixed */
    int w, m, rate_n;
    int64_t rate_dt[8];
    int above, below;
    char label[SODNF_SEGMENT_LABEL_MAX];
    int64_t demo_body;
    uint64_t count[SODNF_SEGMENT_REASON_COUNT];
};

#define K(name, type, lo, hi, unit, doc) \
    {#name, type, offsetof(sodnf_segment_params_t, name), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    {"segment_mode", SODNF_CONFIG_ENUM, offsetof(sodnf_segment_params_t, mode), 0, 2, "",
     "demonstration boundaries: speed until the first marker, markers only, speed only",
     "auto|markers|speed"},
    K(max_frames, SODNF_CONFIG_INT, 2, 1 << 20, "frames", "capacity: the longest demonstration"),
    K(min_frames, SODNF_CONFIG_INT, 2, 1 << 20, "frames", "fewest frames of a demonstration"),
    K(min_duration, SODNF_CONFIG_DOUBLE, 0, 3600, "s", "shortest demonstration"),
    K(max_duration, SODNF_CONFIG_DOUBLE, 0.01, 3600, "s", "longest demonstration"),
    K(max_gap, SODNF_CONFIG_DOUBLE, 0.001, 3600, "s", "longest gap between frames of a demonstration"),
    K(speed_on, SODNF_CONFIG_DOUBLE, 0, 100, "m/s", "hand speed that starts a movement"),
    K(speed_off, SODNF_CONFIG_DOUBLE, 0, 100, "m/s", "hand speed that ends it"),
    K(on_frames, SODNF_CONFIG_INT, 1, 1000, "frames", "consecutive fast frames to start"),
    K(off_frames, SODNF_CONFIG_INT, 1, 1000, "frames", "consecutive slow frames to end"),
    K(min_rest, SODNF_CONFIG_DOUBLE, 0, 60, "s",
      "and slow for this long: a shorter pause inside a movement is no end (0: off_frames alone)"),
    K(pad_frames, SODNF_CONFIG_INT, 0, 1000, "frames", "frames kept before onset and after offset"),
    K(back_frames, SODNF_CONFIG_INT, 0, 300, "frames",
      "an onset is walked back this far at most while the speed stays above the end threshold"),
    K(trim_frames, SODNF_CONFIG_INT, 0, SODNF_SEGMENT_MAX_WINDOW, "frames",
      "the end pulled in by this much (the speed window's smear)"),
    K(speed_smooth, SODNF_CONFIG_INT, 1, SODNF_SEGMENT_MAX_WINDOW / 2, "frames",
      "the speed's two ends are the means of this many positions (1: single positions)"),
    K(speed_window, SODNF_CONFIG_INT, 1, SODNF_SEGMENT_MAX_WINDOW / 2, "frames",
      "hand speed over this many frames (1: frame to frame; more smooths tracker noise)"),
    K(noise_on, SODNF_CONFIG_DOUBLE, 0, 100, "x floor",
      "start threshold as a multiple of the noise floor, if above speed_on (0: fixed)"),
    K(noise_off, SODNF_CONFIG_DOUBLE, 0, 100, "x floor",
      "end threshold as a multiple of the noise floor, if above speed_off (0: fixed)"),
    K(max_jump_share, SODNF_CONFIG_DOUBLE, 0.01, 1, "",
      "drop a speed demonstration whose largest hand step is this share of its path (1: keep)"),
    K(noise_window, SODNF_CONFIG_INT, 16, SODNF_SEGMENT_NOISE_MAX, "frames",
      "noise floor: 20th percentile of the speeds of this many frames"),
    K(jump_min_path, SODNF_CONFIG_DOUBLE, 0, 100, "m",
      "a jump with at least this much hand path besides it is a movement that holds one (kept)"),
    K(speed_rate, SODNF_CONFIG_DOUBLE, 0, 1000, "Hz",
      "the rate speed_window and speed_smooth are given for; at another measured rate they hold the same time (0: frames as given)"),
    K(speed_full_window, SODNF_CONFIG_BOOL, 0, 1, "",
      "no speed until the whole window is seen (after a start, a gap or a new body; 0: any part)"),
};
#undef K

static const char *names[SODNF_SEGMENT_REASON_COUNT] = {
    "emitted", "too_short", "too_long",   "end_without_start", "start_while_open", "body_lost",
    "gap",     "superseded", "unfinished", "label_truncated",   "duplicate",        "jump",
    "cancelled"};

const char *sodnf_segment_reason_name(int r)
{
    return r >= 0 && r < SODNF_SEGMENT_REASON_COUNT ? names[r] : "unknown";
}
uint64_t sodnf_segment_count(const sodnf_segment_t *s, int r)
{
    return r >= 0 && r < SODNF_SEGMENT_REASON_COUNT ? s->count[r] : 0;
}
int sodnf_segment_by_markers(const sodnf_segment_t *s) { return s->markers; }
int sodnf_segment_is_open(const sodnf_segment_t *s) { return s->state == OPEN; }

int sodnf_segment_open_view(const sodnf_segment_t *s, sodnf_segment_demo_t *out)
{
    if (s->state != OPEN || s->n < 2)
        return 0;
    out->n = s->n;
    out->utime = s->utime;
    out->theta = s->theta;
    out->valid = s->valid;
    out->label = s->label;
    out->by_marker = s->markers;
    out->body_id = s->demo_body;
    return 1;
}

const sodnf_config_key_t *sodnf_segment_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_segment_params_default(sodnf_segment_params_t *p)
{
    p->mode = SODNF_SEGMENT_AUTO;
    p->max_frames = 900; /* 30 s at 30 Hz */
    p->min_frames = 5;
    p->min_duration = 0.2;
    p->max_duration = 20;
    p->max_gap = 0.5;
    p->speed_on = 0.25;
    p->speed_off = 0.06; /* chosen on MSR Action3D and UTKinect streams (docs/results.md) */
    p->on_frames = 3;
    p->off_frames = 5;
    p->min_rest = 0;
    p->pad_frames = 3;
    p->back_frames = 15; /* half a second */
    p->trim_frames = 3;
    /* measured on simulated streams at 5-20 mm of tracker noise (make
     * eval-seg, docs/results.md): a speed over 10 frames between means of 5
     * positions, thresholds 2.5 and 1.2 times the noise floor (with the
     * onset walked back to the end threshold, a high start threshold no
     * longer costs the slow start of a movement) */
    p->speed_window = 10;
    p->speed_smooth = 5;
    p->noise_on = 2.5;
    p->noise_off = 1.5;
    p->noise_window = 90; /* 3 s at 30 Hz: spans a rest between movements */
    p->max_jump_share = 0.5;
    p->speed_full_window = 1;
    p->speed_rate = 30; /* the window's 10 frames are 0.33 s at any rate */
    p->jump_min_path = 0.1; /* chosen on the MSR and UTKinect streams of make eval-seg (0.05-0.2) */
}

int sodnf_segment_params_validate(const sodnf_segment_params_t *p, char *err, size_t errlen)
{
    if (sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen) < 0)
        return -1;
    if (p->mode < SODNF_SEGMENT_AUTO || p->mode > SODNF_SEGMENT_SPEED) {
        snprintf(err, errlen, "segment_mode: %d is not auto, markers or speed", p->mode);
        return -1;
    }
    if (p->min_frames > p->max_frames) {
        snprintf(err, errlen, "min_frames: %d exceeds max_frames %d", p->min_frames, p->max_frames);
        return -1;
    }
    if (p->min_duration > p->max_duration) {
        snprintf(err, errlen, "min_duration: %g exceeds max_duration %g", p->min_duration,
                 p->max_duration);
        return -1;
    }
    if (p->noise_on > 0 && !(p->noise_off < p->noise_on)) {
        snprintf(err, errlen, "noise_off: %g must be below noise_on %g (hysteresis)", p->noise_off,
                 p->noise_on);
        return -1;
    }
    if (!(p->speed_off < p->speed_on)) {
        snprintf(err, errlen, "speed_off: %g must be below speed_on %g (hysteresis)",
                 p->speed_off, p->speed_on);
        return -1;
    }
    return 0;
}

void sodnf_segment_destroy(sodnf_segment_t *s)
{
    if (!s)
        return;
    free(s->utime);
    free(s->theta);
    free(s->valid);
    free(s->step);
    free(s->vel);
    free(s);
}

sodnf_segment_t *sodnf_segment_create(const sodnf_segment_params_t *p, char *err, size_t errlen)
{
    if (sodnf_segment_params_validate(p, err, errlen) < 0)
        return NULL;
    sodnf_segment_t *s = calloc(1, sizeof *s);
    if (!s)
        goto fail;
    s->p = *p;
    /* the speed at a frame is centred (speed_window + speed_smooth - 1) / 2
     * frames back: onsets and offsets are moved back by that much */
    s->w = p->speed_window;
    s->m = p->speed_smooth;
    s->lag = (p->speed_window + p->speed_smooth - 1) / 2;
    /* room for the longest lag a measured rate can give */
    s->look = p->pad_frames + p->on_frames + SODNF_SEGMENT_MAX_WINDOW / 2 + p->back_frames;
    s->cap = p->max_frames + s->look;
    s->utime = malloc(sizeof(int64_t) * (size_t)s->cap);
    s->theta = malloc(sizeof(double) * SODNF_ARM_FRAME_ANGLES * (size_t)s->cap);
    s->valid = malloc(sizeof(unsigned) * (size_t)s->cap);
    s->step = malloc(sizeof(double) * (size_t)s->cap);
    s->vel = malloc(sizeof(double) * (size_t)s->cap);
    if (!s->utime || !s->theta || !s->valid || !s->step || !s->vel)
        goto fail;
    s->markers = p->mode == SODNF_SEGMENT_MARKERS;
    return s;
fail:
    snprintf(err, errlen, "out of memory (max_frames %d)", p->max_frames);
    sodnf_segment_destroy(s);
    return NULL;
}

static void drop(sodnf_segment_t *s, int reason)
{
    s->count[reason]++;
    s->n = 0;
    s->tail_n = 0;
    s->below = s->above = 0;
    /* markers in charge: the dropped demonstration's END is still coming */
    s->state = s->markers ? DISCARD : IDLE;
}

/* Remove the first k frames. */
static void shift(sodnf_segment_t *s, int k)
{
    if (k <= 0)
        return;
    s->n -= k;
    memmove(s->utime, s->utime + k, sizeof(int64_t) * (size_t)s->n);
    memmove(s->theta, s->theta + (size_t)k * SODNF_ARM_FRAME_ANGLES,
            sizeof(double) * SODNF_ARM_FRAME_ANGLES * (size_t)s->n);
    memmove(s->valid, s->valid + k, sizeof(unsigned) * (size_t)s->n);
    memmove(s->step, s->step + k, sizeof(double) * (size_t)s->n);
    memmove(s->vel, s->vel + k, sizeof(double) * (size_t)s->n);
}

static void append(sodnf_segment_t *s, int64_t utime, const sodnf_arm_result_t *r)
{
    s->utime[s->n] = utime;
    memcpy(s->theta + (size_t)s->n * SODNF_ARM_FRAME_ANGLES, r->theta, sizeof r->theta);
    s->valid[s->n] = r->valid;
    s->step[s->n] = s->cur_step;
    s->vel[s->n] = s->cur_vel;
    s->n++;
}

/* Emit the first `keep` frames if long enough. The frames after them
 * (a speed end is found frames late) are the look-back of what follows:
 * moved to the front at the next call, once the views are no longer read. */
static int emit(sodnf_segment_t *s, int keep, sodnf_segment_demo_t *out)
{
    s->state = IDLE;
    s->above = s->below = 0;
    s->tail_from = keep;
    s->tail_n = s->n - keep;
    double dur = keep > 0 ? (s->utime[keep - 1] - s->utime[0]) * 1e-6 : 0;
    if (keep < s->p.min_frames || dur < s->p.min_duration) {
        s->count[SODNF_SEGMENT_TOO_SHORT]++;
        s->n = 0;
        return 0;
    }
    if (!s->markers && s->p.max_jump_share < 1) {
        /* The jump is the largest raw step; the path it is weighed against
         * must not grow with a camera's jitter, which adds to every frame's
         * step: the larger of two that do not, the frame steps less the
         * tracker's typical step (the 70th percentile of the last
         * noise_window steps) and the windowed speed's path (smoothed over
         * the speed window; it undercounts a movement that turns within the
         * window, which the first does not). A frame's speed comes lag
         * frames after it: that look reaches past the end. */
        double noise = 0;
        if (s->stp_n >= 16) {
            double a[SODNF_SEGMENT_NOISE_MAX];
            memcpy(a, s->stp, sizeof(double) * (size_t)s->stp_n);
            noise = sodnf_select_kth(a, s->stp_n, s->stp_n * 7 / 10);
        }
        double steps = 0, smooth = 0, big = 0; /* the first frame's step leads into it */
        for (int i = 1; i < keep; i++) {
            double x = s->step[i] - noise;
            steps += x > 0 ? x : 0;
            if (s->step[i] > big)
                big = s->step[i];
        }
        int upto = keep + s->lag < s->n ? keep + s->lag : s->n;
        for (int i = 1; i < upto; i++)
            if (isfinite(s->vel[i]))
                smooth += s->vel[i] * (double)(s->utime[i] - s->utime[i - 1]) * 1e-6;
        double path = steps > smooth ? steps : smooth;
        /* what moved besides the jump, on the windowed speed (the jump
         * adds its size to it; a spiky tracker's frame steps would count
         * their spikes) */
        double rest_path = smooth - big;
        if (path > 0 && big > s->p.max_jump_share * path && rest_path < s->p.jump_min_path) {
            s->count[SODNF_SEGMENT_JUMP]++;
            s->n = 0;
            return 0;
        }
    }
    out->n = keep;
    out->utime = s->utime;
    out->theta = s->theta;
    out->valid = s->valid;
    out->label = s->label;
    out->by_marker = s->markers;
    out->body_id = s->demo_body;
    s->count[SODNF_SEGMENT_EMITTED]++;
    s->n = 0; /* the views stay valid: nothing is written until the next call */
    return 1;
}

/* The 20th percentile of the kept speeds (quickselect on a copy: at most
 * SODNF_SEGMENT_NOISE_MAX values on the stack, nothing allocated). */
static double noise_floor(const sodnf_segment_t *s)
{
    double a[SODNF_SEGMENT_NOISE_MAX];
    int n = s->spd_n, k = n / 5;
    memcpy(a, s->spd, sizeof(double) * (size_t)n);
    return sodnf_select_kth(a, n, k);
}

/* The tracker's rate, from the median of its first eight frame intervals:
 * the speed window and smoothing given for speed_rate are scaled to the
 * same time at it (a 15 Hz tracker's window holds half the frames of a
 * 30 Hz one's), and the lag follows. */
static void set_rate(sodnf_segment_t *s)
{
    int64_t a[8];
    memcpy(a, s->rate_dt, sizeof a);
    for (int i = 1; i < 8; i++) /* insertion sort: eight values */
        for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
            int64_t t = a[j];
            a[j] = a[j - 1];
            a[j - 1] = t;
        }
    double hz = 2e6 / (double)(a[3] + a[4]), k = hz / s->p.speed_rate;
    int w = (int)lround(s->p.speed_window * k), m = (int)lround(s->p.speed_smooth * k);
    int cap = SODNF_SEGMENT_MAX_WINDOW / 2;
    s->w = w < 1 ? 1 : w > cap ? cap : w;
    s->m = m < 1 ? 1 : m > cap ? cap : m;
    s->lag = (s->w + s->m - 1) / 2;
}

int sodnf_segment_frame(sodnf_segment_t *s, int64_t utime, int64_t body, const sodnf_arm_result_t *r,
                  sodnf_segment_demo_t *out)
{
    s->cur_vel = NAN;
    if (s->tail_n > 0 && s->state == IDLE && s->n == 0) {
        s->n = s->tail_from + s->tail_n;
        shift(s, s->tail_from);
    }
    s->tail_n = 0;
    int64_t max_gap = (int64_t)(s->p.max_gap * 1e6);
    int speed_known = 0, lost_or_gap = 0;
    double v = 0;
    if (s->have_last) {
        if (utime == s->last_utime && body == s->body) {
            s->count[SODNF_SEGMENT_DUPLICATE]++;
            return 0;
        }
        int lost = body != s->body;
        int gap = utime < s->last_utime || utime - s->last_utime > max_gap;
        lost_or_gap = lost || gap;
        if (s->state == OPEN && s->n > 0 && (lost || gap))
            drop(s, lost ? SODNF_SEGMENT_BODY_LOST : SODNF_SEGMENT_GAP);
        if (lost || gap) { /* the speed look-back does not span them */
            if (s->state == IDLE)
                s->n = 0;
            s->above = 0;
            s->hist_n = 0;
            s->have_hand = 0;
            memset(s->hist_seen, 0, sizeof s->hist_seen);
        }
    }
    /* speed over the window: from the oldest position kept to this one;
     * with speed_smooth > 1 both ends are the means of that many positions
     * (tracker noise averages out; a movement does not). Each hand's own;
     * the faster one counts. */
    if (s->p.speed_rate > 0 && s->rate_n < 8 && s->have_last && utime > s->last_utime && !lost_or_gap) {
        s->rate_dt[s->rate_n++] = utime - s->last_utime;
        if (s->rate_n == 8)
            set_rate(s);
    }
    int w = s->w, m = s->m, arms = r->arms > 1 ? SODNF_ARM_MAX_ARMS : 1;
    for (int h = 0; h < arms; h++) {
        int known = r->hands >> h & 1;
        const double *pos = known ? r->hand[h] : s->last_hand[h];
        if (!known && !(s->have_hand >> h & 1))
            s->hist_seen[h] = 0; /* never seen since the look-back began */
        else if (s->hist_seen[h] <= SODNF_SEGMENT_MAX_WINDOW)
            s->hist_seen[h]++;
        memcpy(s->hist_pos[s->hist_i][h], pos, sizeof s->hist_pos[0][0]);
    }
    s->hist_t[s->hist_i] = utime;
    int have = s->hist_n + 1; /* positions kept, this one included */
    for (int h = 0; h < arms; h++) {
        int hv = have < s->hist_seen[h] ? have : s->hist_seen[h];
        /* no speed before the whole window is there: a shorter one (after
         * a start, a gap or a new body) measures the tracker's frame-to-
         * frame noise, which a camera makes fast enough to start a
         * "movement" */
        if (hv <= 1 || (s->p.speed_full_window && hv < w + m))
            continue;
        int back = hv - 1 < w ? hv - 1 : w;
        int mm = m < hv - back ? m : hv - back;
        double a[3] = {0}, b[3] = {0}, ta = 0, tb = 0;
        for (int j = 0; j < mm; j++) {
            int ka = (s->hist_i - j + SODNF_SEGMENT_MAX_WINDOW) % SODNF_SEGMENT_MAX_WINDOW;
            int kb = (s->hist_i - back - j + SODNF_SEGMENT_MAX_WINDOW) % SODNF_SEGMENT_MAX_WINDOW;
            for (int i = 0; i < 3; i++) {
                a[i] += s->hist_pos[ka][h][i];
                b[i] += s->hist_pos[kb][h][i];
            }
            ta += (double)s->hist_t[ka];
            tb += (double)s->hist_t[kb];
        }
        double d2 = 0;
        for (int i = 0; i < 3; i++)
            d2 += (a[i] - b[i]) / mm * (a[i] - b[i]) / mm;
        double vh = sqrt(d2) / ((ta - tb) / mm * 1e-6);
        if (!speed_known || vh > v || !isfinite(vh))
            v = vh;
        speed_known = 1;
    }
    s->hist_i = (s->hist_i + 1) % SODNF_SEGMENT_MAX_WINDOW;
    if (s->hist_n < SODNF_SEGMENT_MAX_WINDOW)
        s->hist_n++;
    s->cur_step = 0; /* the larger hand step: the jump rule's */
    for (int h = 0; h < arms; h++) {
        if (!(r->hands >> h & 1))
            continue;
        double d2 = 0;
        for (int i = 0; i < 3; i++)
            d2 += (r->hand[h][i] - s->last_hand[h][i]) * (r->hand[h][i] - s->last_hand[h][i]);
        if ((s->have_hand >> h & 1) && sqrt(d2) > s->cur_step)
            s->cur_step = sqrt(d2);
        memcpy(s->last_hand[h], r->hand[h], sizeof s->last_hand[h]);
        s->have_hand |= 1u << h;
    }
    if (s->have_hand) {
        s->stp[s->stp_i] = s->cur_step;
        s->stp_i = (s->stp_i + 1) % s->p.noise_window;
        if (s->stp_n < s->p.noise_window)
            s->stp_n++;
    }
    s->have_last = 1;
    s->last_utime = utime;
    s->body = body;

    if (s->markers) {
        if (s->state != OPEN)
            return 0;
        if (s->n == 0)
            s->demo_body = body;
        if (s->n >= s->p.max_frames ||
            (s->n > 0 && (utime - s->utime[0]) * 1e-6 > s->p.max_duration)) {
            drop(s, SODNF_SEGMENT_TOO_LONG);
            return 0;
        }
        append(s, utime, r);
        return 0;
    }

    double on = s->p.speed_on, off = s->p.speed_off;
    if (speed_known && s->p.noise_on > 0 && isfinite(v)) {
        s->spd[s->spd_i] = v;
        s->spd_i = (s->spd_i + 1) % s->p.noise_window;
        if (s->spd_n < s->p.noise_window)
            s->spd_n++;
        if (s->spd_n >= 16) { /* half a second before the floor is trusted */
            double f = noise_floor(s);
            if (s->p.noise_on * f > on)
                on = s->p.noise_on * f;
            if (s->p.noise_off * f > off)
                off = s->p.noise_off * f;
        }
    }
    int fast = speed_known && v > on, slow = speed_known && v < off;
    s->cur_vel = speed_known && isfinite(v) ? v : NAN;
    switch (s->state) {
    case IDLE:
        append(s, utime, r);
        shift(s, s->n - s->look); /* keep only the look-back */
        s->above = fast ? s->above + 1 : 0;
        if (s->above >= s->p.on_frames) {
            int onset = s->n - s->p.on_frames - s->lag; /* the first fast frame */
            if (onset < 0)
                onset = 0;
            /* back to where the hand started: the speed of centre c came
             * with frame c + lag */
            for (int k = 0; k < s->p.back_frames && onset > 0 && s->vel[onset - 1 + s->lag] > off; k++)
                onset--;

            shift(s, onset - s->p.pad_frames);
            s->state = OPEN;
            s->below = 0;
            s->label[0] = 0;
            s->demo_body = body;
        }
        return 0;
    case OPEN:
        if (s->n >= s->p.max_frames || (utime - s->utime[0]) * 1e-6 > s->p.max_duration) {
            s->count[SODNF_SEGMENT_TOO_LONG]++;
            s->n = 0;
            s->state = DISCARD; /* until the hand slows down */
            s->below = slow;
            return 0;
        }
        append(s, utime, r);
        s->below = slow ? s->below + 1 : 0;
        /* slow long enough, in frames and in time: the slow run began at
         * frame n - below (its speed came lag frames later) */
        if (s->below >= s->p.off_frames &&
            (s->p.min_rest <= 0 || s->below >= s->n ||
             (utime - s->utime[s->n - s->below]) * 1e-6 >= s->p.min_rest)) {
            int first_slow = s->n - s->below - s->lag;
            if (first_slow < 0)
                first_slow = 0;
            int keep = first_slow + 1 + s->p.pad_frames - s->p.trim_frames;
            if (keep < 1)
                keep = 1;
            return emit(s, keep < s->n ? keep : s->n, out);
        }
        return 0;
    default: /* DISCARD */
        s->below = slow ? s->below + 1 : 0;
        if (s->below >= s->p.off_frames) {
            s->state = IDLE;
            s->n = 0;
            s->above = s->below = 0;
        }
        return 0;
    }
}

int sodnf_segment_marker(sodnf_segment_t *s, int64_t utime, int event, const char *label,
                   sodnf_segment_demo_t *out)
{
    s->tail_n = 0; /* a speed end's look-back: markers need none */
    (void)utime;
    if (event != SODNF_SEGMENT_MARK_START && event != SODNF_SEGMENT_MARK_END && event != SODNF_SEGMENT_MARK_CANCEL)
        return -1;
    if (s->p.mode == SODNF_SEGMENT_SPEED)
        return 0;
    if (event == SODNF_SEGMENT_MARK_CANCEL) {
        /* whatever is open is taken back, in any mode; nothing open: a
         * stray cancel, counted as an end without a start */
        if (s->state == OPEN || s->state == DISCARD) {
            s->count[SODNF_SEGMENT_CANCELLED] += s->state == OPEN;
            s->state = IDLE;
            s->n = 0;
        } else
            s->count[SODNF_SEGMENT_END_WITHOUT_START]++;
        return 0;
    }
    if (!s->markers) {
        /* auto mode: a START hands the boundaries to the markers from now
         * on (a movement the speed had opened is superseded: the markers
         * know better); a stray END, with nothing of theirs open, is
         * counted and changes nothing */
        if (event == SODNF_SEGMENT_MARK_END) {
            s->count[SODNF_SEGMENT_END_WITHOUT_START]++;
            return 0;
        }
        if (s->state == OPEN)
            s->count[SODNF_SEGMENT_SUPERSEDED]++;
        s->markers = 1;
        s->state = IDLE;
        s->n = 0;
    }
    if (event == SODNF_SEGMENT_MARK_START) {
        if (s->state == OPEN)
            s->count[SODNF_SEGMENT_START_WHILE_OPEN]++;
        s->state = OPEN;
        s->n = 0;
        const char *l = label ? label : "";
        size_t len = strlen(l);
        if (len >= SODNF_SEGMENT_LABEL_MAX) {
            s->count[SODNF_SEGMENT_LABEL_TRUNCATED]++;
            len = SODNF_SEGMENT_LABEL_MAX - 1;
        }
        memcpy(s->label, l, len);
        s->label[len] = 0;
        return 0;
    }
    if (s->state == OPEN)
        return emit(s, s->n, out);
    if (s->state == DISCARD) {
        s->state = IDLE;
        return 0;
    }
    s->count[SODNF_SEGMENT_END_WITHOUT_START]++;
    return 0;
}

void sodnf_segment_finish(sodnf_segment_t *s)
{
    if (s->state == OPEN)
        s->count[SODNF_SEGMENT_UNFINISHED]++;
    s->state = IDLE;
    s->n = 0;
}
