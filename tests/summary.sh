#!/bin/sh
# One closing line over all cmocka logs: "N passed, N failed".
cat "$@" | awk '
  /^\[ +PASSED +\] [0-9]+ test/ { p += $4 }
  /^\[ +FAILED +\] [0-9]+ test/ { f += $4 }
  END { printf "tests: %d passed, %d failed\n", p, f; exit (f > 0) }'
