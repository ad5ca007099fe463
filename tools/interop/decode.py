#!/usr/bin/env python3
"""Decode every message of an LCM log with the generated Python classes;
print how many of each type decoded, and fail on any that does not.
With --centroids FILE, also write each centroid's demo_index, place,
novelty and place_distance (as the C logger writes them) for comparison;
with --angles FILE, each arm_angles_t (one per arm and frame) as utime,
body_id, side, valid mask and the valid angles to 6 decimals."""
import math
import sys

import lcm

import sodnf

TYPES = {"SKELETON": sodnf.skeleton_t, "SODNF_MARKER": sodnf.marker_t, "SODNF_ANGLES": sodnf.arm_angles_t,
         "SODNF_CENTROID": sodnf.centroid_t, "SODNF_FIELD": sodnf.field_t, "SODNF_STATUS": sodnf.status_t,
         "SODNF_PLACES": sodnf.place_table_t, "SODNF_PREDICTION": sodnf.prediction_t}

args = sys.argv[1:]
rows = angles = None
while len(args) >= 2 and args[0] in ("--centroids", "--angles"):
    if args[0] == "--centroids":
        rows = open(args[1], "w")
    else:
        angles = open(args[1], "w")
    args = args[2:]


def num(x):
    return "" if math.isnan(x) else "%.6f" % x


counts = {}
bad = 0
for path in args:
    for ev in lcm.EventLog(path, "r"):
        t = TYPES.get(ev.channel)
        if t is None:
            continue
        try:
            m = t.decode(ev.data)
        except ValueError:
            bad += 1
            continue
        counts[t.__name__] = counts.get(t.__name__, 0) + 1
        if t is sodnf.centroid_t:
            if m.field_size <= 0 or m.place < -1 or not 0 <= m.novelty <= 2:
                bad += 1
            if rows:
                rows.write("%d,%d,%s,%s\n" % (m.demo_index, m.place, num(m.novelty), num(m.place_distance)))
        if t is sodnf.arm_angles_t:
            # one message per arm: utime, body, side, mask, the valid angles
            if m.side not in (sodnf.arm_angles_t.RIGHT, sodnf.arm_angles_t.LEFT):
                bad += 1
            if angles:
                mask = (m.valid_mask & 0x7f) if m.reject == 0 else 0
                cells = [num(m.theta[k]) if mask >> k & 1 else "" for k in range(7)]
                side = "left" if m.side == sodnf.arm_angles_t.LEFT else "right"
                angles.write("%d,%d,%s,%d,%s\n" % (m.utime, m.body_id, side, mask, ",".join(cells)))
        if t is sodnf.place_table_t and (m.num_places != len(m.id) or any(b <= a for a, b in zip(m.id, m.id[1:]))
                                         or len(m.type) != m.num_places or not set(m.type) <= set(m.id)):
            bad += 1
for name in sorted(counts):
    print("python %s %d" % (name, counts[name]))
print("python undecodable %d" % bad)
if rows:
    rows.close()
if angles:
    angles.close()
sys.exit(1 if bad or len(counts) < len(TYPES) else 0)
