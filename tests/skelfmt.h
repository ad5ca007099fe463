#ifndef SODNF_TEST_SKELFMT_H
#define SODNF_TEST_SKELFMT_H
/* Poses of known angles (the project's forward kinematics), written in
 * the importers' formats by code that shares nothing with the readers:
 * the round trips of tests/test_bvh.c, test_bodyjson.c and
 * test_sodnf_import.c. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fk.h"
#include "sodnf/offline/kin.h"

#define SF_MAXP 400

typedef struct {
    int n, side;
    double dt;
    double th[SF_MAXP][7];
    double pos[SF_MAXP][25][3]; /* Kinect v2 joints, metres */
    m3 trunk;                   /* the body's axes (columns), fixed */
} sf_poses_t;

/* n poses of one arm, 30 Hz: random angles (fk.h's ranges) when `random`,
 * else a smooth movement through them (what a replay needs). The trunk is
 * turned by a random rotation and stays put. */
static inline void sf_make(sf_poses_t *P, int n, int side, int random, unsigned seed)
{
    srand(seed);
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    random_rotation(b.R);
    /* any orientation, but facing the sensor as a Kinect-like tracker
     * sees people (the importers refuse a body facing away: a mirror):
     * z_T = x_T x y_T away from the camera; else turned half round y */
    if (b.R[2][2] < 0)
        for (int i = 0; i < 3; i++) {
            b.R[0][i] = -b.R[0][i];
            b.R[2][i] = -b.R[2][i];
        }
    memcpy(P->trunk, b.R, sizeof(m3));
    double a[7], c[7];
    random_angles(a, SODNF_JOINT_SET_KINECT_V2);
    random_angles(c, SODNF_JOINT_SET_KINECT_V2);
    P->n = n;
    P->side = side;
    P->dt = 1.0 / 30;
    for (int t = 0; t < n; t++) {
        double *th = P->th[t];
        if (random)
            random_angles(th, SODNF_JOINT_SET_KINECT_V2);
        else {
            double s = 0.5 - 0.5 * cos(M_PI * t / (n - 1)); /* rest, move, rest */
            for (int k = 0; k < 7; k++)
                th[k] = a[k] + s * angdiff(c[k], a[k]) * 0.6;
        }
        sodnf_arm_points_t p;
        sodnf_kin_pose(&b, th, SODNF_JOINT_SET_KINECT_V2, side, &p);
        memcpy(P->pos[t], p.position, sizeof P->pos[t]);
    }
}

/* ---- BVH: a CMU-named hierarchy with mixed channel orders ---- */

/* R = R_a(x) R_b(y) R_c(z) for the axes of `order` (e.g. "ZXY"):
 * the Tait-Bryan angles, radians */
static inline void sf_euler(m3 Rm, const char *order, double ang[3])
{
    int a = order[0] - 'X', b = order[1] - 'X', c = order[2] - 'X';
    double s = ((b - a + 3) % 3 == 1) ? 1 : -1; /* a cyclic order */
    double v = s * Rm[a][c];
    ang[1] = asin(v > 1 ? 1 : v < -1 ? -1 : v);
    ang[0] = atan2(-s * Rm[b][c], Rm[c][c]);
    ang[2] = atan2(-s * Rm[a][b], Rm[a][a]);
}

typedef struct {
    const char *name;
    int parent;   /* index in this table */
    int k, k2;    /* at Kinect joint k, or midway between k and k2 */
    const char *order; /* NULL: an End Site */
} sf_bone_t;

