#!/usr/bin/env python3
"""Decode every message of an LCM log with the generated Python classes;
print how many of each type decoded, and fail on any that does not."""
import sys

import lcm

import sodnf

TYPES = {"SKELETON": sodnf.skeleton_t, "SODNF_MARKER": sodnf.marker_t, "SODNF_ANGLES": sodnf.arm_angles_t,
         "SODNF_CENTROID": sodnf.centroid_t, "SODNF_FIELD": sodnf.field_t, "SODNF_STATUS": sodnf.status_t}

counts = {}
bad = 0
for path in sys.argv[1:]:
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
        if t is sodnf.centroid_t and m.field_size <= 0:
            bad += 1
for name in sorted(counts):
    print("python %s %d" % (name, counts[name]))
print("python undecodable %d" % bad)
sys.exit(1 if bad or len(counts) < len(TYPES) else 0)
