/* The eval scripts read the programs' CSV tables by column name
 * (tools/eval/csv.sh): the helpers on hand-made tables, and eval-sim
 * run twice, once with a sodnf-group whose CSV columns come in the
 * reverse order, which must not change a number of its table. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "testutil.h"

#include <glob.h>
#include <limits.h>
#include <sys/stat.h>

#include "toolutil.h"

TMPDIR_FIXTURE

#define run run_status

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
}

/* The helpers, sourced from the checkout (the tests run from its top). */
static int helper(const char *snippet, const char *out)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "sh -c '. tools/eval/csv.sh; %s' > %s 2>&1", snippet, out);
    return run(cmd);
}

static void test_pick_append_require(void **state)
{
    (void)state;
    char t[128], u[128], all[128], out[128], cmd[1024];
    snprintf(t, sizeof t, "%s/t.csv", dir);
    snprintf(u, sizeof u, "%s/u.csv", dir);
    snprintf(all, sizeof all, "%s/all.csv", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    /* a centroid table's shape: settings lines before and after the rows */
    write_file(t, "# seed 3\nlabel,centre,valid\nA,10.5,1\nB,20,0\n# after\n");
    write_file(u, "valid,label,centre\n1,C,30\n");
    /* two rows: neither the header nor the settings lines count */
    snprintf(cmd, sizeof cmd, "csv_rows %s", t);
    assert_int_equal(helper(cmd, out), 0);
    assert_string_equal(slurp(out), "2\n");
    snprintf(cmd, sizeof cmd, "csv_pick valid label < %s", t);
    assert_int_equal(helper(cmd, out), 0);
    assert_string_equal(slurp(out), "1,A\n0,B\n");
    /* an unknown name is an error that names it, not an empty column */
    snprintf(cmd, sizeof cmd, "csv_pick label ari_ring < %s", t);
    assert_int_not_equal(helper(cmd, out), 0);
    assert_non_null(strstr(slurp(out), "no column \"ari_ring\" in the header of the input"));
    /* the header once, then rows */
    snprintf(cmd, sizeof cmd, ": > %s; grep -v \"^#\" %s | csv_append %s; grep -v \"^#\" %s | csv_append %s; cat %s", all,
             t, all, t, all, all);
    assert_int_equal(helper(cmd, out), 0);
    assert_string_equal(slurp(out), "label,centre,valid\nA,10.5,1\nB,20,0\nA,10.5,1\nB,20,0\n");
    snprintf(cmd, sizeof cmd, "csv_require %s centre valid; echo kept on", t);
    assert_int_equal(helper(cmd, out), 0);
    assert_string_equal(slurp(out), "kept on\n");
    snprintf(cmd, sizeof cmd, "csv_require %s centre width; echo kept on", t);
    assert_int_equal(helper(cmd, out), 1);
    assert_non_null(strstr(slurp(out), "no column \"width\""));
    assert_null(strstr(slurp(out), "kept on"));
    /* col() in awk: each file its own header, whatever the order */
    snprintf(cmd, sizeof cmd,
             "awk -F, \"$csv_awk\"\"{ s += col(\\\"centre\\\") * col(\\\"valid\\\"); l = l col(\\\"label\\\") } "
             "END { print s, l }\" %s %s",
             t, u);
    assert_int_equal(helper(cmd, out), 0);
    assert_string_equal(slurp(out), "40.5 ABC\n");
    snprintf(cmd, sizeof cmd, "awk -F, \"$csv_awk\"\"{ x = col(\\\"nope\\\") } END { exit csv_bad ? 2 : 0 }\" %s", t);
    assert_int_equal(helper(cmd, out), 2);
    assert_non_null(strstr(slurp(out), "no column \"nope\" in the header of"));
}

/* A failed step stops the script with the program's name, its exit and
 * its last words; a failed program in front of csv_append or csv_pick
 * stops it too, instead of dropping a trial. */
static void test_failed_step_stops_the_script(void **state)
{
    (void)state;
    char err[128], out[128], tab[128], cmd[1024];
    snprintf(err, sizeof err, "%s/step.err", dir);
    snprintf(out, sizeof out, "%s/step.out", dir);
    snprintf(tab, sizeof tab, "%s/scores.csv", dir);
    snprintf(cmd, sizeof cmd,
             "sh -c 'set -e; . tools/eval/csv.sh; . tools/eval/chain.sh; step %s sh -c \"echo made; echo "
             "oops >&2; exit 3\"; echo after' > %s 2>&1",
             err, out);
    assert_int_equal(run(cmd), 3);
    char *s = slurp(out);
    assert_non_null(strstr(s, "made"));
    assert_non_null(strstr(s, "sh failed (exit 3)"));
    assert_non_null(strstr(s, "    oops"));
    assert_null(strstr(s, "after"));
    /* a good step passes its output on and says nothing */
    snprintf(cmd, sizeof cmd, "sh -c 'set -e; . tools/eval/chain.sh; step %s echo fine; echo after' > %s 2>&1", err,
             out);
    assert_int_equal(run(cmd), 0);
    assert_string_equal(slurp(out), "fine\nafter\n");
    snprintf(cmd, sizeof cmd,
             "sh -c 'set -e; . tools/eval/csv.sh; . tools/eval/chain.sh; : > %s; step %s false | csv_append %s; "
             "echo after' > %s 2>&1",
             tab, err, tab, out);
    assert_int_not_equal(run(cmd), 0);
    s = slurp(out);
    assert_non_null(strstr(s, "false failed"));
    assert_non_null(strstr(s, "no table to append"));
    assert_null(strstr(s, "after"));
    snprintf(cmd, sizeof cmd, "sh -c 'set -e; . tools/eval/csv.sh; x=$(false | csv_pick a); echo after' > %s 2>&1",
             out);
    assert_int_not_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "csv_pick: no table in the input"));
    snprintf(cmd, sizeof cmd,
             "sh -c 'set -e; . tools/eval/csv.sh; x=$(true | awk -F, \"$csv_awk\"\"END { if (csv_done()) exit 2 "
             "}\"); echo after' > %s 2>&1",
             out);
    assert_int_not_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "no table in the input"));
}

