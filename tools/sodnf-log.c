/*
 * sodnf-log: centroid (and angle) messages -> the centroid and angle tables (CSV; docs/model.md §9).
 *
 *   sodnf-log [-u URL] --centroids C.csv [--angles A.csv]       live
 *   sodnf-log --replay OUT.lcmlog --centroids C.csv [...]        from a log
 *
 * '#' lines above the header record the producing daemon's effective
 * config and seed, taken from its status messages. The tables are written
 * beside their paths (".tmp.PID.N.NAME"), every record flushed as it is
 * written, so a crash loses nothing already received, and renamed into
 * place when the logger ends cleanly; a failed write or a damaged log
 * leaves no table that looks complete, and exits 1.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sodnf/offline/csv.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/novelty.h"
#include "sodnf/outfile.h"
#include "sodnf_prediction_t.h"

typedef struct {
    const char *path;
    FILE *f;
    const char *header;
    uint64_t rows;
    int headed;         /* its header is written (at the first row: with the config) */
    sodnf_outfile_t of; /* written beside path, renamed into place at the end */
} out_t;

typedef struct {
    out_t cen, ang, pre;
    const char *ch_cen, *ch_ang, *ch_status, *ch_pre;
    char *config; /* from the first status */
    int64_t seed;
    int have_config;
    uint64_t bad, statuses;
    const char *input; /* --replay: never to be overwritten */
    int follow;        /* also one line per centroid and status on stdout */
    int failed;
    /* the daemon numbers its presentations upwards: a jump is centroids
     * lost on the way (LCM drops under load), a step back another daemon
     * (or a restarted one) on the same group */
    int64_t last_index;
    uint64_t missing, foreign;
    int64_t first_foreign, foreign_after;
    int64_t learner; /* the table's daemon (its centroids' learner_id), 0 until known */
} logger_t;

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
        /* the config comes from a message: a line of it holds no control
         * character in the table (a CR would start a row of its own) */
        fputs("# ", f);
        for (int i = 0; i < len; i++)
            fputc((unsigned char)p[i] < 0x20 || p[i] == 0x7f ? '?' : p[i], f);
        fputc('\n', f);
        p += len + (nl ? 1 : 0);
    }
}

/* Every output is created at the start (create_outputs): here only its
 * header, once, at its first row, when the config may be known. */
static int open_out(logger_t *L, out_t *o)
{
    if (!o->f)
        return -1;
    if (o->headed)
        return 0;
    o->headed = 1;
    (void)L;
    fprintf(o->f, "# sodnf-log\n");
    write_config(L, o->f, "");
    fprintf(o->f, "%s\n", o->header);
    fflush(o->f);
    return 0;
}

/* All outputs or none: a table that cannot be created fails the logger
 * before it reads anything, and leaves none of the others behind. */
static int create_outputs(logger_t *L)
{
    out_t *outs[3] = {&L->cen, &L->ang, &L->pre};
    char err[SODNF_PATH_MAX + 256];
    const char *in[] = {L->input};
    for (int i = 0; i < 3; i++) {
        if (!outs[i]->path)
            continue;
        outs[i]->f = sodnf_outfile_open(&outs[i]->of, outs[i]->path, in, 1, err, sizeof err);
        if (!outs[i]->f) {
            cli_eprintf("sodnf-log: %s: nothing written\n", err);
            for (int j = 0; j < i; j++)
                if (outs[j]->f) {
                    sodnf_outfile_abort(&outs[j]->of);
                    outs[j]->f = NULL;
                }
            return -1;
        }
    }
    return 0;
}

static void write_failed(logger_t *L, out_t *o)
{
    if (!L->failed)
        cli_eprintf("sodnf-log: writing %s failed: %s\n", o->path, strerror(errno ? errno : EIO));
    L->failed = 1;
}

