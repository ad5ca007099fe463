/*
 * The shared command line (tools/cli): precedence preset -> --config ->
 * command line, both spellings of every option, config files that set
 * options as well as parameters, and the same --help / --version /
 * --config in every program.
 */
#include "testutil.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sodnf/pipeline.h"
#include "sodnf/version.h"
#include "toolutil.h"

TMPDIR_FIXTURE

typedef struct {
    sodnf_pipeline_params_t pp;
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    cli_spec_t spec;
    const char *out, *pos[4];
    int npos, fresh, passes;
    double speed;
} prog_t;

static void prog_init(prog_t *p)
{
    memset(p, 0, sizeof *p);
    sodnf_pipeline_params_default(&p->pp);
    sodnf_pipeline_config_groups(&p->pp, p->g);
    p->spec = (cli_spec_t){"test", "usage: test\n", NULL, p->g, SODNF_PIPELINE_GROUPS, &p->pp};
    p->passes = 1;
}

/* A program's loop, as every main writes it. Returns what main would. */
static int parse(prog_t *p, cli_t *c, int argc, char **argv)
{
    int r = cli_begin(c, &p->spec, argc, argv);
    if (r != 0)
        return r;
    while (cli_more(c)) {
        const char *v;
        if (cli_opt(c, "out", &p->out) || cli_flag(c, "fresh", &p->fresh) ||
            cli_opt_int(c, "passes", 1, 100, &p->passes) ||
            cli_opt_double(c, "speed", 0, 10, &p->speed)) {
        } else if (cli_positional(c, &v)) {
            if (p->npos < 4)
                p->pos[p->npos++] = v;
        } else
            cli_param(c);
    }
    return cli_end(c);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void test_spellings(void **state)
{
    (void)state;
    prog_t p;
    prog_init(&p);
    cli_t c;
    char *argv[] = {"test", "--k_bp=0.25", "--tau-u", "3.5", "--out=o.csv", "--fresh", "--passes", "4",
                    "--speed=2.5", "in.log", "--", "--literal", NULL};
    assert_int_equal(parse(&p, &c, 12, argv), 0);
    assert_close(p.pp.eng.k_bp, 0.25, 0);
    assert_close(p.pp.eng.tau_u, 3.5, 0);
    assert_string_equal(p.out, "o.csv");
    assert_int_equal(p.fresh, 1);
    assert_int_equal(p.passes, 4);
    assert_close(p.speed, 2.5, 0);
    assert_int_equal(p.npos, 2);
    assert_string_equal(p.pos[0], "in.log");
    assert_string_equal(p.pos[1], "--literal");
    cli_free(&c);
}

static void test_precedence(void **state)
{
    (void)state;
    char cfg[128];
    snprintf(cfg, sizeof cfg, "%s/a.conf", dir);
    /* the file sets a parameter the preset also sets, and an option */
    write_text(cfg, "# a comment\nk_bp = 0.3\n  out = from-file.csv  \nfresh = 1\nC_som = 11\n");
    prog_t p;
    prog_init(&p);
    cli_t c;
    /* the command line wins over the file, the file over the preset,
     * wherever --preset stands */
    char *argv[] = {"test", "--C_som", "12", "--config", cfg, "--preset", "thesis", NULL};
    assert_int_equal(parse(&p, &c, 7, argv), 0);
    assert_close(p.pp.eng.k_bp, 0.3, 0);
    assert_close(p.pp.eng.C_som, 12, 0);
    assert_string_equal(p.out, "from-file.csv");
    assert_int_equal(p.fresh, 1);
    /* the thesis preset's c_T survives (the file does not set it) */
    sodnf_params_t th;
    sodnf_params_default(&th);
    assert_int_equal(sodnf_params_preset(&th, "thesis"), 0);
    assert_int_equal(p.pp.eng.c_T, th.c_T);
    cli_free(&c);

    /* --fresh=0 on the command line turns the file's switch off */
    prog_init(&p);
    char opt[200];
    snprintf(opt, sizeof opt, "--config=%s", cfg);
    char *argv3[] = {"test", opt, "--fresh=0", NULL};
    assert_int_equal(parse(&p, &c, 3, argv3), 0);
    assert_int_equal(p.fresh, 0);
    cli_free(&c);
}

static void test_errors(void **state)
{
    (void)state;
    char cfg[128];
    snprintf(cfg, sizeof cfg, "%s/bad.conf", dir);
    write_text(cfg, "k_bp = 0.5\nno_such_key = 1\n");
    prog_t p;
    prog_init(&p);
    cli_t c;
    char *a1[] = {"test", "--config", cfg, NULL};
    assert_int_equal(parse(&p, &c, 3, a1), -1);
    assert_int_equal(cli_exit(&c), 2);
    cli_free(&c);
    char *a2[] = {"test", "--bogus", NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 2, a2), -1);
    cli_free(&c);
    char *a3[] = {"test", "--passes", "0", NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 3, a3), -1);
    cli_free(&c);
    char *a4[] = {"test", "--passes", "3x", NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 3, a4), -1);
    cli_free(&c);
    char *a5[] = {"test", "--out", NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 2, a5), -1);
    cli_free(&c);
    char *a6[] = {"test", "--preset", "nonsense", NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 3, a6), -1);
    cli_free(&c);
    /* a directory is no config file */
    char *a7[] = {"test", "--config", dir, NULL};
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 3, a7), -1);
    cli_free(&c);
    /* --preset belongs on the command line */
    write_text(cfg, "preset = thesis\n");
    prog_init(&p);
    assert_int_equal(parse(&p, &c, 3, a1), -1);
    cli_free(&c);
}

