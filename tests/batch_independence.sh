#!/usr/bin/env bash
# A result depends only on the seed and the configuration: rounds of different sizes and
# work-groups of different sizes give byte-identical data rows, for every kernel variant of
# the estimator; another seed does not:  batch_independence.sh TRACKLAB ESTIMATOR
. "$(dirname "$0")/lib.sh"
estimator=$(cli_name "$1")

# 2500 samples: two chunks of 1024 and a partial one, so that rounds of 1, 2 and 3 chunks
# split the run differently. Each pair is one run at the kernel's own local size (1 for the
# many-lane kernels, 4x the preferred multiple for one lane) against one at 8: every other
# local size is a specialisation PoCL compiles for this test alone, at about a second each.
run() { # OUTPUT ARGS...
    local out=$1
    shift
    "$TRACKLAB" render --quiet --estimator "$estimator" --profile spike --transmittance 0.05 \
        --samples 2500 --csv "$WORK/$out" "$@" || fail "render $*"
    csv_rows "$WORK/$out" >"$WORK/$out.rows"
}
size=$(plane_size "$estimator" 13 11)
run one.csv --size "$size" --seed 9 --batch 1
run three.csv --size "$size" --seed 9 --batch 3 --local-size 8
run adaptive.csv --size "$size" --seed 9
run other_seed.csv --size "$size" --seed 10 --batch 3

if cmp -s "$WORK/one.csv.rows" "$WORK/three.csv.rows"; then pass; else fail "batch 1 vs batch 3 differ"; fi
if cmp -s "$WORK/one.csv.rows" "$WORK/adaptive.csv.rows"; then pass; else fail "batch 1 vs adaptive differ"; fi
if cmp -s "$WORK/one.csv.rows" "$WORK/other_seed.csv.rows"; then fail "seeds 9 and 10 agree"; else pass; fi

# The same for the one-lane kernel and the double-precision one (other widths agree with
# one lane: tests/lane_widths.sh).
for variant in "--lanes 1" "--precision double"; do
    run a.csv --size "$size" --seed 3 --batch 1 $variant
    run b.csv --size "$size" --seed 3 --batch 2 --local-size 8 $variant
    if cmp -s "$WORK/a.csv.rows" "$WORK/b.csv.rows"; then pass; else fail "$variant: batch 1 vs 2 differ"; fi
done
finish
