#!/bin/sh
# make eval-novelty: does `novelty` tell movement types the field never saw?
# For each set (MSR Action3D's 16 arm actions, UTKinect's 7) and trial: the
# field learns the first half of the classes from the odd-numbered subjects
# (two shuffled passes), then recognises (adapt 0, resumed from that
# checkpoint with --resume_other) every class of the even-numbered subjects
# once. The AUROC of novelty (and of place_distance) for the unseen classes, beside
# two baselines on the same vectors: 1 - the largest cosine to a training
# vector (1-NN), and 1 - the largest cosine to a seen class's mean vector.
# (The baselines' vectors are each log's own scaled vectors from
# sodnf-angles, unit length.)
set -e
build=${1:-build}
bin="$build/bin"
. tools/eval/data.sh
. tools/eval/csv.sh
. tools/eval/chain.sh
d="$build/eval-novelty"
trials=${TRIALS:-5}
extra=${EXTRA:-}
mkdir -p "$d"
msr_seen=1-8
msr_all=$msr_arm_actions
utk_seen=pickUp,carry,throw,push
utk_all=$utk_arm_actions
: > "$d/scores"
for set in msr utk; do
    for s in $(seq 1 "$trials"); do
        if [ $set = msr ]; then
            step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr_dir" --actions "$msr_seen" --subjects 1,3,5,7,9 \
                --order shuffle --seed "$s" --repeat 2 --out "$d/train.lcmlog"
            step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr_dir" --actions "$msr_all" --subjects 2,4,6,8,10 \
                --order shuffle --seed "$s" --out "$d/test.lcmlog"
        else
            step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" --actions "$utk_seen" \
                --subjects 1,3,5,7,9 --order shuffle --seed "$s" --repeat 2 --out "$d/train.lcmlog"
            step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" --actions "$utk_all" \
                --subjects 2,4,6,8,10 --order shuffle --seed "$s" --out "$d/test.lcmlog"
        fi
        rm -f "$d/train.out" "$d/test.out" "$d/field.ck" "$d/field.ck.lock"
        step "$d/sodnfd.err" "$bin/sodnfd" --replay "$d/train.lcmlog" --out "$d/train.out" --publish_angles 0 --max_frames 2000 \
            --max_duration 120 --seed "$s" --checkpoint "$d/field.ck" $extra
        step "$d/sodnfd.err" "$bin/sodnfd" --replay "$d/test.lcmlog" --out "$d/test.out" --publish_angles 0 --max_frames 2000 \
            --max_duration 120 --seed "$s" --checkpoint "$d/field.ck" --resume_other --adapt 0 $extra
        step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$d/test.out" --centroids "$d/test.csv"
        cp "$d/test.csv" "$d/$set$s.csv"
        vectors "$d/train" $extra
        vectors "$d/test" $extra
        tail -n +2 "$d/train.vec" | cut -d, -f1 | sort -u | sed 's/$/,seen/' > "$d/seen.csv"
        field=$(step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/test.csv" --seen "$d/seen.csv" --format csv | csv_pick auroc_novelty auroc_place_distance)
        # the baselines: unit vectors; a test vector's label unseen or not
        base=$(awk -F, -v seen="$d/seen.csv" '
            BEGIN { while ((getline l < seen) > 0) { split(l, sl, ","); S[sl[1]] = 1 } }
            FNR == 1 { f++; next }
            { n2 = 0; for (i = 2; i <= NF; i++) n2 += $i * $i; nr = sqrt(n2); if (nr == 0) next
              if (f == 1) { nt++; tl[nt] = $1; for (i = 2; i <= NF; i++) { t[nt, i] = $i / nr; m[$1, i] += $i / nr }
                            if (!($1 in cls)) { cls[$1] = 1; nc++; cn[nc] = $1 }; dim = NF }
              else { nq++; pos[nq] = !($1 in S); for (i = 2; i <= NF; i++) q[nq, i] = $i / nr } }
            END {
              for (c = 1; c <= nc; c++) { s = 0; for (i = 2; i <= dim; i++) s += m[cn[c], i] ^ 2; s = sqrt(s)
                                          for (i = 2; i <= dim; i++) m[cn[c], i] /= s }
              for (k = 1; k <= nq; k++) {
                best = -2; for (j = 1; j <= nt; j++) { s = 0; for (i = 2; i <= dim; i++) s += q[k, i] * t[j, i]; if (s > best) best = s }
                nn[k] = 1 - best
                best = -2; for (c = 1; c <= nc; c++) { s = 0; for (i = 2; i <= dim; i++) s += q[k, i] * m[cn[c], i]; if (s > best) best = s }
                cm[k] = 1 - best }
              # AUROC: the chance an unseen item scores above a seen one, ties half
              for (pass = 1; pass <= 2; pass++) { num = 0; np = 0; nn0 = 0
                for (u = 1; u <= nq; u++) if (pos[u]) { np++; for (b = 1; b <= nq; b++) if (!pos[b]) {
                    x = pass == 1 ? nn[u] : cm[u]; y = pass == 1 ? nn[b] : cm[b]; num += x > y ? 1 : x == y ? 0.5 : 0 } }
                for (b = 1; b <= nq; b++) nn0 += !pos[b]
                r[pass] = num / (np * nn0) }
              printf "%.6f,%.6f", r[1], r[2] }' "$d/train.vec" "$d/test.vec")
        echo "$set,$s,$field,$base" >> "$d/scores"
        [ -t 2 ] && printf '\reval-novelty: %s trial %s of %s' "$set" "$s" "$trials" >&2
    done
done
[ -t 2 ] && printf '\n' >&2
echo "| data | seen classes (of) | novelty AUROC | place_distance AUROC | 1-NN cosine AUROC | class-mean cosine AUROC |"
echo "|---|---|---|---|---|---|"
for set in msr utk; do
    awk -F, -v set=$set '$1 == set { n++; a += $3; aa += $3 * $3; f += $4; b += $5; c += $6 }
        END { m = a / n; v = aa / n - m * m
              printf "| %s | %s | %.3f +- %.3f | %.3f | %.3f | %.3f |\n",
                set == "msr" ? "MSR Action3D" : "UTKinect", set == "msr" ? "8 (16)" : "4 (7)",
                m, sqrt(v > 0 ? v : 0), f / n, b / n, c / n }' "$d/scores"
done
echo
echo "($trials trials; learnt from the odd-numbered subjects' seen classes, two passes; recognised: every class of the even-numbered subjects once, adapt 0; settings: defaults $extra)"
