/* The joint sets: names and the joints the angle module needs, against the
 * SDKs' own orders written out by hand. */
#include "testutil.h"

#include "sodnf/joints.h"

static void test_required(void **state)
{
    (void)state;
    int need[SODNF_JOINTS_REQUIRED_MAX];
    /* Kinect v2: SpineMid 1, SpineShoulder 20, ShoulderRight 8, ElbowRight 9, WristRight 10 */
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    assert_int_equal(sodnf_joints_required(v2, SODNF_ARM_RIGHT, need), 5);
    int want_v2[] = {1, 20, 8, 9, 10};
    for (int i = 0; i < SODNF_JOINTS_REQUIRED; i++)
        assert_int_equal(need[i], want_v2[i]);
    assert_string_equal(v2->names[need[4]], "WristRight");
    /* Kinect v1, left: Spine 1, ShoulderCenter 2, ShoulderLeft 4, ElbowLeft 5, WristLeft 6 */
    const sodnf_joint_set_t *v1 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V1);
    assert_int_equal(sodnf_joints_required(v1, SODNF_ARM_LEFT, need), 5);
    int want_v1[] = {1, 2, 4, 5, 6};
    for (int i = 0; i < SODNF_JOINTS_REQUIRED; i++)
        assert_int_equal(need[i], want_v1[i]);
    assert_string_equal(v1->names[need[1]], "ShoulderCenter");
    /* both (v2): the trunk, the right arm, then ShoulderLeft 4, ElbowLeft 5, WristLeft 6 */
    assert_int_equal(sodnf_joints_required(v2, SODNF_ARM_BOTH, need), 8);
    int want_both[] = {1, 20, 8, 9, 10, 4, 5, 6};
    for (int i = 0; i < 8; i++)
        assert_int_equal(need[i], want_both[i]);
}

static void test_lookup(void **state)
{
    (void)state;
    assert_non_null(sodnf_joints_by_name("kinect_v2"));
    assert_null(sodnf_joints_by_name("kinect_v3"));
    assert_null(sodnf_joints_get(99));
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    assert_int_equal(sodnf_joints_find(v2, "ThumbRight"), 24);
    assert_int_equal(sodnf_joints_find(v2, "thumbright"), -1); /* exact names */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_required),
        cmocka_unit_test(test_lookup),
    };
    return cmocka_run_group_tests_name("joints", tests, NULL, NULL);
}
