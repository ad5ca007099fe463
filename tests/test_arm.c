#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/arm.h"

#include "fk.h"

static sodnf_arm_t *make_arm(int side)
{
    sodnf_arm_params_t p;
    sodnf_arm_params_default(&p);
    p.side = side;
    char err[128];
    sodnf_arm_t *a = sodnf_arm_create(&p, err, sizeof err);
    assert_non_null(a);
    return a;
}

static void test_fk_round_trip(void **state)
{
    (void)state;
    srand(12345);
    int sets[] = {SODNF_JOINT_SET_KINECT_V2, SODNF_JOINT_SET_KINECT_V1};
    for (int si = 0; si < 2; si++)
        for (int side = 0; side < 2; side++) {
            sodnf_arm_t *a = make_arm(side);
            for (int n = 0; n < 500; n++) {
                double th[7], origin[3] = {urand(-1, 1), urand(-0.5, 0.5), urand(1.5, 3.5)};
                m3 RT;
                random_angles(th, sets[si]);
                random_rotation(RT);
                sodnf_arm_points_t pts;
                pose(th, sets[si], side, RT, origin, &pts);
                sodnf_arm_result_t out;
                sodnf_arm_reset(a); /* principal values: compare modulo 2 pi */
                assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
                unsigned want = sodnf_arm_observable(sets[si]);
                assert_int_equal(out.valid, want);
                assert_int_equal(out.held, 0);
                for (int k = 0; k < 7; k++)
                    if (want >> k & 1)
                        assert_close(angdiff(out.theta[k], th[k]), 0, 1e-9);
            }
            sodnf_arm_destroy(a);
        }
}

/* Both arms of one body, each posture its own: slot 0 the right arm's
 * angles, slot 1 the left's, against the tests' own kinematics. */
static void test_fk_round_trip_both(void **state)
{
    (void)state;
    srand(4242);
    int sets[] = {SODNF_JOINT_SET_KINECT_V2, SODNF_JOINT_SET_KINECT_V1};
    for (int si = 0; si < 2; si++) {
        sodnf_arm_t *a = make_arm(SODNF_ARM_BOTH);
        for (int n = 0; n < 500; n++) {
            double thR[7], thL[7], origin[3] = {urand(-1, 1), urand(-0.5, 0.5), urand(1.5, 3.5)};
            m3 RT;
            random_angles(thR, sets[si]);
            random_angles(thL, sets[si]);
            random_rotation(RT);
            sodnf_arm_points_t pts;
            pose_both(thR, thL, sets[si], RT, origin, &pts);
            sodnf_arm_result_t out;
            sodnf_arm_reset(a);
            assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
            unsigned want = sodnf_arm_observable(sets[si]);
            assert_int_equal(out.arms, 2);
            assert_int_equal(out.side[0], SODNF_ARM_RIGHT);
            assert_int_equal(out.side[1], SODNF_ARM_LEFT);
            assert_int_equal(out.valid, want | want << 7);
            assert_int_equal(out.hands, 3);
            for (int k = 0; k < 7; k++)
                if (want >> k & 1) {
                    assert_close(angdiff(out.theta[k], thR[k]), 0, 1e-9);
                    assert_close(angdiff(out.theta[7 + k], thL[k]), 0, 1e-9);
                }
            /* each arm's slot is what that arm alone gives */
            for (int side = 0; side < 2; side++) {
                sodnf_arm_t *one = make_arm(side);
                sodnf_arm_result_t o1;
                assert_int_equal(sodnf_arm_compute_points(one, &pts, &o1), 0);
                for (int k = 0; k < 7; k++)
                    assert_close(o1.theta[k], out.theta[7 * side + k], 0);
                for (int i = 0; i < 3; i++)
                    assert_close(o1.hand[0][i], out.hand[side][i], 0);
                sodnf_arm_destroy(one);
            }
        }
        sodnf_arm_destroy(a);
    }
}

/* Both arms: one arm's joints lost leaves the frame accepted with that
 * arm's angles not valid and counted; both lost rejects the frame. */
