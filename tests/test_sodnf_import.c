/* sodnf-import on fixtures cut from the real files, checked frame by
 * frame, and end to end through the daemon. */
#include "testutil.h"

#include <sys/wait.h>
#include <unistd.h>

#include "skelfmt.h"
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

/* --rest with --no-markers --truth: a marker-less stream whose rests are
 * the first and last poses held, no gaps, and whose truth file gives each
 * demonstration's own first and last frame time. */
static void test_msr_rest_stream(void **state)
{
    (void)state;
    char bin[256], out[128], truth[128], cmd[1024];
    snprintf(out, sizeof out, "%s/rest.lcmlog", dir);
    snprintf(truth, sizeof truth, "%s/rest.csv", dir);
    snprintf(cmd, sizeof cmd, "%s msr tests/fixtures/msr --no-markers --rest 1 --truth %s --out %s 2>/dev/null",
             tool("sodnf-import", bin, sizeof bin), truth, out);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart + L.nend, 0);
    int len[3] = {30, 16, 10};
    assert_int_equal(L.nframes, 30 + 16 + 10 + 3 * 2 * 15); /* 15 held frames each side at 15 fps */
    int64_t dt = (int64_t)llround(1e6 / 15);
    for (int i = 1; i < L.nframes; i++) { /* back to back: one frame interval apart, about */
        int64_t d = L.frames[i].utime - L.frames[i - 1].utime;
        if (!(d >= dt - 2 && d <= dt + 2))
            fail_msg("frame %d: %lld us after the one before", i, (long long)d);
    }
    FILE *f = fopen(truth, "r");
    assert_non_null(f);
    char line[256];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "label,start_utime,end_utime\n");
    int at = 0;
    const char *labels[3] = {"a01", "a12", "a13"};
    for (int k = 0; k < 3; k++) {
        char lab[32];
        long long t0, t1;
        assert_non_null(fgets(line, sizeof line, f));
        assert_int_equal(sscanf(line, "%31[^,],%lld,%lld", lab, &t0, &t1), 3);
        assert_string_equal(lab, labels[k]);
        const sodnf_joints_frame_t *first = &L.frames[at + 15], *last = &L.frames[at + 15 + len[k] - 1];
        assert_int_equal(t0, first->utime);
        assert_int_equal(t1, last->utime);
        /* the rests hold the poses exactly */
        for (int h = 0; h < 15; h++) {
            assert_memory_equal(L.frames[at + h].position, first->position, sizeof first->position);
            assert_memory_equal(L.frames[at + 15 + len[k] + h].position, last->position, sizeof last->position);
        }
        at += len[k] + 30;
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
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
    /* --label full: the subject and repetition from the file's name */
    snprintf(cmd, sizeof cmd, "%s utkinect tests/fixtures/utkinect --label full --out %s 2>/dev/null",
             tool("sodnf-import", bin, sizeof bin), out);
    assert_int_equal(run(cmd), 0);
    read_log(out, &L);
    assert_int_equal(L.nstart, 2);
    assert_string_equal(L.labels[0], "walk_s01_e01");
    assert_string_equal(L.labels[1], "sitDown_s01_e01");
    /* --no-markers: the whole recording, no markers */
    snprintf(cmd, sizeof cmd, "%s utkinect tests/fixtures/utkinect --no-markers --out %s 2>/dev/null",
             tool("sodnf-import", bin, sizeof bin), out);
    assert_int_equal(run(cmd), 0);
    read_log(out, &L);
    assert_int_equal(L.nstart, 0);
    assert_int_equal(L.nframes, 177 - dups);
}

/* A lab's own recording as a spreadsheet writes it: a byte order mark,
 * CRLF, a quoted label with a comma, a demo column, state columns, poses
 * from known angles (the tests' own forward kinematics) in the given unit;
 * demos demonstrations of 40 frames. */
static void write_csv(const char *path, double unit, int demos, const char *drop, int bom)
{
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    if (bom)
        fputs("\xEF\xBB\xBF", f);
    fputs("# exported by a spreadsheet\r\ntime,label,demo", f);
    for (int j = 0; j < 25; j++)
        for (int a = 0; a < 3; a++) {
            char col[64];
            snprintf(col, sizeof col, "%s_%c", v2->names[j], 'x' + a);
            if (!drop || strcmp(col, drop))
                fprintf(f, ",%s", col);
        }
    fputs(",ElbowRight_state,extra\r\n", f);
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0.05, -0.1, 2.3};
    double t = 0;
    for (int d = 0; d < demos; d++) {
        for (int i = 0; i < 40; i++, t += 1.0 / 30) {
            double s2 = i / 39.0;
            double th[7] = {0.3 + 0.6 * s2 * (d % 2 ? -1 : 1), 0.25 + 0.1 * s2, 0.4, 1.0 + 0.5 * s2, 0.2, 0.3, 0.1};
            sodnf_arm_points_t p;
            pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &p);
            fprintf(f, "%.4f,\"reach, %s\",%d", t, d % 2 ? "left" : "right", d);
            for (int j = 0; j < 25; j++)
                for (int a = 0; a < 3; a++) {
                    char col[64];
                    snprintf(col, sizeof col, "%s_%c", v2->names[j], 'x' + a);
                    if (!drop || strcmp(col, drop))
                        fprintf(f, ",%.6f", p.position[j][a] * unit);
                }
            fprintf(f, ",%s,whatever\r\n", i == 5 ? "inferred" : "2");
        }
        t += 1.0;
    }
    fclose(f);
}