static void test_print_config(void **state)
{
    (void)state;
    prog_t p;
    prog_init(&p);
    cli_t c;
    char *argv[] = {"test", "--print-config", "--k_bp", "0.125", NULL};
    fflush(stdout);
    assert_int_equal(parse(&p, &c, 4, argv), 1);
    assert_int_equal(cli_exit(&c), 0);
    cli_free(&c);
}

/* Every program: --help prints and exits 0 doing nothing else (the
 * benchmark does not run), --version names it, --config works, an unknown
 * option is exit 2. */
static void test_every_program(void **state)
{
    (void)state;
    static const char *progs[] = {"sodnfd", "sodnf-log", "sodnf-angles", "sodnf-group",
                                  "sodnf-plot", "sodnf-sim", "sodnf-import", "sodnf-trial",
                                  "sodnf-sweep", "sodnf-bench", "sodnf-demo-engine", "sodnf-mark"};
    char bin[512], cmd[2048], out[160], cfg[160];
    snprintf(out, sizeof out, "%s/out.txt", dir);
    snprintf(cfg, sizeof cfg, "%s/empty.conf", dir);
    write_text(cfg, "# nothing\n");
    for (size_t i = 0; i < sizeof progs / sizeof progs[0]; i++) {
        tool(progs[i], bin, sizeof bin);
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' --help > '%s' 2>&1", bin, out);
        if (run_status(cmd) != 0)
            fail_msg("%s --help did not exit 0", progs[i]);
        char *t = slurp(out);
        assert_non_null(t);
        if (strncmp(t, "usage: ", 7) != 0 || !strstr(t, "--config FILE") || !strstr(t, "--version"))
            fail_msg("%s --help: %.200s", progs[i], t);
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' --version > '%s' 2>&1", bin, out);
        assert_int_equal(run_status(cmd), 0);
        char want[128];
        snprintf(want, sizeof want, "%s (sodnf) %s\n", progs[i], SODNF_VERSION);
        assert_string_equal(slurp(out), want);
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' --no-such-option > '%s' 2>&1 < /dev/null", bin, out);
        if (run_status(cmd) != 2)
            fail_msg("%s --no-such-option did not exit 2", progs[i]);
        t = slurp(out);
        if (!strstr(t, "no-such-option"))
            fail_msg("%s: the error does not name the option: %.200s", progs[i], t);
        /* --config is taken everywhere: an empty file changes nothing */
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' --config '%s' --help > /dev/null 2>&1", bin, cfg);
        assert_int_equal(run_status(cmd), 0);
        /* one rule: a file that cannot be read is a failure (1), not a
         * wrong command line (2) */
        snprintf(cmd, sizeof cmd, "timeout 10 '%s' --config '%s/no/such.conf' > '%s' 2>&1 < /dev/null", bin, dir, out);
        if (run_status(cmd) != 1)
            fail_msg("%s --config MISSING did not exit 1", progs[i]);
        assert_non_null(strstr(slurp(out), "No such file or directory"));
    }
    /* the same for a sweep spec, a criterion map, an input */
    char sw[512], gr[512], lg[512];
    tool("sodnf-sweep", sw, sizeof sw);
    tool("sodnf-group", gr, sizeof gr);
    tool("sodnf-log", lg, sizeof lg);
    snprintf(cmd, sizeof cmd, "'%s' '%s/no/spec.txt' --vectors '%s' --out '%s/sw' > /dev/null 2>&1", sw, dir, cfg, dir);
    assert_int_equal(run_status(cmd), 1);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --criterion 'x=%s/no/map.csv' > /dev/null 2>&1", gr, cfg, dir);
    assert_int_equal(run_status(cmd), 1);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s/no/log' --centroids '%s/c.csv' > /dev/null 2>&1", lg, dir, dir);
    assert_int_equal(run_status(cmd), 1);
}

