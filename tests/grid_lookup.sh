#!/usr/bin/env bash
# Grid lookups (--lookup grid: the kernels look mu up in the voxel grid along each ray's
# line, trilinear or the nearest voxel, not in its knots): the lookups themselves on a NanoVDB file against the host's
# trilinear values (test_grid_device); image and --ray runs on every built-in, the .nvdb and
# other views, their statistics against the closed forms (tests/check_plane.c), which are
# the knots' and exact for these axis-aligned rays; their means against table lookups of
# other random numbers within statistics; and bad input.
#   grid_lookup.sh TRACKLAB CHECK_PLANE TEST_GRID_DEVICE VOLUME_FIXTURES
. "$(dirname "$0")/lib.sh"
check_plane=$1 grid_device=$2 fixtures=$3
cd "$WORK" || exit 1

# The cloud as OpenVDB wrote it, converted to NanoVDB by the library's own converter.
"$TRACKLAB" volumes make cloud --out cloud.vdb && "$fixtures" nanovdb cloud.vdb density cloud.nvdb &&
    "$grid_device" cloud.nvdb >device.log 2>&1 && pass ||
    fail "grid lookups on cloud.nvdb: $(tail -n 3 device.log)"

# plane_checks NAME ARGS...: a render with grid lookups whose every check_plane check passes
# (means against the closed forms, costs, variances), and the outputs saying so.
plane_checks() {
    local name=$1
    shift
    if "$TRACKLAB" render -q --lookup grid "$@" --csv "$name.csv" &&
        [ "$(csv_meta "$name.csv" lookup)" = grid ] &&
        "$check_plane" "$name.csv" >check.log 2>&1; then
        pass
    else
        fail "--lookup grid $*: $(tail -n 3 check.log 2>/dev/null)"
    fi
}
for volume in sphere cloud slab cloud.nvdb; do
    plane_checks "image-$volume" --volume "$volume" --density-scale 3 --size 8x8 --samples 20000 \
        --seed 9
done
plane_checks view-x --volume cloud --view -x --density-scale 3 --size 6x6 --samples 20000
plane_checks view-y --volume cloud --view +y --size 6x6 --samples 20000 --estimator delta
plane_checks segments --volume cloud --density-scale 3 --size 4x4 --samples 50000 \
    --majorant-grid 16 --control mean
plane_checks ray --volume cloud --ray 0.5,0.5 --size 4x4 --samples 20000
# The nearest voxel, dense and in bricks (test_grid_device checks its lookups themselves).
plane_checks nearest --volume cloud --filter nearest --density-scale 3 --size 8x8 \
    --samples 20000 --majorant-grid 8 --control mean
TRACKLAB_TEST_MAX_ALLOC=1000000 plane_checks nearest-bricks --volume cloud --filter nearest \
    --density-scale 3 --size 8x8 --samples 20000
plane_checks ray-transmittance --volume slab --ray 0.3,0.6 --transmittance 0.2 --size 4x4 \
    --samples 20000 --sampling poisson

# The same on Mesa's rusticl (llvmpipe: one lane, no fp64), where it is installed.
if RUSTICL_ENABLE=llvmpipe "$TRACKLAB" devices 2>/dev/null | grep -q "llvmpipe.*fp64 no"; then
    if RUSTICL_ENABLE=llvmpipe TRACKLAB_TEST_DEVICE=llvmpipe "$grid_device" cloud.nvdb \
        >device.log 2>&1; then
        pass
    else
        fail "grid lookups on rusticl: $(tail -n 3 device.log)"
    fi
    RUSTICL_ENABLE=llvmpipe plane_checks rusticl --device llvmpipe --volume cloud \
        --density-scale 3 --size 6x6 --samples 20000
fi

# Where the dense grid is beyond the largest allocation (a test limit in its place) and its
# bricks are not, the bricks: the sphere's 1203084 bytes dense, 344964 as bricks.
TRACKLAB_TEST_MAX_ALLOC=400000 plane_checks bricks --volume sphere --density-scale 3 \
    --size 8x8 --samples 20000

# Grid and table lookups of independent random numbers (other seeds) agree pixel by pixel:
# |z| of the difference of means within 4.5 standard errors, a two-sided tail of 7e-6 per
# pixel (under 5e-4 over the image's 64).
"$TRACKLAB" render -q --lookup grid --volume cloud --density-scale 3 --size 8x8 --samples 20000 \
    --seed 5 --csv grid.csv &&
    "$TRACKLAB" render -q --volume cloud --density-scale 3 --size 8x8 --samples 20000 --seed 6 \
        --csv table.csv &&
    python3 -c 'import csv, math, sys
def rows(path):
    return list(csv.DictReader(l for l in open(path) if l[0] != "#"))
grid, table = rows(sys.argv[1]), rows(sys.argv[2])
assert len(grid) == len(table) == 64
run = 0
for g, t in zip(grid, table):
    assert (g["ix"], g["iy"]) == (t["ix"], t["iy"])
    n = float(g["samples"])
    se = math.sqrt((float(g["variance"]) + float(t["variance"])) / n)
    if se == 0.0:
        assert g["mean"] == t["mean"] == "1", (g, t)  # rays that meet no density
        continue
    run += 1
    z = (float(g["mean"]) - float(t["mean"])) / se
    assert abs(z) <= 4.5, (g["ix"], g["iy"], g["mean"], t["mean"], z)
assert run > 20, run' grid.csv table.csv && pass || fail "grid and table lookups' means differ"

