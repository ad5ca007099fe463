/*
 * sodnfd: the daemon a robot runs. One thread: poll() on the LCM file
 * descriptor and a signal self-pipe; everything else is the library's
 * pipeline (through tools/common/daemon.c).
 *
 *   live:   sodnfd [-u URL] [options]
 *   replay: sodnfd --replay IN.lcmlog --out OUT.lcmlog [--speed X] [options]
 *
 * SIGINT/SIGTERM stop cleanly (final checkpoint and status), SIGHUP reopens
 * --logfile, SIGUSR1 prints the counters.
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

#include "daemon.h"
#include "msg.h"

static int sig_pipe[2] = {-1, -1}; /* the one global: a signal handler has no user_data */

static void on_signal(int sig)
{
    int e = errno;
    unsigned char b = (unsigned char)sig;
    if (write(sig_pipe[1], &b, 1) < 0) {
        /* pipe full: a signal of the same kind is already pending */
    }
    errno = e;
}

static int install_signals(void)
{
    if (pipe(sig_pipe) < 0)
        return -1;
    for (int i = 0; i < 2; i++) {
        fcntl(sig_pipe[i], F_SETFL, fcntl(sig_pipe[i], F_GETFL) | O_NONBLOCK);
        fcntl(sig_pipe[i], F_SETFD, FD_CLOEXEC);
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        if (sigaction(sigs[i], &sa, NULL) < 0)
            return -1;
    signal(SIGPIPE, SIG_IGN);
    return 0;
}

typedef struct {
    char url[CONFIG_STRING_MAX];
    char replay[CONFIG_STRING_MAX];
    char out[CONFIG_STRING_MAX];
    char logfile[CONFIG_STRING_MAX];
    double speed;
    int fresh, print_config;
} cli_t;

static void usage(FILE *f, config_group_t *g)
{
    fprintf(f,
            "usage: sodnfd [-u URL] [options]                      live, on LCM\n"
            "       sodnfd --replay IN.lcmlog --out OUT.lcmlog [--speed X] [options]\n"
            "  -u URL            LCM URL (else $LCM_DEFAULT_URL, else LCM's default)\n"
            "  --replay IN       read IN through LCM's file provider; ends at its end\n"
            "  --out OUT         write everything the daemon publishes to the log OUT\n"
            "  --speed X         replay speed (0: as fast as possible, the default)\n"
            "  --preset NAME     engine parameters: default (with the extensions), faithful\n"
            "                    (the model as specified, extensions off) or thesis (Table 4.1)\n"
            "  --config FILE     key = value file; command-line keys override it\n"
            "  --fresh           ignore an existing checkpoint (it is overwritten)\n"
            "  --logfile PATH    write messages there instead of stderr (SIGHUP reopens)\n"
            "  --print-config    print the effective configuration and exit\n"
            "  --help\n"
            "every parameter, as --key=value (or key = value in --config):\n");
    config_help(f, g, DAEMON_GROUPS);
}

static int reopen_log(const char *path)
{
    if (!path[0])
        return 0;
    if (!freopen(path, "a", stderr))
        return -1;
    setvbuf(stderr, NULL, _IOLBF, 0);
    return 0;
}

int main(int argc, char **argv)
{
    daemon_opts_t o;
    pipeline_params_t pp;
    daemon_opts_default(&o);
    pipeline_params_default(&pp);
    config_group_t g[DAEMON_GROUPS];
    daemon_config_groups(&o, &pp, g);
    cli_t c;
    memset(&c, 0, sizeof c);
    char err[1024];
    /* a preset first, then the config file, then the command line */
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], "--preset") == 0 && sodnf_params_preset(&pp.eng, argv[i + 1]) < 0) {
            fprintf(stderr, "sodnfd: --preset: '%s' is not default, faithful or thesis\n", argv[i + 1]);
            return 2;
        }
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], "--config") == 0 &&
            config_load_file(g, DAEMON_GROUPS, argv[i + 1], err, sizeof err) < 0) {
            fprintf(stderr, "sodnfd: %s\n", err);
            return 2;
        }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout, g);
            return 0;
        } else if ((!strcmp(a, "--config") || !strcmp(a, "--preset")) && has) {
            i++;
        } else if (!strcmp(a, "-u") && has) {
            snprintf(c.url, sizeof c.url, "%s", argv[++i]);
        } else if (!strcmp(a, "--replay") && has) {
            snprintf(c.replay, sizeof c.replay, "%s", argv[++i]);
        } else if (!strcmp(a, "--out") && has) {
            snprintf(c.out, sizeof c.out, "%s", argv[++i]);
        } else if (!strcmp(a, "--logfile") && has) {
            snprintf(c.logfile, sizeof c.logfile, "%s", argv[++i]);
        } else if (!strcmp(a, "--speed") && has) {
            char *e;
            c.speed = strtod(argv[++i], &e);
            if (*e || !(c.speed >= 0)) {
                fprintf(stderr, "sodnfd: --speed: '%s' is not a speed >= 0\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--fresh")) {
            c.fresh = 1;
        } else if (!strcmp(a, "--print-config")) {
            c.print_config = 1;
        } else if (!strcmp(a, "--params-markdown")) {
            const char *titles[DAEMON_GROUPS] = {"daemon", "bodies", "arm angles", "demonstrations",
                                                 "input vector", "engine"};
            for (int k = 0; k < DAEMON_GROUPS; k++) {
                printf("\n#### %s\n\n", titles[k]);
                config_markdown(stdout, &g[k], 1);
            }
            return 0;
        } else {
            int r = config_parse_arg(g, DAEMON_GROUPS, argc, argv, &i, err, sizeof err);
            if (r <= 0) {
                fprintf(stderr, "sodnfd: %s\n", r < 0 ? err : "unknown option");
                if (r == 0)
                    fprintf(stderr, "sodnfd: '%s' (see --help)\n", a);
                return 2;
            }
        }
    }
    if (c.print_config) {
        config_print(stdout, g, DAEMON_GROUPS, NULL);
        return 0;
    }
    int replay = c.replay[0] != 0;
    if (replay && !c.out[0]) {
        fprintf(stderr, "sodnfd: --replay needs --out OUT.lcmlog (the file provider cannot publish)\n");
        return 2;
    }
    if (reopen_log(c.logfile) < 0) {
        fprintf(stderr, "sodnfd: --logfile %s: %s\n", c.logfile, strerror(errno));
        return 2;
    }
    if (install_signals() < 0) {
        fprintf(stderr, "sodnfd: signals: %s\n", strerror(errno));
        return 1;
    }
    char url[2 * CONFIG_STRING_MAX];
    if (replay)
        snprintf(url, sizeof url, "file://%s?speed=%g", c.replay, c.speed);
    else
        snprintf(url, sizeof url, "%s", c.url);
    lcm_t *lcm = lcm_create(url[0] ? url : NULL);
    if (!lcm) {
        fprintf(stderr, "sodnfd: cannot open LCM %s\n", url[0] ? url : "(default URL)");
        return 1;
    }
    lcm_eventlog_t *out = NULL;
    if (replay && !(out = lcm_eventlog_create(c.out, "w"))) {
        fprintf(stderr, "sodnfd: cannot write %s: %s\n", c.out, strerror(errno));
        lcm_destroy(lcm);
        return 1;
    }
    daemon_t *d = daemon_create(&o, &pp, lcm, out, replay, err, sizeof err);
    if (!d) {
        fprintf(stderr, "sodnfd: %s\n", err);
        lcm_destroy(lcm);
        if (out)
            lcm_eventlog_destroy(out);
        return 2;
    }
    int resumed = 0;
    if (daemon_resume(d, c.fresh, &resumed, err, sizeof err) < 0) {
        fprintf(stderr, "sodnfd: refusing checkpoint %s\nsodnfd: it is left as it is; use --fresh "
                        "to start learning anew (and overwrite it)\n", err);
        daemon_destroy(d);
        lcm_destroy(lcm);
        if (out)
            lcm_eventlog_destroy(out);
        return 2;
    }
    if (resumed)
        fprintf(stderr, "sodnfd: resumed from %s: %" PRId64 " presentations learnt%s\n",
                o.checkpoint, pipeline_demo_index(daemon_pipeline(d)),
                replay ? " (skipped again in this replay)" : "");
    fprintf(stderr, "sodnfd: %s %s, n_som %d, n_obs %d, seed %" PRIu64 "\n",
            replay ? "replaying" : "listening on", replay ? c.replay : (url[0] ? url : "LCM default"),
            pipeline_params(daemon_pipeline(d))->eng.n_som,
            pipeline_params(daemon_pipeline(d))->eng.n_obs, pp.eng.seed);

    int fd = lcm_get_fileno(lcm), stop = 0;
    progress_t prog;
    progress_init(&prog, "sodnfd replay");
    double t0 = msg_now();
    if (!replay)
        daemon_tick(d, msg_now()); /* the config goes out at once */
    while (!stop) {
        struct pollfd pf[2] = {{fd, POLLIN, 0}, {sig_pipe[0], POLLIN, 0}};
        int r;
        if (replay) {
            /* the file provider always has the next event: just handle it,
             * looking at the signal pipe between events */
            if (lcm_handle(lcm) != 0)
                break;
            r = poll(pf + 1, 1, 0);
            uint64_t fr = pipeline_count(daemon_pipeline(d), PIPE_FRAMES);
            if ((fr & 1023) == 0)
                progress_update(&prog, (double)fr, 0, "frames");
        } else {
            r = poll(pf, 2, 200);
            if (r < 0 && errno != EINTR) {
                fprintf(stderr, "sodnfd: poll: %s\n", strerror(errno));
                break;
            }
            if (r > 0 && (pf[0].revents & POLLIN))
                lcm_handle(lcm);
            daemon_tick(d, msg_now());
        }
        if (r > 0 && (pf[1].revents & POLLIN)) {
            unsigned char sigs[16];
            ssize_t n = read(sig_pipe[0], sigs, sizeof sigs);
            for (ssize_t i = 0; i < n; i++) {
                if (sigs[i] == SIGINT || sigs[i] == SIGTERM)
                    stop = 1;
                else if (sigs[i] == SIGUSR1)
                    daemon_print_counters(d, stderr);
                else if (sigs[i] == SIGHUP && reopen_log(c.logfile) < 0)
                    fprintf(stdout, "sodnfd: cannot reopen %s: %s\n", c.logfile, strerror(errno));
            }
        }
    }
    progress_end(&prog);
    daemon_finish(d);
    daemon_print_counters(d, stderr);
    if (replay)
        fprintf(stderr, "sodnfd: replay %s in %.2f s, outputs in %s\n",
                stop ? "stopped" : "done", msg_now() - t0, c.out);
    daemon_destroy(d);
    if (out)
        lcm_eventlog_destroy(out);
    lcm_destroy(lcm);
    return 0;
}
