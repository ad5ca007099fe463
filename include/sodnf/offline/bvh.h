#ifndef SODNF_OFFLINE_BVH_H
#define SODNF_OFFLINE_BVH_H
/*
 * Biovision hierarchy (BVH) motion capture: the hierarchy, the motion, the
 * forward kinematics of every joint with its own channel order, and the
 * maps from a skeleton's joint names onto the Kinect v2 layout that the
 * skeleton message carries (docs/importing.md).
 *
 * Positions are in the file's own unit (BVH does not say which) in the
 * file's world frame; a joint's global transform is its parent's times
 * the translation by its OFFSET times its channels in the order listed
 * (rotations in degrees, right-handed about x, y, z). An End Site is a
 * joint of its own, named "<parent>_end".
 */
#include <stddef.h>

#include "sodnf/joints.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_BVH_MAX_JOINTS 1024
#define SODNF_BVH_MAX_FRAMES 10000000

typedef struct sodnf_bvh sodnf_bvh_t;

/* Parses text[0..len). NULL on error, "line L: what" in err. */
sodnf_bvh_t *sodnf_bvh_parse(const char *text, size_t len, char *err, size_t errlen);
void sodnf_bvh_destroy(sodnf_bvh_t *b);

int sodnf_bvh_num_joints(const sodnf_bvh_t *b);
const char *sodnf_bvh_joint_name(const sodnf_bvh_t *b, int j);
int sodnf_bvh_parent(const sodnf_bvh_t *b, int j); /* -1 for the root */
/* A joint by name: exactly, else ignoring case and any "namespace:" or
 * "path|" prefix (mixamorig:LeftArm finds LeftArm). -1 if none. */
int sodnf_bvh_find(const sodnf_bvh_t *b, const char *name);
/* Frames read: every whole frame line, which can be more than the
 * header's count (declared_frames) but never fewer (that is refused). */
int sodnf_bvh_num_frames(const sodnf_bvh_t *b);
int sodnf_bvh_declared_frames(const sodnf_bvh_t *b);
double sodnf_bvh_frame_time(const sodnf_bvh_t *b); /* seconds */

/* Every joint's position at a frame (0-based), pos[num_joints][3]. */
void sodnf_bvh_positions(const sodnf_bvh_t *b, int frame, double (*pos)[3]);

/* A map onto the Kinect v2 joints: joint[k] is the BVH joint that gives
 * Kinect v2 joint k, or -1 (that joint is sent NOT_TRACKED). */
typedef struct {
    char name[32]; /* "cmu", "mixamo", "humanoid", "collar" or "file" */
    int joint[SODNF_JOINTS_MAX];
} sodnf_bvh_map_t;

/* The built-in naming that has every joint the arm (SODNF_ARM_*) and the
 * trunk frame need, and of those the one that maps most joints. -1 if
 * none fits, with each naming's missing joints in err. */
int sodnf_bvh_map_builtin(const sodnf_bvh_t *b, int arm, sodnf_bvh_map_t *m, char *err, size_t errlen);
/* A map from text: one "BVH_NAME KINECT_V2_NAME" pair per line, '#'
 * comments. Unknown names on either side, or a Kinect joint given twice,
 * are errors ("line L: what"). */
int sodnf_bvh_map_parse(const sodnf_bvh_t *b, const char *text, sodnf_bvh_map_t *m, char *err,
                        size_t errlen);
/* The Kinect v2 joints the arm needs that m leaves out, as ", "-separated
 * Kinect names in out (empty if none); returns how many. */
int sodnf_bvh_map_missing(const sodnf_bvh_map_t *m, int arm, char *out, size_t outlen);

/* One frame in the Kinect v2 layout: positions times `scale` (metres per
 * file unit), mapped joints TRACKED, the rest NOT_TRACKED at 0; utime
 * frame * frame_time, body_id 1. pos is scratch of num_joints rows. */
void sodnf_bvh_frame(const sodnf_bvh_t *b, const sodnf_bvh_map_t *m, int frame, double scale,
                     double (*pos)[3], sodnf_joints_frame_t *out);

#ifdef __cplusplus
}
#endif

#endif
