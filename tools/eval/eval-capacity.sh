#!/bin/sh
# make eval-capacity: how many places the ring holds. (1) MSR Action3D and
# UTKinect (eval-real's protocol, TRIALS each, default 3) over a grid of
# field sizes n_som and relative peak widths k_sigma_w (sigma_w = n_som /
# k_sigma_w); (2) MSR Action3D presented PASSES times (default 4): each
# pass's ring-arc and k-free ARI, and how many sequences keep their place
# from one pass to the next (centre within half the field's median peak
# width). Reads MSR Action3D and UTKinect from DATA (default ../shared/data).
#   SKIP_GRID=1: part (2) only; NSOMS, KSIGMAS: the grid's values
set -e
. tools/eval/common.sh
d="$build/eval-capacity"
mkdir -p "$d"
trials=${TRIALS:-3}
passes=${PASSES:-4}
# the means over eval-real's trials of its scores (by name): ring arcs
# ARI, k-free places ARI, places found
grid_cells() {
    csv_require "$1" ari_ring ari_places places
    awk -F, "$csv_awk"'{ r += col("ari_ring"); p += col("ari_places"); k += col("places"); n++ }
        END { if (csv_done()) exit 2; printf "%.3f | %.3f | %.1f", r / n, p / n, k / n }' "$1"
}
if [ "${SKIP_GRID:-0}" != 1 ]; then
echo "(1) the grid ($trials trials each; ARI of the ring cut into k arcs / the k-free places, places found):"
echo "| n_som | k_sigma_w | sigma_w (neurons) | MSR arcs | MSR places | MSR found (of 16) | UTK arcs | UTK places | UTK found (of 7) |"
echo "|---|---|---|---|---|---|---|---|---|"
for ns in ${NSOMS:-600 1024 2048}; do
    for ks in ${KSIGMAS:-13 26 52}; do
        step "$d/eval-real.err" env TRIALS="$trials" DATA="$data" EXTRA="--n_som $ns --k_sigma_w $ks" \
            sh tools/eval/eval-real.sh "$build" > /dev/null
        msr=$(grid_cells "$build/eval-real/msr.scores")
        utk=$(grid_cells "$build/eval-real/utk.scores")
        echo "| $ns | $ks | $(awk -v n=$ns -v k=$ks 'BEGIN { printf "%.0f", n / k }') | $msr | $utk |"
        [ -t 2 ] && printf '\reval-capacity: n_som %s k_sigma_w %s done' "$ns" "$ks" >&2
    done
done
[ -t 2 ] && printf '\n' >&2
echo
fi
echo "(2) MSR Action3D, $passes passes (seed 1..$trials, defaults), per pass:"
echo "| pass | ring arcs ARI | k-free places ARI | sequences in the same place as the pass before |"
echo "|---|---|---|---|"
: > "$d/passes.txt"
# passes - SEED: MSR Action3D PASSES times in a seeded order, learnt; each
# pass scored, and the sequences that kept their place from the pass before
passes_trial() {
    s=$2
    import_set msr "$d/p$s.lcmlog" arm --label full --order shuffle --seed "$s" --repeat "$passes"
    learn "$d/p$s" --seed "$s"
    vectors "$d/p$s"
    tail -n +2 "$d/p$s.vec" | cut -d, -f1 | sort -u | awk '{ print $1 "," substr($1, 1, 3) }' > "$d/action.csv"
    n=$(csv_rows "$d/p$s.csv")
    per=$((n / passes))
    for p in $(seq 0 $((passes - 1))); do
        sc=$(step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/p$s.csv" --criterion action="$d/action.csv" --from $((p * per)) \
            --to $(((p + 1) * per)) --seed "$s" --format csv |
            awk -F, "$csv_awk"'{ print col("ari_ring"), col("ari_places") } END { if (csv_done()) exit 2 }')
        # a sequence keeps its place: both valid, centres within half the
        # median peak width on the ring
        st=$(awk -F, -v per=$per -v p=$p "$csv_awk"'
          { i = rows++; q = int(i / per); l = col("label")
            if (q == p - 1) { c0[l] = col("centre") + 0; v0[l] = col("valid") + 0 }
            if (q == p) { c1[l] = col("centre") + 0; v1[l] = col("valid") + 0; rl[++m] = col("region_length") + 0; N = col("field_size") + 0 } }
          END { if (csv_done()) exit 2; if (p == 0) { print "-"; exit }
                for (i = 2; i <= m; i++) for (j = i; j > 1 && rl[j - 1] > rl[j]; j--) { x = rl[j]; rl[j] = rl[j - 1]; rl[j - 1] = x }
                w = rl[int((m + 1) / 2)] / 2; k = 0; t = 0
                for (l in c1) if ((l in c0) && v0[l] == 1 && v1[l] == 1) {
                  t++; dd = c1[l] - c0[l]; if (dd < 0) dd = -dd; if (N - dd < dd) dd = N - dd; if (dd <= w) k++ }
                printf "%.3f", t ? k / t : 0 }' "$d/p$s.csv")
        echo "$p $sc $st" >> "$d/passes.txt"
    done
}
each_trial - passes_trial
awk '{ n[$1]++; a[$1] += $2; b[$1] += $3; if ($4 != "-") { c[$1] += $4; nc[$1]++ } }
     END { for (p = 0; p in n; p++)
             printf "| %d | %.3f | %.3f | %s |\n", p + 1, a[p] / n[p], b[p] / n[p], nc[p] ? sprintf("%.3f", c[p] / nc[p]) : "-" }' "$d/passes.txt"
echo "(means over $trials trials)"
