#!/bin/sh
# make demo: until the skeleton pipeline lands, the engine on generated
# clustered inputs (see tools/sodnf-demo-engine.c).
set -e
build=${1:-build}
"$build/bin/sodnf-demo-engine" --classes 6 --per 25 --passes 3 --n_obs 350
