#!/usr/bin/env bash
# One render into both formats; the EXR must hold the CSV's numbers: TRACKLAB TEST_BINARY
. "$(dirname "$0")/lib.sh"
test_binary=$1
if "$TRACKLAB" render --quiet --profile hole --transmittance 0.05 --size 17x9 --samples 3000 \
    --seed 5 --mu-c -2:9 --mubar 0.5:12 --exr "$WORK/p.exr" --csv "$WORK/p.csv"; then
    pass
else
    fail "render"
fi
if "$test_binary" "$WORK/p.exr" "$WORK/p.csv" 3000 5 hole; then pass; else fail "EXR vs CSV"; fi
finish
