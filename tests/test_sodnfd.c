/* The daemon: message handling in-process over memq://, replay through the
 * real binary, resume after SIGKILL, and UDP multicast between processes
 * in a private network namespace. */
#include "testutil.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>

#include "sodnf/lcm/node.h"
#include "fk.h"
#include "sodnf/checkpoint.h"
#include "sodnf/offline/csv.h"
#include "sodnf_centroid_t.h"
#include "sodnf_centroid_v1_t.h"
#include "sodnf_centroid_v2_t.h"
#include "sodnf_status_t.h"
#include "sodnf_status_v1_t.h"
#include "sodnf_place_table_v1_t.h"
#include "toolutil.h"

static char dir[64], logp[160];
static int ndemos;

static int setup(void **state)
{
    (void)state;
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    ndemos = write_class_log(logp, 4, 10, 21, 0.3);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

/* ---- in-process, memq:// ---- */

typedef struct {
    int centroids, angles, statuses;
    int left, pairs; /* angle messages of the left arm; right-left pairs of one frame */
    int64_t last_index, right_utime;
    char last_label[64];
} seen_t;

static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    seen_t *s = user;
    if (!strcmp(ch, SODNF_MSG_CH_CENTROID)) {
        sodnf_centroid_t m;
        assert_true(sodnf_centroid_t_decode(rb->data, 0, (int)rb->data_size, &m) >= 0);
        s->centroids++;
        s->last_index = m.demo_index;
        snprintf(s->last_label, sizeof s->last_label, "%s", m.label);
        sodnf_centroid_t_decode_cleanup(&m);
    } else if (!strcmp(ch, SODNF_MSG_CH_ANGLES)) {
        sodnf_arm_angles_t m;
        assert_int_equal(sodnf_msg_decode_angles(rb->data, (int)rb->data_size, &m), SODNF_MSG_OK);
        /* one message per arm: the right arm's, then the left's of the same frame */
        if (m.side == SODNF_ARM_ANGLES_T_LEFT) {
            s->left++;
            s->pairs += m.utime == s->right_utime;
            s->right_utime = -1;
        } else
            s->right_utime = m.utime;
        sodnf_arm_angles_t_decode_cleanup(&m);
        s->angles++;
    }
    else if (!strcmp(ch, SODNF_MSG_CH_STATUS))
        s->statuses++;
}

static void pump(lcm_t *lcm)
{
    while (lcm_handle_timeout(lcm, 0) > 0)
        ;
}

static void good_frame(sodnf_joints_frame_t *f, int64_t t, double phase)
{
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, 2.2}, th[7] = {0.3 + 0.4 * sin(phase), 0.2, 0.5, 1.0 + 0.3 * cos(phase), 0.1, 0.1, 0.1};
    sodnf_arm_points_t p;
    pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &p);
    memset(f, 0, sizeof *f);
    f->utime = t;
    f->body_id = 1;
    f->joint_set = p.joint_set;
    f->num_joints = p.num_joints;
    for (int j = 0; j < SODNF_JOINTS_MAX; j++) {
        f->state[j] = p.state[j];
        for (int c = 0; c < 3; c++)
            f->position[j][c] = (float)p.position[j][c];
    }
}

/* field snapshots received: how many, and how many of a presentation's last step */
typedef struct {
    int n, last, c_T;
} fields_t;

static void on_field(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    fields_t *F = user;
    sodnf_field_t m;
    assert_int_equal(sodnf_msg_decode_field(rb->data, (int)rb->data_size, &m), SODNF_MSG_OK);
    F->n++;
    F->last += m.step == F->c_T;
    sodnf_field_t_decode_cleanup(&m);
}

/* Live, the field channel's rate is the daemon's to limit: a viewer never
 * slows learning. Two presentations of 60 steps, a snapshot every step
 * asked for: with no limit 120 go out; at 1 per second the first one, and
 * each presentation's settled field (its last step: the peak), always. */
static void test_field_rate_limited_live(void **state)
{
    (void)state;
    for (int limited = 0; limited < 2; limited++) {
        lcm_t *lcm = lcm_create("memq://");
        sodnf_node_opts_t o;
        sodnf_pipeline_params_t p;
        sodnf_node_opts_default(&o);
        sodnf_pipeline_params_default(&p);
        p.eng.n_som = 128;
        o.field_every = 1;
        o.field_max_rate = limited ? 1 : 0;
        char err[512];
        sodnf_node_t *d = sodnf_node_create(&o, &p, lcm, NULL, 0, err, sizeof err);
        assert_non_null(d);
        fields_t fields = {0, 0, p.eng.c_T};
        lcm_subscribe(lcm, SODNF_MSG_CH_FIELD, on_field, &fields);
        unsigned char buf[8192];
        int64_t t = 1000000;
        for (int k = 0; k < 2; k++) {
            int n = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_START, "x", buf, sizeof buf);
            sodnf_node_handle(d, SODNF_MSG_CH_MARKER, buf, n);
            for (int i = 0; i < 30; i++, t += 33333) {
                sodnf_joints_frame_t f;
                good_frame(&f, t, 0.1 * i + k);
                n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
                sodnf_node_handle(d, SODNF_MSG_CH_SKELETON, buf, n);
            }
            n = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_END, "", buf, sizeof buf);
            sodnf_node_handle(d, SODNF_MSG_CH_MARKER, buf, n);
            t += 500000;
        }
        pump(lcm);
        assert_int_equal(sodnf_pipeline_count(sodnf_node_pipeline(d), SODNF_PIPE_PRESENTATIONS), 2);
        if (limited)
            assert_int_equal(fields.n, 1 + 2);
        else
            assert_int_equal(fields.n, 2 * p.eng.c_T);
        assert_int_equal(fields.last, 2);
        sodnf_node_destroy(d);
        lcm_destroy(lcm);
    }
}

static void test_bad_messages_counted_daemon_keeps_running(void **state)
{
    (void)state;
    lcm_t *lcm = lcm_create("memq://");
    assert_non_null(lcm);
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 200;
    char err[512];
    sodnf_node_t *d = sodnf_node_create(&o, &p, lcm, NULL, 0, err, sizeof err);
    assert_non_null(d);
    seen_t seen = {0};
    lcm_subscribe(lcm, "SODNF_.*", on_out, &seen);
    unsigned char buf[8192];
    sodnf_joints_frame_t f;
    int n;
    /* truncated skeleton */
    good_frame(&f, 1000, 0);
    n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n - 7);
    /* oversized: a valid message with junk after it */
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n + 100);
    /* wrong fingerprint: a marker on the skeleton channel */
    int m = sodnf_msg_encode_marker(5, 1, SODNF_SEGMENT_MARK_START, "x", buf + 4096, 4096);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf + 4096, m);
    /* a skeleton on the marker channel */
    lcm_publish(lcm, SODNF_MSG_CH_MARKER, buf, n);
    /* oversized joint count */
    f.num_joints = 30;
    n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n);
    /* wrong joint set, NaN joints, a missing joint */
    good_frame(&f, 2000, 0);
    f.joint_set = 2; /* v1 id with 25 joints */
    n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n);
    good_frame(&f, 3000, 0);
    f.position[10][1] = NAN;
    n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n);
    good_frame(&f, 4000, 0);
    f.state[8] = SODNF_JOINT_NOT_TRACKED;
    n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n);
    /* a marker with an unknown event */
    m = sodnf_msg_encode_marker(5000, 1, 9, "", buf, sizeof buf);
    lcm_publish(lcm, SODNF_MSG_CH_MARKER, buf, m);
    pump(lcm);
    assert_int_equal(sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_DECODE), 3);
    assert_int_equal(sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_OVERSIZED), 1);
    assert_int_equal(sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_JOINT_COUNT), 1);
    assert_int_equal(sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_EVENT), 1);
    sodnf_pipeline_t *pl = sodnf_node_pipeline(d);
    /* both arms are read: a frame of an unknown set counts for each arm;
     * the NaN wrist and the lost shoulder are the right arm's, so those
     * frames keep the left arm and only the first frame is rejected */
    assert_int_equal(sodnf_arm_rejected(sodnf_pipeline_arm(pl), SODNF_ARM_REJECT_JOINT_SET), 2);
    assert_int_equal(sodnf_arm_rejected(sodnf_pipeline_arm(pl), SODNF_ARM_REJECT_NONFINITE), 1);
    assert_int_equal(sodnf_arm_rejected(sodnf_pipeline_arm(pl), SODNF_ARM_REJECT_NOT_TRACKED), 1);
    assert_int_equal(sodnf_pipeline_count(pl, SODNF_PIPE_REJECTED), 1);
    /* ... and it goes on working: two demonstrations, two centroids */
    int64_t t = 100000;
    for (int dm = 0; dm < 2; dm++) {
        m = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_START, dm ? "two" : "one", buf, sizeof buf);
        lcm_publish(lcm, SODNF_MSG_CH_MARKER, buf, m);
        for (int i = 0; i < 30; i++, t += 33333) {
            good_frame(&f, t, i * (0.1 + 0.05 * dm));
            n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
            lcm_publish(lcm, SODNF_MSG_CH_SKELETON, buf, n);
        }
        m = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_END, "", buf, sizeof buf);
        lcm_publish(lcm, SODNF_MSG_CH_MARKER, buf, m);
        pump(lcm);
    }
    assert_int_equal(seen.centroids, 2);
    assert_int_equal(seen.last_index, 1);
    assert_string_equal(seen.last_label, "two");
    /* every followed frame, rejected ones too, once per arm */
    assert_int_equal(seen.angles, 2 * (60 + 3));
    assert_int_equal(seen.left, 60 + 3);
    assert_int_equal(seen.pairs, 60 + 3);
    sodnf_node_tick(d, 1.0);
    pump(lcm);
    assert_int_equal(seen.statuses, 1);
    sodnf_node_destroy(d);
    lcm_destroy(lcm);
}