static void test_both_one_arm_lost(void **state)
{
    (void)state;
    srand(99);
    sodnf_arm_t *a = make_arm(SODNF_ARM_BOTH);
    double thR[7], thL[7], origin[3] = {0.1, 0.0, 2.5};
    m3 RT;
    random_angles(thR, SODNF_JOINT_SET_KINECT_V2);
    random_angles(thL, SODNF_JOINT_SET_KINECT_V2);
    random_rotation(RT);
    sodnf_arm_points_t pts;
    pose_both(thR, thL, SODNF_JOINT_SET_KINECT_V2, RT, origin, &pts);
    const sodnf_joint_set_t *js = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    pts.state[js->arm[SODNF_ARM_LEFT].elbow] = SODNF_JOINT_NOT_TRACKED;
    sodnf_arm_result_t out;
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_int_equal(out.reject, SODNF_ARM_OK);
    assert_int_equal(out.arm_reject[0], SODNF_ARM_OK);
    assert_int_equal(out.arm_reject[1], SODNF_ARM_REJECT_NOT_TRACKED);
    assert_int_equal(out.valid, 0x7fu);
    assert_int_equal(out.hands, 1);
    for (int k = 0; k < 7; k++)
        assert_close(angdiff(out.theta[k], thR[k]), 0, 1e-9);
    assert_int_equal(sodnf_arm_rejected(a, SODNF_ARM_REJECT_NOT_TRACKED), 1);
    assert_int_equal(sodnf_arm_rejected_slot(a, 1, SODNF_ARM_REJECT_NOT_TRACKED), 1);
    assert_int_equal(sodnf_arm_rejected_slot(a, 0, SODNF_ARM_REJECT_NOT_TRACKED), 0);
    /* the right elbow too: nothing left, the frame is rejected */
    pts.state[js->arm[SODNF_ARM_RIGHT].elbow] = SODNF_JOINT_NOT_TRACKED;
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), -1);
    assert_int_equal(out.reject, SODNF_ARM_REJECT_NOT_TRACKED);
    assert_int_equal(out.valid, 0);
    assert_int_equal(sodnf_arm_rejected(a, SODNF_ARM_REJECT_NOT_TRACKED), 3);
    assert_int_equal(sodnf_arm_rejected_slot(a, 0, SODNF_ARM_REJECT_NOT_TRACKED), 1);
    assert_int_equal(sodnf_arm_rejected_slot(a, 1, SODNF_ARM_REJECT_NOT_TRACKED), 2);
    assert_int_equal(sodnf_arm_rejected_slot(a, 2, SODNF_ARM_REJECT_NOT_TRACKED), 0); /* no such slot */
    /* a joint set it does not know: both arms counted, the frame rejected */
    pts.num_joints = 7;
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), -1);
    assert_int_equal(out.reject, SODNF_ARM_REJECT_JOINT_SET);
    assert_int_equal(sodnf_arm_rejected(a, SODNF_ARM_REJECT_JOINT_SET), 2);
    sodnf_arm_destroy(a);
}

/* The float32 path of real messages: the same to float precision. */
static void test_float_frame(void **state)
{
    (void)state;
    srand(7);
    sodnf_arm_t *a = make_arm(SODNF_ARM_RIGHT);
    for (int n = 0; n < 200; n++) {
        double th[7], origin[3] = {0.2, 0.1, 2.5};
        m3 RT;
        random_angles(th, SODNF_JOINT_SET_KINECT_V2);
        random_rotation(RT);
        sodnf_arm_points_t pts;
        pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, RT, origin, &pts);
        sodnf_joints_frame_t f = {.joint_set = pts.joint_set, .num_joints = pts.num_joints};
        for (int j = 0; j < 25; j++) {
            f.state[j] = pts.state[j];
            for (int i = 0; i < 3; i++)
                f.position[j][i] = (float)pts.position[j][i];
        }
        sodnf_arm_result_t out;
        sodnf_arm_reset(a);
        assert_int_equal(sodnf_arm_compute(a, &f, &out), 0);
        /* float positions ~3e-7 m relative over bones of 3-30 cm, amplified
         * near (but outside) singular poses */
        for (int k = 0; k < 7; k++)
            assert_close(angdiff(out.theta[k], th[k]), 0, 2e-4);
    }
    sodnf_arm_destroy(a);
}

static void test_zero_pose(void **state)
{
    (void)state;
    /* Upright trunk facing the camera, arm straight down, hand down: every
     * angle 0 (docs/model.md §3's zero pose), eps 0 is singular for gamma, so first
     * give one bent frame to have something to hold. */
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, 2}, th[7] = {0.3, 0.2, 0.4, 0.8, 0.1, 0.2, 0.3};
    sodnf_arm_points_t pts;
    sodnf_arm_result_t out;
    sodnf_arm_t *a = make_arm(SODNF_ARM_RIGHT);
    pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    double zero[7] = {0, 0, 0, 0, 0, 0, 0};
    pose(zero, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    /* straight arm: elbow directly below shoulder in camera coordinates */
    int sh = sodnf_joints_find(sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2), "ShoulderRight");
    int el = sodnf_joints_find(sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2), "ElbowRight");
    assert_close(pts.position[el][0], pts.position[sh][0], 1e-12);
    assert_true(pts.position[el][1] < pts.position[sh][1]);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    for (int k = 0; k < 7; k++)
        if (k != SODNF_ARM_GAMMA && k != SODNF_ARM_RHO)
            assert_close(out.theta[k], 0, 1e-12);
    assert_int_equal(out.held, 1u << SODNF_ARM_GAMMA);
    assert_close(out.theta[SODNF_ARM_GAMMA], 0.4, 1e-9);
    /* With the arm straight, humeral roll and wrist roll turn about the same
     * axis: only their sum is observed, and the held gamma leaves rho the
     * rest (0 = 0.4 + -0.4). */
    assert_close(out.theta[SODNF_ARM_GAMMA] + out.theta[SODNF_ARM_RHO], 0, 1e-9);
    sodnf_arm_destroy(a);
}

