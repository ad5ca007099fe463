/*
 * The fourth hardening pass (docs/reliability.md), class by class,
 * against the real binaries: honest option parsing, no leftovers, exits
 * that admit loss, outputs that never replace an input however it is
 * named, emitted job lists that stay one job a line.
 */
#include "testutil.h"

#include <dirent.h>
#include <sys/stat.h>

#include "sodnf/lcm/msg.h"
#include "sodnf_centroid_t.h"
#include "sodnf_prediction_t.h"
#include "toolutil.h"

TMPDIR_FIXTURE

#define run run_status

static char bin[512];

static const char *prog(const char *name)
{
    return tool(name, bin, sizeof bin);
}

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* The number of entries of a directory whose names start with pre. */
static int count_named(const char *d, const char *pre)
{
    DIR *dp = opendir(d);
    assert_non_null(dp);
    int n = 0;
    for (struct dirent *e; (e = readdir(dp));)
        n += strncmp(e->d_name, pre, strlen(pre)) == 0;
    closedir(dp);
    return n;
}

/* Class 13: a start with no label, a range that runs backwards, an empty
 * item: usage errors (exit 2), not a silent default or a failure (1). */
static void test_option_parsing_honest(void **state)
{
    (void)state;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' start 2>/dev/null", prog("sodnf-mark"));
    assert_int_equal(run(cmd), 2);
    static const char *bad[] = {"3-1", "1,,2", "1,", "-1", "2-x", "1-"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd, "'%s' msr tests/fixtures/msr --actions '%s' --out %s/x.lcmlog 2>/dev/null",
                 prog("sodnf-import"), bad[i], dir);
        if (run(cmd) != 2)
            fail_msg("--actions %s: not a usage error", bad[i]);
        snprintf(cmd, sizeof cmd, "'%s' msr tests/fixtures/msr --subjects '%s' --out %s/x.lcmlog 2>/dev/null",
                 prog("sodnf-import"), bad[i], dir);
        if (run(cmd) != 2)
            fail_msg("--subjects %s: not a usage error", bad[i]);
    }
    /* a name where only numbers select (MSR): the options, exit 2 */
    snprintf(cmd, sizeof cmd, "'%s' msr tests/fixtures/msr --actions wave --out %s/x.lcmlog 2>/dev/null",
             prog("sodnf-import"), dir);
    assert_int_equal(run(cmd), 2);
    /* and a good range still selects */
    snprintf(cmd, sizeof cmd, "'%s' msr tests/fixtures/msr --actions 1-20 --out %s/x.lcmlog 2>/dev/null",
             prog("sodnf-import"), dir);
    assert_int_equal(run(cmd), 0);
}

/* Class 14: a program whose input cannot be opened after its outputs
 * were begun leaves no temporary table behind. */
static void test_no_leftovers(void **state)
{
    (void)state;
    char cmd[2048], out[128];
    snprintf(out, sizeof out, "%s/left", dir);
    mkdir(out, 0755);
    snprintf(cmd, sizeof cmd, "'%s' --replay %s/none.lcmlog --centroids %s/c.csv --angles %s/a.csv 2>/dev/null",
             prog("sodnf-log"), dir, out, out);
    assert_int_equal(run(cmd), 1);
    assert_int_equal(count_named(out, ".tmp."), 0);
    assert_int_equal(count_named(out, "c.csv"), 0);
}

static void log_centroid_of(lcm_eventlog_t *log, int64_t index, int64_t learner)
{
    static unsigned char buf[4096];
    sodnf_centroid_t c = {1000 + index, index, (char *)"a", 64, 1, 10.0, 10.0, 5, 1, 3.0, -1, 0.5, NAN, NAN, 1, learner};
    int n = sodnf_centroid_t_encode(buf, 0, sizeof buf, &c);
    assert_true(n > 0);
    assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_CENTROID, 1000 + index, buf, n), 0);
}

static void log_centroid(lcm_eventlog_t *log, int64_t index) { log_centroid_of(log, index, 0); }

/* Class 6: centroids that never arrived are a known loss: exit 1, the
 * table kept with what came and saying so; none missing: exit 0. */
