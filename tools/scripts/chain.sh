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
