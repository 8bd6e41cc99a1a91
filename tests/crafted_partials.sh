#!/usr/bin/env bash
# Partial results that are well-formed (a valid CRC) but wrong in one field each, crafted by
# tests/fuzz/craft_partial.c: merge and render --resume refuse every one with exit status 2,
# one line naming the fault, and no output; the seed re-saved unchanged still merges to the
# rows of the run it came from. The same for an image run's seed and the classes of its
# medium (format version 2: header fields and rays). The Python loader (tracklab plot)
# refuses a negative knot_count, an image's ray counts that do not add up and a CSV whose
# width is 1e12 with one line and exit status 2, and draws the image seed.
#   crafted_partials.sh TRACKLAB CRAFT_PARTIAL PYTHON
. "$(dirname "$0")/lib.sh"
craft=$1 python=$2
run=(render --quiet --profile spike --transmittance 0.05 --size 4x4 --samples 5000 --seed 2)
# An image run's seed (format version 2): a whole 4x4 view of the sphere on a majorant grid,
# with empty rays, whose medium's fields and rays section get classes of their own.
image=(render --quiet --volume sphere --size 4x4 --majorant-grid 2 --samples 5000 --seed 2)
"$TRACKLAB" "${run[@]}" --snapshots 1024,2048 --partial "$WORK/seed.tlp" \
    --csv "$WORK/seed.csv" || fail "render the seed"
"$TRACKLAB" "${image[@]}" --snapshots 1024,2048 --partial "$WORK/image_seed.tlp" \
    --csv "$WORK/image_seed.csv" || fail "render the image seed"
# A camera's image of trilinear rays (cubic tables): the image classes (under majorant_grid
# 1 a camera's ray has one segment) and those of its cubic tables.
"$TRACKLAB" "${image[@]}" --camera 0.5,0.5,-1.5:0.5,0.5,0.5:25 --snapshots 1024,2048 \
    --partial "$WORK/cubic_seed.tlp" --csv "$WORK/cubic_seed.csv" || fail "render the cubic seed"

# crafted SEED MINIMUM: every class crafted from the seed refused by merge and resume.
crafted() {
    local seed=$1 minimum=$2 dir="$WORK/crafted_$1"
    mkdir -p "$dir"
    "$craft" "$WORK/$seed.tlp" "$dir" >"$WORK/classes" || fail "craft the partials of $seed"
    [ "$(wc -l <"$WORK/classes")" -ge "$minimum" ] ||
        fail "only $(wc -l <"$WORK/classes") classes crafted from $seed"
    while IFS=$'\t' read -r name message; do
        file="$dir/$name.tlp"
        if [ "$name" = unchanged ]; then
            if "$TRACKLAB" merge --quiet "$file" --csv "$WORK/unchanged.csv" &&
                [ "$(csv_rows "$WORK/unchanged.csv" | wc -l)" -gt 1 ] &&
                cmp -s <(csv_rows "$WORK/unchanged.csv") <(csv_rows "$WORK/$seed.csv"); then
                pass
            else
                fail "the re-saved $seed does not merge to its rows"
            fi
            continue
        fi
        expect_status 2 "$message" -- merge "$file" --csv out.csv
        expect_status 2 "$message" -- render --resume "$file" --csv out.csv
    done <"$WORK/classes"
}
crafted seed 20
crafted image_seed 30
crafted cubic_seed 33

# The Python side, where scripts/test installed it (under CI it must be there).
if [ -x "$python" ] || [ -n "${CI:-}" ]; then
    expect_status 2 "knot_count, slot_count, has_tail, snapshots or ray_values are out of range" -- plot \
        "$WORK/crafted_seed/negative_knot_count_matching.tlp" --out plot.png
    expect_status 2 "do not add up to its ray_values" -- plot \
        "$WORK/crafted_image_seed/image_knots_beyond_values.tlp" --out plot.png
    if "$TRACKLAB" plot "$WORK/image_seed.tlp" --out "$WORK/image_seed.png" 2>"$WORK/plot.err" &&
        [ -s "$WORK/image_seed.png" ]; then
        pass
    else
        fail "tracklab plot of an image run's partial: $(cat "$WORK/plot.err")"
    fi
    sed 's/^# width: 4$/# width: 1000000000000/' "$WORK/seed.csv" >"$WORK/wide.csv"
    expect_status 2 "metadata size 1000000000000 x 4 is not a plane tracklab makes" -- plot \
        "$WORK/wide.csv" --out plot.png
else
    echo "the Python checks need $python (scripts/test installs it)"
fi
finish
