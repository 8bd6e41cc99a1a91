#!/usr/bin/env bash
# The lane-width contract (README, Limits): for every estimator, renders at --lanes 16
# (float per sample where the configuration allows it; for rrt also 4 and 8, and 8 in
# double) agree with the one-lane render in every count column exactly, and in the mean to
# within the sum of their rounding bounds (the `rounding` column: each mean is within it of
# the exact arithmetic's, relative) plus the double sums' rounding (2^-40, relative, for
# chunk sums of 1024 samples added in another order). They are not byte-identical: PoCL's
# vector and scalar exp, log and cos differ in the last bit, and the lanes add the samples
# of a chunk in an order that depends on their number (at one width a render is
# byte-identical whatever the batches: tests/batch_independence.sh).
#   lane_widths.sh TRACKLAB
. "$(dirname "$0")/lib.sh"

render() { # render OUTPUT ESTIMATOR LANES PRECISION
    "$TRACKLAB" render --quiet --estimator "$2" --profile bump --transmittance 0.05 \
        --size "$(plane_size "$2" 6 6)" --samples 2048 --seed 11 --lanes "$3" --precision "$4" \
        --csv "$1" </dev/null
}

# compare A B: count columns equal, |mean_a - mean_b| <= (rounding_a + rounding_b + 2^-40) |mean|.
compare() {
    paste -d, <(csv_columns "$1" samples nonfinite truncated mean rounding | tr ' ' ,) \
        <(csv_columns "$2" samples nonfinite truncated mean rounding | tr ' ' ,) |
        awk -F, '{ if ($1 != $6 || $2 != $7 || $3 != $8) { print "counts differ: " $0; bad = 1 }
                   else if ($4 != "nan" && $4 != "NaN") {
                       d = $4 - $9; if (d < 0) d = -d; m = $4 < 0 ? -$4 : $4
                       if (d > ($5 + $10 + 2^-40) * m) { print "means differ: " $0; bad = 1 } } }
             END { exit bad }'
}

# Every estimator at its default width, 16, against one lane, in the precision the
# configurations choose (float where allowed); rrt also at the other widths the option
# takes, 4 and 8, and in double, 8 against 1. The one-lane float kernels are those
# tests/batch_independence.sh builds too; each other kernel is built for this test alone,
# at some 2 s of PoCL's time each. The other estimators' double kernels are compared with
# the host's one-lane C build of the same source (tests/kernel_matches_host.sh).
runs() { [ "$1" = rrt ] && printf '%s\n' "auto 4 8 16" "double 8" || echo "auto 16"; }
for estimator in $("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }'); do
    while read -r run; do
        set -- $run
        precision=$1
        shift
        render "$WORK/one.csv" "$estimator" 1 "$precision" || { fail "$estimator lanes 1"; continue; }
        for lanes in "$@"; do
            if render "$WORK/wide.csv" "$estimator" "$lanes" "$precision" &&
                compare "$WORK/one.csv" "$WORK/wide.csv" >"$WORK/compare.log"; then
                pass
            else
                fail "$estimator $precision lanes $lanes against 1: $(head -c 400 "$WORK/compare.log")"
            fi
        done
    done < <(runs "$estimator")
done
finish
