/* sodnf-import on fixtures cut from the real files, checked frame by
 * frame, and end to end through the daemon. */
#include "testutil.h"

#include <sys/wait.h>

#include "toolutil.h"

TMPDIR_FIXTURE

#define run run_status

typedef struct {
    int nframes, nstart, nend;
    sodnf_joints_frame_t frames[600];
    char labels[16][64];
} log_t;

static void read_log(const char *path, log_t *L)
{
    memset(L, 0, sizeof *L);
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        if (!strcmp(ev->channel, SODNF_MSG_CH_SKELETON)) {
            assert_true(L->nframes < 600);
            assert_int_equal(sodnf_msg_decode_frame(ev->data, ev->datalen, &L->frames[L->nframes]), SODNF_MSG_OK);
            L->nframes++;
        } else {
            int64_t ut, body;
            int e;
            char label[64];
            assert_int_equal(sodnf_msg_decode_marker(ev->data, ev->datalen, &ut, &body, &e, label, sizeof label), SODNF_MSG_OK);
            if (e == SODNF_SEGMENT_MARK_START)
                snprintf(L->labels[L->nstart++ % 16], 64, "%s", label);
            else
                L->nend++;
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
}

/* MSR rows (1-based, the data README's reading) -> Kinect v1 joint names */
static const char *msr_rows[20] = {"ShoulderLeft", "ShoulderRight", "ShoulderCenter", "Spine", "HipLeft",
                                   "HipRight", "HipCenter", "ElbowLeft", "ElbowRight", "WristLeft",
                                   "WristRight", "HandLeft", "HandRight", "KneeLeft", "KneeRight",
                                   "AnkleLeft", "AnkleRight", "FootLeft", "FootRight", "Head"};

static void test_msr_frame_by_frame(void **state)
{
    (void)state;
    char bin[256], out[128], cmd[1024], err[128];
    snprintf(out, sizeof out, "%s/msr.lcmlog", dir);
    snprintf(err, sizeof err, "%s/err.txt", dir);
    snprintf(cmd, sizeof cmd, "%s msr tests/fixtures/msr --out %s 2> %s", tool("sodnf-import", bin, sizeof bin), out, err);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 3); /* one demonstration per file */
    assert_int_equal(L.nend, 3);
    /* file order: a01_s01_e01, a12_s05_e01, a13_s09_e02 */
    assert_string_equal(L.labels[0], "a01");
    assert_string_equal(L.labels[1], "a12");
    assert_string_equal(L.labels[2], "a13");
    assert_int_equal(L.nframes, 30 + 16 + 10);
    const sodnf_joint_set_t *v1 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V1);
    FILE *f = fopen("tests/fixtures/msr/a01_s01_e01_skeleton3D.txt", "r");
    for (int fi = 0; fi < 30; fi++) {
        sodnf_joints_frame_t *fr = &L.frames[fi];
        assert_int_equal(fr->joint_set, SODNF_JOINT_SET_KINECT_V1);
        assert_int_equal(fr->num_joints, 20);
        assert_close((fr->utime - L.frames[0].utime) * 1e-6, fi / 15.0, 1e-6); /* 15 fps */
        for (int r = 0; r < 20; r++) {
            double x, y, z, c;
            assert_int_equal(fscanf(f, "%lf %lf %lf %lf", &x, &y, &z, &c), 4);
            int j = sodnf_joints_find(v1, msr_rows[r]);
            assert_close(fr->position[j][0], x, 1e-6);
            assert_close(fr->position[j][1], y, 1e-6);
            assert_close(fr->position[j][2], z, 1e-6);
            assert_int_equal(fr->state[j], c > 0 ? SODNF_JOINT_TRACKED : SODNF_JOINT_INFERRED);
        }
    }
    fclose(f);
    /* the all-zero file: every joint not tracked, and reported */
    for (int fi = 46; fi < 56; fi++)
        for (int j = 0; j < 20; j++)
            assert_int_equal(L.frames[fi].state[j], SODNF_JOINT_NOT_TRACKED);
    char buf[4096];
    f = fopen(err, "r");
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    assert_non_null(strstr(buf, "10 all-zero frames"));
}