static void test_known_loss_exits_nonzero(void **state)
{
    (void)state;
    char lp[128], csv[128], cmd[2048];
    snprintf(lp, sizeof lp, "%s/gap.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/gap.csv", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(lp, "w");
    assert_non_null(log);
    int64_t idx[] = {0, 1, 2, 6, 7};
    for (int i = 0; i < 5; i++)
        log_centroid(log, idx[i]);
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "'%s' --replay %s --centroids %s 2> %s.err", prog("sodnf-log"), lp, csv, csv);
    assert_int_equal(run(cmd), 1);
    char ep[160];
    snprintf(ep, sizeof ep, "%s.err", csv);
    assert_non_null(strstr(slurp(ep), "3 centroids never arrived"));
    const char *t = slurp(csv);
    assert_non_null(t);
    assert_non_null(strstr(t, "\n7,"));
    /* the same without the gap */
    log = lcm_eventlog_create(lp, "w");
    for (int i = 0; i < 5; i++)
        log_centroid(log, i);
    lcm_eventlog_destroy(log);
    assert_int_equal(run(cmd), 0);
    /* a second daemon on the group whose indices run ahead of the first's
     * (it resumed a larger checkpoint): told apart by its learner id,
     * never a row; the first's rows all there, exit 1 (a loss admitted) */
    log = lcm_eventlog_create(lp, "w");
    for (int i = 0; i < 5; i++) {
        log_centroid_of(log, i, 11);
        log_centroid_of(log, 100 + i, 22);
    }
    lcm_eventlog_destroy(log);
    assert_int_equal(run(cmd), 1);
    assert_non_null(strstr(slurp(ep), "5 centroids of another run left out"));
    t = slurp(csv);
    for (int i = 0; i < 5; i++) {
        char row[16];
        snprintf(row, sizeof row, "\n%d,", i);
        assert_non_null(strstr(t, row));
    }
    assert_null(strstr(t, "\n100,"));
}

/* Class 5: an output named as any input (an option's map, --seen,
 * --names) is refused before anything is read or written, and the input
 * is left byte for byte. */
static void test_outputs_never_replace_inputs(void **state)
{
    (void)state;
    char trial[128], seen[128], names[128], cmd[4096];
    snprintf(trial, sizeof trial, "%s/t.csv", dir);
    snprintf(seen, sizeof seen, "%s/seen.csv", dir);
    snprintf(names, sizeof names, "%s/names.csv", dir);
    FILE *f = fopen(trial, "w");
    assert_non_null(f);
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    for (int t = 0; t < 40; t++)
        fprintf(f, "%d,%d,%s,1,%.1f,%.1f,20,1.5,256\n", t, 1000 * t, t % 2 ? "a" : "b", t % 2 ? 40.0 : 180.0,
                t % 2 ? 40.0 : 180.0);
    assert_int_equal(fclose(f), 0);
    put(seen, "a,1\n");
    put(names, "a,reach\nb,wave\n");
    static const char *as[] = {"--seen", "--names", "--only", "--ceiling"};
    for (int i = 0; i < 4; i++) {
        const char *in = i == 1 ? names : seen;
        snprintf(cmd, sizeof cmd, "'%s' %s %s %s --assign %s > /dev/null 2>&1", prog("sodnf-group"), trial, as[i], in,
                 in);
        if (run(cmd) != 2)
            fail_msg("sodnf-group %s X --assign X: not refused", as[i]);
    }
    /* through another spelling too */
    snprintf(cmd, sizeof cmd, "'%s' %s --seen %s --assign %s/./seen.csv > /dev/null 2>&1", prog("sodnf-group"), trial,
             seen, dir);
    assert_int_equal(run(cmd), 2);
    assert_string_equal(slurp(seen), "a,1\n");
    assert_string_equal(slurp(names), "a,reach\nb,wave\n");
    snprintf(cmd, sizeof cmd, "'%s' centroids %s --names %s -o %s > /dev/null 2>&1", prog("sodnf-plot"), trial, names,
             names);
    assert_int_equal(run(cmd), 2);
    assert_string_equal(slurp(names), "a,reach\nb,wave\n");
    /* a --config file is an input too, for every program */
    char cfg[128], want[256];
    snprintf(cfg, sizeof cfg, "%s/sim.conf", dir);
    snprintf(want, sizeof want, "count = 1\nout = %s\n", cfg);
    put(cfg, want);
    snprintf(cmd, sizeof cmd, "'%s' --config %s > /dev/null 2>&1", prog("sodnf-sim"), cfg);
    assert_int_equal(run(cmd), 2);
    assert_string_equal(slurp(cfg), want);
    /* and what a config file names is used safely after its text is read
     * (an --out from a config file was used after it was freed) */
    snprintf(want, sizeof want, "count = 1\nout = %s/from_conf.lcmlog\n", dir);
    put(cfg, want);
    snprintf(cmd, sizeof cmd, "'%s' --config %s > /dev/null 2>&1 && test -s %s/from_conf.lcmlog", prog("sodnf-sim"), cfg,
             dir);
    assert_int_equal(run(cmd), 0);
    /* a sweep's outputs in DIR are none of its inputs: the spec named
     * DIR/jobs.txt is not replaced by the job list */
    char sd[128], spec[160], vec[160];
    snprintf(sd, sizeof sd, "%s/sw", dir);
    mkdir(sd, 0755);
    snprintf(spec, sizeof spec, "%s/jobs.txt", sd);
    snprintf(vec, sizeof vec, "%s/v.svec", sd);
    put(spec, "mode = each\nk_bp = 0.5 0.7\ntrials = 1\n");
    put(vec, "x\n");
    snprintf(cmd, sizeof cmd, "'%s' %s --vectors %s --out %s --emit parallel > /dev/null 2>&1", prog("sodnf-sweep"), spec,
             vec, sd);
    assert_int_equal(run(cmd), 2);
    assert_string_equal(slurp(spec), "mode = each\nk_bp = 0.5 0.7\ntrials = 1\n");
}

