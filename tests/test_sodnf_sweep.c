/* sodnf-sweep: specs, resuming, -j1 = -j2, job lists for a cluster. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "testutil.h"

#include <sys/wait.h>

#include "fk.h"
#include "toolutil.h"

static char dir[64], sweep[256], trial[256], vec[160];

#define run run_status

static int setup(void **state)
{
    (void)state;
    tmpdir(dir, sizeof dir);
    char rel[256], abs_[4096];
    /* absolute: some tests run it from their own directory */
    if (!realpath(tool("sodnf-sweep", rel, sizeof rel), abs_) || strlen(abs_) >= sizeof sweep)
        return -1;
    memcpy(sweep, abs_, strlen(abs_) + 1);
    if (!realpath(tool("sodnf-trial", rel, sizeof rel), abs_) || strlen(abs_) >= sizeof trial)
        return -1;
    memcpy(trial, abs_, strlen(abs_) + 1);
    char logp[160], cmd[1024];
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    snprintf(vec, sizeof vec, "%s/v.svec", dir);
    write_class_log(logp, 3, 6, 9, 0.3);
    snprintf(cmd, sizeof cmd, "%s --make %s -o %s 2>/dev/null", trial, logp, vec);
    return run(cmd) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

static void spec(const char *name, const char *text)
{
    char p[200];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    fputs(text, f);
    fclose(f);
}

static void expect_refused(const char *text, const char *needle)
{
    char cmd[1024];
    spec("bad.txt", text);
    snprintf(cmd, sizeof cmd, "%s %s/bad.txt --vectors %s --out %s/bad 2>&1 | grep -q '%s'", sweep, dir, vec, dir, needle);
    if (run(cmd) != 0)
        fail_msg("spec '%s' was not refused with '%s'", text, needle);
    snprintf(cmd, sizeof cmd, "%s %s/bad.txt --vectors %s --out %s/bad 2>/dev/null", sweep, dir, vec, dir);
    assert_int_equal(run(cmd), 2);
}

static void test_bad_specs(void **state)
{
    (void)state;
    expect_refused("k_bpp = 0.5 0.7\n", "k_bpp: not a parameter");
    expect_refused("k_bp = 0.5 -1\n", "k_bp:");
    expect_refused("k_bp =\n", "k_bp: no value");
    expect_refused("k_bp 0.5\n", "expected .key = value");
    expect_refused("mode = random\nk_bp = 0.5\n", "mode:");
    expect_refused("trials = 0\nk_bp = 0.5\n", "trials:");
    expect_refused("trials = 5\n", "no parameter to sweep");
    expect_refused("k_bp = 0.5 0.7\nk_bp = 0.3\n", "bad.txt:2: k_bp already given on line 1");
    expect_refused("trials = 2\ntrials = 3\nk_bp = 0.5\n", "trials already given on line 1");
    expect_refused("k_bp = 0.5\ncriterion = label\ncriterion = label\n", "criterion label given twice");
    /* the vectors were made with one arm layout and resampling: a list of
     * them is refused (one value says which the file holds) */
    expect_refused("side = right both\nk_bp = 0.5\n", "side: the vectors are made with it");
    expect_refused("k_bp = 0.5\nM = 25 50\n", "M: the vectors are made with it");
    expect_refused("path_share = 0 0.75\n", "path_share: the vectors are made with it");
}

/* A sweep that scores nothing fails (exit 1) and writes no scores: a
 * criterion map that cannot be read, a score_from past the data. */
static void test_no_results_fail(void **state)
{
    (void)state;
    static const char *specs[] = {"k_bp = 0.5 0.7\ntrials = 1\ncriterion = x=/no/such/map.csv\n",
                                  "k_bp = 0.5 0.7\ntrials = 1\nscore_from = 100000\n"};
    for (int i = 0; i < 2; i++) {
        char cmd[1024];
        spec("none.txt", specs[i]);
        snprintf(cmd, sizeof cmd, "rm -rf %s/none; %s %s/none.txt --vectors %s --out %s/none > %s/none.out 2>&1", dir,
                 sweep, dir, vec, dir, dir);
        assert_int_equal(run(cmd), 1);
        snprintf(cmd, sizeof cmd, "grep -q 'no scores or ranking written' %s/none.out && test ! -e %s/none/scores.csv",
                 dir, dir);
        assert_int_equal(run(cmd), 0);
    }
}

static int count_jobs(const char *out)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "test $(ls %s/jobs/*.csv | wc -l) -eq 6", out);
    return run(cmd) == 0;
}

