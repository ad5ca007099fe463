#!/bin/sh
# make demo: the whole pipeline on simulated demonstrations, in about 20 s.
#   simulate -> replay through sodnfd -> log the centroids -> group them
#   -> pictures. Everything lands in BUILD/demo.
# The field is shown at its working point, as make eval-sim measures it:
# 1,000 movements (past the annealing, T_anneal 300 presentations), scored
# on the second half. COUNT=30 gives the quick look of earlier releases.
set -e
build=${1:-build}
bin="$build/bin"
d="$build/demo"
mkdir -p "$d"
seed=${SEED:-1}
count=${COUNT:-100}

echo "== 1. simulating $count reach-to-grasp movements for each of the thesis's 10 scenarios (seed $seed)"
"$bin/sodnf-sim" --out "$d/sim.lcmlog" --count "$count" --seed "$seed" --maps "$d/maps" 2>&1 | sed 's/^/   /'

echo "== 2. replaying them through the daemon (default parameters, field snapshots every 10 steps)"
rm -f "$d/sodnf.ck"
"$bin/sodnfd" --replay "$d/sim.lcmlog" --out "$d/out.lcmlog" --field_every 10 \
    --checkpoint "$d/sodnf.ck" 2>&1 | sed 's/^/   /'

echo "== 3. the centroids, as the logger writes them; the last three as the logger's --follow shows them"
"$bin/sodnf-log" --replay "$d/out.lcmlog" --centroids "$d/centroids.csv" --follow 2> "$d/log.txt" |
    grep '^centroid' | tail -n 3 | sed 's/^/   /'
sed 's/^/   /' "$d/log.txt"
"$bin/sodnf-angles" --vectors "$d/vectors.csv" "$d/sim.lcmlog" > "$d/angles.csv" 2>/dev/null

n=$(grep -v '^#' "$d/centroids.csv" | tail -n +2 | wc -l)
half=$(( (n - 1) / 2 ))
echo "== 4. grouping analysis by scenario, target position and object, beside k-means on the same vectors,"
echo "   scored on presentations $half.. (the second half: the field past its annealing, as make eval-sim scores it)"
"$bin/sodnf-group" "$d/centroids.csv" --from "$half" --names "$d/maps/scenario_name.csv" --criterion scenario \
    --criterion "position=$d/maps/scenario_position.csv" \
    --criterion "object=$d/maps/scenario_object.csv" \
    --baseline kmeans --vectors "$d/vectors.csv" | sed -n '/^trial/,/^ranking/p' | sed '$d'

echo "== 5. the same presentations without labels, as a robot records them: the field's own places and groups"
awk -F, -v OFS=, '/^#/ { print; next }
    !h { h = 1; for (i = 1; i <= NF; i++) if ($i == "label") l = i
         if (!l) { print "demo: no label column in the centroid table" > "/dev/stderr"; exit 2 }
         print; next }
    { $l = ""; print }' "$d/centroids.csv" > "$d/unlabelled.csv"
"$bin/sodnf-group" "$d/unlabelled.csv" --assign "$d/places.csv" | sed -n '/^trial/,$p' | head -n 40

echo "== 6. pictures"
"$bin/sodnf-plot" centroids "$d/centroids.csv" -o "$d/centroids.png" --names "$d/maps/scenario_name.csv" --title "centroid of every presentation, by scenario (make demo)"
"$bin/sodnf-plot" groups "$d/centroids.csv" -o "$d/groups.png" --names "$d/maps/scenario_name.csv"
"$bin/sodnf-plot" groups "$d/centroids.csv" -o "$d/groups.svg" --names "$d/maps/scenario_name.csv"
"$bin/sodnf-plot" centroids "$d/unlabelled.csv" -o "$d/places.png" --title "centroid of every presentation, by the daemon's place (make demo)"
"$bin/sodnf-plot" field "$d/out.lcmlog" -o "$d/field.png" --from 20 --count 6
"$bin/sodnf-view" --replay "$d/out.lcmlog" --snapshot "$d/view" --every "$n" --names "$d/maps/scenario_name.csv" 2>&1 | sed 's/^/   /'
view=$(printf '%s/view/view_%06d.png' "$d" "$n")
echo "demo done: tables above, places of each presentation in $d/places.csv, pictures in $d/centroids.png, $d/groups.png (and as SVG, groups.svg), $d/places.png, $d/field.png, $view"
