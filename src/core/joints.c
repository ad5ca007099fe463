/*
 * The joint sets (Kinect v2, Kinect v1) and the joints each arm needs.
 */
#include "sodnf/joints.h"

#include <stddef.h>
#include <string.h>

static const char *const v2_names[25] = {
    "SpineBase",  "SpineMid",  "Neck",        "Head",      "ShoulderLeft",  "ElbowLeft",
    "WristLeft",  "HandLeft",  "ShoulderRight", "ElbowRight", "WristRight", "HandRight",
    "HipLeft",    "KneeLeft",  "AnkleLeft",   "FootLeft",  "HipRight",      "KneeRight",
    "AnkleRight", "FootRight", "SpineShoulder", "HandTipLeft", "ThumbLeft", "HandTipRight",
    "ThumbRight"};

static const char *const v1_names[20] = {
    "HipCenter",  "Spine",     "ShoulderCenter", "Head",     "ShoulderLeft", "ElbowLeft",
    "WristLeft",  "HandLeft",  "ShoulderRight",  "ElbowRight", "WristRight", "HandRight",
    "HipLeft",    "KneeLeft",  "AnkleLeft",      "FootLeft", "HipRight",     "KneeRight",
    "AnkleRight", "FootRight"};

static const sodnf_joint_set_t sets[] = {
    {SODNF_JOINT_SET_KINECT_V2, "kinect_v2", 25, v2_names,
     {{1, 20, 8, 9, 10, 11, 23, 24}, {1, 20, 4, 5, 6, 7, 21, 22}}},
    {SODNF_JOINT_SET_KINECT_V1, "kinect_v1", 20, v1_names,
     {{1, 2, 8, 9, 10, 11, -1, -1}, {1, 2, 4, 5, 6, 7, -1, -1}}},
};

const sodnf_joint_set_t *sodnf_joints_get(int id)
{
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++)
        if (sets[i].id == id)
            return &sets[i];
    return NULL;
}

const sodnf_joint_set_t *sodnf_joints_by_name(const char *name)
{
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++)
        if (strcmp(sets[i].name, name) == 0)
            return &sets[i];
    return NULL;
}

int sodnf_joints_find(const sodnf_joint_set_t *set, const char *name)
{
    for (int i = 0; i < set->num_joints; i++)
        if (strcmp(set->names[i], name) == 0)
            return i;
    return -1;
}

int sodnf_joints_required(const sodnf_joint_set_t *set, int arm, int need[SODNF_JOINTS_REQUIRED_MAX])
{
    const sodnf_joints_arm_t *J = &set->arm[arm == SODNF_ARM_BOTH ? SODNF_ARM_RIGHT : arm];
    int n = 0;
    need[n++] = J->spine_mid;
    need[n++] = J->spine_shoulder;
    for (int s = 0; s < 2; s++) {
        if (arm != SODNF_ARM_BOTH && s != arm)
            continue;
        const sodnf_joints_arm_t *A = &set->arm[s];
        need[n++] = A->shoulder;
        need[n++] = A->elbow;
        need[n++] = A->wrist;
    }
    return n;
}
