#ifndef SODNF_OFFLINE_REMAP_H
#define SODNF_OFFLINE_REMAP_H
/*
 * Other trackers' joint sets, and how each is carried in the Kinect v2
 * layout of the skeleton message (docs/importing.md): joints a set has
 * are copied, joints it lacks are derived where the set allows (MediaPipe
 * has no spine: SpineShoulder is the shoulders' midpoint) and sent
 * NOT_TRACKED otherwise, and the set's axes are turned into Kinect camera
 * space (x to the sensor's left, y up, z away from the sensor; metres).
 */
#include "sodnf/joints.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    SODNF_REMAP_OPENNI = 0,    /* OpenNI / NiTE, 15 joints, no wrists */
    SODNF_REMAP_MEDIAPIPE = 1, /* MediaPipe Pose world landmarks, 33 */
    SODNF_REMAP_AZURE = 2,     /* Azure Kinect / Orbbec body tracking, 32 */
    SODNF_REMAP_COUNT = 3
};

#define SODNF_REMAP_MAX 33

typedef struct {
    int id;
    const char *name;         /* "openni", "mediapipe", "azure" */
    int num_joints;
    const char *const *names; /* the set's own names, its order */
    double unit;              /* metres per unit its trackers write */
    int flip_xy;              /* its x and y point right and down: negate both */
} sodnf_remap_t;

const sodnf_remap_t *sodnf_remap_get(int id);
const sodnf_remap_t *sodnf_remap_by_name(const char *name);
/* Index of a joint by the set's name, ignoring case; -1 if none. */
int sodnf_remap_find(const sodnf_remap_t *r, const char *name);

/* One body in the set's layout -> one Kinect v2 frame. pos in metres in
 * the set's axes (the caller has applied the unit), state per joint
 * (SODNF_JOINT_*). Derived joints take the least state of their sources.
 * utime and body_id are left to the caller. */
void sodnf_remap_to_v2(const sodnf_remap_t *r, const double (*pos)[3], const int *state,
                       sodnf_joints_frame_t *out);

/* The set's joints that Kinect v2 joint k is made from (up to 4, -1 for
 * none): what to name when a required Kinect joint cannot be made. */
void sodnf_remap_sources(const sodnf_remap_t *r, int k, int src[4]);

/* What a reader of a multi-body format gives: every body of every frame
 * in file order, in the Kinect v2 layout, metres, utime from the file
 * (microseconds), body_id from the file (1, 2, ... where it has none).
 * present[j] is 1 when the file holds the set's joint j, have[k] when it
 * holds everything Kinect v2 joint k is made from. */
typedef struct {
    sodnf_joints_frame_t *f;
    int n, cap;
    int frames, empty_frames, max_bodies;
    int present[SODNF_REMAP_MAX];
    int have[SODNF_JOINTS_MAX];
    const sodnf_remap_t *set;
} sodnf_bodies_t;

void sodnf_bodies_free(sodnf_bodies_t *b);
/* A frame appended (grown by doubling); NULL when out of memory. */
sodnf_joints_frame_t *sodnf_bodies_add(sodnf_bodies_t *b);
/* One body in b->set's layout appended as Kinect v2 (sodnf_remap_to_v2);
 * 0, or -1 when out of memory. */
int sodnf_bodies_put(sodnf_bodies_t *b, const double (*pos)[3], const int *state, int64_t utime,
                     int64_t body_id);
/* present[] and have[] from which of the set's joints the file holds. */
void sodnf_bodies_set_have(sodnf_bodies_t *b, const int *present);

#ifdef __cplusplus
}
#endif

#endif
