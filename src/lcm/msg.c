/*
 * The LCM messages: decoding with guards before lcm-gen's decoders, and
 * encoding into the caller's buffer.
 */
#include "sodnf/lcm/msg.h"

#include "sodnf_arm_angles_t.h"
#include "sodnf_centroid_t.h"
#include "sodnf_centroid_v1_t.h"
#include "sodnf_centroid_v2_t.h"
#include "sodnf_centroid_v3_t.h"
#include "sodnf_field_t.h"
#include "sodnf_prediction_t.h"
#include "sodnf_status_t.h"
#include "sodnf_status_v1_t.h"
#include "sodnf_place_table_v1_t.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *status_names[SODNF_MSG_BAD_COUNT] = {"ok", "bad_decode", "bad_joint_count",
                                                  "bad_event", "oversized", "bad_utime"};

/* Every time difference downstream is then far from overflowing. */
static int utime_ok(int64_t t) { return t >= 0 && t <= ((int64_t)1 << 53); }

const char *sodnf_msg_status_name(int s) { return s >= 0 && s < SODNF_MSG_BAD_COUNT ? status_names[s] : "?"; }

int sodnf_msg_decode_frame(const void *data, int len, sodnf_joints_frame_t *f)
{
    sodnf_skeleton_t m;
    memset(&m, 0, sizeof m);
    int max = sodnf_skeleton_t_encoded_size(&m); /* fixed-size type: any instance */
    if (len > max)
        return SODNF_MSG_OVERSIZED;
    if (sodnf_skeleton_t_decode(data, 0, len, &m) < 0)
        return SODNF_MSG_BAD_DECODE;
    if (m.num_joints < 0 || m.num_joints > SODNF_JOINTS_MAX)
        return SODNF_MSG_BAD_JOINT_COUNT;
    if (!utime_ok(m.utime))
        return SODNF_MSG_BAD_UTIME;
    f->utime = m.utime;
    f->body_id = m.body_id;
    f->joint_set = m.joint_set;
    f->num_joints = m.num_joints;
    memcpy(f->position, m.position, sizeof f->position);
    memcpy(f->state, m.state, sizeof f->state);
    return SODNF_MSG_OK;
}

/* A marker is 8+8+1 bytes plus the fingerprint and a string of at most
 * this many bytes: a longer one is nobody's marker. */
#define MARKER_MAX_BYTES (8 + 8 + 8 + 1 + 4 + 4096)

static int64_t be64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v = v << 8 | p[i];
    return (int64_t)v;
}

/* The one guard against LCM 1.3.1's string decoder, which trusts a
 * negative length and asks malloc for ~2^64 bytes (found by
 * fuzz/fuzz_daemon.c): walk n strings (int32 length counting the NUL, then
 * the bytes) from offset off. The offset after them, or -1. */
static long strings_end(const unsigned char *p, long len, long off, int n)
{
    for (int i = 0; i < n; i++) {
        if (off + 4 > len)
            return -1;
        int32_t sl = (int32_t)((uint32_t)p[off] << 24 | (uint32_t)p[off + 1] << 16 |
                               (uint32_t)p[off + 2] << 8 | p[off + 3]);
        if (sl < 1 || sl > len - off - 4)
            return -1;
        off += 4 + sl;
    }
    return off;
}

/* Decoded by hand, not by lcm-gen's decoder, so that a marker costs no
 * allocation; the string goes through the guard above. This reads the same wire format (big-endian
 * fingerprint, utime, body_id, event, then an int32 length that counts the
 * terminating NUL) and allocates nothing. */
