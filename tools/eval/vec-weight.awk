# Input vectors (label, then A angles x M samples, angle-major) with angle
# a's samples multiplied by the a-th of the weights W ("2,1,1"):
#   awk -v A=3 -v W=2,1,1 -f vec-weight.awk V.csv > V_w.csv
BEGIN { FS = OFS = ","; split(W, w, ",") }
NR == 1 { M = (NF - 1) / A; print; next }
{ for (i = 2; i <= NF; i++) $i = sprintf("%.6g", $i * w[1 + int((i - 2) / M)]); print }