static void test_generic_csv(void **state)
{
    (void)state;
    char bin[256], in[128], out[128], cmd[2048];
    tool("sodnf-import", bin, sizeof bin);
    snprintf(in, sizeof in, "%s/g.csv", dir);
    snprintf(out, sizeof out, "%s/g.lcmlog", dir);
    write_csv(in, 1.0, 4, NULL, 1);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s 2>/dev/null", bin, in, out);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 4);
    assert_string_equal(L.labels[0], "reach, right");
    assert_int_equal(L.nframes, 160);
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int e = sodnf_joints_find(v2, "ElbowRight"), h = sodnf_joints_find(v2, "Head");
    /* every joint with its three coordinates is tracked (the state column
     * can say less) */
    assert_int_equal(L.frames[0].state[h], SODNF_JOINT_TRACKED);
    assert_int_equal(L.frames[0].state[e], SODNF_JOINT_TRACKED);
    assert_int_equal(L.frames[5].state[e], SODNF_JOINT_INFERRED);
    /* the same recording in millimetres, unit decided from the arm */
    char mm[128], out2[128];
    snprintf(mm, sizeof mm, "%s/mm.csv", dir);
    snprintf(out2, sizeof out2, "%s/mm.lcmlog", dir);
    write_csv(mm, 1000.0, 4, NULL, 0);
    /* (the whole report to a file first: grep -q would close the pipe early) */
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s > %s.txt 2>&1 && grep -q 'unit mm' %s.txt", bin, mm, out2, out2, out2);
    assert_int_equal(run(cmd), 0);
    static log_t M;
    read_log(out2, &M);
    assert_int_equal(M.nframes, 160);
    assert_close(M.frames[7].position[e][1], L.frames[7].position[e][1], 1e-6);
    /* imported, replayed through the daemon: frames accepted, one centroid
     * per demonstration, the angles recovered */
    char d[256], lg[256], o2[128], c2[128], ang[128];
    snprintf(o2, sizeof o2, "%s/g.out", dir);
    snprintf(c2, sizeof c2, "%s/g_c.csv", dir);
    snprintf(ang, sizeof ang, "%s/g_a.csv", dir);
    snprintf(cmd, sizeof cmd, "%s --replay %s --out %s 2> %s/g.err && %s --replay %s --centroids %s 2>/dev/null",
             tool("sodnfd", d, sizeof d), out, o2, dir, tool("sodnf-log", lg, sizeof lg), o2, c2);
    assert_int_equal(run(cmd), 0);
    char errp[160];
    snprintf(errp, sizeof errp, "%s/g.err", dir);
    char *t = slurp(errp);
    long frames = -1, accepted = -1;
    const char *fp = strstr(t, "frames ");
    assert_non_null(fp);
    assert_int_equal(sscanf(fp, "frames %ld (accepted %ld", &frames, &accepted), 2);
    assert_int_equal(frames, 160);
    assert_true(accepted >= 159); /* >= 99 % */
    t = slurp(c2);
    int rows = 0;
    for (char *q = t; (q = strchr(q, '\n')); q++)
        rows++;
    int comments = 0;
    for (char *q = t; q && *q; q = strchr(q, '\n') ? strchr(q, '\n') + 1 : NULL)
        comments += *q == '#';
    assert_int_equal(rows - comments - 1, 4);
    char an[256];
    snprintf(cmd, sizeof cmd, "%s %s > %s 2>/dev/null", tool("sodnf-angles", an, sizeof an), out, ang);
    assert_int_equal(run(cmd), 0);
    FILE *f = fopen(ang, "r");
    char line[1024];
    int n = 0;
    double worst = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == 'u')
            continue;
        double a[4];
        long ut;
        if (sscanf(line, "%ld,%*d,right,%lf,%lf,%*[^,],%lf", &ut, &a[0], &a[1], &a[3]) != 4)
            continue;
        int i = n % 40, dd = n / 40;
        double s2 = i / 39.0, want[4] = {0.3 + 0.6 * s2 * (dd % 2 ? -1 : 1), 0.25 + 0.1 * s2, 0, 1.0 + 0.5 * s2};
        for (int k = 0; k < 4; k++)
            if (k != 2 && fabs(a[k] - want[k]) > worst)
                worst = fabs(a[k] - want[k]);
        n++;
    }
    fclose(f);
    assert_int_equal(n, 160);
    if (worst > 1e-4)
        fail_msg("angles recovered to %.2g rad, not 1e-4", worst);
    /* refused, naming the problem, leaving no output */
    char bad[128], badout[128];
    snprintf(bad, sizeof bad, "%s/bad.csv", dir);
    snprintf(badout, sizeof badout, "%s/bad.lcmlog", dir);
    write_csv(bad, 1.0, 2, "WristRight_y", 0);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s > %s.txt 2>&1; grep -q 'missing column for the right arm: WristRight_y' %s.txt",
             bin, bad, badout, bad, bad);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(badout, F_OK), -1);
    /* --arm both asks for both arms: the left elbow's column missing is
     * refused, named; one arm (the default) takes the file */
    write_csv(bad, 1.0, 2, "ElbowLeft_z", 0);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s --arm both > %s.txt 2>&1; grep -q 'missing column for both arms: ElbowLeft_z' %s.txt",
             bin, bad, badout, bad, bad);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(badout, F_OK), -1);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s > /dev/null 2>&1", bin, bad, badout);
    assert_int_equal(run(cmd), 0);
    unlink(badout);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s --arm middle > /dev/null 2>&1", bin, bad, badout);
    assert_int_equal(run_status(cmd), 2); /* the command line: exit 2 */
    write_csv(bad, 100.0, 2, NULL, 0); /* centimetres, said to be metres */
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s --units m > %s.txt 2>&1; grep -q 'it looks like cm' %s.txt", bin, bad,
             badout, bad, bad);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(badout, F_OK), -1);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s --units cm 2>/dev/null", bin, bad, badout);
    assert_int_equal(run(cmd), 0);
    unlink(badout);
    /* names of no set we know */
    f = fopen(bad, "w");
    fprintf(f, "time,label,Snout_x,Snout_y,Snout_z\n0,a,1,2,3\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s csv %s --out %s > %s.txt 2>&1; grep -q 'not all joints of one set' %s.txt", bin, bad,
             badout, bad, bad);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(badout, F_OK), -1);
    /* MediaPipe's names, but not the arm: the missing columns are its own */
    f = fopen(bad, "w");
    fprintf(f, "time,label,nose_x,nose_y,nose_z,right_shoulder_x,right_shoulder_y,right_shoulder_z\n0,a,1,2,3,4,5,6\n");
    fclose(f);
    snprintf(cmd, sizeof cmd,
             "%s csv %s --out %s > %s.txt 2>&1; grep -q 'missing columns for the right arm: left_shoulder_x, left_shoulder_y, left_shoulder_z, left_hip_x' "
             "%s.txt && grep -q 'right_elbow_x' %s.txt && ! grep -q 'right_shoulder_x' %s.txt",
             bin, bad, badout, bad, bad, bad, bad);
    assert_int_equal(run(cmd), 0);
    assert_int_equal(access(badout, F_OK), -1);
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

