/*
 * Forward kinematics of an anthropomorphic arm and trunk (docs/model.md
 * §3's chain): joint positions from the 7 angles of one or both arms.
 */
#include "sodnf/offline/kin.h"

#include <math.h>
#include <string.h>

typedef double m3[3][3];

static void rot(int axis, double t, m3 R)
{
    double c = cos(t), s = sin(t);
    memset(R, 0, sizeof(m3));
    R[axis][axis] = 1;
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    R[i][i] = c;
    R[i][j] = -s;
    R[j][i] = s;
    R[j][j] = c;
}

static void mul(m3 A, m3 B, m3 O)
{
    m3 T;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            T[r][c] = A[r][0] * B[0][c] + A[r][1] * B[1][c] + A[r][2] * B[2][c];
    memcpy(O, T, sizeof T);
}

/* p = base + len * column col of A */
static void along(const double *base, m3 A, int col, double len, double *p)
{
    for (int i = 0; i < 3; i++)
        p[i] = base[i] + len * A[i][col];
}

void sodnf_kin_body_default(sodnf_kin_body_t *b)
{
    b->spine = 0.25;
    b->shoulder = 0.18;
    b->upper = 0.30;
    b->fore = 0.27;
    b->hand = 0.07;
    b->hand_tip = 0.15;
    b->thumb = 0.05;
    /* facing the camera: the person's right (x_T) is camera +x, up is +y,
     * and z_T = x_T x y_T points towards the camera (-z) */
    m3 R = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    memcpy(b->R, R, sizeof R);
    b->origin[0] = 0;
    b->origin[1] = 0;
    b->origin[2] = 2.2;
}

typedef struct {
    double SM[3], SS[3], Sh[3], E[3], W[3], H[3], HT[3], Th[3];
} chain_t;

static void chain(const sodnf_kin_body_t *b, const double th[7], chain_t *c)
{
    m3 RT, Rx, Rz, Ry, RU, RF, RH, t;
    memcpy(RT, b->R, sizeof RT);
    memcpy(c->SM, b->origin, sizeof c->SM);
    along(c->SM, RT, 1, b->spine, c->SS);
    along(c->SS, RT, 0, b->shoulder, c->Sh);
    rot(0, th[SODNF_ARM_ALPHA], Rx);
    rot(2, th[SODNF_ARM_BETA], Rz);
    rot(1, th[SODNF_ARM_GAMMA], Ry);
    mul(RT, Rx, t);
    mul(t, Rz, t);
    mul(t, Ry, RU);
    along(c->Sh, RU, 1, -b->upper, c->E);
    rot(0, th[SODNF_ARM_EPS], Rx);
    mul(RU, Rx, RF);
    along(c->E, RF, 1, -b->fore, c->W);
    rot(1, th[SODNF_ARM_RHO], Ry);
    rot(0, th[SODNF_ARM_PHI], Rx);
    rot(2, th[SODNF_ARM_PSI], Rz);
    mul(RF, Ry, t);
    mul(t, Rx, t);
    mul(t, Rz, RH);
    along(c->W, RH, 1, -b->hand, c->H);
    along(c->W, RH, 1, -b->hand_tip, c->HT);
    double tmp[3];
    along(c->W, RH, 1, -0.4 * b->hand_tip, tmp);
    along(tmp, RH, 2, -b->thumb, c->Th);
}

void sodnf_kin_arm(const sodnf_kin_body_t *b, const double theta[7], sodnf_kin_arm_t *o)
{
    chain_t c;
    chain(b, theta, &c);
    memcpy(o->sh, c.Sh, sizeof o->sh);
    memcpy(o->el, c.E, sizeof o->el);
    memcpy(o->wr, c.W, sizeof o->wr);
    memcpy(o->hand, c.H, sizeof o->hand);
    memcpy(o->tip, c.HT, sizeof o->tip);
}

void sodnf_kin_hand(const sodnf_kin_body_t *b, const double theta[7], int side, double out[3])
{
    chain_t c;
    chain(b, theta, &c);
    memcpy(out, c.HT, sizeof c.HT);
    if (side == SODNF_ARM_LEFT)
        out[0] = 2 * b->origin[0] - out[0];
}