/* ---- the binary ---- */

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

#define run run_status

static long file_size(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 ? (long)st.st_size : -1;
}

static int same_file(const char *a, const char *b)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", a, b);
    return run(cmd) == 0;
}

static void test_replay_deterministic_and_logged(void **state)
{
    (void)state;
    char bin[256], logbin[256], cmd[2048], o1[200], o2[200], csv[200];
    tool("sodnfd", bin, sizeof bin);
    tool("sodnf-log", logbin, sizeof logbin);
    snprintf(o1, sizeof o1, "%s/o1.lcmlog", dir);
    snprintf(o2, sizeof o2, "%s/o2.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/c.csv", dir);
    for (int k = 0; k < 2; k++) {
        snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --q 0.05 --seed 9 --field_every 20 2>/dev/null",
                 bin, logp, k ? o2 : o1);
        assert_int_equal(run(cmd), 0);
    }
    assert_true(file_size(o1) > 1000);
    assert_true(same_file(o1, o2));
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s 2>/dev/null", logbin, o1, csv);
    assert_int_equal(run(cmd), 0);
    FILE *f = fopen(csv, "r");
    char line[1024];
    int rows = 0, header = 0, seed_line = 0, kbp_line = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#') {
            seed_line |= strstr(line, "seed = 9") != NULL;
            kbp_line |= strstr(line, "k_bp = 0.5") != NULL;
            assert_int_equal(header, 0);
        } else if (!header) {
            assert_string_equal(line, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,"
                                      "place,novelty,place_distance,novelty_score,novel\n");
            header = 1;
        } else {
            int idx;
            char label[16];
            assert_int_equal(sscanf(line, "%d,%*[^,],%15[^,]", &idx, label), 2);
            assert_int_equal(idx, rows);
            assert_true(label[0] == 'c');
            rows++;
        }
    }
    fclose(f);
    assert_true(seed_line && kbp_line);
    assert_int_equal(rows, ndemos); /* one centroid per demonstration */
}

/* Every presentation's centroid carries its place and novelty, and the
 * place table that follows it holds that place; the logger writes both. */
static void test_places_published_and_logged(void **state)
{
    (void)state;
    char bin[256], logbin[256], cmd[2048], out[200], csv[200];
    tool("sodnfd", bin, sizeof bin);
    tool("sodnf-log", logbin, sizeof logbin);
    snprintf(out, sizeof out, "%s/places.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/places.csv", dir);
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --seed 3 2>/dev/null", bin, logp, out);
    assert_int_equal(run(cmd), 0);
    lcm_eventlog_t *log = lcm_eventlog_create(out, "r");
    lcm_eventlog_event_t *ev;
    int centroids = 0, tables = 0, placed = 0, checked = 0, pending = -1;
    int32_t places[256];
    while ((ev = lcm_eventlog_read_next_event(log))) {
        if (!strcmp(ev->channel, SODNF_MSG_CH_CENTROID)) {
            sodnf_centroid_t m;
            assert_int_equal(sodnf_msg_decode_centroid(ev->data, ev->datalen, &m), SODNF_MSG_OK);
            assert_true(m.place >= -1);
            assert_true(m.novelty >= 0 && m.novelty <= 2);
            assert_true(isnan(m.place_distance) || m.place_distance >= 0);
            places[centroids++ & 255] = m.place;
            placed += m.place >= 0;
            pending = m.place;
            sodnf_centroid_t_decode_cleanup(&m);
        } else if (!strcmp(ev->channel, SODNF_MSG_CH_PLACES)) {
            sodnf_place_table_t t;
            assert_int_equal(sodnf_msg_decode_places(ev->data, ev->datalen, &t), SODNF_MSG_OK);
            tables++;
            for (int i = 1; i < t.num_places; i++)
                assert_true(t.id[i] > t.id[i - 1]);
            if (pending >= 0) { /* the table right after a placed centroid holds it */
                int found = 0;
                for (int i = 0; i < t.num_places; i++)
                    found |= t.id[i] == pending;
                assert_true(found);
                checked++;
            }
            pending = -1;
            sodnf_place_table_t_decode_cleanup(&t);
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    assert_int_equal(centroids, ndemos);
    assert_true(tables >= placed);
    assert_true(placed >= ndemos / 2); /* 4 movements, 10 of each: most find a place */
    assert_int_equal(checked, placed);
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s 2>/dev/null", logbin, out, csv);
    assert_int_equal(run(cmd), 0);
    FILE *f = fopen(csv, "r");
    char line[1024];
    int row = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || !strncmp(line, "demo_index", 10))
            continue;
        /* the place is the 10th field */
        char *p = line;
        for (int k = 0; k < 9; k++)
            p = strchr(p, ',') + 1;
        assert_int_equal(atoi(p), places[row++ & 255]);
    }
    fclose(f);
    assert_int_equal(row, ndemos);
}