static void test_resume_and_parallel(void **state)
{
    (void)state;
    char cmd[8192];
    spec("s.txt", "# a small grid\nk_bp = 0.5 0.7 0.9\ntrials = 2\npasses = 2\ncriterion = label\n");
    /* -j1 and -j2 give identical results */
    snprintf(cmd, sizeof cmd, "%s %s/s.txt --vectors %s --out %s/a -j 1 > /dev/null 2>&1 && "
                              "%s %s/s.txt --vectors %s --out %s/b -j 2 > /dev/null 2>&1 && "
                              "cmp -s %s/a/scores.csv %s/b/scores.csv && cmp -s %s/a/ranking.txt %s/b/ranking.txt",
             sweep, dir, vec, dir, sweep, dir, vec, dir, dir, dir, dir, dir);
    assert_int_equal(run(cmd), 0);
    char a[128];
    snprintf(a, sizeof a, "%s/a", dir);
    assert_true(count_jobs(a));
    /* a sweep killed mid-way: one trial lost, one left half-written */
    snprintf(cmd, sizeof cmd, "rm %s/a/jobs/c1_t0.csv && echo garbage > %s/a/jobs/c2_t1.csv.tmp && mv %s/a/jobs/c2_t1.csv /tmp/x_$$ && "
                              "%s %s/s.txt --vectors %s --out %s/a -j 2 2>&1 >/dev/null | grep -q 'ran 2, 4 already done, 0 failed' && "
                              "cmp -s %s/a/scores.csv %s/b/scores.csv",
             dir, dir, dir, sweep, dir, vec, dir, dir, dir);
    assert_int_equal(run(cmd), 0);
    /* rankings name the parameters */
    snprintf(cmd, sizeof cmd, "grep -q 'k_bp=0.9' %s/a/ranking.txt && grep -q 'ranking by label' %s/a/ranking.txt", dir, dir);
    assert_int_equal(run(cmd), 0);
    /* the sort is said, and is by that readout's mean: the ring arcs by
     * default; every readout with its sd over the trials */
    snprintf(cmd, sizeof cmd,
             "grep -q 'sorted by the mean ARI of the ring cut into k arcs (rank_by = ring' %s/a/ranking.txt && "
             "awk '$1 ~ /^[0-9]+$/ && $3 == \"+-\" && $6 == \"+-\" { if (n++ && $2 > last) bad = 1; last = $2 } "
             "END { exit !(n == 3 && !bad) }' %s/a/ranking.txt",
             dir, dir);
    assert_int_equal(run(cmd), 0);
    /* rank_by = places: the same results, sorted by the places' mean */
    spec("s2.txt", "k_bp = 0.5 0.7 0.9\ntrials = 2\npasses = 2\ncriterion = label\nrank_by = places\n");
    snprintf(cmd, sizeof cmd,
             "%s %s/s2.txt --vectors %s --out %s/a --merge > /dev/null 2>&1 && "
             "grep -q '(rank_by = places' %s/a/ranking.txt && "
             "awk '$1 ~ /^[0-9]+$/ && $3 == \"+-\" { if (n++ && $5 > last) bad = 1; last = $5 } "
             "END { exit !(n == 3 && !bad) }' %s/a/ranking.txt",
             sweep, dir, vec, dir, dir, dir);
    assert_int_equal(run(cmd), 0);
    spec("s3.txt", "k_bp = 0.5\nrank_by = best\n");
    snprintf(cmd, sizeof cmd, "%s %s/s3.txt --vectors %s --out %s/c 2>&1 | grep -q \"rank_by: 'best' is not ring\"",
             sweep, dir, vec, dir);
    assert_int_equal(run(cmd), 0);
}

/* A sweep killed with SIGKILL part-way (its running trial too) resumes
 * without redoing what finished, and ends as a clean run does. */
static void test_resume_after_kill(void **state)
{
    (void)state;
    char cmd[8192], out[160], clean[160];
    spec("k.txt", "k_bp = 0.5 0.6 0.7 0.8\ntrials = 3\npasses = 4\ncriterion = label\n");
    snprintf(out, sizeof out, "%s/killed", dir);
    snprintf(clean, sizeof clean, "%s/clean", dir);
    snprintf(cmd, sizeof cmd, "%s %s/k.txt --vectors %s --out %s -j 1 > /dev/null 2>&1", sweep, dir, vec, clean);
    assert_int_equal(run(cmd), 0);
    /* in its own process group, so the kill takes the running trial too */
    snprintf(cmd, sizeof cmd,
             "setsid %s %s/k.txt --vectors %s --out %s -j 1 > /dev/null 2>&1 & P=$!; "
             "for i in $(seq 1 %d); do n=$(ls %s/jobs/*.csv 2>/dev/null | wc -l); [ $n -ge 3 ] && break; sleep 0.02; done; "
             "kill -9 -$P; wait $P 2>/dev/null; n=$(ls %s/jobs/*.csv | wc -l); test $n -ge 1 -a $n -lt 12",
             sweep, dir, vec, out, (int)(200 * test_slow()), out, out);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s %s/k.txt --vectors %s --out %s -j 2 2>&1 >/dev/null | grep -q 'already done, 0 failed' && "
                              "cmp -s %s/scores.csv %s/scores.csv",
             sweep, dir, vec, out, out, clean);
    assert_int_equal(run(cmd), 0);
}

