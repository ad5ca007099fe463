# The public recordings the eval targets read, in one place (sourced by
# the scripts, which run from the top of the checkout). DATA holds
# msr_action3d/ and utkinect/ as their READMEs lay them out; by default
# ../shared/data beside the checkout, else two levels up.
data=${DATA:-../shared/data}
[ -d "$data/msr_action3d" ] || [ -d "$data/utkinect" ] || data=../../shared/data
msr_dir="$data/msr_action3d/MSRAction3DSkeletonReal3D"
msr_arm_actions=1-12,17-20 # the 16 arm actions (docs/results.md)
utk_joints="$data/utkinect/joints"
utk_labels="$utk_joints/actionLabel_modified.txt" # the corrected label file
utk_arm_actions=pickUp,carry,throw,push,pull,waveHands,clapHands
