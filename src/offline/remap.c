/*
 * Other trackers' joint sets (OpenNI 15, MediaPipe 33) carried as Kinect v2
 * joints: which of theirs make each of ours.
 */
#include "sodnf/offline/remap.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const char *const openni_names[15] = {
    "Head",     "Neck",      "Torso",   "LeftShoulder", "LeftElbow", "LeftHand", "RightShoulder", "RightElbow",
    "RightHand", "LeftHip", "LeftKnee", "LeftFoot",     "RightHip",  "RightKnee", "RightFoot"};

static const char *const mediapipe_names[33] = {
    "nose",           "left_eye_inner", "left_eye",    "left_eye_outer", "right_eye_inner", "right_eye",
    "right_eye_outer", "left_ear",      "right_ear",   "mouth_left",     "mouth_right",     "left_shoulder",
    "right_shoulder", "left_elbow",     "right_elbow", "left_wrist",     "right_wrist",     "left_pinky",
    "right_pinky",    "left_index",     "right_index", "left_thumb",     "right_thumb",     "left_hip",
    "right_hip",      "left_knee",      "right_knee",  "left_ankle",     "right_ankle",     "left_heel",
    "right_heel",     "left_foot_index", "right_foot_index"};

/* k4abt's joint order, as the offline processor names them */
static const char *const azure_names[32] = {
    "PELVIS",         "SPINE_NAVEL",   "SPINE_CHEST", "NECK",       "CLAVICLE_LEFT", "SHOULDER_LEFT",
    "ELBOW_LEFT",     "WRIST_LEFT",    "HAND_LEFT",   "HANDTIP_LEFT", "THUMB_LEFT",  "CLAVICLE_RIGHT",
    "SHOULDER_RIGHT", "ELBOW_RIGHT",   "WRIST_RIGHT", "HAND_RIGHT", "HANDTIP_RIGHT", "THUMB_RIGHT",
    "HIP_LEFT",       "KNEE_LEFT",     "ANKLE_LEFT",  "FOOT_LEFT",  "HIP_RIGHT",     "KNEE_RIGHT",
    "ANKLE_RIGHT",    "FOOT_RIGHT",    "HEAD",        "NOSE",       "EYE_LEFT",      "EAR_LEFT",
    "EYE_RIGHT",      "EAR_RIGHT"};

static const sodnf_remap_t sets[SODNF_REMAP_COUNT] = {
    {SODNF_REMAP_OPENNI, "openni", 15, openni_names, 0.001, 0},
    {SODNF_REMAP_MEDIAPIPE, "mediapipe", 33, mediapipe_names, 1.0, 1},
    {SODNF_REMAP_AZURE, "azure", 32, azure_names, 0.001, 1},
};

/* For each Kinect v2 joint (SDK order), the mean of up to four of the
 * set's joints; -1 ends a list, a list starting with -1 means "not in this
 * set". */
typedef int src_t[4];

static const src_t openni_map[25] = {
    /* SpineBase: between the hips */ {9, 12, -1}, /* SpineMid */ {2, -1}, /* Neck */ {-1},
    /* Head */ {0, -1}, /* ShoulderLeft */ {3, -1}, /* ElbowLeft */ {4, -1},
    /* WristLeft: the hand ends the forearm */ {5, -1}, /* HandLeft */ {-1}, {6, -1}, {7, -1}, {8, -1}, {-1},
    /* HipLeft */ {9, -1}, {10, -1}, /* AnkleLeft: NiTE's foot */ {11, -1}, /* FootLeft */ {-1},
    /* HipRight */ {12, -1}, {13, -1}, {14, -1}, {-1},
    /* SpineShoulder: NiTE's neck sits between the shoulders */ {1, -1},
    /* hand tips, thumbs */ {-1}, {-1}, {-1}, {-1}};

static const src_t mediapipe_map[25] = {
    /* SpineBase */ {23, 24, -1}, /* SpineMid: halfway from hips to shoulders */ {11, 12, 23, 24},
    /* Neck */ {-1}, /* Head: the nose */ {0, -1}, {11, -1}, {13, -1}, {15, -1},
    /* HandLeft: between the index and pinky knuckles */ {17, 19, -1}, {12, -1}, {14, -1}, {16, -1},
    {18, 20, -1}, {23, -1}, {25, -1}, {27, -1}, /* FootLeft */ {31, -1}, {24, -1}, {26, -1}, {28, -1},
    {32, -1}, /* SpineShoulder: between the shoulders */ {11, 12, -1},
    /* HandTipLeft: the index */ {19, -1}, /* ThumbLeft */ {21, -1}, {20, -1}, {22, -1}};

