/*
 * The simulated reach-to-grasp movements of docs/model.md §8: final and
 * bounce postures by posture-based planning, minimum-jerk motion, Kinect v2
 * skeletons with tracker noise.
 */
#include "sodnf/offline/sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* Scenario geometry (trunk frame, metres). The demonstrator sits at a table
 * whose top is 0.20 m below SpineMid; CP1 is close and to the right of the
 * reaching (right) arm, CP2 far and in the centre; OP1 is further from the
 * body than OP2; both stand between the resting hand and the target. */
#define CYL_R 0.035
#define SHORT_H 0.10
#define TALL_H 0.22
#define OBS_R 0.03
#define OBS_SHORT 0.12
#define OBS_TALL 0.30
#define CP1_X 0.34
#define CP1_Z (-0.44)
#define CP2_X 0.06
#define CP2_Z (-0.48)
/* OP1 and OP2 for CP1; the CP2 scenarios use OP1 on their own path */
#define OP1_X 0.27
#define OP1_Z (-0.36)
#define OP2_X 0.275
#define OP2_Z (-0.285)
#define OP1B_X 0.11
#define OP1B_Z (-0.30)

#define GRASP(h) (SODNF_SIM_TABLE_Y + 0.5 * (h))
/* the hand point (the Kinect Hand joint) at the cylinder's side facing the body */
#define SC(lab, nm, obj, pos, cx, cz, h, ho, ox, oz, oh, obsname)                                   \
    {lab, nm, obj, pos, obsname, {cx, GRASP(h), cz + CYL_R + 0.02}, {cx, cz, h}, ho, {ox, oz, OBS_R, oh}}

static const sodnf_sim_scenario_t scenarios[10] = {
    SC("a", "SC at CP1", "SC", "CP1", CP1_X, CP1_Z, SHORT_H, 0, 0, 0, 0, "none"),
    SC("b", "TC at CP1", "TC", "CP1", CP1_X, CP1_Z, TALL_H, 0, 0, 0, 0, "none"),
    SC("c", "TC at CP1 w/SO at OP1", "TC", "CP1", CP1_X, CP1_Z, TALL_H, 1, OP1_X, OP1_Z, OBS_SHORT, "SO at OP1"),
    SC("d", "TC at CP1 w/TO at OP1", "TC", "CP1", CP1_X, CP1_Z, TALL_H, 1, OP1_X, OP1_Z, OBS_TALL, "TO at OP1"),
    SC("e", "SC at CP2", "SC", "CP2", CP2_X, CP2_Z, SHORT_H, 0, 0, 0, 0, "none"),
    SC("f", "TC at CP2", "TC", "CP2", CP2_X, CP2_Z, TALL_H, 0, 0, 0, 0, "none"),
    SC("g", "TC at CP2 w/SO at OP1", "TC", "CP2", CP2_X, CP2_Z, TALL_H, 1, OP1B_X, OP1B_Z, OBS_SHORT, "SO at OP1"),
    SC("h", "TC at CP2 w/TO at OP1", "TC", "CP2", CP2_X, CP2_Z, TALL_H, 1, OP1B_X, OP1B_Z, OBS_TALL, "TO at OP1"),
    SC("i", "TC at CP1 w/SO at OP2", "TC", "CP1", CP1_X, CP1_Z, TALL_H, 1, OP2_X, OP2_Z, OBS_SHORT, "SO at OP2"),
    SC("j", "TC at CP1 w/TO at OP2", "TC", "CP1", CP1_X, CP1_Z, TALL_H, 1, OP2_X, OP2_Z, OBS_TALL, "TO at OP2"),
};

const sodnf_sim_scenario_t *sodnf_sim_scenario(int i) { return i >= 0 && i < 10 ? &scenarios[i] : NULL; }
int sodnf_sim_scenario_count(void) { return 10; }
int sodnf_sim_scenario_find(const char *label)
{
    for (int i = 0; i < 10; i++)
        if (strcmp(scenarios[i].label, label) == 0)
            return i;
    return -1;
}

