#!/bin/sh
# make eval-inputs: what other input representations do, for the field and
# for k-means (and the SOM ring) alike: a representation gain is not a
# field gain. The daemon's own vectors of each eval-real trial (both passes,
# in presentation order; also made with other path_share: time-only is the
# thesis's time normalisation) are transformed (tools/scripts/vec-*.awk) and
# presented as given (sodnf-trial --vectors), then scored like eval-real
# (second pass, by action). Reads MSR Action3D and UTKinect from DATA
# (default ../shared/data); TRIALS (default 5).
set -e
build=${1:-build}
bin="$build/bin"
. tools/scripts/data.sh
. tools/scripts/csv.sh
. tools/scripts/chain.sh
d="$build/eval-inputs"
trials=${TRIALS:-5}
mkdir -p "$d"
: > "$d/scores.txt"
variants="angles|cat|1 time-only|share|0 path-only|share|1 unit-length|unit|1 alpha-x2|weight|2,1,1 beta-x2|weight|1,2,1 eps-x2|weight|1,1,2 alpha-x0.5|weight|0.5,1,1
velocities-x0.5|velocity|0.5 velocities-x1|velocity|1"
for set in msr utk; do
    for s in $(seq 1 "$trials"); do
        if [ $set = msr ]; then
            step "$d/sodnf-import.err" "$bin/sodnf-import" msr "$msr_dir" --actions "$msr_arm_actions" \
                --order shuffle --seed "$s" --repeat 2 --out "$d/$set$s.lcmlog"
        else
            step "$d/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
                --actions "$utk_arm_actions" \
                --order shuffle --seed "$s" --repeat 2 --out "$d/$set$s.lcmlog"
        fi
        vectors "$d/$set$s"
        for v in $variants; do
            name=${v%%|*}
            rest=${v#*|}
            kind=${rest%%|*}
            arg=${rest#*|}
            x="$d/$set$s.$name.vec"
            case $kind in
            cat) cp "$d/$set$s.vec" "$x" ;;
            share) "$bin/sodnf-angles" --vectors "$x" --path_share "$arg" --max_frames 2000 --max_duration 120 \
                "$d/$set$s.lcmlog" > /dev/null 2>&1 ;;
            unit) awk -f tools/scripts/vec-unit.awk "$d/$set$s.vec" > "$x" ;;
            weight) awk -v A=3 -v W="$arg" -f tools/scripts/vec-weight.awk "$d/$set$s.vec" > "$x" ;;
            velocity) awk -v A=3 -v W="$arg" -f tools/scripts/vec-velocity.awk "$d/$set$s.vec" "$d/$set$s.vec" > "$x" ;;
            esac
            nobs=$(head -1 "$x" | awk -F, '{ print NF - 1 }')
            step "$d/sodnf-trial.err" "$bin/sodnf-trial" --vectors "$x" --centroids "$d/$set$s.$name.csv" --n_obs "$nobs" --seed "$s"
            n=$(csv_rows "$d/$set$s.$name.csv")
            "$bin/sodnf-group" "$d/$set$s.$name.csv" --criterion action --baseline kmeans,som --vectors "$x" \
                --from $((n / 2)) --seed "$s" --format csv | awk -F, -v set=$set -v v=$name "$csv_awk"'
                { print set, v, col("ari_ring"), col("ari_kmeans"), col("ari_som"), col("ari_places") }
                END { if (csv_done()) exit 2 }' >> "$d/scores.txt"
        done
        [ -t 2 ] && printf '\reval-inputs: %s trial %s of %s' "$set" "$s" "$trials" >&2
    done
done < /dev/null
[ -t 2 ] && printf '\n' >&2
echo "| input | MSR field arcs | MSR k-means | MSR SOM ring | UTK field arcs | UTK k-means | UTK SOM ring |"
echo "|---|---|---|---|---|---|---|"
awk '{ k = $2; o[k] = o[k] ? o[k] : ++no; name[o[k]] = k; n[$1, k]++; f[$1, k] += $3; m[$1, k] += $4; s[$1, k] += $5 }
     END { for (i = 1; i <= no; i++) { k = name[i]
             printf "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", k, f["msr", k] / n["msr", k], m["msr", k] / n["msr", k],
               s["msr", k] / n["msr", k], f["utk", k] / n["utk", k], m["utk", k] / n["utk", k], s["utk", k] / n["utk", k] } }' \
    "$d/scores.txt"
echo "($trials trials each, second pass, ARI by action; field: the defaults on the vectors as given)"
