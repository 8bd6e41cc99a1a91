#!/usr/bin/env bash
# tracklab advise on volumes: one ray (--ray, a profile; --verify as for profiles) and the
# image of a view (its rays' errors and costs summed; --verify renders the image). A given
# cost model keeps it off the device; the optimum of the summed closed forms is at least as
# efficient as any fixed choice, of parameters or of majorant grid and control, and a ray's
# advice on one global majorant is the advice for the same ray exported as a CSV profile.
# The segment walk's cost decides the grid: at 1 ns a crossing and a placement RRT takes a
# grid with a control, at 0.1 ms one global majorant; the prediction prices crossings and
# placements apart, as --cost-model's third and fourth terms say. --cost-model overrides the cache: nothing is calibrated or
# kept (tests/advise.sh tests the calibration on volumes).
#   advise_volume.sh TRACKLAB
. "$(dirname "$0")/lib.sh"
cd "$WORK" || exit 1
export XDG_CACHE_HOME="$WORK/cache" # never the user's cost models
# Calibrations time their workloads once at an eighth of the samples (a test hook): what
# is checked is what they time and keep, not how near their terms come.
export TRACKLAB_TEST_QUICK_CALIBRATION=1
model=(--cost-model 10,2 --estimators rrt,delta)

if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 "${model[@]}" --json image.json &&
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
assert d["profile"] == "cloud view +z, image 4x4 (12 rays meet density, 4 miss it)", d["profile"]
names = sorted(e["estimator"] for e in d["estimators"])
assert names == ["delta", "rrt"], names' image.json; then
    pass
else
    fail "advise on an image: $(head -c 400 image.json)"
