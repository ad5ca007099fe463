/* Resuming a replay (src/lcm/node_resume.c), in-process: which output an
 * interrupted run left, whether it holds the checkpoint's centroids, and
 * the merge that gives the resumed OUT every centroid exactly once. */
#include "testutil.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sodnf/hash.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/lcm/node.h"
#include "sodnf_centroid_t.h"
#include "toolutil.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    tmpdir(dir, sizeof dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

static int encode_centroid(int64_t utime, int64_t idx, unsigned char *buf, int cap)
{
    sodnf_centroid_t m = {utime, idx, (char *)"x", 64, 1, 10.0 + idx, 10.0 + idx, 5, 1, 1.0, -1, 0.5, NAN, NAN, 1, 0};
    return sodnf_centroid_t_encode(buf, 0, cap, &m);
}

/* centroids lo..hi-1 at utime 100 (i + 1) + shift, each after a status-like event */
static void write_log(const char *path, int lo, int hi, int shift)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
    assert_non_null(log);
    unsigned char buf[512];
    for (int i = lo; i < hi; i++) {
        int64_t t = 100 * (i + 1) + shift;
        assert_int_equal(sodnf_msg_log_write(log, "OTHER", t - 1, "z", 1), 0);
        int n = encode_centroid(t, i, buf, sizeof buf);
        assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_CENTROID, t, buf, n), 0);
    }
    assert_int_equal(sodnf_msg_log_finish(log), 0);
}

/* The merge: the old run's centroids before learnt, then the new run's
 * events, in time order; nothing of the old run from learnt on, nor its
 * other channels. */
static void test_merge_keeps_each_centroid_once(void **state)
{
    (void)state;
    char old[128], nw[128], out[128], in[128], err[512];
    snprintf(old, sizeof old, "%s/old.lcmlog", dir);
    snprintf(nw, sizeof nw, "%s/new.lcmlog", dir);
    snprintf(out, sizeof out, "%s/out.lcmlog", dir);
    snprintf(in, sizeof in, "%s/in.lcmlog", dir);
    write_log(old, 0, 6, 0); /* an interrupted run got to 6 */
    write_log(nw, 3, 8, 1);  /* the checkpoint held 3: the new run from there */
    write_log(in, 0, 1, 0);
    sodnf_node_opts_t o;
    sodnf_node_opts_default(&o);
    assert_int_equal(sodnf_node_merge_earlier(old, nw, out, in, 3, &o, err, sizeof err), 0);
    sodnf_log_reader_t *r = sodnf_log_open(out, 0, err, sizeof err);
    assert_non_null(r);
    sodnf_log_event_t ev;
    int64_t want = 0, last = -1;
    int other = 0;
    while (sodnf_log_next(r, &ev, err, sizeof err) > 0) {
        assert_true(ev.utime >= last);
        last = ev.utime;
        if (strcmp(ev.channel, SODNF_MSG_CH_CENTROID)) {
            other++;
            continue;
        }
        sodnf_centroid_t m;
        assert_int_equal(sodnf_msg_decode_centroid(ev.data, ev.datalen, &m), SODNF_MSG_OK);
        assert_int_equal(m.demo_index, want);
        /* 0..2 from the old run (utime 100 (i + 1)), 3..7 from the new (+1) */
        assert_int_equal(m.utime, 100 * (want + 1) + (want >= 3));
        want++;
        sodnf_centroid_t_decode_cleanup(&m);
    }
    sodnf_log_close(r);
    assert_int_equal(want, 8);
    assert_int_equal(other, 5); /* the new run's own: every event of it */
    /* an output over its input is refused, nothing written */
    unlink(out);
    assert_int_equal(sodnf_node_merge_earlier(old, nw, in, in, 3, &o, err, sizeof err), -1);
    assert_true(err[0] != 0);
    /* a damaged new log (cut inside its last event): refused, nothing at out */
    struct stat st;
    assert_int_equal(stat(nw, &st), 0);
    assert_int_equal(truncate(nw, st.st_size - 5), 0);
    assert_int_equal(sodnf_node_merge_earlier(old, nw, out, in, 3, &o, err, sizeof err), -1);
    assert_int_equal(access(out, F_OK), -1);
}

/* The digest of the checkpoint's centroids decides; an older checkpoint
 * without one needs learnt centroids before it. */
static void test_earlier_matches(void **state)
{
    (void)state;
    char old[128];
    snprintf(old, sizeof old, "%s/m.lcmlog", dir);
    write_log(old, 0, 6, 0);
    uint64_t h = SODNF_FNV_INIT;
    unsigned char buf[512];
    for (int i = 0; i < 3; i++) {
        int n = encode_centroid(100 * (i + 1), i, buf, sizeof buf);
        h = sodnf_node_outputs_digest(h, buf, n);
    }
    sodnf_node_opts_t o;
    sodnf_node_opts_default(&o);
    sodnf_node_source_t src;
    memset(&src, 0, sizeof src);
    src.out_count = 3;
    src.out_hash = h;
    assert_int_equal(sodnf_node_earlier_matches(old, &src, 3, &o), 1);
    src.out_hash = h ^ 1;
    assert_int_equal(sodnf_node_earlier_matches(old, &src, 3, &o), 0);
    src.out_count = 7; /* more than the log holds */
    assert_int_equal(sodnf_node_earlier_matches(old, &src, 3, &o), 0);
    src.out_count = -1; /* an older release's checkpoint */
    assert_int_equal(sodnf_node_earlier_matches(old, &src, 3, &o), 1);
    assert_int_equal(sodnf_node_earlier_matches(old, &src, 7, &o), 0);
    char missing[160];
    snprintf(missing, sizeof missing, "%s/none.lcmlog", dir);
    assert_int_equal(sodnf_node_earlier_matches(missing, &src, 3, &o), 0);
}

/* OUT itself; else the newest leftover of a writer that is gone, never
 * one of a live process (this one). */
static void test_earlier_output(void **state)
{
    (void)state;
    char out[128], got[512], p[256];
    snprintf(out, sizeof out, "%s/run/o.lcmlog", dir);
    snprintf(p, sizeof p, "%s/run", dir);
    assert_int_equal(mkdir(p, 0755), 0);
    assert_int_equal(sodnf_node_earlier_output(out, got, sizeof got), -1);
    pid_t dead = fork();
    if (dead == 0)
        _exit(0);
    waitpid(dead, NULL, 0);
    snprintf(p, sizeof p, "%s/run/.tmp.%ld.1.o.lcmlog", dir, (long)dead);
    write_log(p, 0, 1, 0);
    char mine[256];
    snprintf(mine, sizeof mine, "%s/run/.tmp.%ld.2.o.lcmlog", dir, (long)getpid());
    write_log(mine, 0, 1, 0);
    assert_int_equal(sodnf_node_earlier_output(out, got, sizeof got), 0);
    assert_string_equal(got, p);
    write_log(out, 0, 1, 0);
    assert_int_equal(sodnf_node_earlier_output(out, got, sizeof got), 0);
    assert_string_equal(got, out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merge_keeps_each_centroid_once),
        cmocka_unit_test(test_earlier_matches),
        cmocka_unit_test(test_earlier_output),
    };
    return cmocka_run_group_tests_name("node_resume", tests, setup, teardown);
}
