/* The BVH reader: hand-worked hierarchies, the round trip from known
 * angles, the name maps and the refusals. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skelfmt.h"
#include "sodnf/arm.h"
#include "sodnf/offline/bvh.h"

static sodnf_bvh_t *parse(const char *s, char *err)
{
    return sodnf_bvh_parse(s, strlen(s), err, 256);
}

/* Worked by hand: the channel order decides where a child goes. */
static void test_hand_worked(void **state)
{
    (void)state;
    char err[256];
    const char *zx = "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS 6 Xposition Yposition Zposition "
                     "Zrotation Xrotation Yrotation\n JOINT B\n {\n  OFFSET 0 0 1\n  CHANNELS 3 Zrotation "
                     "Xrotation Yrotation\n  End Site\n  {\n   OFFSET 2 0 0\n  }\n }\n}\nMOTION\nFrames: 2\n"
                     "Frame Time: 0.5\n0 0 0 0 0 0 0 0 0\n10 0 0 90 90 0 0 0 90\n";
    sodnf_bvh_t *b = parse(zx, err);
    if (!b)
        fail_msg("%s", err);
    assert_int_equal(sodnf_bvh_num_joints(b), 3);
    assert_string_equal(sodnf_bvh_joint_name(b, 2), "B_end");
    assert_int_equal(sodnf_bvh_parent(b, 2), 1);
    assert_int_equal(sodnf_bvh_num_frames(b), 2);
    assert_close(sodnf_bvh_frame_time(b), 0.5, 0);
    double p[3][3];
    sodnf_bvh_positions(b, 0, p);
    double rest[3][3] = {{1, 2, 3}, {1, 2, 4}, {3, 2, 4}};
    for (int j = 0; j < 3; j++)
        for (int a = 0; a < 3; a++)
            assert_close(p[j][a], rest[j][a], 1e-12);
    /* frame 2: A at (11, 2, 3) turned Rz(90) Rx(90): local z -> Rz(Rx z) =
     * Rz (0,-1,0) = (1,0,0), so B = A + (1,0,0); B turns a further Ry(90):
     * its x -> Rz Rx Ry x = Rz Rx (0,0,-1) = Rz (0,1,0) = (-1,0,0); the end
     * site is B + 2 (-1,0,0) */
    sodnf_bvh_positions(b, 1, p);
    double moved[3][3] = {{11, 2, 3}, {12, 2, 3}, {10, 2, 3}};
    for (int j = 0; j < 3; j++)
        for (int a = 0; a < 3; a++)
            assert_close(p[j][a], moved[j][a], 1e-12);
    sodnf_bvh_destroy(b);

    /* the same angles in the order X then Z: A's z -> Rx(Rz z) = Rx z = (0,-1,0) */
    char xz[1024];
    snprintf(xz, sizeof xz, "%s", zx);
    char *c = strstr(xz, "Zrotation Xrotation Yrotation\n JOINT");
    memcpy(c, "Xrotation Zrotation", 19);
    b = parse(xz, err);
    assert_non_null(b);
    sodnf_bvh_positions(b, 1, p);
    assert_close(p[1][0], 11, 1e-12);
    assert_close(p[1][1], 1, 1e-12);
    assert_close(p[1][2], 3, 1e-12);
    assert_int_equal(sodnf_bvh_find(b, "b"), 1);
    assert_int_equal(sodnf_bvh_find(b, "ns:B"), 1);
    assert_int_equal(sodnf_bvh_find(b, "C"), -1);
    sodnf_bvh_destroy(b);
}

/* Known angles -> the project's forward kinematics -> BVH in cm with a
 * different channel order at each arm joint -> this reader -> arm.c. */
