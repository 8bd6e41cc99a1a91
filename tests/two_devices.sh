#!/usr/bin/env bash
# One render split across two OpenCL devices in one process (PoCL exposes two CPU devices
# with POCL_DEVICES="pthread pthread") gives the data rows of a one-device run, byte for byte,
# a plane's and an image run's:
#   two_devices.sh TRACKLAB        (skips with status 77 where PoCL gives no second device)
. "$(dirname "$0")/lib.sh"
export POCL_DEVICES="pthread pthread"
count=$("$TRACKLAB" devices | grep -c '^  \[[0-9]*\] CPU: pthread')
if [ "$count" -lt 2 ]; then
    skip "POCL_DEVICES=\"$POCL_DEVICES\" gives $count PoCL CPU devices"
fi
pocl=$("$TRACKLAB" devices | sed -n 's/^  \[\([0-9]*\)\] CPU: pthread.*/\1/p' | head -n 2 | paste -sd,)
for estimator in rrt ray-marching; do
    size=$([ "$estimator" = rrt ] && echo 24x20 || echo 24x1)
    run=(render --quiet --estimator "$estimator" --profile spike --transmittance 0.05 --size "$size"
        --samples 6000 --seed 3)
    "$TRACKLAB" "${run[@]}" --device "${pocl%%,*}" --csv "$WORK/one.csv" || fail "one device"
    "$TRACKLAB" "${run[@]}" --device "$pocl" --csv "$WORK/two.csv" 2>"$WORK/two.err" ||
        fail "two devices: $(cat "$WORK/two.err")"
    if cmp -s <(csv_rows "$WORK/one.csv") <(csv_rows "$WORK/two.csv") &&
        [ "$(grep -c '^# device: .*;' "$WORK/two.csv")" -eq 1 ]; then
        pass
    else
        fail "$estimator: two devices differ from one (or the CSV does not name both)"
    fi
done
# An image run (one ray per pixel of a volume's view, on a majorant grid) splits the same way.
image=(render --quiet --volume cloud --size 12x10 --majorant-grid 4 --samples 6000 --seed 3)
"$TRACKLAB" "${image[@]}" --device "${pocl%%,*}" --csv "$WORK/image_one.csv" || fail "an image, one device"
if "$TRACKLAB" "${image[@]}" --device "$pocl" --csv "$WORK/image_two.csv" &&
    [ "$(csv_rows "$WORK/image_one.csv" | wc -l)" -gt 1 ] &&
    cmp -s <(csv_rows "$WORK/image_one.csv") <(csv_rows "$WORK/image_two.csv"); then
    pass
else
    fail "an image run on two devices differs from one device"
fi
expect_status 2 "names device" -- render --profile bump --size 4x4 --samples 64 --device 0,0 --csv out.csv
finish
