# Input vectors (label, then A angles x M samples, angle-major) with each
# angle's velocity appended: central differences along normalised time,
# scaled to unit pooled sd per angle, times W. Two passes:
#   awk -v A=3 -v W=1 -f vec-velocity.awk V.csv V.csv > V_vel.csv


BEGIN { FS = OFS = "," }
FNR == 1 { d = NF - 1; M = d / A; next }
NR == FNR { for (a = 0; a < A; a++) for (i = 0; i < M; i++) { v = vel(a, i); s[a] += v * v; n[a]++ }; next }
FNR == 2 { h = "label"; for (i = 0; i < 2 * d; i++) h = h ",v" i; print h; for (a = 0; a < A; a++) sd[a] = sqrt(s[a] / n[a]) }
{ line = $1; for (i = 2; i <= NF; i++) line = line "," $i
  for (a = 0; a < A; a++) for (i = 0; i < M; i++) line = line "," sprintf("%.6g", W * vel(a, i) / (sd[a] > 0 ? sd[a] : 1))
  print line }
function vel(a, i,   lo, hi) { lo = i > 0 ? i - 1 : i; hi = i < M - 1 ? i + 1 : i; return ($(2 + a * M + hi) - $(2 + a * M + lo)) / (hi - lo) }