static char *read_whole(const char *path, long n)
{
    char *b = malloc((size_t)n);
    FILE *f = fopen(path, "rb");
    assert_non_null(b);
    assert_non_null(f);
    assert_int_equal(fread(b, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    return b;
}

/* adapt 0 recognises without learning: every demonstration is presented
 * and given a place, and the checkpoint it resumed from stays byte for
 * byte what it was. */
static void test_adapt0_recognises_without_learning(void **state)
{
    (void)state;
    char bin[256], cmd[2048], out[200], ck[200];
    tool("sodnfd", bin, sizeof bin);
    snprintf(out, sizeof out, "%s/recog.lcmlog", dir);
    snprintf(ck, sizeof ck, "%s/recog.ck", dir);
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --seed 3 --checkpoint %s 2>/dev/null", bin, logp, out, ck);
    assert_int_equal(run(cmd), 0);
    long n = file_size(ck);
    assert_true(n > 0);
    char *copy = read_whole(ck, n), *now;
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --seed 3 --checkpoint %s --adapt 0 --checkpoint_every 1 "
                              "2>/dev/null", bin, logp, out, ck);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(file_size(ck), n);
    now = read_whole(ck, n);
    assert_memory_equal(now, copy, (size_t)n);
    free(now);
    lcm_eventlog_t *log = lcm_eventlog_create(out, "r");
    lcm_eventlog_event_t *ev;
    int centroids = 0, placed = 0;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        if (!strcmp(ev->channel, SODNF_MSG_CH_CENTROID)) {
            sodnf_centroid_t m;
            assert_int_equal(sodnf_msg_decode_centroid(ev->data, ev->datalen, &m), SODNF_MSG_OK);
            assert_int_equal(m.demo_index, ndemos + centroids); /* counted on from the checkpoint */
            centroids++;
            placed += m.place >= 0;
            assert_true(m.place < 0 || m.place_distance <= 1.0);
            assert_true(m.novelty >= 0 && m.novelty <= 2);
            sodnf_centroid_t_decode_cleanup(&m);
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    assert_int_equal(centroids, ndemos); /* nothing skipped: all recognised */
    assert_true(placed >= ndemos / 2);
    free(copy);
}

/* Centroid logs from before place and novelty, and from before the
 * novelty score, still read: the logger writes place -1 and empty novelty
 * and distance for the first, and an empty score and flag (not said) for
 * both. */
static void test_old_centroid_log_reads(void **state)
{
    (void)state;
    char logbin[256], cmd[2048], old[200], csv[200];
    tool("sodnf-log", logbin, sizeof logbin);
    snprintf(old, sizeof old, "%s/old.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/old.csv", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(old, "w");
    unsigned char buf[512];
    for (int i = 0; i < 4; i++) {
        sodnf_centroid_v1_t m = {1000 + i, i, (char *)"wave", 600, 1, 100.5 + i, 100.25 + i, 40, 1, 2.5};
        sodnf_centroid_v2_t m2 = {1000 + i, i, (char *)"wave", 600, 1, 100.5 + i, 100.25 + i, 40, 1, 2.5, 3, 0.25, 0.5};
        int len = i < 3 ? sodnf_centroid_v1_t_encode(buf, 0, sizeof buf, &m) : sodnf_centroid_v2_t_encode(buf, 0, sizeof buf, &m2);
        assert_true(len > 0);
        lcm_eventlog_event_t e = {0, 1000 + i, (int32_t)strlen(SODNF_MSG_CH_CENTROID), len,
                                  (char *)SODNF_MSG_CH_CENTROID, buf};
        assert_int_equal(lcm_eventlog_write_event(log, &e), 0);
    }
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s 2>/dev/null", logbin, old, csv);
    assert_int_equal(run(cmd), 0);
    char *t = slurp(csv);
    assert_non_null(strstr(t, "0,1000,wave,1,100.500000,100.250000,40,2.500000,600,-1,,,,\n"));
    assert_non_null(strstr(t, "2,1002,wave,1,102.500000,102.250000,40,2.500000,600,-1,,,,\n"));
    assert_non_null(strstr(t, "3,1003,wave,1,103.500000,103.250000,40,2.500000,600,3,0.250000,0.500000,,\n"));
}

/* The place table decoder: an empty table and a full one round trip;
 * forged counts (negative, past the bytes) and every truncation are
 * refused before anything is allocated by them; so are types that name
 * no place of the table and ids out of order. The layout before types
 * (place_table_v1_t) reads as every place its own type. */
static void test_places_decoder_refuses_hostile(void **state)
{
    (void)state;
    unsigned char buf[4096];
    int32_t id[3] = {0, 4, 9}, ep[1] = {9}, eo[1] = {-1};
    double ce[3] = {10, 500.5, 1999}, wi[3] = {3, 4, 5};
    int64_t co[3] = {7, 8, 9}, la[3] = {6, 7, 8};
    int8_t ac[3] = {1, 0, 1}, ev[1] = {SODNF_PLACE_TABLE_T_NEW};
    int32_t ty[3] = {0, 0, 9}; /* place 4 is read as place 0's type */
    sodnf_place_table_t full = {100, 8, 2048, 65.5, 3, id, ce, wi, co, la, ac, ty, 1, ev, ep, eo, 10, 1, 2, 3};
    sodnf_place_table_t none = {100, -1, 2048, 0, 0, id, ce, wi, co, la, ac, ty, 0, ev, ep, eo, 0, 0, 0, 0};
    for (int k = 0; k < 2; k++) {
        sodnf_place_table_t *in = k ? &full : &none, out;
        int len = sodnf_place_table_t_encode(buf, 0, sizeof buf, in);
        assert_true(len > 0);
        assert_int_equal(sodnf_msg_decode_places(buf, len, &out), SODNF_MSG_OK);
        assert_int_equal(out.num_places, in->num_places);
        assert_int_equal(out.num_events, in->num_events);
        assert_int_equal(out.forgotten, in->forgotten);
        for (int i = 0; i < out.num_places; i++) {
            assert_int_equal(out.id[i], id[i]);
            assert_close(out.centre[i], ce[i], 0);
            assert_int_equal(out.last[i], la[i]);
            assert_int_equal(out.active[i], ac[i]);
            assert_int_equal(out.type[i], ty[i]);
        }
        if (k) {
            assert_int_equal(out.event_place[0], 9);
            assert_int_equal(out.event_other[0], -1);
        }
        sodnf_place_table_t_decode_cleanup(&out);
        for (int cut = 0; cut < len; cut++)
            if (sodnf_msg_decode_places(buf, cut, &out) == SODNF_MSG_OK)
                fail_msg("a message cut to %d of %d bytes decoded", cut, len);
    }
    int len = sodnf_place_table_t_encode(buf, 0, sizeof buf, &full);
    sodnf_place_table_t out;
    unsigned char bad[4096];
    int32_t forged[] = {-1, 1 << 30, 4};
    for (int f = 0; f < 3; f++) {
        memcpy(bad, buf, (size_t)len);
        bad[36] = (unsigned char)(forged[f] >> 24); /* num_places: after hash, utime, demo_index, field_size, peak_width */
        bad[37] = (unsigned char)(forged[f] >> 16);
        bad[38] = (unsigned char)(forged[f] >> 8);
        bad[39] = (unsigned char)forged[f];
        assert_int_equal(sodnf_msg_decode_places(bad, len, &out), SODNF_MSG_BAD_DECODE);
    }
    memcpy(bad, buf, (size_t)len);
    bad[0] ^= 1; /* another type's fingerprint */
    assert_int_equal(sodnf_msg_decode_places(bad, len, &out), SODNF_MSG_BAD_DECODE);
    /* a type that names no place (5), and ids out of order */
    int32_t ty5[3] = {0, 5, 9}, unordered[3] = {4, 0, 9}, self[3] = {4, 0, 9};
    sodnf_place_table_t t5 = full, tu = full;
    t5.type = ty5;
    tu.id = unordered;
    tu.type = self;
    len = sodnf_place_table_t_encode(buf, 0, sizeof buf, &t5);
    assert_int_equal(sodnf_msg_decode_places(buf, len, &out), SODNF_MSG_BAD_DECODE);
    len = sodnf_place_table_t_encode(buf, 0, sizeof buf, &tu);
    assert_int_equal(sodnf_msg_decode_places(buf, len, &out), SODNF_MSG_BAD_DECODE);
    /* an older log's table: each place its own type */
    sodnf_place_table_v1_t old = {100, 8, 2048, 65.5, 3, id, ce, wi, co, la, ac, 1, ev, ep, eo, 10, 1, 2, 3};
    len = sodnf_place_table_v1_t_encode(buf, 0, sizeof buf, &old);
    assert_true(len > 0);
    assert_int_equal(sodnf_msg_decode_places(buf, len, &out), SODNF_MSG_OK);
    assert_int_equal(out.num_places, 3);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(out.id[i], id[i]);
        assert_int_equal(out.type[i], id[i]);
        assert_int_equal(out.count[i], co[i]);
    }
    assert_int_equal(out.forgotten, 3);
    sodnf_place_table_t_decode_cleanup(&out);
    for (int cut = 0; cut < len; cut++)
        if (sodnf_msg_decode_places(buf, cut, &out) == SODNF_MSG_OK)
            fail_msg("an old table cut to %d of %d bytes decoded", cut, len);
}

static void test_sigkill_resume_matches_uninterrupted(void **state)
{
    (void)state;
    char bin[256], logbin[256], cmd[8192], full[200], part[200], ck_full[200], ck[200];
    tool("sodnfd", bin, sizeof bin);
    tool("sodnf-log", logbin, sizeof logbin);
    snprintf(full, sizeof full, "%s/full.lcmlog", dir);
    snprintf(part, sizeof part, "%s/part.lcmlog", dir);
    snprintf(ck_full, sizeof ck_full, "%s/full.ck", dir);
    snprintf(ck, sizeof ck, "%s/run.ck", dir);
    const char *common = "--q 0.05 --seed 4 --checkpoint_every 1";
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s %s --checkpoint %s 2>/dev/null", bin, logp,
             full, common, ck_full);
    assert_int_equal(run(cmd), 0);

    /* the interrupted run: real-time x20 so it is still going when killed */
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stderr))
            _exit(126);
        execl(bin, bin, "--replay", logp, "--out", part, "--speed", "20", "--q", "0.05",
              "--seed", "4", "--checkpoint_every", "1", "--checkpoint", ck, (char *)NULL);
        _exit(127);
    }
    /* wait for a few checkpoints, then kill -9 at an arbitrary moment */
    for (int i = 0; i < 400 && file_size(ck) < 0; i++)
        sleep_ms(10);
    sleep_ms(300);
    kill(pid, SIGKILL);
    int st;
    waitpid(pid, &st, 0);
    assert_true(WIFSIGNALED(st));
    assert_true(file_size(ck) > 0); /* always a loadable checkpoint */
    char err[512];
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    pp.eng.q = 0.05;
    pp.eng.seed = 4;
    sodnf_pipeline_t *probe = sodnf_pipeline_create(&pp, err, sizeof err);
    assert_int_equal(sodnf_checkpoint_load(ck, probe, 0, NULL, NULL, err, sizeof err), 0);
    int64_t learnt = sodnf_pipeline_demo_index(probe);
    sodnf_pipeline_destroy(probe);
    print_message("killed after %lld of %d presentations were checkpointed\n", (long long)learnt, ndemos);
    assert_true(learnt > 0 && learnt < ndemos);

    /* restart: it skips what the checkpoint holds and finishes the log */
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s %s --checkpoint %s 2>/dev/null", bin, logp,
             part, common, ck);
    assert_int_equal(run(cmd), 0);
    sodnf_pipeline_t *a = sodnf_pipeline_create(&pp, err, sizeof err), *b = sodnf_pipeline_create(&pp, err, sizeof err);
    assert_int_equal(sodnf_checkpoint_load(ck_full, a, 0, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(sodnf_checkpoint_load(ck, b, 0, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(sodnf_pipeline_demo_index(a), ndemos);
    assert_int_equal(sodnf_pipeline_demo_index(b), ndemos);
    const sodnf_sol_t *sa = sodnf_sol(sodnf_pipeline_engine(a));
    size_t nw = (size_t)sodnf_sol_n_obs(sa) * (size_t)sodnf_sol_n_som(sa);
    float *wa = malloc(sizeof(float) * nw), *wb = malloc(sizeof(float) * nw);
    assert_non_null(wa);
    assert_non_null(wb);
    sodnf_sol_get_weights(sodnf_sol(sodnf_pipeline_engine(a)), wa);
    sodnf_sol_get_weights(sodnf_sol(sodnf_pipeline_engine(b)), wb);
    assert_memory_equal(wa, wb, sizeof(float) * nw);
    free(wa);
    free(wb);
    assert_memory_equal(sodnf_rng(sodnf_pipeline_engine(a)), sodnf_rng(sodnf_pipeline_engine(b)), sizeof(sodnf_rng_t));
    sodnf_pipeline_destroy(a);
    sodnf_pipeline_destroy(b);
    /* and the resumed run's output holds every centroid exactly once, the
     * earlier ones from the killed run's unfinished output: the same table
     * as the uninterrupted run's */
    char c_full[200], c_part[200];
    snprintf(c_full, sizeof c_full, "%s/full.csv", dir);
    snprintf(c_part, sizeof c_part, "%s/part.csv", dir);
    snprintf(cmd, sizeof cmd,
             "%s --replay %s --centroids %s 2>/dev/null && %s --replay %s --centroids %s 2>/dev/null && "
             "grep -v '^#' %s > %s.rows && grep -v '^#' %s > %s.rows && cmp -s %s.rows %s.rows",
             logbin, full, c_full, logbin, part, c_part, c_full, c_full, c_part, c_part, c_full, c_part);
    assert_int_equal(run(cmd), 0);
    /* and every partial read once, the earlier ones from it too */
    snprintf(cmd, sizeof cmd,
             "%s --replay %s --centroids %s --predictions %s.pred 2>/dev/null && %s --replay %s --centroids %s "
             "--predictions %s.pred 2>/dev/null && test \\$(grep -vc '^#' %s.pred) -gt 10 && "
             "cmp -s <(grep -v '^#' %s.pred) <(grep -v '^#' %s.pred)",
             logbin, full, c_full, c_full, logbin, part, c_part, c_part, c_full, c_full, c_part);
    char bash[8300];
    snprintf(bash, sizeof bash, "bash -c \"%s\"", cmd);
    if (run(bash) != 0)
        fail_msg("the partial reads differ: %s", bash);
    (void)learnt;
}

/* A checkpoint of an older release records no recording: resumed as the
 * same recording, unless --resume_other says it is another (then nothing
 * is skipped: every demonstration of the log is presented). */
static void test_old_checkpoint_resume_other(void **state)
{
    (void)state;
    char bin[256], cmd[2048], ck[200], out[200], said[200], err[512];
    tool("sodnfd", bin, sizeof bin);
    snprintf(ck, sizeof ck, "%s/old.ck", dir);
    snprintf(out, sizeof out, "%s/old_out.lcmlog", dir);
    snprintf(said, sizeof said, "%s/old.txt", dir);
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s --checkpoint %s 2>/dev/null", ck, bin, logp, out, ck);
    assert_int_equal(run(cmd), 0);
    /* re-saved as an older release wrote it: no node record at all */
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&pp, err, sizeof err);
    assert_non_null(pl);
    assert_int_equal(sodnf_checkpoint_load(ck, pl, 0, NULL, NULL, err, sizeof err), 0);
    assert_int_equal(sodnf_checkpoint_save(ck, pl, NULL, 0, err, sizeof err), 0);
    sodnf_pipeline_destroy(pl);
    char other[200];
    snprintf(other, sizeof other, "%s/other_rec.lcmlog", dir);
    int nother = write_class_log(other, 3, 4, 77, 0.3);
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s --checkpoint %s --resume_other 2>%s", out, bin, other,
             out, ck, said);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(said), "--resume_other: learning goes on from the start of"));
    int centroids = 0;
    lcm_eventlog_t *log = lcm_eventlog_create(out, "r");
    assert_non_null(log);
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        centroids += !strcmp(ev->channel, SODNF_MSG_CH_CENTROID);
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    assert_int_equal(centroids, nother); /* none skipped */
}