/* Class 8: a path with a newline cannot split an emitted job into two
 * lines: refused (exit 2), no job list written. */
static void test_emitted_jobs_one_line(void **state)
{
    (void)state;
    char sp[128], vec[128], cmd[4096];
    snprintf(sp, sizeof sp, "%s/s.txt", dir);
    snprintf(vec, sizeof vec, "%s/v.svec", dir);
    put(sp, "mode = each\nk_bp = 0.5 0.7\ntrials = 1\n");
    put(vec, "not read before the paths are checked\n");
    snprintf(cmd, sizeof cmd, "'%s' %s --vectors %s --out \"%s/a$(printf '\\nb')\" --emit parallel > /dev/null 2>&1",
             prog("sodnf-sweep"), sp, vec, dir);
    assert_int_equal(run(cmd), 2);
    assert_int_equal(count_named(dir, "a\nb"), 0);
}

/* Class 12: a value outside its meaning is refused where it enters: a
 * MediaPipe visibility of 2 (a probability), a centroid marked valid
 * with no centre on the ring (counted, never a row). */
static void test_values_in_their_range(void **state)
{
    (void)state;
    char cmd[4096], js[128], lp[128], csv[128];
    snprintf(js, sizeof js, "%s/vis.json", dir);
    snprintf(cmd, sizeof cmd, "sed '0,/\"visibility\": 0.9963/s//\"visibility\": 2/' "
                              "tests/fixtures/mediapipe/vtest_walk.json > %s", js);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' mediapipe %s --out %s/vis.lcmlog 2> %s/vis.err", prog("sodnf-import"), js, dir,
             dir);
    assert_int_not_equal(run(cmd), 0);
    char ep[160];
    snprintf(ep, sizeof ep, "%s/vis.err", dir);
    assert_non_null(strstr(slurp(ep), "visibility 2 is not in [0, 1]"));
    /* the unchanged file is read */
    snprintf(cmd, sizeof cmd, "'%s' mediapipe tests/fixtures/mediapipe/vtest_walk.json --out %s/vis.lcmlog 2>/dev/null",
             prog("sodnf-import"), dir);
    assert_int_equal(run(cmd), 0);

    snprintf(lp, sizeof lp, "%s/nan.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/nan.csv", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(lp, "w");
    assert_non_null(log);
    static unsigned char buf[4096];
    log_centroid(log, 0);
    sodnf_centroid_t c = {1001, 1, (char *)"a", 64, 1, NAN, NAN, 5, 1, 3.0, -1, 0.5, NAN, NAN, 1, 0};
    int n = sodnf_centroid_t_encode(buf, 0, sizeof buf, &c);
    assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_CENTROID, 1001, buf, n), 0);
    log_centroid(log, 1);
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "'%s' --replay %s --centroids %s 2> %s.err", prog("sodnf-log"), lp, csv, csv);
    assert_int_equal(run(cmd), 0);
    snprintf(ep, sizeof ep, "%s.err", csv);
    assert_non_null(strstr(slurp(ep), "2 centroids"));
    assert_non_null(strstr(slurp(ep), "1 undecodable"));
    assert_null(strstr(slurp(csv), "nan"));
    /* a prediction whose share is 7 or whose time is NaN: counted, never a row */
    log = lcm_eventlog_create(lp, "w");
    log_centroid(log, 0);
    sodnf_prediction_t pr[3] = {{2000, 1, 1500, 0.5, 0, 0.9, -1, NAN, 0.5, 0},
                                {2100, 1, 1500, 0.6, 0, 0.9, -1, NAN, 7.0, 0},
                                {2200, 1, 1500, NAN, 0, 0.9, -1, NAN, 0.5, 0}};
    for (int i = 0; i < 3; i++) {
        n = sodnf_prediction_t_encode(buf, 0, sizeof buf, &pr[i]);
        assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_PREDICTION, pr[i].utime, buf, n), 0);
    }
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "'%s' --replay %s --centroids %s --predictions %s.pred 2> %s.err", prog("sodnf-log"), lp,
             csv, csv, csv);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(ep), "1 predictions to"));
    assert_non_null(strstr(slurp(ep), "2 undecodable"));
}