static void test_round_trip(void **state)
{
    (void)state;
    static sf_poses_t P;
    for (int side = 0; side < 2; side++) {
        sf_make(&P, 200, side, 1, 11 + side);
        char *text = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&text, &len);
        assert_int_equal(sf_write_bvh(&P, 100, f), 0);
        fclose(f);
        char err[512];
        sodnf_bvh_t *b = sodnf_bvh_parse(text, len, err, sizeof err);
        if (!b)
            fail_msg("%s", err);
        free(text);
        sodnf_bvh_map_t m;
        assert_int_equal(sodnf_bvh_map_builtin(b, side, &m, err, sizeof err), 0);
        assert_string_equal(m.name, "cmu");
        sodnf_arm_params_t ap;
        sodnf_arm_params_default(&ap);
        ap.side = side;
        sodnf_arm_t *a = sodnf_arm_create(&ap, err, sizeof err);
        double (*pos)[3] = malloc(sizeof(double[3]) * (size_t)sodnf_bvh_num_joints(b));
        for (int t = 0; t < P.n; t++) {
            sodnf_joints_frame_t fr;
            sodnf_bvh_frame(b, &m, t, 0.01, pos, &fr);
            assert_int_equal(fr.utime, (int64_t)llround(t * P.dt * 1e6));
            /* every Kinect joint the hierarchy has, where it was (float) */
            static const int have[] = {1, 20, 2, 3, 4, 5, 6, 7, 21, 22, 8, 9, 10, 11, 23, 24, 12, 13, 14, 15};
            for (size_t i = 0; i < sizeof have / sizeof have[0]; i++)
                for (int ax = 0; ax < 3; ax++)
                    assert_close(fr.position[have[i]][ax], P.pos[t][have[i]][ax], 2e-6);
            sodnf_arm_result_t r;
            sodnf_arm_reset(a);
            assert_int_equal(sodnf_arm_compute(a, &fr, &r), 0);
            for (int k = 0; k < 7; k++)
                assert_close(angdiff(r.theta[k], P.th[t][k]), 0, 1e-4);
        }
        free(pos);
        sodnf_arm_destroy(a);
        sodnf_bvh_destroy(b);
    }
}

