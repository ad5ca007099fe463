#!/bin/sh
# make eval-real: MSR Action3D and UTKinect arm actions, at the defaults (both
# arms; EXTRA="--side right --M 50" gives the one-arm vectors of before), the
# protocol of docs/results.md: each trial presents the set twice in
# new seeded orders (sodnf-import --order shuffle --repeat 2) and the
# second pass is scored by action (ARI of the ring cut into k arcs, and of
# the field's own groups) beside k-means (given the true k) on the same
# second-pass vectors, a 1-D SOM ring of the field's size trained on the
# same presentations (sodnf-group --baseline som), and the supervised
# ceiling: 1-NN leave one subject out on the same vectors (subjects from a
# second import with them in the labels: MSR aNN_sSS_eEE, UTKinect ACTION_sSS_eEE).
# Prints Markdown tables of the means over TRIALS.
#   EXTRA="--k_bp 0.8 ..." sh tools/eval/eval-real.sh build   for other settings
#   EXTENSIONS=1 ...   adds the three opt-in extensions, annealed over the first pass
set -e
. tools/eval/common.sh
d="$build/eval-real"
trials=${TRIALS:-5}
extra=${EXTRA:-}
extensions=${EXTENSIONS:-0}
mkdir -p "$d"
: > "$d/msr.ceiling"
: > "$d/utk.ceiling"
: > "$d/msr.scores"
: > "$d/utk.scores"
# trial SET SEED: the set twice in a seeded order, learnt; its second pass
# scored; then the same with the subject in the labels for the ceiling
trial() {
    set=$1
    s=$2
    import_set $set "$d/$set$s.lcmlog" arm --order shuffle --seed "$s" --repeat 2
    ext=""
    if [ "$extensions" = 1 ]; then
        pass=$(sed -n 's/.* \([0-9]*\) demonstrations x.*/\1/p' "$d/sodnf-import.err")
        ext="--init gaussian --anneal_sigma 1 --anneal_lr 1 --T_anneal $pass"
    fi
    learn "$d/$set$s" --seed "$s" $extra $ext
    vectors "$d/$set$s" $extra
    n=$(csv_rows "$d/$set$s.csv")
    step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/$set$s.csv" --criterion action --baseline kmeans,som --vectors "$d/$set$s.vec" \
        --from $((n / 2)) --seed "$s" --format csv | csv_append "$d/$set.scores"
    # the same trial with the subject in the labels (the same order: the
    # shuffle does not see labels), for the leave-one-subject-out ceiling
    import_set $set "$d/full$s.lcmlog" arm --label full --order shuffle --seed "$s" --repeat 2
    learn "$d/full$s" --seed "$s" $extra $ext
    vectors "$d/full$s" $extra
    tail -n +2 "$d/full$s.vec" | cut -d, -f1 | sort -u > "$d/full.labels"
    # MSR aNN_sSS_eEE, UTKinect ACTION_sSS_eEE: the action and the subject
    awk '{ a = $1; sub(/_s[0-9]+_e[0-9]+$/, "", a); s = $1; sub(/^.*_s/, "s", s); sub(/_e[0-9]+$/, "", s);
           print $1 "," a > "'"$d"'/full_action.csv"; print $1 "," s > "'"$d"'/full_subject.csv" }' "$d/full.labels"
    step "$d/sodnf-group.err" "$bin/sodnf-group" "$d/full$s.csv" --criterion action="$d/full_action.csv" --ceiling "$d/full_subject.csv" \
        --vectors "$d/full$s.vec" --from $((n / 2)) --seed "$s" --format csv | csv_append "$d/$set.ceiling"
}
each_trial "msr utk" trial
echo "| data | n (2nd pass) | ring arcs ARI | ring arcs NMI | field groups ARI | groups | k-free places ARI | places found | online places ARI | online places | k-means ARI | k-means NMI | SOM ring arcs ARI | 1-NN LOSO ARI (accuracy) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for set in msr utk; do
    ceil="-"
    if [ -s "$d/$set.ceiling" ]; then
        csv_require "$d/$set.ceiling" ari_nn accuracy_nn
        ceil=$(awk -F, "$csv_awk"'{ a += col("ari_nn"); c += col("accuracy_nn"); n++ } END { printf "%.3f (%.3f)", a / n, c / n }' "$d/$set.ceiling")
    fi
    csv_require "$d/$set.scores" presentations ari_ring nmi_ring ari_groups groups ari_kmeans nmi_kmeans places \
        ari_places ari_som online_places ari_online
    awk -F, -v set=$set -v ceil="$ceil" "$csv_awk"'
      { n++; N+=col("presentations")/2; x=col("ari_ring"); r+=x; rr+=x*x; rn+=col("nmi_ring"); g+=col("ari_groups");
        gr+=col("groups"); x=col("ari_kmeans"); k+=x; kk+=x*x; kn+=col("nmi_kmeans"); pl+=col("places");
        pa+=col("ari_places"); x=col("ari_som"); so+=x; ss+=x*x; on+=col("online_places"); x=col("ari_online");
        oa+=x; oo+=x*x }
      END { m=r/n; mk=k/n; ms=so/n; sd=rr/n-m*m; sdk=kk/n-mk*mk; sds=ss/n-ms*ms;
            mo=oa/n; sdo=oo/n-mo*mo;
            printf "| %s | %d | %.3f +- %.3f | %.3f | %.3f | %.1f | %.3f | %.1f of %d | %.3f +- %.3f | %.1f | %.3f +- %.3f | %.3f | %.3f +- %.3f | %s |\n",
              set == "msr" ? "MSR Action3D (16 arm actions)" : "UTKinect (7 arm actions)", N/n, m, sqrt(sd > 0 ? sd : 0),
              rn/n, g/n, gr/n, pa/n, pl/n, set == "msr" ? 16 : 7, mo, sqrt(sdo > 0 ? sdo : 0), on/n, mk, sqrt(sdk > 0 ? sdk : 0), kn/n,
              ms, sqrt(sds > 0 ? sds : 0), ceil }' "$d/$set.scores"
done
echo
[ "$extensions" = 1 ] && extra="$extra + the three extensions (T_anneal = one pass)"
echo "($trials trials, mean +- sd over trials; settings: defaults $extra)"
