#!/bin/sh
# make eval-novelty: does the field tell movement types it never saw?
# For each set (MSR Action3D's 16 arm actions, UTKinect's 7, the
# simulator's 10 scenarios, held out), each of three splits of its classes
# into seen and unseen, and each trial: the field learns the seen classes
# (MSR and UTKinect: the odd-numbered subjects, two shuffled passes; the
# simulator: COUNT movements per seen scenario), then recognises (adapt 0,
# resumed from that checkpoint with --resume_other) every class once (MSR
# and UTKinect: the even-numbered subjects; the simulator: a new draw of
# COUNT/2 movements per scenario, another seed). Scored: the AUROC of the
# unseen classes for the field's raw novelty, its calibrated novelty_score
# and place_distance, and for four baselines on the same vectors
# (sodnf-group --train-vectors: 1-NN and 5-NN cosine to the learnt
# vectors, cosine to the seen classes' means, and the class-conditional
# Gaussians' Mahalanobis distance); and the novel flag's share of the
# known classes' presentations (false alarms) and of the unseen ones'
# (hits). Reads DATA (tools/eval/data.sh). Prints Markdown tables.
#   TRIALS (default 3), SETS (default "msr utk sim"), COUNT (default 20),
#   EXTRA="--key value ..." for the daemon and the vectors
set -e
. tools/eval/common.sh
d="$build/eval-novelty"
trials=${TRIALS:-3}
sets=${SETS:-msr utk sim}
count=${COUNT:-20}
extra=${EXTRA:-}
mkdir -p "$d"
# NAME:SEEN: the first half of the classes in the sorted order, the second
# half, and every other one
splits_msr="first:1-8 second:9-12,17-20 alternate:1,3,5,7,9,11,17,19"
splits_utk="first:pickUp,carry,throw,push second:push,pull,waveHands,clapHands alternate:pickUp,throw,pull,clapHands"
splits_sim="first:a,b,c,d,e second:f,g,h,i,j alternate:a,c,e,g,i"
: > "$d/scores.csv"
trial() {
    set=$1
    s=$2
    eval "splits=\$splits_$set"
    for sp in $splits; do
        name=${sp%%:*}
        seen=${sp#*:}
        p="$d/$set.$name.$s"
        case $set in
        sim)
            step "$d/sodnf-sim.err" "$bin/sodnf-sim" --scenarios "$seen" --count "$count" --seed "$s" --out "$p.train.lcmlog"
            step "$d/sodnf-sim.err" "$bin/sodnf-sim" --count $((count / 2)) --seed $((s + 1000)) --out "$p.test.lcmlog"
            ;;
        *)
            import_set "$set" "$p.train.lcmlog" "$seen" --subjects 1,3,5,7,9 --order shuffle --seed "$s" --repeat 2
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
        step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$p.train.out" --centroids "$p.train.csv"
        step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$p.test.out" --centroids "$p.test.csv"
        vectors "$p.train" $extra
        vectors "$p.test" $extra
        tail -n +2 "$p.train.vec" | cut -d, -f1 | sort -u | sed 's/$/,seen/' > "$p.seen"
        step "$d/sodnf-group.err" "$bin/sodnf-group" "$p.test.csv" --seen "$p.seen" --vectors "$p.test.vec" \
            --train-vectors "$p.train.vec" --format csv |
            awk -F, -v set="$set" -v sp="$name" -v s="$s" "$csv_awk"'
                !hdr++ { print "set,split,seed,novelty,novelty_score,place_distance,nn1,nn5,class_mean,mahalanobis,false_alarms,hits" }
                { print set "," sp "," s "," col("auroc_novelty") "," col("auroc_novelty_score") "," \
                        col("auroc_place_distance") "," col("auroc_nn1") "," col("auroc_nn5") "," col("auroc_class_mean") "," \
                        col("auroc_mahalanobis") "," col("novel_false_alarms") "," col("novel_hits") }
                END { if (csv_done()) exit 2 }' | csv_append "$d/scores.csv"
    done
}
present=$(sets_present "$sets")
each_trial "$present" trial
csv_require "$d/scores.csv" set split novelty novelty_score place_distance nn1 nn5 class_mean mahalanobis false_alarms hits
echo "| data | novelty_score | novelty (raw) | place_distance | 1-NN cosine | 5-NN cosine | class-mean cosine | Mahalanobis | flagged novel: known (false alarms) | flagged novel: unseen (hits) |"
echo "|---|---|---|---|---|---|---|---|---|---|"
# per set: the mean over splits and trials; +- the sd of the split means
# (one split moves every score more than the trials do)
awk -F, "$csv_awk"'
    { st = col("set"); sp = col("split"); k = st SUBSEP sp
      if (!(st in ns)) order[++nsets] = st
      ns[st]++; if (!(k in nk)) { splits[st] = splits[st] " " sp }; nk[k]++
      for (i = 1; i <= 9; i++) { v = col(name[i]); sum[st, i] += v; ks[k, i] += v } }
    BEGIN { split("novelty_score novelty place_distance nn1 nn5 class_mean mahalanobis false_alarms hits", name, " ") }
    END { if (csv_done()) exit 2
          for (o = 1; o <= nsets; o++) { st = order[o]
            t = st == "msr" ? "MSR Action3D" : st == "utk" ? "UTKinect" : "simulator (held out)"
            printf "| %s |", t
            for (i = 1; i <= 9; i++) {
              m = sum[st, i] / ns[st]; q = 0; n = split(splits[st], sl, " ")
              for (j = 1; j <= n; j++) { x = ks[st SUBSEP sl[j], i] / nk[st SUBSEP sl[j]] - m; q += x * x }
              if (i <= 7) printf " %.3f +- %.3f |", m, (n > 1 ? sqrt(q / (n - 1)) : 0)
              else printf " %.1f %% |", 100 * m }
            printf "\n" } }' "$d/scores.csv"
echo
echo "($trials trials x 3 splits of the classes per set (seen: the first half, the second half, every other one);"
echo " AUROC of the unseen classes, mean over the splits and trials +- the sd of the split means; the flag at"
echo " novelty_threshold; settings: defaults $extra)"
