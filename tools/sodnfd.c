/*
 * sodnfd: the daemon a robot runs. One thread: poll() on the LCM file
 * descriptor and a signal self-pipe; everything else is the library's
 * pipeline (through the LCM glue's node, src/lcm/node.c).
 *
 *   live:   sodnfd [-u URL] [options]
 *   replay: sodnfd --replay IN.lcmlog --out OUT.lcmlog [--speed X] [options]
 *
 * SIGINT/SIGTERM stop cleanly (final checkpoint and status), SIGHUP reopens
 * --logfile, SIGUSR1 prints the counters.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/lcm/log.h"
#include "sodnf/hash.h"
#include "sodnf/error.h"
#include "sodnf/lcm/node.h"
#include "sodnf/outfile.h"
#include "sodnf/platform.h"

typedef struct {
    char url[SODNF_CONFIG_STRING_MAX];
    char replay[SODNF_CONFIG_STRING_MAX];
    char out[SODNF_CONFIG_STRING_MAX];
    char logfile[SODNF_CONFIG_STRING_MAX];
    double speed;
#define SODNFD_MIN_SPEED 1e-3
    int fresh, skip_damaged, resume_other;
} opts_t;

static const char usage[] =
    "usage: sodnfd [-u URL] [options]                      live, on LCM\n"
    "       sodnfd --replay IN.lcmlog --out OUT.lcmlog [--speed X] [options]\n"
    "  -u URL               LCM URL (else $LCM_DEFAULT_URL, else LCM's default)\n"
    "  --replay IN          read IN with the project's log reader (damage is an error with its\n"
    "                       offset, never taken for the end); ends at its end\n"
    "  --out OUT            write everything the daemon publishes to the log OUT\n"
    "  --speed X            replay speed (0: as fast as possible, the default; else 0.001..1e9)\n"
    "  --preset NAME        engine parameters: default (with the extensions), faithful\n"
    "                       (the model as specified, extensions off) or thesis (Table 4.1)\n"
    "  --fresh              ignore an existing checkpoint (it is overwritten)\n"
    "  --skip_damaged       replay: skip damaged stretches of IN (counted) instead of\n"
    "                       refusing the log\n"
    "  --resume_other       replay: go on learning from IN although the checkpoint was\n"
    "                       learnt from another recording (or live): nothing of IN is skipped\n"
    "                       (not needed with --adapt 0: recognising skips nothing anyway)\n"
    "  --logfile PATH       write messages there instead of stderr (SIGHUP reopens)\n"
    "  --params-markdown    print every parameter as Markdown tables and exit\n";

/* --logfile: stderr becomes the file (appended), reopened on SIGHUP for a
 * log rotator. The stderr the daemon started with is kept aside: a reopen
 * that fails goes back to it and says so there, instead of leaving the
 * daemon with no stderr at all (freopen's failure closes it). */
static int saved_stderr = -1;

static int reopen_log(const char *path)
{
    if (!path[0])
        return 0;
    char err[SODNF_PATH_MAX + 256];
    if (sodnf_outfile_follow_check(path, err, sizeof err) < 0) {
        errno = EACCES;
        return -1;
    }
    if (saved_stderr < 0 && (saved_stderr = fcntl(2, F_DUPFD_CLOEXEC, 3)) < 0)
        return -1;
    int fd = open(path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    struct stat st;
    if (fd >= 0 && (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))) {
        close(fd);
        fd = -1;
        errno = EINVAL;
    }
    if (fd < 0) {
        int e = errno;
        fflush(stderr);
        dup2(saved_stderr, 2);
        errno = e;
        return -1;
    }
    fflush(stderr);
    int r = dup2(fd, 2);
    close(fd);
    setvbuf(stderr, NULL, _IOLBF, 0);
    return r < 0 ? -1 : 0;
}

/* SIGINT/SIGTERM: stop; SIGUSR1: counters; SIGHUP: reopen the log file.
 * Returns the stopping signal, or 0. */
