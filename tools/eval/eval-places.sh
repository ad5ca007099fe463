#!/bin/sh
# make eval-places: the daemon's online places against labels on the
# eval-real protocol's trials (MSR Action3D and UTKinect, the second of two
# shuffled passes, ARI by action), for a grid of the places_* keys. The
# places are a function of the centroids alone, so each setting is the
# trials' tables read again (sodnf-group --recompute_places), not a new
# learning run. Runs eval-real first if its tables are missing.
#   GRID="window width match support" lines in $GRID_FILE, else the default grid
set -e
. tools/eval/common.sh
d="$build/eval-real"
trials=${TRIALS:-5}
[ -f "$d/utk$trials.csv" ] || TRIALS=$trials sh tools/eval/eval-real.sh "$build" > /dev/null
grid=${GRID_FILE:-}
if [ -z "$grid" ]; then
    grid="$build/eval-places.grid"
    : > "$grid"
    for w in 200 400 800; do for wd in 0.07 0.1 0.15; do for m in 0.2 0.3 0.5; do
        echo "$w $wd $m 3" >> "$grid"
    done; done; done
    for ms in 2 5 8; do echo "400 0.1 0.3 $ms" >> "$grid"; done
fi
echo "| places_window | places_width | places_match | places_min_support | MSR online ARI | MSR places | UTKinect online ARI | UTKinect places |"
echo "|---|---|---|---|---|---|---|---|"
n=$(wc -l < "$grid")
i=0
while read -r w wd m ms; do
    i=$((i + 1))
    line="| $w | $wd | $m | $ms"
    for set in msr utk; do
        : > "$d/places.scores"
        for s in $(seq 1 "$trials"); do
            rows=$(csv_rows "$d/$set$s.csv")
            step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/$set$s.csv" --criterion action --from $((rows / 2)) --format csv \
                --recompute_places --places_window "$w" --online_width "$wd" --places_match "$m" \
                --places_min_support "$ms" | csv_append "$d/places.scores"
        done
        csv_require "$d/places.scores" ari_online online_places
        line="$line | $(awk -F, "$csv_awk"'{ x = col("ari_online"); a += x; aa += x * x; k += col("online_places"); n++ }
            END { m = a / n; v = aa / n - m * m; printf "%.3f +- %.3f | %.1f", m, sqrt(v > 0 ? v : 0), k / n }' "$d/places.scores")"
    done
    echo "$line |"
    [ -t 2 ] && printf '\reval-places: %s of %s settings' "$i" "$n" >&2
done < "$grid"
[ -t 2 ] && printf '\n' >&2
echo
echo "($trials trials of eval-real at the defaults; the field learnt once per trial, the places read again per setting)"