int sodnf_msg_decode_marker(const void *data, int len, int64_t *utime, int64_t *body_id, int *event,
                      char *label, size_t cap)
{
    const unsigned char *p = data;
    if (len > MARKER_MAX_BYTES)
        return SODNF_MSG_OVERSIZED;
    if (len < 8 + 8 + 8 + 1 + 4 || be64(p) != __sodnf_marker_t_get_hash())
        return SODNF_MSG_BAD_DECODE;
    *utime = be64(p + 8);
    *body_id = be64(p + 16);
    *event = (int8_t)p[24];
    long end = strings_end(p, len, 25, 1);
    if (end < 0 || p[end - 1] != 0)
        return SODNF_MSG_BAD_DECODE;
    size_t sl = (size_t)(end - 29);
    if (cap) {
        size_t n = sl - 1 < cap - 1 ? sl - 1 : cap - 1;
        memcpy(label, p + 29, n);
        label[n] = 0;
        /* a label is text for tables and terminals: a line break or an
         * escape code in it would split a CSV row or reach the screen */
        for (size_t i = 0; i < n; i++)
            if ((unsigned char)label[i] < 0x20 || label[i] == 0x7f)
                label[i] = '?';
    }
    if (!utime_ok(*utime))
        return SODNF_MSG_BAD_UTIME;
    return *event == SODNF_MARKER_T_START || *event == SODNF_MARKER_T_END || *event == SODNF_MARKER_T_CANCEL
               ? SODNF_MSG_OK
               : SODNF_MSG_BAD_EVENT;
}

int sodnf_msg_encode_frame(const sodnf_joints_frame_t *f, void *buf, int cap)
{
    sodnf_skeleton_t m;
    memset(&m, 0, sizeof m);
    m.utime = f->utime;
    m.body_id = f->body_id;
    m.joint_set = (int8_t)f->joint_set;
    m.num_joints = (int8_t)f->num_joints;
    memcpy(m.position, f->position, sizeof m.position);
    memcpy(m.state, f->state, sizeof m.state);
    int n = sodnf_skeleton_t_encoded_size(&m);
    if (n > cap)
        return -1;
    return sodnf_skeleton_t_encode(buf, 0, cap, &m) < 0 ? -1 : n;
}

int sodnf_msg_encode_marker(int64_t utime, int64_t body_id, int event, const char *label, void *buf,
                      int cap)
{
    sodnf_marker_t m = {utime, body_id, (int8_t)event, (char *)(label ? label : "")};
    int n = sodnf_marker_t_encoded_size(&m);
    if (n > cap)
        return -1;
    return sodnf_marker_t_encode(buf, 0, cap, &m) < 0 ? -1 : n;
}

int sodnf_msg_log_finish(lcm_eventlog_t *log)
{
    int bad = fflush(log->f) != 0 || ferror(log->f) || fsync(fileno(log->f)) != 0;
    lcm_eventlog_destroy(log);
    return bad ? -1 : 0;
}

int sodnf_msg_log_write(lcm_eventlog_t *log, const char *channel, int64_t utime, const void *data,
                  int len)
{
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.channel = (char *)channel;
    ev.datalen = len;
    ev.data = (void *)data;
    return lcm_eventlog_write_event(log, &ev) == 0 ? 0 : -1;
}

/* Offsets of the strings in our output types (fingerprint first; see
 * lcmtypes/): the guard walks them before lcm-gen's decoder runs. */
/* The bytes after a centroid's label, per layout: lcm-gen's decoder
 * leaks the label of a message cut short after it, so the length is
 * checked first (a forged stream would grow a logger without bound). */
#define CENTROID_V1_TAIL (4 + 1 + 8 + 8 + 4 + 4 + 8)
#define CENTROID_V2_TAIL (CENTROID_V1_TAIL + 4 + 8 + 8)
#define CENTROID_V3_TAIL (CENTROID_V2_TAIL + 8 + 1)
#define CENTROID_TAIL (CENTROID_V3_TAIL + 8)

static int centroid_whole(const void *data, int len, long tail)
{
    /* hash, utime, demo_index, then label */
    long end = strings_end(data, len, 24, 1);
    return end >= 0 && len >= end + tail;
}

