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
# seed corpora from real inputs
for t in daemon files programs; do mkdir -p "$out/corpus_$t"; done
printf '\000' > "$out/corpus_daemon/empty"
for f in tests/fixtures/msr/*.txt; do
    { printf '\000'; head -c 4000 "$f"; } > "$out/corpus_programs/msr_$(basename "$f")"
done
{ printf '\001'; head -c 4000 tests/fixtures/utkinect/joints_s01_e01.txt; } > "$out/corpus_programs/utk"
{ printf '\003'; printf 'mode = each\nk_bp = 0.5 0.7\ntrials = 2\n'; } > "$out/corpus_programs/spec"
{ printf '\000'; cat dist/sodnfd.conf; } > "$out/corpus_files/config"
{ printf '\003'; printf 'demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n0,1,a,1,10.5,10.2,44,1.2,600\n'; } > "$out/corpus_files/centroids"
status=0
summary=""
for t in daemon files programs; do
    log="$out/$t.log"
    if ! "$out/fuzz_$t" -max_total_time="$secs" -artifact_prefix="$out/crash-$t-" -print_final_stats=1 \
        "$out/corpus_$t" > "$log" 2>&1; then
        status=1
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    crashes=$(ls "$out"/crash-$t-crash-* "$out"/crash-$t-leak-* "$out"/crash-$t-timeout-* "$out"/crash-$t-oom-* 2>/dev/null | wc -l)
    slow=$(ls "$out"/crash-$t-slow-unit-* 2>/dev/null | wc -l)
    summary="$summary
  fuzz_$t: ${runs:-?} executions in ${secs} s, $crashes crash(es), $slow slow input(s)"
done
echo "fuzz summary:$summary"
[ $status -eq 0 ] || echo "fuzz: a target failed: see $out/*.log and $out/crash-*"
exit $status