static void test_utkinect_segments(void **state)
{
    (void)state;
    char bin[256], out[128], cmd[1024], err[128];
    snprintf(out, sizeof out, "%s/utk.lcmlog", dir);
    snprintf(err, sizeof err, "%s/err.txt", dir);
    snprintf(cmd, sizeof cmd, "%s utkinect tests/fixtures/utkinect --out %s 2> %s",
             tool("sodnf-import", bin, sizeof bin), out, err);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 2); /* walk and sitDown; standUp past the cut, pickUp NaN */
    assert_string_equal(L.labels[0], "walk");
    assert_string_equal(L.labels[1], "sitDown");
    /* the fixture's rows with ids in the segments, repeats dropped */
    FILE *f = fopen("tests/fixtures/utkinect/joints_s01_e01.txt", "r");
    long prev = -1, first[2] = {252, 572}, last[2] = {390, 686};
    int seg_rows[2] = {0, 0}, dups = 0;
    char line[4096];
    int fi = 0;
    while (fgets(line, sizeof line, f)) {
        char *p = line, *q;
        long id = strtol(p, &q, 10);
        if (id <= prev) {
            dups++;
            continue;
        }
        prev = id;
        for (int s = 0; s < 2; s++)
            if (id >= first[s] && id <= last[s]) {
                seg_rows[s]++;
                sodnf_joints_frame_t *fr = &L.frames[fi++];
                for (int j = 0; j < 20; j++)
                    for (int c = 0; c < 3; c++) {
                        double v = strtod(q, &q);
                        assert_close(fr->position[j][c], v, 1e-6);
                    }
                assert_int_equal(fr->state[11], SODNF_JOINT_TRACKED);
            }
    }
    fclose(f);
    assert_true(dups > 0);
    assert_int_equal(L.nframes, seg_rows[0] + seg_rows[1]);
    /* time from the frame ids at 30 fps */
    assert_close((L.frames[1].utime - L.frames[0].utime) * 1e-6, 0, 0.2);
    f = fopen(err, "r");
    size_t n = fread(line, 1, sizeof line - 1, f);
    line[n] = 0;
    fclose(f);
    assert_non_null(strstr(line, "pickUp: no frames in the label file (NaN): skipped"));
    assert_non_null(strstr(line, "standUp: frames 704..752 not in the recording: skipped"));
    assert_non_null(strstr(line, "repeated frame ids dropped"));
    /* --no-markers: the whole recording, no markers */
    snprintf(cmd, sizeof cmd, "%s utkinect tests/fixtures/utkinect --no-markers --out %s 2>/dev/null",
             tool("sodnf-import", bin, sizeof bin), out);
    assert_int_equal(run(cmd), 0);
    read_log(out, &L);
    assert_int_equal(L.nstart, 0);
    assert_int_equal(L.nframes, 177 - dups);
}

static void test_generic_csv(void **state)
{
    (void)state;
    char bin[256], in[128], out[128], cmd[1024];
    snprintf(in, sizeof in, "%s/g.csv", dir);
    snprintf(out, sizeof out, "%s/g.lcmlog", dir);
    FILE *f = fopen(in, "w");
    fprintf(f, "# a lab's own recording\ntime,label,SpineMid_x,SpineMid_y,SpineMid_z,ElbowRight_x,ElbowRight_y,ElbowRight_z\n");
    for (int i = 0; i < 12; i++)
        fprintf(f, "%.3f,%s,0.1,0.2,2.0,%s,0.1,2.1\n", i / 30.0, i < 6 ? "reach" : "", i == 3 ? "" : "0.3");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s 2>/dev/null", tool("sodnf-import", bin, sizeof bin), in, out);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 1);
    assert_string_equal(L.labels[0], "reach");
    assert_int_equal(L.nframes, 12);
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int e = sodnf_joints_find(v2, "ElbowRight"), h = sodnf_joints_find(v2, "Head");
    assert_int_equal(L.frames[0].joint_set, SODNF_JOINT_SET_KINECT_V2);
    assert_close(L.frames[0].position[e][0], 0.3, 1e-6);
    assert_int_equal(L.frames[3].state[e], SODNF_JOINT_NOT_TRACKED); /* empty field: missing */
    assert_int_equal(L.frames[0].state[h], SODNF_JOINT_NOT_TRACKED); /* not in the file */
    /* malformed files are refused with the line */
    f = fopen(in, "w");
    fprintf(f, "time,label,Nose_x\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s 2>/dev/null", bin, in, out);
    assert_int_equal(run(cmd), 1);
}

static void test_end_to_end_one_centroid_per_sequence(void **state)
{
    (void)state;
    char imp[256], d[256], lg[256], out[128], o2[128], csv[128], cmd[2048];
    snprintf(out, sizeof out, "%s/e.lcmlog", dir);
    snprintf(o2, sizeof o2, "%s/e.out", dir);
    snprintf(csv, sizeof csv, "%s/e.csv", dir);
    snprintf(cmd, sizeof cmd, "%s msr tests/fixtures/msr --out %s 2>/dev/null && %s --replay %s --out %s 2>/dev/null && "
                              "%s --replay %s --centroids %s 2>/dev/null",
             tool("sodnf-import", imp, sizeof imp), out, tool("sodnfd", d, sizeof d), out, o2,
             tool("sodnf-log", lg, sizeof lg), o2, csv);
    assert_int_equal(run(cmd), 0);
    FILE *f = fopen(csv, "r");
    char line[512];
    int rows = 0;
    char labels[8][16];
    while (fgets(line, sizeof line, f))
        if (line[0] != '#' && strncmp(line, "demo_index", 10) != 0)
            sscanf(line, "%*d,%*[^,],%15[^,]", labels[rows++ % 8]);
    fclose(f);
    /* the all-zero sequence has no usable frame: it yields no centroid */
    assert_int_equal(rows, 2);
    assert_string_equal(labels[0], "a01");
    assert_string_equal(labels[1], "a12");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_msr_frame_by_frame),
        cmocka_unit_test(test_utkinect_segments),
        cmocka_unit_test(test_generic_csv),
        cmocka_unit_test(test_end_to_end_one_centroid_per_sequence),
    };
    return cmocka_run_group_tests_name("sodnf-import", tests, setup, teardown);
}