/* each_trial: every set, seeds 1..trials in order; a trial that fails
 * stops the protocol there (the later trials never run); the closing
 * line counts the trials and names the folder. */
static void test_each_trial_runs_every_seed_and_stops_on_failure(void **state)
{
    (void)state;
    char out[128], err[128], cmd[1024];
    snprintf(out, sizeof out, "%s/trials.out", dir);
    snprintf(err, sizeof err, "%s/trials.err", dir);
    snprintf(cmd, sizeof cmd,
             "sh -c 'set -e; . tools/eval/chain.sh; trials=2; d=here; t() { echo \"$1 $2\"; }; each_trial \"a b\" t; "
             "echo after' > %s 2> %s",
             out, err);
    assert_int_equal(run(cmd), 0);
    assert_string_equal(slurp(out), "a 1\na 2\nb 1\nb 2\nafter\n");
    assert_non_null(strstr(slurp(err), ": 4 trials in "));
    assert_non_null(strstr(slurp(err), "their files in here"));
    snprintf(cmd, sizeof cmd,
             "sh -c 'set -e; . tools/eval/chain.sh; trials=3; d=x; t() { echo \"$2\"; [ \"$2\" != 2 ]; }; each_trial - t; "
             "echo after' > %s 2> %s",
             out, err);
    assert_int_not_equal(run(cmd), 0);
    assert_string_equal(slurp(out), "1\n2\n");
}

/* A build directory whose programs are the real ones, but sodnf-group's
 * CSV comes with its columns reversed. */
static void make_build(const char *build, int reverse)
{
    char bin[PATH_MAX], real[PATH_MAX], from[PATH_MAX + 64], to[PATH_MAX + 64], path[PATH_MAX + 64];
    const char *progs[] = {"sodnf-sim", "sodnfd", "sodnf-log", "sodnf-angles", "sodnf-group"};
    tool("", bin, sizeof bin);
    assert_non_null(realpath(bin, real));
    snprintf(path, sizeof path, "%s/bin", build);
    assert_int_equal(mkdir(build, 0755), 0);
    assert_int_equal(mkdir(path, 0755), 0);
    for (size_t i = 0; i < sizeof progs / sizeof *progs; i++) {
        snprintf(from, sizeof from, "%s/%s", real, progs[i]);
        snprintf(to, sizeof to, "%s/bin/%s%s", build, progs[i], reverse && i == 4 ? ".real" : "");
        assert_int_equal(symlink(from, to), 0);
    }
    if (!reverse)
        return;
    snprintf(path, sizeof path, "%s/bin/sodnf-group", build);
    char text[PATH_MAX * 2 + 512];
    snprintf(text, sizeof text,
             "#!/bin/sh\n"
             "# the real sodnf-group, its CSV columns in the reverse order\n"
             "\"%s/bin/sodnf-group.real\" \"$@\" | awk -F, -v OFS=, "
             "'{ for (i = 1; i < NF + 1 - i; i++) { x = $i; $i = $(NF + 1 - i); $(NF + 1 - i) = x } print }'\n",
             build);
    write_file(path, text);
    assert_int_equal(chmod(path, 0755), 0);
}

