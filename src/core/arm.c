/*
 * The 7 angles of each arm in one skeleton frame (docs/model.md §3), with
 * the real tracker's corrections and counted rejections.
 */
#include "sodnf/arm.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

struct sodnf_arm {
    sodnf_arm_params_t p;
    int arms;
    double sing; /* sin(singular_deg) */
    double prev[SODNF_ARM_FRAME_ANGLES]; /* per slot, as in the result */
    unsigned have_prev;
    uint64_t rejected[SODNF_ARM_REJECT_COUNT];
    uint64_t slot_rejected[SODNF_ARM_MAX_ARMS][SODNF_ARM_REJECT_COUNT];
};

#define K(name, type, lo, hi, unit, doc) {#name, type, offsetof(sodnf_arm_params_t, name), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    {"side", SODNF_CONFIG_ENUM, offsetof(sodnf_arm_params_t, side), 0, 2, "",
     "which arm: one, or both (the vector holds the right arm's angles, then the left's)", "right|left|both"},
    K(accept_inferred, SODNF_CONFIG_BOOL, 0, 1, "", "use joints the tracker only inferred"),
    K(max_range, SODNF_CONFIG_DOUBLE, 0.1, 1000, "m", "reject joints further than this from the camera"),
    K(min_bone, SODNF_CONFIG_DOUBLE, 0, 1, "m", "reject bones shorter than this"),
    K(singular_deg, SODNF_CONFIG_DOUBLE, 0, 45, "deg", "hold angles this close to a singularity"),
};
#undef K

const sodnf_config_key_t *sodnf_arm_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_arm_params_default(sodnf_arm_params_t *p)
{
    p->side = SODNF_ARM_BOTH; /* both win on the selection sets (docs/results.md) */
    p->accept_inferred = 1;
    p->max_range = 10.0;
    p->min_bone = 0.01;
    p->singular_deg = 10.0;
}

int sodnf_arm_params_validate(const sodnf_arm_params_t *p, char *err, size_t errlen)
{
    if (p->side != SODNF_ARM_RIGHT && p->side != SODNF_ARM_LEFT && p->side != SODNF_ARM_BOTH) {
        snprintf(err, errlen, "side: %d is not right (0), left (1) or both (2)", p->side);
        return -1;
    }
    return sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen);
}

static const char *reject_names[SODNF_ARM_REJECT_COUNT] = {"ok",       "joint_set", "not_tracked",
                                                     "inferred", "nonfinite", "far", "bone"};
static const char *angle_names[SODNF_ARM_NUM_ANGLES] = {"alpha", "beta", "gamma", "eps",
                                                  "rho",   "phi",  "psi"};

const char *sodnf_arm_reject_name(int r)
{
    return r >= 0 && r < SODNF_ARM_REJECT_COUNT ? reject_names[r] : "unknown";
}
const char *sodnf_arm_angle_name(int k) { return k >= 0 && k < SODNF_ARM_NUM_ANGLES ? angle_names[k] : "?"; }
uint64_t sodnf_arm_rejected(const sodnf_arm_t *a, int r)
{
    return r >= 0 && r < SODNF_ARM_REJECT_COUNT ? a->rejected[r] : 0;
}
uint64_t sodnf_arm_rejected_slot(const sodnf_arm_t *a, int slot, int r)
{
    return slot >= 0 && slot < a->arms && r >= 0 && r < SODNF_ARM_REJECT_COUNT ? a->slot_rejected[slot][r] : 0;
}
unsigned sodnf_arm_observable(int joint_set)
{
    return joint_set == SODNF_JOINT_SET_KINECT_V1 ? 0x7fu & ~(1u << SODNF_ARM_RHO) : 0x7fu;
}
int sodnf_arm_slots(int side) { return side == SODNF_ARM_BOTH ? 2 : 1; }
int sodnf_arm_slot_side(int side, int slot) { return side == SODNF_ARM_BOTH ? slot : side; }
const char *sodnf_arm_side_name(int side)
{
    return side == SODNF_ARM_RIGHT ? "right" : side == SODNF_ARM_LEFT ? "left" : side == SODNF_ARM_BOTH ? "both" : "?";
}

sodnf_arm_t *sodnf_arm_create(const sodnf_arm_params_t *p, char *err, size_t errlen)
{
    if (sodnf_arm_params_validate(p, err, errlen) < 0)
        return NULL;
    sodnf_arm_t *a = calloc(1, sizeof *a);
    if (!a) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    a->p = *p;
    a->arms = sodnf_arm_slots(p->side);
    a->sing = sin(p->singular_deg * PI / 180);
    return a;
}

