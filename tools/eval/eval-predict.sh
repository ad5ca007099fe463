#!/bin/sh
# make eval-predict: the place read while a movement is under way (the
# daemon's partial reads, predict_every). For each set and trial the field
# learns (MSR Action3D's 16 arm actions and UTKinect's 7: the odd-numbered
# subjects, two shuffled passes; the simulator, held out: COUNT movements
# per scenario), then recognises (adapt 0, resumed with --resume_other)
# new demonstrations (the even-numbered subjects; a new draw of COUNT/2 per
# scenario) with predictions on: at 25, 50 and 75 % of each one's duration
# the prediction standing then is scored against the place its whole
# movement lands on (agreement) and against the labels (ARI, beside the
# final places' ARI), and the median lead (from the first read that stayed
# right to the end). The baseline, on the same demonstrations: 1-NN
# (cosine) of each test demonstration's first 25, 50, 75 and 100 % against
# the learning run's at the same share (sodnf-angles --vector_share), its
# label against the true one (supervised: it knows the learning run's
# labels). Reads DATA (tools/eval/data.sh); prints two Markdown tables. TRIALS (default 3), SETS (default "msr utk sim"), COUNT (default
# 20), EXTRA="--key value ..." for the daemon.
set -e
. tools/eval/common.sh
d="$build/eval-predict"
trials=${TRIALS:-3}
sets=${SETS:-msr utk sim}
count=${COUNT:-20}
extra=${EXTRA:-}
mkdir -p "$d"
: > "$d/scores.txt"
: > "$d/baseline.txt"
trial() {
    set=$1
    s=$2
    p="$d/$set.$s"
    case $set in
    sim)
        step "$d/sodnf-sim.err" "$bin/sodnf-sim" --count "$count" --seed "$s" --out "$p.train.lcmlog"
        step "$d/sodnf-sim.err" "$bin/sodnf-sim" --count $((count / 2)) --seed $((s + 1000)) --out "$p.test.lcmlog"
        ;;
    *)
        import_set "$set" "$p.train.lcmlog" arm --subjects 1,3,5,7,9 --order shuffle --seed "$s" --repeat 2
        import_set "$set" "$p.test.lcmlog" arm --subjects 2,4,6,8,10 --order shuffle --seed "$s"
        ;;
    esac
    rm -f "$p.ck" "$p.ck.lock" "$p.train.out" "$p.test.out"
    # shellcheck disable=SC2086 # the limits and EXTRA are words
    step "$d/sodnfd.err" "$bin/sodnfd" --replay "$p.train.lcmlog" --out "$p.train.out" --publish_angles 0 \
        $chain_limits --seed "$s" --checkpoint "$p.ck" $extra
    # shellcheck disable=SC2086
    step "$d/sodnfd.err" "$bin/sodnfd" --replay "$p.test.lcmlog" --out "$p.test.out" --publish_angles 0 \
        $chain_limits --seed "$s" --checkpoint "$p.ck" --resume_other --adapt 0 $extra
    step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$p.test.out" --centroids "$p.test.csv" \
        --predictions "$p.test.pred"
    echo "$set $s $(awk -f tools/eval/predict-score.awk "$p.test.pred" "$p.test.csv")" >> "$d/scores.txt"
    line="$set $s"
    for share in 0.25 0.5 0.75 1; do
        for part in train test; do
            # shellcheck disable=SC2086
            step "$d/sodnf-angles.err" "$bin/sodnf-angles" --vectors "$p.$part.$share.vec" --vector_share "$share" \
                $chain_limits $extra "$p.$part.lcmlog" > /dev/null
        done
        line="$line $(awk -f tools/eval/nn1-prefix.awk "$p.train.$share.vec" "$p.test.$share.vec")"
    done
    echo "$line" >> "$d/baseline.txt"
}
present=$(sets_present "$sets")
each_trial "$present" trial
echo "| data | agreement with the final place at 25 % / 50 % / 75 % | ARI of the predicted places at 25 % / 50 % / 75 % | ARI of the final places | label of the place at 50 % / at the end | median lead (s) | demonstrations per trial |"
echo "|---|---|---|---|---|---|---|"
awk '{ st = $1; if (!(st in n)) order[++ns] = st; n[st]++
       for (i = 3; i <= 13; i++) { sum[st, i] += $i; sq[st, i] += $i * $i } }
     function m(st, i) { return sum[st, i] / n[st] }
     function sd(st, i,   v) { v = n[st] > 1 ? (sq[st, i] - n[st] * m(st, i) ^ 2) / (n[st] - 1) : 0; return v > 0 ? sqrt(v) : 0 }
     END { for (o = 1; o <= ns; o++) { st = order[o]
             t = st == "msr" ? "MSR Action3D" : st == "utk" ? "UTKinect" : "simulator (held out)"
             printf "| %s | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.2f +- %.2f | %.2f / %.2f | %.2f | %.0f |\n", t,
                    m(st, 3), m(st, 4), m(st, 5), m(st, 6), m(st, 7), m(st, 8), m(st, 9), sd(st, 9), m(st, 12),
                    m(st, 13), m(st, 10), m(st, 11) } }' \
    "$d/scores.txt"
echo
echo "($trials trials per set, mean; settings: defaults $extra; the predictions of a recognition run, adapt 0)"
echo
echo "| data (baseline: 1-NN on prefixes, supervised) | accuracy at 25 % / 50 % / 75 % / 100 % | ARI at 25 % / 50 % / 75 % / 100 % |"
echo "|---|---|---|"
awk '{ st = $1; if (!(st in n)) order[++ns] = st; n[st]++; for (i = 3; i <= 10; i++) sum[st, i] += $i }
     END { for (o = 1; o <= ns; o++) { st = order[o]
             t = st == "msr" ? "MSR Action3D" : st == "utk" ? "UTKinect" : "simulator (held out)"
             printf "| %s | %.2f / %.2f / %.2f / %.2f | %.2f / %.2f / %.2f / %.2f |\n", t,
                    sum[st, 3] / n[st], sum[st, 5] / n[st], sum[st, 7] / n[st], sum[st, 9] / n[st],
                    sum[st, 4] / n[st], sum[st, 6] / n[st], sum[st, 8] / n[st], sum[st, 10] / n[st] } }' "$d/baseline.txt"
