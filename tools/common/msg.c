#include "msg.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *status_names[MSG_BAD_COUNT] = {"ok", "bad_decode", "bad_joint_count",
                                                  "bad_event", "oversized", "bad_utime"};

/* Every time difference downstream is then far from overflowing. */
static int utime_ok(int64_t t) { return t >= 0 && t <= ((int64_t)1 << 53); }

const char *msg_status_name(int s) { return s >= 0 && s < MSG_BAD_COUNT ? status_names[s] : "?"; }

int msg_decode_frame(const void *data, int len, joints_frame_t *f)
{
    sodnf_skeleton_t m;
    memset(&m, 0, sizeof m);
    int max = sodnf_skeleton_t_encoded_size(&m); /* fixed-size type: any instance */
    if (len > max)
        return MSG_OVERSIZED;
    if (sodnf_skeleton_t_decode(data, 0, len, &m) < 0)
        return MSG_BAD_DECODE;
    if (m.num_joints < 0 || m.num_joints > JOINTS_MAX)
        return MSG_BAD_JOINT_COUNT;
    if (!utime_ok(m.utime))
        return MSG_BAD_UTIME;
    f->utime = m.utime;
    f->body_id = m.body_id;
    f->joint_set = m.joint_set;
    f->num_joints = m.num_joints;
    memcpy(f->position, m.position, sizeof f->position);
    memcpy(f->state, m.state, sizeof f->state);
    return MSG_OK;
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

/* Decoded by hand, not by lcm-gen's decoder: LCM 1.3.1's string decoder
 * trusts a negative length and asks malloc for ~2^64 bytes (found by
 * fuzz/fuzz_daemon.c). This reads the same wire format (big-endian
 * fingerprint, utime, body_id, event, then an int32 length that counts the
 * terminating NUL) and allocates nothing. */
int msg_decode_marker(const void *data, int len, int64_t *utime, int64_t *body_id, int *event,
                      char *label, size_t cap)
{
    const unsigned char *p = data;
    if (len > MARKER_MAX_BYTES)
        return MSG_OVERSIZED;
    if (len < 8 + 8 + 8 + 1 + 4 || be64(p) != __sodnf_marker_t_get_hash())
        return MSG_BAD_DECODE;
    *utime = be64(p + 8);
    *body_id = be64(p + 16);
    *event = (int8_t)p[24];
    uint32_t sl = (uint32_t)p[25] << 24 | (uint32_t)p[26] << 16 | (uint32_t)p[27] << 8 | p[28];
    if (sl < 1 || sl > (uint32_t)(len - 29) || p[29 + sl - 1] != 0)
        return MSG_BAD_DECODE;
    if (cap) {
        size_t n = sl - 1 < cap - 1 ? sl - 1 : cap - 1;
        memcpy(label, p + 29, n);
        label[n] = 0;
    }
    if (!utime_ok(*utime))
        return MSG_BAD_UTIME;
    return *event == SODNF_MARKER_T_START || *event == SODNF_MARKER_T_END ? MSG_OK : MSG_BAD_EVENT;
}

int msg_encode_frame(const joints_frame_t *f, void *buf, int cap)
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

int msg_encode_marker(int64_t utime, int64_t body_id, int event, const char *label, void *buf,
                      int cap)
{
    sodnf_marker_t m = {utime, body_id, (int8_t)event, (char *)(label ? label : "")};
    int n = sodnf_marker_t_encoded_size(&m);
    if (n > cap)
        return -1;
    return sodnf_marker_t_encode(buf, 0, cap, &m) < 0 ? -1 : n;
}

int msg_log_write(lcm_eventlog_t *log, const char *channel, int64_t utime, const void *data,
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

int msg_parse_u64(const char *s, uint64_t *out)
{
    char *e;
    errno = 0;
    unsigned long long v = strtoull(s, &e, 10);
    if (!*s || *s == '-' || *e || errno)
        return -1;
    *out = v;
    return 0;
}

int msg_parse_int(const char *s, long lo, long hi, int *out)
{
    char *e;
    errno = 0;
    long v = strtol(s, &e, 10);
    if (!*s || *e || errno || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

double msg_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void progress_init(progress_t *p, const char *what)
{
    p->tty = isatty(2);
    p->last = 0;
    p->what = what;
}

void progress_update(progress_t *p, double done, double total, const char *unit)
{
    if (!p->tty)
        return;
    double t = msg_now();
    if (t - p->last < 0.25)
        return;
    p->last = t;
    if (total > 0)
        fprintf(stderr, "\r%s: %.0f / %.0f %s (%.0f%%)   ", p->what, done, total, unit,
                100 * done / total);
    else
        fprintf(stderr, "\r%s: %.0f %s   ", p->what, done, unit);
}

void progress_end(progress_t *p)
{
    if (p->tty && p->last > 0)
        fprintf(stderr, "\r\033[K");
}
