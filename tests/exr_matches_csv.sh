#!/usr/bin/env bash
# Renders into both formats, the EXR must hold the CSV's numbers (and its metadata): a plane
# with custom axes, one whose variances overflow float (saturated, never inf), and a tile.
#   exr_matches_csv.sh TRACKLAB TEST_BINARY
. "$(dirname "$0")/lib.sh"
test_binary=$1
check() { # NAME RENDER OPTIONS...
    local name=$1
    shift
    if "$TRACKLAB" render --quiet --exr "$WORK/$name.exr" --csv "$WORK/$name.csv" "$@" &&
        "$test_binary" "$WORK/$name.exr" "$WORK/$name.csv" >"$WORK/$name.log" 2>&1; then
        pass
    else
        fail "$name: $(tail -n 5 "$WORK/$name.log" 2>/dev/null)"
    fi
}
check custom --profile hole --transmittance 0.05 --size 17x9 --samples 3000 --seed 5 \
    --mu-c -2:9 --mubar 0.5:12
check overflow --profile spike --transmittance 0.05 --size 20x16 --samples 2048
check tile --profile bump --size 16x16 --samples 1024 --tile 3:11,2:7
check one_row --estimator ray-marching --profile step --samples 1024 --steps 1:8
check image --volume cloud --view -y --density-scale 2 --size 12x10 --samples 1024
# The overflow plane does saturate something (ref_variance far left of the bounding line).
if grep -v '^#' "$WORK/overflow.csv" | grep -q 'e+[4-9][0-9]\|e+[1-9][0-9][0-9]'; then
    pass
else
    fail "the overflow plane has no value beyond float's range: the case tests nothing"
fi

# What a viewer shows: the first part, Y alone, is the mean; oiiotool (OpenImageIO, where it
# is installed) turns the file into a one-channel image of it, not four arbitrary channels.
if command -v oiiotool >/dev/null; then
    oiiotool "$WORK/custom.exr" -o "$WORK/view.png" 2>/dev/null
    oiiotool "$WORK/custom.exr" -o "$WORK/view.tif" 2>/dev/null
    oiiotool "$WORK/custom.exr" --subimage 1 --ch mc.mean -o "$WORK/data_mean.tif" 2>/dev/null
    stats() { oiiotool --stats "$1" 2>&1 | grep -E 'Stats (Min|Max|Avg)' | head -n 3; }
    if [[ $(oiiotool --info "$WORK/view.png" 2>&1) == *"1 channel, uint8 png"* ]] &&
        [ -n "$(stats "$WORK/view.tif")" ] &&
        [ "$(stats "$WORK/view.tif")" = "$(stats "$WORK/data_mean.tif")" ]; then
        pass
    else
        fail "oiiotool's view of the EXR: $(oiiotool --info "$WORK/view.png" 2>&1)"
    fi
fi
finish