/* Class 7: label lists are read in O(n log n) (200,000 lines: the old
 * reader compared every pair), a label twice is refused naming both
 * lines; more populations than the pairwise analysis takes is a clear
 * refusal, not a crash (50,000 labels overflowed its pair table). */
static void test_long_lists_and_many_populations(void **state)
{
    (void)state;
    char trial[128], seen[128], cmd[2048], ep[160];
    snprintf(trial, sizeof trial, "%s/many.csv", dir);
    snprintf(seen, sizeof seen, "%s/long.csv", dir);
    snprintf(ep, sizeof ep, "%s/many.err", dir);
    FILE *f = fopen(seen, "w");
    assert_non_null(f);
    for (int i = 0; i < 200000; i++)
        fprintf(f, "L%d,1\n", i);
    assert_int_equal(fclose(f), 0);
    f = fopen(trial, "w");
    assert_non_null(f);
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    for (int t = 0; t < 400; t++)
        fprintf(f, "%d,%d,L%d,1,%.1f,%.1f,20,1.5,2048\n", t, 1000 * t, t % 2 ? 199999 : 0, t % 2 ? 300.0 : 1500.0,
                t % 2 ? 300.0 : 1500.0);
    assert_int_equal(fclose(f), 0);
    /* both labels are seen: the last line of the list is found */
    snprintf(cmd, sizeof cmd, "'%s' %s --seen %s --format csv > %s.out 2> %s", prog("sodnf-group"), trial, seen, ep, ep);
    assert_int_equal(run(cmd), 0);
    f = fopen(seen, "a");
    fprintf(f, "L0,2\n");
    assert_int_equal(fclose(f), 0);
    snprintf(cmd, sizeof cmd, "'%s' %s --seen %s > /dev/null 2> %s", prog("sodnf-group"), trial, seen, ep);
    assert_int_equal(run(cmd), 2);
    assert_non_null(strstr(slurp(ep), ":200001: label 'L0' mapped twice (first on line 1)"));
    /* 2,000 labels: refused with the limit, no crash */
    f = fopen(trial, "w");
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    for (int t = 0; t < 4000; t++)
        fprintf(f, "%d,%d,L%d,1,%.1f,%.1f,20,1.5,2048\n", t, 1000 * t, t % 2000, (t % 2000) * 1.0, (t % 2000) * 1.0);
    assert_int_equal(fclose(f), 0);
    snprintf(cmd, sizeof cmd, "'%s' %s > /dev/null 2> %s", prog("sodnf-group"), trial, ep);
    assert_int_equal(run(cmd), 1);
    assert_non_null(strstr(slurp(ep), "2000 populations (labels)"));
}

/* Class 11: a mirrored recording (x negated: the arm called right is
 * the left) is refused by every reader in the sensor's frame, not only
 * KARD's, naming --flip-x, which then reads it. */