static void handle(logger_t *L, const char *ch, const void *data, int len)
{
    if (L->ch_status && strcmp(ch, L->ch_status) == 0) {
        sodnf_status_t m;
        if (sodnf_msg_decode_status(data, len, &m) != SODNF_MSG_OK) {
            L->bad++;
            return;
        }
        L->statuses++;
        if (L->follow) {
            cli_printf("status     t %.3f s: frames %" PRId64 " (accepted %" PRId64 ", rejected %" PRId64
                   "), demonstrations %" PRId64 ", presentations %" PRId64 ", bad messages %" PRId64
                   ", checkpoints %" PRId64,
                   m.utime * 1e-6, m.frames_received, m.frames_accepted, m.frames_rejected, m.demonstrations,
                   m.presentations, m.bad_messages, m.checkpoints);
            /* a resumed daemon's totals hold its earlier runs too */
            if (m.run_frames_received != m.frames_received || m.run_presentations != m.presentations)
                cli_printf("; this run: frames %" PRId64 ", presentations %" PRId64 ", checkpoints %" PRId64,
                           m.run_frames_received, m.run_presentations, m.run_checkpoints);
            cli_printf("\n");
            fflush(stdout);
        }
        if (!L->have_config) {
            L->config = strdup(m.config ? m.config : "");
            L->seed = m.seed;
            L->have_config = L->config != NULL;
            /* records already written without it: say so in their files */
            out_t *os[3] = {&L->cen, &L->ang, &L->pre};
            for (int i = 0; i < 3; i++)
                if (os[i]->f) {
                    write_config(L, os[i]->f, " (received after the rows above)");
                    fflush(os[i]->f);
                }
        }
        sodnf_status_t_decode_cleanup(&m);
    } else if (strcmp(ch, L->ch_cen) == 0 && L->cen.path) {
        sodnf_centroid_t m;
        int layout;
        if (sodnf_msg_decode_centroid_any(data, len, &m, &layout) != SODNF_MSG_OK) {
            L->bad++;
            return;
        }
        /* every field in its meaning, checked where it enters: a valid
         * centroid has a centre on the ring (a forged one is counted as
         * undecodable, never a row) */
        if ((m.valid && !(m.centre >= 0 && m.centre < m.field_size && m.weighted_centroid >= 0 &&
                          m.weighted_centroid < m.field_size)) ||
            m.field_size <= 0 || m.demo_index < 0) {
            L->bad++;
            sodnf_centroid_t_decode_cleanup(&m);
            return;
        }
        /* another learner's centroid (a second daemon on the group) is
         * never a row of this table, whatever its index; an older
         * daemon's (learner_id 0) only by its index going back */
        if (m.learner_id && !L->learner && L->cen.rows == 0)
            L->learner = m.learner_id;
        int other = m.learner_id && L->learner && m.learner_id != L->learner;
        if (other || (L->cen.rows > 0 && m.demo_index <= L->last_index)) {
            if (!L->foreign++) {
                L->first_foreign = m.demo_index;
                L->foreign_after = L->last_index;
                cli_eprintf("sodnf-log: centroid #%" PRId64 " after #%" PRId64 ": another daemon (or a restarted "
                            "one) publishes on this group; its centroids are left out of %s (counted)\n",
                            m.demo_index, L->last_index, L->cen.path);
            }
            sodnf_centroid_t_decode_cleanup(&m);
            return;
        }
        if (L->cen.rows > 0 && m.demo_index > L->last_index + 1)
            L->missing += (uint64_t)(m.demo_index - L->last_index - 1);
        L->last_index = m.demo_index;
        if (open_out(L, &L->cen) == 0) {
            FILE *f = L->cen.f;
            if (sodnf_centroids_write_row(f, m.demo_index, m.utime, m.label, m.valid, m.centre,
                                          m.weighted_centroid, m.region_length, m.peak,
                                          m.field_size, m.place, m.novelty, m.place_distance, m.novelty_score,
                                          layout == 1 || layout == 2 ? -1 : m.novel) < 0 ||
                fflush(f) != 0)
                write_failed(L, &L->cen);
            L->cen.rows++;
        }
        if (L->follow) {
            char safe[128], place[24], nov[128];
            snprintf(place, sizeof place, m.place >= 0 ? "place %d" : "no place", (int)m.place);
            if (layout == 2 && !isnan(m.novelty)) /* an older daemon: no score to say */
                snprintf(nov, sizeof nov, "novelty %.3f (not scored)", m.novelty);
            else
                sodnf_novelty_say(nov, sizeof nov, m.novel, m.novelty_score, m.novelty, m.place_distance);
            cli_printf("centroid   #%" PRId64 " t %.3f s label %s: %s centre %.1f of %d (weighted %.1f), region %d, "
                   "peak %.2f, %s, %s\n",
                   m.demo_index, m.utime * 1e-6, sodnf_text_safe(m.label, safe, sizeof safe),
                   m.valid ? "valid," : "NOT VALID,", m.centre, m.field_size, m.weighted_centroid, m.region_length,
                   m.peak, place, nov);
            fflush(stdout);
        }
        sodnf_centroid_t_decode_cleanup(&m);
    } else if (L->ch_pre && strcmp(ch, L->ch_pre) == 0 && L->pre.path) {
        sodnf_prediction_t m;
        /* a forged one (a share of 7, a NaN time) is counted, never a row */
        if (sodnf_msg_decode_prediction(data, len, &m) != SODNF_MSG_OK) {
            L->bad++;
            return;
        }
        /* one learner's table, as the centroids' */
        if (m.learner_id && L->learner && m.learner_id != L->learner)
            return;
        if (open_out(L, &L->pre) == 0) {
            FILE *f = L->pre.f;
            fprintf(f, "%" PRId64 ",%" PRId64 ",%" PRId64 ",%.6f,%d,%.6f,%d,", m.utime, m.demo_index, m.start_utime,
                    m.elapsed, (int)m.place, m.confidence, (int)m.runner_up);
            if (isfinite(m.runner_up_confidence))
                fprintf(f, "%.6f", m.runner_up_confidence);
            fprintf(f, ",%.3f\n", m.share);
            if (fflush(f) != 0 || ferror(f))
                write_failed(L, &L->pre);
            L->pre.rows++;
        }
        sodnf_prediction_t_decode_cleanup(&m);
    } else if (L->ch_ang && strcmp(ch, L->ch_ang) == 0 && L->ang.path) {
        sodnf_arm_angles_t m;
        if (sodnf_msg_decode_angles(data, len, &m) != SODNF_MSG_OK) {
            L->bad++;
            return;
        }
        if (open_out(L, &L->ang) == 0) {
            FILE *f = L->ang.f;
            sodnf_angles_write_row(f, m.utime, m.body_id, m.side == SODNF_ARM_ANGLES_T_LEFT, m.theta,
                                   (uint8_t)m.valid_mask,
                                   m.reject == 0 ? "ok" : (m.reject_name ? m.reject_name : "?"));
            if (ferror(f) || fflush(f) != 0)
                write_failed(L, &L->ang);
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
    L.cen.header = SODNF_CENTROIDS_HEADER;
    L.ang.header = SODNF_ANGLES_HEADER;
    L.pre.header = "utime,demo_index,start_utime,elapsed,place,confidence,runner_up,runner_up_confidence,share";
    L.ch_pre = SODNF_MSG_CH_PREDICTION;
    L.ch_cen = SODNF_MSG_CH_CENTROID;
    L.ch_ang = SODNF_MSG_CH_ANGLES;
    L.ch_status = SODNF_MSG_CH_STATUS;
    const char *url = NULL, *replay = NULL;
    static const char usage[] =
        "usage: sodnf-log [-u URL | --replay LOG] --centroids C.csv [--angles A.csv] [--predictions P.csv]\n"
        "  -u URL                LCM URL (else $LCM_DEFAULT_URL, else LCM's default)\n"
        "  --replay LOG          read the daemon's outputs from an event log instead\n"
        "  --centroids C.csv     the centroid table (required)\n"
        "  --angles A.csv        also the angles table (needs publish_angles in the daemon)\n"
        "  --predictions P.csv   also the partial reads of movements under way (the daemon's predict_every)\n"
        "  --follow              also print every centroid and status message as a line\n"
        "  --centroid_channel CH (default " SODNF_MSG_CH_CENTROID ")\n"
        "  --angles_channel CH   (default " SODNF_MSG_CH_ANGLES ")\n"
        "  --status_channel CH   (default " SODNF_MSG_CH_STATUS ")\n"
        "  --prediction_channel CH (default " SODNF_MSG_CH_PREDICTION ")\n";
    cli_spec_t spec = {"sodnf-log", usage, NULL, NULL, 0, NULL};
    cli_t c;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c))
        if (!(cli_opt(&c, "u", &url) || cli_opt(&c, "replay", &replay) ||
              cli_opt(&c, "centroids", &L.cen.path) || cli_opt(&c, "angles", &L.ang.path) ||
              cli_opt(&c, "predictions", &L.pre.path) || cli_opt(&c, "prediction_channel", &L.ch_pre) ||
              cli_flag(&c, "follow", &L.follow) ||
              cli_opt(&c, "centroid_channel", &L.ch_cen) ||
              cli_opt(&c, "angles_channel", &L.ch_ang) || cli_opt(&c, "status_channel", &L.ch_status)))
            cli_param(&c);
    if (cli_end(&c) != 0)
        return cli_exit(&c);
    if (!L.cen.path) {
        cli_eprintf("sodnf-log: --centroids C.csv is required\n");
        return 2;
    }
    char err[SODNF_PATH_MAX + 256];
    L.input = replay;
    /* refuse bad outputs before reading anything */
    const char *in[] = {replay};
    sodnf_path_use_t use[4 + CLI_MAX_READ] = {{"--replay", replay, 0}, {"--centroids", L.cen.path, 1},
                                              {"--angles", L.ang.path, 1}, {"--predictions", L.pre.path, 1}};
    int nu = cli_inputs_add(&c, use, 4, 4 + CLI_MAX_READ); /* its --config files too */
    if (sodnf_paths_distinct(use, nu, err, sizeof err) < 0) {
        cli_eprintf("sodnf-log: %s\n", err);
        return 2;
    }
    if (sodnf_outfile_check(L.cen.path, in, 1, err, sizeof err) < 0 ||
        (L.ang.path && sodnf_outfile_check(L.ang.path, in, 1, err, sizeof err) < 0) ||
        (L.pre.path && sodnf_outfile_check(L.pre.path, in, 1, err, sizeof err) < 0)) {
        cli_eprintf("sodnf-log: %s\n", err);
        return 2;
    }
    if (L.ang.path && !strcmp(L.ang.path, L.cen.path)) {
        cli_eprintf("sodnf-log: --centroids and --angles are both %s\n", L.cen.path);
        return 2;
    }
    int damaged = 0;
    uint64_t inputs = 0;
    if (create_outputs(&L) < 0)
        return 1;
    if (replay) {
        sodnf_log_reader_t *rd = sodnf_log_open(replay, 0, err, sizeof err);
        if (!rd) {
            cli_eprintf("sodnf-log: %s\n", err);
            return 1;
        }
        sodnf_log_event_t ev;
        int r;
        while ((r = sodnf_log_next(rd, &ev, err, sizeof err)) > 0) {
            /* the daemon's input, not its output: said at the end */
            inputs += !strcmp(ev.channel, SODNF_MSG_CH_SKELETON) || !strcmp(ev.channel, SODNF_MSG_CH_MARKER);
            handle(&L, ev.channel, ev.data, ev.datalen);
        }
        if (r < 0) {
            cli_eprintf("sodnf-log: %s\n", err);
            damaged = 1;
        }
        sodnf_log_close(rd);
    } else {
        /* SIGHUP and SIGUSR1 must not end the logger silently */
        static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1};
        int sig_fd = cli_signals_install(sigs, 4);
        if (sig_fd < 0) {
            cli_eprintf("sodnf-log: signals: %s\n", strerror(errno));
            return 1;
        }
        lcm_t *lcm = lcm_create(url);
        if (!lcm) {
            cli_eprintf("sodnf-log: cannot open LCM %s\n", url ? url : "(default URL)");
            return 1;
        }
        lcm_subscribe(lcm, L.ch_cen, on_raw, &L);
        if (L.ang.path)
            lcm_subscribe(lcm, L.ch_ang, on_raw, &L);
        if (L.pre.path)
            lcm_subscribe(lcm, L.ch_pre, on_raw, &L);
        lcm_subscribe(lcm, L.ch_status, on_raw, &L);
        int fd = lcm_get_fileno(lcm);
        for (;;) {
            struct pollfd pf[2] = {{fd, POLLIN, 0}, {sig_fd, POLLIN, 0}};
            int r = poll(pf, 2, -1);
            if (r < 0 && errno != EINTR)
                break;
            if (r > 0 && (pf[0].revents & POLLIN))
                lcm_handle(lcm);
            if (L.failed)
                break;
            if (r > 0 && (pf[1].revents & POLLIN)) {
                int got[16], n = cli_signals_read(sig_fd, got, 16), stop = 0;
                for (int i = 0; i < n; i++) {
                    if (got[i] == SIGINT || got[i] == SIGTERM)
                        stop = 1;
                    else
                        cli_eprintf("sodnf-log: %" PRIu64 " centroids, %" PRIu64 " angle rows so far\n",
                                L.cen.rows, L.ang.rows);
                }
                if (stop)
                    break;
            }
        }
        lcm_destroy(lcm);
    }
    if (damaged) {
        sodnf_outfile_abort(&L.cen.of);
        sodnf_outfile_abort(&L.ang.of);
        sodnf_outfile_abort(&L.pre.of);
        cli_eprintf("sodnf-log: the log is damaged: no table written\n");
        free(L.config);
        return 1;
    }
    if (replay && L.cen.rows == 0 && L.statuses == 0 && inputs > 0) {
        sodnf_outfile_abort(&L.cen.of);
        sodnf_outfile_abort(&L.ang.of);
        sodnf_outfile_abort(&L.pre.of);
        cli_eprintf("sodnf-log: %s holds %" PRIu64 " skeleton and marker messages and no output of the daemon: "
                        "it is a log the daemon reads (a tracker's, or sodnf-import's); give the log that "
                        "'sodnfd --replay %s --out OUT.lcmlog' writes. No table written\n",
                replay, inputs, replay);
        free(L.config);
        return 1;
    }
    /* an empty run still leaves a table with its header */
    open_out(&L, &L.cen);
    if (L.ang.path)
        open_out(&L, &L.ang);
    if (L.pre.path)
        open_out(&L, &L.pre);
    out_t *outs[3] = {&L.cen, &L.ang, &L.pre};
    /* written whole first (flushed, checked), then committed */
    for (int i = 0; i < 3 && !L.failed; i++)
        if (outs[i]->f && (fflush(outs[i]->f) != 0 || ferror(outs[i]->f)))
            write_failed(&L, outs[i]);
    for (int i = 0; i < 3 && !L.failed; i++)
        if (outs[i]->f && sodnf_outfile_commit(&outs[i]->of, err, sizeof err) < 0) {
            cli_eprintf("sodnf-log: %s\n", err);
            L.failed = 1;
        }
    if (L.failed) {
        sodnf_outfile_abort(&L.cen.of);
        sodnf_outfile_abort(&L.ang.of);
        sodnf_outfile_abort(&L.pre.of);
        cli_eprintf("sodnf-log: failed: no complete table written\n");
        free(L.config);
        return 1;
    }
    cli_eprintf("sodnf-log: %" PRIu64 " centroids to %s", L.cen.rows, L.cen.path);
    if (L.ang.path)
        cli_eprintf(", %" PRIu64 " angle rows to %s", L.ang.rows, L.ang.path);
    if (L.pre.path)
        cli_eprintf(", %" PRIu64 " predictions to %s", L.pre.rows, L.pre.path);
    cli_eprintf("; %" PRIu64 " status messages, %" PRIu64 " undecodable\n", L.statuses, L.bad);
    /* a known loss is a failure (exit 1), the table kept as far as it goes */
    int rc = 0;
    if (L.missing) {
        cli_eprintf("sodnf-log: %" PRIu64 " centroid%s never arrived (gaps in the demonstration indices: lost on "
                    "the network, or the logger stopped reading): the table is incomplete\n",
                    L.missing, L.missing > 1 ? "s" : "");
        rc = 1;
    }
    if (L.foreign) {
        cli_eprintf("sodnf-log: %" PRIu64 " centroid%s of another run left out (the first #%" PRId64 " after #%" PRId64
                    "): give each daemon its own LCM group or channel (centroid_channel)\n",
                    L.foreign, L.foreign > 1 ? "s" : "", L.first_foreign, L.foreign_after);
        rc = 1;
    }
    free(L.config);
    cli_free(&c);
    return rc;
}