/* ---- the other trackers' formats, end to end ---- */

enum { F_BVH, F_AZURE, F_MPJSON, F_MPCSV, F_OPENNI };
static const char *fmt_kind[] = {"bvh", "azure", "mediapipe", "mediapipe", "csv"};
static const char *fmt_ext[] = {"bvh", "json", "json", "csv", "csv"};

/* three demonstrations of one arm, one file each, written by the tests'
 * own writers from known angles; returns the argument list of paths */
static void write_demos(int fmt, int side, char *paths, size_t len, sf_poses_t *P)
{
    paths[0] = 0;
    for (int k = 0; k < 3; k++) {
        sf_make(P, 60, side, 0, 100 + 7 * (unsigned)k + 31 * (unsigned)fmt);
        char p[160], lab[16];
        snprintf(lab, sizeof lab, "move%d", k);
        snprintf(p, sizeof p, "%s/%s.%s", dir, lab, fmt_ext[fmt]);
        FILE *f = fopen(p, "w");
        assert_non_null(f);
        if (fmt == F_BVH)
            assert_int_equal(sf_write_bvh(P, 100, f), 0);
        else if (fmt == F_AZURE)
            sf_write_azure(P, k == 1 /* a second person in one of them */, f);
        else if (fmt == F_MPJSON)
            sf_write_mediapipe(P, k, f);
        else if (fmt == F_MPCSV)
            sf_write_mediapipe_csv(P, lab, f);
        else
            sf_write_openni_csv(P, lab, NULL, f);
        fclose(f);
        snprintf(paths + strlen(paths), len - strlen(paths), " %s", p);
    }
}

static long count_rows(const char *csv)
{
    char *t = slurp(csv);
    long rows = 0;
    for (char *q = t; q && *q; q = strchr(q, '\n') ? strchr(q, '\n') + 1 : NULL)
        rows += *q != '#' && *q != '\n';
    return rows - 1; /* the header */
}

/* sodnf-angles' rows (utime,body_id,side,7 angles,valid_mask,reject) of
 * arm `side` into th, skipping body `skip`; an empty angle is NaN */
static int read_angles(const char *path, const char *side, long long skip, double (*th)[7], int max)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == 'u')
            continue;
        char *fld[16] = {NULL};
        int nf = 0;
        for (char *p = line; nf < 16;) { /* split, keeping empty fields */
            fld[nf++] = p;
            char *c = strchr(p, ',');
            if (!c)
                break;
            *c = 0;
            p = c + 1;
        }
        assert_true(nf >= 12);
        if (atoll(fld[1]) == skip || strcmp(fld[2], side) != 0)
            continue;
        assert_true(n < max);
        for (int k = 0; k < 7; k++)
            th[n][k] = fld[3 + k][0] ? atof(fld[3 + k]) : NAN;
        n++;
    }
    fclose(f);
    return n;
}

static void test_other_formats_replay(void **state)
{
    (void)state;
    static sf_poses_t P;
    char imp[256], d[256], lg[256], an[256];
    tool("sodnf-import", imp, sizeof imp);
    tool("sodnfd", d, sizeof d);
    tool("sodnf-log", lg, sizeof lg);
    tool("sodnf-angles", an, sizeof an);
    for (int fmt = F_BVH; fmt <= F_OPENNI; fmt++) {
        int side = fmt % 2; /* both arms across the formats */
        char paths[1024], out[128], o2[128], c2[128], cmd[4096], err[160];
        write_demos(fmt, side, paths, sizeof paths, &P);
        snprintf(out, sizeof out, "%s/f%d.lcmlog", dir, fmt);
        snprintf(o2, sizeof o2, "%s/f%d.out", dir, fmt);
        snprintf(c2, sizeof c2, "%s/f%d.csv", dir, fmt);
        snprintf(err, sizeof err, "%s/f%d.err", dir, fmt);
        snprintf(cmd, sizeof cmd, "%s %s %s --out %s --arm %s > %s.imp 2>&1", imp, fmt_kind[fmt], paths, out,
                 side ? "left" : "right", err);
        if (run(cmd) != 0) {
            snprintf(cmd, sizeof cmd, "%s.imp", err);
            fail_msg("format %d: import failed: %s", fmt, slurp(cmd));
        }
        snprintf(cmd, sizeof cmd, "%s --replay %s --out %s --side %s 2> %s && %s --replay %s --centroids %s 2>/dev/null",
                 d, out, o2, side ? "left" : "right", err, lg, o2, c2); /* --side: the daemon's arm */
        assert_int_equal(run(cmd), 0);
        char *t = slurp(err);
        long frames = -1, accepted = -1;
        const char *fp = strstr(t, "frames ");
        assert_non_null(fp);
        assert_int_equal(sscanf(fp, "frames %ld (accepted %ld", &frames, &accepted), 2);
        /* the Azure file with a second person has 60 frames of each */
        assert_int_equal(frames, fmt == F_AZURE ? 240 : 180);
        if (accepted < 178) /* >= 99 % of the followed body's 180 */
            fail_msg("format %d: %ld of %ld frames accepted", fmt, accepted, frames);
        assert_int_equal(count_rows(c2), 3);
        /* and the angles come back through the importer and sodnf-angles:
         * the last file's poses are the last 60 rows of the followed body */
        char ang[160];
        snprintf(ang, sizeof ang, "%s/f%d_a.csv", dir, fmt);
        snprintf(cmd, sizeof cmd, "%s %s --arm %s > %s 2>/dev/null", an, out, side ? "left" : "right", ang);
        assert_int_equal(run(cmd), 0);
        static double th[400][7];
        int n = read_angles(ang, side ? "left" : "right", fmt == F_AZURE ? 7 : -1, th, 400);
        assert_int_equal(n, 180);
        int kmax = fmt == F_OPENNI ? 4 : 7; /* OpenNI has no wrist: no wrist angles */
        double worst = 0;
        for (int r = 120; r < 180; r++)
            for (int k = 0; k < kmax; k++) {
                double e = fabs(angdiff(th[r][k], P.th[r - 120][k]));
                if (!(e <= worst))
                    worst = e;
            }
        if (worst > 1e-4)
            fail_msg("format %d: angles recovered to %.2g rad, not 1e-4", fmt, worst);
    }
}