/* A checkpoint written by the release before two arms were the default
 * (tests/fixtures/README.md): the defaults read another vector, said with
 * the options that resume it, and the file stays as it was; those options
 * resume it. */
static void test_one_arm_release_checkpoint(void **state)
{
    (void)state;
    char bin[256], cmd[2048], ck[200], out[200], said[200];
    tool("sodnfd", bin, sizeof bin);
    snprintf(ck, sizeof ck, "%s/release.ck", dir);
    snprintf(out, sizeof out, "%s/release_out.lcmlog", dir);
    snprintf(said, sizeof said, "%s/release.txt", dir);
    snprintf(cmd, sizeof cmd, "cp tests/fixtures/checkpoint/right-arm-9e346e9.ck %s", ck);
    assert_int_equal(run(cmd), 0);
    static unsigned char before[1 << 17], after[1 << 17];
    FILE *f = fopen(ck, "rb");
    size_t nbefore = fread(before, 1, sizeof before, f);
    fclose(f);
    assert_true(nbefore > 1000 && nbefore < sizeof before);
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s --checkpoint %s --n_som 64 --seed 3 --resume_other 2>%s",
             out, bin, logp, out, ck, said);
    assert_int_not_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(said), "--side right --M 50"));
    f = fopen(ck, "rb");
    size_t nafter = fread(after, 1, sizeof after, f);
    fclose(f);
    assert_int_equal(nafter, nbefore);
    assert_memory_equal(before, after, nbefore);
    snprintf(cmd, sizeof cmd,
             "rm -f %s; %s --replay %s --out %s --checkpoint %s --n_som 64 --seed 3 --side right --M 50 --resume_other 2>%s",
             out,
             bin, logp, out, ck, said);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(said), "resumed"));
}

