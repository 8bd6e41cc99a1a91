#!/usr/bin/env bash
# A result depends only on the seed and the configuration: launches of different sizes and
# work-groups of different sizes give byte-identical CSV files, for every kernel variant;
# another seed does not.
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

# The same for the other kernel variants.
for variant in "--lanes 0" "--lanes 4 --sampling poisson" "--lanes 1"; do
    run a.csv --seed 3 --batch 1 --local-size 2 $variant
    run b.csv --seed 3 --batch 2 --local-size 16 $variant
    if cmp -s "$WORK/a.csv" "$WORK/b.csv"; then pass; else fail "$variant: batch 1 vs 2 differ"; fi
done
finish
