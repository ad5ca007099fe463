#!/bin/sh
# make eval-inputs: what other input representations do, for the field and
# for k-means (and the SOM ring) alike: a representation gain is not a
# field gain. The daemon's own vectors of each eval-real trial (both passes,
# in presentation order; also made with other path_share: time-only is the
# thesis's time normalisation) are transformed (tools/eval/vec-*.awk) and
# presented as given (sodnf-trial --vectors), then scored like eval-real
# (second pass, by action). Reads MSR Action3D and UTKinect from DATA
# (default ../shared/data); TRIALS (default 5).
set -e
. tools/eval/common.sh
d="$build/eval-inputs"
trials=${TRIALS:-5}
mkdir -p "$d"
: > "$d/scores.txt"
variants="angles|cat|1 time-only|share|0 path-only|share|1 unit-length|unit|1 alpha-x2|weight|2,1,1 beta-x2|weight|1,2,1 eps-x2|weight|1,1,2 alpha-x0.5|weight|0.5,1,1
velocities-x0.5|velocity|0.5 velocities-x1|velocity|1"
# trial SET SEED: the set twice in a seeded order; each input variant's
# vectors learnt by sodnf-trial and its second pass scored
trial() {
    set=$1
    s=$2
    import_set $set "$d/$set$s.lcmlog" arm --order shuffle --seed "$s" --repeat 2
    vectors "$d/$set$s"
    for v in $variants; do
        name=${v%%|*}
        rest=${v#*|}
        kind=${rest%%|*}
        arg=${rest#*|}
        x="$d/$set$s.$name.vec"
        case $kind in
        cat) cp "$d/$set$s.vec" "$x" ;;
        share) step "$d/sodnf-angles.err" "$bin/sodnf-angles" --vectors "$x" --path_share "$arg" $chain_limits \
            "$d/$set$s.lcmlog" > /dev/null ;;
        unit) awk -f tools/eval/vec-unit.awk "$d/$set$s.vec" > "$x" ;;
        weight) awk -v A=3 -v W="$arg" -f tools/eval/vec-weight.awk "$d/$set$s.vec" > "$x" ;;
        velocity) awk -v A=3 -v W="$arg" -f tools/eval/vec-velocity.awk "$d/$set$s.vec" "$d/$set$s.vec" > "$x" ;;
        esac
        nobs=$(head -1 "$x" | awk -F, '{ print NF - 1 }')
        step "$d/sodnf-trial.err" "$bin/sodnf-trial" --vectors "$x" --centroids "$d/$set$s.$name.csv" --n_obs "$nobs" --seed "$s"
        n=$(csv_rows "$d/$set$s.$name.csv")
        step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/$set$s.$name.csv" --criterion action --baseline kmeans,som --vectors "$x" \
            --from $((n / 2)) --seed "$s" --format csv | awk -F, -v set=$set -v v=$name "$csv_awk"'
            { print set, v, col("ari_ring"), col("ari_kmeans"), col("ari_som"), col("ari_places") }
            END { if (csv_done()) exit 2 }' >> "$d/scores.txt"
    done
}
each_trial "msr utk" trial < /dev/null
echo "| input | MSR field arcs | MSR k-means | MSR SOM ring | UTK field arcs | UTK k-means | UTK SOM ring |"
echo "|---|---|---|---|---|---|---|"
awk '{ k = $2; o[k] = o[k] ? o[k] : ++no; name[o[k]] = k; n[$1, k]++; f[$1, k] += $3; m[$1, k] += $4; s[$1, k] += $5 }
     END { for (i = 1; i <= no; i++) { k = name[i]
             printf "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", k, f["msr", k] / n["msr", k], m["msr", k] / n["msr", k],
               s["msr", k] / n["msr", k], f["utk", k] / n["utk", k], m["utk", k] / n["utk", k], s["utk", k] / n["utk", k] } }' \
    "$d/scores.txt"
echo "($trials trials each, second pass, ARI by action; field: the defaults on the vectors as given)"