static void test_singular_hold(void **state)
{
    (void)state;
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, 2};
    sodnf_arm_t *a = make_arm(SODNF_ARM_RIGHT);
    sodnf_arm_points_t pts;
    sodnf_arm_result_t out;
    /* first frame already singular: nothing to hold, the angle is not valid */
    double straight[7] = {0.5, 0.3, 1.0, 0.0, 0.2, 0.1, 0.4};
    pose(straight, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_false(out.valid >> SODNF_ARM_GAMMA & 1);
    assert_close(out.theta[SODNF_ARM_GAMMA], 0, 0);
    for (int k = 0; k < 7; k++)
        assert_false(isnan(out.theta[k]));
    /* a bent frame, then straight again: gamma held */
    double bent[7] = {0.5, 0.3, 1.0, 1.2, 0.2, 0.1, 0.4};
    pose(bent, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_close(out.theta[SODNF_ARM_GAMMA], 1.0, 1e-9);
    straight[2] = -2.0; /* whatever gamma "is" when straight: unobservable */
    pose(straight, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_true(out.held >> SODNF_ARM_GAMMA & 1);
    assert_close(out.theta[SODNF_ARM_GAMMA], 1.0, 1e-9);
    /* arm along the trunk axis (beta = 90 deg): alpha held, nothing NaN */
    double up[7] = {0.7, M_PI / 2, 0.3, 1.0, 0.2, 0.1, 0.4};
    pose(up, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_true(out.held >> SODNF_ARM_ALPHA & 1);
    assert_close(out.theta[SODNF_ARM_ALPHA], 0.5, 1e-9);
    assert_close(out.theta[SODNF_ARM_BETA], M_PI / 2, 1e-6);
    for (int k = 0; k < 7; k++)
        assert_false(isnan(out.theta[k]));
    /* wrist pitch at 90 deg: psi and rho held */
    double pitch[7] = {0.5, 0.3, 1.0, 1.2, 0.9, M_PI / 2, -0.8};
    pose(pitch, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
    assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
    assert_int_equal(out.held, (1u << SODNF_ARM_PSI) | (1u << SODNF_ARM_RHO));
    /* held from the beta = 90 deg frame, where asin near 1 costs ~sqrt(eps) */
    assert_close(out.theta[SODNF_ARM_PSI], 0.4, 1e-6);
    assert_close(out.theta[SODNF_ARM_RHO], 0.2, 1e-6);
    sodnf_arm_destroy(a);
}

static void test_unwrap(void **state)
{
    (void)state;
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, 2};
    sodnf_arm_t *a = make_arm(SODNF_ARM_RIGHT);
    sodnf_arm_points_t pts;
    sodnf_arm_result_t out;
    /* alpha sweeps through +pi: the output keeps going past pi */
    double prev = 0;
    for (int i = 0; i <= 40; i++) {
        double t = 2.6 + i * 0.03; /* 2.6 .. 3.8 rad */
        double th[7] = {t, 0.2, 0.5, 1.0, 0.3, 0.2, 0.1};
        pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
        assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
        assert_close(out.theta[SODNF_ARM_ALPHA], t, 1e-9);
        if (i)
            assert_close(out.theta[SODNF_ARM_ALPHA] - prev, 0.03, 1e-9);
        prev = out.theta[SODNF_ARM_ALPHA];
    }
    assert_true(out.theta[SODNF_ARM_ALPHA] > M_PI);
    /* and the other way through -pi for psi */
    sodnf_arm_reset(a);
    for (int i = 0; i <= 40; i++) {
        double t = -2.6 - i * 0.03;
        double th[7] = {0.4, 0.2, 0.5, 1.0, 0.3, 0.2, t};
        pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
        assert_int_equal(sodnf_arm_compute_points(a, &pts, &out), 0);
        assert_close(out.theta[SODNF_ARM_PSI], t, 1e-9);
    }
    sodnf_arm_destroy(a);
}

static void check_reject(sodnf_arm_t *a, sodnf_arm_points_t *pts, int reason)
{
    sodnf_arm_result_t out;
    uint64_t before = sodnf_arm_rejected(a, reason);
    assert_int_equal(sodnf_arm_compute_points(a, pts, &out), -1);
    assert_int_equal(out.reject, reason);
    assert_int_equal(sodnf_arm_rejected(a, reason), before + 1);
    assert_string_not_equal(sodnf_arm_reject_name(reason), "unknown");
}

static void test_rejections(void **state)
{
    (void)state;
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0, 0, 2}, th[7] = {0.3, 0.2, 0.4, 0.8, 0.1, 0.2, 0.3};
    sodnf_arm_points_t good, p;
    pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &good);
    sodnf_arm_t *a = make_arm(SODNF_ARM_RIGHT);
    const sodnf_joints_arm_t *J = &sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2)->arm[SODNF_ARM_RIGHT];
    sodnf_arm_result_t ok;
    assert_int_equal(sodnf_arm_compute_points(a, &good, &ok), 0);

    p = good;
    p.joint_set = 9;
    check_reject(a, &p, SODNF_ARM_REJECT_JOINT_SET);
    p = good;
    p.num_joints = 20; /* a v2 id with a v1 count */
    check_reject(a, &p, SODNF_ARM_REJECT_JOINT_SET);
    p = good;
    p.state[J->elbow] = SODNF_JOINT_NOT_TRACKED;
    check_reject(a, &p, SODNF_ARM_REJECT_NOT_TRACKED);
    p = good;
    p.position[J->wrist][1] = NAN;
    check_reject(a, &p, SODNF_ARM_REJECT_NONFINITE);
    p = good;
    p.position[J->shoulder][2] = INFINITY;
    check_reject(a, &p, SODNF_ARM_REJECT_NONFINITE);
    p = good;
    p.position[J->spine_mid][2] = 12.0;
    check_reject(a, &p, SODNF_ARM_REJECT_FAR);
    p = good;
    memcpy(p.position[J->elbow], p.position[J->shoulder], sizeof p.position[0]);
    check_reject(a, &p, SODNF_ARM_REJECT_BONE);
    p = good;
    memcpy(p.position[J->spine_shoulder], p.position[J->spine_mid], sizeof p.position[0]);
    check_reject(a, &p, SODNF_ARM_REJECT_BONE);
    /* inferred: accepted by default, rejected when the switch is off */
    p = good;
    p.state[J->wrist] = SODNF_JOINT_INFERRED;
    sodnf_arm_result_t out;
    assert_int_equal(sodnf_arm_compute_points(a, &p, &out), 0);
    sodnf_arm_params_t ap;
    sodnf_arm_params_default(&ap);
    ap.accept_inferred = 0;
    ap.side = SODNF_ARM_RIGHT;
    char err[128];
    sodnf_arm_t *strict = sodnf_arm_create(&ap, err, sizeof err);
    check_reject(strict, &p, SODNF_ARM_REJECT_INFERRED);
    sodnf_arm_destroy(strict);
    /* a joint the arm does not use may be anything */
    p = good;
    p.position[3][0] = NAN; /* Head */
    p.state[15] = SODNF_JOINT_NOT_TRACKED;
    assert_int_equal(sodnf_arm_compute_points(a, &p, &out), 0);
    /* rejected frames changed nothing: the good frame gives the same again */
    assert_int_equal(sodnf_arm_compute_points(a, &good, &out), 0);
    assert_memory_equal(out.theta, ok.theta, sizeof ok.theta);
    /* a missing hand tip only holds the wrist angles */
    p = good;
    p.state[J->hand_tip] = SODNF_JOINT_NOT_TRACKED;
    assert_int_equal(sodnf_arm_compute_points(a, &p, &out), 0);
    assert_int_equal(out.held, (1u << SODNF_ARM_RHO) | (1u << SODNF_ARM_PHI) | (1u << SODNF_ARM_PSI));
    sodnf_arm_destroy(a);
}

static void test_bad_params(void **state)
{
    (void)state;
    sodnf_arm_params_t p;
    char err[128] = "";
    sodnf_arm_params_default(&p);
    p.side = 3;
    assert_null(sodnf_arm_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "side"));
    sodnf_arm_params_default(&p);
    p.min_bone = -1;
    assert_null(sodnf_arm_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "min_bone"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fk_round_trip), cmocka_unit_test(test_float_frame),
        cmocka_unit_test(test_fk_round_trip_both), cmocka_unit_test(test_both_one_arm_lost),
        cmocka_unit_test(test_zero_pose),     cmocka_unit_test(test_singular_hold),
        cmocka_unit_test(test_unwrap),        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_bad_params),
    };
    return cmocka_run_group_tests_name("arm", tests, NULL, NULL);
}
