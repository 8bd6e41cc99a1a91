#!/usr/bin/env bash
# Renders one plane with the committed-set parameters of scripts/reference.py and compares it
# with the analytic reference CSV:
#   TRACKLAB CHECK_PLANE PROFILE TRANSMITTANCE REFERENCE.csv [RENDER OPTIONS...]
. "$(dirname "$0")/lib.sh"
check_plane=$1 profile=$2 transmittance=$3 reference=$4
shift 4

# The committed set: 20x16 plane, default axes, 20000 samples (see tests/reference/README.md).
if "$TRACKLAB" render --quiet --profile "$profile" --transmittance "$transmittance" \
    --size 20x16 --samples 20000 --seed 2014 --csv "$WORK/plane.csv" "$@"; then
    pass
else
    fail "render $profile at T=$transmittance"
fi
if "$check_plane" "$WORK/plane.csv" "$reference"; then pass; else fail "check_plane"; fi
finish
