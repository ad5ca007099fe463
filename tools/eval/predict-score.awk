# Early recognition of one run: awk -f predict-score.awk PREDICTIONS.csv
# CENTROIDS.csv (sodnf-log's tables of the same replay). For each
# demonstration with a place at its end: the prediction standing at 25, 50
# and 75 % of its duration (the latest partial read at or before that
# share; none yet counts as wrong), and at its end; prints one line:
#   agree25 agree50 agree75 ari25 ari50 ari75 ari_final lead_median demos
#   label50 label_final
# agreement: the share whose prediction is the final place; ARI: the
# predicted places against the labels (none: a cluster of its own), beside
# the final places'; lead: the median time between the first read from
# which the prediction stayed the final place and the end (0 if the last
# read was wrong), seconds; label: the share whose predicted place's most
# common label (over the final places) is the demonstration's own, at 50 %
# and at the end (a place of the same action counts as right).
BEGIN { FS = "," }
FNR == 1 { file++ }
/^#/ || /^utime,/ || /^demo_index,/ { next }
file == 1 {
    k = $2; n = ++np[k]
    pe[k, n] = $4 + 0; pp[k, n] = $5 + 0; pu[k, n] = $1 + 0; ps[k] = $3 + 0
    next
}
file == 2 {
    # demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,place,...
    k = $1; if ($10 == "" || $10 < 0) next
    nd++; idx[nd] = k; lab[nd] = $3; fin[nd] = $10 + 0; end[nd] = $2 + 0
}
function median(a, n,    i, j, t) {
    for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return n == 0 ? 0 : (n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2)
}
function choose2(x) { return x * (x - 1) / 2 }
# ARI of lab[] against the clusters in cl[] over the nd demonstrations
function ari(cl,    i, key, sab, sa, sb, e, mx, cnt, ca, cb) {
    split("", cnt); split("", ca); split("", cb)
    for (i = 1; i <= nd; i++) { cnt[lab[i] SUBSEP cl[i]]++; ca[lab[i]]++; cb[cl[i]]++ }
    sab = 0; for (key in cnt) sab += choose2(cnt[key])
    sa = 0; for (key in ca) sa += choose2(ca[key])
    sb = 0; for (key in cb) sb += choose2(cb[key])
    e = sa * sb / choose2(nd); mx = (sa + sb) / 2
    return mx == e ? 0 : (sab - e) / (mx - e)
}
END {
    split("0.25 0.5 0.75", share, " ")
    for (i = 1; i <= nd; i++) pl_lab[fin[i] SUBSEP lab[i]]++
    for (key in pl_lab) { split(key, kk, SUBSEP); if (pl_lab[key] > best_n[kk[1]]) { best_n[kk[1]] = pl_lab[key]; maj[kk[1]] = kk[2] } }
    for (q = 1; q <= 3; q++) {
        ag = 0; lb = 0
        for (i = 1; i <= nd; i++) {
            k = idx[i]; dur = (end[i] - ps[k]) * 1e-6; p = -1
            for (j = 1; j <= np[k]; j++) if (pe[k, j] <= share[q] * dur + 1e-9) p = pp[k, j]
            c[i] = p == -1 ? "none" i : p
            ag += p == fin[i]
            lb += p != -1 && (p in maj) && maj[p] == lab[i]
        }
        agree[q] = nd ? ag / nd : 0
        labacc[q] = nd ? lb / nd : 0
        a[q] = ari(c)
    }
    lf = 0
    for (i = 1; i <= nd; i++) { c[i] = fin[i]; lf += maj[fin[i]] == lab[i] }
    af = ari(c)
    nl = 0
    for (i = 1; i <= nd; i++) {
        k = idx[i]; t = 0
        if (np[k] > 0 && pp[k, np[k]] == fin[i]) {
            for (j = np[k]; j >= 1 && pp[k, j] == fin[i]; j--) first = pu[k, j]
            t = (end[i] - first) * 1e-6
        }
        lead[++nl] = t
    }
    printf "%.3f %.3f %.3f %.3f %.3f %.3f %.3f %.2f %d %.3f %.3f\n", agree[1], agree[2], agree[3], a[1], a[2], a[3], af,
           median(lead, nl), nd, labacc[2], nd ? lf / nd : 0
}