static const src_t azure_map[25] = {
    {0, -1},  {1, -1},  /* Neck */ {3, -1}, /* Head */ {26, -1}, {5, -1},  {6, -1},  {7, -1},
    {8, -1},  {12, -1}, {13, -1}, {14, -1}, {15, -1}, {18, -1}, {19, -1}, {20, -1}, {21, -1},
    {22, -1}, {23, -1}, {24, -1}, {25, -1},
    /* SpineShoulder: the chest joint, where the clavicles attach */ {2, -1},
    {9, -1},  {10, -1}, {16, -1}, {17, -1}};

static const src_t *maps[SODNF_REMAP_COUNT] = {openni_map, mediapipe_map, azure_map};

const sodnf_remap_t *sodnf_remap_get(int id)
{
    return id >= 0 && id < SODNF_REMAP_COUNT ? &sets[id] : NULL;
}

const sodnf_remap_t *sodnf_remap_by_name(const char *name)
{
    for (int i = 0; i < SODNF_REMAP_COUNT; i++)
        if (strcasecmp(sets[i].name, name) == 0)
            return &sets[i];
    return NULL;
}

/* names compare ignoring case, '_' and a "JOINT_" prefix (NiTE's enum) */
static void norm(const char *s, char *o, size_t n)
{
    if (strncasecmp(s, "joint_", 6) == 0)
        s += 6;
    size_t k = 0;
    for (; *s && k + 1 < n; s++)
        if (*s != '_')
            o[k++] = (char)tolower((unsigned char)*s);
    o[k] = 0;
}

int sodnf_remap_find(const sodnf_remap_t *r, const char *name)
{
    char a[128], b[128];
    norm(name, a, sizeof a);
    for (int i = 0; i < r->num_joints; i++) {
        norm(r->names[i], b, sizeof b);
        if (strcmp(a, b) == 0)
            return i;
    }
    return -1;
}

void sodnf_remap_sources(const sodnf_remap_t *r, int k, int src[4])
{
    src[0] = src[1] = src[2] = src[3] = -1;
    if (k < 0 || k >= 25)
        return;
    for (int i = 0; i < 4 && maps[r->id][k][i] >= 0; i++)
        src[i] = maps[r->id][k][i];
}

void sodnf_bodies_free(sodnf_bodies_t *b)
{
    free(b->f);
    memset(b, 0, sizeof *b);
}

sodnf_joints_frame_t *sodnf_bodies_add(sodnf_bodies_t *b)
{
    if (b->n == b->cap) {
        int nc = b->cap ? 2 * b->cap : 256;
        sodnf_joints_frame_t *nf = realloc(b->f, sizeof(sodnf_joints_frame_t) * (size_t)nc);
        if (!nf)
            return NULL;
        b->f = nf;
        b->cap = nc;
    }
    sodnf_joints_frame_t *f = &b->f[b->n++];
    memset(f, 0, sizeof *f);
    return f;
}

int sodnf_bodies_put(sodnf_bodies_t *b, const double (*pos)[3], const int *state, int64_t utime,
                     int64_t body_id)
{
    sodnf_joints_frame_t *f = sodnf_bodies_add(b);
    if (!f)
        return -1;
    sodnf_remap_to_v2(b->set, pos, state, f);
    f->utime = utime;
    f->body_id = body_id;
    return 0;
}

void sodnf_bodies_set_have(sodnf_bodies_t *b, const int *present)
{
    for (int j = 0; j < b->set->num_joints; j++)
        b->present[j] = present[j] != 0;
    for (int k = 0; k < 25; k++) {
        const int *s = maps[b->set->id][k];
        int ok = s[0] >= 0;
        for (int i = 0; i < 4 && s[i] >= 0; i++)
            ok &= present[s[i]] != 0;
        b->have[k] = ok;
    }
}

void sodnf_remap_to_v2(const sodnf_remap_t *r, const double (*pos)[3], const int *state,
                       sodnf_joints_frame_t *out)
{
    memset(out->position, 0, sizeof out->position);
    memset(out->state, 0, sizeof out->state);
    out->joint_set = SODNF_JOINT_SET_KINECT_V2;
    out->num_joints = 25;
    double sgn = r->flip_xy ? -1 : 1;
    for (int k = 0; k < 25; k++) {
        const int *s = maps[r->id][k];
        double acc[3] = {0, 0, 0};
        int n = 0, st = SODNF_JOINT_TRACKED;
        for (int i = 0; i < 4 && s[i] >= 0; i++, n++) {
            for (int a = 0; a < 3; a++)
                acc[a] += pos[s[i]][a];
            if (state[s[i]] < st)
                st = state[s[i]];
        }
        if (!n)
            continue;
        out->position[k][0] = (float)(sgn * acc[0] / n);
        out->position[k][1] = (float)(sgn * acc[1] / n);
        out->position[k][2] = (float)(acc[2] / n);
        out->state[k] = (int8_t)st;
    }
}
