#!/usr/bin/env bash
# Image runs (render --volume without --ray: one ray per pixel of the view): every estimator
# on a built-in cloud agrees, pixel by pixel, with its closed forms or, without them, with the
# ray's exact transmittance (tests/check_plane.c), on one cell and on a majorant grid, whose
# segment crossings are held to their prediction too (the reference columns themselves are
# checked against an independent reference by volume_image_reference.py); the view part of
# the EXR is the measured transmittance; and the options' bad input.
#   volume_image.sh TRACKLAB CHECK_PLANE
. "$(dirname "$0")/lib.sh"
check_plane=$1
cd "$WORK" || exit 1

for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    if "$TRACKLAB" render -q --estimator "$estimator" --volume cloud --density-scale 3 \
        --size 8x8 --samples 20000 --seed 9 --csv image.csv &&
        [ "$(csv_meta image.csv medium)" = image ] && [ "$(csv_rows image.csv | wc -l)" -eq 65 ] &&
        "$check_plane" image.csv >check.log 2>&1 && grep -q '; [1-9][0-9]* exact$' check.log; then
        pass
    else
        fail "$estimator on the cloud's image: $(tail -n 3 check.log 2>/dev/null)"
    fi
done

# On a majorant grid the walks through its segments too: every ray's measured crossings
# against the predicted ones (check_plane), and the run's total in its JSON summary.
for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    if "$TRACKLAB" render -q --estimator "$estimator" --volume cloud --density-scale 3 \
        --size 8x8 --samples 20000 --seed 9 --majorant-grid 8 --csv grid.csv --json grid.json &&
        "$check_plane" grid.csv >check.log 2>&1 &&
        grep -q '; [1-9][0-9]* crossings (largest' check.log &&
        python3 -c 'import csv, json, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[0] != "#"))
total = sum(float(r["crossings"]) * int(r["samples"]) for r in rows)
assert total > 0 and json.load(open(sys.argv[2]))["crossings"] == round(total), total
' grid.csv grid.json; then
        pass
    else
        fail "$estimator on the cloud's image on a majorant grid: $(tail -n 3 check.log 2>/dev/null)"
    fi
done

# The rays that meet no density run nothing: their cost is 0 and every value 1.
"$TRACKLAB" render -q --volume sphere --size 10x10 --samples 1024 --csv sphere.csv
python3 -c 'import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[0] != "#"))
empty = [r for r in rows if float(r["depth"]) == 0.0]
assert empty and all(r["mean"] == "1" and r["cost"] == "0" and r["variance"] == "0"
                     for r in empty), "an empty ray was run"
assert len(empty) == int(sys.argv[2]), (len(empty), sys.argv[2])
assert all(float(r["cost"]) > 0 for r in rows if float(r["depth"]) > 0.0)' \
    sphere.csv "$(csv_meta sphere.csv empty_rays)" && pass || fail "the sphere's empty rays"

# The bare PNG maps of an image: one pixel per ray.
"$TRACKLAB" render -q --volume cloud --size 7x5 --samples 1024 --png maps --csv maps.csv &&
    python3 -c 'import struct, sys
for path in sys.argv[1:]:
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (7, 5), path
' maps.mean.png maps.log10_variance.png && pass || fail "the PNG maps of an image"

# Without --control the control is the volume's mean; none gives ratio tracking.
"$TRACKLAB" render -q --volume cloud --size 4x4 --samples 1024 --control none --csv none.csv
[ "$(csv_meta none.csv mu_c)" = 0 ] && csv_meta none.csv image_choice | grep -q "control none" &&
    pass || fail "--control none: mu_c $(csv_meta none.csv mu_c)"

