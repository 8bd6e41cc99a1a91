#!/usr/bin/env bash
# On the first GPU, if there is one: a plane against the closed forms, with both kernels.
#   TRACKLAB CHECK_PLANE REFERENCE.csv      (skips with status 77 when no GPU is listed)
. "$(dirname "$0")/lib.sh"
check_plane=$1 reference=$2

gpu=$("$TRACKLAB" devices | sed -n 's/^  \[\([0-9]*\)\] GPU:.*/\1/p' | head -n 1)
if [ -z "$gpu" ]; then
    echo "no GPU among the OpenCL devices: skipped"
    exit 77
fi
for lanes in 1 0; do
    if "$TRACKLAB" render --quiet --device "$gpu" --lanes "$lanes" --profile spike \
        --transmittance 0.05 --size 20x16 --samples 20000 --seed 2014 --csv "$WORK/gpu.csv" &&
        "$check_plane" "$WORK/gpu.csv" "$reference"; then
        pass
    else
        fail "GPU $gpu, lanes $lanes"
    fi
done
finish
