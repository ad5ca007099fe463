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

#   import_set SET OUT ACTIONS [OPTIONS]   a selection set's recordings
#       (msr: MSR Action3D, utk: UTKinect; data.sh says where) imported
#       into the skeleton log OUT: ACTIONS a list, or "arm" for the set's
#       arm actions; OPTIONS sodnf-import's (--order, --seed, --repeat ...)
import_set() {
    is_set=$1
    is_out=$2
    is_act=$3
    shift 3
    case $is_set in
    msr)
        [ "$is_act" = arm ] && is_act=$msr_arm_actions
        step "${is_out%/*}/sodnf-import.err" "$bin/sodnf-import" msr "$msr_dir" --actions "$is_act" "$@" --out "$is_out"
        ;;
    utk)
        [ "$is_act" = arm ] && is_act=$utk_arm_actions
        step "${is_out%/*}/sodnf-import.err" "$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
            --actions "$is_act" "$@" --out "$is_out"
        ;;
    *)
        echo "${0##*/}: import_set: no selection set \"$is_set\" (msr or utk)" >&2
        return 1
        ;;
    esac
}

#   each_trial SETS FUNC      FUNC SET SEED for every set of SETS ("-" for
#                             a protocol without sets) and seed 1..$trials,
#                             a progress line on a terminal, and at the
#                             end, on standard error, how many trials took
#                             how long and where their files are ($d)
each_trial() {
    et_sets=$1
    et_f=$2
    et_t0=$(date +%s)
    et_n=0
    for et_set in $et_sets; do
        et_s=1
        while [ "$et_s" -le "$trials" ]; do
            "$et_f" "$et_set" "$et_s"
            et_n=$((et_n + 1))
            if [ -t 2 ]; then
                if [ "$et_set" = - ]; then
                    printf '\r%s: trial %s of %s ' "${0##*/}" "$et_s" "$trials" >&2
                else
                    printf '\r%s: %s trial %s of %s ' "${0##*/}" "$et_set" "$et_s" "$trials" >&2
                fi
            fi
            et_s=$((et_s + 1))
        done
    done
    [ -t 2 ] && printf '\n' >&2
    printf '%s: %s trials in %s s; their files in %s\n' "${0##*/}" "$et_n" $(($(date +%s) - et_t0)) "$d" >&2
}

#   sets_present SETS   the sets of SETS whose recordings are in $data (sim
#                       always), a line on standard output for each one
#                       skipped; for each_trial
sets_present() {
    sp_out=
    for sp_set in $1; do
        if [ "$sp_set" = msr ] && [ ! -d "$msr_dir" ]; then
            echo "(no MSR Action3D in $data: skipped)" >&2
        elif [ "$sp_set" = utk ] && [ ! -d "$utk_joints" ]; then
            echo "(no UTKinect in $data: skipped)" >&2
        else
            sp_out="$sp_out $sp_set"
        fi
    done
    echo "$sp_out"
}
