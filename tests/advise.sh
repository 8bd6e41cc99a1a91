#!/usr/bin/env bash
# tracklab advise: bad input (exit 2, one line, nothing written), the budget refusals with
# the smallest budget that works, the outputs (table, JSON with the estimators' parameter
# names, CSV), the cost-model cache (a line per medium kind, profile and volume; the lines of
# older builds, and a volume's line without the placements' term, of which only that term is
# calibrated), a volume's calibration (what it timed, and its model in the prediction),
# a known optimum (RRT at fixed mubar: mu_c = the mean of mu), and --verify:
# measured against predicted within the statistical errors.
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-python3}
HERE=$(cd "$(dirname "$0")" && pwd)
export XDG_CACHE_HOME="$WORK/cache" # never the user's cost models
# Calibrations time their workloads once at an eighth of the samples (a test hook): what
# is checked is what they time and keep, not how near their terms come.
export TRACKLAB_TEST_QUICK_CALIBRATION=1

cheap="--cost-model 5,1 --estimators rrt,delta"
a="advise --profile bump $cheap --json out.json --csv out.csv"
expect_status 2 "advise needs --profile" -- advise --json out.json
expect_status 2 "unknown profile 'bumpy'" -- advise --profile bumpy --json out.json
expect_status 2 "--budget 100 is too small to measure anything" -- $a --budget 100
expect_status 2 "give --budget 1024 or more" -- $a --budget 1000
expect_status 2 "--budget '0s': give a positive number of seconds" -- $a --budget 0s
expect_status 2 "--budget 'abc' must be a whole number" -- $a --budget abc
expect_status 2 "advise searches the parameters; give one value to fix mubar" -- $a --mubar 1:2
expect_status 2 "no estimator of --estimators takes --steps" -- $a --steps 4
expect_status 2 "rrt's mubar must be above 0" -- $a --mubar=-1
expect_status 2 "--cost-model '5': give nanoseconds per sample and per lookup" -- \
    advise --profile bump --cost-model 5 --json out.json
expect_status 2 "--cost-model '5,0': nanoseconds per sample must be >= 0, per lookup > 0" -- \
    advise --profile bump --cost-model 5,0 --json out.json
expect_status 2 "--cost-model '5,2,': give nanoseconds per sample and per lookup" -- \
    advise --profile bump --cost-model 5,2, --json out.json
expect_status 2 "--cost-model '5,2,1,': give nanoseconds per sample and per lookup" -- \
    advise --profile bump --cost-model 5,2,1, --json out.json
expect_status 2 "--estimators: unknown estimator 'rrrt'" -- $a --estimators rrrt
expect_status 2 "--exr is not an option of 'tracklab advise'" -- $a --exr out.exr
expect_status 2 "directory does not exist" -- $a --csv missing/out.csv

