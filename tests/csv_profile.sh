#!/usr/bin/env bash
# A CSV profile sampled from the built-in bump (20001 knots, write_bump_csv in lib.sh, which
# derives the analytic tolerance) matches the bump's closed forms, for an estimator with
# reference planes:  csv_profile.sh TRACKLAB CHECK_PLANE ESTIMATOR REFERENCE.csv
# The statistical checks are those of the built-in. And the built-in step as a CSV with a
# jump (two knots at z = 0.5) matches the step's closed forms exactly (step_T25.csv beside
# REFERENCE.csv): a table's jumps are exact.
. "$(dirname "$0")/lib.sh"
check_plane=$1 estimator=$2 reference=$3

write_bump_csv "$WORK/bump.csv"
if render_like_reference "$reference" "$WORK/plane.csv" "$estimator" "$WORK/bump.csv" 0.25; then
    pass
else
    fail "render the CSV profile"
fi
if "$check_plane" --analytic-tolerance 1e-4 "$WORK/plane.csv" "$reference"; then
    pass
else
    fail "the CSV profile does not match the built-in bump"
fi

printf 'z,mu\n0,0.25\n0.5,0.25\n0.5,1\n1,1\n' >"$WORK/step.csv"
step=$(dirname "$reference")/step_T25.csv
if render_like_reference "$step" "$WORK/step_plane.csv" "$estimator" "$WORK/step.csv" 0.25 &&
    "$check_plane" "$WORK/step_plane.csv" "$step"; then
    pass
else
    fail "the step as a CSV with a jump does not match the built-in step"
fi
finish
