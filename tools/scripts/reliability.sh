#!/bin/sh
# make reliability: faults and a soak, within a few minutes (root: it uses
# a private mount namespace for the full and read-only disks).
#   1. checkpoint on a full disk and on a read-only directory
#   2. kill -9 in a loop during a replay: the checkpoint always loads
#   3. a soak: hours of tracker time at full speed, memory and descriptors
#   4. valgrind on a short replay
# Prints what it tried and what happened; exits non-zero on a failure.
set -u
build=${1:-build}
bin=$(cd "$build/bin" && pwd)
d=$(mktemp -d /tmp/sodnf_rel_XXXXXX)
fail=0
say() { printf '%s\n' "$*"; }
bad() { say "FAILED: $*"; fail=1; }

"$bin/sodnf-sim" --out "$d/small.lcmlog" --count 6 --seed 2 2>/dev/null
ndemo=60

say "== 1. checkpoint on a full disk"
unshare -m sh -c "
  mkdir -p $d/full && mount -t tmpfs -o size=700k tmpfs $d/full &&
  $bin/sodnfd --replay $d/small.lcmlog --out $d/o1.lcmlog --checkpoint $d/full/ck --checkpoint_every 5 2> $d/full.err;
  echo \$? > $d/full.rc; cp $d/full/ck $d/full_ck_after 2>/dev/null; umount $d/full"
rc=$(cat "$d/full.rc")
n=$("$bin/sodnf-log" --replay "$d/o1.lcmlog" --centroids "$d/o1.csv" 2>&1 | sed -n 's/sodnf-log: \([0-9]*\) centroids.*/\1/p')
fails=$(grep -c 'No space left' "$d/full.err")
say "   daemon exit $rc, $n of $ndemo centroids published, $fails checkpoint writes refused with ENOSPC"
[ "$rc" = 0 ] && [ "$n" = "$ndemo" ] && [ "$fails" -ge 1 ] || bad "full disk"
if [ -f "$d/full_ck_after" ]; then
    cp "$d/full_ck_after" "$d/probe.ck"
    "$bin/sodnfd" --replay "$d/small.lcmlog" --out /dev/null --checkpoint "$d/probe.ck" 2>/dev/null \
        && say "   the checkpoint left on the full disk loads" || bad "checkpoint after ENOSPC does not load"
fi

say "== 1b. checkpoint in a read-only directory"
"$bin/sodnfd" --replay "$d/small.lcmlog" --out /dev/null --checkpoint "$d/ro_seed.ck" 2>/dev/null
unshare -m sh -c "
  mkdir -p $d/ro && mount -t tmpfs tmpfs $d/ro && cp $d/ro_seed.ck $d/ro/ck && mount -o remount,ro $d/ro &&
  $bin/sodnfd --replay $d/small.lcmlog --out $d/o2.lcmlog --checkpoint $d/ro/ck --checkpoint_every 5 2> $d/ro.err;
  echo \$? > $d/ro.rc; cmp -s $d/ro/ck $d/ro_seed.ck && echo same > $d/ro.same; umount $d/ro"
rc=$(cat "$d/ro.rc")
fails=$(grep -c 'Read-only' "$d/ro.err")
say "   daemon exit $rc, $fails checkpoint writes refused (read-only), old checkpoint $(cat $d/ro.same 2>/dev/null || echo CHANGED)"
[ "$rc" = 0 ] && [ "$fails" -ge 1 ] && [ -f "$d/ro.same" ] || bad "read-only directory"

say "== 2. kill -9 in a loop during a replay"
"$bin/sodnf-sim" --out "$d/mid.lcmlog" --count 20 --seed 3 2>/dev/null
ok=0
for i in 1 2 3 4 5 6 7 8 9 10; do
    "$bin/sodnfd" --replay "$d/mid.lcmlog" --out "$d/k.lcmlog" --speed 30 --checkpoint "$d/k.ck" --checkpoint_every 1 2>/dev/null &
    pid=$!
    sleep "0.$(( (i * 37) % 9 + 1 ))"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
    if [ -f "$d/k.ck" ]; then
        cp "$d/k.ck" "$d/kprobe.ck"
        if "$bin/sodnfd" --replay "$d/small.lcmlog" --out /dev/null --checkpoint "$d/kprobe.ck" 2>/dev/null; then
            ok=$((ok + 1))
        else
            bad "kill $i: the checkpoint does not load"
        fi
    else
        ok=$((ok + 1)) # killed before the first checkpoint: nothing to lose
    fi
done
"$bin/sodnfd" --replay "$d/mid.lcmlog" --out "$d/k.lcmlog" --checkpoint "$d/k.ck" 2>"$d/k.err" || bad "resume after the kills"
say "   10 kills, the checkpoint loaded after $ok; the last run resumed: $(grep -o 'resumed from.*learnt' $d/k.err)"

