#!/usr/bin/env bash
# One ray of a volume as the medium (render --volume, the views of host/volume/volume_view.h):
# the exported profile renders the very same rows; every estimator on volume rays agrees with its closed forms or, without them,
# with the exact transmittance (tests/check_plane.c); and the options' bad input.
#   volume_ray.sh TRACKLAB CHECK_PLANE
. "$(dirname "$0")/lib.sh"
check_plane=$1
cd "$WORK" || exit 1

# The same knots through a file: identical data rows.
"$TRACKLAB" profile --volume cloud --density-scale 4 --view -y --ray 0.4,0.6 --out ray.csv -q
"$TRACKLAB" render -q --profile ray.csv --transmittance none --size 8x6 --samples 2048 --csv a.csv
"$TRACKLAB" render -q --volume cloud --density-scale 4 --view -y --ray 0.4,0.6 --size 8x6 \
    --samples 2048 --csv b.csv
if [ -s a.csv ] && [ "$(csv_rows a.csv | wc -l)" -eq 49 ] && cmp -s <(csv_rows a.csv) <(csv_rows b.csv) &&
    [ "$(csv_meta b.csv profile)" = "cloud view -y ray 0.40000000000000002,0.59999999999999998 density scale 4" ]; then
    pass
else
    fail "the exported ray renders other rows, or the profile is misnamed: $(csv_meta b.csv profile)"
fi
# The same for the nearest-voxel filter, whose ray is a step function: its knots come in
# pairs at the voxels' faces (a jump), and the file holds them as they are.
"$TRACKLAB" profile --volume cloud --density-scale 4 --view +x --ray 0.37,0.61 --filter nearest \
    --out step.csv -q
"$TRACKLAB" render -q --profile step.csv --transmittance none --size 8x6 --samples 2048 --csv c.csv
"$TRACKLAB" render -q --volume cloud --density-scale 4 --view +x --ray 0.37,0.61 --filter nearest \
    --size 8x6 --samples 2048 --csv d.csv
if [ -s c.csv ] && cmp -s <(csv_rows c.csv) <(csv_rows d.csv) &&
    [ "$(csv_meta d.csv profile)" = "cloud view +x ray 0.37,0.60999999999999999 density scale 4 filter nearest" ] &&
    python3 -c 'import sys
rows = [l.split(",") for l in open(sys.argv[1]) if l[0].isdigit()]
z = [float(r[0]) for r in rows]
jumps = sum(a == b for a, b in zip(z, z[1:]))
assert jumps >= 10 and 2 * jumps + 2 == len(z), (jumps, len(z))' step.csv; then
    pass
else
    fail "the nearest ray renders other rows, is misnamed or has no jumps: $(csv_meta d.csv profile)"
fi
# Its values are the volume's unless a transmittance is asked for.
depth=$(sed -n 's/^# optical depth \([^,]*\),.*/\1/p' ray.csv)
python3 -c 'import math, sys
t = float(sys.argv[1]); d = float(sys.argv[2]); w = float(sys.argv[3])
assert abs(t - math.exp(-d)) <= 1e-12 and abs(w - 0.05) <= 1e-12, (t, d, w)' \
    "$(csv_meta b.csv transmittance)" "$depth" \
    "$("$TRACKLAB" render -q --volume cloud --view -y --ray 0.4,0.6 --transmittance 0.05 \
        --size 2x2 --samples 1024 --csv - | csv_meta /dev/stdin transmittance)" &&
    pass || fail "transmittance of a volume ray: $(csv_meta b.csv transmittance), depth $depth"

# Every estimator on a cloud ray (smooth, T about 0.2) and a slab ray (a step and a sheet).
for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    size=$(plane_size "$estimator" 8 6)
    for medium in "cloud --density-scale 4" "slab --view +z --ray 0.3,0.7" \
        "cloud --density-scale 4 --filter nearest --ray 0.37,0.61"; do
        # shellcheck disable=SC2086 # the medium's words
        if "$TRACKLAB" render -q --estimator "$estimator" --volume $medium --size "$size" \
            --samples 20000 --seed 5 --csv plane.csv &&
            "$check_plane" plane.csv >check.log 2>&1; then
            pass
        else
            fail "$estimator on $medium: $(tail -n 3 check.log)"
        fi
    done
done

expect_status 2 "--ray '2,0.5': U and V must lie in [0, 1]" -- render --volume cloud --ray 2,0.5 --csv x.csv
expect_status 2 "--ray '0.5' must be U,V" -- render --volume cloud --ray 0.5 --csv x.csv
expect_status 2 "--view '+w': give +x, -x, +y, -y, +z or -z" -- render --volume cloud --view +w --csv x.csv
expect_status 2 "--density-scale 0: extinction is S times the density" -- \
    render --volume cloud --density-scale 0 --csv x.csv
expect_status 2 "--volume and --profile both name the medium" -- \
    render --volume cloud --profile bump --csv x.csv
expect_status 2 "--ray is an option of a volume's medium: give --volume" -- render --ray 0.5,0.5 --csv x.csv
expect_status 2 "--filter is an option of a volume's medium: give --volume" -- \
    render --profile bump --filter nearest --csv x.csv
expect_status 2 "--filter 'cubic' must be one of trilinear, nearest" -- \
    render --volume cloud --ray 0.5,0.5 --filter cubic --csv x.csv
expect_status 2 "meets no density: choose another --ray" -- \
    render --volume cloud --ray 0.01,0.01 --csv x.csv
expect_status 2 "profile writes a ray of a volume: give --volume" -- profile --out x.csv
expect_status 2 "no-such.vdb" -- render --volume no-such.vdb --csv x.csv
# The volume file is an input: no output may land on it.
"$TRACKLAB" volumes make slab --out "$WORK/slab.vdb"
cp "$WORK/slab.vdb" "$WORK/kept.vdb"
expect_status 2 "is the same file as the input --volume" -- \
    render --volume "$WORK/slab.vdb" --csv "$WORK/slab.vdb"
cmp -s "$WORK/slab.vdb" "$WORK/kept.vdb" && pass || fail "the volume file was changed"
finish
