#!/bin/sh
# make eval-sim: the simulated scenarios, 5 trials (seeds 1-5: different
# movements and orders), each scored by scenario and by target position,
# beside k-means on the same vectors and a 1-D SOM ring of the field's size
# trained on the same presentations. Prints a Markdown table of the means
# (and the spread over trials); docs/results.md quotes it.
#   EXTRA="--init gaussian ..." sh tools/scripts/eval-sim.sh build   for other settings
set -e
build=${1:-build}
bin="$build/bin"
. tools/scripts/csv.sh
. tools/scripts/chain.sh
d="$build/eval-sim"
count=${COUNT:-100}
trials=${TRIALS:-5}
extra=${EXTRA:-}
mkdir -p "$d"
: > "$d/scores.csv"
for s in $(seq 1 "$trials"); do
    step "$d/sodnf-sim.err" "$bin/sodnf-sim" --out "$d/sim$s.lcmlog" --count "$count" --seed "$s" --maps "$d/maps"
    rm -f "$d/out$s.lcmlog"
    step "$d/sodnfd.err" "$bin/sodnfd" --replay "$d/sim$s.lcmlog" --out "$d/out$s.lcmlog" --publish_angles 0 $extra
    step "$d/sodnf-log.err" "$bin/sodnf-log" --replay "$d/out$s.lcmlog" --centroids "$d/c$s.csv"
    step "$d/sodnf-angles.err" "$bin/sodnf-angles" --vectors "$d/v$s.csv" "$d/sim$s.lcmlog" $extra > /dev/null
    n=$(grep -vc '^#' "$d/c$s.csv")
    half=$(( (n - 1) / 2 ))
    step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/c$s.csv" --criterion scenario --criterion "position=$d/maps/scenario_position.csv" \
        --baseline kmeans,som --vectors "$d/v$s.csv" --from "$half" --format csv | csv_append "$d/scores.csv"
    [ -t 2 ] && printf '\reval-sim: trial %s of %s' "$s" "$trials" >&2
done
[ -t 2 ] && printf '\n' >&2
echo "| criterion | field groups ARI | ring arcs ARI | ring arcs NMI | k-free places ARI | places found | k-means ARI | k-means NMI | SOM ring arcs ARI | agreement | groups |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
csv_require "$d/scores.csv" criterion ari_groups ari_ring nmi_ring ari_kmeans nmi_kmeans agreement groups ari_places \
    places ari_som
awk -F, "$csv_awk"'
  { c=col("criterion"); n[c]++; g[c]+=col("ari_groups"); x=col("ari_ring"); r[c]+=x; rr[c]+=x*x; rn[c]+=col("nmi_ring");
    x=col("ari_kmeans"); k[c]+=x; kk[c]+=x*x; kn[c]+=col("nmi_kmeans"); a[c]+=col("agreement"); gr[c]+=col("groups");
    pa[c]+=col("ari_places"); pl[c]+=col("places"); x=col("ari_som"); so[c]+=x; ss[c]+=x*x }
  END { for (c in n) { m=r[c]/n[c]; mk=k[c]/n[c]; ms=so[c]/n[c];
        printf "| %s | %.3f | %.3f +- %.3f | %.3f | %.3f | %.1f | %.3f +- %.3f | %.3f | %.3f +- %.3f | %.0f%% | %.1f |\n", c, g[c]/n[c], m,
               sqrt(rr[c]/n[c]-m*m > 0 ? rr[c]/n[c]-m*m : 0), rn[c]/n[c], pa[c]/n[c], pl[c]/n[c], mk,
               sqrt(kk[c]/n[c]-mk*mk > 0 ? kk[c]/n[c]-mk*mk : 0), kn[c]/n[c], ms,
               sqrt(ss[c]/n[c]-ms*ms > 0 ? ss[c]/n[c]-ms*ms : 0), 100*a[c]/n[c], gr[c]/n[c] } }' "$d/scores.csv" | sort
echo
echo "($trials trials x $count movements per scenario, scores over the second half of each trial; settings: defaults $extra)"
