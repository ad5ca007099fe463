#ifndef SODNF_ARM_H
#define SODNF_ARM_H
/*
 * The 7 arm angles of one skeleton frame (docs/model.md §3), in radians:
 *
 *   upper arm  R_U = R_T Rot(x,alpha) Rot(z,beta) Rot(y,gamma)
 *   forearm    R_F = R_U Rot(x,eps)
 *   hand       R_H = R_F Rot(y,rho) Rot(x,phi) Rot(z,psi)
 *
 * Every bone points along -y of its own frame; zero is the arm hanging
 * straight down. The left arm is the right arm's equations on points whose
 * camera x is mirrored.
 *
 * Real tracker corrections: every computed angle is unwrapped against the
 * previous frame's value (within (-2 pi, 2 pi]: beyond that it goes back
 * to its principal value, so noise cannot make it drift turn by turn); near a singularity (|cos beta| for alpha, sin eps
 * for gamma, |cos phi| for rho and psi, |cos psi| for phi with a v1 hand)
 * the last valid value is held; a frame whose needed joints are unusable is
 * rejected with a counted reason and changes no state. Missing or degenerate
 * hand joints only hold the wrist angles.
 *
 * Two arms (side both): a frame holds two arm slots, the right arm in slot
 * 0 and the left in slot 1; slot s's angle k is theta[s * 7 + k], and its
 * bits in the masks are shifted the same way. Each arm is computed, held
 * and unwrapped on its own; the frame is accepted when at least one arm is
 * (the other's angles are then not valid in this frame, arm_reject says
 * why), and rejected when neither is. One arm (right or left) uses slot 0
 * alone.
 */
#include <stdint.h>

#include "sodnf/config.h"
#include "sodnf/joints.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { SODNF_ARM_ALPHA, SODNF_ARM_BETA, SODNF_ARM_GAMMA, SODNF_ARM_EPS, SODNF_ARM_RHO, SODNF_ARM_PHI, SODNF_ARM_PSI, SODNF_ARM_NUM_ANGLES };
/* side: one arm (SODNF_ARM_RIGHT, SODNF_ARM_LEFT of joints.h) or both
 * (SODNF_ARM_BOTH) */
#define SODNF_ARM_MAX_ARMS 2
/* angles of one frame, both slots: the stride of every buffer of frames */
#define SODNF_ARM_FRAME_ANGLES (SODNF_ARM_MAX_ARMS * SODNF_ARM_NUM_ANGLES)

typedef enum {
    SODNF_ARM_OK = 0,
    SODNF_ARM_REJECT_JOINT_SET,   /* unknown joint set id, or a joint count not the set's */
    SODNF_ARM_REJECT_NOT_TRACKED, /* a needed joint is not tracked */
    SODNF_ARM_REJECT_INFERRED,    /* a needed joint is only inferred and accept_inferred is off */
    SODNF_ARM_REJECT_NONFINITE,   /* NaN or infinity in a needed joint */
    SODNF_ARM_REJECT_FAR,         /* a needed joint further than max_range from the camera */
    SODNF_ARM_REJECT_BONE,        /* a bone, or the shoulder's offset from the trunk axis, shorter than min_bone */
    SODNF_ARM_REJECT_COUNT
} sodnf_arm_reject_t;

typedef struct {
    int side;            /* SODNF_ARM_RIGHT, SODNF_ARM_LEFT or SODNF_ARM_BOTH */
    int accept_inferred; /* 1: inferred joints count as usable */
    double max_range;    /* metres from the camera origin */
    double min_bone;     /* metres */
    double singular_deg; /* degrees from a singularity where values are held */
} sodnf_arm_params_t;

typedef struct {
    /* radians, docs/model.md §3 order, slot s at s * 7; 0 where not valid */
    double theta[SODNF_ARM_FRAME_ANGLES];
    unsigned valid;               /* bit s*7+k: theta[s*7+k] is usable (computed or held) */
    unsigned held;                /* bit s*7+k: ... is the last valid value, held */
    int reject;                   /* sodnf_arm_reject_t; SODNF_ARM_OK when accepted */
    int arms;                     /* slots in use: 1, or 2 with side both */
    int side[SODNF_ARM_MAX_ARMS]; /* slot -> SODNF_ARM_RIGHT or SODNF_ARM_LEFT */
    int arm_reject[SODNF_ARM_MAX_ARMS]; /* per slot: SODNF_ARM_OK or why it was not computed */
    unsigned hands;               /* bit s: hand[s] is known (its arm was computed) */
    double hand[SODNF_ARM_MAX_ARMS][3]; /* hand (else wrist) position, camera frame, metres */
} sodnf_arm_result_t;

typedef struct sodnf_arm sodnf_arm_t;

/* side right, inferred accepted, max_range 10 m, min_bone 0.01 m,
 * singular_deg 10. */
void sodnf_arm_params_default(sodnf_arm_params_t *p);
int sodnf_arm_params_validate(const sodnf_arm_params_t *p, char *err, size_t errlen);
const sodnf_config_key_t *sodnf_arm_params_keys(size_t *n);

/* NULL on bad params (message in err) or no memory. */
sodnf_arm_t *sodnf_arm_create(const sodnf_arm_params_t *p, char *err, size_t errlen);
void sodnf_arm_destroy(sodnf_arm_t *a);

/* Angles of one frame. Returns 0 when accepted, -1 when rejected (out->reject
 * says why, no state changes). The counter of a reason counts arms: with
 * side both, an arm not computed in an accepted frame counts too. */
int sodnf_arm_compute(sodnf_arm_t *a, const sodnf_joints_frame_t *f, sodnf_arm_result_t *out);

/* The same in double precision (sodnf_joints_frame_t carries the tracker's
 * float32): for simulators and the forward-kinematics tests. */
typedef struct {
    int joint_set, num_joints;
    double position[SODNF_JOINTS_MAX][3];
    int8_t state[SODNF_JOINTS_MAX];
} sodnf_arm_points_t;
int sodnf_arm_compute_points(sodnf_arm_t *a, const sodnf_arm_points_t *f, sodnf_arm_result_t *out);

/* Forget the previous frame (a new body): no unwrapping or holding across. */
void sodnf_arm_reset(sodnf_arm_t *a);

/* Arms not computed for reason r since create (one arm: frames rejected). */
uint64_t sodnf_arm_rejected(const sodnf_arm_t *a, int r);
/* The same for the arm in slot `slot` alone. */
uint64_t sodnf_arm_rejected_slot(const sodnf_arm_t *a, int slot, int r);
const char *sodnf_arm_reject_name(int r);
const char *sodnf_arm_angle_name(int k);

/* The mask of angles a joint set can observe (v1: all but rho). */
unsigned sodnf_arm_observable(int joint_set);

/* Arm slots of a side (1, or 2 for both), and the arm in slot s. */
int sodnf_arm_slots(int side);
int sodnf_arm_slot_side(int side, int slot);
/* "right", "left", "both" */
const char *sodnf_arm_side_name(int side);

#ifdef __cplusplus
}
#endif

#endif