int sodnf_msg_decode_centroid(const void *data, int len, sodnf_centroid_t *m)
{
    if (!centroid_whole(data, len, CENTROID_TAIL) || sodnf_centroid_t_decode(data, 0, len, m) < 0)
        return SODNF_MSG_BAD_DECODE;
    return SODNF_MSG_OK;
}

int sodnf_msg_decode_angles(const void *data, int len, sodnf_arm_angles_t *m)
{
    /* hash, utime, body_id, side, theta[7], 3 masks, then reject_name */
    if (strings_end(data, len, 8 + 8 + 8 + 1 + 56 + 3, 1) < 0 ||
        sodnf_arm_angles_t_decode(data, 0, len, m) < 0)
        return SODNF_MSG_BAD_DECODE;
    return SODNF_MSG_OK;
}

int sodnf_msg_decode_status(const void *data, int len, sodnf_status_t *m)
{
    /* hash, 4 int64, num_reasons, 32 names, 32 counts, 5 int64, config */
    long off = strings_end(data, len, 8 + 32 + 4, 32);
    long end = off < 0 ? -1 : strings_end(data, len, off + 32 * 8 + 5 * 8, 1);
    /* then 2 int64 (an older daemon's) or 7: checked before decoding, as
     * lcm-gen's decoder leaks the strings of a message cut short */
    int old = len >= 8 && be64(data) == __sodnf_status_v1_t_get_hash();
    if (end < 0 || len < end + (old ? 2 : 7) * 8)
        return SODNF_MSG_BAD_DECODE;
    if (old) {
        /* an older daemon's: its totals are its run's (it could not say) */
        sodnf_status_v1_t v;
        if (sodnf_status_v1_t_decode(data, 0, len, &v) < 0)
            return SODNF_MSG_BAD_DECODE;
        /* the strings change hands: released by sodnf_status_t_decode_cleanup */
        memset(m, 0, sizeof *m);
        m->utime = v.utime;
        m->frames_received = v.frames_received;
        m->frames_accepted = v.frames_accepted;
        m->frames_rejected = v.frames_rejected;
        m->num_reasons = v.num_reasons;
        memcpy(m->reason_name, v.reason_name, sizeof m->reason_name);
        memcpy(m->reason_count, v.reason_count, sizeof m->reason_count);
        m->demonstrations = v.demonstrations;
        m->presentations = v.presentations;
        m->published = v.published;
        m->bad_messages = v.bad_messages;
        m->seed = v.seed;
        m->config = v.config;
        m->checkpoints = v.checkpoints;
        m->checkpoint_utime = v.checkpoint_utime;
        m->run_frames_received = v.frames_received;
        m->run_demonstrations = v.demonstrations;
        m->run_presentations = v.presentations;
        m->run_published = v.published;
        m->run_checkpoints = v.checkpoints;
        return SODNF_MSG_OK;
    }
    if (sodnf_status_t_decode(data, 0, len, m) < 0)
        return SODNF_MSG_BAD_DECODE;
    return SODNF_MSG_OK;
}

int sodnf_msg_decode_prediction(const void *data, int len, sodnf_prediction_t *m)
{
    /* fixed size (no strings or arrays): then every field in its meaning */
    if (len < 8 || be64(data) != __sodnf_prediction_t_get_hash() || sodnf_prediction_t_decode(data, 0, len, m) < 0)
        return SODNF_MSG_BAD_DECODE;
    if (m->demo_index < 0 || m->place < 0 || m->runner_up < -1 || !(m->elapsed >= 0 && m->elapsed < 1e7) ||
        !(m->confidence >= -1.000001 && m->confidence <= 1.000001) || !(m->share > 0 && m->share <= 1) ||
        (m->runner_up >= 0 && !(m->runner_up_confidence >= -1.000001 && m->runner_up_confidence <= 1.000001)))
        return SODNF_MSG_BAD_DECODE;
    return SODNF_MSG_OK;
}

