/* The Azure Kinect and MediaPipe JSON readers and the joint-set maps
 * behind them: round trips from known angles, several bodies, and the
 * refusals. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skelfmt.h"
#include "sodnf/arm.h"
#include "sodnf/offline/bodyjson.h"

static void check_angles(const sf_poses_t *P, const sodnf_bodies_t *B, int every, int64_t t0)
{
    sodnf_arm_params_t ap;
    sodnf_arm_params_default(&ap);
    ap.side = P->side;
    char err[128];
    sodnf_arm_t *a = sodnf_arm_create(&ap, err, sizeof err);
    assert_int_equal(B->n, P->n * every);
    for (int t = 0; t < P->n; t++) {
        const sodnf_joints_frame_t *fr = &B->f[t * every];
        assert_int_equal(fr->utime, t0 + llround(1e6 * t * P->dt));
        sodnf_arm_result_t r;
        sodnf_arm_reset(a);
        assert_int_equal(sodnf_arm_compute(a, fr, &r), 0);
        for (int k = 0; k < 7; k++)
            assert_close(angdiff(r.theta[k], P->th[t][k]), 0, 1e-4);
    }
    sodnf_arm_destroy(a);
}

static char *render(void (*w)(const sf_poses_t *, int, FILE *), const sf_poses_t *P, int arg, size_t *len)
{
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    w(P, arg, f);
    fclose(f);
    return text;
}

static void test_azure_round_trip(void **state)
{
    (void)state;
    static sf_poses_t P;
    for (int side = 0; side < 2; side++) {
        sf_make(&P, 150, side, 1, 21 + side);
        size_t len;
        char *text = render(sf_write_azure, &P, side /* the left-arm run has a second body */, &len);
        sodnf_bodies_t B;
        char err[256];
        if (sodnf_azure_read(text, len, 0.001, &B, err, sizeof err) < 0)
            fail_msg("%s", err);
        free(text);
        assert_int_equal(B.frames, 150);
        assert_int_equal(B.max_bodies, 1 + side);
        for (int k = 0; k < 25; k++)
            assert_int_equal(B.have[k], 1);
        check_angles(&P, &B, 1 + side, 500000);
        /* ids kept, the second body beside the first */
        assert_int_equal(B.f[0].body_id, 3);
        if (side) {
            assert_int_equal(B.f[1].body_id, 7);
            assert_close(B.f[1].position[4][0], B.f[0].position[4][0] - 1.5, 1e-5);
        }
        sodnf_bodies_free(&B);
    }
}

static void test_mediapipe_round_trip(void **state)
{
    (void)state;
    static sf_poses_t P;
    for (int form = 0; form < 2; form++) {
        sf_make(&P, 150, form, 1, 31 + form);
        size_t len;
        char *text = render(sf_write_mediapipe, &P, form, &len);
        sodnf_bodies_t B;
        char err[256];
        if (sodnf_mediapipe_read(text, len, 1, 0.5, &B, err, sizeof err) < 0)
            fail_msg("%s", err);
        free(text);
        check_angles(&P, &B, 1, 0);
        /* the trunk frame's joints are made, not given */
        assert_int_equal(B.f[0].state[20], SODNF_JOINT_TRACKED);
        assert_int_equal(B.f[0].state[2], SODNF_JOINT_NOT_TRACKED); /* no neck */
        sodnf_bodies_free(&B);
    }
}