static void test_eval_sim_reads_by_name(void **state)
{
    (void)state;
    char plain[128], rev[128], a[160], b[160], cmd[1024];
    snprintf(plain, sizeof plain, "%s/plain", dir);
    snprintf(rev, sizeof rev, "%s/reversed", dir);
    make_build(plain, 0);
    make_build(rev, 1);
    snprintf(a, sizeof a, "%s/plain.md", dir);
    snprintf(b, sizeof b, "%s/reversed.md", dir);
    /* the tables only: the driver's closing line on stderr names the folder */
    snprintf(cmd, sizeof cmd, "TRIALS=1 COUNT=4 sh tools/eval/eval-sim.sh %s > %s 2> %s.err", plain, a, a);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s.err", a);
    assert_non_null(strstr(slurp(cmd), "eval-sim.sh: 1 trials in "));
    snprintf(cmd, sizeof cmd, "TRIALS=1 COUNT=4 sh tools/eval/eval-sim.sh %s > %s 2> %s.err", rev, b, b);
    assert_int_equal(run(cmd), 0);
    char *pa = strdup(slurp(a));
    assert_non_null(pa);
    assert_non_null(strstr(pa, "| scenario | "));
    assert_non_null(strstr(pa, "| position | "));
    assert_string_equal(pa, slurp(b));
    free(pa);
    /* and the wrapper did reverse the columns the script read */
    char head[160];
    snprintf(head, sizeof head, "%s/eval-sim/scores.csv", rev);
    assert_non_null(strstr(slurp(head), "purity_okmeans,nmi_okmeans,ari_okmeans"));
}

/* Every script that asks a program for CSV hands it to a reader by name:
 * the command after the pipe is csv_append, csv_pick or awk with
 * $csv_awk, never tail, cut or a bare awk. */
static void test_scripts_pipe_csv_to_a_named_reader(void **state)
{
    (void)state;
    glob_t g;
    assert_int_equal(glob("tools/eval/*.sh", 0, NULL, &g), 0);
    assert_int_equal(glob("tools/scripts/*.sh", GLOB_APPEND, NULL, &g), 0);
    int seen = 0;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        FILE *f = fopen(g.gl_pathv[i], "r");
        assert_non_null(f);
        static char text[1 << 16];
        size_t n = fread(text, 1, sizeof text - 1, f);
        fclose(f);
        assert_true(n < sizeof text - 1);
        text[n] = 0;
        for (const char *p = strstr(text, "--format csv"); p; p = strstr(p + 1, "--format csv")) {
            const char *bar = strchr(p, '|'), *eol = strchr(p, '\n');
            /* the option runs on over continued lines up to its pipe */
            while (eol && bar && eol < bar && eol[-1] == '\\')
                eol = strchr(eol + 1, '\n');
            if (!bar || (eol && eol < bar && eol[-1] != '|'))
                continue; /* to a file: that file is read elsewhere */
            const char *end = strchr(bar + 1, '\n');
            if (end && end == bar + 1)
                end = strchr(end + 1, '\n'); /* the reader on the next line */
            char reader[512];
            size_t len = end ? (size_t)(end - bar) : strlen(bar);
            snprintf(reader, sizeof reader, "%.*s", (int)(len < sizeof reader ? len : sizeof reader - 1), bar);
            if (!strstr(reader, "csv_append") && !strstr(reader, "csv_pick") && !strstr(reader, "\"$csv_awk\""))
                fail_msg("%s: a program's CSV read by position: %s", g.gl_pathv[i], reader);
            seen++;
        }
    }
    globfree(&g);
    /* eval-real, -sim, -novelty, -places, -capacity, -inputs, -seg, -openended */
    assert_true(seen >= 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pick_append_require),
        cmocka_unit_test(test_failed_step_stops_the_script),
        cmocka_unit_test(test_each_trial_runs_every_seed_and_stops_on_failure),
        cmocka_unit_test(test_eval_sim_reads_by_name),
        cmocka_unit_test(test_scripts_pipe_csv_to_a_named_reader),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
