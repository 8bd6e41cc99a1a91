#!/usr/bin/env bash
# tests/check_plane.c on a tile of a reference plane (the CSV's `tile` metadata): each
# configuration is held to the reference's row of the same ix and iy; a tile whose
# configurations are shifted, or lie outside the reference, fails.
#   check_plane_tiles.sh TRACKLAB CHECK_PLANE REFERENCE_DIR
. "$(dirname "$0")/lib.sh"
check_plane=$1 reference=$2/rrt/bump_T25.csv

if render_like_reference "$reference" "$WORK/tile.csv" rrt bump 0.25 --tile 5:15,4:12 &&
    "$check_plane" "$WORK/tile.csv" "$reference" >"$WORK/log" 2>&1 &&
    grep -q "80 configurations" "$WORK/log"; then
    pass
else
    fail "a tile of the reference plane: $(tail -n 3 "$WORK/log")"
fi
# Every ix one to the right: each row then meets another configuration's closed forms.
awk -F, 'BEGIN { OFS = "," } /^#/ || /^ix,/ { print; next } { $1 = $1 + 1; print }' \
    "$WORK/tile.csv" >"$WORK/shifted.csv"
if "$check_plane" "$WORK/shifted.csv" "$reference" >"$WORK/log" 2>&1; then
    fail "a tile with its ix shifted passed"
else
    pass
fi
# A configuration the reference does not have.
awk -F, 'BEGIN { OFS = "," } /^#/ || /^ix,/ { print; next } { $1 = $1 + 100; print }' \
    "$WORK/tile.csv" >"$WORK/outside.csv"
if ! "$check_plane" "$WORK/outside.csv" "$reference" >"$WORK/log" 2>&1 &&
    grep -q "is not in the reference" "$WORK/log"; then
    pass
else
    fail "a tile outside the reference: $(tail -n 2 "$WORK/log")"
fi
finish