/* A person in profile (the MediaPipe fixture: the left arm never seen):
 * the movement is read from the right arm, presented, and the summary says
 * that the arm counters count arms, not rejected frames. */
static void test_one_arm_out_of_view(void **state)
{
    (void)state;
    char imp[256], bin[256], cmd[2048], in[200], out[200], said[200];
    tool("sodnf-import", imp, sizeof imp);
    tool("sodnfd", bin, sizeof bin);
    snprintf(in, sizeof in, "%s/profile.lcmlog", dir);
    snprintf(out, sizeof out, "%s/profile_out.lcmlog", dir);
    snprintf(said, sizeof said, "%s/profile.txt", dir);
    snprintf(cmd, sizeof cmd, "%s mediapipe tests/fixtures/mediapipe/vtest_walk.json --out %s 2>/dev/null", imp, in);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s 2>%s", out, bin, in, out, said);
    assert_int_equal(run(cmd), 0);
    const char *t = slurp(said);
    assert_non_null(strstr(t, "presentations 1,"));
    assert_non_null(strstr(t, "arm.not_tracked 40"));
    assert_non_null(strstr(t, "arm.* counts arms not read: a frame with one arm read is kept (0 frames rejected"));
    assert_non_null(strstr(t, "the left arm not read in 100.0 % of the followed frames (not_tracked 100.0 %)"));
    assert_null(strstr(t, "the right arm not read"));
    /* the last status message says it too, per arm, and carries only the
     * counters that are not zero */
    lcm_eventlog_t *log = lcm_eventlog_create(out, "r");
    assert_non_null(log);
    lcm_eventlog_event_t *ev;
    int statuses = 0, left = 0, both = 0, zeros = 0;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        sodnf_status_t m;
        if (!strcmp(ev->channel, SODNF_MSG_CH_STATUS) &&
            sodnf_msg_decode_status(ev->data, ev->datalen, &m) == SODNF_MSG_OK) {
            statuses++;
            left = both = zeros = 0;
            for (int i = 0; i < m.num_reasons; i++) {
                zeros += m.reason_count[i] == 0;
                if (!strcmp(m.reason_name[i], "arm.left.not_tracked"))
                    left = (int)m.reason_count[i];
                if (!strcmp(m.reason_name[i], "arm.not_tracked"))
                    both = (int)m.reason_count[i];
                assert_null(strstr(m.reason_name[i], "arm.right."));
            }
            sodnf_status_t_decode_cleanup(&m);
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    assert_true(statuses > 0);
    assert_int_equal(left, 40);
    assert_int_equal(both, 40);
    assert_int_equal(zeros, 0);
    /* one arm read by choice: no such line */
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s --side right 2>%s", out, bin, in, out, said);
    assert_int_equal(run(cmd), 0);
    assert_null(strstr(slurp(said), "counts arms not read"));
}

/* What a person at the robot reads: the first marker switching auto
 * segmentation to markers, and each marked demonstration that gave no
 * answer, with why (a START while one was open; one too short). */
static void test_dropped_demonstrations_said(void **state)
{
    (void)state;
    char bin[256], cmd[2048], in[200], out[200], said[200];
    tool("sodnfd", bin, sizeof bin);
    snprintf(in, sizeof in, "%s/drops.lcmlog", dir);
    snprintf(out, sizeof out, "%s/drops_out.lcmlog", dir);
    snprintf(said, sizeof said, "%s/drops.txt", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(in, "w");
    assert_non_null(log);
    int64_t t = 1000000;
    sodnf_joints_frame_t f;
    const char *labels[] = {"first", "second", "short"};
    int frames[] = {10, 30, 3};
    for (int k = 0; k < 3; k++) {
        log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_START, labels[k]);
        for (int i = 0; i < frames[k]; i++, t += 33333) {
            good_frame(&f, t, 0.1 * i + k);
            log_frame(log, SODNF_MSG_CH_SKELETON, &f);
        }
        if (k > 0) /* the first one is still open when the second START comes */
            log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_END, "");
        t += 500000;
    }
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s --log_demos on 2>%s", out, bin, in, out, said);
    assert_int_equal(run(cmd), 0);
    const char *txt = slurp(said);
    const char *sw = strstr(txt, "the first marker: demonstrations are cut by START and END markers");
    const char *open_ = strstr(txt, "a demonstration dropped, nothing presented: a START came while it was open");
    const char *shrt = strstr(txt, "a demonstration dropped, nothing presented: too short");
    const char *demo = strstr(txt, "demo 0 second");
    assert_non_null(sw);
    assert_non_null(open_);
    assert_non_null(shrt);
    assert_non_null(demo);
    assert_true(sw < open_ && open_ < demo && demo < shrt); /* in the order they happened */
    /* without the demonstration lines (a replay's default) nothing is said */
    snprintf(cmd, sizeof cmd, "rm -f %s; %s --replay %s --out %s 2>%s", out, bin, in, out, said);
    assert_int_equal(run(cmd), 0);
    assert_null(strstr(slurp(said), "a demonstration dropped"));
}

static void test_refuses_bad_checkpoint_without_touching_it(void **state)
{
    (void)state;
    char bin[256], cmd[2048], ck[200], out[200], before[200];
    tool("sodnfd", bin, sizeof bin);
    snprintf(ck, sizeof ck, "%s/bad.ck", dir);
    snprintf(out, sizeof out, "%s/o.lcmlog", dir);
    snprintf(before, sizeof before, "%s/bad.ck.orig", dir);
    FILE *f = fopen(ck, "w");
    fprintf(f, "SODNFCK this is not a checkpoint at all, just some bytes to be refused ..........\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "cp %s %s", ck, before);
    assert_int_equal(run(cmd), 0);
    char said[240];
    snprintf(said, sizeof said, "%s/said.txt", dir);
    /* a failure (1), not a wrong command line (2); the advice fits a
     * damaged file, and "resumed" is never said */
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --checkpoint %s 2>%s", bin, logp, out, ck, said);
    assert_int_equal(run(cmd), 1);
    assert_true(same_file(ck, before));
    assert_non_null(strstr(slurp(said), "it is damaged and left as it is; --fresh starts learning anew"));
    assert_null(strstr(slurp(said), "resumed"));
    /* a good checkpoint that cannot be opened for a resource reason (too
     * few file descriptors: the smallest limit at which the daemon gets as
     * far as its checkpoint) is refused without "--fresh" */
    char good[240];
    snprintf(good, sizeof good, "%s/good.ck", dir);
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --checkpoint %s 2>/dev/null", bin, logp, out, good);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd,
             "for n in 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do (ulimit -n $n; exec %s --replay %s --out %s.x "
             "--checkpoint %s) 2>%s; rc=$?; grep -q 'refusing checkpoint' %s && exit $rc; done; exit 99",
             bin, logp, out, good, said, said);
    assert_int_equal(run(cmd), 1);
    char *t = slurp(said);
    if (!strstr(t, "a resource limit (open files, memory), not a bad checkpoint") || strstr(t, "--fresh"))
        fail_msg("advice for EMFILE: %s", t);
    /* --fresh starts anew and replaces it */
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --checkpoint %s --fresh 2>/dev/null", bin, logp, out, ck);
    assert_int_equal(run(cmd), 0);
    assert_false(same_file(ck, before));
    /* bad config values and keys are errors naming the key */
    snprintf(cmd, sizeof cmd, "%s --k_bp -1 --print-config 2>&1 | grep -q k_bp", bin);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --bogus 1 2>/dev/null", bin);
    assert_int_equal(run(cmd), 2);
    /* a speed at which the replay would never end */
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --speed 1e-300 2>&1 | grep -q 'below 0.001'", bin, logp, out);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --speed 1e-300 2>/dev/null", bin, logp, out);
    assert_int_equal(run(cmd), 2);
    snprintf(cmd, sizeof cmd, "%s --print-config | grep -q '^n_som = 2048$'", bin);
    assert_int_equal(run(cmd), 0);
    /* the example config that make install ships is valid */
    snprintf(cmd, sizeof cmd, "%s --config dist/sodnfd.conf --print-config | grep -q '^checkpoint_every = 10$'", bin);
    assert_int_equal(run(cmd), 0);
}

/* Separate processes over UDP multicast, inside a private network namespace
 * (loopback only): lcm-logplayer -> sodnfd -> sodnf-log. */