static void test_maps(void **state)
{
    (void)state;
    char err[512];
    /* a Mixamo export (namespace prefix) and a humanoid (Unity/VRM) naming */
    static const char *mix =
        "HIERARCHY\nROOT mixamorig:Hips\n{ OFFSET 0 0 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        " JOINT mixamorig:Spine { OFFSET 0 10 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "  JOINT mixamorig:Spine1 { OFFSET 0 10 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "   JOINT mixamorig:Neck { OFFSET 0 20 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "    End Site { OFFSET 0 10 0 } }\n"
        "   JOINT mixamorig:LeftArm { OFFSET 15 18 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "    JOINT mixamorig:LeftForeArm { OFFSET 28 0 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "     JOINT mixamorig:LeftHand { OFFSET 26 0 0 CHANNELS 3 Zrotation Xrotation Yrotation\n"
        "      End Site { OFFSET 8 0 0 } } } } } } }\n"
        "MOTION\nFrames: 1\nFrame Time: 0.0333\n"
        "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
    sodnf_bvh_t *b = parse(mix, err);
    if (!b)
        fail_msg("%s", err);
    sodnf_bvh_map_t m;
    assert_int_equal(sodnf_bvh_map_builtin(b, SODNF_ARM_LEFT, &m, err, sizeof err), 0);
    assert_string_equal(m.name, "mixamo");
    assert_int_equal(m.joint[1], sodnf_bvh_find(b, "Spine1"));
    assert_int_equal(m.joint[7], -1); /* no hand joints: wrist angles hold */
    /* the right arm is not there: every naming says what it lacks */
    assert_int_equal(sodnf_bvh_map_builtin(b, SODNF_ARM_RIGHT, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "mixamo naming: no joint for ShoulderRight, ElbowRight, WristRight"));
    assert_non_null(strstr(err, "cmu naming"));
    /* a map file names it instead */
    assert_int_equal(sodnf_bvh_map_parse(b,
                                         "# ours\nmixamorig:Spine SpineMid\nNeck SpineShoulder\n"
                                         "LeftArm ShoulderRight  # mirrored on purpose\nLeftForeArm ElbowRight\n"
                                         "LeftHand WristRight\n",
                                         &m, err, sizeof err),
                     0);
    char miss[128];
    assert_int_equal(sodnf_bvh_map_missing(&m, SODNF_ARM_RIGHT, miss, sizeof miss), 0);
    assert_int_equal(sodnf_bvh_map_missing(&m, SODNF_ARM_LEFT, miss, sizeof miss), 3);
    assert_string_equal(miss, "ShoulderLeft, ElbowLeft, WristLeft");
    static const struct {
        const char *text, *says;
    } bad[] = {{"Spine SpineMid\nNope SpineShoulder\n", "line 2: the BVH file has no joint 'Nope'"},
               {"Spine Spinemid\n", "'Spinemid' is not a Kinect v2 joint"},
               {"Spine SpineMid\nSpine1 SpineMid\n", "SpineMid is mapped twice"},
               {"Spine SpineMid extra\n", "want 'BVH_NAME KINECT_V2_NAME'"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(sodnf_bvh_map_parse(b, bad[i].text, &m, err, sizeof err), -1);
        if (!strstr(err, bad[i].says))
            fail_msg("%s: '%s'", bad[i].text, err);
    }
    sodnf_bvh_destroy(b);
}

static void test_refusals(void **state)
{
    (void)state;
    static const char *head = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
                              " End Site\n {\n  OFFSET 0 1 0\n }\n}\n";
    static const struct {
        const char *motion, *says;
    } bad[] = {
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n", "the file ends after 1 of its 2 frames"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n", "frame 2 of 2 has 2 of its 3 values"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3 4\n", "frame 1 has more than the hierarchy's 3 channels"},
        /* past the count, only whole frames are taken */
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n4 5\n", "frame 2 (past the header's 1) has 2 of its 3"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3 4\n5 6\n", "more than the hierarchy's 3 channels"},
        {"MOTION\nFrames: 2\nFrame Time: 0.1\n1 2\n3 4 5 6\n", "frame 1 has 2 values"},
        {"MOTION\nFrames: 1\nFrame Time: 0.1\n1 nan 3\n", "'nan' is not a finite number"},
        {"MOTION\nFrames: 0\nFrame Time: 0.1\n", "Frames: 0, not 1.."},
        {"MOTION\nFrames: 1\nFrame Time: 0\n1 2 3\n", "Frame Time: 0 s"},
        {"MOTION\nFrames: 1.5\nFrame Time: 0.1\n1 2 3\n", "Frames: 1.5"},
        /* a count the file cannot hold: refused before allocating for it */
        {"MOTION\nFrames: 9000000\nFrame Time: 0.1\n1 2 3\n", "holds at most"},
        {"", "'MOTION' expected"},
    };
    char text[1024], err[256];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(text, sizeof text, "%s%s", head, bad[i].motion);
        sodnf_bvh_t *b = parse(text, err);
        if (b || !strstr(err, bad[i].says))
            fail_msg("case %zu: %s (want '%s')", i, b ? "accepted" : err, bad[i].says);
    }
    /* whole frame lines past the count are read (exporters write one more) */
    snprintf(text, sizeof text, "%sMOTION\nFrames: 1\nFrame Time: 0.1\n1 2 3\n4 5 6\n", head);
    sodnf_bvh_t *more = parse(text, err);
    assert_non_null(more);
    assert_int_equal(sodnf_bvh_num_frames(more), 2);
    assert_int_equal(sodnf_bvh_declared_frames(more), 1);
    sodnf_bvh_destroy(more);
    static const struct {
        const char *text, *says;
    } hier[] = {
        {"ROOT A", "'HIERARCHY' expected"},
        {"HIERARCHY\nROOT A\n{\n OFFSET 0 0\n", "an OFFSET value"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 7", "0 to 6 channels"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 1 Wrotation", "unknown channel 'Wrotation'"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 2 Xrotation xrotation", "given twice"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 0 JOINT A { OFFSET 0 0 0 CHANNELS 0 } }",
         "joint 'A' appears twice"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 0 Joint B", "'JOINT', 'End Site' or '}' expected"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 0 }\nROOT B", "a second ROOT"},
        {"HIERARCHY\nROOT A\n{ OFFSET 0 0 0 CHANNELS 0", "ends inside joint 'A'"},
    };
    for (size_t i = 0; i < sizeof hier / sizeof hier[0]; i++) {
        sodnf_bvh_t *b = parse(hier[i].text, err);
        if (b || !strstr(err, hier[i].says))
            fail_msg("hierarchy case %zu: %s (want '%s')", i, b ? "accepted" : err, hier[i].says);
    }
    /* deep nesting is refused, not recursed into without bound */
    size_t cap = 300 * 48 + 64, l = 0;
    char *deep = malloc(cap);
    l += (size_t)snprintf(deep + l, cap - l, "HIERARCHY\nROOT J0\n{ OFFSET 0 0 0 CHANNELS 0\n");
    for (int i = 1; i < 300; i++)
        l += (size_t)snprintf(deep + l, cap - l, "JOINT J%d { OFFSET 0 0 0 CHANNELS 0\n", i);
    sodnf_bvh_t *b = parse(deep, err);
    assert_null(b);
    assert_non_null(strstr(err, "nested deeper than 256"));
    free(deep);
}

/* A whole file, malloc'ed and terminated. */
static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("%s: cannot open (tests run from the repository's top)", path);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    rewind(f);
    char *t = malloc((size_t)n + 1);
    assert_non_null(t);
    assert_int_equal(fread(t, 1, (size_t)n, f), (size_t)n);
    t[n] = 0;
    fclose(f);
    return t;
}

static sodnf_bvh_t *parse_file(const char *path)
{
    char *t = read_all(path), err[256];
    assert_non_null(t);
    sodnf_bvh_t *b = sodnf_bvh_parse(t, strlen(t), err, sizeof err);
    if (!b)
        fail_msg("%s: %s", path, err);
    free(t);
    return b;
}

static double dist(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* Real files (tests/fixtures/README.md): the CMU conversion and assimp's
 * boxing motion. Checked against the text itself: the root's position is
 * its first three channel values (its OFFSET is 0); bones are rigid, so
 * every frame's bone lengths are the first frame's (1e-9 of the length). */
static void test_real_files(void **state)
{
    (void)state;
    static const struct {
        const char *path, *naming, *shoulder, *elbow, *wrist;
        int frames, declared;
        double dt;
    } f[] = {{"tests/fixtures/bvh/cmu_01_01.bvh", "cmu", "RightArm", "RightForeArm", "RightHand", 120, 120, 8 / 120.0},
             {"tests/fixtures/bvh/boxing_toes.bvh", "collar", "RightShoulder", "RightElbow", "RightWrist", 120, 119,
              0.04}};
    for (int i = 0; i < 2; i++) {
        sodnf_bvh_t *b = parse_file(f[i].path);
        assert_int_equal(sodnf_bvh_num_frames(b), f[i].frames);
        assert_int_equal(sodnf_bvh_declared_frames(b), f[i].declared);
        assert_true(fabs(sodnf_bvh_frame_time(b) - f[i].dt) < 1e-6);
        sodnf_bvh_map_t m;
        char err[512];
        for (int arm = 0; arm < 2; arm++)
            if (sodnf_bvh_map_builtin(b, arm, &m, err, sizeof err) < 0)
                fail_msg("%s, arm %d: %s", f[i].path, arm, err);
        assert_int_equal(sodnf_bvh_map_builtin(b, SODNF_ARM_RIGHT, &m, err, sizeof err), 0);
        assert_string_equal(m.name, f[i].naming);
        int s = sodnf_bvh_find(b, f[i].shoulder), e = sodnf_bvh_find(b, f[i].elbow), w = sodnf_bvh_find(b, f[i].wrist);
        assert_true(s >= 0 && e >= 0 && w >= 0);
        assert_int_equal(m.joint[8], s);
        assert_int_equal(m.joint[9], e);
        assert_int_equal(m.joint[10], w);
        /* the motion lines, read here on their own */
        char *t = read_all(f[i].path), *line = strstr(t, "Frame Time:");
        assert_non_null(line);
        line = strchr(line, '\n') + 1;
        int nj = sodnf_bvh_num_joints(b);
        double(*pos)[3] = malloc(sizeof(double[3]) * (size_t)nj), upper0 = 0, fore0 = 0;
        for (int k = 0; k < f[i].frames; k++) {
            double root[3];
            assert_int_equal(sscanf(line, "%lf %lf %lf", &root[0], &root[1], &root[2]), 3);
            line = strchr(line, '\n') + 1;
            sodnf_bvh_positions(b, k, pos);
            assert_true(dist(pos[0], root) < 1e-9);
            double upper = dist(pos[s], pos[e]), fore = dist(pos[e], pos[w]);
            if (k == 0) {
                upper0 = upper;
                fore0 = fore;
                assert_true(upper > 1 && fore > 1); /* cmu units and cm alike */
            }
            assert_true(fabs(upper - upper0) < 1e-9 * upper0);
            assert_true(fabs(fore - fore0) < 1e-9 * fore0);
        }
        free(pos);
        free(t);
        sodnf_bvh_destroy(b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_worked),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_maps),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_real_files),
    };
    return cmocka_run_group_tests_name("bvh", tests, NULL, NULL);
}