cd "$WORK"
# A budget in seconds that gives an estimator less than a chunk: refused with the smallest
# that works, and that one works.
expect_status 2 "is too small to measure anything" -- $a --budget 1e-6s
smallest=$(sed -n 's/.*give --budget \([0-9.e+-]*s\) or more.*/\1/p' "$WORK/stderr")
if [ -n "$smallest" ] && "$TRACKLAB" $a --budget "$smallest" -q >/dev/null 2>"$WORK/err" &&
    ("$TRACKLAB" advise --profile bump $cheap --budget "$smallest" --json - -q \
        2>/dev/null | "$PYTHON" -c '
import json, sys
d = json.load(sys.stdin)
assert all(e["samples"] >= 1024 for e in d["estimators"]), d')
then pass; else fail "the smallest budget '$smallest' does not work: $(cat "$WORK/err")"; fi
rm -f out.json out.csv

# The outputs: one entry per estimator, parameters named as 'tracklab estimators' names them.
"$TRACKLAB" estimators >estimators.txt
if "$TRACKLAB" advise --profile spike --transmittance 0.05 --cost-model 5,1 \
    --estimators rrt,delta,weighted-delta,next-flight,power-series,ray-marching \
    --json advice.json --csv advice.csv >table.txt 2>err.txt; then pass; else fail "advise: $(cat err.txt)"; fi
if "$PYTHON" - advice.json advice.csv estimators.txt table.txt <<'EOF'; then pass; else fail "advise outputs"; fi
import csv, json, sys
d = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#")))
listing = open(sys.argv[3]).read()
table = open(sys.argv[4]).read()
est = d["estimators"]
assert len(est) == 6 and len(rows) == 6, (len(est), len(rows))
eff = [e["efficiency"] for e in est]
assert eff == sorted(eff, reverse=True), eff
assert est[0]["relative_efficiency"] == 1
for e, r in zip(est, rows):
    assert r["estimator"] == e["estimator"]
    line = next(l for l in listing.splitlines() if l.startswith(e["estimator"] + " "))
    for name, value in e["parameters"].items():
        assert name in line, (name, line)
        assert float(r[name]) == value, (name, r[name], value)
    assert e["source"] == "closed forms", e
    assert e["trust"] in ("trustworthy", "heavy tails", "unknown", "exact"), e
    assert e["estimator"] in table
EOF

# The cache: calibrated once per device, estimator and medium kind, then taken from the
# cache; --recalibrate measures again.
cache=cache/tracklab/cost-models.tsv
# The profile lines: estimator and terms, the numbers as awk prints them.
profile_terms() {
    awk -F'\t' '$3 == "profile" { print $2, $4 + 0, $5 + 0, ($6 == "-" ? $6 : $6 + 0),
        ($7 == "-" ? $7 : $7 + 0) }' "$cache"
}
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>first.txt
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>second.txt
"$TRACKLAB" advise --profile bump --estimators rrt --recalibrate >/dev/null 2>third.txt
if grep -q "calibrating the cost model of rrt for a profile" first.txt &&
    grep -q "(profile model, calibrated on bump at T = 0.05: a 64x64 plane" first.txt &&
    grep -q "(profile model, cache)" second.txt && ! grep -q calibrating second.txt &&
    grep -q "calibrating" third.txt && [ "$(grep -c "	rrt	" "$cache")" = 1 ]
then pass; else fail "cost cache: $(cat first.txt second.txt third.txt)"; fi
# rrt runs on majorant segments, which a profile's advice does not walk: its line is a
# profile's, without the walk's terms ("-").
if awk -F'\t' '$2 == "rrt" { found = NF == 7 && $3 == "profile" && $6 == "-" && $7 == "-" }
    END { exit !found }' "$cache"
then pass; else fail "a profile's cost model line: $(cat "$cache")"; fi
profile_model=$(awk -F'\t' '$2 == "rrt" { print $4, $5 }' "$cache")

# A volume's advice calibrates c0, c1, c2 and c3 on a volume's image (c0 and c1 at two mubar,
# c2 and c3 on a grid at two majorant scales) and keeps them as its own line beside the
# profile's, which it leaves alone.
# Its prediction is this model's, and its --verify run reports measured over predicted
# seconds (a printed figure: how near they come is the machine's load as much as the
# model's, so no test holds it; the README quotes it).
"$TRACKLAB" advise --volume cloud --density-scale 4 --size 4x4 --estimators rrt --budget 65536 \
    --majorant-grid 1 --verify --json volume.json >/dev/null 2>volume.txt
if grep -q "calibrating the cost model of rrt for a volume" volume.txt &&
    grep -qF "(volume model, calibrated on cloud view +z, 16x16 rays at density scale 4: mubar " \
        volume.txt && grep -qF "ns per segment placement (volume model" volume.txt &&
    grep -qF ", and on 32^3 cells at majorant scales 1 and 16)" volume.txt &&
    [ "$(awk -F'\t' '$2 == "rrt" && $3 == "profile" { print $4, $5 }' "$cache")" = \
        "$profile_model" ] &&
    "$PYTHON" - volume.json "$cache" <<'EOF'
import json, re, sys
d = json.load(open(sys.argv[1]))
e = d["estimators"][0]
lines = [l.rstrip("\n").split("\t") for l in open(sys.argv[2]) if not l.startswith("#")]
model = {l[2]: l[3:] for l in lines if l[1] == "rrt"}
assert len(model["volume"]) == 4 and "-" not in model["volume"], model
c = e["cost_model"]
assert (c["medium"], c["source"]) == ("volume", "calibrated"), c
assert [c["seconds_per_sample"], c["seconds_per_lookup"], c["seconds_per_crossing"],
        c["seconds_per_placement"]] == [float(x) for x in model["volume"]], (c, model)
