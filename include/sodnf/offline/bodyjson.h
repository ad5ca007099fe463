#ifndef SODNF_OFFLINE_BODYJSON_H
#define SODNF_OFFLINE_BODYJSON_H
/*
 * Readers of body-tracking JSON (docs/importing.md), each into the Kinect
 * v2 layout through sodnf/offline/remap.h:
 *
 * - Azure Kinect / Orbbec body tracking, as the SDK's offline processor
 *   writes it: "joint_names" (the 32 k4abt joints), "frames" of
 *   {"timestamp_usec", "bodies": [{"body_id", "joint_positions": [[x,y,z]
 *   ...] in mm}]}; optional per-body "confidence_level" (0 none, 1 low,
 *   2 medium, 3 high).
 * - MediaPipe Pose world landmarks: an array of frames (or {"frames":
 *   [...]}), each with a time ("time" s, "timestamp_ms" or
 *   "timestamp_usec") and "pose_world_landmarks" (or "world_landmarks"):
 *   33 landmarks {"x","y","z","visibility"} or [x,y,z,visibility], metres,
 *   hip-centred; or a list of such lists, one per person.
 *
 * scale: metres per unit of the file's positions (0.001 for Azure's mm,
 * 1 for MediaPipe). Errors name the frame ("frame 12: ...") and return -1;
 * nothing is kept then.
 */
#include <stddef.h>

#include "sodnf/offline/remap.h"

#ifdef __cplusplus
extern "C" {
#endif

int sodnf_azure_read(const char *text, size_t len, double scale, sodnf_bodies_t *out, char *err,
                     size_t errlen);

/* Landmarks with visibility below min_visibility are NOT_TRACKED, the
 * rest TRACKED (no visibility: TRACKED). */
int sodnf_mediapipe_read(const char *text, size_t len, double scale, double min_visibility,
                         sodnf_bodies_t *out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
