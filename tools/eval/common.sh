# What every eval script starts with (sourced; a sourced file sees the
# script's arguments): the build folder given, else build, its programs,
# and the helpers: where the recordings are (data.sh), the programs'
# tables read by column name (csv.sh), the chain's steps and the trial
# driver (chain.sh).
build=${1:-build}
bin="$build/bin"
. tools/eval/data.sh
. tools/eval/csv.sh
. tools/eval/chain.sh
