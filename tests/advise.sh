#!/usr/bin/env bash
# tracklab advise: bad input (exit 2, one line, nothing written), the budget refusals with
# the smallest budget that works, the outputs (table, JSON with the estimators' parameter
# names, CSV), the cost-model cache (and its lines of an older build), a known optimum (RRT
# at fixed mubar: mu_c = the mean of mu), and --verify: measured against predicted within
# the statistical errors.
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-python3}
HERE=$(cd "$(dirname "$0")" && pwd)
export XDG_CACHE_HOME="$WORK/cache" # never the user's cost models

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

# The cache: calibrated once per device and estimator, then taken from the cache;
# --recalibrate measures again.
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>first.txt
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>second.txt
"$TRACKLAB" advise --profile bump --estimators rrt --recalibrate >/dev/null 2>third.txt
if grep -q "calibrating the cost model of rrt" first.txt && grep -q "(calibrated)" first.txt &&
    grep -q "(cache)" second.txt && ! grep -q calibrating second.txt &&
    grep -q "calibrating" third.txt && [ "$(grep -c "	rrt	" cache/tracklab/cost-models.tsv)" = 1 ]
then pass; else fail "cost cache: $(cat first.txt second.txt third.txt)"; fi
# rrt runs on majorant segments, which a profile's advice does not walk: its model is kept
# without the walk's term ("-"). A volume's advice, which charges the walk, measures that
# term alone and keeps it; so it does for a line of an older build (four fields).
cache=cache/tracklab/cost-models.tsv
if awk -F'\t' '$2 == "rrt" { found = NF == 5 && $5 == "-" } END { exit !found }' "$cache"
then pass; else fail "a profile's calibration measured a segment term: $(cat "$cache")"; fi
awk -F'\t' -v OFS='\t' '$2 == "rrt" { NF = 4 } { print }' "$cache" >old.tsv && mv old.tsv "$cache"
before=$(awk -F'\t' '$2 == "rrt" { print $3, $4 }' "$cache")
"$TRACKLAB" advise --profile bump --estimators rrt >/dev/null 2>old_profile.txt
"$TRACKLAB" advise --volume cloud --density-scale 4 --size 2x2 --estimators rrt >/dev/null \
    2>old_volume.txt
if grep -q "ns per lookup (cache)" old_profile.txt && ! grep -q calibrating old_profile.txt &&
    grep -q "cost model of rrt has no per-segment term: measuring it" old_volume.txt &&
    ! grep -q "calibrating the cost model" old_volume.txt &&
    grep -q "ns per segment step (calibrated)" old_volume.txt &&
    [ "$(awk -F'\t' '$2 == "rrt" { print $3, $4 }' "$cache")" = "$before" ] &&
    awk -F'\t' '$2 == "rrt" { found = NF == 5 && $5 != "-" && $5 + 0 >= 0 } END { exit !found }' "$cache"
then pass; else fail "an older cache line: $(cat old_profile.txt old_volume.txt "$cache")"; fi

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