/* the right arm's names are the left's with Right, and RThumb */
static const sf_bone_t sf_bones[] = {
    {"Hips", -1, 0, -1, "ZXY"},            {"Spine", 0, 1, -1, "ZXY"},
    {"Neck", 1, 20, -1, "XYZ"},            {"Neck1", 2, 2, -1, "YZX"},
    {"Head", 3, 3, -1, "ZXY"},             {"Head_end", 4, 3, -1, NULL},
    {"LeftArm", 2, 4, -1, "ZYX"},          {"LeftForeArm", 6, 5, -1, "YXZ"},
    {"LeftHand", 7, 6, -1, "XZY"},         {"LeftFingerBase", 8, 7, -1, "ZXY"},
    {"LeftHandIndex1", 9, 7, 21, "ZXY"},   {"LeftHandIndex1_end", 10, 21, -1, NULL},
    {"LThumb", 8, 6, 22, "ZXY"},           {"LThumb_end", 12, 22, -1, NULL},
    {"RightArm", 2, 8, -1, "XZY"},         {"RightForeArm", 14, 9, -1, "ZXY"},
    {"RightHand", 15, 10, -1, "YZX"},      {"RightFingerBase", 16, 11, -1, "ZXY"},
    {"RightHandIndex1", 17, 11, 23, "ZXY"}, {"RightHandIndex1_end", 18, 23, -1, NULL},
    {"RThumb", 16, 10, 24, "ZXY"},         {"RThumb_end", 20, 24, -1, NULL},
    {"LeftUpLeg", 0, 12, -1, "ZXY"},       {"LeftLeg", 22, 13, -1, "ZXY"},
    {"LeftFoot", 23, 14, -1, "ZXY"},       {"LeftToeBase", 24, 15, -1, "ZXY"},
    {"LeftToeBase_end", 25, 15, -1, NULL}, {"RightUpLeg", 0, 16, -1, "ZXY"},
    {"RightLeg", 27, 17, -1, "ZXY"},       {"RightFoot", 28, 18, -1, "ZXY"},
    {"RightToeBase", 29, 19, -1, "ZXY"},   {"RightToeBase_end", 30, 19, -1, NULL},
};
#define SF_NB ((int)(sizeof sf_bones / sizeof sf_bones[0]))

static inline void sf_bone_pos(const sf_poses_t *P, int t, int i, double out[3])
{
    const sf_bone_t *b = &sf_bones[i];
    for (int a = 0; a < 3; a++)
        out[a] = b->k2 < 0 ? P->pos[t][b->k][a] : 0.5 * (P->pos[t][b->k][a] + P->pos[t][b->k2][a]);
}

/* a joint's global frame: its children are rigid in it over the motion */
static inline void sf_frame(const sf_poses_t *P, int t, int i, m3 out)
{
    int kids[4], nk = 0;
    for (int c = 0; c < SF_NB; c++)
        if (sf_bones[c].parent == i && nk < 4)
            kids[nk++] = c;
    int arm = sf_bones[i].k >= 4 && sf_bones[i].k <= 11 ? 1 : sf_bones[i].k >= 21;
    if (!arm || nk == 0) {
        memcpy(out, P->trunk, sizeof(m3));
        return;
    }
    double p[3], u[3], v[3], n;
    sf_bone_pos(P, t, i, p);
    sf_bone_pos(P, t, kids[0], u);
    for (int a = 0; a < 3; a++)
        u[a] -= p[a];
    n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double ey[3] = {-u[0] / n, -u[1] / n, -u[2] / n}, ex[3];
    if (nk >= 2) {
        sf_bone_pos(P, t, kids[1], v);
        for (int a = 0; a < 3; a++)
            v[a] -= p[a];
    } else {
        v[0] = 0, v[1] = 0, v[2] = 1;
        if (fabs(ey[2]) > 0.9)
            v[0] = 1, v[2] = 0;
    }
    double d = v[0] * ey[0] + v[1] * ey[1] + v[2] * ey[2];
    for (int a = 0; a < 3; a++)
        ex[a] = v[a] - d * ey[a];
    n = sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
    for (int a = 0; a < 3; a++)
        ex[a] /= n;
    double ez[3] = {ex[1] * ey[2] - ex[2] * ey[1], ex[2] * ey[0] - ex[0] * ey[2], ex[0] * ey[1] - ex[1] * ey[0]};
    for (int a = 0; a < 3; a++) {
        out[a][0] = ex[a];
        out[a][1] = ey[a];
        out[a][2] = ez[a];
    }
}

