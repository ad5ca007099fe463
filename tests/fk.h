#ifndef SODNF_TEST_FK_H
#define SODNF_TEST_FK_H
/* The tests' own forward kinematics of the arm chain of docs/model.md §3, written from the
 * equations of docs/model.md §3 independently of src/arm.c. Test-only: static helpers. */
#include <stdlib.h>
#include <string.h>

#include "sodnf/arm.h"


typedef double m3[3][3];

static inline void R(int axis, double t, m3 o)
{
    double c = cos(t), s = sin(t);
    memset(o, 0, sizeof(m3));
    if (axis == 0) { /* x */
        o[0][0] = 1;
        o[1][1] = c, o[1][2] = -s, o[2][1] = s, o[2][2] = c;
    } else if (axis == 1) { /* y */
        o[1][1] = 1;
        o[0][0] = c, o[0][2] = s, o[2][0] = -s, o[2][2] = c;
    } else { /* z */
        o[2][2] = 1;
        o[0][0] = c, o[0][1] = -s, o[1][0] = s, o[1][1] = c;
    }
}

static inline void M(m3 a, m3 b, m3 o)
{
    m3 t;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            t[r][c] = a[r][0] * b[0][c] + a[r][1] * b[1][c] + a[r][2] * b[2][c];
    memcpy(o, t, sizeof t);
}

/* p = base + len * (column `col` of A, times sign) */
static inline void along(const double *base, m3 A, int col, double len, double *p)
{
    for (int i = 0; i < 3; i++)
        p[i] = base[i] + len * A[i][col];
}

static inline double urand(double lo, double hi) { return lo + (hi - lo) * rand() / (double)RAND_MAX; }

static inline void random_rotation(m3 o)
{
    m3 a, b, c;
    R(2, urand(-M_PI, M_PI), a);
    R(1, urand(-M_PI, M_PI), b);
    R(0, urand(-M_PI, M_PI), c);
    M(a, b, o);
    M(o, c, o);
}

/* Build the joints of one arm posture (in right-arm convention) and put
 * them into pts for `side`, mirroring x for the left arm. */
static inline void pose(const double th[7], int set, int side, m3 RT, const double *origin,
                 sodnf_arm_points_t *pts)
{
    const sodnf_joint_set_t *js = sodnf_joints_get(set);
    const sodnf_joints_arm_t *J = &js->arm[side];
    double SM[3], SS[3], Sh[3], E[3], W[3], H[3], HT[3], Th[3], tmp[3];
    m3 Rx, Rz, Ry, RU, RF, RH, t;
    memcpy(SM, origin, sizeof SM);
    along(SM, RT, 1, 0.25, SS);      /* y_T up the spine */
    along(SS, RT, 0, 0.18, tmp);     /* x_T towards the shoulder */
    along(tmp, RT, 1, -0.03, Sh);    /* shoulders sit a little below */
    R(0, th[0], Rx);
    R(2, th[1], Rz);
    R(1, th[2], Ry);
    M(RT, Rx, t);
    M(t, Rz, t);
    M(t, Ry, RU);
    along(Sh, RU, 1, -0.30, E);      /* bones along -y */
    R(0, th[3], Rx);
    M(RU, Rx, RF);
    along(E, RF, 1, -0.27, W);
    R(1, th[4], Ry);
    R(0, th[5], Rx);
    R(2, th[6], Rz);
    M(RF, Ry, t);
    M(t, Rx, t);
    M(t, Rz, RH);
    along(W, RH, 1, -0.07, H);
    along(W, RH, 1, -0.15, HT);
    along(W, RH, 1, -0.03, tmp);
    along(tmp, RH, 2, -0.05, Th);    /* thumb off the hand axis towards -z_H */
    memset(pts, 0, sizeof *pts);
    pts->joint_set = set;
    pts->num_joints = js->num_joints;
    for (int j = 0; j < js->num_joints && j < SODNF_JOINTS_MAX; j++) {
        pts->state[j] = SODNF_JOINT_TRACKED;
        for (int i = 0; i < 3; i++) /* unrelated joints: somewhere plausible */
            pts->position[j][i] = origin[i] + 0.1 * (j % 5) - 0.2;
    }
    struct {
        int idx;
        double *p;
    } put[] = {{J->spine_mid, SM}, {J->spine_shoulder, SS}, {J->shoulder, Sh}, {J->elbow, E},
               {J->wrist, W},      {J->hand, H},         {J->hand_tip, HT},  {J->thumb, Th}};
    for (size_t k = 0; k < sizeof put / sizeof put[0]; k++) {
        if (put[k].idx < 0)
            continue;
        for (int i = 0; i < 3; i++)
            pts->position[put[k].idx][i] = put[k].p[i];
        if (side == SODNF_ARM_LEFT)
            pts->position[put[k].idx][0] = -put[k].p[0];
    }
    /* the other shoulder where a body has it (the importers check that a
     * body faces the sensor: a left shoulder on the right is a mirror) */
    int other = js->arm[side == SODNF_ARM_LEFT ? SODNF_ARM_RIGHT : SODNF_ARM_LEFT].shoulder;
    double OS[3];
    along(SS, RT, 0, -0.18, tmp);
    along(tmp, RT, 1, -0.03, OS);
    for (int i = 0; i < 3; i++)
        pts->position[other][i] = i == 0 && side == SODNF_ARM_LEFT ? -OS[0] : OS[i];
}