static void test_multicast_end_to_end(void **state)
{
    (void)state;
    if (run("unshare -n true 2>/dev/null") != 0)
        fail_msg("cannot create a network namespace (unshare -n): run the tests as root");
    char bin[256], logbin[256], cmd[4096], csv[200];
    tool("sodnfd", bin, sizeof bin);
    tool("sodnf-log", logbin, sizeof logbin);
    snprintf(csv, sizeof csv, "%s/udpm.csv", dir);
    const char *url = "udpm://239.255.76.67:7667?ttl=0";
    /* the time the programs are given to start and to finish: a second
     * natively; an emulated target (make cross-test) runs tens of times
     * slower and says so in SODNF_TEST_SLOW (the factor) */
    double k = test_slow();
    snprintf(cmd, sizeof cmd,
             "unshare -n sh -c '"
             "{ ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3; "
             "%s -u \"%s\" --checkpoint %s/live.ck --checkpoint_every 3 2>%s/d.err & D=$!; "
             "%s -u \"%s\" --centroids %s 2>%s/l.err & L=$!; "
             "sleep %.1f; lcm-logplayer -s %.1f -l \"%s\" %s >/dev/null 2>&1; sleep %.1f; "
             "kill -INT $D; wait $D; D_RC=$?; kill -TERM $L; wait $L; exit $D_RC'",
             bin, url, dir, dir, logbin, url, csv, dir, k, 20 / k, url, logp, 0.5 * k);
    assert_int_equal(run(cmd), 0);
    /* Ctrl-C says what it kept: where, how much, and how old the
     * checkpoint before it was */
    char errp[240], want[400];
    snprintf(errp, sizeof errp, "%s/d.err", dir);
    char *said = slurp(errp);
    snprintf(want, sizeof want, "checkpoint written to %s/live.ck (%d presentations; the one before was written ", dir,
             ndemos);
    if (!strstr(said, "sodnfd: stopping on SIGINT") || !strstr(said, want) || !strstr(said, " s ago, at "))
        fail_msg("on SIGINT the daemon said '%s' (want '%s')", said, want);
    FILE *f = fopen(csv, "r");
    assert_non_null(f);
    char line[1024];
    int rows = 0, header = 0, config = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            config |= strstr(line, "n_som = 2048") != NULL;
        else if (!header)
            header = 1;
        else
            rows++;
    }
    fclose(f);
    assert_true(config);
    assert_int_equal(rows, ndemos);
}

/* Input lost under load is counted: with the daemon stopped (SIGSTOP)
 * while a recording is played fast, the kernel drops what overflows the
 * socket's buffer, and the daemon says how much (LCM 1.3.1 would not). */
static void test_udp_drops_counted(void **state)
{
    (void)state;
    if (run("unshare -n true 2>/dev/null") != 0)
        fail_msg("cannot create a network namespace (unshare -n): run the tests as root");
    char bin[256], cmd[4096], errp[200];
    tool("sodnfd", bin, sizeof bin);
    snprintf(errp, sizeof errp, "%s/drops.err", dir);
    double k = test_slow();
    snprintf(cmd, sizeof cmd,
             "unshare -n sh -c '{ ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3; "
             "%s -u \"udpm://239.255.76.67:7667?ttl=0\" 2>%s & D=$!; sleep %.1f; kill -STOP $D; "
             "lcm-logplayer -s 100 -l \"udpm://239.255.76.67:7667?ttl=0\" %s >/dev/null 2>&1; kill -CONT $D; "
             "sleep %.1f; kill -INT $D; wait $D'",
             bin, errp, k, logp, k);
    assert_int_equal(run(cmd), 0);
    char *t = slurp(errp);
    long dropped = 0;
    const char *p = t ? strstr(t, "lcm.udp_dropped ") : NULL;
    if (!p || sscanf(p, "lcm.udp_dropped %ld", &dropped) != 1 || dropped <= 0 ||
        !strstr(t, "datagrams dropped by the kernel before LCM read them"))
        fail_msg("no drops reported: '%s'", t ? t : "");
}

/* sodnf-mark around a stretch of an unmarked live stream: one
 * demonstration, one centroid; cancel takes the next one back. Separate
 * processes over UDP multicast in a private network namespace. */
static void test_mark_live(void **state)
{
    (void)state;
    if (run("unshare -n true 2>/dev/null") != 0)
        fail_msg("cannot create a network namespace (unshare -n): run the tests as root");
    char d[256], lg[256], mk[256], imp[256], cmd[8192], lp[200], csv[200], errp[200];
    tool("sodnfd", d, sizeof d);
    tool("sodnf-log", lg, sizeof lg);
    tool("sodnf-mark", mk, sizeof mk);
    tool("sodnf-import", imp, sizeof imp);
    snprintf(lp, sizeof lp, "%s/unmarked.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/marked.csv", dir);
    snprintf(errp, sizeof errp, "%s/mark.err", dir);
    snprintf(cmd, sizeof cmd, "%s kard tests/fixtures/kard/a15_s01_e01_realworld.txt --no-markers --out %s 2>/dev/null",
             imp, lp);
    assert_int_equal(run(cmd), 0);
    double k = test_slow();
    snprintf(cmd, sizeof cmd,
             "unshare -n sh -c '{ ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3; "
             "U=\"udpm://239.255.76.67:7667?ttl=0\"; export LCM_DEFAULT_URL=$U; "
             "%s 2>%s & D=$!; %s --centroids %s 2>/dev/null & L=$!; sleep %.1f; "
             "%s start phone 2>/dev/null && lcm-logplayer -s 4 -l $U %s >/dev/null 2>&1 && %s end 2>/dev/null && "
             "sleep %.1f && %s start again 2>/dev/null && lcm-logplayer -s 4 -l $U %s >/dev/null 2>&1 && "
             "%s cancel 2>/dev/null && %s end 2>/dev/null; sleep %.1f; kill -INT $D; wait $D; R=$?; "
             "kill -TERM $L; wait $L; exit $R'",
             d, errp, lg, csv, k, mk, lp, mk, 0.3 * k, mk, lp, mk, mk, 0.5 * k);
    assert_int_equal(run(cmd), 0);
    sodnf_centroids_t c;
    char err[512];
    assert_int_equal(sodnf_centroids_read(csv, &c, err, sizeof err), 0);
    assert_int_equal(c.n, 1); /* the marked stretch; the cancelled one not */
    assert_string_equal(c.label[0], "phone");
    sodnf_centroids_free(&c);
    char *t = slurp(errp);
    if (!t || !strstr(t, "segment.cancelled 1"))
        fail_msg("the daemon's counters lack the cancel: %s", t ? t : "");
}

/* Frames that never arrived are estimated from the followed body's own
 * times: 5 of a steady 30 Hz stream left out are counted as 5; a pause of
 * 10 s (nobody in view) is not counted. */
static void test_missing_frames_estimated(void **state)
{
    (void)state;
    lcm_t *lcm = lcm_create("memq://");
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 128;
    char err[512];
    sodnf_node_t *d = sodnf_node_create(&o, &p, lcm, NULL, 0, err, sizeof err);
    assert_non_null(d);
    unsigned char buf[4096];
    int64_t t = 1000000;
    for (int i = 0; i < 200; i++) {
        if (i >= 50 && i < 55) { /* five lost */
            t += 33333;
            continue;
        }
        if (i == 120)
            t += 10000000; /* a pause */
        sodnf_joints_frame_t f;
        good_frame(&f, t, 0.01 * i);
        int n = sodnf_msg_encode_frame(&f, buf, sizeof buf);
        sodnf_node_handle(d, SODNF_MSG_CH_SKELETON, buf, n);
        t += 33333;
    }
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    sodnf_node_print_counters(d, m);
    fclose(m);
    if (!strstr(text, "about 5 frames of the followed body never arrived"))
        fail_msg("counters: %s", text);
    free(text);
    sodnf_node_destroy(d);
    lcm_destroy(lcm);
}

/* A live daemon resumed from its checkpoint goes on counting where it
 * stopped, and its summary says this run's counts apart from the total
 * with the checkpoint's earlier runs: 120 frames, then 80 more. */
