#!/bin/sh
# make eval-seg: how well does automatic segmentation (hand speed, no
# markers) find UTKinect's labelled segments? Precision and recall of
# segments whose start and end both lie within TOL seconds of a labelled
# one's (each labelled segment matched at most once).
#   EXTRA="--side right --M 50" sh tools/eval/eval-seg.sh build   for other settings
set -e
. tools/eval/common.sh
d="$build/eval-seg"
extra=${EXTRA:-}
mkdir -p "$d"
# Segments found (FOUND: start_utime, end_utime) against the true ones
# (TRUE: the same columns), each true one matched at most once, a
# match an overlap of at least half their union (IoU >= 0.5). Prints
# found, true, matched, precision, recall.
iou() {
    awk -F, "$csv_awk"'
      FILENAME == ARGV[1] { n++; s[n] = col("start_utime") + 0; e[n] = col("end_utime") + 0; next }
      { m++; fs[m] = col("start_utime") + 0; fe[m] = col("end_utime") + 0 }
      END {
        if (csv_bad) exit 2
        hit = 0
        for (j = 1; j <= m; j++)
          for (i = 1; i <= n; i++) if (!used[i]) {
            lo = fs[j] > s[i] ? fs[j] : s[i]; hi = fe[j] < e[i] ? fe[j] : e[i]
            u = (fe[j] > e[i] ? fe[j] : e[i]) - (fs[j] < s[i] ? fs[j] : s[i])
            if (u > 0 && hi > lo && (hi - lo) / u >= 0.5) { used[i] = 1; hit++; break }
          }
        printf "%d %d %d %.3f %.3f\n", m, n, hit, m ? hit / m : 0, n ? hit / n : 0
      }' "$1" "$2"
}

step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
    --no-markers --truth "$d/truth.csv" --out "$d/utk.lcmlog"
echo "| speed_window | speed_on / off (m/s) | found | labelled | precision 0.5 s | recall 0.5 s | precision 1 s | recall 1 s | arm-action recall 1 s | precision IoU>=0.5 | recall IoU>=0.5 |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for cfg in "defaults" "1 0.25 0.10" "4 0.25 0.10" "8 0.25 0.10" "8 0.35 0.15" "8 0.20 0.08"; do
    set -- $cfg
    if [ "$1" = defaults ]; then
        set -- "defaults (10, smooth 5, floor x2.5 / x1.5, back 15, trim 3)" "0.25" "0.06"
        step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode speed --min_duration 0.3 --max_gap 1.0 \
            --segments "$d/found.csv" "$d/utk.lcmlog" > /dev/null
    else
        step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode speed --speed_window "$1" --speed_smooth 1 --noise_on 0 \
            --noise_off 0 --speed_on "$2" --speed_off "$3" \
            --min_duration 0.3 --max_gap 1.0 --segments "$d/found.csv" "$d/utk.lcmlog" > /dev/null
    fi
    for tol in 0.5 1.0; do
        awk -F, -v tol="$tol" "$csv_awk"'
          FILENAME == ARGV[1] { n++; l[n] = col("label"); s[n] = col("start_utime") + 0; e[n] = col("end_utime") + 0; next }
          { m++; fs[m] = col("start_utime") + 0; fe[m] = col("end_utime") + 0 }
          END {
            if (csv_bad) exit 2
            T = tol * 1e6; hit = 0; arm = 0; armn = 0
            for (i = 1; i <= n; i++) if (l[i] != "walk" && l[i] != "sitDown" && l[i] != "standUp") armn++
            for (j = 1; j <= m; j++) {
              for (i = 1; i <= n; i++) if (!used[i]) {
                ds = fs[j] - s[i]; de = fe[j] - e[i]
                if (ds < 0) ds = -ds; if (de < 0) de = -de
                if (ds <= T && de <= T) { used[i] = 1; hit++; if (l[i] != "walk" && l[i] != "sitDown" && l[i] != "standUp") arm++; break }
              }
            }
            printf "%d %d %.3f %.3f %.3f\n", m, n, m ? hit / m : 0, n ? hit / n : 0, armn ? arm / armn : 0
          }' "$d/truth.csv" "$d/found.csv" > "$d/pr$tol"
    done
    iou "$d/truth.csv" "$d/found.csv" > "$d/iou"
    read m n p5 r5 a5 < "$d/pr0.5"
    read m n p1 r1 a1 < "$d/pr1.0"
    read m n h pi ri < "$d/iou"
    echo "| $1 | $2 / $3 | $m | $n | $p5 | $r5 | $p1 | $r1 | $a1 | $pi | $ri |"
done

