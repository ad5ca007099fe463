#include "testutil.h"

#include "fk.h"
#include "sodnf/offline/kin.h"

/* kin.c against the tests' own forward kinematics, and through arm.c back
 * to the angles. */
static void test_matches_independent_fk_and_round_trips(void **state)
{
    (void)state;
    srand(99);
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    int sets[] = {SODNF_JOINT_SET_KINECT_V2, SODNF_JOINT_SET_KINECT_V1};
    for (int si = 0; si < 2; si++)
        for (int side = 0; side < 2; side++) {
            sodnf_arm_params_t ap;
            sodnf_arm_params_default(&ap);
            ap.side = side;
            char err[64];
            sodnf_arm_t *a = sodnf_arm_create(&ap, err, sizeof err);
            for (int n = 0; n < 200; n++) {
                double th[7];
                random_angles(th, sets[si]);
                sodnf_arm_points_t p;
                sodnf_kin_pose(&b, th, sets[si], side, &p);
                sodnf_arm_result_t r;
                sodnf_arm_reset(a);
                assert_int_equal(sodnf_arm_compute_points(a, &p, &r), 0);
                for (int k = 0; k < 7; k++)
                    if (sodnf_arm_observable(sets[si]) >> k & 1)
                        assert_close(angdiff(r.theta[k], th[k]), 0, 1e-9);
                /* the arm's joints where tests/fk.h puts them (same lengths) */
                if (sets[si] == SODNF_JOINT_SET_KINECT_V2 && side == SODNF_ARM_RIGHT) {
                    sodnf_arm_points_t q;
                    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
                    pose(th, sets[si], side, I, b.origin, &q);
                    int e = sodnf_joints_find(sodnf_joints_get(sets[si]), "ElbowRight");
                    int w = sodnf_joints_find(sodnf_joints_get(sets[si]), "WristRight");
                    for (int i = 0; i < 3; i++) {
                        /* fk.h drops the shoulder 3 cm: compare bone vectors */
                        double be = p.position[w][i] - p.position[e][i];
                        double bq = q.position[w][i] - q.position[e][i];
                        assert_close(be, bq, 1e-12);
                    }
                }
            }
            sodnf_arm_destroy(a);
        }
}

/* Both arms from one body, on a rotated trunk: the arm module reads back
 * each arm's posture; the trunk and the right arm are sodnf_kin_pose's. */
static void test_pose_both_round_trips(void **state)
{
    (void)state;
    srand(7);
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    m3 Rb;
    random_rotation(Rb);
    memcpy(b.R, Rb, sizeof b.R);
    sodnf_arm_params_t ap;
    sodnf_arm_params_default(&ap);
    ap.side = SODNF_ARM_BOTH;
    char err[64];
    sodnf_arm_t *a = sodnf_arm_create(&ap, err, sizeof err);
    const sodnf_joint_set_t *set = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    for (int n = 0; n < 200; n++) {
        double thR[7], thL[7];
        random_angles(thR, SODNF_JOINT_SET_KINECT_V2);
        random_angles(thL, SODNF_JOINT_SET_KINECT_V2);
        sodnf_arm_points_t p, right;
        sodnf_kin_pose_both(&b, thR, thL, SODNF_JOINT_SET_KINECT_V2, &p);
        sodnf_kin_pose(&b, thR, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, &right);
        for (int j = 0; j < set->num_joints; j++) {
            int left_arm = 0;
            const sodnf_joints_arm_t *L = &set->arm[SODNF_ARM_LEFT];
            int idx[] = {L->shoulder, L->elbow, L->wrist, L->hand, L->hand_tip, L->thumb};
            for (int k = 0; k < 6; k++)
                left_arm |= idx[k] == j;
            if (!left_arm)
                assert_memory_equal(p.position[j], right.position[j], sizeof p.position[j]);
        }
        sodnf_arm_result_t r;
        sodnf_arm_reset(a);
        assert_int_equal(sodnf_arm_compute_points(a, &p, &r), 0);
        for (int k = 0; k < 7; k++) {
            assert_close(angdiff(r.theta[k], thR[k]), 0, 1e-9);
            assert_close(angdiff(r.theta[7 + k], thL[k]), 0, 1e-9);
        }
    }
    sodnf_arm_destroy(a);
}

static void test_hand_and_frame(void **state)
{
    (void)state;
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    double zero[7] = {0}, h[3];
    sodnf_kin_hand(&b, zero, SODNF_ARM_RIGHT, h);
    /* arm hanging: the hand tip straight below the shoulder */
    assert_close(h[0], b.shoulder, 1e-12);
    assert_close(h[1], b.spine - b.upper - b.fore - b.hand_tip, 1e-12);
    assert_close(h[2], b.origin[2], 1e-12);
    sodnf_kin_hand(&b, zero, SODNF_ARM_LEFT, h);
    assert_close(h[0], -b.shoulder, 1e-12);
    sodnf_arm_points_t p;
    sodnf_kin_pose(&b, zero, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, &p);
    sodnf_joints_frame_t f;
    sodnf_kin_to_frame(&p, 77, 3, &f);
    assert_int_equal(f.utime, 77);
    assert_int_equal(f.num_joints, 25);
    for (int j = 0; j < 25; j++) {
        assert_int_equal(f.state[j], SODNF_JOINT_TRACKED);
        for (int i = 0; i < 3; i++)
            assert_false(isnan(f.position[j][i]));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_independent_fk_and_round_trips),
        cmocka_unit_test(test_pose_both_round_trips),
        cmocka_unit_test(test_hand_and_frame),
    };
    return cmocka_run_group_tests_name("kin", tests, NULL, NULL);
}
