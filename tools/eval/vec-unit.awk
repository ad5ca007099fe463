# Input vectors (label, then values) each scaled to unit length (a zero
# vector stays zero): what the field and the SOM see, given to k-means too.
#   awk -f vec-unit.awk V.csv > V_unit.csv
BEGIN { FS = OFS = "," }
NR == 1 { print; next }
{ s = 0; for (i = 2; i <= NF; i++) s += $i * $i
  if (s > 0) for (i = 2; i <= NF; i++) $i = sprintf("%.6g", $i / sqrt(s))
  print }