static int handle_signals(int sig_fd, sodnf_node_t *d, const opts_t *op)
{
    int got[16], stop = 0;
    int n = cli_signals_read(sig_fd, got, 16);
    for (int i = 0; i < n; i++) {
        if (got[i] == SIGINT || got[i] == SIGTERM)
            stop = got[i];
        else if (got[i] == SIGUSR1)
            sodnf_node_print_counters(d, stderr);
        else if (got[i] == SIGHUP && reopen_log(op->logfile) < 0)
            cli_eprintf("sodnfd: cannot reopen --logfile %s on SIGHUP: %s; messages go to the stderr sodnfd "
                        "started with\n", op->logfile, strerror(errno));
    }
    return stop;
}

static sodnf_node_t *start_node(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *pp,
                                const opts_t *op, lcm_t *lcm, lcm_eventlog_t *out, int replay, int *resumed_out,
                                int *usage_out)
{
    *resumed_out = 0;
    *usage_out = 0;
    char err[1024];
    sodnf_node_t *d = sodnf_node_create(o, pp, lcm, out, replay, err, sizeof err);
    if (!d) {
        *usage_out = sodnf_err_kind(errno) == SODNF_ERR_CONFIG; /* exit 2: the configuration; else 1 */
        cli_eprintf("sodnfd: %s\n", err);
        return NULL;
    }
    int resumed = 0;
    if (sodnf_node_resume(d, op->fresh, &resumed, err, sizeof err) < 0) {
        /* the advice follows the kind of failure, never "--fresh" for a
         * checkpoint that may be good */
        sodnf_err_kind_t k = sodnf_err_kind(errno);
        static const char *const advice[] = {
            [SODNF_ERR_DAMAGED] = "it is damaged and left as it is; --fresh starts learning anew (and overwrites it)",
            [SODNF_ERR_OTHER] = "it is left as it is: run with the configuration it was made with, or --fresh to "
                                "start anew (overwriting it)",
            [SODNF_ERR_MISSING] = "it could not be opened; nothing was changed",
            [SODNF_ERR_ACCESS] = "this user may not read it (permission); it is left as it is",
            [SODNF_ERR_RESOURCE] = "a resource limit (open files, memory), not a bad checkpoint: it is left as "
                                   "it is; run again when the resource is free",
            [SODNF_ERR_IO] = "it could not be read (an I/O error); it is left as it is",
            [SODNF_ERR_CONFIG] = "it is left as it is",
            [SODNF_ERR_BUSY] = "it is left as it is",
        };
        cli_eprintf("sodnfd: refusing checkpoint %s\nsodnfd: %s\n", err, advice[k]);
        sodnf_node_destroy(d);
        return NULL;
    }
    *resumed_out = resumed;
    return d;
}

/* Said only once every check of the checkpoint has passed (a replay
 * checks its recording after start_node): "resumed" is never followed by
 * a refusal. */
static void say_resumed(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *pp, sodnf_node_t *d,
                        int resumed, int replay)
{
    if (resumed && !pp->opts.adapt)
        cli_eprintf("sodnfd: recognising with %s (%" PRId64 " presentations learnt, %d places): adapt 0 "
                        "learns nothing, the checkpoint stays as it is\n",
                o->checkpoint, sodnf_pipeline_demo_index(sodnf_node_pipeline(d)),
                sodnf_places_count(sodnf_pipeline_places(sodnf_node_pipeline(d))));
    else if (resumed)
        cli_eprintf("sodnfd: resumed from %s: %" PRId64 " presentations learnt%s\n",
                o->checkpoint, sodnf_pipeline_demo_index(sodnf_node_pipeline(d)),
                replay ? " (skipped again in this replay)" : "");
    else if (!pp->opts.adapt)
        cli_eprintf("sodnfd: adapt 0 without a learnt checkpoint: recognising with the initial weights\n");
}

/* "0,2-3" -> set; -1 with the reason for a malformed list or a CPU this
 * machine does not have */
/* The real-time options, after everything is allocated: each one asked
 * for and not permitted is an error that says what would permit it. */
