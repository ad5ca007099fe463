#!/bin/sh
# make test-interop: every message type, logged by the daemon, decoded by
# the Java classes (the jar the build makes, LCM's Java log reader) and by
# the Python package (the `lcm` module from PyPI in a virtual environment);
# and the Python example run on the log. Installs what it needs (Debian:
# liblcm-java, a headless JDK, python3-venv; PyPI: lcm). Ends with one line
# "interop: N passed, N failed".
set -e
build=${1:-build}
bin="$build/bin"
d="$build/interop"
sh tools/scripts/deps.sh liblcm-java default-jdk-headless python3-venv
make --no-print-directory java BUILD="$build" >/dev/null
rm -rf "$d"
mkdir -p "$d"
venv="$build/venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q lcm
fi
py="$venv/bin/python"
export PYTHONPATH="$build/lcmgen/python"
# a log of every type: skeletons and markers in, angles, centroids, field
# snapshots and status out
"$bin/sodnf-sim" --out "$d/in.lcmlog" --count 4 2>/dev/null
"$bin/sodnfd" --replay "$d/in.lcmlog" --out "$d/out.lcmlog" --field_every 20 2>/dev/null
pass=0
fail=0
check() { if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "interop: FAILED: $*"; fi; }
mkdir -p "$d/classes"
javac -d "$d/classes" -cp "$build/lib/sodnf-lcmtypes.jar:/usr/share/java/lcm.jar" tools/interop/Decode.java
check java -cp "$d/classes:$build/lib/sodnf-lcmtypes.jar:/usr/share/java/lcm.jar" Decode --centroids "$d/java.csv" \
    --angles "$d/java_angles.csv" "$d/in.lcmlog" "$d/out.lcmlog"
check "$py" tools/interop/decode.py --centroids "$d/py.csv" --angles "$d/py_angles.csv" "$d/in.lcmlog" "$d/out.lcmlog"
# the round trip: what C wrote, Java and Python read the same (place,
# novelty, place_distance of every centroid, to the logger's 6 decimals)
"$bin/sodnf-log" --replay "$d/out.lcmlog" --centroids "$d/c.csv" 2>/dev/null
grep -v '^#' "$d/c.csv" | tail -n +2 | cut -d, -f1,10,11,12 > "$d/c.cols"
check cmp -s "$d/c.cols" "$d/py.csv"
check cmp -s "$d/c.cols" "$d/java.csv"
# the angles of both arms (a message per arm and frame): what the C
# logger wrote, to 6 decimals, is what Java and Python read
"$bin/sodnf-log" --replay "$d/out.lcmlog" --centroids "$d/c2.csv" --angles "$d/a.csv" 2>/dev/null
grep -v '^#' "$d/a.csv" | tail -n +2 | awk -F, '{ printf "%s,%s,%s,%s", $1, $2, $3, $11;
    for (k = 4; k <= 10; k++) if ($k == "") printf ","; else printf ",%.6f", $k; printf "\n" }' > "$d/a.cols"
check test "$(grep -c ',left,' "$d/a.cols")" -gt 0 -a "$(grep -c ',left,' "$d/a.cols")" -eq "$(grep -c ',right,' "$d/a.cols")"
# (the logger writes 9 significant digits, the readers 6 decimals: the
# same row to 1e-6 rad, the same utime, body, side and mask exactly)
same_angles() {
    [ "$(wc -l < "$1")" -eq "$(wc -l < "$2")" ] && paste -d'|' "$1" "$2" | awk -F'|' '{
        na = split($1, a, ","); nb = split($2, b, ",");
        if (na != nb) exit 1;
        for (k = 1; k <= na; k++)
            if (k <= 4 ? a[k] != b[k] : ((a[k] == "") != (b[k] == "") || (a[k] != "" && (a[k] - b[k] > 1.5e-6 || b[k] - a[k] > 1.5e-6)))) exit 1 }'
}
check same_angles "$d/a.cols" "$d/py_angles.csv"
check same_angles "$d/a.cols" "$d/java_angles.csv"
# the example, on the recorded session: one line per centroid
# (and it ends at the log's end: a hang would be timeout's 124)
rc=0
timeout 60 "$py" tools/interop/centroids.py "file://$(cd "$d" && pwd)/out.lcmlog" > "$d/example.txt" 2>&1 || rc=$?
check test "$rc" -eq 0
n=$("$bin/sodnf-log" --replay "$d/out.lcmlog" --centroids "$d/c.csv" 2>&1 | sed -n 's/^sodnf-log: \([0-9]*\) centroids.*/\1/p')
got=$(grep -c '^presentation ' "$d/example.txt" || true)
check test "$got" -eq "$n" -a "$n" -gt 0
echo "interop: python example printed $got of $n centroids"
echo "interop: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