rays = int(re.search(r"\((\d+) rays meet density", d["profile"]).group(1))
def seconds(terms):
    c0, c1, c2, c3 = (float(x) for x in terms)
    return c0 * rays + c1 * e["lookups"] + c2 * e["crossings"] + c3 * e["placements"]
measured = e["verify"]["seconds_per_sample"]
assert abs(e["verify"]["seconds_ratio"] / (measured / e["seconds_per_sample"]) - 1) < 1e-9, e
assert abs(seconds(model["volume"]) / e["seconds_per_sample"] - 1) < 1e-9, e
EOF
then pass; else fail "a volume's calibration: $(cat volume.txt "$cache")"; fi
# A second volume's advice, here a ray's, takes the volume's line; a profile's its own.
"$TRACKLAB" advise --volume cloud --density-scale 4 --ray 0.5,0.5 --estimators rrt >/dev/null \
    2>ray.txt
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>profile.txt
if grep -q "(volume model, cache)" ray.txt && grep -q "(profile model, cache)" profile.txt &&
    ! grep -q calibrating ray.txt profile.txt && [ "$(grep -c "	rrt	" "$cache")" = 2 ]
then pass; else fail "the volume's and the profile's lines: $(cat ray.txt profile.txt "$cache")"; fi
# Grid lookups (--lookup grid) cost what a trilinear interpolation of voxels costs: a line of
# their own, calibrated on the same image with grid lookups, used where they are asked for;
# the table's line stays as it was.
table_line=$(grep "	rrt	volume	" "$cache")
"$TRACKLAB" advise --volume cloud --density-scale 4 --ray 0.5,0.5 --lookup grid --estimators rrt \
    --json grid.json >/dev/null 2>grid.txt
"$TRACKLAB" advise --volume cloud --density-scale 4 --ray 0.5,0.5 --lookup grid --estimators rrt \
    >/dev/null 2>grid_again.txt
if grep -q "calibrating the cost model of rrt for a volume-grid" grid.txt &&
    grep -qF "(volume-grid model, calibrated on cloud view +z, 16x16 rays at density scale 4 with \
grid lookups: mubar " grid.txt && grep -q "(volume-grid model, cache)" grid_again.txt &&
    [ "$(grep -c "	rrt	volume-grid	" "$cache")" = 1 ] &&
    [ "$(grep "	rrt	volume	" "$cache")" = "$table_line" ] &&
    "$PYTHON" - grid.json <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))["estimators"][0]["cost_model"]
assert (c["medium"], c["source"]) == ("volume-grid", "calibrated"), c
EOF
then pass; else fail "grid lookups' own line: $(cat grid.txt grid_again.txt "$cache")"; fi
awk -F'\t' '$3 != "volume-grid"' "$cache" >new.tsv && mv new.tsv "$cache"

# Lines of older builds (four fields, and five with the walk's term, per crossing now) read
# as a profile's, beside the volume's line; a line with both of the walk's terms reads back
# exactly, and is used as it is.
device=$(awk -F'\t' '$2 == "rrt" { print $1; exit }' "$cache")
awk -F'\t' '$3 == "volume"' "$cache" >new.tsv
printf '%s\trrt\t1e-08\t2e-09\n%s\tdelta\t3e-08\t4e-09\t5e-10\n' "$device" "$device" >>new.tsv
printf '%s\tdelta\tvolume\t3e-08\t4e-09\t5e-10\t6e-08\n' "$device" >>new.tsv
mv new.tsv "$cache"
volume_line=$(grep "	rrt	volume	" "$cache")
"$TRACKLAB" advise --profile bump --estimators rrt,delta >/dev/null 2>old.txt
"$TRACKLAB" advise --volume cloud --density-scale 4 --size 2x2 --estimators rrt,delta >/dev/null \
    2>old_volume.txt