static int apply_realtime(const sodnf_node_opts_t *o)
{
    char err[512];
    if (o->cpu_affinity[0] && sodnf_platform_set_cpus(o->cpu_affinity, err, sizeof err) != 0) {
        if (err[0])
            cli_eprintf("sodnfd: %s\n", err);
        else
            cli_eprintf("sodnfd: cpu_affinity %s: %s (a cpuset or the unit's CPUAffinity= may forbid "
                            "these CPUs)\n", o->cpu_affinity, strerror(errno));
        return -1;
    }
    if (o->lock_memory && sodnf_platform_lock_memory() != 0) {
        int e = errno;
        cli_eprintf("sodnfd: lock_memory: mlockall: %s (%s)\n", strerror(e),
                e == EPERM || e == ENOMEM ? "needs CAP_IPC_LOCK, or RLIMIT_MEMLOCK as large as the daemon: "
                                            "ulimit -l unlimited, or LimitMEMLOCK=infinity in the unit"
                                          : "see mlockall(2)");
        return -1;
    }
    if (o->rt_priority > 0 && sodnf_platform_set_fifo(o->rt_priority) != 0) {
        int e = errno;
        cli_eprintf("sodnfd: rt_priority %d: SCHED_FIFO: %s (%s)\n", o->rt_priority, strerror(e),
                e == EPERM ? "needs CAP_SYS_NICE, or a hard RLIMIT_RTPRIO of at least this: ulimit -r, or "
                             "LimitRTPRIO= in the unit"
                           : "see sched_setscheduler(2)");
        return -1;
    }
    if (o->rt_priority > 0 || o->cpu_affinity[0] || o->lock_memory)
        cli_eprintf("sodnfd: real-time: %s%s%s%s%s\n", o->rt_priority > 0 ? "SCHED_FIFO " : "",
                o->rt_priority > 0 ? "priority set" : "", o->cpu_affinity[0] ? ", CPUs " : "", o->cpu_affinity,
                o->lock_memory ? ", memory locked" : "");
    return 0;
}

/* The URL the daemon listens on, as LCM takes it: -u, else
 * $LCM_DEFAULT_URL, else LCM's own default */
static const char *url_said(const char *url)
{
    static char buf[SODNF_CONFIG_STRING_MAX + 64];
    const char *env = getenv("LCM_DEFAULT_URL");
    if (url[0])
        return url;
    if (env && env[0]) {
        snprintf(buf, sizeof buf, "%s (from LCM_DEFAULT_URL)", env);
        return buf;
    }
    return "LCM's default (udpm://239.255.76.67:7667?ttl=0)";
}

static int run_live(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *pp, const opts_t *op,
                    int sig_fd)
{
    lcm_t *lcm = lcm_create(op->url[0] ? op->url : NULL);
    if (!lcm) {
        cli_eprintf("sodnfd: cannot open LCM %s\n", op->url[0] ? op->url : "(default URL)");
        return 1;
    }
    int resumed, usage;
    sodnf_node_t *d = start_node(o, pp, op, lcm, NULL, 0, &resumed, &usage);
    if (!d) {
        lcm_destroy(lcm);
        return usage ? 2 : 1;
    }
    if (apply_realtime(o) < 0) {
        sodnf_node_destroy(d);
        lcm_destroy(lcm);
        return 2;
    }
    say_resumed(o, pp, d, resumed, 0);
    sodnf_node_watch_udp(d); /* after LCM's sockets exist: its subscriptions are made */
    cli_eprintf("sodnfd: listening on %s, n_som %d, n_obs %d, seed %" PRIu64 "\n",
            url_said(op->url), sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_som,
            sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_obs, pp->eng.seed);
    int fd = lcm_get_fileno(lcm), stop = 0;
    sodnf_node_tick(d, cli_now()); /* the config goes out at once */
    while (!stop) {
        struct pollfd pf[2] = {{fd, POLLIN, 0}, {sig_fd, POLLIN, 0}};
        int r = poll(pf, 2, 200);
        if (r < 0 && errno != EINTR) {
            cli_eprintf("sodnfd: poll: %s\n", strerror(errno));
            break;
        }
        if (r > 0 && (pf[0].revents & POLLIN))
            lcm_handle(lcm);
        sodnf_node_tick(d, cli_now());
        if (r > 0 && (pf[1].revents & POLLIN))
            stop = handle_signals(sig_fd, d, op);
    }
    if (stop)
        cli_eprintf("sodnfd: stopping on %s\n", stop == SIGINT ? "SIGINT" : "SIGTERM");
    int fin = sodnf_node_finish(d, 1);
    sodnf_node_print_counters(d, stderr);
    sodnf_node_destroy(d);
    lcm_destroy(lcm);
    return fin < 0 ? 1 : 0;
}

