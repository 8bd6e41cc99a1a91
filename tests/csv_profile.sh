#!/usr/bin/env bash
# A CSV profile sampled from the built-in bump (20001 knots) matches the bump's analytic
# reference plane: TRACKLAB CHECK_PLANE REFERENCE.csv
#
# Linear interpolation misses g by at most h^2/8 max|g''| = (5e-5)^2 / 8 * 100 = 3e-8, a
# relative 3e-7 of the smallest g (0.1); the closed forms put the integrals into exponents of
# up to a few hundred on this plane, hence an analytic tolerance of 1e-4. The statistical
# checks are the same as for the built-in.
. "$(dirname "$0")/lib.sh"
check_plane=$1 reference=$2

awk 'BEGIN { print "z,mu"; for (i = 0; i <= 20000; i++) { z = i / 20000;
     printf "%.17g,%.17g\n", z, 0.1 + exp(-(z - 0.5) ^ 2 / (2 * 0.01)) } }' >"$WORK/bump.csv"
if "$TRACKLAB" render --quiet --profile "$WORK/bump.csv" --transmittance 0.25 --size 20x16 \
    --samples 20000 --seed 2014 --csv "$WORK/plane.csv"; then
    pass
else
    fail "render the CSV profile"
fi
if "$check_plane" --analytic-tolerance 1e-4 "$WORK/plane.csv" "$reference"; then
    pass
else
    fail "the CSV profile does not match the built-in bump"
fi
finish
