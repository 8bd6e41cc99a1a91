#!/usr/bin/env bash
# A result depends only on the seed and the configuration: launches of different sizes and
# work-groups of different sizes give byte-identical CSV files; another seed does not.
. "$(dirname "$0")/lib.sh"

run() { # OUTPUT ARGS...
    local out=$1
    shift
    "$TRACKLAB" render --quiet --profile spike --transmittance 0.05 --size 13x11 \
        --samples 5000 --csv "$WORK/$out" "$@" || fail "render $*"
}
run one.csv --seed 9 --batch 1 --local-size 8
run three.csv --seed 9 --batch 3 --local-size 64
run adaptive.csv --seed 9
run other_seed.csv --seed 10 --batch 3

if cmp -s "$WORK/one.csv" "$WORK/three.csv"; then pass; else fail "batch 1 vs batch 3 differ"; fi
if cmp -s "$WORK/one.csv" "$WORK/adaptive.csv"; then pass; else fail "batch 1 vs adaptive differ"; fi
if cmp -s "$WORK/one.csv" "$WORK/other_seed.csv"; then fail "seeds 9 and 10 agree"; else pass; fi
finish
