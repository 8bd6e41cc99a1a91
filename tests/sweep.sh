#!/usr/bin/env bash
# tracklab sweep: the table of estimators x majorant grids x controls on a volume's image.
# Each row's image error and lookups against the closed forms' within 5 of their predicted
# sd (error_z, lookups_z), its crossings of majorant segments (none on one cell, RRT's the
# expected ones), with grid lookups too, and through a camera (cubic rays); one best row per
# estimator (the first of equal ones), the Markdown table, and bad input.
#   sweep.sh TRACKLAB
. "$(dirname "$0")/lib.sh"
cd "$WORK" || exit 1

if "$TRACKLAB" sweep -q --volume cloud --density-scale 3 --size 8x8 --samples 4096 \
    --majorant-grid 1,4 --control mean,none --estimators rrt,delta,ray-marching \
    --csv sweep.csv --out sweep.md && python3 -c 'import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cases = [(r["estimator"], r["majorant_grid"], r["control"]) for r in rows]
want = [("rrt", "1", "mean"), ("rrt", "1", "none"), ("rrt", "4", "mean"), ("rrt", "4", "none"),
        ("delta", "1", "-"), ("delta", "4", "-"), ("ray-marching", "1", "-"),
        ("ray-marching", "4", "-")]
assert cases == want, cases
for r in rows:
    z = float(r["error_z"])
    assert math.isfinite(z) and abs(z) < 5, (r["estimator"], r["majorant_grid"], z)
    assert int(r["rays"]) == 64 and 0 < int(r["empty_rays"]) < 64, r
    assert abs(float(r["lookups_z"])) < 5, (r["estimator"], r["majorant_grid"], r["lookups_z"])
    # One cell: no segments to cross. RRT crosses every segment of its ray once a sample,
    # so its mean is the expected one to rounding; check_plane tests the others ray by ray.
    crossings, expected = float(r["crossings"]), float(r["ref_crossings"])
    if r["majorant_grid"] == "1":
        assert crossings == 0 and expected == 0, r
    else:
        assert expected > 0 and crossings > 0, r
    if r["estimator"] == "rrt":
        assert abs(crossings - expected) <= 1e-12 * expected, r
for name in ("rrt", "delta", "ray-marching"):
    assert sum(int(r["best"]) for r in rows if r["estimator"] == name) == 1, name
' sweep.csv && [ "$(grep -c '^| rrt |' sweep.md)" -eq 4 ]; then
    pass
else
    fail "the sweep's table: $(cat sweep.csv 2>/dev/null)"
fi
# A pinhole camera's image of trilinear rays (cubic tables): its rows keep to their closed
# forms as the view's do.
if "$TRACKLAB" sweep -q --volume cloud --density-scale 3 --camera 2.2,0.9,1.6:0.5,0.5,0.5:35 \
    --size 6x6 --samples 4096 --majorant-grid 1,4 --control mean --estimators rrt,delta \
    --csv camera.csv && python3 -c 'import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [(r["estimator"], r["majorant_grid"]) for r in rows] == [
    ("rrt", "1"), ("rrt", "4"), ("delta", "1"), ("delta", "4")], rows
for r in rows:
    assert int(r["rays"]) == 36 and 0 < int(r["empty_rays"]) < 36, r
    for z in ("error_z", "lookups_z"):
        assert math.isfinite(float(r[z])) and abs(float(r[z])) < 5, (r["estimator"], z, r[z])
' camera.csv; then
    pass
else
    fail "a camera's sweep: $(cat camera.csv 2>/dev/null)"
fi

# Equal rows (the cloud's minorant is 0, so control min is none): one best, the first.
if "$TRACKLAB" sweep -q --volume cloud --density-scale 3 --size 4x4 --samples 1024 \
    --majorant-grid 1 --control none,min --estimators weighted-delta --csv tie.csv &&
    [ "$(csv_columns tie.csv control best | tr '\n' ' ')" = "none 1 min 0 " ] &&
    [ "$(csv_columns tie.csv error | sort -u | wc -l)" -eq 1 ]; then
    pass
else
    fail "equal rows: $(cat tie.csv 2>/dev/null)"
fi

# Grid lookups (trilinear in the voxels): the same rows, each within the statistics of the
# closed forms, and the title says so.
if "$TRACKLAB" sweep -q --volume cloud --density-scale 3 --size 8x8 --samples 4096 \
    --majorant-grid 1,4 --control mean --estimators rrt,delta --lookup grid --csv grid.csv \
    --out grid.md && python3 -c 'import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [(r["estimator"], r["majorant_grid"]) for r in rows] == [
    ("rrt", "1"), ("rrt", "4"), ("delta", "1"), ("delta", "4")], rows
for r in rows:
    assert abs(float(r["error_z"])) < 5 and abs(float(r["lookups_z"])) < 5, r
' grid.csv && head -n 1 grid.md | grep -q ', grid lookups$'; then
    pass
else
    fail "a sweep with grid lookups: $(cat grid.csv grid.md 2>/dev/null)"
fi

expect_status 2 "sweep needs --volume" -- sweep --csv x.csv
expect_status 2 "--majorant-grid 1,,4: give up to 16 cell counts" -- \
    sweep --volume cloud --majorant-grid 1,,4 --csv x.csv
expect_status 2 "--control" -- sweep --volume cloud --control max --csv x.csv
expect_status 2 "--out x.csv" -- sweep --volume cloud --out x.csv
expect_status 2 "--lookup 'cubic' must be one of table, grid" -- \
    sweep --volume cloud --lookup cubic --csv x.csv
finish