static void test_emit(void **state)
{
    (void)state;
    char cmd[8192];
    spec("e.txt", "mode = each\nk_bp = 0.5 0.7\ntau_a = 3600 1800 900\ntrials = 3\n");
    /* each: 1 + 1 + 2 combinations x 3 trials = 12 jobs */
    snprintf(cmd, sizeof cmd, "%s %s/e.txt --vectors %s --out %s/e --emit parallel > /dev/null && "
                              "test $(wc -l < %s/e/jobs.txt) -eq 12 && "
                              "%s %s/e.txt --vectors %s --out %s/e --emit slurm > /dev/null && grep -q 'array=1-12' %s/e/sweep.slurm && "
                              "sh -c \"$(sed -n 5p %s/e/jobs.txt)\" && test $(ls %s/e/jobs/*.csv | wc -l) -eq 1 && "
                              "%s %s/e.txt --vectors %s --out %s/e --emit parallel > /dev/null && test $(wc -l < %s/e/jobs.txt) -eq 11",
             sweep, dir, vec, dir, dir, sweep, dir, vec, dir, dir, dir, dir, sweep, dir, vec, dir, dir);
    assert_int_equal(run(cmd), 0);
}

/* s quoted for the test's own shell commands */
static const char *q(const char *s, char *buf)
{
    char *o = buf;
    *o++ = '\'';
    for (; *s; s++)
        if (*s == '\'') {
            memcpy(o, "'\\''", 4);
            o += 4;
        } else
            *o++ = *s;
    *o++ = '\'';
    *o = 0;
    return buf;
}

/* No shell on data: paths with spaces, quotes, ';', '$' and commas work,
 * run nothing, and survive the emitted job lines; a hostile spec value is
 * refused; an unwritable --emit directory is an error, not a crash. */
static void test_hostile_names(void **state)
{
    (void)state;
    char weird[512], cmd[4096], marker[300], vecw[600];
    snprintf(marker, sizeof marker, "%s/PWNED", dir);
    /* every character a shell would act on */
    snprintf(weird, sizeof weird, "%s/out dir 'q\" ;touch PWNED; $HOME,x", dir);
    snprintf(vecw, sizeof vecw, "%s/vec ;touch PWNED $x,y.svec", dir);
    char qa[1200], qb[1200], qc[1200];
    snprintf(cmd, sizeof cmd, "cp '%s' %s", vec, q(vecw, qa));
    assert_int_equal(run(cmd), 0);
    spec("w.txt", "trials = 2\npasses = 1\nk_bp = 0.5 0.7\n");
    /* run it from dir so that a stray 'touch PWNED' would land there */
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' w.txt --vectors %s --out %s -j 2 > /dev/null 2>&1", dir,
             sweep, q(vecw, qa), q(weird, qb));
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(marker, F_OK), -1);
    char sc[700];
    snprintf(sc, sizeof sc, "%s/scores.csv", weird);
    char *t = slurp(sc);
    assert_non_null(t);
    /* 2 combinations x 2 trials, each with real scores */
    int rows = 0;
    for (char *q = t; (q = strchr(q, '\n')); q++)
        rows++;
    assert_int_equal(rows, 1 + 4);
    assert_non_null(strstr(t, "k_bp=0.7"));
    /* the emitted lines, run by a shell as GNU parallel would, do the same */
    char out2[600];
    snprintf(out2, sizeof out2, "%s/emit $a;b 'c", dir);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' w.txt --vectors %s --out %s --emit parallel > /dev/null 2>&1",
             dir, sweep, q(vecw, qa), q(out2, qb));
    assert_int_equal(run(cmd), 0);
    char jl[700];
    snprintf(jl, sizeof jl, "%s/jobs.txt", out2);
    snprintf(cmd, sizeof cmd, "cd '%s' && while IFS= read -r line; do sh -c \"$line\" 2>/dev/null || exit 1; done < %s",
             dir, q(jl, qc));
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(marker, F_OK), -1);
    char job[700];
    snprintf(job, sizeof job, "%s/jobs/c1_t1.csv", out2);
    assert_int_equal(access(job, F_OK), 0);
    /* a spec value that is a shell command is refused as a value */
    spec("evil.txt", "k_bp = 0.5 x';touch${IFS}PWNED;'\n");
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' evil.txt --vectors '%s' --out evil > /dev/null 2>&1", dir, sweep, vec);
    assert_int_equal(run(cmd), 2);
    assert_int_equal(access(marker, F_OK), -1);
    /* --emit where nothing can be written */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/ro/jobs' && chmod 555 '%s/ro' && '%s' '%s/w.txt' --vectors '%s' --out '%s/ro' "
                              "--emit slurm > /dev/null 2>&1",
             dir, dir, sweep, dir, vec, dir);
    int st = run(cmd);
    snprintf(cmd, sizeof cmd, "chmod 755 '%s/ro'", dir);
    run(cmd);
    /* root writes anyway; anyone else gets a clean error (exit 1), never a crash */
    assert_true(st == 0 || st == 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_specs),
        cmocka_unit_test(test_no_results_fail),
        cmocka_unit_test(test_resume_and_parallel),
        cmocka_unit_test(test_resume_after_kill),
        cmocka_unit_test(test_emit),
        cmocka_unit_test(test_hostile_names),
    };
    return cmocka_run_group_tests_name("sodnf-sweep", tests, setup, teardown);
}
