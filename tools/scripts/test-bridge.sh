#!/bin/sh
# make test-bridge: the MediaPipe camera bridge on a real video (Debian
# opencv-doc's vtest.avi, the clip the MediaPipe fixtures were made from),
# live: the bridge publishes in a private network namespace, the daemon
# takes the frames, sodnf-mark around a stretch gives a demonstration and
# a centroid; the bridge's frame rate and latency are reported. Its
# conversion to the Kinect layout is also checked against sodnf-import's on
# the fixture's landmarks (the same numbers, to float precision). Installs
# what it needs (Debian: opencv-doc, python3-venv; PyPI: the pinned
# tools/bridge/requirements.txt in BUILD/venv-bridge). Needs root
# (unshare -n). Ends with "bridge: N passed, N failed".
set -e
build=${1:-build}
bin="$build/bin"
d="$build/bridge"
sh tools/scripts/deps.sh opencv-doc python3-venv
make --no-print-directory bridge BUILD="$build" >/dev/null
venv="$build/venv-bridge"
py="$venv/bin/python"
video=/usr/share/doc/opencv-doc/examples/data/vtest.avi
rm -rf "$d"
mkdir -p "$d"
pass=0
fail=0
check() { if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "bridge: FAILED: $*"; fi; }

# 0. the bridge's own logic: identity across re-detection, its own lines only
check "$py" tools/bridge/test_bridge.py

# 1. the conversion, against the C importer, on the fixture's landmarks
"$bin/sodnf-import" mediapipe tests/fixtures/mediapipe/vtest_walk.json --out "$d/fixture.lcmlog" 2>/dev/null
PYTHONPATH="$build/lcmgen/python" "$py" - "$d/fixture.lcmlog" <<'PY' > "$d/convert.txt" 2>&1 && conv=ok || conv=bad
import importlib.machinery, importlib.util, json, sys, types
import lcm
from sodnf import skeleton_t
loader = importlib.machinery.SourceFileLoader("bridge", "tools/bridge/sodnf-bridge-mediapipe")
spec = importlib.util.spec_from_loader("bridge", loader)
bridge = importlib.util.module_from_spec(spec)
loader.exec_module(bridge)
frames = [f for f in json.load(open("tests/fixtures/mediapipe/vtest_walk.json")) if f["pose_world_landmarks"]]
logged = [skeleton_t.decode(e.data) for e in lcm.EventLog(sys.argv[1], "r") if e.channel == "SKELETON"]
assert len(frames) == len(logged) == 40, (len(frames), len(logged))
worst = 0.0
for f, m in zip(frames, logged):
    lms = [types.SimpleNamespace(**p) for p in f["pose_world_landmarks"]]
    pos, st = bridge.to_kinect(lms, 0.5)
    for k in range(25):
        assert st[k] == m.state[k], (k, st[k], m.state[k])
        if st[k]:
            worst = max(worst, max(abs(pos[k][a] - m.position[k][a]) for a in range(3)))
assert worst < 1e-6, worst
print("conversion: 40 frames, every state equal, positions within %.2g m of sodnf-import's" % worst)
PY
cat "$d/convert.txt"
check test "$conv" = ok

# 2. live: bridge -> daemon -> logger, marked by sodnf-mark
unshare -n sh -c "
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3
  export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0'
  '$bin/sodnfd' 2> '$d/daemon.err' & D=\$!
  '$bin/sodnf-log' --centroids '$d/centroids.csv' 2> '$d/log.err' & L=\$!
  sleep 1
  '$bin/sodnf-mark' start walk 2>/dev/null
  '$py' tools/bridge/sodnf-bridge-mediapipe --video '$video' --from 560 --count 60 --rate 0 2> '$d/bridge.err'
  echo \$? > '$d/bridge.rc'
  '$bin/sodnf-mark' end 2>/dev/null
  sleep 1
  kill -INT \$D; wait \$D; echo \$? > '$d/daemon.rc'
  kill -TERM \$L; wait \$L"
grep '^sodnf-bridge-mediapipe: done' "$d/bridge.err" | sed 's/^/  /'
# nothing but the bridge's own lines (the libraries' are behind --verbose)
check test -z "$(grep -v '^sodnf-bridge-mediapipe: ' "$d/bridge.err")"
check test "$(cat "$d/bridge.rc")" = 0
check test "$(cat "$d/daemon.rc")" = 0
acc=$(sed -n 's/^sodnfd: frames [0-9]* (accepted \([0-9]*\).*/\1/p' "$d/daemon.err" | tail -n 1)
echo "  the daemon: $(grep '^sodnfd: frames' "$d/daemon.err" | tail -n 1)"
check test "${acc:-0}" -gt 40
rows=$(grep -v '^#' "$d/centroids.csv" | tail -n +2 | wc -l)
echo "  centroids logged: $rows ($(grep -v '^#' "$d/centroids.csv" | tail -n +2 | cut -d, -f3 | tr '\n' ' '))"
check test "$rows" -eq 1
check grep -q ',walk,' "$d/centroids.csv"
echo "bridge: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
