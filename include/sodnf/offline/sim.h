#ifndef SODNF_SIM_H
#define SODNF_SIM_H
/*
 * Simulated reach-to-grasp movements (docs/model.md §8, thesis 4.3): an adult's 7-DoF
 * arm (the arm chain of docs/model.md §3, kin.h) reaches from a resting posture to grasp a
 * cylinder on a table, avoiding an obstacle where there is one.
 *
 * Frame: the demonstrator's trunk frame, origin at SpineMid, metres: x to
 * their right, y up, z backwards (so forward, towards the table and the
 * camera, is -z). Table top at y = SODNF_SIM_TABLE_Y.
 *
 * Posture-based planning (Rosenbaum's, as the thesis's simulator): the
 * final posture minimises sum_k lambda_k (theta_k - theta0_k)^2 among
 * postures within the joint limits whose hand tip is at the grasp point
 * with the hand horizontal (a side grasp) (4.14). The movement is a
 * minimum-jerk course in joint space. Where it collides with the obstacle,
 * bounce postures (4.15: the same cost, the hand tip at a bounce point)
 * are tried from a spherical grid round the mid-point of the direct hand
 * path, nearest first, and the first `max_bounces` collision-free ones
 * each give a movement: the direct course plus a there-and-back excursion
 * to the bounce posture (16 s^2 (1-s)^2 at normalised time s).
 */
#include <stdint.h>

#include "sodnf/arm.h"
#include "sodnf/offline/kin.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_SIM_TABLE_Y (-0.25)

typedef struct {
    double lo[SODNF_ARM_NUM_ANGLES], hi[SODNF_ARM_NUM_ANGLES]; /* joint limits, rad */
    double theta0[SODNF_ARM_NUM_ANGLES];                  /* the resting posture */
    double r_upper, r_fore, r_hand;                 /* arm capsule radii, m */
    sodnf_kin_body_t body;
} sodnf_sim_arm_t;

typedef struct {
    char label[4];       /* "a".."j" */
    const char *name;    /* e.g. "TC at CP1 w/SO at OP1" */
    const char *object;  /* "SC" or "TC" */
    const char *position;/* "CP1" or "CP2" */
    const char *obstacle;/* "none", "SO at OP1", ... */
    double target[3];    /* grasp point, trunk frame */
    double cyl[3];       /* target cylinder: x, z of its axis, height */
    int has_obstacle;
    double obs[4];       /* obstacle cylinder: x, z, radius, height */
} sodnf_sim_scenario_t;

/* One planned movement. */
typedef struct {
    double final_[SODNF_ARM_NUM_ANGLES];
    double bounce[SODNF_ARM_NUM_ANGLES];
    int bounced;         /* 0: the direct course */
    double duration;     /* s */
} sodnf_sim_move_t;

void sodnf_sim_arm_default(sodnf_sim_arm_t *a);

/* The ten scenarios a-j of the thesis's Figure 4.2 (index 0..9). */
const sodnf_sim_scenario_t *sodnf_sim_scenario(int i);
int sodnf_sim_scenario_count(void);
int sodnf_sim_scenario_find(const char *label);

/* theta at normalised time s in [0, 1] of movement m from theta0 */
void sodnf_sim_theta_at(const sodnf_sim_arm_t *a, const sodnf_sim_move_t *m, double s, double theta[SODNF_ARM_NUM_ANGLES]);

/* IK of 4.14/4.15: the posture closest (lambda-weighted) to theta0 within
 * the limits with the hand tip at p (and the hand horizontal if
 * horizontal). Returns the position error (m) of the answer in out. */
double sodnf_sim_posture(const sodnf_sim_arm_t *a, const double lambda[SODNF_ARM_NUM_ANGLES], const double p[3],
                   int horizontal, double out[SODNF_ARM_NUM_ANGLES]);

/* Does posture theta hit the scenario's obstacle? (target excluded) */
int sodnf_sim_collides(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const double theta[SODNF_ARM_NUM_ANGLES]);
/* ... anywhere along movement m (checked at `samples` instants)? */
int sodnf_sim_move_collides(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const sodnf_sim_move_t *m, int samples);

/* Plan the movements for one lambda: the direct one if it is free, else up
 * to max_bounces bounce movements. Returns how many were written to out
 * (0 if the target cannot be grasped within the limits). */
int sodnf_sim_plan(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const double lambda[SODNF_ARM_NUM_ANGLES],
             int max_bounces, sodnf_sim_move_t *out);

/* The lambda combination with index i of the 3^7 grid of {1, 10, 100}. */
void sodnf_sim_lambda(int i, double lambda[SODNF_ARM_NUM_ANGLES]);
#define SODNF_SIM_LAMBDA_COMBOS 2187

/* Joint positions (trunk frame) of posture theta: shoulder, elbow, wrist,
 * hand tip; for collision checks and tests. */
void sodnf_sim_arm_points(const sodnf_sim_arm_t *a, const double theta[SODNF_ARM_NUM_ANGLES], double sh[3],
                    double el[3], double wr[3], double tip[3]);

/* Closest distance between segments p0-p1 and q0-q1. */
double sodnf_sim_segment_distance(const double p0[3], const double p1[3], const double q0[3],
                            const double q1[3]);

#ifdef __cplusplus
}
#endif

#endif