void sodnf_arm_destroy(sodnf_arm_t *a) { free(a); }
void sodnf_arm_reset(sodnf_arm_t *a) { a->have_prev = 0; }

/* ---- small 3-vector and 3x3 helpers; M[r][c], columns are frame axes ---- */
typedef double v3[3];

static double dot(const v3 a, const v3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm(const v3 a) { return sqrt(dot(a, a)); }
static void sub(const v3 a, const v3 b, v3 o)
{
    for (int i = 0; i < 3; i++)
        o[i] = a[i] - b[i];
}
static void scale(v3 a, double s)
{
    for (int i = 0; i < 3; i++)
        a[i] *= s;
}
static void cross(const v3 a, const v3 b, v3 o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
/* o = M^T v */
static void mtv(double M[3][3], const v3 v, v3 o)
{
    for (int c = 0; c < 3; c++)
        o[c] = M[0][c] * v[0] + M[1][c] * v[1] + M[2][c] * v[2];
}
static void mul(double A[3][3], double B[3][3], double O[3][3])
{
    double T[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            T[r][c] = A[r][0] * B[0][c] + A[r][1] * B[1][c] + A[r][2] * B[2][c];
    memcpy(O, T, sizeof T);
}
static void rot(int axis, double t, double R[3][3])
{
    double c = cos(t), s = sin(t);
    memset(R, 0, sizeof(double) * 9);
    R[axis][axis] = 1;
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    R[i][i] = c;
    R[i][j] = -s;
    R[j][i] = s;
    R[j][j] = c;
}
static double clamp1(double x) { return x > 1 ? 1 : x < -1 ? -1 : x; }

static int usable_state(const sodnf_arm_t *a, int8_t st, int *reason)
{
    if (st == SODNF_JOINT_TRACKED)
        return 1;
    if (st == SODNF_JOINT_INFERRED && a->p.accept_inferred)
        return 1;
    *reason = st == SODNF_JOINT_INFERRED ? SODNF_ARM_REJECT_INFERRED : SODNF_ARM_REJECT_NOT_TRACKED;
    return 0;
}

/* Check joint j and load it (mirrored for the left arm). 0 or a reason. */
static int load(const sodnf_arm_t *a, int side, const sodnf_arm_points_t *f, int j, v3 out)
{
    int reason = SODNF_ARM_OK;
    if (!usable_state(a, f->state[j], &reason))
        return reason;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(f->position[j][i]))
            return SODNF_ARM_REJECT_NONFINITE;
        out[i] = f->position[j][i];
    }
    if (norm(out) > a->p.max_range)
        return SODNF_ARM_REJECT_FAR;
    if (side == SODNF_ARM_LEFT)
        out[0] = -out[0];
    return SODNF_ARM_OK;
}

/* One arm into slot `slot` of out (whose slot is all zero on entry).
 * SODNF_ARM_OK, or the reason it could not be computed (nothing of the
 * slot or of the state changed then). */
static int arm_slot(sodnf_arm_t *a, const sodnf_joint_set_t *set, const sodnf_arm_points_t *f, int slot,
                    sodnf_arm_result_t *out)
{
    int side = sodnf_arm_slot_side(a->p.side, slot);
    const sodnf_joints_arm_t *J = &set->arm[side];
    v3 SM, SS, Sh, E, W;
    int r;
    if ((r = load(a, side, f, J->spine_mid, SM)) || (r = load(a, side, f, J->spine_shoulder, SS)) ||
        (r = load(a, side, f, J->shoulder, Sh)) || (r = load(a, side, f, J->elbow, E)) ||
        (r = load(a, side, f, J->wrist, W)))
        return r;

    double mb = a->p.min_bone;
    v3 yT, v, xT, zT, up, fo;
    sub(SS, SM, yT);
    sub(Sh, SS, v);
    sub(E, Sh, up);
    sub(W, E, fo);
    double ny = norm(yT);
    if (ny < mb)
        return SODNF_ARM_REJECT_BONE;
    scale(yT, 1 / ny);
    double vy = dot(v, yT);
    for (int i = 0; i < 3; i++)
        xT[i] = v[i] - vy * yT[i];
    double nx = norm(xT), nu = norm(up), nf = norm(fo);
    if (nx < mb || nu < mb || nf < mb)
        return SODNF_ARM_REJECT_BONE;
    scale(xT, 1 / nx);
    scale(up, 1 / nu);
    scale(fo, 1 / nf);
    cross(xT, yT, zT);
    double RT[3][3] = {{xT[0], yT[0], zT[0]}, {xT[1], yT[1], zT[1]}, {xT[2], yT[2], zT[2]}};

    /* From here on the arm is accepted. */
    const int base = slot * SODNF_ARM_NUM_ANGLES;
    const double *prev = a->prev + base;
    const unsigned have_prev = a->have_prev >> base & 0x7fu;
    double th[SODNF_ARM_NUM_ANGLES] = {0};
    unsigned got = 0; /* angles computed this frame */

    v3 u;
    mtv(RT, up, u);
    th[SODNF_ARM_BETA] = asin(clamp1(u[0]));
    got |= 1u << SODNF_ARM_BETA;
    if (sqrt(u[1] * u[1] + u[2] * u[2]) >= a->sing) { /* = |cos beta| */
        th[SODNF_ARM_ALPHA] = atan2(-u[2], -u[1]);
        got |= 1u << SODNF_ARM_ALPHA;
    }
    /* A held alpha still defines the frame the forearm is measured in. */
    double alpha = (got >> SODNF_ARM_ALPHA & 1) ? th[SODNF_ARM_ALPHA]
                                          : ((have_prev >> SODNF_ARM_ALPHA & 1) ? prev[SODNF_ARM_ALPHA] : 0);
    double Rx[3][3], Rz[3][3], Ry[3][3], RU[3][3], RF[3][3];
    rot(0, alpha, Rx);
    rot(2, th[SODNF_ARM_BETA], Rz);
    double RTx[3][3], RTxz[3][3];
    mul(RT, Rx, RTx);
    mul(RTx, Rz, RTxz);
    v3 fl;
    mtv(RTxz, fo, fl);
    th[SODNF_ARM_EPS] = acos(clamp1(-fl[1]));
    got |= 1u << SODNF_ARM_EPS;
    if (sqrt(fl[0] * fl[0] + fl[2] * fl[2]) >= a->sing) { /* = sin eps */
        th[SODNF_ARM_GAMMA] = atan2(-fl[0], -fl[2]);
        got |= 1u << SODNF_ARM_GAMMA;
    }
    double gamma = (got >> SODNF_ARM_GAMMA & 1) ? th[SODNF_ARM_GAMMA]
                                          : ((have_prev >> SODNF_ARM_GAMMA & 1) ? prev[SODNF_ARM_GAMMA] : 0);
    rot(1, gamma, Ry);
    mul(RTxz, Ry, RU);
    rot(0, th[SODNF_ARM_EPS], Rx);
    mul(RU, Rx, RF);

    /* The hand, where its joints are usable; otherwise wrist angles hold. */
    v3 H, HT, Th;
    int have_hand = J->hand >= 0 && load(a, side, f, J->hand, H) == SODNF_ARM_OK;
    for (int i = 0; i < 3; i++)
        out->hand[slot][i] = have_hand ? H[i] : W[i];
    if (side == SODNF_ARM_LEFT)
        out->hand[slot][0] = -out->hand[slot][0];
    out->hands |= 1u << slot;
    if (J->hand_tip >= 0) {
        if (load(a, side, f, J->hand_tip, HT) == SODNF_ARM_OK && load(a, side, f, J->thumb, Th) == SODNF_ARM_OK) {
            v3 yH, av, zH, xH;
            sub(HT, W, yH);
            sub(Th, W, av);
            double nh = norm(yH);
            if (nh >= mb) {
                scale(yH, -1 / nh);
                double ay = dot(av, yH);
                for (int i = 0; i < 3; i++)
                    zH[i] = -(av[i] - ay * yH[i]);
                double nz = norm(zH);
                if (nz >= mb) {
                    scale(zH, 1 / nz);
                    cross(yH, zH, xH);
                    double HM[3][3] = {{xH[0], yH[0], zH[0]}, {xH[1], yH[1], zH[1]},
                                       {xH[2], yH[2], zH[2]}};
                    double R[3][3], RFt[3][3];
                    for (int rr = 0; rr < 3; rr++)
                        for (int c = 0; c < 3; c++)
                            RFt[rr][c] = RF[c][rr];
                    mul(RFt, HM, R);
                    th[SODNF_ARM_PHI] = asin(clamp1(-R[1][2]));
                    got |= 1u << SODNF_ARM_PHI;
                    if (sqrt(R[1][0] * R[1][0] + R[1][1] * R[1][1]) >= a->sing) { /* |cos phi| */
                        th[SODNF_ARM_PSI] = atan2(R[1][0], R[1][1]);
                        th[SODNF_ARM_RHO] = atan2(R[0][2], R[2][2]);
                        got |= 1u << SODNF_ARM_PSI | 1u << SODNF_ARM_RHO;
                    }
                }
            }
        }
    } else if (have_hand) {
        v3 hv, d;
        sub(H, W, hv);
        double nh = norm(hv);
        if (nh >= mb) {
            mtv(RF, hv, d);
            scale(d, -1 / nh);
            th[SODNF_ARM_PSI] = asin(clamp1(-d[0]));
            got |= 1u << SODNF_ARM_PSI;
            if (sqrt(d[1] * d[1] + d[2] * d[2]) >= a->sing) { /* |cos psi| */
                th[SODNF_ARM_PHI] = atan2(d[2], d[1]);
                got |= 1u << SODNF_ARM_PHI;
            }
        }
    }

    unsigned observable = sodnf_arm_observable(f->joint_set);
    for (int k = 0; k < SODNF_ARM_NUM_ANGLES; k++) {
        unsigned bit = 1u << k, obit = bit << base;
        if (!(observable & bit))
            continue;
        if (got & bit) {
            double t = th[k];
            if (have_prev & bit) /* unwrap: the 2 pi multiple nearest the last value */
                t -= 2 * PI * floor((t - prev[k]) / (2 * PI) + 0.5);
            /* ... but never drift: noise near a singularity can flip an
             * angle by pi again and again, and unwrapping would add up the
             * turns over hours. Past two turns, back to the principal value. */
            if (t > 2 * PI || t < -2 * PI)
                t = th[k];
            out->theta[base + k] = t;
            out->valid |= obit;
        } else if (have_prev & bit) {
            out->theta[base + k] = prev[k];
            out->valid |= obit;
            out->held |= obit;
        }
    }
    for (int k = 0; k < SODNF_ARM_NUM_ANGLES; k++)
        if (out->valid >> (base + k) & 1)
            a->prev[base + k] = out->theta[base + k];
    a->have_prev |= out->valid & (0x7fu << base);
    return SODNF_ARM_OK;
}

int sodnf_arm_compute_points(sodnf_arm_t *a, const sodnf_arm_points_t *f, sodnf_arm_result_t *out)
{
    memset(out, 0, sizeof *out);
    out->arms = a->arms;
    for (int s = 0; s < a->arms; s++)
        out->side[s] = sodnf_arm_slot_side(a->p.side, s);
    const sodnf_joint_set_t *set = sodnf_joints_get(f->joint_set);
    int computed = 0, first_reject = SODNF_ARM_OK;
    for (int s = 0; s < a->arms; s++) {
        int r = set && f->num_joints == set->num_joints ? arm_slot(a, set, f, s, out) : SODNF_ARM_REJECT_JOINT_SET;
        out->arm_reject[s] = r;
        if (r == SODNF_ARM_OK)
            computed++;
        else {
            a->rejected[r]++;
            a->slot_rejected[s][r]++;
            if (first_reject == SODNF_ARM_OK)
                first_reject = r;
        }
    }
    if (computed == 0) { /* nothing of the frame is kept */
        int ar[SODNF_ARM_MAX_ARMS] = {out->arm_reject[0], out->arm_reject[1]};
        memset(out, 0, sizeof *out);
        out->arms = a->arms;
        for (int s = 0; s < a->arms; s++) {
            out->side[s] = sodnf_arm_slot_side(a->p.side, s);
            out->arm_reject[s] = ar[s];
        }
        out->reject = first_reject;
        return -1;
    }
    return 0;
}

int sodnf_arm_compute(sodnf_arm_t *a, const sodnf_joints_frame_t *f, sodnf_arm_result_t *out)
{
    sodnf_arm_points_t pts;
    pts.joint_set = f->joint_set;
    pts.num_joints = f->num_joints;
    int n = f->num_joints > 0 && f->num_joints <= SODNF_JOINTS_MAX ? f->num_joints : 0;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < 3; i++)
            pts.position[j][i] = f->position[j][i];
        pts.state[j] = f->state[j];
    }
    return sodnf_arm_compute_points(a, &pts, out);
}