void sodnf_sim_arm_default(sodnf_sim_arm_t *a)
{
    /* adult range of motion in the convention of docs/model.md §3 (rad), kept 4 degrees
     * or more clear of the angle module's singular zones (elbow straight,
     * arm along the trunk axis, wrist pitched 90 degrees), where a tracker
     * could not tell these angles apart either */
    static const double lo[7] = {-0.8, -0.6, -1.4, 0.25, -1.5, -1.2, -0.5};
    static const double hi[7] = {3.0, 1.3, 1.4, 2.6, 1.5, 1.2, 0.6};
    /* resting: upper arm down, forearm forward and down, the hand flat on
     * the table close to the body (phi makes it horizontal) */
    static const double rest[7] = {0.0, 0.05, 0.0, 0.65, 0.0, 0.92, 0.0};
    memcpy(a->lo, lo, sizeof lo);
    memcpy(a->hi, hi, sizeof hi);
    memcpy(a->theta0, rest, sizeof rest);
    a->r_upper = 0.045;
    a->r_fore = 0.035;
    a->r_hand = 0.025;
    sodnf_kin_body_default(&a->body);
    a->body.upper = 0.31;
    a->body.fore = 0.28;
    a->body.hand = 0.08;
    a->body.hand_tip = 0.16;
    /* plan in the trunk frame */
    memset(a->body.origin, 0, sizeof a->body.origin);
    double I[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    memcpy(a->body.R, I, sizeof I);
}

void sodnf_sim_lambda(int i, double lambda[7])
{
    static const double v[3] = {1, 10, 100};
    for (int k = 0; k < 7; k++) {
        lambda[k] = v[i % 3];
        i /= 3;
    }
}

void sodnf_sim_arm_points(const sodnf_sim_arm_t *a, const double th[7], double sh[3], double el[3],
                    double wr[3], double tip[3])
{
    sodnf_kin_arm_t k;
    sodnf_kin_arm(&a->body, th, &k);
    memcpy(sh, k.sh, sizeof k.sh);
    memcpy(el, k.el, sizeof k.el);
    memcpy(wr, k.wr, sizeof k.wr);
    memcpy(tip, k.tip, sizeof k.tip);
}

/* the hand point (Kinect Hand joint) and the hand axis */
static void hand_point(const sodnf_sim_arm_t *a, const double th[7], double h[3], double dir[3])
{
    sodnf_kin_arm_t k;
    sodnf_kin_arm(&a->body, th, &k);
    double n = 0;
    for (int i = 0; i < 3; i++) {
        h[i] = k.hand[i];
        dir[i] = k.tip[i] - k.wr[i];
        n += dir[i] * dir[i];
    }
    n = sqrt(n);
    for (int i = 0; i < 3; i++)
        dir[i] /= n;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

double sodnf_sim_segment_distance(const double p0[3], const double p1[3], const double q0[3],
                            const double q1[3])
{
    double d1[3], d2[3], r[3];
    for (int i = 0; i < 3; i++) {
        d1[i] = p1[i] - p0[i];
        d2[i] = q1[i] - q0[i];
        r[i] = p0[i] - q0[i];
    }
    double a = dot3(d1, d1), e = dot3(d2, d2), f = dot3(d2, r), s, t;
    if (a <= 1e-15 && e <= 1e-15)
        s = t = 0;
    else if (a <= 1e-15) {
        s = 0;
        t = fmin(fmax(f / e, 0), 1);
    } else {
        double c = dot3(d1, r);
        if (e <= 1e-15) {
            t = 0;
            s = fmin(fmax(-c / a, 0), 1);
        } else {
            double b = dot3(d1, d2), den = a * e - b * b;
            s = den > 1e-15 ? fmin(fmax((b * f - c * e) / den, 0), 1) : 0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = fmin(fmax(-c / a, 0), 1);
            } else if (t > 1) {
                t = 1;
                s = fmin(fmax((b - c) / a, 0), 1);
            }
        }
    }
    double d = 0;
    for (int i = 0; i < 3; i++) {
        double x = p0[i] + s * d1[i] - (q0[i] + t * d2[i]);
        d += x * x;
    }
    return sqrt(d);
}

int sodnf_sim_collides(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const double th[7])
{
    if (!sc->has_obstacle)
        return 0;
    double sh[3], el[3], wr[3], tip[3];
    sodnf_sim_arm_points(a, th, sh, el, wr, tip);
    double q0[3] = {sc->obs[0], SODNF_SIM_TABLE_Y, sc->obs[1]};
    double q1[3] = {sc->obs[0], SODNF_SIM_TABLE_Y + sc->obs[3], sc->obs[1]};
    double r = sc->obs[2];
    return sodnf_sim_segment_distance(sh, el, q0, q1) < r + a->r_upper ||
           sodnf_sim_segment_distance(el, wr, q0, q1) < r + a->r_fore ||
           sodnf_sim_segment_distance(wr, tip, q0, q1) < r + a->r_hand;
}

static double minjerk(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

void sodnf_sim_theta_at(const sodnf_sim_arm_t *a, const sodnf_sim_move_t *m, double s, double th[7])
{
    double g = minjerk(s), b = 16 * s * s * (1 - s) * (1 - s);
    for (int k = 0; k < 7; k++) {
        double direct = a->theta0[k] + (m->final_[k] - a->theta0[k]) * g;
        th[k] = direct;
        if (m->bounced) { /* excursion to the bounce posture, from the direct course's mid-point */
            double mid = a->theta0[k] + (m->final_[k] - a->theta0[k]) * 0.5;
            th[k] += (m->bounce[k] - mid) * b;
        }
        /* the superposition may overshoot a limit the postures respect */
        th[k] = th[k] < a->lo[k] ? a->lo[k] : th[k] > a->hi[k] ? a->hi[k] : th[k];
    }
}

int sodnf_sim_move_collides(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const sodnf_sim_move_t *m, int samples)
{
    for (int i = 0; i <= samples; i++) {
        double th[7];
        sodnf_sim_theta_at(a, m, (double)i / samples, th);
        if (sodnf_sim_collides(a, sc, th))
            return 1;
    }
    return 0;
}

/* ---- inverse kinematics by projected Levenberg-Marquardt ---- */

static void residuals(const sodnf_sim_arm_t *a, const double *lam, const double *p, int horiz, double mu,
                      const double *th, double *r)
{
    double h[3], d[3];
    hand_point(a, th, h, d);
    for (int k = 0; k < 7; k++)
        r[k] = sqrt(lam[k]) * (th[k] - a->theta0[k]);
    for (int i = 0; i < 3; i++)
        r[7 + i] = mu * (h[i] - p[i]);
    r[10] = horiz ? mu * d[1] : 0;
}

static double sumsq(const double *r, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += r[i] * r[i];
    return s;
}

/* Solve the 7x7 system A x = b in place (Gaussian elimination with partial
 * pivoting); A is symmetric positive definite here. */
static void solve7(double A[7][7], double b[7])
{
    for (int c = 0; c < 7; c++) {
        int piv = c;
        for (int r = c + 1; r < 7; r++)
            if (fabs(A[r][c]) > fabs(A[piv][c]))
                piv = r;
        if (piv != c) {
            for (int k = 0; k < 7; k++) {
                double t = A[c][k];
                A[c][k] = A[piv][k];
                A[piv][k] = t;
            }
            double t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        for (int r = c + 1; r < 7; r++) {
            double f = A[r][c] / A[c][c];
            for (int k = c; k < 7; k++)
                A[r][k] -= f * A[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int c = 6; c >= 0; c--) {
        for (int k = c + 1; k < 7; k++)
            b[c] -= A[c][k] * b[k];
        b[c] /= A[c][c];
    }
}

static void clamp(const sodnf_sim_arm_t *a, double *th)
{
    for (int k = 0; k < 7; k++)
        th[k] = th[k] < a->lo[k] ? a->lo[k] : th[k] > a->hi[k] ? a->hi[k] : th[k];
}

static void lm(const sodnf_sim_arm_t *a, const double *lam, const double *p, int horiz, double *th,
               int first_stage, int iters)
{
    static const double mus[3] = {30, 300, 3000};
    for (int stage = first_stage; stage < 3; stage++) {
        double mu = mus[stage], nu = 1e-3, r[11], rn[11], J[11][7];
        residuals(a, lam, p, horiz, mu, th, r);
        double cost = sumsq(r, 11);
        for (int it = 0; it < iters; it++) {
            for (int k = 0; k < 7; k++) {
                double t2[7];
                memcpy(t2, th, sizeof t2);
                t2[k] += 1e-6;
                residuals(a, lam, p, horiz, mu, t2, rn);
                for (int i = 0; i < 11; i++)
                    J[i][k] = (rn[i] - r[i]) / 1e-6;
            }
            double A[7][7], g[7];
            for (int x = 0; x < 7; x++) {
                g[x] = 0;
                for (int i = 0; i < 11; i++)
                    g[x] -= J[i][x] * r[i];
                for (int y = 0; y < 7; y++) {
                    A[x][y] = 0;
                    for (int i = 0; i < 11; i++)
                        A[x][y] += J[i][x] * J[i][y];
                }
                A[x][x] += nu * (1 + A[x][x]);
            }
            solve7(A, g);
            double t2[7];
            for (int k = 0; k < 7; k++)
                t2[k] = th[k] + g[k];
            clamp(a, t2);
            residuals(a, lam, p, horiz, mu, t2, rn);
            double c2 = sumsq(rn, 11);
            if (c2 < cost) {
                double gain = cost - c2;
                memcpy(th, t2, sizeof t2);
                memcpy(r, rn, sizeof rn);
                cost = c2;
                nu = fmax(nu / 3, 1e-9);
                if (gain < 1e-12 * (1 + cost))
                    break;
            } else
                nu *= 4;
            if (nu > 1e8)
                break;
        }
    }
}

static double pos_error(const sodnf_sim_arm_t *a, const double *th, const double *p)
{
    double h[3], d[3];
    hand_point(a, th, h, d);
    return sqrt((h[0] - p[0]) * (h[0] - p[0]) + (h[1] - p[1]) * (h[1] - p[1]) +
                (h[2] - p[2]) * (h[2] - p[2]));
}

double sodnf_sim_posture(const sodnf_sim_arm_t *a, const double lam[7], const double p[3], int horiz,
                   double out[7])
{
    /* from rest, and from a generic forward reach: keep the cheaper answer
     * of those that reach */
    static const double reach[7] = {1.0, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0};
    const double *starts[2] = {a->theta0, reach};
    double best_cost = INFINITY, best_err = INFINITY, th[7];
    for (int s = 0; s < 2; s++) {
        memcpy(th, starts[s], sizeof th);
        lm(a, lam, p, horiz, th, 0, 40);
        double err = pos_error(a, th, p), cost = 0;
        for (int k = 0; k < 7; k++)
            cost += lam[k] * (th[k] - a->theta0[k]) * (th[k] - a->theta0[k]);
        int ok = err < 0.01, best_ok = best_err < 0.01;
        if ((ok && (!best_ok || cost < best_cost)) || (!ok && !best_ok && err < best_err)) {
            best_cost = cost;
            best_err = err;
            memcpy(out, th, sizeof th);
        }
    }
    return best_err;
}

static double hand_path_length(const sodnf_sim_arm_t *a, const sodnf_sim_move_t *m)
{
    double prev[3], h[3], d[3], len = 0;
    for (int i = 0; i <= 20; i++) {
        double th[7];
        sodnf_sim_theta_at(a, m, i / 20.0, th);
        hand_point(a, th, h, d);
        if (i)
            len += sqrt((h[0] - prev[0]) * (h[0] - prev[0]) + (h[1] - prev[1]) * (h[1] - prev[1]) +
                        (h[2] - prev[2]) * (h[2] - prev[2]));
        memcpy(prev, h, sizeof h);
    }
    return len;
}

int sodnf_sim_plan(const sodnf_sim_arm_t *a, const sodnf_sim_scenario_t *sc, const double lam[7], int max_bounces,
             sodnf_sim_move_t *out)
{
    sodnf_sim_move_t m;
    memset(&m, 0, sizeof m);
    if (sodnf_sim_posture(a, lam, sc->target, 1, m.final_) >= 0.01 || sodnf_sim_collides(a, sc, m.final_))
        return 0;
    if (!sodnf_sim_move_collides(a, sc, &m, 24)) {
        m.duration = 0.9 + 0.9 * hand_path_length(a, &m);
        out[0] = m;
        return 1;
    }
    /* bounce points: a spherical grid round the direct hand path's
     * mid-point, nearest first */
    double mid[7], c[3], d[3];
    sodnf_sim_theta_at(a, &m, 0.5, mid);
    hand_point(a, mid, c, d);
    int n = 0;
    for (int ri = 1; ri <= 6 && n < max_bounces; ri++) {
        double rad = 0.04 * ri;
        for (int ei = 0; ei <= 6 && n < max_bounces; ei++) {
            double el = (90 - 30 * ei) * PI / 180; /* up first */
            int naz = ei == 0 ? 1 : 12;
            for (int ai = 0; ai < naz && n < max_bounces; ai++) {
                double az = 2 * PI * ai / naz;
                double p[3] = {c[0] + rad * cos(el) * cos(az), c[1] + rad * sin(el),
                               c[2] + rad * cos(el) * sin(az)};
                sodnf_sim_move_t b = m;
                b.bounced = 1;
                /* 4.15 from the direct course's mid-point posture, which is
                 * close: one start, a short polish */
                memcpy(b.bounce, mid, sizeof mid);
                lm(a, lam, p, 0, b.bounce, 1, 15);
                if (pos_error(a, b.bounce, p) >= 0.01 || sodnf_sim_collides(a, sc, b.bounce))
                    continue;
                if (sodnf_sim_move_collides(a, sc, &b, 24))
                    continue;
                b.duration = 0.9 + 0.9 * hand_path_length(a, &b);
                out[n++] = b;
            }
        }
    }
    return n;
}