/* Writes P as BVH in `units_per_m` units (100: centimetres); returns 0. */
static inline int sf_write_bvh(const sf_poses_t *P, double units_per_m, FILE *f)
{
    /* offsets from the first pose, in the parent's frame */
    double off[SF_NB][3];
    for (int i = 0; i < SF_NB; i++) {
        double p[3], q[3] = {0, 0, 0};
        m3 F;
        sf_bone_pos(P, 0, i, p);
        if (sf_bones[i].parent >= 0) {
            sf_bone_pos(P, 0, sf_bones[i].parent, q);
            sf_frame(P, 0, sf_bones[i].parent, F);
        }
        for (int a = 0; a < 3; a++) {
            off[i][a] = 0;
            if (sf_bones[i].parent >= 0)
                for (int r = 0; r < 3; r++)
                    off[i][a] += F[r][a] * (p[r] - q[r]) * units_per_m;
        }
        /* the end sites with no Kinect joint of their own sit beyond */
        if (!strcmp(sf_bones[i].name, "Head_end") || (strstr(sf_bones[i].name, "_end") && strstr(sf_bones[i].name, "Toe"))) {
            off[i][0] = 0;
            off[i][1] = !strcmp(sf_bones[i].name, "Head_end") ? 0.15 * units_per_m : 0;
            off[i][2] = !strcmp(sf_bones[i].name, "Head_end") ? 0 : 0.05 * units_per_m;
        }
    }
    fprintf(f, "HIERARCHY\n");
    int depth[SF_NB];
    for (int i = 0; i < SF_NB; i++) {
        depth[i] = sf_bones[i].parent < 0 ? 0 : depth[sf_bones[i].parent] + 1;
        /* close the joints this one is not inside */
        if (i > 0)
            for (int d = depth[i - 1]; d >= depth[i]; d--)
                fprintf(f, "%*s}\n", 2 * d, "");
        const char *ax = sf_bones[i].order;
        if (!ax)
            fprintf(f, "%*sEnd Site\n", 2 * depth[i], "");
        else
            fprintf(f, "%*s%s %s\n", 2 * depth[i], "", i ? "JOINT" : "ROOT", sf_bones[i].name);
        fprintf(f, "%*s{\n%*sOFFSET %.10f %.10f %.10f\n", 2 * depth[i], "", 2 * depth[i] + 2, "", off[i][0],
                off[i][1], off[i][2]);
        if (ax) {
            fprintf(f, "%*sCHANNELS %d", 2 * depth[i] + 2, "", i ? 3 : 6);
            if (!i)
                fprintf(f, " Xposition Yposition Zposition");
            for (int c = 0; c < 3; c++)
                fprintf(f, " %crotation", ax[c]);
            fprintf(f, "\n");
        }
    }
    for (int d = depth[SF_NB - 1]; d >= 0; d--)
        fprintf(f, "%*s}\n", 2 * d, "");
    fprintf(f, "MOTION\nFrames: %d\nFrame Time: %.10f\n", P->n, P->dt);
    for (int t = 0; t < P->n; t++) {
        double p0[3];
        sf_bone_pos(P, t, 0, p0);
        fprintf(f, "%.10f %.10f %.10f", p0[0] * units_per_m, p0[1] * units_per_m, p0[2] * units_per_m);
        for (int i = 0; i < SF_NB; i++) {
            if (!sf_bones[i].order)
                continue;
            m3 G, PG, L;
            sf_frame(P, t, i, G);
            if (sf_bones[i].parent >= 0)
                sf_frame(P, t, sf_bones[i].parent, PG);
            else
                memset(PG, 0, sizeof PG), PG[0][0] = PG[1][1] = PG[2][2] = 1;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    L[r][c] = PG[0][r] * G[0][c] + PG[1][r] * G[1][c] + PG[2][r] * G[2][c];
            double e[3];
            sf_euler(L, sf_bones[i].order, e);
            /* the writer checks itself: the angles compose back to L */
            m3 A, B, C, AB, ABC;
            R(sf_bones[i].order[0] - 'X', e[0], A);
            R(sf_bones[i].order[1] - 'X', e[1], B);
            R(sf_bones[i].order[2] - 'X', e[2], C);
            M(A, B, AB);
            M(AB, C, ABC);
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    if (fabs(ABC[r][c] - L[r][c]) > 1e-9)
                        return -1;
            for (int c = 0; c < 3; c++)
                fprintf(f, " %.10f", e[c] * 180 / M_PI);
        }
        fprintf(f, "\n");
    }
    return ferror(f) ? -1 : 0;
}

/* ---- Azure Kinect and MediaPipe ---- */

/* Kinect v2 joint for each of the 32 body tracking joints (-1: near the head) */
static const int sf_azure_from_v2[32] = {0,  1,  20, 2,  -2, 4,  5,  6,  7,  21, 22, -3, 8,  9,  10, 11,
                                      23, 24, 12, 13, 14, 15, 16, 17, 18, 19, 3,  -1, -1, -1, -1, -1};

