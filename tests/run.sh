#!/bin/sh
# Run test binaries, keep their output in a log, fail if any fails.
# usage: run.sh BUILD LOG TEST...
# A failing test's own words (its assertions, the sanitizer's report) are
# printed at once; the end says how many passed and failed, and where the
# whole output is.
build=$1; log=$2; shift 2
mkdir -p "$(dirname "$log")"
: > "$log"
status=0
export SODNF_BIN="$build/bin"
one="$log.one"
for t in "$@"; do
    echo "== $t" | tee -a "$log"
    if ! "$t" > "$one" 2>&1; then
        status=1
        echo "FAILED: $t" | tee -a "$one"
        grep -a -E '^\[  (ERROR   |FAILED  )\]|^\[   LINE   \]|^ERROR: |runtime error|ERROR: (Address|Leak)Sanitizer|^SUMMARY: ' "$one" |
            head -n 30 | sed 's/^/    /'
    fi
    cat "$one" >> "$log"
done
rm -f "$one"
grep -a -E '^\[  (PASSED|FAILED)  \]|^\[  ERROR   \]|FAILED:|ERROR: |runtime error' "$log" || true
awk -v path="$log" '
  /^\[ +PASSED +\] [0-9]+ test/ { p += $4 }
  /^\[ +FAILED +\] [0-9]+ test/ { f += $4 }
  /^FAILED: / { crashed++ }
  END { printf "tests: %d passed, %d failed%s (the whole output: %s)\n", p, f + 0,
               (crashed > f ? sprintf(", %d programs failed", crashed) : ""), path }' "$log"
exit $status
