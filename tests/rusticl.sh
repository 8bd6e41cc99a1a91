#!/usr/bin/env bash
# The portability subset on a second OpenCL implementation, Mesa's rusticl on llvmpipe: one
# lane (its native float width), float-float sums (no fp64).
#   rusticl.sh TRACKLAB CHECK_PLANE REFERENCE_DIR TEST_ACCUMULATE_DEVICE
# Skips (exit 77) where rusticl's llvmpipe device is not installed. What needs fp64 (double
# per-sample arithmetic, double sums) is not run here: the device must refuse it instead.
. "$(dirname "$0")/lib.sh"
check_plane=$1 references=$2 test_accumulate=$3
export RUSTICL_ENABLE=llvmpipe
if ! "$TRACKLAB" devices 2>/dev/null | grep -q "llvmpipe.*fp64 no"; then
    skip "no rusticl llvmpipe device (mesa-opencl-icd)"
fi
device=llvmpipe

# The device tests of the float-float sums and Philox on this device.
if TRACKLAB_TEST_DEVICE=$device "$test_accumulate" "$WORK/accumulate.out" >"$WORK/log" 2>&1; then
    pass
else
    fail "test_accumulate_device on $device: $(tail -n 3 "$WORK/log")"
fi

# The variant it chooses, as 'tracklab devices' explains it.
"$TRACKLAB" devices | grep -A1 "llvmpipe" | grep -q "1 lane .*float-float sums (no fp64)" &&
    pass || fail "variant: $("$TRACKLAB" devices | grep -A1 llvmpipe)"

# band REFERENCE: a tile of the last four rows across the reference's plane (the smallest
# controls, where means are close to normal at T = 0.05), or the whole of a one-row plane:
# a quarter of the two-axis planes' configurations, and of their time on this one-lane
# device (tests/check_plane.c compares a tile with the reference's rows).
band() {
    local width height
    read -r width height < <(csv_meta "$1" render | sed -n 's/.*--size \([0-9]*\)x\([0-9]*\).*/\1 \2/p')
    [ "$height" -gt 4 ] && echo "--tile 0:$width,$((height - 4)):$height"
}

# Every estimator with reference planes, against its closed forms on the bump at T = 0.05.
# llvmpipe stops a work-item's loops after 65535 iterations in all; tracklab measures that
# cap and runs chunks in pieces that stay within it (the jackknife's 16-step plane needs
# them), and checks on each piece that no loop was cut.
for dir in "$references"/*/; do
    estimator=$(basename "$dir")
    reference=$dir/bump_T05.csv
    # shellcheck disable=SC2046 # the tile option is two words
    if render_like_reference "$reference" "$WORK/plane.csv" "$estimator" bump 0.05 \
        --device "$device" $(band "$reference") && grep -q "float-float sums" "$WORK/plane.csv" &&
        "$check_plane" "$WORK/plane.csv" "$reference" >"$WORK/log" 2>&1; then
        pass
    else
        fail "$estimator bump T=0.05 on $device: $(tail -n 3 "$WORK/log")"
    fi
done

# Without the pieces, the jackknife's plane runs past the cap: the run must fail (exit 1),
# never return statistics of cut loops.
TRACKLAB_TEST_IGNORE_LOOP_CAP=1 render_like_reference "$references/jackknife/bump_T05.csv" \
    "$WORK/cut.csv" jackknife bump 0.05 --device "$device" 2>"$WORK/err"
status=$?
[ "$status" -eq 1 ] && grep -q "cut the loops of" "$WORK/err" && [ ! -e "$WORK/cut.csv" ] &&
    pass || fail "jackknife past llvmpipe's loop cap: status $status, $(cat "$WORK/err")"

# A CSV profile (the bump sampled at 20001 knots) against the built-in bump's closed forms.
write_bump_csv "$WORK/bump.csv"
# shellcheck disable=SC2046
if render_like_reference "$references/rrt/bump_T25.csv" "$WORK/plane.csv" rrt "$WORK/bump.csv" \
    0.25 --device "$device" $(band "$references/rrt/bump_T25.csv") &&
    "$check_plane" --analytic-tolerance 1e-4 "$WORK/plane.csv" \
    "$references/rrt/bump_T25.csv" >"$WORK/log" 2>&1; then
    pass
else
    fail "rrt on a CSV profile on $device: $(tail -n 3 "$WORK/log")"
fi

# Batch independence: rounds and work-groups of other sizes give the same rows.
for batch in "1 --local-size 32" "3 --local-size 64"; do
    # shellcheck disable=SC2086
    "$TRACKLAB" render --quiet --device "$device" --profile bump --transmittance 0.05 \
        --size 13x11 --samples 4096 --seed 3 --batch $batch --csv "$WORK/b$batch.csv" ||
        fail "render --batch $batch"
done
cmp -s <(csv_rows "$WORK/b1 --local-size 32.csv") <(csv_rows "$WORK/b3 --local-size 64.csv") &&
    pass || fail "batch 1 and batch 3 differ on $device"

# The kernel against the host's C build of the same source.
"$TRACKLAB" bench --device "$device" --size 16x12 --samples 2048 --repeat 1 >"$WORK/log" 2>&1 &&
    pass || fail "bench on $device: $(tail -n 3 "$WORK/log")"

# What needs fp64 is refused with the reason.
expect_status 2 "in double precision: the device has no fp64 (cl_khr_fp64); run it on a device with fp64" -- render --device "$device" --profile bump --precision double \
    --size 4x4 --csv out.csv
expect_status 2 "fp64" -- render --device "$device" --profile bump --accumulate double \
    --size 4x4 --csv out.csv
expect_status 2 "no fp64" -- render --device "$device" --profile spike --transmittance 0.05 \
    --size 32x32 --csv out.csv
finish