fi
# The free optimum against fixed parameters, on the same summed closed forms.
best=$(python3 -c 'import json, sys
print([e for e in json.load(open(sys.argv[1]))["estimators"] if e["estimator"] == "rrt"][0]["efficiency"])' image.json)
for fixed in "--mubar 20 --mu-c 1" "--mubar 5 --mu-c 0.2" "--mubar 50 --mu-c 0.1"; do
    # shellcheck disable=SC2086 # the fixed parameters' words
    "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2 \
        --estimators rrt $fixed --json fixed.json
    python3 -c 'import json, sys
e = json.load(open(sys.argv[1]))["estimators"][0]["efficiency"]
assert float(sys.argv[2]) >= e * (1 - 1e-9), (sys.argv[2], e)' fixed.json "$best" &&
        pass || fail "the image's optimum $best is less efficient than $fixed: $(cat fixed.json)"
done

# The search over majorant grids, controls and scales: with 1 ns per segment crossing and
# placement RRT's best on the cloud's image is a grid with a control, at least as efficient
# as every fixed grid and control (each with its scale searched), and as efficient as its
# own choice fixed.
grid_model=(--volume cloud --density-scale 4 --size 4x4 --cost-model 10,2,1,1 --estimators rrt)
"$TRACKLAB" advise -q "${grid_model[@]}" --json grids.json >/dev/null
read -r best cells control < <(python3 -c 'import json, sys
e = json.load(open(sys.argv[1]))["estimators"][0]
p = e["parameters"]
print(e["efficiency"], p["majorant_grid"], p["control"])' grids.json)
if [ "${cells:-1}" -gt 1 ] && [ "$control" != none ] && [ "$control" != constant ]; then
    pass
else
    fail "RRT's grid at 1 ns per segment crossing and placement: $(cat grids.json)"
fi
for fixed in "1 none" "1 mean" "1 mid" "1 min" "4 none" "4 mean" "4 mid" "4 min" "16 none" \
    "16 mean" "16 mid" "16 min" "64 none" "64 mean" "64 mid" "64 min" "$cells $control"; do
    read -r n k <<<"$fixed"
    "$TRACKLAB" advise -q "${grid_model[@]}" --majorant-grid "$n" --control "$k" \
        --json fixed.json >/dev/null
    python3 -c 'import json, sys
e = json.load(open(sys.argv[1]))["estimators"][0]
p, best = e["parameters"], float(sys.argv[2])
assert (p["majorant_grid"], p["control"]) == (int(sys.argv[3]), sys.argv[4]), p
assert best >= e["efficiency"] * (1 - 1e-9), (best, e["efficiency"])
if sys.argv[5] == "chosen":
    assert e["efficiency"] >= best * (1 - 1e-9), (best, e["efficiency"])' fixed.json "$best" \
        "$n" "$k" "$([ "$fixed" = "$cells $control" ] && echo chosen)" &&
        pass || fail "grid $n, control $k beats the search's $best: $(cat fixed.json)"
done
# A walk step dearer than any lookup: one global majorant for both estimators.
"$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 \
    --cost-model 10,2,100000,100000 --estimators rrt,delta --json dear.json >/dev/null
python3 -c 'import json, sys
for e in json.load(open(sys.argv[1]))["estimators"]:
    assert e["parameters"]["majorant_grid"] == 1 and e["segment_steps"] == 0, e
    assert e["crossings"] == 0 and e["placements"] == 0, e' dear.json &&
    pass || fail "a dear segment walk still chose a grid: $(cat dear.json)"
# The prediction on a grid: c0 per ray + c1 lookups + c2 crossings + c3 placements, the
# terms as given, at two prices of a placement, in the JSON and the CSV.
for c3 in 1 50; do
    "$TRACKLAB" advise -q "${grid_model[@]/10,2,1,1/10,2,1,$c3}" --majorant-grid 16 \
        --json "terms$c3.json" --csv "terms$c3.csv" >/dev/null
done
if python3 - terms1.json terms1.csv terms50.json terms50.csv <<'EOF'
import csv, json, re, sys
def read(j, c):
    d = json.load(open(j))
    rows = list(csv.DictReader(l for l in open(c) if not l.startswith("#")))
    return d, d["estimators"][0], rows[0]
# the terms as the option parses them: 1e-9 x the nanoseconds
for (d, e, row), c3 in ((read(*sys.argv[1:3]), 1e-9 * 1), (read(*sys.argv[3:5]), 1e-9 * 50)):
    rays = int(re.search(r"\((\d+) rays meet density", d["profile"]).group(1))
    m = e["cost_model"]
    assert [m["seconds_per_sample"], m["seconds_per_lookup"], m["seconds_per_crossing"],
            m["seconds_per_placement"]] == [10e-9, 2e-9, 1e-9, c3], m
    assert e["crossings"] > 0 and e["placements"] > 0, e
    assert abs(e["crossings"] + e["placements"] - e["segment_steps"]) <= 1e-9 * e["segment_steps"]
    predicted = 10e-9 * rays + 2e-9 * e["lookups"] + 1e-9 * e["crossings"] + c3 * e["placements"]
    assert abs(predicted / e["seconds_per_sample"] - 1) < 1e-9, (predicted, e)
    for name in ("crossings", "placements"):
        assert float(row[name]) == e[name], (name, row)
    assert float(row["cost_per_crossing"]) == 1e-9 and float(row["cost_per_placement"]) == c3, row
EOF
then pass; else fail "the walk's two terms in the prediction: $(cat terms1.json terms50.json)"; fi

# One ray on one global majorant: the same advice as its exported profile.
"$TRACKLAB" profile --volume slab --view -y --ray 0.5,0.45 --density-scale 2 --out ray.csv -q
"$TRACKLAB" advise -q --volume slab --view -y --ray 0.5,0.45 --density-scale 2 "${model[@]}" \
    --majorant-grid 1 --csv a.csv
"$TRACKLAB" advise -q --profile ray.csv --transmittance none "${model[@]}" --csv b.csv
if [ -s a.csv ] && cmp -s <(grep -v '^#' a.csv | cut -d, -f1-8) <(grep -v '^#' b.csv | cut -d, -f1-8); then
    pass
else
    fail "a ray's advice differs from its profile's: $(head -3 a.csv b.csv)"
fi

# --verify on a ray of a built-in volume, held as tests/advise.sh holds profiles
# (tests/advise_verified.py); RRT and delta on their grids, the others on one majorant.
if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --ray 0.5,0.5 --cost-model 10,2,1,1 \
    --estimators rrt,weighted-delta,next-flight,delta,ray-marching,jackknife --budget 65536 \
    --verify --json verify.json >verify.txt 2>err.txt &&
    python3 "$(dirname "$0")/advise_verified.py" verify.json
then
    pass
else
    fail "verify on a cloud ray: $(cat err.txt verify.txt)"
fi

# --verify on an image: the recommendation rendered on every ray (RRT on the grid, control
# and scale it chose, delta on a grid fixed here), the figures summed as the prediction
# sums them.
if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2,1,1 \
    --estimators rrt,ray-marching --budget 65536 --verify --json image_verify.json \
    >image_verify.txt 2>err.txt &&
    "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2,1,1 \
        --estimators delta --majorant-grid 8 --budget 65536 --verify --json delta_verify.json \
        >>image_verify.txt 2>>err.txt &&
    python3 "$(dirname "$0")/advise_verified.py" image_verify.json 2 &&
    python3 "$(dirname "$0")/advise_verified.py" delta_verify.json 1 &&
    grep -q "image 4x4 (12 rays meet density, 4 miss it)" image_verify.txt &&
    grep -q "ns/sample and ratio: the device.s busy time (its launches) per sample" image_verify.txt &&
    python3 -c 'import json, sys
rrt = [e for e in json.load(open(sys.argv[1]))["estimators"] if e["estimator"] == "rrt"][0]
delta = json.load(open(sys.argv[2]))["estimators"][0]
assert rrt["parameters"]["majorant_grid"] > 1 and rrt["verify"]["statistical"], rrt
v = rrt["verify"]
assert abs(v["seconds_ratio"] * rrt["seconds_per_sample"] / v["seconds_per_sample"] - 1) < 1e-9, v
# The ratio is the device'"'"'s busy time, within the wall clock'"'"'s, which is printed beside.
assert v["seconds"] <= v["wall_seconds"], v
assert abs(v["wall_seconds_ratio"] * rrt["seconds_per_sample"] * v["samples"] / v["wall_seconds"]
           - 1) < 1e-9, v
assert rrt["cost_model"]["source"] == "--cost-model" and "medium" not in rrt["cost_model"], rrt
assert delta["parameters"]["majorant_grid"] == 8, delta
assert delta["parameters"]["majorant_scale"] == 1, delta' image_verify.json delta_verify.json
then
    pass
else
    fail "verify on a cloud image: $(cat err.txt image_verify.txt)"
fi
expect_status 2 "at most 1024 rays (32x32)" -- advise --volume cloud --size 64x64 --cost-model 10,2
# The grid's options: one value each, within what the volume allows, and not beside the
# parameter they set.
bad=(advise --volume cloud --size 2x2 --cost-model 10,2,1 --estimators rrt,delta --json o.json)
expect_status 2 "--majorant-grid '0' must be a whole number from 1" -- "${bad[@]}" --majorant-grid 0
expect_status 2 "--majorant-grid '2,4' must be a whole number" -- "${bad[@]}" --majorant-grid 2,4
expect_status 2 "--majorant-grid 66: give 1 to 65 cells per axis" -- "${bad[@]}" --majorant-grid 66
expect_status 2 "--control 'average' must be one of none, mean, mid, min" -- \
    "${bad[@]}" --control average
expect_status 2 "--majorant-scale 0 must lie in (0, 1e6]" -- "${bad[@]}" --majorant-scale 0
expect_status 2 "--majorant-scale 'big': 'big' is not a number" -- "${bad[@]}" --majorant-scale big
expect_status 2 "--mubar and --majorant-scale both set mubar: give one of them" -- \
    "${bad[@]}" --mubar 20 --majorant-scale 2
expect_status 2 "--mu-c and --control both set mu_c: give one of them" -- \
    "${bad[@]}" --mu-c 1 --control min
expect_status 2 "which --mubar or --mu-c fixes for rrt, delta: drop one of them" -- \
    "${bad[@]}" --mubar 20 --majorant-grid 8
expect_status 2 "delta on majorant segments needs majorants that bound mu: give --majorant-scale 1" \
    -- "${bad[@]}" --majorant-grid 8 --majorant-scale 0.5
expect_status 2 "no estimator of --estimators takes a control (mu_c), which --control sets" -- \
    advise --volume cloud --size 2x2 --cost-model 10,2,1 --estimators delta --control mean
expect_status 2 "and optionally per segment crossing and per placement, as '5,2', '5,2,1' or \
'5,2,1,4'" -- "${bad[@]}" --cost-model 10,2,1,1,1
expect_status 2 "per segment crossing and placement >= 0" -- "${bad[@]}" --cost-model 10,2,-1
expect_status 2 "per segment crossing and placement >= 0" -- "${bad[@]}" --cost-model 10,2,1,-1
expect_status 2 "--cost-model 'x': 'x' is not a number" -- "${bad[@]}" --cost-model 10,2,1,x
expect_status 2 "--majorant-grid is an option of a volume's medium" -- \
    advise --profile bump --cost-model 10,2,1 --majorant-grid 4
expect_status 2 "none of the estimators has closed forms for an image" -- \
    advise --volume cloud --size 4x4 --cost-model 10,2 --estimators unbiased-ray-marching
# Every run above gave --cost-model: none calibrated or kept a model.
if [ ! -e "$XDG_CACHE_HOME/tracklab/cost-models.tsv" ]; then
    pass
else
    fail "--cost-model runs kept: $(cat "$XDG_CACHE_HOME/tracklab/cost-models.tsv")"
fi
# Ray marching and the jackknife have no majorant of their own (their strata lie in the
# majorant's depth, which every S scales alike): their S is 1, on one cell and on a grid.
for grid in 1 8; do
    if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2,1,1 \
        --estimators ray-marching,jackknife --majorant-grid "$grid" --json scale.json 2>err.txt &&
        python3 -c 'import json, sys
for e in json.load(open(sys.argv[1]))["estimators"]:
    p = e["parameters"]
    assert p["majorant_scale"] == 1 and p["majorant_grid"] == int(sys.argv[2]), e' \
            scale.json "$grid"
    then pass; else fail "S of the estimators without a majorant, grid $grid: $(cat err.txt)"; fi
done

# The nearest-voxel filter reaches advise's rays: the advice is for the step function's ray.
"$TRACKLAB" advise -q --volume cloud --filter nearest --ray 0.4,0.6 "${model[@]}" --json nearest.json &&
    python3 -c 'import json, math, sys
d = json.load(open(sys.argv[1]))
assert d["profile"].endswith(" filter nearest"), d["profile"]
assert all(math.isfinite(e["efficiency"]) for e in d["estimators"]), d' nearest.json &&
    pass || fail "advise with --filter nearest: $(head -c 400 nearest.json)"

# A camera's image: its rays differ in length, so every estimator takes its majorants from a
# grid's cells, one cell included (scale and control searched there as on finer grids).
# Fixed at one cell, the advice's summed variance and lookups are the closed forms of the
# same render's rays; free, it is at least as efficient as that; --verify renders it, and
# --mubar, which would give every ray one constant, is refused.
# camera_advice FILTER: for the nearest voxel's steps and for trilinear rays (cubic tables).
camera_advice() {
    local filter=$1
    camera=(--volume cloud --density-scale 4 --camera 0.5,0.5,-1.2:0.5,0.5,0.5:50
        --filter "$filter" --size 4x4)
    if "$TRACKLAB" advise -q "${camera[@]}" --cost-model 10,2,1,1 --estimators rrt \
        --majorant-grid 1 --majorant-scale 2 --control mean --json camera_fixed.json >/dev/null &&
        "$TRACKLAB" render -q "${camera[@]}" --majorant-grid 1 --majorant-scale 2 --control mean \
            --samples 1024 --csv camera.csv &&
        "$TRACKLAB" advise -q "${camera[@]}" --cost-model 10,2,1,1 --estimators rrt,delta \
            --json camera_free.json >/dev/null &&
        python3 -c 'import csv, json, sys
fixed = json.load(open(sys.argv[1]))["estimators"][0]
rows = [r for r in csv.DictReader(l for l in open(sys.argv[2]) if l[0] != "#")
        if float(r["depth"]) > 0]
variance = sum(float(r["ref_variance"]) for r in rows)
lookups = sum(float(r["ref_cost"]) for r in rows)
assert abs(fixed["variance"] - variance) <= 1e-9 * variance, (fixed["variance"], variance)
assert abs(fixed["lookups"] - lookups) <= 1e-9 * lookups, (fixed["lookups"], lookups)
p = fixed["parameters"]
assert (p["majorant_grid"], p["majorant_scale"], p["control"]) == (1, 2, "mean"), p
free = {e["estimator"]: e for e in json.load(open(sys.argv[3]))["estimators"]}
assert free["rrt"]["efficiency"] >= fixed["efficiency"] * (1 - 1e-9), (free["rrt"], fixed)
for e in free.values():
    assert e["parameters"]["majorant_grid"] >= 1 and "majorant_scale" in e["parameters"], e
' camera_fixed.json camera.csv camera_free.json; then
        pass
    else
        fail "advise on a camera's image ($filter): $(head -c 600 camera_free.json)"
    fi
}
camera_advice trilinear
camera_advice nearest # and its camera for the checks below
if "$TRACKLAB" advise -q "${camera[@]}" --cost-model 10,2,1,1 --estimators rrt,delta \
    --budget 65536 --verify --json camera_verify.json >/dev/null 2>err.txt &&
    python3 "$(dirname "$0")/advise_verified.py" camera_verify.json 2; then
    pass
else
    fail "--verify on a camera's image: $(cat err.txt)"
fi
expect_status 2 "--camera: a camera's rays differ in length, so each takes mubar and mu_c" -- \
    advise "${camera[@]}" --cost-model 10,2 --estimators rrt --mubar 3
finish
