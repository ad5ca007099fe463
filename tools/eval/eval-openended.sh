#!/bin/sh
# make eval-openended: movement types that arrive after the annealing.
# Class-incremental streams on MSR Action3D and UTKinect (sodnf-import
# --stages; read from DATA, default ../shared/data: tools/eval/data.sh)
# and on the simulator (sodnf-sim --stages; held out: it judges, it does
# not choose). Each stream is replayed through the daemon and scored on its
# last pass (one pass of every class) for all classes, the early classes
# alone (retention) and the late ones, beside baselines on the same
# vectors (sodnf-group --baseline): k-means refitted on the scored
# vectors, and three that learn online from the whole stream in order: a
# 1-D SOM ring of the field's size, a Grow When Required network and an
# online k-means with fixed k. Also how far the first stage's classes'
# places moved, in peak widths, from the last pass of their stage to the
# end. Plans (classes 1-based in the sorted order of the labels; H = half,
# N = all, T = a third):
#   all   1-N:4        late   1-H:2,1-N:2        three   1-T:2,1-2T:2,1-N:2
# TRIALS seeds each (default 3), SETS (default "msr utk sim"), COUNT
# movements per simulated scenario (default 20). EXTRA="--key value ..."
# for the daemon and the vectors. Prints a Markdown table; docs/results.md
# quotes it.
set -e
. tools/eval/common.sh
d=${OUTDIR:-$build/eval-openended}
trials=${TRIALS:-3}
sets=${SETS:-msr utk sim}
count=${COUNT:-20}
extra=${EXTRA:-}
mkdir -p "$d"
export LC_ALL=C # the classes' order is strcmp's, as sodnf-import sorts them
: > "$d/scores.txt"
: > "$d/moved.txt"
# score TABLE VECTORS FROM ONLY -> "arcs places online kmeans som gwr okmeans" (ARI)
score() {
    step "$d/sodnf-group.err" "$bin/sodnf-group" "$1" --baseline kmeans,som,gwr,okmeans --vectors "$2" --from "$3" \
        --only "$4" --format csv |
        awk -F, "$csv_awk"'{ printf "%s %s %s %s %s %s %s\n", col("ari_ring"), col("ari_places"), col("ari_online"),
                               col("ari_kmeans"), col("ari_som"), col("ari_gwr"), col("ari_okmeans") }
                            END { if (csv_bad) exit 2 }'
}
# moved TABLE CLASSES PER [FROM TO] -> "mean max" distance (peak widths) of
# the classes' places: the circular mean of each class's valid centres
# over rows FROM..TO (default: the last pass of the first stage, the half
# of its two passes, the stage ending before the first other class)
# against the last pass of the stream, over the run's median peak width
moved() {
    awk -F, -v keepf="$2" -v per="$3" -v from="${4:-0}" -v to="${5:-0}" "$csv_awk"'
        BEGIN { while ((getline l < keepf) > 0) { split(l, f, ","); want[f[1]] = 1 } }
        { n++; lab[n] = col("label"); val[n] = col("valid") + 0; cen[n] = col("centre") + 0; len[n] = col("region_length") + 0
          N = col("field_size") + 0 }
        END {
            if (csv_bad) exit 2
            for (i = 1; i <= n && (lab[i] in want); i++) ;
            s1 = i - 1; a0 = int(s1 / 2) + 1
            if (to) { a0 = from; s1 = to }
            m = 0
            for (i = 1; i <= n; i++) if (val[i]) { m++; w[m] = len[i] }
            # the median peak width (insertion sort: a few hundred)
            for (i = 2; i <= m; i++) { x = w[i]; for (j = i - 1; j >= 1 && w[j] > x; j--) w[j + 1] = w[j]; w[j + 1] = x }
            width = m ? w[int((m + 1) / 2)] : 0
            pi = atan2(0, -1); sum = 0; k = 0; mx = 0
            for (c in want) {
                xa = ya = xb = yb = na = nb = 0
                for (i = a0; i <= s1; i++) if (lab[i] == c && val[i]) { xa += cos(2 * pi * cen[i] / N); ya += sin(2 * pi * cen[i] / N); na++ }
                for (i = n - per + 1; i <= n; i++) if (i > 0 && lab[i] == c && val[i]) { xb += cos(2 * pi * cen[i] / N); yb += sin(2 * pi * cen[i] / N); nb++ }
                if (!na || !nb || !width) continue
                dd = atan2(ya * xb - xa * yb, xa * xb + ya * yb); if (dd < 0) dd = -dd
                dd = dd * N / (2 * pi) / width
                sum += dd; k++; if (dd > mx) mx = dd
            }
            if (k) printf "%.3f %.3f\n", sum / k, mx; else print "- -"
        }' "$1"
}
# stream SET NAME PLAN SEED: the log of a stream
stream() {
    case $1 in
    msr | utk) import_set "$1" "$d/$1$2$4.lcmlog" arm --stages "$3" --order shuffle --seed "$4" ;;
    sim) step "$d/sodnf-sim.err" "$bin/sodnf-sim" --count "$count" --stages "$3" --seed "$4" --out "$d/$1$2$4.lcmlog" ;;
    esac
}
run() { # set name plan seed
    stream "$@"
    learn "$d/$1$2$4" --seed "$4" $extra
    vectors "$d/$1$2$4" $extra
}
# trial SET SEED: the three streams learnt; each one's last pass scored
# on every class, the early and the late ones; the first classes' drift
trial() {
    set_=$1
    s=$2
    case $set_ in
    msr) n=$(echo "$msr_arm_actions" | tr ',' '\n' | awk -F- '{ n += NF == 2 ? $2 - $1 + 1 : 1 } END { print n }') ;;
    utk) n=$(echo "$utk_arm_actions" | tr ',' '\n' | grep -c .) ;;
    sim) n=10 ;;
    esac
    h=$(( n / 2 )); t3=$(( n / 3 ))
    run "$set_" all "1-$n:4" "$s"
    run "$set_" late "1-$h:2,1-$n:2" "$s"
    run "$set_" three "1-$t3:2,1-$((2 * t3)):2,1-$n:2" "$s"
    tail -n +2 "$d/${set_}all$s.vec" | cut -d, -f1 | sort -u | sed 's/$/,1/' > "$d/$set_.classes"
    head -n "$h" "$d/$set_.classes" > "$d/$set_.early"
    tail -n +$((h + 1)) "$d/$set_.classes" > "$d/$set_.late"
    head -n "$t3" "$d/$set_.classes" > "$d/$set_.first3"
    nl=$(tail -n +2 "$d/${set_}all$s.vec" | wc -l)
    per=$(( nl / 4 )) # one pass of every class
    for name in all late three; do
        rows=$(csv_rows "$d/$set_$name$s.csv")
        from=$(( rows - per ))
        for part in classes early late; do
            # an assignment: a failed score stops the eval (an echo's argument would not)
            sc=$(score "$d/$set_$name$s.csv" "$d/$set_$name$s.vec" "$from" "$d/$set_.$part")
            echo "$set_ $name $s $part $sc" >> "$d/scores.txt"
        done
        case $name in
        all) # the same classes over the same span without a late stage: pass 2 against pass 4
            drift=$(moved "$d/$set_$name$s.csv" "$d/$set_.early" "$per" $((per + 1)) $((2 * per))) ;;
        late) drift=$(moved "$d/$set_$name$s.csv" "$d/$set_.early" "$per") ;;
        three) drift=$(moved "$d/$set_$name$s.csv" "$d/$set_.first3" "$per") ;;
        esac
        echo "$set_ $name $s $drift" >> "$d/moved.txt"
    done
}
present=$(sets_present "$sets")
each_trial "$present" trial
echo "| set | stream | scored | ring arcs | k-free places | online places | k-means refit | SOM ring | GWR | online k-means | arcs vs all at once | places vs all at once |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
awk '{ k = $1 " " $2 " " $4; n[k]++; for (i = 5; i <= 11; i++) v[k, i] += $i; q5[k] += $5 * $5; q6[k] += $6 * $6 }
     END { for (k in n) { split(k, f, " "); b = f[1] " all " f[3];
           printf "| %s | %s | %s |", f[1], f[2], f[3];
           for (i = 5; i <= 6; i++) { m = v[k, i] / n[k]; q = (i == 5 ? q5[k] : q6[k]) / n[k] - m * m;
                                      printf " %.3f +- %.3f |", m, (q > 0 && n[k] > 1 ? sqrt(q * n[k] / (n[k] - 1)) : 0) }
           for (i = 7; i <= 11; i++) printf " %.3f |", v[k, i] / n[k];
           printf " %.2fx | %.2fx |\n", (v[b, 5] ? (v[k, 5] / n[k]) / (v[b, 5] / n[b]) : 0),
                  (v[b, 6] ? (v[k, 6] / n[k]) / (v[b, 6] / n[b]) : 0) } }' "$d/scores.txt" |
    sort -t'|' -k2,2 -k3,3 -k4,4
echo
echo "| set | stream | first stage's places moved, mean (peak widths) | largest |"
echo "|---|---|---|---|"
awk '$4 != "-" { k = $1 " " $2; n[k]++; m[k] += $4; if ($5 > x[k]) x[k] = $5 }
     END { for (k in n) { split(k, f, " "); printf "| %s | %s | %.2f | %.2f |\n", f[1], f[2], m[k] / n[k], x[k] } }' \
    "$d/moved.txt" | sort
echo
echo "(all: the early classes from pass 2 to pass 4 of the all-at-once stream, the same span without new classes)"
echo
echo "($trials trials per set, ARI (arcs and places: mean +- sd over the trials); the last pass of each stream scored: every class, the early classes (the"
echo " first half, in the sorted order of the labels) and the late ones; sim is held out; settings: defaults $extra)"