static void on_status_keep(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    sodnf_status_t m;
    if (sodnf_msg_decode_status(rbuf->data, (int)rbuf->data_size, &m) != SODNF_MSG_OK)
        return;
    sodnf_status_t *keep = user;
    sodnf_status_t_decode_cleanup(keep);
    *keep = m;
}

static int live_frames(const char *ck, int n, int64_t t0, char **said, sodnf_status_t *last)
{
    lcm_t *lcm = lcm_create("memq://");
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&p);
    p.eng.n_som = 128;
    snprintf(o.checkpoint, sizeof o.checkpoint, "%s", ck);
    char err[512];
    sodnf_node_t *d = sodnf_node_create(&o, &p, lcm, NULL, 0, err, sizeof err);
    assert_non_null(d);
    int resumed = 0;
    assert_int_equal(sodnf_node_resume(d, 0, &resumed, err, sizeof err), 0);
    unsigned char buf[4096];
    for (int i = 0; i < n; i++) {
        sodnf_joints_frame_t f;
        good_frame(&f, t0 + (int64_t)i * 33333, 0.01 * i);
        int len = sodnf_msg_encode_frame(&f, buf, sizeof buf);
        sodnf_node_handle(d, SODNF_MSG_CH_SKELETON, buf, len);
    }
    size_t len = 0;
    FILE *m = open_memstream(said, &len);
    sodnf_node_print_counters(d, m);
    fclose(m);
    lcm_subscribe(lcm, SODNF_MSG_CH_STATUS, on_status_keep, last);
    assert_int_equal(sodnf_node_finish(d, 1), 0);
    while (lcm_handle_timeout(lcm, 0) > 0)
        ;
    sodnf_node_destroy(d);
    lcm_destroy(lcm);
    return resumed;
}

static void test_resumed_counts_this_run_apart(void **state)
{
    (void)state;
    char ck[200];
    snprintf(ck, sizeof ck, "%s/counts.ck", dir);
    unlink(ck);
    char *a = NULL, *b = NULL;
    /* the last status message too: totals, and this run's own */
    sodnf_status_t sa, sb;
    memset(&sa, 0, sizeof sa);
    memset(&sb, 0, sizeof sb);
    assert_int_equal(live_frames(ck, 120, 1000000, &a, &sa), 0);
    if (!strstr(a, "sodnfd: frames 120 (") || strstr(a, "this run"))
        fail_msg("a first run says its counts once: %s", a);
    assert_int_equal(sa.frames_received, 120);
    assert_int_equal(sa.run_frames_received, 120);
    assert_int_equal(sa.run_checkpoints, sa.checkpoints);
    assert_true(sa.checkpoints >= 1);
    assert_int_equal(live_frames(ck, 80, 60000000, &b, &sb), 1);
    if (!strstr(b, "sodnfd: this run: frames 80 (") || !strstr(b, "earlier runs: frames 200 ("))
        fail_msg("a resumed run says this run's and the total: %s", b);
    assert_int_equal(sb.frames_received, 200);
    assert_int_equal(sb.run_frames_received, 80);
    assert_int_equal(sb.run_checkpoints, sb.checkpoints - sa.checkpoints);
    assert_int_equal(sb.run_published, sb.published - sa.published);
    sodnf_status_t_decode_cleanup(&sa);
    sodnf_status_t_decode_cleanup(&sb);
    free(a);
    free(b);
}

/* Partial reads while a demonstration is open (predict_every): published,
 * in the logger's table, identical in two replays, and learning is the
 * same with them on or off (the same centroid rows). Each prediction is of
 * the demonstration whose centroid comes next, from its start. */
static void test_predictions_learn_nothing(void **state)
{
    (void)state;
    char bin[256], logbin[256], cmd[4096], o[3][200], c[3][200], pr[200];
    tool("sodnfd", bin, sizeof bin);
    tool("sodnf-log", logbin, sizeof logbin);
    static const char *opt[3] = {"", "", "--predict_every 0"};
    snprintf(pr, sizeof pr, "%s/p.pred", dir);
    for (int k = 0; k < 3; k++) {
        snprintf(o[k], sizeof o[k], "%s/p%d.lcmlog", dir, k);
        snprintf(c[k], sizeof c[k], "%s/p%d.csv", dir, k);
        snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --seed 4 %s 2>/dev/null && %s --replay %s --centroids %s%s%s "
                                  "2>/dev/null",
                 bin, logp, o[k], opt[k], logbin, o[k], c[k], k == 0 ? " --predictions " : "", k == 0 ? pr : "");
        assert_int_equal(run(cmd), 0);
    }
    assert_true(same_file(o[0], o[1]));
    snprintf(cmd, sizeof cmd, "cmp -s <(grep -v '^#' %s) <(grep -v '^#' %s)", c[0], c[2]);
    char bash[4200];
    snprintf(bash, sizeof bash, "bash -c \"%s\"", cmd);
    assert_int_equal(run(bash), 0);
    /* the table: rows of demonstrations under way, elapsed within them */
    FILE *f = fopen(pr, "r");
    assert_non_null(f);
    char line[512];
    int rows = 0, header = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        if (!header++) {
            assert_string_equal(line, "utime,demo_index,start_utime,elapsed,place,confidence,runner_up,"
                                      "runner_up_confidence,share\n");
            continue;
        }
        long long ut, di, st;
        double el, conf, share;
        int place;
        assert_int_equal(sscanf(line, "%lld,%lld,%lld,%lf,%d,%lf", &ut, &di, &st, &el, &place, &conf), 6);
        share = atof(strrchr(line, ',') + 1);
        assert_true(di >= 0 && di < 40);
        assert_true(place >= 0);
        assert_true(el > 0 && el < 5);
        assert_float_equal(el, (ut - st) * 1e-6, 1e-5);
        assert_true(conf >= -1 && conf <= 1);
        assert_true(share > 0 && share <= 1);
        rows++;
    }
    fclose(f);
    assert_true(rows > 40); /* several per demonstration once places exist */
    /* none with predict_every 0 */
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s --predictions %s.0 2>/dev/null && test $(grep -vc '^#' %s.0) -eq 1",
             logbin, o[2], c[2], pr, pr);
    assert_int_equal(run(cmd), 0);
}

/* An older daemon's status (no run_* fields) still decodes: its config
 * for the logger's tables, its totals as its run's. */
static void test_old_status_decodes(void **state)
{
    (void)state;
    sodnf_status_v1_t v;
    memset(&v, 0, sizeof v);
    for (int i = 0; i < 32; i++)
        v.reason_name[i] = (char *)"";
    v.reason_name[0] = (char *)"arm.not_tracked";
    v.reason_count[0] = 7;
    v.num_reasons = 1;
    v.frames_received = 500;
    v.presentations = 12;
    v.published = 40;
    v.checkpoints = 3;
    v.seed = 9;
    v.config = (char *)"n_som = 64";
    static unsigned char buf[8192];
    int n = sodnf_status_v1_t_encode(buf, 0, sizeof buf, &v);
    assert_true(n > 0);
    sodnf_status_t m;
    assert_int_equal(sodnf_msg_decode_status(buf, n, &m), SODNF_MSG_OK);
    assert_int_equal(m.frames_received, 500);
    assert_int_equal(m.run_frames_received, 500);
    assert_int_equal(m.run_presentations, 12);
    assert_int_equal(m.run_published, 40);
    assert_int_equal(m.run_checkpoints, 3);
    assert_int_equal(m.seed, 9);
    assert_string_equal(m.config, "n_som = 64");
    assert_string_equal(m.reason_name[0], "arm.not_tracked");
    assert_int_equal(m.reason_count[0], 7);
    sodnf_status_t_decode_cleanup(&m);
    /* cut short: refused, not read past its end */
    assert_int_equal(sodnf_msg_decode_status(buf, n - 3, &m), SODNF_MSG_BAD_DECODE);
}

/* The parameter tables of docs/parameters.md are the users' reference:
 * every key. */
