#!/bin/sh
# make regimes: the field's regimes around the defaults, on synthetic
# clustered inputs (6 classes x 25, 3 passes, n_obs 200 and 350), each row
# the faithful model with one change. The numbers in docs/parameters.md
# come from this script.
build=${1:-build}
run() {
    label=$1; shift
    for nobs in 200 350; do
        printf '%-44s n_obs %4d  ' "$label" "$nobs"
        "$build/bin/sodnf-demo-engine" --quiet 1 --n_obs "$nobs" --preset faithful "$@" | tail -1 | sed 's/regimes over [0-9]* presentations: //'
    done
}
run "faithful (the single-peak set)"
run "thesis preset field" --k_sigma_w 12 --A_w 0.5 --w_inhib 0.3 --tau_u 10 --dt 1 --r -0.4 --k_bp 0.8 --tau_a 600 --c_T 30
run "w_inhib/A_w = 0.9 (w_inhib 1.35)" --w_inhib 1.35
run "narrow kernel, A_w 0.5 (k_sigma_w 36)" --A_w 0.5 --k_sigma_w 36
run "C_som/|r| = 7 (C_som 3)" --C_som 3
run "C_som/|r| = 48 (C_som 20)" --C_som 20
run "k_bp 1" --k_bp 1
run "k_bp 0" --k_bp 0
run "c_T 15" --c_T 15
run "tau_u 30 (dt 0.5)" --tau_u 30
run "tau_a 9600, thesis-like field" --k_sigma_w 12 --A_w 0.5 --w_inhib 0.3 --tau_u 10 --dt 1 --r -0.4 --k_bp 0.8 --tau_a 9600 --c_T 30
run "noise q 0.05" --q 0.05
run "defaults: + extensions, k_bp 0.5" --init gaussian --anneal_sigma 1 --anneal_lr 1 --T_anneal 300 --k_bp 0.5