/* a refusal names the problem and leaves no output */
static void refused(const char *args, const char *says)
{
    char imp[256], out[128], cmd[4096], txt[160];
    snprintf(out, sizeof out, "%s/refused.lcmlog", dir);
    snprintf(txt, sizeof txt, "%s/refused.txt", dir);
    snprintf(cmd, sizeof cmd, "%s %s --out %s > %s 2>&1", tool("sodnf-import", imp, sizeof imp), args, out, txt);
    int rc = run(cmd);
    char *t = slurp(txt);
    if (rc == 0 || !t || !strstr(t, says))
        fail_msg("'%s': exit %d, said '%s' (want '%s')", args, rc, t ? t : "", says);
    assert_int_equal(access(out, F_OK), -1);
}

static void edit(const char *path, const char *from, const char *to)
{
    /* the whole file (slurp stops at 64 KiB) */
    FILE *in = fopen(path, "r");
    assert_non_null(in);
    fseek(in, 0, SEEK_END);
    long sz = ftell(in);
    rewind(in);
    char *t = malloc((size_t)sz + 1);
    assert_int_equal(fread(t, 1, (size_t)sz, in), (size_t)sz);
    t[sz] = 0;
    fclose(in);
    char *o = malloc((size_t)sz * 2 + 64), *w = o;
    size_t fl = strlen(from);
    for (const char *p = t; *p;)
        if (!strncmp(p, from, fl)) {
            w += sprintf(w, "%s", to);
            p += fl;
        } else
            *w++ = *p++;
    *w = 0;
    FILE *f = fopen(path, "w");
    fputs(o, f);
    fclose(f);
    free(o);
    free(t);
}