static void test_readme_lists_every_key(void **state)
{
    (void)state;
    FILE *f = fopen("docs/parameters.md", "r");
    if (!f)
        fail_msg("cannot open docs/parameters.md (run from the repository root)");
    static char text[1 << 18];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = 0;
    fclose(f);
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    sodnf_pipeline_params_default(&p);
    sodnf_config_group_t g[SODNF_NODE_GROUPS];
    sodnf_node_config_groups(&o, &p, g);
    for (int k = 0; k < SODNF_NODE_GROUPS; k++)
        for (size_t i = 0; i < g[k].nkeys; i++) {
            char needle[80];
            snprintf(needle, sizeof needle, "| `%s` |", g[k].keys[i].name);
            if (!strstr(text, needle))
                fail_msg("docs/parameters.md does not list %s", g[k].keys[i].name);
        }
}

/* One centroid message into a log (the logger's input in these tests). */
static void log_centroid(lcm_eventlog_t *log, int64_t utime, int64_t index, const char *label)
{
    static unsigned char buf[4096];
    sodnf_centroid_t c = {utime, index, (char *)label, 64, 1, 10.0, 10.0, 5, 1, 3.0, -1, 0.5, NAN, NAN, 1, 0};
    int n = sodnf_centroid_t_encode(buf, 0, sizeof buf, &c);
    assert_true(n > 0);
    assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_CENTROID, utime, buf, n), 0);
}

/* Control characters from messages (a forged status's config, a label)
 * and from file names never reach a table cell or the terminal: no CR,
 * LF or ESC inside a row, no extra row, no escape sequence on stderr. */
static void test_control_characters_cleaned(void **state)
{
    (void)state;
    char lp[200], csv[200], bin[256], cmd[2048], errp[200];
    snprintf(lp, sizeof lp, "%s/ctl.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/ctl.csv", dir);
    snprintf(errp, sizeof errp, "%s/ctl.err", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(lp, "w");
    assert_non_null(log);
    static unsigned char buf[8192];
    sodnf_status_t st;
    memset(&st, 0, sizeof st);
    for (int i = 0; i < 32; i++)
        st.reason_name[i] = (char *)"";
    st.utime = 1;
    st.config = (char *)"n_som = 64\r7,8,forged,1,1.0,1.0,1,1.0,64,-1,,\n\x1b[2Jseed = 1";
    int n = sodnf_status_t_encode(buf, 0, sizeof buf, &st);
    assert_true(n > 0);
    assert_int_equal(sodnf_msg_log_write(log, SODNF_MSG_CH_STATUS, 1, buf, n), 0);
    log_centroid(log, 2, 0, "a\r\nb,\x1b[31mc");
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s --follow > %s.out 2> %s", tool("sodnf-log", bin, sizeof bin),
             lp, csv, csv, errp);
    assert_int_equal(run(cmd), 0);
    FILE *f = fopen(csv, "rb");
    assert_non_null(f);
    int ch, rows = 0, bad = 0, at_start = 1, comment = 0;
    while ((ch = fgetc(f)) != EOF) {
        if (at_start)
            comment = ch == '#';
        at_start = ch == '\n';
        if (ch == '\n')
            rows += !comment;
        else if (ch < 0x20 || ch == 0x7f)
            bad++;
    }
    fclose(f);
    assert_int_equal(bad, 0);
    assert_int_equal(rows, 2); /* the header and the one centroid: no forged row */
    char *t = slurp(csv);
    assert_non_null(strstr(t, "\"a??b,?[31mc\""));
    /* the terminal: the --follow line and a file name with ESC in an error */
    snprintf(cmd, sizeof cmd, "%s --replay '%s/no\033[2Jsuch' --centroids %s/x.csv 2>> %s; cat %s.out >> %s",
             bin, dir, dir, errp, csv, errp);
    run(cmd);
    f = fopen(errp, "rb");
    assert_non_null(f);
    bad = 0;
    while ((ch = fgetc(f)) != EOF)
        bad += (ch < 0x20 && ch != '\n' && ch != '\t') || ch == 0x7f;
    fclose(f);
    if (bad)
        fail_msg("%d control characters reached the terminal: %s", bad, slurp(errp));
    assert_non_null(strstr(slurp(errp), "no?[2Jsuch"));
}

/* The logger counts centroids that never arrived (a jump in the indices)
 * and leaves out, counted, those of a second daemon on the same group (an
 * index going back); it then fails, keeping the first run's table. */
static void test_logger_gaps_and_two_daemons(void **state)
{
    (void)state;
    char lp[200], csv[200], errp[200], bin[256], cmd[1024];
    snprintf(lp, sizeof lp, "%s/two.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/two.csv", dir);
    snprintf(errp, sizeof errp, "%s/two.err", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(lp, "w");
    assert_non_null(log);
    static const int idx[] = {0, 1, 2, 5, 6, 3, 4, 7};
    for (int i = 0; i < 8; i++)
        log_centroid(log, 1000 + i, idx[i], "a");
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s 2> %s", tool("sodnf-log", bin, sizeof bin), lp, csv, errp);
    assert_int_equal(run(cmd), 1);
    char *t = slurp(errp);
    if (!strstr(t, "2 centroids never arrived") || !strstr(t, "2 centroids of another run left out (the first #3 "
                                                                 "after #6)"))
        fail_msg("the logger said '%s'", t);
    sodnf_centroids_t c;
    char err[512];
    assert_int_equal(sodnf_centroids_read(csv, &c, err, sizeof err), 0);
    assert_int_equal(c.n, 6); /* 0 1 2 5 6 7 */
    assert_int_equal(c.demo_index[5], 7);
    sodnf_centroids_free(&c);
}

/* A forged message with a negative string length on the logger's
 * channels: counted as undecodable, not a crash (LCM 1.3.1's decoder
 * would ask malloc for 2^64 bytes). */
static void test_logger_survives_forged_strings(void **state)
{
    (void)state;
    char logp[200], csv[200], bin[256], cmd[1024];
    snprintf(logp, sizeof logp, "%s/forged.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/forged.csv", dir);
    lcm_eventlog_t *log = lcm_eventlog_create(logp, "w");
    unsigned char b[64] = {0};
    int64_t h = __sodnf_centroid_t_get_hash();
    for (int i = 0; i < 8; i++)
        b[i] = (unsigned char)((uint64_t)h >> (56 - 8 * i));
    b[24] = 0xff; /* string length -2 */
    b[25] = 0xff;
    b[26] = 0xff;
    b[27] = 0xfe;
    sodnf_msg_log_write(log, SODNF_MSG_CH_CENTROID, 1, b, sizeof b);
    sodnf_msg_log_write(log, SODNF_MSG_CH_STATUS, 2, b, sizeof b);
    lcm_eventlog_destroy(log);
    snprintf(cmd, sizeof cmd, "%s --replay %s --centroids %s 2>&1 | grep -q '0 centroids.*2 undecodable'",
             tool("sodnf-log", bin, sizeof bin), logp, csv);
    assert_int_equal(run(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_readme_lists_every_key),
        cmocka_unit_test(test_logger_survives_forged_strings),
        cmocka_unit_test(test_control_characters_cleaned),
        cmocka_unit_test(test_logger_gaps_and_two_daemons),
        cmocka_unit_test(test_bad_messages_counted_daemon_keeps_running),
        cmocka_unit_test(test_field_rate_limited_live),
        cmocka_unit_test(test_replay_deterministic_and_logged),
        cmocka_unit_test(test_places_published_and_logged),
        cmocka_unit_test(test_adapt0_recognises_without_learning),
        cmocka_unit_test(test_old_centroid_log_reads),
        cmocka_unit_test(test_places_decoder_refuses_hostile),
        cmocka_unit_test(test_sigkill_resume_matches_uninterrupted),
        cmocka_unit_test(test_refuses_bad_checkpoint_without_touching_it),
        cmocka_unit_test(test_old_checkpoint_resume_other),
        cmocka_unit_test(test_one_arm_release_checkpoint),
        cmocka_unit_test(test_one_arm_out_of_view),
        cmocka_unit_test(test_dropped_demonstrations_said),
        cmocka_unit_test(test_multicast_end_to_end),
        cmocka_unit_test(test_udp_drops_counted),
        cmocka_unit_test(test_mark_live),
        cmocka_unit_test(test_missing_frames_estimated),
        cmocka_unit_test(test_resumed_counts_this_run_apart),
        cmocka_unit_test(test_old_status_decodes),
        cmocka_unit_test(test_predictions_learn_nothing),
    };
    return cmocka_run_group_tests_name("sodnfd", tests, setup, teardown);
}