say "== 3. soak: hours of tracker time at full speed"
"$bin/sodnf-sim" --out "$d/soak.lcmlog" --count 1000 --seed 4 2>"$d/soak.sim"
frames=$(sed -n 's/.* \([0-9]*\) frames.*/\1/p' "$d/soak.sim")
"$bin/sodnfd" --replay "$d/soak.lcmlog" --out /dev/null --checkpoint "$d/soak.ck" --checkpoint_every 50 2>"$d/soak.err" &
pid=$!
: > "$d/rss"
while kill -0 $pid 2>/dev/null; do
    rss=$(awk '/VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null)
    fds=$(ls /proc/$pid/fd 2>/dev/null | wc -l)
    [ -n "$rss" ] && echo "$rss $fds" >> "$d/rss"
    sleep 0.2
done
wait $pid || bad "soak run"
hours=$(awk -v f="$frames" 'BEGIN { printf "%.1f", f / 30 / 3600 }')
say "   $frames frames ($hours h at 30 Hz): $(grep -o 'replay done in [0-9.]* s' $d/soak.err)"
# the first sample is taken before start-up has allocated anything: the
# baseline is the second
awk 'NR == 2 { r0 = $1; f0 = $2 } NR >= 2 { if ($1 > m) m = $1; if ($2 > fm) fm = $2; r = $1; f = $2 }
     END { printf "   resident memory after start-up %d kB, at the end %d kB, max %d kB over %d samples; descriptors %d, max %d\n", r0, r, m, NR - 1, f0, fm
           if (NR < 4 || m > r0 * 1.02 + 256 || fm > f0) exit 1 }' "$d/rss" || bad "memory or descriptors grew during the soak"

say "== 3b. a flood over UDP multicast (private network namespace, loopback only)"
"$bin/sodnf-sim" --out "$d/flood.lcmlog" --count 200 --seed 6 2>/dev/null
unshare -n sh -c "
  { ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3
  url='udpm://239.255.76.67:7667?ttl=0'
  $bin/sodnfd -u \"\$url\" --queue 1000 2> $d/flood.err & D=\$!
  sleep 0.5
  ( while kill -0 \$D 2>/dev/null; do awk '/VmRSS/ {print \$2}' /proc/\$D/status; sleep 0.2; done ) > $d/flood.rss &
  lcm-logplayer -s 200 -l \"\$url\" $d/flood.lcmlog > /dev/null 2>&1
  sleep 1; kill -USR1 \$D; sleep 0.2; kill -TERM \$D; wait \$D; echo \$? > $d/flood.rc"
rc=$(cat "$d/flood.rc" 2>/dev/null)
sent=$("$bin/sodnf-angles" "$d/flood.lcmlog" 2>&1 >/dev/null | sed -n 's/.* \([0-9]*\) frames:.*/\1/p')
got=$(sed -n 's/sodnfd: frames \([0-9]*\) .*/\1/p' "$d/flood.err" | tail -1)
say "   $sent frames sent at 200x a 30 Hz tracker (6,000 frames/s): the daemon received $got, exit $rc"
awk 'NR == 3 { r0 = $1 } NR >= 3 { if ($1 > m) m = $1 } END { printf "   resident memory during the flood: %d kB after start-up, max %d kB (%d samples)\n", r0, m, NR - 2
     if (NR < 5 || m > r0 * 1.10 + 1024) exit 1 }' "$d/flood.rss" || bad "memory grew during the flood"
[ "$rc" = 0 ] || bad "the daemon did not stop cleanly after the flood"

say "== 4. valgrind on a short replay"
if command -v valgrind >/dev/null; then
    "$bin/sodnf-sim" --out "$d/vg.lcmlog" --count 2 --seed 5 2>/dev/null
    valgrind --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
        --suppressions=tools/scripts/valgrind.supp \
        "$bin/sodnfd" --replay "$d/vg.lcmlog" --out "$d/vg.out" --checkpoint "$d/vg.ck" > "$d/vg.txt" 2>&1
    vrc=$?
    say "   $(grep 'ERROR SUMMARY' $d/vg.txt | sed 's/==[0-9]*== //'); $(grep 'definitely lost' $d/vg.txt | sed 's/==[0-9]*== *//')"
    [ $vrc -ne 9 ] || bad "valgrind found errors ($d/vg.txt)"
else
    say "   valgrind not installed: skipped (apt-get install valgrind)"
fi

say "== 5. the classes of the hardening pass (docs/reliability.md): cases tried, held"
for t in test_failures test_outfile test_sodnf_sweep test_cli; do
    if [ -x "$build/tests/$t" ]; then
        out=$(SODNF_BIN="$bin" "$build/tests/$t" 2>&1)
        ok=$(printf '%s\n' "$out" | grep -c '^\[       OK \]')
        all=$(printf '%s\n' "$out" | grep -c '^\[ RUN      \]')
        say "   $t: $ok of $all held"
        [ "$ok" = "$all" ] || bad "$t: $((all - ok)) failed"
    else
        say "   $t: not built (make test builds it)"
    fi
done
say "== 6. the third hardening pass (issue 24): each class, the tests that check it, held"
# class|binary:test ... (every name must exist and pass)
classes='1. paths that alias|test_outfile:test_paths_distinct test_failures:test_logfile_fallback test_failures:test_outputs_never_destroy_inputs
2. importers validate meaning|test_sodnf_import:test_meaning_refused test_json:test_refusals test_sodnf_trial:test_plain_files test_sodnf_import:test_real_files
3. checkpoints validated on load|test_checkpoint:test_refuses_forged_values test_checkpoint:test_refuses_corrupt_files test_sodnfd:test_old_checkpoint_resume_other
4. files another user can plant|test_outfile:test_planted_symlink_and_mode
5. control characters|test_sodnfd:test_control_characters_cleaned test_csv:test_centroids_round_trip
6. honest exit codes|test_failures:test_failed_writes_fail test_sodnf_sweep:test_no_results_fail test_sodnfd:test_refuses_bad_checkpoint_without_touching_it
7. live losses counted|test_sodnfd:test_missing_frames_estimated test_sodnfd:test_udp_drops_counted test_sodnfd:test_logger_gaps_and_two_daemons test_failures:test_logfile_fallback
8. duplicates and odd values|test_sodnf_sweep:test_bad_specs test_config:test_nul_refused test_failures:test_channel_with_nul_is_damage test_csv:test_centroids_round_trip test_sodnfd:test_refuses_bad_checkpoint_without_touching_it
9. scale of the analysis|test_group:test_lazy_equals_direct
10. advice that fits the cause|test_checkpoint:test_refuses_corrupt_files test_sodnfd:test_refuses_bad_checkpoint_without_touching_it test_failures:test_resume_knows_what_it_resumes test_cli:test_did_you_mean'
# each line "name|binary:test ...": every named test must exist and pass
held_classes() {
    printf '%s\n' "$1" | while IFS='|' read -r name tests; do
        held=0; n=0
        for bt in $tests; do
            b=${bt%%:*}; t=${bt#*:}; n=$((n + 1))
            if [ ! -f "$d/$b.out" ]; then
                if [ -x "$build/tests/$b" ]; then SODNF_BIN="$bin" "$build/tests/$b" > "$d/$b.out" 2>&1 || true
                else : > "$d/$b.out"; fi
            fi
            grep -q "^\[       OK \] $t\$" "$d/$b.out" && held=$((held + 1))
        done
        say "   $name: $held of $n tests held"
        [ "$held" = "$n" ] || echo "$name" >> "$d/$2"
    done
    [ -f "$d/$2" ] && bad "classes not held: $(tr '\n' ';' < "$d/$2")"
    return 0
}
held_classes "$classes" classes.bad
say "== 7. the fourth hardening pass (issue 38): each class fixed so far, the tests that check it, held"
classes4='1. resuming a recording after a stop|test_failures:test_resume_other_after_a_stop
2. learnt state never discarded unasked|test_failures:test_checkpoint_never_ahead_of_outputs test_failures:test_resume_knows_what_it_resumes
3. one lock per file|test_failures:test_one_owner_per_checkpoint
4. what is saved must load|test_places:test_state_at_the_last_id
5. outputs never replace inputs|test_hostile:test_outputs_never_replace_inputs
6. exits that admit loss|test_hostile:test_known_loss_exits_nonzero test_sodnfd:test_logger_gaps_and_two_daemons
7. crashes and unbounded work on options|test_hostile:test_long_lists_and_many_populations
8. paths in emitted job lists|test_hostile:test_emitted_jobs_one_line
9. links planted by another user|test_outfile:test_planted_symlink_and_mode
11. mirrored people|test_hostile:test_mirrored_people_refused
12. values outside their meaning|test_hostile:test_values_in_their_range
13. honest option parsing|test_hostile:test_option_parsing_honest
14. leftovers|test_hostile:test_no_leftovers'
held_classes "$classes4" classes4.bad
say "== 8. the live daemon under a crowd's flood for ${SOAK_SECONDS:-3600} s (SOAK_SECONDS; issue 38, class 16)"
if out=$(sh tools/scripts/soak-live.sh "$bin" "$d/soak-live" 2>&1); then say "$out"; else say "$out"; bad "live soak"; fi
if command -v systemd-analyze >/dev/null; then
    sed "s|/usr/local/bin/sodnfd|$(pwd)/$bin/sodnfd|" dist/sodnfd.service > "$d/sodnfd.service"
    if systemd-analyze verify "$d/sodnfd.service" > "$d/unit.txt" 2>&1; then
        say "   the systemd unit (IPAddressAllow=localhost multicast, IPAddressDeny=any, sandbox): verifies"
    else
        bad "systemd-analyze verify: $(cat "$d/unit.txt")"
    fi
else
    say "   systemd-analyze not installed: the unit not verified"
fi

[ $fail = 0 ] && rm -rf "$d" && say "reliability: all passed" || say "reliability: failures above; files in $d"
exit $fail