/* One body, both arms: the right arm's posture thR, the left's thL. The
 * left arm is built as the right arm of the camera-x mirror image of this
 * body (trunk S RT S, origin S origin, S = diag(-1, 1, 1)) and mirrored
 * back, so both arms hang from the same trunk. */
static inline void pose_both(const double thR[7], const double thL[7], int set, m3 RT, const double *origin,
                             sodnf_arm_points_t *pts)
{
    m3 RTm;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            RTm[r][c] = RT[r][c] * (r == 0 ? -1 : 1) * (c == 0 ? -1 : 1);
    double om[3] = {-origin[0], origin[1], origin[2]};
    sodnf_arm_points_t left;
    pose(thR, set, SODNF_ARM_RIGHT, RT, origin, pts);
    pose(thL, set, SODNF_ARM_LEFT, RTm, om, &left);
    const sodnf_joints_arm_t *L = &sodnf_joints_get(set)->arm[SODNF_ARM_LEFT];
    int idx[] = {L->shoulder, L->elbow, L->wrist, L->hand, L->hand_tip, L->thumb};
    for (size_t k = 0; k < sizeof idx / sizeof idx[0]; k++)
        if (idx[k] >= 0)
            memcpy(pts->position[idx[k]], left.position[idx[k]], sizeof pts->position[0]);
}

static inline double angdiff(double a, double b) { return atan2(sin(a - b), cos(a - b)); }

static inline void random_angles(double th[7], int set)
{
    double d = M_PI / 180;
    th[0] = urand(-M_PI, M_PI);           /* alpha: atan2 */
    th[1] = urand(-70 * d, 70 * d);       /* beta: asin, away from +-90 */
    th[2] = urand(-M_PI, M_PI);           /* gamma: atan2 */
    th[3] = urand(15 * d, 165 * d);       /* eps: acos, away from 0 and 180 */
    if (set == SODNF_JOINT_SET_KINECT_V2) {
        th[4] = urand(-M_PI, M_PI);       /* rho: atan2 */
        th[5] = urand(-70 * d, 70 * d);   /* phi: asin */
        th[6] = urand(-M_PI, M_PI);       /* psi: atan2 */
    } else {
        th[4] = 0;                        /* rho unobservable: the v1 hand has no roll */
        th[5] = urand(-M_PI, M_PI);       /* phi: atan2 */
        th[6] = urand(-70 * d, 70 * d);   /* psi: asin */
    }
}

#endif
