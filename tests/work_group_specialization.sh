#!/usr/bin/env bash
# The suite runs PoCL with POCL_WORK_GROUP_SPECIALIZATION=0 (tests/CMakeLists.txt): one
# work-group function per kernel, not one per local size, which saved a compile wherever a
# test runs a kernel at a second local size. What users run is PoCL's default, the
# specialised build. This test holds the two to the same bits: renders with and without
# specialisation give byte-identical data rows (the lanes are explicit vectors, so PoCL's
# work-item loops change no arithmetic), for the vector and one-lane kernels (where PoCL
# may vectorise across work-items) and a local size asked for.
#   work_group_specialization.sh TRACKLAB
. "$(dirname "$0")/lib.sh"

render() { # render SPECIALISE OUTPUT ESTIMATOR [OPTIONS...]
    local specialise=$1 out=$2 estimator=$3
    shift 3
    POCL_WORK_GROUP_SPECIALIZATION=$specialise "$TRACKLAB" render --quiet \
        --estimator "$estimator" --profile bump --transmittance 0.05 \
        --size "$(plane_size "$estimator" 6 5)" --samples 512 --seed 5 "$@" --csv "$out" </dev/null
}

while read -r estimator options; do
    # shellcheck disable=SC2086 # the options are words
    if render 1 "$WORK/specialised.csv" "$estimator" $options &&
        render 0 "$WORK/generic.csv" "$estimator" $options; then
        if cmp -s <(csv_rows "$WORK/specialised.csv") <(csv_rows "$WORK/generic.csv"); then
            pass
        else
            fail "$estimator $options: the data rows differ with and without PoCL's" \
                "work-group specialisation"
        fi
    else
        fail "$estimator $options: a render failed"
    fi
done <<'LIST'
rrt
rrt --lanes 1
unbiased-ray-marching
next-flight --local-size 8
LIST
finish
