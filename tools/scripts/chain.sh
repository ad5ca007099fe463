# The steps of the eval chain (import, replay, log, vectors, group), run
# with their words kept (sourced by the eval scripts):
#   step ERRFILE CMD...   runs CMD, its standard output passed on, its
#                         standard error into ERRFILE; if CMD fails, says
#                         which program failed, how, and its last words,
#                         and returns its status (under set -e the script
#                         stops: no trial is dropped without a word)
# A step in a pipeline feeds csv_append or csv_pick (csv.sh), which refuse
# an empty table, so a failed sodnf-group stops the script too.

step() {
    step_err=$1
    shift
    if "$@" 2> "$step_err"; then
        return 0
    else
        step_rc=$?
        printf '%s: %s failed (exit %s); its last words, from %s:\n' "${0##*/}" "${1##*/}" "$step_rc" "$step_err" >&2
        tail -n 5 "$step_err" | sed 's/^/    /' >&2
        return "$step_rc"
    fi
}

# The evals' frame limits: a demonstration of at most 2000 frames or 120 s.
chain_limits="--max_frames 2000 --max_duration 120"

#   learn PREFIX [DAEMON OPTIONS]   PREFIX.lcmlog replayed through the
#                                   daemon into PREFIX.out, its centroids
#                                   logged to PREFIX.csv
#   vectors PREFIX [OPTIONS]        the same log's vectors in PREFIX.vec
# (bin: the programs' folder; the words go beside PREFIX)
learn() {
    learn_p=$1
    shift
    rm -f "$learn_p.out"
    # shellcheck disable=SC2086 # the limits are words
    step "${learn_p%/*}/sodnfd.err" "$bin/sodnfd" --replay "$learn_p.lcmlog" --out "$learn_p.out" --publish_angles 0 \
        $chain_limits "$@"
    step "${learn_p%/*}/sodnf-log.err" "$bin/sodnf-log" --replay "$learn_p.out" --centroids "$learn_p.csv"
}

vectors() {
    vectors_p=$1
    shift
    # shellcheck disable=SC2086
    step "${vectors_p%/*}/sodnf-angles.err" "$bin/sodnf-angles" --vectors "$vectors_p.vec" $chain_limits "$@" \
        "$vectors_p.lcmlog" > /dev/null
}
