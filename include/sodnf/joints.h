#ifndef SODNF_JOINTS_H
#define SODNF_JOINTS_H
/*
 * Skeleton joint sets (docs/model.md §2): Kinect v2 (25 joints, SDK order) and the
 * Kinect v1 SDK (20 joints), and the joints each arm needs.
 *
 * A sodnf_joints_frame_t is one body in one camera frame, laid out like the LCM
 * skeleton_t (positions in metres, camera frame; per-joint tracking state),
 * so the daemon copies a decoded message into it and importers and tests
 * fill it directly. The library itself knows nothing of LCM.
 */
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_JOINTS_MAX 25

enum { SODNF_JOINT_SET_KINECT_V2 = 1, SODNF_JOINT_SET_KINECT_V1 = 2 };
enum { SODNF_JOINT_NOT_TRACKED = 0, SODNF_JOINT_INFERRED = 1, SODNF_JOINT_TRACKED = 2 };
enum { SODNF_ARM_RIGHT = 0, SODNF_ARM_LEFT = 1, SODNF_ARM_BOTH = 2 /* a side: both arms */ };

typedef struct {
    int64_t utime;   /* capture time, microseconds */
    int64_t body_id; /* the tracker's id of this person */
    int joint_set;   /* JOINT_SET_* */
    int num_joints;  /* must equal the set's count */
    float position[SODNF_JOINTS_MAX][3];
    int8_t state[SODNF_JOINTS_MAX];
} sodnf_joints_frame_t;

/* The joints one arm's angles are computed from, as indices into the set.
 * -1 where the set has no such joint (v1: hand tip, thumb). */
typedef struct {
    int spine_mid;      /* v1: Spine */
    int spine_shoulder; /* v1: ShoulderCenter */
    int shoulder, elbow, wrist, hand, hand_tip, thumb;
} sodnf_joints_arm_t;

typedef struct {
    int id;
    const char *name;
    int num_joints;
    const char *const *names; /* num_joints entries, SDK order */
    sodnf_joints_arm_t arm[2];      /* [SODNF_ARM_RIGHT], [SODNF_ARM_LEFT] */
} sodnf_joint_set_t;

/* The set with this id, or NULL. */
const sodnf_joint_set_t *sodnf_joints_get(int id);
/* The set with this name ("kinect_v2", "kinect_v1"), or NULL. */
const sodnf_joint_set_t *sodnf_joints_by_name(const char *name);
/* Index of the joint with this SDK name in the set, or -1. */
int sodnf_joints_find(const sodnf_joint_set_t *set, const char *name);

/* The joints the angle module cannot do without (docs/model.md §3): the
 * trunk frame's SpineMid and SpineShoulder and the arm's shoulder, elbow
 * and wrist, in that order, as indices into the set; for SODNF_ARM_BOTH the
 * trunk's two, then the right arm's three, then the left's. Returns how
 * many: SODNF_JOINTS_REQUIRED (one arm) or SODNF_JOINTS_REQUIRED_MAX. */
#define SODNF_JOINTS_REQUIRED 5
#define SODNF_JOINTS_REQUIRED_MAX 8
int sodnf_joints_required(const sodnf_joint_set_t *set, int arm, int need[SODNF_JOINTS_REQUIRED_MAX]);

#ifdef __cplusplus
}
#endif

#endif