static void test_mirrored_people_refused(void **state)
{
    (void)state;
    char cmd[4096], ep[160];
    snprintf(ep, sizeof ep, "%s/mirror.err", dir);
    snprintf(cmd, sizeof cmd,
             "awk -F, 'BEGIN{OFS=\",\"} NR==1{for(i=1;i<=NF;i++) if($i ~ /_x$/) x[i]=1; print; next} "
             "{for(i in x) if($i!=\"\") $i=-$i; print}' tests/fixtures/kinect_v2/kinect_get_joint_f240-359.csv > "
             "%s/mirror.csv && awk '{ $1 = -$1; print }' tests/fixtures/msr/a01_s01_e01_skeleton3D.txt > "
             "%s/a01_s01_e01_skeleton3D.txt",
             dir, dir);
    assert_int_equal(run(cmd), 0);
    static const char *fmt[] = {"csv %s/mirror.csv", "msr %s/a01_s01_e01_skeleton3D.txt"};
    for (int i = 0; i < 2; i++) {
        char in[256];
        snprintf(in, sizeof in, fmt[i], dir);
        snprintf(cmd, sizeof cmd, "'%s' %s --out %s/m.lcmlog 2> %s", prog("sodnf-import"), in, dir, ep);
        if (run(cmd) != 1)
            fail_msg("%s: a mirrored file was not refused", in);
        assert_non_null(strstr(slurp(ep), "faces away from the sensor in 100 %"));
        assert_non_null(strstr(slurp(ep), "--flip-x"));
        snprintf(cmd, sizeof cmd, "'%s' %s --flip-x --out %s/m.lcmlog 2> %s", prog("sodnf-import"), in, dir, ep);
        if (run(cmd) != 0)
            fail_msg("%s --flip-x: not read: %s", in, slurp(ep));
    }
}

/* Class 16's load, in small: five bystanders in view (sodnf-sim
 * --bystanders, the soak's crowd) change nothing the daemon learns from
 * the person it follows: the same centroid table as alone, and every
 * bystander frame counted as another body's. */
static void test_a_crowd_changes_nothing(void **state)
{
    (void)state;
    char cmd[4096], ep[160], sim[512], dd[512], lg[512];
    snprintf(ep, sizeof ep, "%s/crowd.err", dir);
    tool("sodnf-sim", sim, sizeof sim);
    tool("sodnfd", dd, sizeof dd);
    tool("sodnf-log", lg, sizeof lg);
    for (int crowd = 0; crowd < 2; crowd++) {
        snprintf(cmd, sizeof cmd,
                 "'%s' --out %s/c%d.lcmlog --count 3 --bystanders %d 2>/dev/null && '%s' --replay %s/c%d.lcmlog "
                 "--out %s/c%d.out 2> %s && '%s' --replay %s/c%d.out --centroids %s/c%d.csv 2>/dev/null",
                 sim, dir, crowd, 5 * crowd, dd, dir, crowd, dir, crowd, crowd ? ep : "/dev/null", lg, dir, crowd, dir,
                 crowd);
        assert_int_equal(run(cmd), 0);
    }
    char a[160], b[160];
    snprintf(a, sizeof a, "%s/c0.csv", dir);
    snprintf(b, sizeof b, "%s/c1.csv", dir);
    char *ta = strdup(slurp(a));
    const char *tb = slurp(b);
    /* the rows, past the config lines (which differ by the log's name) */
    assert_non_null(strstr(ta, "\ndemo_index"));
    assert_string_equal(strstr(ta, "\ndemo_index"), strstr(tb, "\ndemo_index"));
    free(ta);
    assert_non_null(strstr(slurp(ep), "pipeline.other_body"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_option_parsing_honest),
        cmocka_unit_test(test_no_leftovers),
        cmocka_unit_test(test_known_loss_exits_nonzero),
        cmocka_unit_test(test_outputs_never_replace_inputs),
        cmocka_unit_test(test_emitted_jobs_one_line),
        cmocka_unit_test(test_values_in_their_range),
        cmocka_unit_test(test_long_lists_and_many_populations),
        cmocka_unit_test(test_mirrored_people_refused),
        cmocka_unit_test(test_a_crowd_changes_nothing),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
