#!/bin/sh
# make eval-reid: the bridge's re-identification defaults measured on a
# real video (Debian opencv-doc's vtest.avi, people walking: the worst
# case for a person standing before a robot). Losses are made by blanking
# 1-20 frames after a tracked stretch (tools/bridge/measure_reid.py says
# how the same person is told from another). Installs what it needs as
# make test-bridge does. Writes BUILD/eval-reid/reid.csv, prints the summary.
set -e
build=${1:-build}
d="$build/eval-reid"
sh tools/scripts/deps.sh opencv-doc python3-venv
make --no-print-directory bridge BUILD="$build" >/dev/null
mkdir -p "$d"
"$build/venv-bridge/bin/python" tools/bridge/measure_reid.py /usr/share/doc/opencv-doc/examples/data/vtest.avi \
    --starts "${STARTS:-80}" --seed "${SEED:-1}" > "$d/reid.csv"
echo "eval-reid: rows in $d/reid.csv"