static void test_other_formats_refused(void **state)
{
    (void)state;
    static sf_poses_t P;
    char p[160], a[600];
    sf_make(&P, 30, SODNF_ARM_RIGHT, 0, 5);
    /* BVH: a unit it is not in, a skeleton no naming fits, a map naming the wrong joints */
    snprintf(p, sizeof p, "%s/r.bvh", dir);
    FILE *f = fopen(p, "w");
    sf_write_bvh(&P, 100, f);
    fclose(f);
    snprintf(a, sizeof a, "bvh %s --units m", p);
    refused(a, "it looks like cm");
    /* a choice the format's files cannot make is refused, not ignored
     * (every file imported as if none was asked) */
    snprintf(a, sizeof a, "bvh %s --subjects 2", p);
    refused(a, "--subjects: the bvh format's files name no subjects to choose by");
    snprintf(a, sizeof a, "bvh %s --actions 1-3", p);
    refused(a, "--actions: the bvh format's files name no actions to choose by");
    snprintf(a, sizeof a, "bvh %s --units in", p);
    refused(a, "not 0.15..0.5 m: it looks like cm");
    edit(p, "RightForeArm", "RightLowerLeg");
    snprintf(a, sizeof a, "bvh %s", p);
    refused(a, "no built-in joint naming fits this skeleton for the right arm (cmu naming: no joint for ElbowRight");
    char mp[160];
    snprintf(mp, sizeof mp, "%s/map.txt", dir);
    f = fopen(mp, "w");
    fprintf(f, "Spine SpineMid\nNeck SpineShoulder\nRightArm ShoulderRight\n");
    fclose(f);
    snprintf(a, sizeof a, "bvh %s --map %s", p, mp);
    refused(a, "no BVH joint for ElbowRight, WristRight");
    f = fopen(mp, "a");
    fprintf(f, "RightLowerLeg ElbowRight\nRightHand WristRight\n");
    fclose(f);
    char imp[256], cmd[1024];
    snprintf(cmd, sizeof cmd, "%s bvh %s --map %s --out %s/ok.lcmlog 2>/dev/null", tool("sodnf-import", imp, sizeof imp),
             p, mp, dir);
    assert_int_equal(run(cmd), 0); /* the map says what the names do not */

    /* Azure: metres where the format has mm, a missing joint, another joint set */
    snprintf(p, sizeof p, "%s/r.json", dir);
    f = fopen(p, "w");
    sf_write_azure(&P, 0, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s azure %s --out %s/ok.lcmlog 2>/dev/null", imp, p, dir);
    assert_int_equal(run(cmd), 0);
    snprintf(a, sizeof a, "azure %s --units m", p);
    refused(a, "it looks like mm");
    edit(p, "]], \"joint_orientations\"", "]], \"x\"");
    /* the same numbers in metres: every coordinate over a thousand */
    {
        sf_poses_t *Q = malloc(sizeof *Q);
        *Q = P;
        for (int t = 0; t < Q->n; t++)
            for (int j = 0; j < 25; j++)
                for (int ax = 0; ax < 3; ax++)
                    Q->pos[t][j][ax] *= 0.001;
        f = fopen(p, "w");
        sf_write_azure(Q, 0, f);
        fclose(f);
        free(Q);
        snprintf(a, sizeof a, "azure %s", p);
        refused(a, "(the unit this format is written in): it looks like m");
    }
    f = fopen(p, "w");
    sf_write_azure(&P, 0, f);
    fclose(f);
    edit(p, "\"ELBOW_RIGHT\"", "\"EAR_RIGHT\"");
    refused(a, "EAR_RIGHT appears twice");
    f = fopen(p, "w");
    sf_write_azure(&P, 0, f);
    fclose(f);
    edit(p, "\"PELVIS\"", "\"SpineBase\"");
    refused(a, "'SpineBase' is not one of the body tracking SDK's 32 joints");
    f = fopen(p, "w");
    fprintf(f, "{\"joint_names\": [\"SPINE_NAVEL\", \"SPINE_CHEST\", \"SHOULDER_RIGHT\", \"WRIST_RIGHT\"], "
               "\"frames\": []}");
    fclose(f);
    refused(a, "no ELBOW_RIGHT in joint_names");

    /* MediaPipe: image landmarks, a hand's 21, a CSV without the elbow */
    snprintf(p, sizeof p, "%s/r.json", dir);
    f = fopen(p, "w");
    sf_write_mediapipe(&P, 0, f);
    fclose(f);
    edit(p, "pose_world_landmarks", "pose_landmarks");
    snprintf(a, sizeof a, "mediapipe %s", p);
    refused(a, "image landmarks");
    f = fopen(p, "w");
    sf_write_mediapipe(&P, 0, f);
    fclose(f);
    snprintf(a, sizeof a, "mediapipe %s --units mm", p);
    refused(a, "it looks like m");
    snprintf(p, sizeof p, "%s/r.csv", dir);
    f = fopen(p, "w");
    sf_write_mediapipe_csv(&P, "x", f);
    fclose(f);
    edit(p, ",right_elbow_y", ",right_elbow_q");
    snprintf(a, sizeof a, "mediapipe %s", p);
    refused(a, "missing column for the right arm: right_elbow_y");

    /* OpenNI: mm said to be cm, a missing column, another set's name */
    f = fopen(p, "w");
    sf_write_openni_csv(&P, "x", "RightElbow_z", f);
    fclose(f);
    snprintf(a, sizeof a, "csv %s", p);
    refused(a, "missing column for the right arm: RightElbow_z");
    f = fopen(p, "w");
    sf_write_openni_csv(&P, "x", NULL, f);
    fclose(f);
    snprintf(a, sizeof a, "csv %s --units cm", p);
    refused(a, "it looks like mm");
    edit(p, "LeftKnee_x", "KneeLeft_x");
    snprintf(a, sizeof a, "csv %s", p);
    refused(a, "not all joints of one set");
}

static void copy_file(const char *from, const char *to)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", from, to);
    assert_int_equal(run(cmd), 0);
}

/* The real files of tests/fixtures (README there): each imports with the
 * defaults, says the unit and naming it found, replays through the daemon
 * with its defaults (>= 99 % of its frames accepted, one centroid); the
 * MediaPipe JSON and CSV of the same frames give the same angles; and each
 * is refused, with no output, in a wrong unit, without a joint's column,
 * or read as another joint set. */
/* A file longer than the daemon takes as one demonstration: with markers
 * the importer says it will be dropped; without, the daemon cuts the
 * stream by speed itself, so no such warning and nothing counted. */
