/*
 * sodnf-log: centroid (and angle) messages -> the CSV files of SPEC 9.
 *
 *   sodnf-log [-u URL] --centroids C.csv [--angles A.csv]       live
 *   sodnf-log --replay OUT.lcmlog --centroids C.csv [...]        from a log
 *
 * '#' lines above the header record the producing daemon's effective
 * config and seed, taken from its status messages. Every record is flushed
 * as it is written, so a crash loses nothing already received.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "csv.h"
#include "msg.h"
#include "sodnf_arm_angles_t.h"
#include "sodnf_centroid_t.h"
#include "sodnf_status_t.h"

typedef struct {
    const char *path;
    FILE *f;
    const char *header;
    uint64_t rows;
} out_t;

typedef struct {
    out_t cen, ang;
    const char *ch_cen, *ch_ang, *ch_status;
    char *config; /* from the first status */
    int64_t seed;
    int have_config;
    uint64_t bad, statuses;
} logger_t;

static int sig_pipe[2] = {-1, -1}; /* signal handlers have no user_data */

static void on_signal(int sig)
{
    unsigned char b = (unsigned char)sig;
    if (write(sig_pipe[1], &b, 1) < 0) {
    }
}

static void write_config(logger_t *L, FILE *f, const char *why)
{
    if (!L->have_config) {
        fprintf(f, "# daemon config: not received yet (no status message before this point)\n");
        return;
    }
    fprintf(f, "# daemon config%s, seed %" PRId64 ":\n", why, L->seed);
    const char *p = L->config;
    while (*p) {
        const char *nl = strchr(p, '\n');
        int len = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(f, "# %.*s\n", len, p);
        p += len + (nl ? 1 : 0);
    }
}

static int open_out(logger_t *L, out_t *o)
{
    if (o->f || !o->path)
        return o->f ? 0 : -1;
    o->f = fopen(o->path, "w");
    if (!o->f) {
        fprintf(stderr, "sodnf-log: %s: %s\n", o->path, strerror(errno));
        return -1;
    }
    fprintf(o->f, "# sodnf-log\n");
    write_config(L, o->f, "");
    fprintf(o->f, "%s\n", o->header);
    fflush(o->f);
    return 0;
}

/* lcm-gen's decoders (LCM 1.3.1) trust a negative string length and ask
 * malloc for ~2^64 bytes. Walk the strings of our three types first:
 * n strings from offset off; the offset after them, or -1. */
static long walk_strings(const unsigned char *p, long len, long off, int n)
{
    for (int i = 0; i < n; i++) {
        if (off + 4 > len)
            return -1;
        int32_t sl = (int32_t)((uint32_t)p[off] << 24 | (uint32_t)p[off + 1] << 16 | (uint32_t)p[off + 2] << 8 | p[off + 3]);
        if (sl < 1 || sl > len - off - 4)
            return -1;
        off += 4 + sl;
    }
    return off;
}

/* Can the generated decoder be given this message safely? */
static int safe(const char *type, const void *data, int len)
{
    const unsigned char *p = data;
    if (!strcmp(type, "centroid")) /* hash, utime, demo_index, then label */
        return walk_strings(p, len, 24, 1) > 0;
    if (!strcmp(type, "angles")) /* hash, utime, body_id, side, theta[7], 3 masks */
        return walk_strings(p, len, 8 + 8 + 8 + 1 + 56 + 3, 1) > 0;
    /* status: hash, 4 int64, num_reasons, 32 names, 32 counts, 5 int64, config */
    long off = walk_strings(p, len, 8 + 32 + 4, 32);
    return off > 0 && walk_strings(p, len, off + 32 * 8 + 5 * 8, 1) > 0;
}

static void handle(logger_t *L, const char *ch, const void *data, int len)
{
    if (L->ch_status && strcmp(ch, L->ch_status) == 0) {
        sodnf_status_t m;
        if (!safe("status", data, len) || sodnf_status_t_decode(data, 0, len, &m) < 0) {
            L->bad++;
            return;
        }
        L->statuses++;
        if (!L->have_config) {
            L->config = strdup(m.config ? m.config : "");
            L->seed = m.seed;
            L->have_config = L->config != NULL;
            /* records already written without it: say so in their files */
            out_t *os[2] = {&L->cen, &L->ang};
            for (int i = 0; i < 2; i++)
                if (os[i]->f) {
                    write_config(L, os[i]->f, " (received after the rows above)");
                    fflush(os[i]->f);
                }
        }
        sodnf_status_t_decode_cleanup(&m);
    } else if (strcmp(ch, L->ch_cen) == 0 && L->cen.path) {
        sodnf_centroid_t m;
        if (!safe("centroid", data, len) || sodnf_centroid_t_decode(data, 0, len, &m) < 0) {
            L->bad++;
            return;
        }
        if (open_out(L, &L->cen) == 0) {
            FILE *f = L->cen.f;
            fprintf(f, "%" PRId64 ",%" PRId64 ",", m.demo_index, m.utime);
            csv_put_string(f, m.label ? m.label : "");
            fprintf(f, ",%d,%.6f,%.6f,%d,%.6f,%d\n", m.valid ? 1 : 0, m.centre,
                    m.weighted_centroid, m.region_length, m.peak, m.field_size);
            fflush(f);
            L->cen.rows++;
        }
        sodnf_centroid_t_decode_cleanup(&m);
    } else if (L->ch_ang && strcmp(ch, L->ch_ang) == 0 && L->ang.path) {
        sodnf_arm_angles_t m;
        if (!safe("angles", data, len) || sodnf_arm_angles_t_decode(data, 0, len, &m) < 0) {
            L->bad++;
            return;
        }
        if (open_out(L, &L->ang) == 0) {
            FILE *f = L->ang.f;
            fprintf(f, "%" PRId64 ",%" PRId64 ",%s", m.utime, m.body_id,
                    m.side == SODNF_ARM_ANGLES_T_LEFT ? "left" : "right");
            for (int k = 0; k < 7; k++) {
                if (m.reject == 0 && (m.valid_mask >> k & 1))
                    fprintf(f, ",%.9g", m.theta[k]);
                else
                    fputc(',', f);
            }
            fprintf(f, ",%d,%s\n", m.reject == 0 ? (int)(uint8_t)m.valid_mask : 0,
                    m.reject == 0 ? "ok" : (m.reject_name ? m.reject_name : "?"));
            fflush(f);
            L->ang.rows++;
        }
        sodnf_arm_angles_t_decode_cleanup(&m);
    }
}

