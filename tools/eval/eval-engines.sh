#!/bin/sh
# make eval-engines: the Gram-space engine against the direct one, on the
# same seeds and inputs (docs/performance.md):
#   1. the first 2000 presentations of MSR Action3D (5 shuffled passes) and
#      of the simulated set (300 movements, 7 shuffled passes): how many give
#      the same valid flag and a centre within one neuron;
#   2. the weights after the first 100 presentations: max |difference|;
#   3. the drift |G - a^T a| each exact refresh corrected, on the real data;
#   4. eval-real's scores with each engine (TRIALS, default 5).
# Reads MSR Action3D and UTKinect from DATA (default ../shared/data).
set -e
. tools/eval/common.sh
d="$build/eval-engines"
trials=${TRIALS:-5}
mkdir -p "$d"

# within one neuron: same valid flag, and (if valid) ring distance <= 1
agree() {
    awk -F, 'FNR == 1 { f++ }'"$csv_awk"'
      { v = col("valid") + 0; c = col("centre") + 0 }
      f == 1 { n1++; v1[n1] = v; c1[n1] = c; N = col("field_size") + 0 }
      f == 2 { n2++; if (n2 > 2000) next
               d = c - c1[n2]; if (d < 0) d = -d; if (N - d < d) d = N - d
               tot++; if (v == v1[n2] && (v == 0 || d <= 1)) ok++ }
      END { if (csv_bad) exit 2; printf "%d of %d presentations (%.2f %%)", ok, tot, 100 * ok / tot }' "$1" "$2"
}

maxdiff() {
    awk 'FNR == 1 { f++ } f == 1 { for (i = 1; i <= NF; i++) a[FNR, i] = $i; next }
         { for (i = 1; i <= NF; i++) { x = $i - a[FNR, i]; if (x < 0) x = -x; if (x > m) m = x } }
         END { printf "%.2e", m }' "$1" "$2"
}

echo "== making the vectors"
"$bin/sodnf-import" msr "$msr_dir" --actions "$msr_arm_actions" \
    --out "$d/msr.lcmlog" 2> "$d/msr.import"
"$bin/sodnf-trial" --make "$d/msr.lcmlog" -o "$d/msr.svec" --max_frames 2000 --max_duration 120 2>&1 | sed 's/^/   /'
"$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
    --actions "$utk_arm_actions" --out "$d/utk.lcmlog" 2> "$d/utk.import"
"$bin/sodnf-trial" --make "$d/utk.lcmlog" -o "$d/utk.svec" --max_frames 2000 --max_duration 120 2>&1 | sed 's/^/   /'
"$bin/sodnf-sim" --out "$d/sim.lcmlog" --count 30 --seed 1 > /dev/null 2>&1
"$bin/sodnf-trial" --make "$d/sim.lcmlog" -o "$d/sim.svec" 2>&1 | sed 's/^/   /'

echo "== 1-3. the same presentations with both engines"
echo "| data | presentations that agree (valid, centre within 1 neuron) | max weight difference after 100 | largest drift corrected |"
echo "|---|---|---|---|"
for set in msr sim utk; do
    passes=5
    [ $set = sim ] && passes=7
    [ $set = utk ] && passes=15
    for e in direct gram; do
        "$bin/sodnf-trial" "$d/$set.svec" --engine $e --passes $passes --order shuffle \
            --centroids "$d/$set.$e.csv" 2> "$d/$set.$e.log"
        "$bin/sodnf-trial" "$d/$set.svec" --engine $e --subset 100 --order shuffle \
            --centroids "$d/$set.$e.100.csv" --weights_out "$d/$set.$e.w" 2> /dev/null
    done
    drift=$(sed -n 's/.*largest drift |G - a^T a| corrected \([^ ]*\).*/\1/p' "$d/$set.gram.log")
    echo "| $set | $(agree "$d/$set.direct.csv" "$d/$set.gram.csv") | $(maxdiff "$d/$set.direct.w" "$d/$set.gram.w") | $drift |"
done

echo
echo "== 4. eval-real with each engine ($trials trials)"
for e in direct gram; do
    echo "engine $e:"
    TRIALS=$trials EXTRA="--engine $e" DATA="$data" sh tools/eval/eval-real.sh "$build" | sed 's/^/   /'
done