int sodnf_msg_decode_field(const void *data, int len, sodnf_field_t *m)
{
    /* hash, utime, demo_index, step, then field_size floats: the array
     * length is checked as the strings are */
    const unsigned char *p = data;
    if (len < 32)
        return SODNF_MSG_BAD_DECODE;
    int32_t n = (int32_t)((uint32_t)p[28] << 24 | (uint32_t)p[29] << 16 | (uint32_t)p[30] << 8 | p[31]);
    if (n < 0 || n > (len - 32) / 4 || sodnf_field_t_decode(data, 0, len, m) < 0)
        return SODNF_MSG_BAD_DECODE;
    return SODNF_MSG_OK;
}

int sodnf_msg_decode_centroid_any(const void *data, int len, sodnf_centroid_t *m, int *old)
{
    if (old)
        *old = 0;
    if (len >= 8 && be64(data) == __sodnf_centroid_v1_t_get_hash()) {
        sodnf_centroid_v1_t v;
        if (!centroid_whole(data, len, CENTROID_V1_TAIL) || sodnf_centroid_v1_t_decode(data, 0, len, &v) < 0)
            return SODNF_MSG_BAD_DECODE;
        /* the label changes hands: released by sodnf_centroid_t_decode_cleanup */
        *m = (sodnf_centroid_t){v.utime, v.demo_index, v.label, v.field_size, v.valid, v.centre,
                                v.weighted_centroid, v.region_length, v.num_regions, v.peak, -1, NAN, NAN, NAN, 0, 0};
        if (old)
            *old = 1;
        return SODNF_MSG_OK;
    }
    if (len >= 8 && be64(data) == __sodnf_centroid_v2_t_get_hash()) {
        sodnf_centroid_v2_t v;
        if (!centroid_whole(data, len, CENTROID_V2_TAIL) || sodnf_centroid_v2_t_decode(data, 0, len, &v) < 0)
            return SODNF_MSG_BAD_DECODE;
        *m = (sodnf_centroid_t){v.utime,       v.demo_index, v.label,   v.field_size,  v.valid,
                                v.centre,      v.weighted_centroid,     v.region_length, v.num_regions,
                                v.peak,        v.place,      v.novelty, v.place_distance, NAN, 0, 0};
        if (old)
            *old = 2;
        return SODNF_MSG_OK;
    }
    if (len >= 8 && be64(data) == __sodnf_centroid_v3_t_get_hash()) {
        sodnf_centroid_v3_t v;
        if (!centroid_whole(data, len, CENTROID_V3_TAIL) || sodnf_centroid_v3_t_decode(data, 0, len, &v) < 0)
            return SODNF_MSG_BAD_DECODE;
        *m = (sodnf_centroid_t){v.utime,       v.demo_index, v.label,   v.field_size,     v.valid,
                                v.centre,      v.weighted_centroid,     v.region_length,  v.num_regions,
                                v.peak,        v.place,      v.novelty, v.place_distance, v.novelty_score,
                                v.novel,       0};
        if (old)
            *old = 3;
        return SODNF_MSG_OK;
    }
    return sodnf_msg_decode_centroid(data, len, m);
}

