#!/bin/sh
# make fuzz: libFuzzer (clang) on everything that reads outside input:
#   fuzz_daemon    LCM messages through the daemon's handling, and frames
#                  built from the bytes through the angle path
#   fuzz_files     config files, checkpoints, statistics files, centroid
#                  and vector CSVs, label maps
#   fuzz_programs  the importers' parsers (MSR, UTKinect, CSV), sweep specs
# Each runs FUZZ_SECONDS (default 60) from a corpus seeded with real files;
# a crash leaves build/fuzz/crash-* and fails the target. Summary at the end.
set -e
build=${1:-build}
secs=${FUZZ_SECONDS:-60}
out="$build/fuzz"
mkdir -p "$out"
rm -f "$out"/crash-*
CC=${FUZZ_CC:-clang}
flags="-std=c11 -g -O1 -DSODNF_NO_CLONES -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -D_POSIX_C_SOURCE=200809L -Iinclude -I$build/lcmgen -Isrc/core -Itools/cli"
lib="src/core/*.c src/offline/*.c"
common="src/lcm/*.c tools/cli/*.c $build/lcmgen/*.c"
echo "fuzz: building with $CC"
$CC $flags fuzz/fuzz_daemon.c $lib $common -o "$out/fuzz_daemon" -llcm -lfftw3 -lm
$CC $flags fuzz/fuzz_files.c $lib $common -o "$out/fuzz_files" -llcm -lfftw3 -lm
$CC $flags -c tools/sodnf-import.c -Dmain=import_main -o "$out/import.o"
$CC $flags -c tools/sodnf-sweep.c -Dmain=sweep_main -o "$out/sweep.o"
$CC $flags fuzz/fuzz_programs.c "$out/import.o" "$out/sweep.o" $lib $common -o "$out/fuzz_programs" -llcm -lfftw3 -lm
# the corpora live in the repository (fuzz/corpus/TARGET): a run starts
# from them; a long run merges what it found back into them (minimised)
for t in daemon files programs; do
    rm -rf "$out/corpus_$t"
    mkdir -p "$out/corpus_$t"
    cp fuzz/corpus/$t/* "$out/corpus_$t/" 2>/dev/null || true
done
runs_arg=""
[ -n "${FUZZ_RUNS:-}" ] && runs_arg="-runs=$FUZZ_RUNS"
status=0
summary=""
for t in ${FUZZ_TARGETS:-daemon files programs}; do
    log="$out/$t.log"
    if ! "$out/fuzz_$t" -max_total_time="$secs" $runs_arg -artifact_prefix="$out/crash-$t-" -print_final_stats=1 \
        "$out/corpus_$t" > "$log" 2>&1; then
        status=1
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    crashes=$(ls "$out"/crash-$t-crash-* "$out"/crash-$t-leak-* "$out"/crash-$t-timeout-* "$out"/crash-$t-oom-* 2>/dev/null | wc -l)
    slow=$(ls "$out"/crash-$t-slow-unit-* 2>/dev/null | wc -l)
    # every crash becomes a regression input of make test
    for c in "$out"/crash-$t-crash-* "$out"/crash-$t-leak-* "$out"/crash-$t-oom-*; do
        [ -f "$c" ] && cp "$c" "tests/fuzz-regress/$t-$(basename "$c" | sed 's/.*-//')"
    done
    if [ "${FUZZ_KEEP:-0}" = 1 ]; then
        "$out/fuzz_$t" -merge=1 "fuzz/corpus/$t" "$out/corpus_$t" > "$out/$t.merge.log" 2>&1 || true
    fi
    summary="$summary
  fuzz_$t: ${runs:-?} executions in at most ${secs} s, $crashes crash(es), $slow slow input(s), corpus $(ls fuzz/corpus/$t | wc -l) inputs"
done
echo "fuzz summary:$summary"
[ $status -eq 0 ] || echo "fuzz: a target failed: see $out/*.log and $out/crash-* (copied into tests/fuzz-regress/)"
exit $status
