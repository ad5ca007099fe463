#ifndef SODNF_KIN_H
#define SODNF_KIN_H
/*
 * Forward kinematics of the docs/model.md §3 arm chain: from 7 joint angles and a
 * body (link lengths in metres, trunk pose in the camera frame) to the
 * joint positions of a Kinect skeleton. The inverse of arm.c, for the
 * simulator and the benchmarks. (The tests check arm.c against their own,
 * independent forward kinematics, tests/fk.h.)
 */
#include "sodnf/arm.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double spine;     /* SpineMid -> SpineShoulder, m */
    double shoulder;  /* SpineShoulder -> Shoulder, across, m */
    double upper;     /* Shoulder -> Elbow, m */
    double fore;      /* Elbow -> Wrist, m */
    double hand;      /* Wrist -> Hand, m */
    double hand_tip;  /* Wrist -> HandTip, m */
    double thumb;     /* thumb offset from the hand axis, m */
    double R[3][3];   /* trunk axes in camera coordinates, columns x_T y_T z_T */
    double origin[3]; /* SpineMid in camera coordinates, m */
} sodnf_kin_body_t;

/* An adult facing the camera at 2.2 m, upright. */
void sodnf_kin_body_default(sodnf_kin_body_t *b);

/* Joint positions for angles theta (radians, docs/model.md §3 order) of arm `side`,
 * into p (every joint of the set filled: the arm's from the chain, the
 * other arm hanging, the rest at plausible places; all TRACKED). */
void sodnf_kin_pose(const sodnf_kin_body_t *b, const double theta[SODNF_ARM_NUM_ANGLES], int joint_set, int side,
              sodnf_arm_points_t *p);

/* The right-arm chain alone (no other joints): shoulder, elbow, wrist,
 * hand, hand tip positions in the body's frame. The fast path for planning. */
typedef struct {
    double sh[3], el[3], wr[3], hand[3], tip[3];
} sodnf_kin_arm_t;
void sodnf_kin_arm(const sodnf_kin_body_t *b, const double theta[SODNF_ARM_NUM_ANGLES], sodnf_kin_arm_t *out);

/* The hand tip position only (camera frame), for planning. */
/* Both arms of one body: the right arm at thR, the left at thL (each in
 * docs/model.md §3 order, the left's in its own mirrored convention). */
void sodnf_kin_pose_both(const sodnf_kin_body_t *b, const double thR[SODNF_ARM_NUM_ANGLES],
                         const double thL[SODNF_ARM_NUM_ANGLES], int joint_set, sodnf_arm_points_t *p);
void sodnf_kin_hand(const sodnf_kin_body_t *b, const double theta[SODNF_ARM_NUM_ANGLES], int side, double out[3]);

/* Convert to the tracker's float frame. */
void sodnf_kin_to_frame(const sodnf_arm_points_t *p, int64_t utime, int64_t body_id, sodnf_joints_frame_t *f);

#ifdef __cplusplus
}
#endif

#endif
