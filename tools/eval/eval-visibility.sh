#!/bin/sh
# make eval-visibility: the camera bridge's --min-visibility against the
# share of frames whose arm the daemon could not read, per arm and reason,
# on a real video (Debian opencv-doc's vtest.avi, all its frames, unpaced)
# through the bridge into a live daemon reading both arms, in a private
# network namespace (loopback only). Needs root (unshare -n); installs
# what it needs as make test-bridge does. Prints one row per threshold;
# the daemon's lines are in BUILD/eval-visibility/.
set -e
build=${1:-build}
bin="$build/bin"
d="$build/eval-visibility"
sh tools/scripts/deps.sh opencv-doc python3-venv
make --no-print-directory bridge BUILD="$build" >/dev/null
py="$build/venv-bridge/bin/python"
video=/usr/share/doc/opencv-doc/examples/data/vtest.avi
mkdir -p "$d"
echo "| --min-visibility | frames published | right arm not read | left arm not read | reasons (right; left) |"
echo "|---|---|---|---|---|"
for v in ${THRESHOLDS:-0.3 0.5 0.7 0.9}; do
    unshare -n sh -c "
      ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 3
      export LCM_DEFAULT_URL='udpm://239.255.76.67:7667?ttl=0'
      '$bin/sodnfd' --side both --log_demos off 2> '$d/daemon_$v.err' & D=\$!
      sleep 1
      '$py' tools/bridge/sodnf-bridge-mediapipe --video '$video' --rate 0 --min-visibility $v 2> '$d/bridge_$v.err'
      sleep 1
      kill -INT \$D; wait \$D"
    pub=$(sed -n 's/.*done: [0-9]* frames read, \([0-9]*\) published.*/\1/p' "$d/bridge_$v.err")
    arm() { sed -n "s/^sodnfd: the $1 arm not read in \([0-9.]*\) % of the followed frames (\(.*\))/\1 %|\2/p" "$d/daemon_$v.err"; }
    r=$(arm right); l=$(arm left)
    echo "| $v | ${pub:-?} | ${r%%|*} | ${l%%|*} | ${r#*|}; ${l#*|} |"
done
