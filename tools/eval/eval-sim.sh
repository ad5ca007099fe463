#!/bin/sh
# make eval-sim: the simulated scenarios, 5 trials (seeds 1-5: different
# movements and orders), each scored by scenario and by target position,
# beside k-means on the same vectors and a 1-D SOM ring of the field's size
# trained on the same presentations. Prints a Markdown table of the means
# (and the spread over trials); docs/results.md quotes it.
#   EXTRA="--init gaussian ..." sh tools/eval/eval-sim.sh build   for other settings
set -e
. tools/eval/common.sh
d="$build/eval-sim"
count=${COUNT:-100}
trials=${TRIALS:-5}
extra=${EXTRA:-}
mkdir -p "$d"
: > "$d/scores.csv"
# The simulator's demonstrations were measured without the frame limits
# of the real sets (a simulated movement is never that long; its table of
# docs/results.md was made so): none here.
chain_limits=
# trial - SEED: COUNT movements per scenario, learnt; the second half scored
trial() {
    s=$2
    step "$d/sodnf-sim.err" "$bin/sodnf-sim" --out "$d/sim$s.lcmlog" --count "$count" --seed "$s" --maps "$d/maps"
    learn "$d/sim$s" $extra
    vectors "$d/sim$s" $extra
    n=$(csv_rows "$d/sim$s.csv")
    half=$(( n / 2 ))
    step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/sim$s.csv" --criterion scenario --criterion "position=$d/maps/scenario_position.csv" \
        --baseline kmeans,som --vectors "$d/sim$s.vec" --from "$half" --format csv | csv_append "$d/scores.csv"
}
each_trial - trial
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