static int32_t be32(const unsigned char *p)
{
    return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

static double bed(const unsigned char *p)
{
    uint64_t v = (uint64_t)be64(p);
    double d;
    memcpy(&d, &v, sizeof d);
    return d;
}

/* By hand, not by lcm-gen's decoder: LCM 1.3.1's hands memcpy a NULL
 * pointer for an empty array (no places yet, no events), which is
 * undefined behaviour; and every length is checked against the bytes
 * before anything is allocated by it. */
int sodnf_msg_decode_places(const void *data, int len, sodnf_place_table_t *m)
{
    const unsigned char *p = data;
    memset(m, 0, sizeof *m);
    long off = 8 + 8 + 8 + 4 + 8;
    if (len < off + 4)
        return SODNF_MSG_BAD_DECODE;
    /* the layout before types (older logs): 4 bytes fewer per place */
    int v1 = be64(p) == __sodnf_place_table_v1_t_get_hash();
    if (!v1 && be64(p) != __sodnf_place_table_t_get_hash())
        return SODNF_MSG_BAD_DECODE;
    long per = v1 ? 37 : 41;
    int32_t np = be32(p + off);
    off += 4;
    if (np < 0 || np > (len - off) / per)
        return SODNF_MSG_BAD_DECODE;
    long pe = off + per * np;
    if (len < pe + 4)
        return SODNF_MSG_BAD_DECODE;
    int32_t ne = be32(p + pe);
    /* every byte accounted for: a count forged to fit is refused too */
    if (ne < 0 || ne > (len - pe - 4) / 9 || len - pe - 4 - 9L * ne != 32)
        return SODNF_MSG_BAD_DECODE;
    size_t a = (size_t)(np ? np : 1), e = (size_t)(ne ? ne : 1);
    m->id = malloc(sizeof(int32_t) * a);
    m->centre = malloc(sizeof(double) * a);
    m->width = malloc(sizeof(double) * a);
    m->count = malloc(sizeof(int64_t) * a);
    m->last = malloc(sizeof(int64_t) * a);
    m->active = malloc(a);
    m->type = malloc(sizeof(int32_t) * a);
    m->event = malloc(e);
    m->event_place = malloc(sizeof(int32_t) * e);
    m->event_other = malloc(sizeof(int32_t) * e);
    if (!m->id || !m->centre || !m->width || !m->count || !m->last || !m->active || !m->type || !m->event ||
        !m->event_place || !m->event_other) {
        sodnf_place_table_t_decode_cleanup(m);
        memset(m, 0, sizeof *m);
        return SODNF_MSG_BAD_DECODE;
    }
    m->utime = be64(p + 8);
    m->demo_index = be64(p + 16);
    m->field_size = be32(p + 24);
    m->peak_width = bed(p + 28);
    m->num_places = np;
    for (int i = 0; i < np; i++) {
        m->id[i] = be32(p + off + 4L * i);
        m->centre[i] = bed(p + off + 4L * np + 8L * i);
        m->width[i] = bed(p + off + 12L * np + 8L * i);
        m->count[i] = be64(p + off + 20L * np + 8L * i);
        m->last[i] = be64(p + off + 28L * np + 8L * i);
        m->active[i] = (int8_t)p[off + 36L * np + i];
        m->type[i] = v1 ? m->id[i] : be32(p + off + 37L * np + 4L * i);
    }
    /* ids in order (the daemon's table is), so each type is found among
     * them in log time: a type that names no place of the table is a
     * forged or damaged table */
    int bad = 0;
    for (int i = 1; i < np && !bad; i++)
        bad = m->id[i] <= m->id[i - 1];
    for (int i = 0; i < np && !bad; i++) {
        int lo = 0, hi = np - 1;
        while (lo < hi) {
            int mid = lo + (hi - lo) / 2;
            if (m->id[mid] < m->type[i])
                lo = mid + 1;
            else
                hi = mid;
        }
        bad = m->id[lo] != m->type[i];
    }
    if (bad) {
        sodnf_place_table_t_decode_cleanup(m);
        memset(m, 0, sizeof *m);
        return SODNF_MSG_BAD_DECODE;
    }
    off = pe + 4;
    m->num_events = ne;
    for (int i = 0; i < ne; i++) {
        m->event[i] = (int8_t)p[off + i];
        m->event_place[i] = be32(p + off + ne + 4L * i);
        m->event_other[i] = be32(p + off + 5L * ne + 4L * i);
    }
    off += 9L * ne;
    m->created = be64(p + off);
    m->merged = be64(p + off + 8);
    m->split = be64(p + off + 16);
    m->forgotten = be64(p + off + 24);
    return SODNF_MSG_OK;
}
