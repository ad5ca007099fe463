#!/bin/sh
# make eval-openended: movement types that arrive after the annealing.
# Class-incremental streams (sodnf-import --stages) on MSR Action3D and
# UTKinect (read from DATA, default ../shared/data: tools/scripts/data.sh),
# each scored on its last pass for all classes, the late classes alone and
# the early classes alone (retention), beside the same number of passes
# with every class from the start, k-means refitted on the scored vectors
# and a 1-D SOM ring of the field's size trained online on the same
# presentations (sodnf-group --baseline kmeans,som). Plans (classes 1-based
# in the sorted order of the labels; H = half, N = all):
#   late   1-H:2,1-N:2        all   1-N:4        three   1-T:2,1-2T:2,1-N:2
# TRIALS seeds each (default 3). EXTRA="--key value ..." for the daemon.
# Prints a Markdown table; docs/results.md quotes it.
set -e
build=${1:-build}
bin="$build/bin"
. tools/scripts/data.sh
d="$build/eval-openended"
trials=${TRIALS:-3}
extra=${EXTRA:-}
mkdir -p "$d"
export LC_ALL=C # the classes' order is strcmp's, as sodnf-import sorts them
: > "$d/scores.txt"
# score TABLE VECTORS FROM LABELS_FILE -> "arcs places kmeans som" (ARI)
score() {
    # the last pass's rows of the classes kept, in both files alike
    awk -F, -v from="$3" -v keepf="$4" -v vout="$d/s.vec" -v cout="$d/s.csv" '
        BEGIN { while ((getline l < keepf) > 0) want[l] = 1 }
        FILENAME == ARGV[1] { if (/^#/) { print > cout; next } if (!hc) { hc = 1; print > cout; next }
                              i++; ok[i] = (i - 1 >= from) && ($3 in want); if (ok[i]) print > cout; next }
        { if (!hv) { hv = 1; print > vout; next } j++; if (ok[j]) print > vout }' "$1" "$2"
    "$bin/sodnf-group" "$d/s.csv" --baseline kmeans,som --vectors "$d/s.vec" --format csv 2>/dev/null |
        tail -n +2 | awk -F, '{ printf "%s %s %s %s\n", $14, $21, $17, $24 }'
}
run() { # set plan-name plan seed
    set_=$1; name=$2; plan=$3; s=$4
    if [ "$set_" = msr ]; then
        "$bin/sodnf-import" msr "$msr_dir" --actions "$msr_arm_actions" --stages "$plan" --order shuffle \
            --seed "$s" --out "$d/$set_$name$s.lcmlog" 2> "$d/$set_$name$s.import"
    else
        "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" --actions "$utk_arm_actions" \
            --stages "$plan" --order shuffle --seed "$s" --out "$d/$set_$name$s.lcmlog" 2> "$d/$set_$name$s.import"
    fi
    rm -f "$d/$set_$name$s.out"
    "$bin/sodnfd" --replay "$d/$set_$name$s.lcmlog" --out "$d/$set_$name$s.out" --publish_angles 0 \
        --max_frames 2000 --max_duration 120 --seed "$s" $extra 2>/dev/null
    "$bin/sodnf-log" --replay "$d/$set_$name$s.out" --centroids "$d/$set_$name$s.csv" 2>/dev/null
    "$bin/sodnf-angles" --vectors "$d/$set_$name$s.vec" --max_frames 2000 --max_duration 120 $extra \
        "$d/$set_$name$s.lcmlog" > /dev/null 2>&1
}
for set_ in msr utk; do
    if [ "$set_" = msr ] && [ ! -d "$msr_dir" ]; then echo "(no MSR Action3D in $data: skipped)"; continue; fi
    if [ "$set_" = utk ] && [ ! -d "$utk_joints" ]; then echo "(no UTKinect in $data: skipped)"; continue; fi
    for s in $(seq 1 "$trials"); do
        # the number of classes: the arm actions of each set (data.sh)
        if [ "$set_" = msr ]; then
            n=$(echo "$msr_arm_actions" | tr ',' '\n' | awk -F- '{ n += NF == 2 ? $2 - $1 + 1 : 1 } END { print n }')
        else
            n=$(echo "$utk_arm_actions" | tr ',' '\n' | grep -c .)
        fi
        run "$set_" all "1-$n:4" "$s"
        h=$(( n / 2 )); t3=$(( n / 3 ))
        run "$set_" late "1-$h:2,1-$n:2" "$s"
        run "$set_" three "1-$t3:2,1-$((2 * t3)):2,1-$n:2" "$s"
        tail -n +2 "$d/${set_}all$s.vec" | cut -d, -f1 | sort -u > "$d/$set_.classes"
        head -n "$h" "$d/$set_.classes" > "$d/$set_.early"
        tail -n +$((h + 1)) "$d/$set_.classes" > "$d/$set_.late"
        for name in all late three; do
            rows=$(grep -v '^#' "$d/$set_$name$s.csv" | tail -n +2 | wc -l)
            nl=$(tail -n +2 "$d/${set_}all$s.vec" | wc -l)
            per=$(( nl / 4 )) # one pass of every class
            from=$(( rows - per ))
            for part in classes early late; do
                echo "$set_ $name $s $part $(score "$d/$set_$name$s.csv" "$d/$set_$name$s.vec" "$from" "$d/$set_.$part")" \
                    >> "$d/scores.txt"
            done
        done
        [ -t 2 ] && printf '\reval-openended: %s trial %s of %s' "$set_" "$s" "$trials" >&2
    done
done
[ -t 2 ] && printf '\n' >&2
echo "| set | stream | scored | ring arcs ARI | k-free places ARI | k-means ARI | SOM ring ARI | arcs vs all at once | places vs all at once |"
echo "|---|---|---|---|---|---|---|---|---|"
awk '{ k = $1 " " $2 " " $4; n[k]++; a[k] += $5; p[k] += $6; km[k] += $7; so[k] += $8 }
     END { for (k in n) { split(k, f, " "); base = f[1] " all " f[3];
           printf "| %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %.2fx | %.2fx |\n", f[1], f[2], f[3],
                  a[k] / n[k], p[k] / n[k], km[k] / n[k], so[k] / n[k],
                  (a[base] ? (a[k] / n[k]) / (a[base] / n[base]) : 0), (p[base] ? (p[k] / n[k]) / (p[base] / n[base]) : 0) } }' \
    "$d/scores.txt" | sort
echo
echo "($trials trials per set; the last pass of each stream scored: every class, the early classes (the first"
echo " half, in the sorted order of the labels) and the late ones; settings: defaults $extra)"