/* Sleep until the monotonic time t; signals do not cut it short unless
 * they ask to stop (returns the stopping signal, or 0). */
static int sleep_until(double t, int sig_fd, sodnf_node_t *d, const opts_t *op)
{
    for (;;) {
        double left = t - cli_now();
        if (left <= 0)
            return 0;
        struct pollfd pf = {sig_fd, POLLIN, 0};
        int ms = left > 1 ? 1000 : (int)(left * 1000) + 1;
        int r = poll(&pf, 1, ms);
        if (r > 0) {
            int stop = handle_signals(sig_fd, d, op);
            if (stop)
                return stop;
        }
        /* r < 0 is EINTR: go on sleeping */
    }
}

/* A replay resumed from a checkpoint goes on only on the recording it was
 * learnt from (or --resume_other says it is another), and only with the
 * earlier OUT that holds its centroids; else it is refused (never learnt
 * again over what the checkpoint holds: --fresh says so). 0 with
 * *learnt_out the presentations skipped, or the exit code, said (the
 * caller closes what it opened). */
static int replay_resumes(const sodnf_node_opts_t *o, const opts_t *op, sodnf_node_t *d, int64_t *learnt_out)
{
    /* resume knows what it resumes: the checkpoint names the events it was
     * learnt from; skipping them is only right on the same recording */
    char err[SODNF_PATH_MAX + 256];
    int64_t learnt = sodnf_pipeline_skipping(sodnf_node_pipeline(d));
    *learnt_out = 0;
    if (learnt > 0) {
        sodnf_node_source_t src;
        sodnf_node_resumed_source(d, &src);
        uint64_t h = 0;
        const char *why = NULL;
        if (src.kind == SODNF_SOURCE_LIVE)
            why = "it was learnt live, not from this recording";
        else if (src.kind == SODNF_SOURCE_LOG) {
            if (sodnf_log_prefix_hash(op->replay, src.events, &h, err, sizeof err) < 0 &&
                sodnf_err_kind(errno) != SODNF_ERR_DAMAGED) {
                /* the recording could not be read again: that says
                 * nothing about the checkpoint */
                cli_eprintf("sodnfd: %s\nsodnfd: nothing learnt, nothing written; the checkpoint is left "
                                "as it is\n", err);
                return 1;
            }
            if (h != src.hash)
                why = "it was learnt from another recording (the first events differ)";
        }
        if (why && !op->resume_other) {
            cli_eprintf("sodnfd: refusing checkpoint %s: %s\nsodnfd: it is left as it is; --resume_other "
                            "goes on learning from %s (skipping nothing), --fresh starts anew\n",
                    o->checkpoint, why, op->replay);
            return 1;
        }
        if (why) {
            cli_eprintf("sodnfd: %s; learning goes on from the start of %s\n", why, op->replay);
            sodnf_node_resume_other(d);
            learnt = 0;
        } else if (src.kind == SODNF_SOURCE_UNKNOWN && op->resume_other) {
            /* an older release's checkpoint says nothing of its recording:
             * --resume_other is then taken at its word */
            cli_eprintf("sodnfd: the checkpoint does not record its recording (an older release); "
                            "--resume_other: learning goes on from the start of %s\n", op->replay);
            sodnf_node_resume_other(d);
            learnt = 0;
        } else if (src.kind == SODNF_SOURCE_UNKNOWN)
            cli_eprintf("sodnfd: the checkpoint does not record its recording (an older release): "
                            "taken to be %s (--resume_other if it is another)\n", op->replay);
        /* the centroids before the checkpoint come from the earlier OUT:
         * it must be the one the checkpoint was saved with. Missing (a
         * failed write left none) or another run's: what was learnt is
         * never thrown away unasked; refused, saying what --fresh loses */
        char prev[SODNF_PATH_MAX + 320];
        /* indices in OUT run on from the presentations before this recording */
        int64_t upto = sodnf_node_recording_base(d) + learnt;
        if (learnt > 0 && !(sodnf_node_earlier_output(op->out, prev, sizeof prev) == 0 &&
                            sodnf_node_earlier_matches(prev, &src, upto, o))) {
            cli_eprintf("sodnfd: refusing to resume: checkpoint %s holds %" PRId64 " presentations of %s, but %s "
                        "does not hold their centroids (missing, or another run's output)\nsodnfd: nothing "
                        "learnt, nothing written; give the OUT it was saved with, another --checkpoint, or "
                        "--fresh to learn anew from the start (the %" PRId64 " presentations learnt are then "
                        "lost)\n",
                        o->checkpoint, learnt, op->replay, op->out, upto);
            return 1;
        }
        if (learnt > 0)
            sodnf_node_outputs_continue(d, src.out_count, src.out_hash);
    }
    *learnt_out = learnt;
    return 0;
}