/* make test's output (tests/run.sh): a failing test's own assertion and
 * line are printed at once, then "tests: N passed, M failed" and where
 * the whole log is; the exit status says it failed. */
static void test_run_sh_output(void **state)
{
    (void)state;
    char good[200], badt[200], logp[200], out[200], cmd[2048];
    snprintf(good, sizeof good, "%s/t_good", dir);
    snprintf(badt, sizeof badt, "%s/t_bad", dir);
    snprintf(logp, sizeof logp, "%s/run.log", dir);
    snprintf(out, sizeof out, "%s/run.out", dir);
    write_text(good, "#!/bin/sh\necho '[==========] 2 test(s) run.'\necho '[  PASSED  ] 2 test(s).'\n");
    write_text(badt, "#!/bin/sh\necho '[ RUN      ] test_x'\necho '[  ERROR   ] --- 0x1 != 0x2'\n"
                     "echo '[   LINE   ] --- tests/test_x.c:42: error: Failure!'\necho '[  FAILED  ] test_x'\n"
                     "echo '[  PASSED  ] 3 test(s).'\necho '[  FAILED  ] 1 test(s), listed below:'\nexit 1\n");
    snprintf(cmd, sizeof cmd, "chmod +x '%s' '%s' && sh tests/run.sh '%s' '%s' '%s' '%s' > '%s' 2>&1", good, badt, dir,
             logp, good, badt, out);
    assert_int_equal(run_status(cmd), 1);
    char *t = slurp(out);
    char want[300];
    snprintf(want, sizeof want, "tests: 5 passed, 1 failed (the whole output: %s)", logp);
    if (!strstr(t, "FAILED: ") || !strstr(t, "    [   LINE   ] --- tests/test_x.c:42: error: Failure!") ||
        !strstr(t, "    [  ERROR   ] --- 0x1 != 0x2") || !strstr(t, want))
        fail_msg("run.sh said '%s'", t);
}

/* A program's own option from a config file, end to end: sodnf-log's
 * --centroids, and a daemon parameter in the daemon's --print-config. */
static void test_config_sets_options(void **state)
{
    (void)state;
    char bin[512], cmd[2048], cfg[160], out[160], csv[160];
    snprintf(cfg, sizeof cfg, "%s/log.conf", dir);
    snprintf(csv, sizeof csv, "%s/c.csv", dir);
    snprintf(out, sizeof out, "%s/pc.txt", dir);
    char text[400], empty[160];
    snprintf(empty, sizeof empty, "%s/empty.lcmlog", dir);
    write_text(empty, ""); /* a log of no events */
    snprintf(text, sizeof text, "centroids = %s\nreplay = %s\n", csv, empty);
    write_text(cfg, text);
    snprintf(cmd, sizeof cmd, "'%s' --config '%s' 2>/dev/null", tool("sodnf-log", bin, sizeof bin), cfg);
    run_status(cmd);
    char *t = slurp(csv);
    assert_non_null(t);
    assert_non_null(strstr(t, "demo_index,utime,label"));
    snprintf(text, sizeof text, "k_bp = 0.375\nstatus_every = 7\n");
    write_text(cfg, text);
    snprintf(cmd, sizeof cmd, "'%s' --config='%s' --print-config > '%s'", tool("sodnfd", bin, sizeof bin),
             cfg, out);
    assert_int_equal(run_status(cmd), 0);
    t = slurp(out);
    assert_non_null(strstr(t, "k_bp = 0.375\n"));
    assert_non_null(strstr(t, "status_every = 7\n"));
}

