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
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/lcm/node.h"

typedef struct {
    char url[SODNF_CONFIG_STRING_MAX];
    char replay[SODNF_CONFIG_STRING_MAX];
    char out[SODNF_CONFIG_STRING_MAX];
    char logfile[SODNF_CONFIG_STRING_MAX];
    double speed;
    int fresh;
} opts_t;

static const char usage[] =
    "usage: sodnfd [-u URL] [options]                      live, on LCM\n"
    "       sodnfd --replay IN.lcmlog --out OUT.lcmlog [--speed X] [options]\n"
    "  -u URL               LCM URL (else $LCM_DEFAULT_URL, else LCM's default)\n"
    "  --replay IN          read IN through LCM's file provider; ends at its end\n"
    "  --out OUT            write everything the daemon publishes to the log OUT\n"
    "  --speed X            replay speed (0: as fast as possible, the default)\n"
    "  --preset NAME        engine parameters: default (with the extensions), faithful\n"
    "                       (the model as specified, extensions off) or thesis (Table 4.1)\n"
    "  --fresh              ignore an existing checkpoint (it is overwritten)\n"
    "  --logfile PATH       write messages there instead of stderr (SIGHUP reopens)\n"
    "  --params-markdown    print every parameter as Markdown tables and exit\n";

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
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t pp;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_NODE_GROUPS];
    sodnf_node_config_groups(&o, &pp, g);
    cli_t c;
    cli_spec_t spec = {"sodnfd", usage, "every parameter", g, SODNF_NODE_GROUPS, &pp.eng};
    opts_t op;
    memset(&op, 0, sizeof op);
    char err[1024];
    const char *url_opt = NULL, *replay_path = NULL, *out_path = NULL, *logfile = NULL;
    int markdown = 0;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c)) {
        if (cli_opt(&c, "u", &url_opt) || cli_opt(&c, "replay", &replay_path) ||
            cli_opt(&c, "out", &out_path) || cli_opt(&c, "logfile", &logfile) ||
            cli_opt_double(&c, "speed", 0, 1e9, &op.speed) || cli_flag(&c, "fresh", &op.fresh) ||
            cli_flag(&c, "params_markdown", &markdown))
            continue;
        cli_param(&c);
    }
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
        const char *titles[SODNF_NODE_GROUPS] = {"daemon", "bodies", "arm angles", "demonstrations",
                                                 "input vector", "engine"};
        for (int k = 0; k < SODNF_NODE_GROUPS; k++) {
            printf("\n#### %s\n\n", titles[k]);
            sodnf_config_markdown(stdout, &g[k], 1);
        }
        return 0;
    }
    int replay = op.replay[0] != 0;
    if (replay && !op.out[0]) {
        fprintf(stderr, "sodnfd: --replay needs --out OUT.lcmlog (the file provider cannot publish)\n");
        return 2;
    }
    if (reopen_log(op.logfile) < 0) {
        fprintf(stderr, "sodnfd: --logfile %s: %s\n", op.logfile, strerror(errno));
        return 2;
    }
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGUSR1};
    int sig_fd = cli_signals_install(sigs, 4);
    if (sig_fd < 0) {
        fprintf(stderr, "sodnfd: signals: %s\n", strerror(errno));
        return 1;
    }
    char url[2 * SODNF_CONFIG_STRING_MAX];
    if (replay)
        snprintf(url, sizeof url, "file://%s?speed=%g", op.replay, op.speed);
    else
        snprintf(url, sizeof url, "%s", op.url);
    lcm_t *lcm = lcm_create(url[0] ? url : NULL);
    if (!lcm) {
        fprintf(stderr, "sodnfd: cannot open LCM %s\n", url[0] ? url : "(default URL)");
        return 1;
    }
    lcm_eventlog_t *out = NULL;
    if (replay && !(out = lcm_eventlog_create(op.out, "w"))) {
        fprintf(stderr, "sodnfd: cannot write %s: %s\n", op.out, strerror(errno));
        lcm_destroy(lcm);
        return 1;
    }
    sodnf_node_t *d = sodnf_node_create(&o, &pp, lcm, out, replay, err, sizeof err);
    if (!d) {
        fprintf(stderr, "sodnfd: %s\n", err);
        lcm_destroy(lcm);
        if (out)
            lcm_eventlog_destroy(out);
        return 2;
    }
    int resumed = 0;
    if (sodnf_node_resume(d, op.fresh, &resumed, err, sizeof err) < 0) {
        fprintf(stderr, "sodnfd: refusing checkpoint %s\nsodnfd: it is left as it is; use --fresh "
                        "to start learning anew (and overwrite it)\n", err);
        sodnf_node_destroy(d);
        lcm_destroy(lcm);
        if (out)
            lcm_eventlog_destroy(out);
        return 2;
    }
    if (resumed)
        fprintf(stderr, "sodnfd: resumed from %s: %" PRId64 " presentations learnt%s\n",
                o.checkpoint, sodnf_pipeline_demo_index(sodnf_node_pipeline(d)),
                replay ? " (skipped again in this replay)" : "");
    fprintf(stderr, "sodnfd: %s %s, n_som %d, n_obs %d, seed %" PRIu64 "\n",
            replay ? "replaying" : "listening on", replay ? op.replay : (url[0] ? url : "LCM default"),
            sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_som,
            sodnf_pipeline_params(sodnf_node_pipeline(d))->eng.n_obs, pp.eng.seed);

    int fd = lcm_get_fileno(lcm), stop = 0;
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnfd replay");
    double t0 = cli_now();
    if (!replay)
        sodnf_node_tick(d, cli_now()); /* the config goes out at once */
    while (!stop) {
        struct pollfd pf[2] = {{fd, POLLIN, 0}, {sig_fd, POLLIN, 0}};
        int r;
        if (replay) {
            /* the file provider always has the next event: just handle it,
             * looking at the signal pipe between events */
            if (lcm_handle(lcm) != 0)
                break;
            r = poll(pf + 1, 1, 0);
            uint64_t fr = sodnf_pipeline_count(sodnf_node_pipeline(d), SODNF_PIPE_FRAMES);
            if ((fr & 1023) == 0)
                cli_progress_update(&prog, (double)fr, 0, "frames");
        } else {
            r = poll(pf, 2, 200);
            if (r < 0 && errno != EINTR) {
                fprintf(stderr, "sodnfd: poll: %s\n", strerror(errno));
                break;
            }
            if (r > 0 && (pf[0].revents & POLLIN))
                lcm_handle(lcm);
            sodnf_node_tick(d, cli_now());
        }
        if (r > 0 && (pf[1].revents & POLLIN)) {
            int got[16];
            int n = cli_signals_read(sig_fd, got, 16);
            for (int i = 0; i < n; i++) {
                if (got[i] == SIGINT || got[i] == SIGTERM)
                    stop = 1;
                else if (got[i] == SIGUSR1)
                    sodnf_node_print_counters(d, stderr);
                else if (got[i] == SIGHUP && reopen_log(op.logfile) < 0)
                    fprintf(stdout, "sodnfd: cannot reopen %s: %s\n", op.logfile, strerror(errno));
            }
        }
    }
    cli_progress_end(&prog);
    sodnf_node_finish(d);
    sodnf_node_print_counters(d, stderr);
    if (replay)
        fprintf(stderr, "sodnfd: replay %s in %.2f s, outputs in %s\n",
                stop ? "stopped" : "done", cli_now() - t0, op.out);
    sodnf_node_destroy(d);
    if (out)
        lcm_eventlog_destroy(out);
    lcm_destroy(lcm);
    return 0;
}
