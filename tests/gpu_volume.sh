#!/usr/bin/env bash
# On the first GPU, if there is one: the volume checks of volume_image.sh and grid_lookup.sh
# on the device's own kernel variants. Every estimator on the built-in cloud's image agrees,
# pixel by pixel, with its closed forms or the rays' exact transmittance; so do the walks
# through majorant grids, the grid lookups (dense and as bricks), a camera's cubic rays, one
# lane and the float-float sums of devices without fp64:
#   gpu_volume.sh TRACKLAB CHECK_PLANE [DEVICE]   (exit 77 when no GPU is listed)
# DEVICE runs the same checks on another device (`cpu` checks this script itself).
. "$(dirname "$0")/lib.sh"
# Absolute paths, so that the command of the README works from the repository's root.
TRACKLAB=$(realpath "$TRACKLAB") check_plane=$(realpath "$1") device=${2:-}
cd "$WORK" || exit 1

if [ -z "$device" ]; then
    device=$("$TRACKLAB" devices | sed -n 's/^  \[\([0-9]*\)\] GPU:.*/\1/p' | head -n 1)
    [ -n "$device" ] || skip_unavailable "no GPU among the OpenCL devices"
fi
check() { # WHAT ESTIMATOR OPTIONS...: one image of the cloud against its references
    local what=$1 estimator=$2
    shift 2
    if "$TRACKLAB" render -q --device "$device" --estimator "$estimator" --volume cloud \
        --density-scale 3 --seed 9 --csv image.csv "$@" && "$check_plane" image.csv >check.log 2>&1 &&
        grep -q '; [1-9][0-9]* exact$' check.log; then
        pass
    else
        fail "device $device, $what: $estimator $*: $(tail -n 3 check.log 2>/dev/null)"
    fi
}
for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    check image "$estimator" --size 8x8 --samples 20000
done
for case in "rrt --majorant-grid 16 --control mean" \
    "rrt --majorant-grid 32 --control min --sampling poisson" "delta --majorant-grid 16" \
    "weighted-delta --majorant-grid 16 --control mid --majorant-scale 0.7" \
    "next-flight --majorant-grid 16 --control mean" \
    "power-series --majorant-grid 32 --control min --majorant-scale 0.8" \
    "ray-marching --majorant-grid 16" "jackknife --majorant-grid 32 --steps 2" \
    "unbiased-ray-marching --majorant-grid 16 --steps 1 --p-z 0.3"; do
    # shellcheck disable=SC2086 # the case's words
    check "majorant grid" $case --size 4x4 --samples 200000
done
check "grid lookups" rrt --lookup grid --size 8x8 --samples 20000
check "grid lookups" ray-marching --lookup grid --size 8x8 --samples 20000
TRACKLAB_TEST_MAX_ALLOC=1000000 check "grid lookups in bricks" rrt --lookup grid --size 8x8 \
    --samples 20000
# A camera's trilinear rays: cubic tables, walked through a majorant grid and looked up in it.
check "cubic rays" rrt --camera 2.2,0.9,1.6:0.5,0.5,0.5:35 --majorant-grid 8 --size 8x8 \
    --samples 20000
check "cubic rays, grid lookups" delta --camera 2.2,0.9,1.6:0.5,0.5,0.5:35 --lookup grid \
    --size 8x8 --samples 20000
check "one lane" rrt --lanes 1 --size 8x8 --samples 20000
check "float-float sums" rrt --accumulate float-float --majorant-grid 16 --size 8x8 \
    --samples 20000
finish