/* A mistyped option or config key gets the nearest known name (two
 * edits at most); a word far from every name gets none. */
static void test_did_you_mean(void **state)
{
    (void)state;
    char bin[512], cmd[2048], cfg[160], out[160];
    snprintf(cfg, sizeof cfg, "%s/typo.conf", dir);
    snprintf(out, sizeof out, "%s/typo.txt", dir);
    tool("sodnfd", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "'%s' --speeed 2 2> '%s'", bin, out);
    assert_int_equal(run_status(cmd), 2);
    assert_non_null(strstr(slurp(out), "unknown option '--speeed' (did you mean --speed?"));
    snprintf(cmd, sizeof cmd, "'%s' --k_bpp 0.5 2> '%s'", bin, out); /* a config key on the command line */
    assert_int_equal(run_status(cmd), 2);
    assert_non_null(strstr(slurp(out), "did you mean --k_bp?"));
    write_text(cfg, "segment_mod = speed\n");
    snprintf(cmd, sizeof cmd, "'%s' --config '%s' 2> '%s'", bin, cfg, out);
    assert_int_equal(run_status(cmd), 2);
    assert_non_null(strstr(slurp(out), "segment_mod: unknown key (did you mean segment_mode?"));
    snprintf(cmd, sizeof cmd, "'%s' --frobnicate 2> '%s'", bin, out);
    assert_int_equal(run_status(cmd), 2);
    assert_null(strstr(slurp(out), "did you mean"));
    /* ranges are printed as the numbers they are, not as 1.04858e+06 */
    snprintf(cmd, sizeof cmd, "'%s' --max_frames 0 --print-config 2> '%s'", bin, out);
    assert_int_equal(run_status(cmd), 2);
    assert_non_null(strstr(slurp(out), "max_frames: '0' is not an integer in [2, 1048576]"));
    snprintf(cmd, sizeof cmd, "'%s' --centroid x.csv 2> '%s'", tool("sodnf-log", bin, sizeof bin), out);
    assert_int_equal(run_status(cmd), 2);
    assert_non_null(strstr(slurp(out), "did you mean --centroids?"));
}

/* An allocation the tools cannot make ends the program with a message
 * naming it (exit 1), never a NULL the caller forgot: here a count whose
 * size overflows, in a child process. */
static void test_xrealloc_refuses_loudly(void **state)
{
    (void)state;
    int *p = cli_xrealloc("t", NULL, 4, sizeof(int));
    p[3] = 7;
    p = cli_xrealloc("t", p, 8, sizeof(int));
    assert_int_equal(p[3], 7);
    free(p);
    fflush(NULL);
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        dup2(fds[1], 2);
        cli_xrealloc("sodnf-x", NULL, SIZE_MAX / 2, 4);
        _exit(0); /* not reached */
    }
    close(fds[1]);
    char buf[256] = "";
    ssize_t n = read(fds[0], buf, sizeof buf - 1);
    close(fds[0]);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 1);
    assert_true(n > 0);
    assert_non_null(strstr(buf, "sodnf-x: out of memory"));
    assert_non_null(strstr(buf, "nothing written"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_xrealloc_refuses_loudly),
        cmocka_unit_test(test_did_you_mean),
        cmocka_unit_test(test_run_sh_output),
        cmocka_unit_test(test_spellings),       cmocka_unit_test(test_precedence),
        cmocka_unit_test(test_errors),          cmocka_unit_test(test_print_config),
        cmocka_unit_test(test_every_program),   cmocka_unit_test(test_config_sets_options),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
