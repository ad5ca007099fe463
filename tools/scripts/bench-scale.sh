#!/bin/sh
# Part of make bench: the scale targets of docs/performance.md.
#   the whole simulated set (sodnf-sim --all) as one trial, memory against
#   the number of presentations, and a sweep of 6 parameters x 3 values x
#   5 trials on 2 cores. Needs ~1.5 GB of temporary disk for the log (it is
#   deleted as soon as its vectors are made); about 3 minutes.
set -e
build=${1:-build}
bin="$build/bin"
. tools/scripts/data.sh
d=$(mktemp -d /tmp/sodnf_scale_XXXXXX)
t0=$(date +%s)
echo "the whole simulated set as one trial:"
"$bin/sodnf-sim" --all --out "$d/all.lcmlog" 2>&1 | head -1 | sed 's/^/  /'
"$bin/sodnf-trial" --make "$d/all.lcmlog" -o "$d/all.svec" 2>&1 | sed 's/^/  /'
rm -f "$d/all.lcmlog"
"$bin/sodnf-trial" "$d/all.svec" --centroids "$d/all.csv" 2>&1 | sed 's/^/  /'
echo "cost and peak memory against the number of presentations:"
for n in 1000 10000 75000; do
    "$bin/sodnf-trial" "$d/all.svec" --subset $n --centroids "$d/sub.csv" 2>&1 | sed 's/^/  /'
done
rm -f "$d/all.svec"
if [ -d "$data/msr_action3d" ]; then
    echo "a sweep of 6 parameters x 3 values x 5 trials (mode each) on MSR Action3D, -j 2:"
    "$bin/sodnf-import" msr "$msr_dir" --actions "$msr_arm_actions" --out "$d/msr.lcmlog" 2>/dev/null
    "$bin/sodnf-trial" --make "$d/msr.lcmlog" -o "$d/msr.svec" --max_frames 2000 --max_duration 120 2>/dev/null
    printf 'mode = each\ntrials = 5\npasses = 2\ncriterion = action\nk_sigma_w = 26 20 32\ntau_a = 3600 1800 7200\nr = -0.42 -0.36 -0.48\nC_som = 15 12 18\nk_bp = 0.5 0.3 0.7\nc_T = 60 40 80\n' > "$d/sweep6.txt"
    "$bin/sodnf-sweep" "$d/sweep6.txt" --vectors "$d/msr.svec" --out "$d/sw6" -j 2 2>&1 | sed 's/^/  /' | head -8
else
    echo "(no ../shared/data: the sweep on MSR Action3D is skipped)"
fi
rm -rf "$d"
echo "scale measurements: $(( $(date +%s) - t0 )) s"
