#!/usr/bin/env bash
# The OpenCL kernel and the host's C build of the same source, on the same random numbers,
# agree on every configuration of a small plane: tracklab bench compares each configuration's
# two means on their paired difference, within the rounding bound the program computes for
# it, and the lookup counts; here also that every configuration was compared, the
# heavy-tailed ones too, which a comparison of independent means could not judge (bump at
# T = 5%, and spike at T = 25%, whose means are carried by rare huge weights); and bump at
# T = 5% again in double precision, the 8-lane double kernel against the host's double build
# (on these profiles every configuration chooses float otherwise):
#   kernel_matches_host.sh TRACKLAB ESTIMATOR
. "$(dirname "$0")/lib.sh"
estimator=$(cli_name "$1")
size=$(plane_size "$estimator" 16 12)
for case in "bump 0.05 auto" "spike 0.25 auto" "bump 0.05 double"; do
    read -r profile transmittance precision <<<"$case"
    if "$TRACKLAB" bench --estimator "$estimator" --profile "$profile" --transmittance "$transmittance" \
        --precision "$precision" --size "$size" --samples 2048 --repeat 1 \
        --json "$WORK/bench.json" >"$WORK/bench.log" 2>&1; then
        configurations=$(sed -n 's/.*"configurations": *\([0-9]*\).*/\1/p' "$WORK/bench.json")
        compared=$(sed -n 's/.*"agreement_compared": *\([0-9]*\).*/\1/p' "$WORK/bench.json")
        if [ "$precision" = double ] && ! grep -q "configurations in double" "$WORK/bench.log"; then
            fail "$estimator $profile T=$transmittance double: the kernel did not run in double"
        elif [ -n "$compared" ] && [ "$compared" = "$configurations" ]; then
            pass
        else
            fail "$estimator $profile T=$transmittance $precision: compared '$compared' of '$configurations' configurations"
        fi
    else
        fail "$estimator $profile T=$transmittance $precision: $(cat "$WORK/bench.log")"
    fi
    rm -f "$WORK/bench.json"
done
finish