# Parts: an image and a ray with grid lookups, split by tiles and sample ranges into partial
# results and merged, give the one-piece rows and say "lookup: grid"; parts of the other
# lookup are refused. A checkpoint of grid lookups goes on, with the volume and the run's
# options given again, to the one-piece rows (resumed, and resumed as its own checkpoint);
# from its file alone it is refused (a partial holds no voxels), and so is another volume.
for medium in "--volume cloud --density-scale 3 --size 6x4 --majorant-grid 4" \
    "--volume cloud --ray 0.4,0.6 --size 6x4"; do
    # shellcheck disable=SC2086 # the medium's words
    "$TRACKLAB" render -q --lookup grid $medium --samples 3000 --seed 4 --csv one.csv ||
        fail "grid lookups in one piece: $medium"
    # shellcheck disable=SC2086 # the medium's words
    render_parts "0:6,0:2 0:6,2:4" "0:2048 2048:3000" render -q --lookup grid $medium \
        --samples 3000 --seed 4
    if "$TRACKLAB" merge -q "${parts[@]}" --csv merged.csv &&
        cmp -s <(csv_rows one.csv) <(csv_rows merged.csv) &&
        [ "$(csv_meta merged.csv lookup)" = grid ]; then
        pass
    else
        fail "grid lookups' parts merged differ from the one piece: $medium"
    fi
    # shellcheck disable=SC2086 # the medium's words
    "$TRACKLAB" render -q $medium --samples 3000 --seed 4 --tile 0:6,2:4 --sample-range 0:2048 \
        --partial "$WORK/table.tlp" || fail "a table lookups' part"
    expect_status 2 "does not belong with ${parts[0]}: another lookup (table, not grid)" -- \
        merge "${parts[0]}" "${parts[1]}" "$WORK/table.tlp" "${parts[3]}" --csv x.csv
    rm -f "$WORK/c.tlp" "$WORK/d.tlp"
    # shellcheck disable=SC2086 # the medium's words
    "$TRACKLAB" render -q --lookup grid $medium --samples 2048 --seed 4 \
        --checkpoint "$WORK/c.tlp" && cp "$WORK/c.tlp" "$WORK/d.tlp" &&
        "$TRACKLAB" render -q --lookup grid $medium --samples 3000 --seed 4 \
            --resume "$WORK/c.tlp" --csv resumed.csv &&
        "$TRACKLAB" render -q --lookup grid $medium --samples 3000 --seed 4 \
            --resume "$WORK/d.tlp" --checkpoint "$WORK/d.tlp" --csv continued.csv &&
        "$TRACKLAB" merge -q "$WORK/d.tlp" --csv checkpointed.csv &&
        cmp -s <(csv_rows one.csv) <(csv_rows checkpointed.csv) &&
        cmp -s <(csv_rows one.csv) <(csv_rows resumed.csv) &&
        cmp -s <(csv_rows one.csv) <(csv_rows continued.csv) &&
        [ "$(csv_meta resumed.csv lookup)" = grid ] && pass ||
        fail "a checkpoint of grid lookups resumed differs from the one piece: $medium"
    expect_status 2 "holds grid lookups, and a partial result holds no voxels: give --volume" -- \
        render --resume "$WORK/c.tlp" --csv x.csv
    # shellcheck disable=SC2086 # the medium's words
    expect_status 2 "belongs to another run: another" -- \
        render --lookup grid $medium --density-scale 2.5 --samples 3000 --seed 4 \
        --resume "$WORK/c.tlp" --csv x.csv
done

# Bad input: a grid beyond the device's largest allocation dense and as bricks, the
# option without a volume, an unknown word, and --resume (which takes the run from its
# file, or with --volume would continue a part of table lookups with grid lookups).
TRACKLAB_TEST_MAX_ALLOC=1000 expect_status 2 "the volume's 64x64x64 voxels need 1203084 bytes \
on the device dense and 646020 as 8^3 bricks, beyond the largest allocation" \
    -- render --volume cloud --size 4x4 --samples 1000 --lookup grid --csv x.csv --exr x.exr
TRACKLAB_TEST_MAX_ALLOC=1000 expect_status 2 "(1000 bytes): give --lookup table" -- \
    render --volume cloud --ray 0.5,0.5 --size 4x4 --samples 1000 --lookup grid --csv x.csv
# More bricks than the index's floats number exactly (2^24, lowered by the test hook): refused
# as bad input before anything runs, with the count.
TRACKLAB_TEST_MAX_ALLOC=1000000 TRACKLAB_TEST_MAX_BRICKS=100 expect_status 2 "the volume's \
64x64x64 voxels fill 314 bricks of 8^3, beyond the largest allocation of device [0]" -- \
    render --volume cloud --size 4x4 --samples 1000 --lookup grid --csv x.csv --exr x.exr
TRACKLAB_TEST_MAX_ALLOC=1000000 TRACKLAB_TEST_MAX_BRICKS=100 expect_status 2 "more than the \
100 the bricks' index numbers: give --lookup table" -- \
    render --volume cloud --ray 0.5,0.5 --size 4x4 --samples 1000 --lookup grid --csv x.csv
expect_status 2 "--lookup is an option of a volume's medium: give --volume" -- \
    render --profile bump --lookup grid --csv x.csv
expect_status 2 "--lookup 'trilinear' must be one of table, grid" -- \
    render --volume cloud --lookup trilinear --csv x.csv
expect_status 2 "takes the run from the file: drop --lookup" -- \
    render --resume "$WORK/none.tlp" --lookup grid --csv x.csv
# With --volume a resume builds the run from the options: a part of table lookups would go
# on with grid lookups (refused before the devices are named: one line, even without -q).
"$TRACKLAB" render -q --volume cloud --ray 0.5,0.5 --samples 2048 --partial "$WORK/part.tlp"
expect_status 2 "belongs to another run: another lookup (table, not grid)" -- \
    render --volume cloud --ray 0.5,0.5 --samples 4096 --lookup grid --resume "$WORK/part.tlp" \
    --csv x.csv
finish
