#!/usr/bin/env python3
"""make eval-reid: how far and how long a person MediaPipe loses and finds
again has moved, measured on a real video, to choose the bridge's
--reid-timeout and --reid-distance.

    measure_reid.py VIDEO [--starts N] [--seed S]

A loss is made by blanking G frames of the video (an occlusion: the pose
tracker sees nothing), after 20 frames of tracking, at N start frames
drawn with SEED. Who is found after the gap is judged against the same
frames played without the blank: if the shoulders' midpoint found is
within 0.03 image widths of the unblanked run's at that frame, it is the
person MediaPipe was following (the same), else another one. One row per
loss on stdout (CSV: start,gap_frames,gap_s,found_after_s,distance,same),
then a summary per gap and the largest distance of a same-person
re-detection against the smallest of another person's on stderr."""
import argparse
import importlib.machinery
import importlib.util
import os
import random
import sys

SAME_WITHIN = 0.03  # image widths: the unblanked run's person, found again


def quiet_libraries():
    """The bridge's own filter of the libraries' stderr lines."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sodnf-bridge-mediapipe")
    loader = importlib.machinery.SourceFileLoader("bridge", path)
    bridge = importlib.util.module_from_spec(importlib.util.spec_from_loader("bridge", loader))
    loader.exec_module(bridge)
    bridge.quiet_libraries(False)


def where(r):
    if not r.pose_landmarks:
        return None
    lm = r.pose_landmarks.landmark
    return ((lm[11].x + lm[12].x) / 2, (lm[11].y + lm[12].y) / 2)


def main():
    ap = argparse.ArgumentParser(description="re-detection distances on a real video")
    ap.add_argument("video")
    ap.add_argument("--starts", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--gaps", default="1,2,3,5,10,20", help="blanked frames, comma-separated")
    a = ap.parse_args()
    quiet_libraries()
    import cv2
    import mediapipe as mp
    import numpy as np

    cap = cv2.VideoCapture(a.video)
    if not cap.isOpened():
        sys.exit("measure_reid: cannot open %s" % a.video)
    fps = cap.get(cv2.CAP_PROP_FPS) or 30.0
    frames = []
    while True:
        ok, img = cap.read()
        if not ok:
            break
        frames.append(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))
    gaps = [int(g) for g in a.gaps.split(",")]
    lead, tail = 20, 30
    rng = random.Random(a.seed)
    hi = len(frames) - max(gaps) - tail
    if hi <= lead:
        sys.exit("measure_reid: the video is too short")
    black = np.zeros_like(frames[0])

    def run(first, n, blank):
        pose = mp.solutions.pose.Pose(static_image_mode=False, model_complexity=1)
        out = []
        for i in range(first, first + n):
            out.append(where(pose.process(black if blank(i) else frames[i])))
        pose.close()
        return out

    # the whole video once, unblanked: who MediaPipe follows at each frame;
    # a loss starts only where it has followed someone for the lead
    ref = run(0, len(frames), lambda i: False)
    ok = [s for s in range(lead, hi) if all(ref[j] is not None for j in range(s - lead, s))]
    if len(ok) < a.starts:
        sys.exit("measure_reid: only %d frames follow a tracked stretch" % len(ok))
    starts = sorted(rng.sample(ok, a.starts))

    print("start,gap_frames,gap_s,found_after_s,distance,same")
    rows = []
    done = 0
    for s in starts:
        # the same frames, unblanked, from the same fresh start: who a
        # run that lost nobody follows after the gap
        same_run = run(s - lead, lead + max(gaps) + tail, lambda i: False)
        for g in gaps:
            got = run(s - lead, lead + g + tail, lambda i, s=s, g=g: s <= i < s + g)
            last = next((p for p in reversed(got[:lead]) if p), None)
            k = next((j for j in range(lead + g, len(got)) if got[j]), None)
            done += 1
            if sys.stderr.isatty():
                print("\rmeasure_reid: %d of %d losses" % (done, len(starts) * len(gaps)), end="", file=sys.stderr)
            if last is None or k is None:
                continue
            p, q = got[k], same_run[k]
            dist = ((p[0] - last[0]) ** 2 + (p[1] - last[1]) ** 2) ** 0.5
            same = q is not None and ((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5 <= SAME_WITHIN
            after = (k - lead) / fps  # from the first blank frame to the re-detection
            rows.append((s, g, g / fps, after, dist, same))
            print("%d,%d,%.3f,%.3f,%.4f,%d" % (s, g, g / fps, after, dist, same))
    if sys.stderr.isatty():
        print(file=sys.stderr)
    print("measure_reid: %s, %.1f fps, seed %d, %d starts" % (a.video, fps, a.seed, len(starts)), file=sys.stderr)
    for g in gaps:
        r = [x for x in rows if x[1] == g]
        same = [x[4] for x in r if x[5]]
        print("measure_reid: gap %2d frames (%.2f s): %d re-detected, %d the same person, distance of the same "
              "max %.3f, of another min %s" % (
                  g, g / fps, len(r), len(same), max(same) if same else 0,
                  "%.3f" % min(x[4] for x in r if not x[5]) if len(same) < len(r) else "-"), file=sys.stderr)
    same = [x[4] for x in rows if x[5]]
    other = [x[4] for x in rows if not x[5]]
    print("measure_reid: all gaps: same person %d, distance max %.3f (95th %.3f); another person %d, distance min %s"
          % (len(same), max(same) if same else 0, sorted(same)[int(0.95 * (len(same) - 1))] if same else 0,
             len(other), "%.3f" % min(other) if other else "-"), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
