#!/bin/sh
# The live daemon under a crowd's flood for SOAK_SECONDS (default 3600),
# in a private network namespace (loopback only): six people in view
# (sodnf-sim --bystanders 5), the log played again and again at
# SOAK_SPEED (default 10) times the tracker's rate, the daemon's resident
# memory and descriptors sampled every 5 s. Passes when, after a warm-up
# of SOAK_WARMUP s (default 120: LCM's and the allocator's arenas reach
# their size), the resident memory stays within 1 % + 512 kB of its
# warm-up value and no descriptor is added. Writes DIR/soak-live.rss
# (seconds, kB, descriptors) and prints a summary. Needs root (unshare -n).
# Usage: soak-live.sh BIN DIR
set -e
bin=$1
d=$2
secs=${SOAK_SECONDS:-3600}
warm=${SOAK_WARMUP:-120}
speed=${SOAK_SPEED:-10}
mkdir -p "$d"
"$bin/sodnf-sim" --out "$d/crowd.lcmlog" --count 40 --bystanders 5 --seed 8 2>/dev/null
unshare -n sh -c "
  { ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3
  url='udpm://239.255.76.67:7667?ttl=0'
  '$bin/sodnfd' -u \"\$url\" --queue 1000 --log_demos off 2> '$d/soak-live.err' & D=\$!
  sleep 0.5
  end=\$((\$(date +%s) + $secs))
  ( while [ \$(date +%s) -lt \$end ]; do lcm-logplayer -s $speed -l \"\$url\" '$d/crowd.lcmlog' > /dev/null 2>&1; done ) & P=\$!
  t0=\$(date +%s)
  while [ \$(date +%s) -lt \$end ] && kill -0 \$D 2>/dev/null; do
    echo \"\$((\$(date +%s) - t0)) \$(awk '/VmRSS/ {print \$2}' /proc/\$D/status) \$(ls /proc/\$D/fd | wc -l)\"
    sleep 5
  done > '$d/soak-live.rss'
  wait \$P
  kill -USR1 \$D; sleep 0.5; kill -TERM \$D; wait \$D; echo \$? > '$d/soak-live.rc'"
rc=$(cat "$d/soak-live.rc" 2>/dev/null || echo none)
grep '^sodnfd: frames' "$d/soak-live.err" | tail -n 1 | sed 's/^/   /'
awk -v w="$warm" '$1 >= w && !have { r0 = $2; f0 = $3; t0 = $1; have = 1 }
     have { if ($2 > m) m = $2; if ($3 > fm) fm = $3; r = $2; t = $1; n++ }
     END { if (!have) { print "   soak-live: no sample after the warm-up"; exit 1 }
           printf "   resident memory after %d s of warm-up %d kB, at %d s %d kB, max %d kB (%d samples); descriptors %d, max %d\n", t0, r0, t, r, m, n, f0, fm
           if (m > r0 * 1.01 + 512 || fm > f0) exit 1 }' "$d/soak-live.rss" || { echo "   soak-live: memory or descriptors grew"; exit 1; }
[ "$rc" = 0 ] || { echo "   soak-live: the daemon did not stop cleanly (exit $rc)"; exit 1; }
