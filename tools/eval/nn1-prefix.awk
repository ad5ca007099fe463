# The 1-NN baseline on prefixes: awk -f nn1-prefix.awk TRAIN.vec TEST.vec
# (sodnf-angles --vectors of the same share of each demonstration): each
# test vector takes the label of its nearest train vector (cosine); prints
# "accuracy ARI" of those labels against the test vectors' own.
BEGIN { FS = "," }
FNR == 1 { file++; next }
file == 1 { nt++; tl[nt] = $1; s = 0; for (i = 2; i <= NF; i++) { tv[nt, i] = $i; s += $i * $i }; tn[nt] = sqrt(s); dim = NF; next }
file == 2 {
    best = -2; who = 0; s = 0
    for (i = 2; i <= NF; i++) { x[i] = $i; s += $i * $i }
    xn = sqrt(s)
    for (t = 1; t <= nt; t++) {
        d = 0; for (i = 2; i <= dim; i++) d += x[i] * tv[t, i]
        c = (xn > 0 && tn[t] > 0) ? d / (xn * tn[t]) : -1
        if (c > best) { best = c; who = t }
    }
    nd++; lab[nd] = $1; cl[nd] = tl[who]; ok += tl[who] == $1
}
function choose2(x) { return x * (x - 1) / 2 }
END {
    for (i = 1; i <= nd; i++) { cnt[lab[i] SUBSEP cl[i]]++; ca[lab[i]]++; cb[cl[i]]++ }
    for (k in cnt) sab += choose2(cnt[k]); for (k in ca) sa += choose2(ca[k]); for (k in cb) sb += choose2(cb[k])
    e = sa * sb / choose2(nd); mx = (sa + sb) / 2
    printf "%.3f %.3f\n", nd ? ok / nd : 0, mx == e ? 0 : (sab - e) / (mx - e)
}