/* Replay: the log is read by the project's own reader (a damaged log is an
 * error with its offset, never taken for its end), every event goes to
 * the node, every output to OUT (written beside it and renamed into place
 * only when complete). */
static int run_replay(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *pp, const opts_t *op,
                      int sig_fd)
{
    char err[SODNF_PATH_MAX + 256];
    int64_t total = 0;
    /* the whole log's structure first: a damaged log is refused before
     * anything is learnt or written */
    if (!op->skip_damaged && sodnf_log_check(op->replay, &total, err, sizeof err) < 0) {
        int damaged = sodnf_err_kind(errno) == SODNF_ERR_DAMAGED;
        cli_eprintf("sodnfd: %s\nsodnfd: nothing learnt, nothing written%s\n", err,
                damaged ? " (--skip_damaged skips damaged stretches and counts them)" : "");
        return 1;
    }
    const char *inputs[] = {op->replay, o->checkpoint[0] ? o->checkpoint : NULL};
    if (o->checkpoint[0] && sodnf_outfile_check(o->checkpoint, inputs, 1, err, sizeof err) < 0) {
        cli_eprintf("sodnfd: checkpoint %s\n", err);
        return 2;
    }
    sodnf_log_writer_t lw;
    if (sodnf_log_writer_begin(&lw, op->out, inputs, 2, err, sizeof err) < 0) {
        cli_eprintf(lw.refused ? "sodnfd: --out %s\n" : "sodnfd: %s\n", err);
        return lw.refused ? 2 : 1;
    }
    lcm_eventlog_t *out = lw.log;
    sodnf_log_reader_t *rd = sodnf_log_open(op->replay, op->skip_damaged, err, sizeof err);
    if (!rd) {
        cli_eprintf("sodnfd: %s\n", err);
        sodnf_log_writer_abort(&lw);
        return 1;
    }
    int resumed, usage;
    sodnf_node_t *d = start_node(o, pp, op, NULL, out, 1, &resumed, &usage);
    int rt = d ? apply_realtime(o) : 0;
    if (!d || rt < 0) {
        sodnf_node_destroy(d);
        sodnf_log_close(rd);
        sodnf_log_writer_abort(&lw);
        return d || usage ? 2 : 1;
    }
    int64_t learnt = 0;
    int rc = replay_resumes(o, op, d, &learnt);
    /* the earlier OUT's centroids are those indexed below this (the
     * recording may have begun after presentations of another) */
    int64_t upto = d ? sodnf_node_recording_base(d) + learnt : 0;
    if (rc) {
        sodnf_node_destroy(d);
        sodnf_log_close(rd);
        sodnf_log_writer_abort(&lw);
        return rc;
    }
    say_resumed(o, pp, d, resumed, 1);
    cli_eprintf("sodnfd: replaying %s, n_som %d, n_obs %d, seed %" PRIu64 "\n", op->replay,
            sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_som,
            sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_obs, pp->eng.seed);
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnfd replay");
    double t0 = cli_now();
    int64_t first = 0;
    int stop = 0, damaged = 0, r;
    sodnf_log_event_t ev;
    while (!stop && (r = sodnf_log_next(rd, &ev, err, sizeof err)) != 0) {
        if (r < 0) {
            damaged = 1;
            break;
        }
        if (op->speed > 0) {
            if (sodnf_log_count(rd) == 1)
                first = ev.utime;
            stop = sleep_until(t0 + (double)(ev.utime - first) / 1e6 / op->speed, sig_fd, d, op);
            if (stop)
                break;
        }
        sodnf_node_set_source(d, sodnf_log_count(rd), sodnf_log_hash(rd));
        sodnf_node_handle(d, ev.channel, ev.data, ev.datalen);
        if ((sodnf_log_count(rd) & 255) == 0) {
            struct pollfd pf = {sig_fd, POLLIN, 0};
            if (poll(&pf, 1, 0) > 0)
                stop = handle_signals(sig_fd, d, op);
            cli_progress_update(&prog, (double)sodnf_log_position(rd), (double)sodnf_log_size(rd), "bytes");
        }
    }
    cli_progress_end(&prog);
    /* learning is saved on a stop (to resume), not after damage: the
     * checkpoint would claim a log that was not read */
    int fin = sodnf_node_finish(d, !damaged);
    sodnf_node_print_counters(d, stderr);
    uint64_t failed = sodnf_node_count(d, SODNF_NODE_PUBLISH_FAILED);
    int64_t events = sodnf_log_count(rd), skipped = sodnf_log_damaged(rd);
    int64_t skipped_bytes = sodnf_log_skipped_bytes(rd);
    sodnf_log_close(rd);
    sodnf_node_destroy(d);
    int write_bad = sodnf_log_writer_close(&lw) < 0;
    if (damaged) {
        sodnf_log_writer_abort(&lw);
        cli_eprintf("sodnfd: %s\nsodnfd: replay failed after %" PRId64 " events: no output "
                        "written, no final checkpoint\n", err, events);
        return 1;
    }
    if (write_bad || failed) {
        sodnf_log_writer_abort(&lw);
        cli_eprintf("sodnfd: writing %s failed (%" PRIu64 " outputs not written): no output left%s\n",
                op->out, failed, o->checkpoint[0] ? "; the checkpoint's presentations have no centroids now: --fresh learns anew" : "");
        return 1;
    }
    char earlier[SODNF_PATH_MAX + 320];
    if (learnt > 0 && sodnf_node_earlier_output(op->out, earlier, sizeof earlier) == 0) {
        /* the OUT of the run this one resumes: its earlier centroids */
        err[0] = 0;
        if (sodnf_node_merge_earlier(earlier, lw.of.tmp, op->out, op->replay, upto, o, err, sizeof err) < 0) {
            sodnf_log_writer_abort(&lw);
            cli_eprintf("sodnfd: %s\n", err);
            return 1;
        }
        sodnf_log_writer_abort(&lw);
        if (strcmp(earlier, op->out) != 0)
            unlink(earlier); /* a killed run's leftover, now merged */
        cli_eprintf("sodnfd: the centroids of the %" PRId64 " presentations before the checkpoint kept "
                        "from %s\n", learnt, earlier);
    } else if (sodnf_log_writer_commit(&lw, err, sizeof err) < 0) {
        cli_eprintf("sodnfd: %s\n", err);
        return 1;
    }
    if (stop) {
        cli_eprintf("sodnfd: replay stopped by %s after %" PRId64 " events in %.2f s; %s"
                        "outputs so far in %s\n",
                stop == SIGINT ? "SIGINT" : "SIGTERM", events, cli_now() - t0,
                o->checkpoint[0] ? "what was learnt is in the checkpoint, " : "", op->out);
        return fin < 0 ? 1 : 128 + stop;
    }
    cli_eprintf("sodnfd: replay done: %" PRId64 " events%s in %.2f s, outputs in %s\n", events,
            skipped ? " (damaged stretches skipped: see above)" : "", cli_now() - t0, op->out);
    if (skipped)
        cli_eprintf("sodnfd: %" PRId64 " damaged stretches (%" PRId64 " bytes) skipped\n",
                skipped, skipped_bytes);
    if (fin < 0) {
        cli_eprintf("sodnfd: the final checkpoint %s was not written (see above)\n", o->checkpoint);
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t pp;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_NODE_GROUPS];
    sodnf_node_config_groups(&o, &pp, g);
    cli_t c;
    cli_spec_t spec = {"sodnfd", usage, "every parameter", g, SODNF_NODE_GROUPS, &pp};
    opts_t op;
    memset(&op, 0, sizeof op);
    const char *url_opt = NULL, *replay_path = NULL, *out_path = NULL, *logfile = NULL;
    int markdown = 0;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c)) {
        if (cli_opt(&c, "u", &url_opt) || cli_opt(&c, "replay", &replay_path) ||
            cli_opt(&c, "out", &out_path) || cli_opt(&c, "logfile", &logfile) ||
            cli_opt_double(&c, "speed", 0, 1e9, &op.speed) || cli_flag(&c, "fresh", &op.fresh) ||
            cli_flag(&c, "skip_damaged", &op.skip_damaged) ||
            cli_flag(&c, "resume_other", &op.resume_other) ||
            cli_flag(&c, "params_markdown", &markdown))
            continue;
        cli_param(&c);
    }
    /* slower than a thousandth of real time, a minute of recording takes
     * 17 hours: a mistyped value, not a replay anyone waits for */
    if (op.speed > 0 && op.speed < SODNFD_MIN_SPEED)
        cli_fail(&c, "--speed %g: below %g (a second of the log would take %.3g s); 0 replays as fast as possible",
                 op.speed, SODNFD_MIN_SPEED, 1 / op.speed);
    if (cli_end(&c) != 0) {
        cli_free(&c);
        return cli_exit(&c);
    }
    snprintf(op.url, sizeof op.url, "%s", url_opt ? url_opt : "");
    snprintf(op.replay, sizeof op.replay, "%s", replay_path ? replay_path : "");
    snprintf(op.out, sizeof op.out, "%s", out_path ? out_path : "");
    snprintf(op.logfile, sizeof op.logfile, "%s", logfile ? logfile : "");
    cli_free(&c);
    if (markdown) {
        static const char *const titles[] = {"daemon",       "bodies", "arm angles",
                                             "demonstrations", "input vector", "engine",
                                             "places (docs/model.md §6a)", "novelty (docs/model.md §6b)"};
        /* a group without a title would print "(null)" */
        _Static_assert(sizeof titles / sizeof *titles == SODNF_NODE_GROUPS, "one title per config group");
        for (int k = 0; k < SODNF_NODE_GROUPS; k++) {
            cli_printf("\n#### %s\n\n", titles[k]);
            sodnf_config_markdown(stdout, &g[k], 1);
        }
        return 0;
    }
    int replay = op.replay[0] != 0;
    if (replay && !op.out[0]) {
        cli_eprintf("sodnfd: --replay needs --out OUT.lcmlog (where every output goes)\n");
        return 2;
    }
    {
        /* every file this run names, each once: one helper decides */
        char lock[SODNF_PATH_MAX + 8], err[2 * SODNF_PATH_MAX + 256];
        snprintf(lock, sizeof lock, "%s.lock", o.checkpoint);
        sodnf_path_use_t use[5 + CLI_MAX_READ] = {{"--replay", op.replay, 0},
                                                  {"--out", op.out, 1},
                                                  {"the checkpoint", o.checkpoint, 1},
                                                  {"the checkpoint's lock", o.checkpoint[0] ? lock : NULL, 1},
                                                  {"--logfile", op.logfile, 1}};
        int nu = cli_inputs_add(&c, use, 5, 5 + CLI_MAX_READ); /* its --config files */
        if (sodnf_paths_distinct(use, nu, err, sizeof err) < 0) {
            cli_eprintf("sodnfd: %s\n", err);
            return 2;
        }
    }
    if (reopen_log(op.logfile) < 0) {
        cli_eprintf("sodnfd: --logfile %s: %s (nothing started)\n", op.logfile,
                    errno == EACCES ? "permission, or a symlink another user owns in a world-writable directory"
                                    : strerror(errno));
        return 1;
    }
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1};
    int sig_fd = cli_signals_install(sigs, 4);
    if (sig_fd < 0) {
        cli_eprintf("sodnfd: signals: %s\n", strerror(errno));
        return 1;
    }
    return replay ? run_replay(&o, &pp, &op, sig_fd) : run_live(&o, &pp, &op, sig_fd);
}