# Majorant grids: each ray tracked through its segments of the grid's cells (pbrt-v4's DDA),
# every segment with its own majorant and control. The means against T and the closed
# forms, the costs against sum_i mubar_i |segment i| (check_plane), and the sample variances
# of many samples against the closed forms summed over the segments, within 5 sd (predicted
# by the closed forms, or by the sample's fourth moment where they have none).
for case in "rrt --majorant-grid 16 --control mean" "rrt --majorant-grid 8 --control none" \
    "rrt --majorant-grid 32 --control min --sampling poisson" "delta --majorant-grid 16" \
    "weighted-delta --majorant-grid 16 --control mean" \
    "weighted-delta --majorant-grid 16 --control mid --majorant-scale 0.7" \
    "next-flight --majorant-grid 16 --control mean" \
    "next-flight --majorant-grid 8 --control none --majorant-scale 0.8" \
    "power-series --majorant-grid 16 --control mean" \
    "power-series --majorant-grid 32 --control min --majorant-scale 0.8" \
    "ray-marching --majorant-grid 16" "jackknife --majorant-grid 32 --steps 2" \
    "unbiased-ray-marching --majorant-grid 32 --steps 2" \
    "unbiased-ray-marching --majorant-grid 16 --steps 1 --p-z 0.3"; do
    # shellcheck disable=SC2086 # the case's words
    if "$TRACKLAB" render -q --estimator $case --volume cloud --density-scale 3 --size 4x4 \
        --samples 200000 --seed 3 --csv grid.csv && "$check_plane" grid.csv >check.log 2>&1 &&
        python3 -c 'import csv, math, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if l[0] != "#")
        if float(r["depth"]) > 0.0]
assert rows, "no ray met density"
for r in rows:
    var, ref, relsd = (float(r[k]) for k in ("variance", "ref_variance", "ref_relsd_variance"))
    if math.isnan(ref):
        continue  # no closed-form variance
    relsd = relsd if math.isfinite(relsd) else float(r["relsd_variance"])
    assert relsd < 0.1 and abs(var - ref) <= 5 * relsd * ref, (r["ix"], r["iy"], var, ref, relsd)
' grid.csv; then
        pass
    else
        fail "$case: $(tail -n 3 check.log)"
    fi
done

# A pinhole camera, the filters in turn by estimator (along its fanning rays trilinear mu
# is cubic between voxel-centre planes, nearest voxels a step): every estimator's image against
# its closed forms or T; rays that miss the volume are empty.
turn=0
for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    filter=$([ $((turn++ % 2)) -eq 0 ] && echo trilinear || echo nearest)
    if "$TRACKLAB" render -q --estimator "$estimator" --volume cloud --density-scale 3 \
        --camera 2.2,0.9,1.6:0.5,0.5,0.5:35 --filter "$filter" --size 6x6 --samples 20000 \
        --seed 9 --csv camera.csv && "$check_plane" camera.csv >check.log 2>&1 &&
        grep -q '; [1-9][0-9]* exact$' check.log &&
        [ "$(csv_meta camera.csv profile | cut -d, -f1-6)" = \
            "cloud camera 2.2,0.9,1.6:0.5,0.5,0.5:35, image 6x6" ]; then
        pass
    else
        fail "$estimator through the camera ($filter): $(tail -n 3 check.log 2>/dev/null)"
    fi
done
expect_status 2 "--camera is an option of a volume's medium: give --volume" -- \
    render --profile bump --camera 2,0.5,0.5:0.5,0.5,0.5:30 --csv x.csv

for bad in "--camera 1,2:0,0,0:30|--camera '1,2:0,0,0:30' must be EYE:TARGET:FOV" \
    "--camera 2,0.5,0.5:0.5,0.5,0.5:180|the angle 180 must lie between 0 and 180 degrees" \
    "--camera 1,1,1:1,1,1:30|the eye is the point it looks at" \
    "--camera 2,0.5,0.5:0.5,0.5,0.5:30 --view +x|--camera and --view both choose the view" \
    "--majorant-grid 1000|give 1 to 65 cells per axis" \
    "--majorant-grid 4 --estimator delta --majorant-scale 0.5|needs majorants that bound mu" \
    "--control mean --estimator delta|delta takes no control (mu_c): drop --control" \
    "--majorant-grid 0|--majorant-grid" \
    "--majorant-scale 0|--majorant-scale 0 must lie in (0, 1e6]" \
    "--control max|--control" \
    "--mubar 1:2|an image run fixes every parameter on every pixel" \
    "--steps 0.5 --estimator ray-marching|ray-marching's steps 0.5 is out of its range" \
    "--transmittance 0.5|--transmittance is not available for an image run"; do
    # shellcheck disable=SC2086 # the options' words
    expect_status 2 "${bad#*|}" -- render --volume cloud --size 4x4 ${bad%%|*} --csv x.csv
done
expect_status 2 "--majorant-grid is an option of a volume's medium: give --volume" -- \
    render --profile bump --majorant-grid 1 --csv x.csv
finish