# Simulated streams without markers: the simulator's markers give the true
# demonstrations (sodnf-angles --segment_mode markers), the speed finds its
# own in the same stream; precision and recall at IoU >= 0.5.
echo
echo "simulated streams (30 movements per scenario, no markers), precision / recall at IoU >= 0.5:"
echo "| tracker noise | rest (s) | dropped | found | true | defaults | fixed 0.25 / 0.10 m/s, window 1 |"
echo "|---|---|---|---|---|---|---|"
for noise in 0.005 0.010 0.020; do
    for sc in "0.5 0.03 5" "1.0 0.02 7" "2.0 0.01 6"; do
        set -- $sc
        step "$d/sodnf-sim.err" "$bin/sodnf-sim" --out "$d/sim.lcmlog" --count 30 --seed "$3" --noise "$noise" --drop "$2" \
            --rest "$1"
        step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode markers --segments "$d/sim_truth.csv" "$d/sim.lcmlog" > /dev/null
        step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode speed --segments "$d/sim_found.csv" "$d/sim.lcmlog" > /dev/null
        read m n h p r <<EOT
$(iou "$d/sim_truth.csv" "$d/sim_found.csv")
EOT
        step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode speed --speed_window 1 --speed_smooth 1 --noise_on 0 \
            --noise_off 0 --speed_on 0.25 --speed_off 0.10 --segments "$d/sim_found.csv" "$d/sim.lcmlog" > /dev/null
        read m0 n0 h0 p0 r0 <<EOT
$(iou "$d/sim_truth.csv" "$d/sim_found.csv")
EOT
        echo "| $noise m | $1 | $2 | $m | $n | $p / $r | $p0 / $r0 |"
    done
done

# Real recordings back to back: each MSR Action3D subject's sequences (all
# 20 actions), each sequence's first and last pose held 1 s (sodnf-import
# --rest), no markers; the sequences' own boundaries are the truth.
echo
echo "Real streams (MSR Action3D and UTKinect, 10 subjects each, each subject's sequences back to back,"
echo "rests of 1 s held at their first and last pose), precision / recall at IoU >= 0.5, pooled:"
msr="$msr_dir"
for sub in 1 2 3 4 5 6 7 8 9 10; do
    step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr" --subjects "$sub" --no-markers --rest 1.0 --truth "$d/msr_t$sub.csv" \
        --out "$d/msr$sub.lcmlog"
    cut -d, -f2,3 "$d/msr_t$sub.csv" > "$d/msr_tt$sub.csv"
done
# UTKinect the same way: each subject's labelled segments (all 10 actions)
# back to back, first and last pose held 1 s (the markers are in the log;
# segment_mode speed ignores them)
for sub in 1 2 3 4 5 6 7 8 9 10; do
    step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" --subjects "$sub" --rest 1.0 \
        --truth "$d/utk_t$sub.csv" --out "$d/utks$sub.lcmlog"
    cut -d, -f2,3 "$d/utk_t$sub.csv" > "$d/utk_tt$sub.csv"