static void test_mediapipe_details(void **state)
{
    (void)state;
    char lm[4096] = "", err[256];
    size_t l = 0;
    for (int j = 0; j < 33; j++)
        l += (size_t)snprintf(lm + l, sizeof lm - l, "%s[0.%02d, -0.5, 0.1, %s]", j ? "," : "", j,
                              j == 13 ? "0.3" : "0.9");
    char doc[16384];
    /* two people in one frame, a frame with nobody, time in seconds */
    snprintf(doc, sizeof doc, "{\"frames\": [{\"time\": 0.5, \"pose_world_landmarks\": [[%s], [%s]]},"
                              " {\"time\": 0.6, \"pose_world_landmarks\": null}]}",
             lm, lm);
    sodnf_bodies_t B;
    if (sodnf_mediapipe_read(doc, strlen(doc), 1, 0.5, &B, err, sizeof err) < 0)
        fail_msg("%s", err);
    assert_int_equal(B.n, 2);
    assert_int_equal(B.frames, 2);
    assert_int_equal(B.empty_frames, 1);
    assert_int_equal(B.f[1].body_id, 2);
    assert_int_equal(B.f[0].utime, 500000);
    /* left_elbow (13) at visibility 0.3 < 0.5: ElbowLeft not tracked */
    assert_int_equal(B.f[0].state[5], SODNF_JOINT_NOT_TRACKED);
    assert_int_equal(B.f[0].state[9], SODNF_JOINT_TRACKED);
    /* axes: x right -> left, y down -> up; SpineShoulder between the shoulders */
    assert_close(B.f[0].position[20][0], -0.5 * (0.11 + 0.12), 1e-6);
    assert_close(B.f[0].position[20][1], 0.5, 1e-6);
    assert_close(B.f[0].position[20][2], 0.1, 1e-6);
    sodnf_bodies_free(&B);

    static const struct {
        const char *text, *says;
    } bad[] = {
        {"{\"a\": 1}", "neither an array of frames"},
        {"[{\"pose_world_landmarks\": []}]", "frame 1 (line 1): no time"},
        {"[{\"time\": 0, \"pose_landmarks\": []}]", "image landmarks"},
        {"[{\"time\": 0, \"other\": []}]", "no \"pose_world_landmarks\""},
        {"[{\"time\": 0, \"pose_world_landmarks\": [[1,2,3]]}]", "1 landmarks, MediaPipe Pose has 33"},
        {"[{\"time\": 1, \"pose_world_landmarks\": []}, {\"time\": 0, \"pose_world_landmarks\": []}]",
         "frame 2 (line 1): its time goes back"},
        {"[1, 2", "not JSON: line 1, column 6"},
        {"[{\"time\": 0, \"pose_world_landmarks\": [[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],"
         "[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],[],"
         "[],[],[],[],[],[],[],[],[],[]]}]",
         "65 people, more than 64"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sodnf_bodies_t X;
        if (sodnf_mediapipe_read(bad[i].text, strlen(bad[i].text), 1, 0.5, &X, err, sizeof err) == 0 ||
            !strstr(err, bad[i].says))
            fail_msg("case %zu: '%s' (want '%s')", i, err, bad[i].says);
        assert_null(X.f);
    }
    /* 21 landmarks: a hand, said so */
    l = 0;
    for (int j = 0; j < 21; j++)
        l += (size_t)snprintf(lm + l, sizeof lm - l, "%s[0, 0, 0]", j ? "," : "");
    snprintf(doc, sizeof doc, "[{\"time\": 0, \"pose_world_landmarks\": [%s]}]", lm);
    assert_int_equal(sodnf_mediapipe_read(doc, strlen(doc), 1, 0.5, &B, err, sizeof err), -1);
    assert_non_null(strstr(err, "21 is a hand"));
}

static void test_azure_refusals(void **state)
{
    (void)state;
    char err[256];
    static const struct {
        const char *text, *says;
    } bad[] = {
        {"{\"frames\": []}", "no \"joint_names\" and \"frames\""},
        {"{\"joint_names\": [\"SpineBase\"], \"frames\": []}", "'SpineBase' is not one of the body tracking"},
        {"{\"joint_names\": [\"NECK\", \"NECK\"], \"frames\": []}", "NECK appears twice"},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"bodies\": []}]}", "frame 1 (line 1): no numeric"},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"timestamp_usec\": 5, \"bodies\": [{\"joint_positions\": "
         "[[1,2,3]]}]}]}",
         "frame 1, body 1: no integer \"body_id\""},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"timestamp_usec\": 5, \"bodies\": [{\"body_id\": 1, "
         "\"joint_positions\": [[1,2,3],[4,5,6]]}]}]}",
         "2 joint_positions, joint_names has 1"},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"timestamp_usec\": 5, \"bodies\": [{\"body_id\": 1, "
         "\"joint_positions\": [[1,2]]}]}]}",
         "joint NECK is not [x, y, z]"},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"timestamp_usec\": 5, \"bodies\": []}, "
         "{\"timestamp_usec\": 4, \"bodies\": []}]}",
         "timestamp_usec 4 goes back from 5"},
        {"{\"joint_names\": [\"NECK\"], \"frames\": [{\"timestamp_usec\": 5, \"bodies\": [{\"body_id\": 1, "
         "\"joint_positions\": [[1,2,3]], \"confidence_level\": [7]}]}]}",
         "confidence_level of NECK is not 0..3"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        sodnf_bodies_t X;
        if (sodnf_azure_read(bad[i].text, strlen(bad[i].text), 0.001, &X, err, sizeof err) == 0 ||
            !strstr(err, bad[i].says))
            fail_msg("case %zu: '%s' (want '%s')", i, err, bad[i].says);
        assert_null(X.f);
    }
    /* a file without the elbows: what is there is read, have[] says what is not */
    const char *some = "{\"joint_names\": [\"SPINE_NAVAL\", \"SPINE_CHEST\", \"SHOULDER_LEFT\"], \"frames\": "
                       "[{\"timestamp_usec\": 5, \"bodies\": [{\"body_id\": 2, \"joint_positions\": "
                       "[[0,0,2000],[0,-300,2000],[150,-300,2000]], \"confidence_level\": [3, 1, 0]}]}]}";
    sodnf_bodies_t B;
    if (sodnf_azure_read(some, strlen(some), 0.001, &B, err, sizeof err) < 0)
        fail_msg("%s", err);
    assert_int_equal(B.have[1], 1);  /* SpineMid from SPINE_NAVAL (either spelling) */
    assert_int_equal(B.have[20], 1); /* SpineShoulder from SPINE_CHEST */
    assert_int_equal(B.have[5], 0);  /* no ElbowLeft */
    assert_int_equal(B.f[0].state[1], SODNF_JOINT_TRACKED);
    assert_int_equal(B.f[0].state[20], SODNF_JOINT_INFERRED);
    assert_int_equal(B.f[0].state[4], SODNF_JOINT_NOT_TRACKED);
    assert_close(B.f[0].position[20][1], 0.3, 1e-6); /* y down -> up, mm -> m */
    int src[4];
    sodnf_remap_sources(sodnf_remap_get(SODNF_REMAP_AZURE), 5, src);
    assert_string_equal(sodnf_remap_get(SODNF_REMAP_AZURE)->names[src[0]], "ELBOW_LEFT");
    sodnf_bodies_free(&B);
}