static inline void sf_v2_to_azure(const double (*p)[3], int j, double out[3])
{
    int k = sf_azure_from_v2[j];
    for (int a = 0; a < 3; a++) {
        double v = k >= 0 ? p[k][a] : k == -2 ? 0.5 * (p[20][a] + p[4][a])
                                   : k == -3 ? 0.5 * (p[20][a] + p[8][a])
                                             : p[3][a] + 0.02 * (j - 26);
        /* Azure's depth camera axes: x right, y down, z away; millimetres */
        out[a] = (a < 2 ? -v : v) * 1000;
    }
}

static inline void sf_write_azure(const sf_poses_t *P, int second_body, FILE *f)
{
    static const char *names[32] = {
        "PELVIS",         "SPINE_NAVEL",   "SPINE_CHEST", "NECK",        "CLAVICLE_LEFT", "SHOULDER_LEFT",
        "ELBOW_LEFT",     "WRIST_LEFT",    "HAND_LEFT",   "HANDTIP_LEFT", "THUMB_LEFT",   "CLAVICLE_RIGHT",
        "SHOULDER_RIGHT", "ELBOW_RIGHT",   "WRIST_RIGHT", "HAND_RIGHT",  "HANDTIP_RIGHT", "THUMB_RIGHT",
        "HIP_LEFT",       "KNEE_LEFT",     "ANKLE_LEFT",  "FOOT_LEFT",   "HIP_RIGHT",     "KNEE_RIGHT",
        "ANKLE_RIGHT",    "FOOT_RIGHT",    "HEAD",        "NOSE",        "EYE_LEFT",      "EAR_LEFT",
        "EYE_RIGHT",      "EAR_RIGHT"};
    fprintf(f, "{\"k4abt_sdk_version\": \"1.1.2\", \"source_file\": \"x.mkv\", \"start_offset_usec\": 0,\n"
               " \"joint_names\": [");
    for (int j = 0; j < 32; j++)
        fprintf(f, "%s\"%s\"", j ? ", " : "", names[j]);
    fprintf(f, "],\n \"frames\": [\n");
    for (int t = 0; t < P->n; t++) {
        fprintf(f, "  {\"frame_id\": %d, \"num_bodies\": %d, \"timestamp_usec\": %lld, \"bodies\": [", t,
                1 + second_body, (long long)llround(1e6 * t * P->dt) + 500000);
        for (int b = 0; b <= second_body; b++) {
            fprintf(f, "%s{\"body_id\": %d, \"joint_positions\": [", b ? ", " : "", b ? 7 : 3);
            for (int j = 0; j < 32; j++) {
                double q[3];
                sf_v2_to_azure((const double(*)[3])P->pos[t], j, q);
                if (b)
                    q[0] += 1500; /* a second person beside */
                fprintf(f, "%s[%.9f, %.9f, %.9f]", j ? ", " : "", q[0], q[1], q[2]);
            }
            fprintf(f, "], \"joint_orientations\": [[1, 0, 0, 0]]}");
        }
        fprintf(f, "]}%s\n", t + 1 < P->n ? "," : "");
    }
    fprintf(f, "]}\n");
}

/* MediaPipe landmarks from Kinect v2 joints, chosen so that the readers'
 * derived joints land back where they were: the hips' midpoint mirrors
 * the shoulders' through SpineMid, the pinky mirrors the index through
 * the hand. Metres, x right, y down. */
static inline void sf_v2_to_mediapipe(const double (*p)[3], double out[33][3])
{
    for (int j = 0; j < 33; j++)
        for (int a = 0; a < 3; a++)
            out[j][a] = p[3][a] + 0.01 * j; /* the face and the rest */
    static const int direct[][2] = {{11, 4}, {12, 8},  {13, 5},  {14, 9},  {15, 6},  {16, 10},
                                    {19, 21}, {20, 23}, {21, 22}, {22, 24}, {25, 13}, {26, 17},
                                    {27, 14}, {28, 18}, {31, 15}, {32, 19}, {0, 3}};
    for (size_t i = 0; i < sizeof direct / sizeof direct[0]; i++)
        memcpy(out[direct[i][0]], p[direct[i][1]], sizeof out[0]);
    for (int a = 0; a < 3; a++) {
        double ss = 0.5 * (p[4][a] + p[8][a]), hip = 2 * p[1][a] - ss;
        out[23][a] = hip + 0.5 * (p[4][a] - ss);
        out[24][a] = hip + 0.5 * (p[8][a] - ss);
        out[17][a] = 2 * p[7][a] - p[21][a];
        out[18][a] = 2 * p[11][a] - p[23][a];
    }
    for (int j = 0; j < 33; j++)
        out[j][0] = -out[j][0], out[j][1] = -out[j][1];
}

