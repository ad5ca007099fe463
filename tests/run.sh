#!/bin/sh
# Run test binaries, keep their output in a log, fail if any fails.
# usage: run.sh BUILD LOG TEST...
build=$1; log=$2; shift 2
mkdir -p "$(dirname "$log")"
: > "$log"
status=0
export SODNF_BIN="$build/bin"
for t in "$@"; do
    echo "== $t" | tee -a "$log"
    if ! "$t" >> "$log" 2>&1; then
        status=1
        echo "FAILED: $t" | tee -a "$log"
    fi
done
grep -E '^\[  (PASSED|FAILED)  \]|^\[  ERROR   \]|FAILED:|ERROR: |runtime error' "$log" || true
exit $status