static void test_openni_names(void **state)
{
    (void)state;
    const sodnf_remap_t *r = sodnf_remap_by_name("openni");
    assert_non_null(r);
    assert_int_equal(r->num_joints, 15);
    /* NiTE's enum names and ours alike */
    assert_int_equal(sodnf_remap_find(r, "JOINT_LEFT_HAND"), 5);
    assert_int_equal(sodnf_remap_find(r, "lefthand"), 5);
    assert_int_equal(sodnf_remap_find(r, "LeftWrist"), -1);
    /* the hand ends the forearm: it is the Kinect wrist, and no hand */
    double pos[15][3] = {{0}};
    int st[15];
    for (int j = 0; j < 15; j++) {
        st[j] = SODNF_JOINT_TRACKED;
        pos[j][0] = j;
    }
    sodnf_joints_frame_t f;
    sodnf_remap_to_v2(r, (const double(*)[3])pos, st, &f);
    assert_close(f.position[6][0], 5, 0);  /* WristLeft <- LeftHand */
    assert_close(f.position[1][0], 2, 0);  /* SpineMid <- Torso */
    assert_close(f.position[20][0], 1, 0); /* SpineShoulder <- Neck */
    assert_close(f.position[0][0], 10.5, 0); /* SpineBase between the hips */
    assert_int_equal(f.state[7], SODNF_JOINT_NOT_TRACKED);
    assert_int_equal(f.state[21], SODNF_JOINT_NOT_TRACKED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_azure_round_trip),
        cmocka_unit_test(test_mediapipe_round_trip),
        cmocka_unit_test(test_mediapipe_details),
        cmocka_unit_test(test_azure_refusals),
        cmocka_unit_test(test_openni_names),
    };
    return cmocka_run_group_tests_name("bodyjson", tests, NULL, NULL);
}