static void test_long_file_without_markers(void **state)
{
    (void)state;
    static sf_poses_t P;
    sf_make(&P, 400, SODNF_ARM_RIGHT, 0, 11);
    P.dt = 0.06; /* 400 frames, 24 s: past max_duration 20 s */
    char bvh[160], out[160], cmd[1024], err[160];
    snprintf(bvh, sizeof bvh, "%s/long.bvh", dir);
    snprintf(out, sizeof out, "%s/long.lcmlog", dir);
    snprintf(err, sizeof err, "%s/long.err", dir);
    FILE *f = fopen(bvh, "w");
    assert_int_equal(sf_write_bvh(&P, 100, f), 0);
    fclose(f);
    char bin[256];
    tool("sodnf-import", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s bvh %s --units cm --out %s 2> %s", bin, bvh, out, err);
    assert_int_equal(run_status(cmd), 0);
    assert_non_null(strstr(slurp(err), "will be dropped unless"));
    assert_non_null(strstr(slurp(err), "1 too long"));
    snprintf(cmd, sizeof cmd, "%s bvh %s --units cm --no-markers --out %s 2> %s", bin, bvh, out, err);
    assert_int_equal(run_status(cmd), 0);
    assert_null(strstr(slurp(err), "will be dropped"));
    assert_non_null(strstr(slurp(err), "0 too long"));
    snprintf(cmd, sizeof cmd, "%s --help | grep -q -- '--no-markers: no START/END markers'", bin);
    assert_int_equal(run_status(cmd), 0);
}

static void test_real_files(void **state)
{
    (void)state;
    static const struct {
        const char *kind, *path, *says, *also;
        int frames;
    } f[] = {
        {"bvh", "tests/fixtures/bvh/cmu_01_01.bvh", "BVH (cmu naming)", "unit cmu (upper arm 5.24 cmu)", 120},
        {"bvh", "tests/fixtures/bvh/boxing_toes.bvh", "BVH (collar naming)",
         "its header says 119 frames, it holds 120 whole frame lines", 120},
        {"mediapipe", "tests/fixtures/mediapipe/vtest_walk.json", "mediapipe joints carried as kinect_v2, unit m",
         "40 camera frames", 40},
        {"mediapipe", "tests/fixtures/mediapipe/vtest_walk.csv", "mediapipe joints carried as kinect_v2, unit m",
         "40 body frames", 40},
        {"azure", "tests/fixtures/azure/pymocapviewer_azure_f150-239.json",
         "azure joints carried as kinect_v2, unit mm (upper arm 310 mm)", "90 camera frames", 90},
        {"csv", "tests/fixtures/kinect_v2/kinect_get_joint_f240-359.csv", "kinect_v2, unit m (upper arm 0.239 m)",
         "120 body frames", 120},
        {"kard", "tests/fixtures/kard/a15_s01_e01_realworld.txt", "OpenNI (KARD layout) joints carried as kinect_v2",
         "unit mm (upper arm 256 mm), 167 body frames", 167},
        {"kard", "tests/fixtures/kard/a15_s02_e01_realworld.txt", "OpenNI (KARD layout) joints carried as kinect_v2",
         "unit mm (upper arm 282 mm), 201 body frames", 201},
    };
    const int nf = (int)(sizeof f / sizeof f[0]);
    char imp[256], d[256], lg[256], an[256], cmd[4096];
    tool("sodnf-import", imp, sizeof imp);
    tool("sodnfd", d, sizeof d);
    tool("sodnf-log", lg, sizeof lg);
    tool("sodnf-angles", an, sizeof an);
    for (int i = 0; i < nf; i++) {
        char out[128], o2[128], c2[128], err[128];
        snprintf(out, sizeof out, "%s/real%d.lcmlog", dir, i);
        snprintf(o2, sizeof o2, "%s/real%d.out", dir, i);
        snprintf(c2, sizeof c2, "%s/real%d.csv", dir, i);
        snprintf(err, sizeof err, "%s/real%d.err", dir, i);
        snprintf(cmd, sizeof cmd, "%s %s %s --out %s > %s 2>&1", imp, f[i].kind, f[i].path, out, err);
        int rc = run(cmd);
        char *t = slurp(err);
        if (rc != 0 || !strstr(t, f[i].says) || !strstr(t, f[i].also))
            fail_msg("%s: exit %d, said '%s' (want '%s', '%s')", f[i].path, rc, t, f[i].says, f[i].also);
        snprintf(cmd, sizeof cmd, "%s --replay %s --out %s 2> %s && %s --replay %s --centroids %s 2>/dev/null", d, out,
                 o2, err, lg, o2, c2);
        assert_int_equal(run(cmd), 0);
        t = slurp(err);
        long frames = -1, accepted = -1;
        const char *fp = strstr(t, "frames ");
        assert_non_null(fp);
        assert_int_equal(sscanf(fp, "frames %ld (accepted %ld", &frames, &accepted), 2);
        assert_int_equal(frames, f[i].frames);
        if (accepted * 100 < 99 * frames)
            fail_msg("%s: %ld of %ld frames accepted", f[i].path, accepted, frames);
        assert_int_equal(count_rows(c2), 1);
        char ang[160];
        snprintf(ang, sizeof ang, "%s/real%d_a.csv", dir, i);
        snprintf(cmd, sizeof cmd, "%s %s > %s 2>/dev/null", an, out, ang);
        assert_int_equal(run(cmd), 0);
    }
    /* the same MediaPipe frames as JSON and as CSV: the same angles */
    static double ja[64][7], ca[64][7];
    char pj[160], pc[160];
    snprintf(pj, sizeof pj, "%s/real2_a.csv", dir);
    snprintf(pc, sizeof pc, "%s/real3_a.csv", dir);
    assert_int_equal(read_angles(pj, "right", -1, ja, 64), 40);
    assert_int_equal(read_angles(pc, "right", -1, ca, 64), 40);
    int valid = 0;
    for (int r = 0; r < 40; r++)
        for (int k = 0; k < 7; k++) {
            assert_int_equal(isnan(ja[r][k]), isnan(ca[r][k]));
            if (!isnan(ja[r][k])) {
                assert_true(fabs(ja[r][k] - ca[r][k]) < 1e-6);
                valid++;
            }
        }
    assert_true(valid >= 40 * 4); /* at least the shoulder and elbow angles of every frame */

    /* refused with no output: a wrong unit, a missing column, another joint set */
    char a[600], p[160];
    snprintf(a, sizeof a, "bvh %s --units in", f[0].path);
    refused(a, "it looks like cmu");
    snprintf(a, sizeof a, "bvh %s --units mm", f[1].path);
    refused(a, "it looks like cm");
    snprintf(a, sizeof a, "mediapipe %s --units cm", f[2].path);
    refused(a, "it looks like m");
    snprintf(p, sizeof p, "%s/real.bvh", dir);
    copy_file(f[0].path, p);
    edit(p, "RightForeArm", "RightLowerLeg");
    snprintf(a, sizeof a, "bvh %s", p);
    refused(a, "no joint for ElbowRight");
    snprintf(p, sizeof p, "%s/real.csv", dir);
    copy_file(f[3].path, p);
    edit(p, ",right_wrist_x", ",right_wrist_q");
    snprintf(a, sizeof a, "mediapipe %s", p);
    refused(a, "missing column for the right arm: right_wrist_x");
    /* named the MediaPipe way, read as another joint set */
    snprintf(a, sizeof a, "csv %s --joint-set kinect_v2", f[3].path);
    refused(a, "missing columns for the right arm: SpineMid_x");
    snprintf(a, sizeof a, "csv %s --joint-set openni", f[3].path);
    refused(a, "missing columns for the right arm: Torso_x");

    /* Azure Kinect: mm by its format, its joint names, not MediaPipe */
    snprintf(a, sizeof a, "azure %s --units m", f[4].path);
    refused(a, "it looks like mm");
    snprintf(p, sizeof p, "%s/real_az.json", dir);
    copy_file(f[4].path, p);
    edit(p, "\"ELBOW_RIGHT\"", "\"ELBOW_RIGHTISH\"");
    snprintf(a, sizeof a, "azure %s", p);
    refused(a, "joint_names: 'ELBOW_RIGHTISH' is not one of the body tracking SDK");
    snprintf(a, sizeof a, "mediapipe %s", f[4].path);
    refused(a, f[4].path);
    /* Kinect v2 CSV: metres, its columns, not Kinect v1 */
    snprintf(a, sizeof a, "csv %s --units mm", f[5].path);
    refused(a, "it looks like m");
    snprintf(p, sizeof p, "%s/real_k2.csv", dir);
    copy_file(f[5].path, p);
    edit(p, ",ElbowRight_y", ",ElbowRight_q");
    snprintf(a, sizeof a, "csv %s", p);
    refused(a, "missing column for the right arm: ElbowRight_y");
    snprintf(a, sizeof a, "csv %s --joint-set kinect_v1", f[5].path);
    refused(a, "missing columns for the right arm: Spine_x");
    /* KARD: mm, whole lines of three numbers, the arms not mirrored */
    snprintf(a, sizeof a, "kard %s --units m", f[6].path);
    refused(a, "it looks like mm");
    snprintf(p, sizeof p, "%s/a15_s01_e01_realworld.txt", dir);
    copy_file(f[6].path, p);
    edit(p, "-711.3113 90.73904 2740.2034", "-711.3113 90.73904");
    snprintf(a, sizeof a, "kard %s", p);
    refused(a, "a15_s01_e01_realworld.txt:4: not three numbers");
    snprintf(cmd, sizeof cmd, "awk '{ printf \"%%.4f %%s %%s\\n\", -$1, $2, $3 }' %s > %s", f[6].path, p);
    assert_int_equal(run(cmd), 0);
    snprintf(a, sizeof a, "kard %s", p);
    refused(a, "faces away from the sensor");
    snprintf(a, sizeof a, "msr %s", f[6].path);
    refused(a, "not an MSR Action3D skeleton file name");
}

/* Files that parse but mean nothing (a column twice, a key twice, times
 * out of the clock's range, constant or backward, a coordinate of 1e308,
 * a unit that changes inside the file): refused with the file and line or
 * frame, nothing written. Each starts from a real recording. */
static void test_meaning_refused(void **state)
{
    (void)state;
    const char *k2 = "tests/fixtures/kinect_v2/kinect_get_joint_f240-359.csv";
    char p[200], a[600], cmd[2048];
    snprintf(p, sizeof p, "%s/m.csv", dir);
    /* a column twice */
    copy_file(k2, p);
    edit(p, ",ElbowLeft_state", ",ElbowRight_x");
    snprintf(a, sizeof a, "csv %s", p);
    refused(a, "m.csv:1: column 'ElbowRight_x' given twice");
    /* two spellings of one joint's axis (OpenNI's names) */
    snprintf(cmd, sizeof cmd,
             "printf 'time,label,Torso_x,Torso_y,Torso_z,Neck_x,Neck_y,Neck_z,RightShoulder_x,RightShoulder_y,"
             "RightShoulder_z,RightElbow_x,RightElbow_y,RightElbow_z,RightHand_x,RightHand_y,RightHand_z,"
             "JOINT_RIGHT_HAND_x\n' > %s",
             p);
    assert_int_equal(run(cmd), 0);
    refused(a, "column 'JOINT_RIGHT_HAND_x' is a second column for the same joint and axis");
    /* times: beyond the clock, repeated, backwards */
    copy_file(k2, p);
    edit(p, "\n08.0453833,", "\n1e300,");
    refused(a, "m.csv:3: time 1e+300 s is beyond the clock's range");
    copy_file(k2, p);
    edit(p, "\n08.0453833,", "\n08.0124628,");
    refused(a, "m.csv:3: time 8.0124628 s repeats the previous frame's");
    copy_file(k2, p);
    edit(p, "\n08.0780298,", "\n08.0200000,");
    refused(a, "m.csv:4: time 8.02 s goes back from the previous frame's");
    /* a coordinate that float would make infinite */
    copy_file(k2, p);
    edit(p, "08.0453833,kinect_get_joint_sample,0.245396271,", "08.0453833,kinect_get_joint_sample,1e308,");
    refused(a, "frame 2: a joint at inf m on axis x is not a position");
    /* metres for 60 frames, then millimetres */
    snprintf(cmd, sizeof cmd,
             "awk -F, -v OFS=, 'NR > 61 { for (i = 3; i <= NF; i++) if ((i - 3) %% 4 != 3) $i = $i * 1000 } "
             "{ print }' %s > %s",
             k2, p);
    assert_int_equal(run(cmd), 0);
    refused(a, "its unit changes inside it");
    /* JSON: a key twice; constant times */
    snprintf(p, sizeof p, "%s/m.json", dir);
    copy_file("tests/fixtures/azure/pymocapviewer_azure_f150-239.json", p);
    edit(p, "\"num_bodies\":1", "\"num_bodies\":1,\"num_bodies\":2");
    snprintf(a, sizeof a, "azure %s", p);
    refused(a, "key \"num_bodies\" given twice in one object");
    copy_file("tests/fixtures/mediapipe/vtest_walk.json", p);
    edit(p, "\"timestamp_ms\": 56600.0", "\"timestamp_ms\": 56500.0");
    snprintf(a, sizeof a, "mediapipe %s", p);
    refused(a, "frame 2 (body 1): time 0.000000 s repeats the previous frame's");
}

/* --stages: a class-incremental stream. Classes are the sorted labels
 * (a01 a12 a13 here); 1-2:2,1-3:1 shows the first two twice, then all
 * three once, each pass shuffled; a plan past the classes is refused. */
static void test_stages(void **state)
{
    (void)state;
    char bin[256], out[128], cmd[1024];
    snprintf(out, sizeof out, "%s/stages.lcmlog", dir);
    tool("sodnf-import", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s msr tests/fixtures/msr --stages 1-2:2,1-3:1 --order shuffle --seed 3 --out %s 2>/dev/null",
             bin, out);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 7);
    int a01 = 0, a12 = 0;
    for (int i = 0; i < 4; i++) {
        assert_true(!strcmp(L.labels[i], "a01") || !strcmp(L.labels[i], "a12"));
        a01 += !strcmp(L.labels[i], "a01");
        a12 += !strcmp(L.labels[i], "a12");
    }
    assert_int_equal(a01, 2);
    assert_int_equal(a12, 2);
    int a13 = 0;
    for (int i = 4; i < 7; i++)
        a13 += !strcmp(L.labels[i], "a13");
    assert_int_equal(a13, 1); /* the late class, in the last stage only */
    assert_int_equal(L.nframes, 2 * (30 + 16) + 30 + 16 + 10);
    refused("msr tests/fixtures/msr --stages 1-4:2", "stage 1 names class 4, but the demonstrations have 3 classes");
    refused("msr tests/fixtures/msr --stages 2-1:2", "LAST >= FIRST");
    refused("msr tests/fixtures/msr --stages 1-2", "a stage is FIRST-LAST:PASSES");
}