static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    handle(user, channel, rbuf->data, (int)rbuf->data_size);
}

int main(int argc, char **argv)
{
    logger_t L;
    memset(&L, 0, sizeof L);
    L.cen.header = "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size";
    L.ang.header = "utime,body_id,side,alpha,beta,gamma,eps,rho,phi,psi,valid_mask,reject";
    L.ch_cen = MSG_CH_CENTROID;
    L.ch_ang = MSG_CH_ANGLES;
    L.ch_status = MSG_CH_STATUS;
    const char *url = NULL, *replay = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (!strcmp(a, "-u") && has)
            url = argv[++i];
        else if (!strcmp(a, "--replay") && has)
            replay = argv[++i];
        else if (!strcmp(a, "--centroids") && has)
            L.cen.path = argv[++i];
        else if (!strcmp(a, "--angles") && has)
            L.ang.path = argv[++i];
        else if (!strcmp(a, "--centroid-channel") && has)
            L.ch_cen = argv[++i];
        else if (!strcmp(a, "--angles-channel") && has)
            L.ch_ang = argv[++i];
        else if (!strcmp(a, "--status-channel") && has)
            L.ch_status = argv[++i];
        else {
            FILE *f = !strcmp(a, "--help") ? stdout : stderr;
            fprintf(f, "usage: sodnf-log [-u URL | --replay LOG] --centroids C.csv [--angles A.csv]\n"
                       "       [--centroid-channel CH] [--angles-channel CH] [--status-channel CH]\n");
            if (f == stderr)
                fprintf(stderr, "sodnf-log: unknown or incomplete option '%s'\n", a);
            return f == stdout ? 0 : 2;
        }
    }
    if (!L.cen.path) {
        fprintf(stderr, "sodnf-log: --centroids C.csv is required\n");
        return 2;
    }
    if (replay) {
        lcm_eventlog_t *log = lcm_eventlog_create(replay, "r");
        if (!log) {
            fprintf(stderr, "sodnf-log: cannot open log %s\n", replay);
            return 1;
        }
        lcm_eventlog_event_t *ev;
        while ((ev = lcm_eventlog_read_next_event(log))) {
            handle(&L, ev->channel, ev->data, ev->datalen);
            lcm_eventlog_free_event(ev);
        }
        lcm_eventlog_destroy(log);
    } else {
        if (pipe(sig_pipe) < 0)
            return 1;
        fcntl(sig_pipe[1], F_SETFL, O_NONBLOCK);
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        lcm_t *lcm = lcm_create(url);
        if (!lcm) {
            fprintf(stderr, "sodnf-log: cannot open LCM %s\n", url ? url : "(default URL)");
            return 1;
        }
        lcm_subscribe(lcm, L.ch_cen, on_raw, &L);
        if (L.ang.path)
            lcm_subscribe(lcm, L.ch_ang, on_raw, &L);
        lcm_subscribe(lcm, L.ch_status, on_raw, &L);
        int fd = lcm_get_fileno(lcm);
        for (;;) {
            struct pollfd pf[2] = {{fd, POLLIN, 0}, {sig_pipe[0], POLLIN, 0}};
            int r = poll(pf, 2, -1);
            if (r < 0 && errno != EINTR)
                break;
            if (r > 0 && (pf[0].revents & POLLIN))
                lcm_handle(lcm);
            if (r > 0 && (pf[1].revents & POLLIN))
                break;
        }
        lcm_destroy(lcm);
    }
    /* an empty run still leaves a table with its header */
    open_out(&L, &L.cen);
    if (L.ang.path)
        open_out(&L, &L.ang);
    fprintf(stderr, "sodnf-log: %" PRIu64 " centroids to %s", L.cen.rows, L.cen.path);
    if (L.ang.path)
        fprintf(stderr, ", %" PRIu64 " angle rows to %s", L.ang.rows, L.ang.path);
    fprintf(stderr, "; %" PRIu64 " status messages, %" PRIu64 " undecodable\n", L.statuses, L.bad);
    if (L.cen.f)
        fclose(L.cen.f);
    if (L.ang.f)
        fclose(L.ang.f);
    free(L.config);
    return 0;
}
