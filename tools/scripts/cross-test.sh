#!/bin/sh
# make cross-test CROSS=...: the cross-built C tests under qemu-user (the
# programs they start run under qemu too, through wrappers), then a
# replay of the same recording through the target's sodnfd and the host's,
# their centroid tables compared. Ends with "cross-test: N passed, N failed".
# TESTS="test_cli test_failures" runs only those (an emulated run of all
# takes tens of minutes).
set -e
cross=$1
sysroot=$2
cb=$3
host=$4
case "$cross" in
aarch64-linux-gnu) q=qemu-aarch64 ;;
arm-linux-gnueabihf) q=qemu-arm ;;
*) echo "cross-test: CROSS=$cross?" >&2; exit 2 ;;
esac
libs="$sysroot/usr/lib/$cross:$sysroot/lib/$cross:$(pwd)/$cb/lib"
run_target() { "$q" -L "/usr/$cross" -E "LD_LIBRARY_PATH=$libs" "$@"; }
# the programs a test starts, as the target runs them
w="$(pwd)/$cb/qbin"
rm -rf "$w"
mkdir -p "$w"
# (compiled, not #!/bin/sh: see qemu-exec.c for the descriptor limit)
${HOST_CC:-cc} -std=c11 -Wall -Wextra -Werror -o "$w/.qemu-exec" tools/scripts/qemu-exec.c \
    -DQEMU="\"$q\"" -DQEMU_L="\"/usr/$cross\"" -DLIBS="\"$libs\"" -DTARGET_BIN="\"$(pwd)/$cb/bin\""
for p in "$cb"/bin/*; do
    ln "$w/.qemu-exec" "$w/$(basename "$p")"
done
# the programs that link OpenCV are not cross-built: the tests that call
# them get the host's (they read and write files only, no model state)
for p in "$host"/bin/*; do
    n=$(basename "$p")
    [ -e "$w/$n" ] || ln -s "$(pwd)/$p" "$w/$n"
done
log="$cb/cross-test.log"
: > "$log"
pass=0
fail=0
for t in "$cb"/tests/test_*; do
    if [ -n "${TESTS:-}" ]; then
        case " $TESTS " in *" $(basename "$t") "*) ;; *) continue ;; esac
    fi
    echo "== $t" | tee -a "$log"
    # emulation runs tens of times slower: the live test's waits stretch
    if SODNF_BIN="$w" SODNF_TEST_SLOW=8 run_target "$t" >> "$log" 2>&1; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        echo "FAILED: $t (output in $log)"
    fi
done
# one recording, learnt on the target and on the host
d="$cb/replay"
rm -rf "$d"
mkdir -p "$d"
"$host/bin/sodnf-sim" --out "$d/sim.lcmlog" --count 10 --seed 3 2>/dev/null
for who in host target; do
    if [ $who = host ]; then
        "$host/bin/sodnfd" --replay "$d/sim.lcmlog" --out "$d/$who.out" 2>/dev/null
    else
        run_target "$cb/bin/sodnfd" --replay "$d/sim.lcmlog" --out "$d/$who.out" 2>/dev/null
    fi
    "$host/bin/sodnf-log" --replay "$d/$who.out" --centroids "$d/$who.csv" 2>/dev/null
    grep -v '^#' "$d/$who.csv" > "$d/$who.rows"
done
n=$(tail -n +2 "$d/host.rows" | wc -l)
same=$(awk -F, 'NR == FNR { a[FNR] = $0; next } FNR > 1 && a[FNR] == $0 { s++ } END { print s + 0 }' "$d/host.rows" "$d/target.rows")
near=$(awk -F, 'NR == FNR { v[FNR] = $4; c[FNR] = $5; next }
    FNR > 1 { d = c[FNR] - $5; if (d < 0) d = -d; if (v[FNR] == $4 && d <= 0.5) s++ } END { print s + 0 }' "$d/host.rows" "$d/target.rows")
echo "cross-test: replay of $n presentations: $same rows identical to the host's, $near with the same validity and centre within 0.5 neurons"
if [ "$n" -gt 0 ] && [ "$near" -eq "$n" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAILED: the replay's centroids"; fi
echo "cross-test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