/* KARD frame by frame: OpenNI's x negated into Kinect axes, mm to m, its
 * torso and neck as the trunk, its hand as the wrist; the arm it calls
 * right is the one that goes to the ear in "phone call" (the person's
 * right, as right-handed callers do), and the person faces the sensor. */
static void test_kard_frame_by_frame(void **state)
{
    (void)state;
    char bin[256], out[128], cmd[1024], err[128];
    const char *src = "tests/fixtures/kard/a15_s01_e01_realworld.txt";
    snprintf(out, sizeof out, "%s/kard.lcmlog", dir);
    snprintf(err, sizeof err, "%s/kard.txt", dir);
    snprintf(cmd, sizeof cmd, "%s kard %s --out %s --label full 2> %s", tool("sodnf-import", bin, sizeof bin), src, out,
             err);
    assert_int_equal(run(cmd), 0);
    static log_t L;
    read_log(out, &L);
    assert_int_equal(L.nstart, 1);
    assert_string_equal(L.labels[0], "a15_s01_e01");
    assert_int_equal(L.nframes, 167);
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    /* KARD line (0-based) of each Kinect joint compared */
    static const struct { const char *kinect; int line; } m[] = {
        {"Head", 0}, {"SpineShoulder", 1}, {"ShoulderRight", 2}, {"ElbowRight", 3}, {"WristRight", 4},
        {"ShoulderLeft", 5}, {"ElbowLeft", 6}, {"WristLeft", 7}, {"SpineMid", 8}, {"KneeRight", 10}};
    FILE *f = fopen(src, "r");
    assert_non_null(f);
    double minr = 1e9, minl = 1e9;
    for (int fi = 0; fi < 167; fi++) {
        double v[15][3];
        for (int r = 0; r < 15; r++)
            assert_int_equal(fscanf(f, "%lf %lf %lf", &v[r][0], &v[r][1], &v[r][2]), 3);
        const sodnf_joints_frame_t *fr = &L.frames[fi];
        assert_int_equal(fr->joint_set, SODNF_JOINT_SET_KINECT_V2);
        assert_close((fr->utime - L.frames[0].utime) * 1e-6, fi / 30.0, 1e-6); /* 30 fps */
        for (size_t k = 0; k < sizeof m / sizeof m[0]; k++) {
            int j = sodnf_joints_find(v2, m[k].kinect);
            assert_true(j >= 0);
            assert_int_equal(fr->state[j], SODNF_JOINT_TRACKED);
            /* float positions: 1e-6 m is well above their rounding at 3 m */
            assert_close(fr->position[j][0], -v[m[k].line][0] * 1e-3, 1e-6);
            assert_close(fr->position[j][1], v[m[k].line][1] * 1e-3, 1e-6);
            assert_close(fr->position[j][2], v[m[k].line][2] * 1e-3, 1e-6);
        }
        int hd = sodnf_joints_find(v2, "Head"), wr = sodnf_joints_find(v2, "WristRight"),
            wl = sodnf_joints_find(v2, "WristLeft");
        double dr = 0, dl = 0;
        for (int a = 0; a < 3; a++) {
            dr += pow(fr->position[wr][a] - fr->position[hd][a], 2);
            dl += pow(fr->position[wl][a] - fr->position[hd][a], 2);
        }
        minr = fmin(minr, sqrt(dr));
        minl = fmin(minl, sqrt(dl));
        /* the right shoulder on the sensor's left (+x) of the left one */
        assert_true(fr->position[sodnf_joints_find(v2, "ShoulderRight")][0] >
                    fr->position[sodnf_joints_find(v2, "ShoulderLeft")][0]);
    }
    fclose(f);
    assert_true(minr < 0.2); /* the right hand at the ear */
    assert_true(minl > 0.6); /* the left one stays down */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_msr_frame_by_frame),
        cmocka_unit_test(test_msr_rest_stream),
        cmocka_unit_test(test_utkinect_segments),
        cmocka_unit_test(test_generic_csv),
        cmocka_unit_test(test_end_to_end_one_centroid_per_sequence),
        cmocka_unit_test(test_other_formats_replay),
        cmocka_unit_test(test_other_formats_refused),
        cmocka_unit_test(test_long_file_without_markers),
        cmocka_unit_test(test_real_files),
        cmocka_unit_test(test_kard_frame_by_frame),
        cmocka_unit_test(test_meaning_refused),
        cmocka_unit_test(test_stages),
    };
    return cmocka_run_group_tests_name("sodnf-import", tests, setup, teardown);
}
