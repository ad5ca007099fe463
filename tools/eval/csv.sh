# Reading the programs' CSV tables by column name (sourced by the eval
# scripts). A number picked by position goes silently wrong the day a
# program adds or moves a column; a name that went away is an error here.
#
#   csv_append FILE          the CSV on stdin appended to FILE, its header
#                            only when FILE is still empty; no table on
#                            stdin (its program failed) is an error
#   csv_require FILE NAME..  exits the script (1) unless FILE's header
#                            names every NAME
#   csv_rows FILE            how many rows FILE's table has (not its
#                            header or '#' lines)
#   csv_pick NAME...         the named columns of the CSV on stdin, in that
#                            order, comma-separated, without the header
#                            (no table on stdin is an error)
#   awk -F, "$csv_awk"'...'  in the program, col("name") is the named
#                            field of the current row; each file's first
#                            line is its header; an unknown name stops awk
#                            (exit 2, and csv_bad set for the END rule);
#                            END { if (csv_done()) exit 2 } also refuses
#                            an input without a table
# Lines starting with '#' (the centroid tables' settings) are skipped.

csv_awk='
function col(name) {
    if (!(name in csv_col)) {
        if (!csv_bad)
            printf "no column \"%s\" in the header of %s\n", name, (FILENAME == "" || FILENAME == "-" ? "the input" : FILENAME) > "/dev/stderr"
        csv_bad = 1
        exit 2
    }
    return $csv_col[name]
}
function csv_done() {
    if (!csv_bad && !NR) {
        print "no table in the input (did its program fail?)" > "/dev/stderr"
        csv_bad = 1
    }
    return csv_bad
}
FNR == 1 { csv_head = 1 }
/^#/ { next }
csv_head { csv_head = 0; split("", csv_col); for (i = 1; i <= NF; i++) csv_col[$i] = i; next }
'

csv_append() {
    csv_t="$1.part"
    cat > "$csv_t"
    if ! grep -q -v '^#' "$csv_t"; then
        echo "csv_append: no table to append to $1 (did its program fail?)" >&2
        rm -f "$csv_t"
        return 1
    fi
    if [ -s "$1" ]; then
        tail -n +2 "$csv_t" >> "$1"
    else
        cat "$csv_t" >> "$1"
    fi
    rm -f "$csv_t"
}

csv_rows() {
    grep -v '^#' "$1" | tail -n +2 | wc -l
}

csv_require() {
    csv_f=$1
    shift
    awk -F, -v names="$*" -v file="$csv_f" '
        /^#/ { next }
        { for (i = 1; i <= NF; i++) have[$i] = 1
          n = split(names, want, " ")
          for (i = 1; i <= n; i++) if (!(want[i] in have)) { printf "no column \"%s\" in the header of %s\n", want[i], file > "/dev/stderr"; bad = 1 }
          exit }
        END { exit bad }' "$csv_f" || exit 1
}

csv_pick() {
    awk -F, -v names="$*" "$csv_awk"'
        { n = split(names, want, " "); line = ""
          for (k = 1; k <= n; k++) line = line (k > 1 ? "," : "") col(want[k])
          print line }
        END { if (!csv_bad && !NR) { print "csv_pick: no table in the input (did its program fail?)" > "/dev/stderr"; csv_bad = 1 }
              if (csv_bad) exit 2 }'
}