static inline void sf_write_mediapipe(const sf_poses_t *P, int as_arrays, FILE *f)
{
    fprintf(f, "[\n");
    for (int t = 0; t < P->n; t++) {
        double lm[33][3];
        sf_v2_to_mediapipe((const double(*)[3])P->pos[t], lm);
        fprintf(f, " {\"timestamp_ms\": %.3f, \"pose_world_landmarks\": [", 1e3 * t * P->dt);
        for (int j = 0; j < 33; j++)
            if (as_arrays)
                fprintf(f, "%s[%.9f, %.9f, %.9f, 0.99]", j ? ", " : "", lm[j][0], lm[j][1], lm[j][2]);
            else
                fprintf(f, "%s{\"x\": %.9f, \"y\": %.9f, \"z\": %.9f, \"visibility\": 0.99}", j ? ", " : "",
                        lm[j][0], lm[j][1], lm[j][2]);
        fprintf(f, "]}%s\n", t + 1 < P->n ? "," : "");
    }
    fprintf(f, "]\n");
}

/* MediaPipe as CSV: time, label, <landmark>_x/_y/_z/_visibility */
static inline void sf_write_mediapipe_csv(const sf_poses_t *P, const char *label, FILE *f)
{
    static const char *nm[33] = {
        "nose",           "left_eye_inner", "left_eye",    "left_eye_outer", "right_eye_inner", "right_eye",
        "right_eye_outer", "left_ear",      "right_ear",   "mouth_left",     "mouth_right",     "left_shoulder",
        "right_shoulder", "left_elbow",     "right_elbow", "left_wrist",     "right_wrist",     "left_pinky",
        "right_pinky",    "left_index",     "right_index", "left_thumb",     "right_thumb",     "left_hip",
        "right_hip",      "left_knee",      "right_knee",  "left_ankle",     "right_ankle",     "left_heel",
        "right_heel",     "left_foot_index", "right_foot_index"};
    fprintf(f, "time,label");
    for (int j = 0; j < 33; j++)
        fprintf(f, ",%s_x,%s_y,%s_z,%s_visibility", nm[j], nm[j], nm[j], nm[j]);
    fprintf(f, "\r\n");
    for (int t = 0; t < P->n; t++) {
        double lm[33][3];
        sf_v2_to_mediapipe((const double(*)[3])P->pos[t], lm);
        fprintf(f, "%.6f,%s", t * P->dt, label);
        for (int j = 0; j < 33; j++)
            fprintf(f, ",%.9f,%.9f,%.9f,0.98", lm[j][0], lm[j][1], lm[j][2]);
        fprintf(f, "\r\n");
    }
}

/* OpenNI / NiTE's 15 joints as CSV in millimetres; the hand is the wrist */
static inline void sf_write_openni_csv(const sf_poses_t *P, const char *label, const char *drop, FILE *f)
{
    static const char *nm[15] = {"Head",     "Neck",      "Torso",   "LeftShoulder", "LeftElbow",
                                 "LeftHand", "RightShoulder", "RightElbow", "RightHand", "LeftHip",
                                 "LeftKnee", "LeftFoot",  "RightHip", "RightKnee",    "RightFoot"};
    static const int from[15] = {3, 20, 1, 4, 5, 6, 8, 9, 10, 12, 13, 14, 16, 17, 18};
    fprintf(f, "time,label");
    for (int j = 0; j < 15; j++)
        for (int a = 0; a < 3; a++) {
            char col[64];
            snprintf(col, sizeof col, "%s_%c", nm[j], 'x' + a);
            if (!drop || strcmp(col, drop))
                fprintf(f, ",%s", col);
        }
    fprintf(f, "\n");
    for (int t = 0; t < P->n; t++) {
        fprintf(f, "%.6f,%s", t * P->dt, label);
        for (int j = 0; j < 15; j++)
            for (int a = 0; a < 3; a++) {
                char col[64];
                snprintf(col, sizeof col, "%s_%c", nm[j], 'x' + a);
                if (!drop || strcmp(col, drop))
                    fprintf(f, ",%.6f", P->pos[t][from[j]][a] * 1000);
            }
        fprintf(f, "\n");
    }
}

#endif