void sodnf_kin_pose(const sodnf_kin_body_t *b, const double theta[7], int joint_set, int side,
              sodnf_arm_points_t *p)
{
    const sodnf_joint_set_t *set = sodnf_joints_get(joint_set);
    memset(p, 0, sizeof *p);
    if (!set)
        return;
    p->joint_set = set->id;
    p->num_joints = set->num_joints;
    /* The body in its own (right-arm) coordinates; a left arm is the mirror
     * image, so build the mirrored body and mirror every point back. */
    chain_t c;
    chain(b, theta, &c);
    static const double hang[7] = {0, 0, 0, 0.1, 0, 0, 0};
    chain_t o;
    chain(b, hang, &o); /* the other arm, hanging (mirrored below) */
    for (int j = 0; j < set->num_joints && j < SODNF_JOINTS_MAX; j++) {
        p->state[j] = SODNF_JOINT_TRACKED;
        for (int i = 0; i < 3; i++) /* legs, head: below and above the spine */
            p->position[j][i] = b->origin[i] + b->R[i][1] * (j < 3 ? 0.4 : -0.5);
    }
    const sodnf_joints_arm_t *J = &set->arm[side], *K = &set->arm[1 - side];
    struct {
        int idx;
        const double *v;
        int mirror; /* the other arm: reflected across the body's midplane */
    } put[] = {{J->spine_mid, c.SM, 0}, {J->spine_shoulder, c.SS, 0}, {J->shoulder, c.Sh, 0},
               {J->elbow, c.E, 0},      {J->wrist, c.W, 0},         {J->hand, c.H, 0},
               {J->hand_tip, c.HT, 0},  {J->thumb, c.Th, 0},        {K->shoulder, o.Sh, 1},
               {K->elbow, o.E, 1},      {K->wrist, o.W, 1},         {K->hand, o.H, 1},
               {K->hand_tip, o.HT, 1},  {K->thumb, o.Th, 1}};
    for (size_t k = 0; k < sizeof put / sizeof put[0]; k++) {
        if (put[k].idx < 0)
            continue;
        double v[3];
        memcpy(v, put[k].v, sizeof v);
        if (put[k].mirror) { /* reflect across the plane through SM normal to x_T */
            double d = 0;
            for (int i = 0; i < 3; i++)
                d += (v[i] - b->origin[i]) * b->R[i][0];
            for (int i = 0; i < 3; i++)
                v[i] -= 2 * d * b->R[i][0];
        }
        for (int i = 0; i < 3; i++)
            p->position[put[k].idx][i] = v[i];
    }
    if (side == SODNF_ARM_LEFT) /* the whole body mirrored in camera x */
        for (int j = 0; j < set->num_joints && j < SODNF_JOINTS_MAX; j++)
            p->position[j][0] = 2 * b->origin[0] - p->position[j][0];
}

void sodnf_kin_to_frame(const sodnf_arm_points_t *p, int64_t utime, int64_t body_id, sodnf_joints_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->utime = utime;
    f->body_id = body_id;
    f->joint_set = p->joint_set;
    f->num_joints = p->num_joints;
    for (int j = 0; j < SODNF_JOINTS_MAX; j++) {
        f->state[j] = p->state[j];
        for (int i = 0; i < 3; i++)
            f->position[j][i] = (float)p->position[j][i];
    }
}

void sodnf_kin_pose_both(const sodnf_kin_body_t *b, const double thR[7], const double thL[7], int joint_set,
                         sodnf_arm_points_t *p)
{
    sodnf_kin_pose(b, thR, joint_set, SODNF_ARM_RIGHT, p);
    const sodnf_joint_set_t *set = sodnf_joints_get(joint_set);
    if (!set)
        return;
    /* the left arm: the right arm of this body's camera-x mirror image
     * (trunk S R S, S = diag(-1, 1, 1)), mirrored back by kin_pose, so it
     * hangs from the same trunk */
    sodnf_kin_body_t m = *b;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            m.R[r][c] = b->R[r][c] * (r == 0 ? -1 : 1) * (c == 0 ? -1 : 1);
    sodnf_arm_points_t l;
    sodnf_kin_pose(&m, thL, joint_set, SODNF_ARM_LEFT, &l);
    const sodnf_joints_arm_t *L = &set->arm[SODNF_ARM_LEFT];
    int idx[] = {L->shoulder, L->elbow, L->wrist, L->hand, L->hand_tip, L->thumb};
    for (size_t k = 0; k < sizeof idx / sizeof idx[0]; k++)
        if (idx[k] >= 0)
            memcpy(p->position[idx[k]], l.position[idx[k]], sizeof p->position[0]);
}