done
echo "| setting | MSR found | MSR true | MSR precision | MSR recall | UTKinect found | UTKinect true | UTKinect precision | UTKinect recall |"
echo "|---|---|---|---|---|---|---|---|---|"
for cfg in "defaults|" "window 5, smooth 3|--speed_window 5 --speed_smooth 3" \
           "min_rest 0.3 s|--min_rest 0.3" \
           "before (speed_off 0.10, noise_off 1.2)|--speed_off 0.10 --noise_off 1.2" \
           "fixed 0.25 / 0.10 m/s, window 1|--speed_window 1 --speed_smooth 1 --noise_on 0 --noise_off 0 --speed_on 0.25 --speed_off 0.10"; do
    name=${cfg%%|*}
    opts=${cfg#*|}
    line="| $name"
    for set in msr utks; do
        tm=0 tn=0 th=0
        t=msr_tt; [ $set = utks ] && t=utk_tt
        for sub in 1 2 3 4 5 6 7 8 9 10; do
            rm -f "$d/${set}_f$sub.csv"
            # shellcheck disable=SC2086 # opts is a list of options
            step "$d/sodnf-angles.err" "$bin/sodnf-angles" $extra --segment_mode speed $opts --segments "$d/${set}_f$sub.csv" "$d/$set$sub.lcmlog" > /dev/null
            read m n h p r <<EOT
$(iou "$d/$t$sub.csv" "$d/${set}_f$sub.csv")
EOT
            tm=$((tm + m)) tn=$((tn + n)) th=$((th + h))
        done
        line="$line | $tm | $tn | $(awk -v h=$th -v m=$tm 'BEGIN { printf "%.3f", m ? h / m : 0 }') | $(awk -v h=$th -v n=$tn 'BEGIN { printf "%.3f", n ? h / n : 0 }')"
    done
    echo "$line |"
done

# The same real streams as a camera would track them: every joint
# coordinate of every frame jittered (sodnf-import --jitter, sd 5, 10 and
# 20 mm, each frame its own draw), the jumps between recordings left in.
# BEFORE=DIR also runs DIR's sodnf-angles on the same streams (another
# build's programs, e.g. the release before), for the table's "before" row.
echo
echo "Real streams with camera-grade jitter (the streams above, each joint coordinate jittered; the jumps between"
echo "recordings left in), precision / recall at IoU >= 0.5, defaults:"
echo "| jitter (sd per axis) | MSR found / true | MSR precision / recall | UTKinect found / true | UTKinect precision / recall |"
echo "|---|---|---|---|---|"
for angles in "$bin/sodnf-angles" ${BEFORE:+"$BEFORE/sodnf-angles"}; do
    for jit in 0 0.005 0.010 0.020; do
        line="| $jit m"
        [ "$angles" = "$bin/sodnf-angles" ] || line="$line (before)"
        for set in msr utks; do
            tm=0 tn=0 th=0
            for sub in 1 2 3 4 5 6 7 8 9 10; do
                f="$d/j$set$sub.$jit.lcmlog"
                if [ ! -f "$f" ]; then
                    if [ $set = msr ]; then
                        step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr" --subjects "$sub" --no-markers --rest 1.0 \
                            --jitter "$jit" --seed "$sub" --out "$f"
                    else
                        step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
                            --subjects "$sub" --rest 1.0 --jitter "$jit" --seed "$sub" --out "$f"
                    fi
                fi
                t=msr_tt; [ $set = utks ] && t=utk_tt
                rm -f "$d/j_f.csv"
                # shellcheck disable=SC2086
                step "$d/sodnf-angles.err" "$angles" $extra --segment_mode speed --segments "$d/j_f.csv" "$f" > /dev/null
                read m n h p r <<EOT
$(iou "$d/$t$sub.csv" "$d/j_f.csv")
EOT
                tm=$((tm + m)) tn=$((tn + n)) th=$((th + h))
            done
            line="$line | $tm / $tn | $(awk -v h=$th -v m=$tm -v n=$tn 'BEGIN { printf "%.3f / %.3f", m ? h / m : 0, n ? h / n : 0 }')"
        done
        echo "$line |"
    done
done

# What the field makes of it: the 16 arm actions of all subjects, shuffled,
# two passes, rests of 1 s held; the same stream with markers and without.
# Auto-segmented presentations take the label of the sequence whose span
# (to 1.5 s after its end, when the daemon presents it) holds their time;
# the others (segments between sequences) are counted and not scored.
echo
echo "The field on MSR Action3D (16 arm actions, all subjects shuffled, 2 passes, rests of 1 s), second pass:"
echo "| seed | markers: presentations | ring arcs ARI | k-free places ARI | auto: presentations | of them on a sequence | ring arcs ARI | k-free places ARI |"
echo "|---|---|---|---|---|---|---|---|"
for seed in 1 2 3; do
    for kind in mk au; do
        nm=""
        [ $kind = au ] && nm=--no-markers
        step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr" --actions 1-12,17-20 --order shuffle --seed "$seed" --repeat 2 --rest 1 \
            $nm --truth "$d/ari_t.csv" --out "$d/ari_$kind.lcmlog"
        rm -f "$d/ari_$kind.out"
        step "$d/sodnfd.err" "$bin/sodnfd" $extra --replay "$d/ari_$kind.lcmlog" --out "$d/ari_$kind.out" --publish_angles 0 --max_frames 2000 \
            --max_duration 120 --seed "$seed"
        step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$d/ari_$kind.out" --centroids "$d/ari_$kind.csv"
    done
    all=$(csv_rows "$d/ari_au.csv")
    # the centroid table's settings and header pass through; its columns
    # are found by name
    awk -F, -v OFS=, '
      function at(name, i) { for (i = 1; i <= NF; i++) if ($i == name) return i
                             print "eval-seg: no column " name " in " FILENAME > "/dev/stderr"; exit 2 }
      FILENAME == ARGV[1] { if (FNR == 1) { tl = at("label"); ts = at("start_utime"); te = at("end_utime") }
                            else { n++; l[n] = $tl; s[n] = $ts + 0; e[n] = $te + 0 }
                            next }
      /^#/ { print; next }
      !hdr { hdr = 1; cu = at("utime"); cl = at("label"); print; next }
      { for (i = 1; i <= n; i++) if ($cu + 0 >= s[i] && $cu + 0 <= e[i] + 1500000) {
            if (!used[i]) { used[i] = 1; $cl = l[i]; print }
            break } }' "$d/ari_t.csv" "$d/ari_au.csv" > "$d/ari_aul.csv"
    for kind in mk aul; do
        n=$(csv_rows "$d/ari_$kind.csv")
        "$bin/sodnf-group" "$d/ari_$kind.csv" --from $((n / 2)) --seed "$seed" --format csv |
            awk -F, "$csv_awk"'{ printf "%d %.3f %.3f\n", col("presentations"), col("ari_ring"), col("ari_places") }
                END { if (csv_done()) exit 2 }' > "$d/ari_$kind.score"
    done
    read n1 r1 p1 < "$d/ari_mk.score"
    read n2 r2 p2 < "$d/ari_aul.score"
    echo "| $seed | $n1 | $r1 | $p1 | $all | $n2 | $r2 | $p2 |"
done
echo
echo "(settings: defaults $extra)"
