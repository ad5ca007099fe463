#!/bin/sh
# Part of make bench: the scale targets of docs/performance.md.
#   the whole simulated set (sodnf-sim --all) as one trial, memory against
#   the number of presentations, and a sweep of 6 parameters x 3 values x
#   5 trials on 2 cores. Needs ~1.5 GB of temporary disk for the log (it is
#   deleted as soon as its vectors are made); about 3 minutes.
set -e
build=${1:-build}
bin="$build/bin"
. tools/eval/data.sh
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
echo "the analysis at scale: sodnf-group on 100,000 presentations of 10 and of 500 labels (seeded table):"
for L in 10 500; do
    awk -v L=$L 'BEGIN { srand(1); print "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,place,novelty,place_distance";
        for (i = 0; i < 100000; i++) { l = int(rand() * L); c = (l * int(2048 / L) + int(rand() * 8)) % 2048;
            printf "%d,%d,lab%03d,1,%.1f,%.1f,60,20.0,2048,-1,0.1,\n", i, i * 1000, l, c, c } }' > "$d/g$L.csv"
    s=$(date +%s.%N)
    "$bin/sodnf-group" "$d/g$L.csv" > /dev/null
    echo "  $L labels: $(awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }') s"
done
rm -rf "$d"
echo "scale measurements: $(( $(date +%s) - t0 )) s"