if grep -q "rrt: 10 ns per sample + 2 ns per lookup (profile model, cache)" old.txt &&
    grep -q "delta: 30 ns per sample + 4 ns per lookup + 0.5 ns per segment crossing (profile" \
        old.txt &&
    grep -q "delta: 30 ns per sample + 4 ns per lookup + 0.5 ns per segment crossing + 60 ns per \
segment placement (volume model, cache)" old_volume.txt &&
    ! grep -q calibrating old.txt old_volume.txt && grep -q "rrt: .*(volume model, cache)" old_volume.txt
then pass; else fail "older cache lines: $(cat old.txt old_volume.txt "$cache")"; fi
# --recalibrate renews the line of the medium in use only; the store writes every line with
# its medium kind.
"$TRACKLAB" advise --profile bump --estimators rrt --recalibrate >/dev/null 2>/dev/null
if [ "$(grep "	rrt	volume	" "$cache")" = "$volume_line" ] &&
    ! profile_terms | grep -q "^rrt 1e-08 " && profile_terms | grep -qx "delta 3e-08 4e-09 5e-10 -" &&
    [ -z "$(awk -F'\t' '!/^#/ && NF != 7' "$cache")" ]
then pass; else fail "--recalibrate of a profile's model: $(cat "$cache")"; fi
# A volume's line of the build before the placements' term (six fields): its terms are kept,
# and only c3 is calibrated, on the grid's two images (no one-cell image, no mubar pair).
awk -F'\t' '!($2 == "rrt" && $3 == "volume")' "$cache" >new.tsv
printf '%s\trrt\tvolume\t1e-08\t2e-09\t3e-10\n' "$device" >>new.tsv
mv new.tsv "$cache"
"$TRACKLAB" advise --volume cloud --density-scale 4 --size 2x2 --estimators rrt --json c3.json \
    >/dev/null 2>c3.txt
if grep -q "calibrating the segment walk's terms of the cost model of rrt for a volume" c3.txt &&
    grep -qF "(volume model, calibrated on cloud view +z, 16x16 rays at density scale 4: on 32^3 \
cells at majorant scales 1 and 16)" c3.txt &&
    "$PYTHON" - c3.json "$cache" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))["estimators"][0]["cost_model"]
assert [c["seconds_per_sample"], c["seconds_per_lookup"], c["seconds_per_crossing"]] == [
    1e-08, 2e-09, 3e-10], c
line = [l.rstrip("\n").split("\t") for l in open(sys.argv[2])
        if "\trrt\tvolume\t" in l][0]
assert [float(x) for x in line[3:6]] == [1e-08, 2e-09, 3e-10] and line[6] != "-", line
assert float(line[6]) == c["seconds_per_placement"], (line, c)
EOF
then pass; else fail "a volume's line without c3: $(cat c3.txt "$cache")"; fi

# RRT at fixed mubar: the best control is the mean of mu, ln 20 on the segment at T = 5%.
"$TRACKLAB" advise --profile spike --transmittance 0.05 --estimators rrt --mubar 40 \
    --cost-model 5,1 --json - 2>/dev/null | "$PYTHON" -c '
import json, math, sys
e = json.load(sys.stdin)["estimators"][0]
assert e["parameters"]["mubar"] == 40, e
assert abs(e["parameters"]["mu_c"] - math.log(20)) < 1e-4, e' && pass || fail "rrt at fixed mubar"

# --verify: every trustworthy prediction within its statistical error of the render (the
# variance, the bias, the lookups and the efficiency in lookups; 4.5 standard errors over
# some 60 comparisons: a false alarm below 1e-3). The clock is not statistical: not tested.
# The jackknife's closed form is the slowest to search: on one profile only.
some=rrt,delta,weighted-delta,next-flight,power-series,unbiased-ray-marching,ray-marching
for case in "bump 0.25 all" "spike 0.05 $some" "$HERE/../docs/example_medium.csv 0.1 $some"; do
    set -- $case
    if "$TRACKLAB" advise --profile "$1" --transmittance "$2" --estimators "$3" --cost-model 5,1 \
        --budget 65536 --verify --json verify.json -q >verify.txt 2>err.txt &&
        "$PYTHON" "$HERE/advise_verified.py" verify.json
    then pass; else fail "verify on $1: $(cat err.txt verify.txt)"; fi
done
finish
