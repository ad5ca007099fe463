#!/bin/sh
# make eval-import: what the MediaPipe reader's trunk frame (no spine
# joints: SpineShoulder the shoulders' midpoint, SpineMid the mean of
# shoulders and hips) costs against a tracker's own spine joints, on the
# simulator (5 and 20 mm noise) and on the real recordings. Reads MSR
# Action3D and UTKinect from DATA (default ../shared/data).
set -e
. tools/eval/common.sh
d="$build/eval-import"
mkdir -p "$d"
lcm="$build/lcmgen/sodnf_skeleton_t.h"
${CC:-cc} -std=c11 -O2 -D_POSIX_C_SOURCE=200809L -Iinclude -I"$(dirname "$lcm")" tools/eval/eval_trunk.c \
    "$build/lib/libsodnf-lcm.a" "$build/lib/libsodnf.a" -llcm -lfftw3 -lm -o "$d/eval_trunk"
"$bin/sodnf-sim" --out "$d/sim5.lcmlog" --noise 0.005 --seed 1 2> /dev/null
"$bin/sodnf-sim" --out "$d/sim20.lcmlog" --noise 0.02 --seed 1 2> /dev/null
"$bin/sodnf-import" msr "$msr_dir" --actions "$msr_arm_actions" \
    --out "$d/msr.lcmlog" 2> "$d/msr.import"
"$bin/sodnf-import" utkinect "$utk_joints" --labels "$utk_labels" \
    --out "$d/utk.lcmlog" 2> "$d/utk.import"
echo "| data | frames both accept | trunk axes apart (deg, mean) | alpha | beta | gamma | eps | rho | phi | psi |"
echo "|---|---|---|---|---|---|---|---|---|---|"
"$d/eval_trunk" "$d/sim5.lcmlog" "simulator, 5 mm noise (Kinect v2)"
"$d/eval_trunk" "$d/sim20.lcmlog" "simulator, 20 mm noise (Kinect v2)"
"$d/eval_trunk" "$d/msr.lcmlog" "MSR Action3D (Kinect v1, real)"
"$d/eval_trunk" "$d/utk.lcmlog" "UTKinect (Kinect v1, real)"
echo "(RMS difference in degrees of each angle, computed with the tracker's own trunk and with the"
echo " made one, over frames both accept and where neither holds the angle)"
