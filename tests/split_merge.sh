#!/usr/bin/env bash
# A plane split into tiles and sample ranges, rendered apart and merged, gives the one-piece
# run's data rows byte for byte (and its EXR, which holds the CSV's numbers); parts that do
# not belong together are refused with the part and the mismatch named.
#   split_merge.sh TRACKLAB TEST_EXR_MATCHES_CSV
. "$(dirname "$0")/lib.sh"
exr_matches_csv=$1
run=(render --quiet --profile spike --transmittance 0.05 --size 13x11 --samples 5000 --seed 9)

"$TRACKLAB" "${run[@]}" --csv "$WORK/one.csv" --exr "$WORK/one.exr" || fail "one piece"
same_rows() { cmp -s <(csv_rows "$1") <(csv_rows "$WORK/one.csv"); }

# Tiles x sample ranges: 2 x 2 tiles, each in 3 ranges (the last ends mid-chunk).
render_parts "0:7,0:5 7:13,0:5 0:7,5:11 7:13,5:11" "0:2048 2048:4096 4096:5000" "${run[@]}"
if "$TRACKLAB" merge --quiet "${parts[@]}" --csv "$WORK/merged.csv" --exr "$WORK/merged.exr" &&
    same_rows "$WORK/merged.csv" && "$exr_matches_csv" "$WORK/merged.exr" "$WORK/merged.csv" \
    >/dev/null; then
    pass
else
    fail "tiles x ranges merged differ from the one-piece run"
fi
# Merging in two steps (ranges of each tile to --partial, then the tiles) is the same.
tiles=()
for t in 0 1 2 3; do
    "$TRACKLAB" merge --quiet "${parts[@]:$((3 * t)):3}" --partial "$WORK/tile$t.tlp" ||
        fail "merge the ranges of tile $t"
    tiles+=("$WORK/tile$t.tlp")
done
if "$TRACKLAB" merge --quiet "${tiles[@]}" --csv "$WORK/two_step.csv" && same_rows "$WORK/two_step.csv"; then
    pass
else
    fail "merging in two steps differs"
fi

# Snapshots merge exactly from the parts that begin at sample 0 (2 tiles x 2 ranges); a part
# that begins later holds only pieces of them and is refused.
snap=("${run[@]}" --snapshots 1024,2048)
"$TRACKLAB" "${snap[@]}" --csv "$WORK/one_snapshots.csv" || fail "one piece with snapshots"
snap_parts=()
for tile in 0:13,0:5 0:13,5:11; do
    "$TRACKLAB" "${snap[@]}" --tile "$tile" --sample-range 0:3072 --partial "$WORK/s_${tile//[:,]/_}_a.tlp" &&
        "$TRACKLAB" "${run[@]}" --tile "$tile" --sample-range 3072:5000 --partial "$WORK/s_${tile//[:,]/_}_b.tlp" ||
        fail "render the snapshot parts of tile $tile"
    snap_parts+=("$WORK/s_${tile//[:,]/_}_a.tlp" "$WORK/s_${tile//[:,]/_}_b.tlp")
done
if "$TRACKLAB" merge --quiet "${snap_parts[@]}" --csv "$WORK/merged_snapshots.csv" &&
    [ "$(csv_rows "$WORK/merged_snapshots.csv" | wc -l)" -eq $((1 + 3 * 13 * 11)) ] &&
    cmp -s <(csv_rows "$WORK/merged_snapshots.csv") <(csv_rows "$WORK/one_snapshots.csv") &&
    [ "$(csv_meta "$WORK/merged_snapshots.csv" snapshots)" = 1024,2048 ]; then
    pass
else
    fail "merged snapshots differ from the one-piece run's ($(csv_rows "$WORK/merged_snapshots.csv" | wc -l) rows)"
fi
"$TRACKLAB" "${run[@]}" --tile 0:13,0:5 --sample-range 3072:5000 --snapshots 4096 \
    --partial "$WORK/late_snapshots.tlp" || fail "render a late part with snapshots"
expect_status 2 "holds snapshots of samples 3072:5000, not of the run from sample 0" -- merge \
    "${snap_parts[0]}" "$WORK/late_snapshots.tlp" "${snap_parts[2]}" "${snap_parts[3]}" --csv out.csv
"$TRACKLAB" "${run[@]}" --tile 0:13,5:11 --sample-range 0:3072 --partial "$WORK/no_snapshots.tlp" ||
    fail "render a part without snapshots"
expect_status 2 "holds snapshots at other sample counts than" -- merge "${snap_parts[0]}" \
    "${snap_parts[1]}" "$WORK/no_snapshots.tlp" "${snap_parts[3]}" --csv out.csv

# Parts that do not belong together.
"$TRACKLAB" "${run[@]}" --seed 10 --tile 0:7,0:5 --sample-range 0:2048 --partial "$WORK/seed10.tlp"
expect_status 2 "does not belong with" -- merge "${parts[0]}" "$WORK/seed10.tlp" --csv out.csv
expect_status 2 "another seed (10, not 9)" -- merge "${parts[0]}" "$WORK/seed10.tlp" --csv out.csv
"$TRACKLAB" "${run[@]}" --tile 0:7,0:5 --sample-range 1024:3072 --partial "$WORK/overlap.tlp"
expect_status 2 "overlaps" -- merge "${parts[0]}" "$WORK/overlap.tlp" --csv out.csv
expect_status 2 "samples 2048:4096 are missing" -- merge "${parts[0]}" "${parts[2]}" --csv out.csv
if "$TRACKLAB" merge --quiet --allow-gaps "${parts[0]}" "${parts[2]}" --csv "$WORK/gaps.csv" &&
    grep -q '^# sample_gaps: 2048:4096' "$WORK/gaps.csv"; then
    pass
else
    fail "--allow-gaps did not merge or record the gap"
fi
expect_status 2 "the tiles do not fill the rectangle" -- merge "${parts[0]}" "${parts[9]}" --csv out.csv
cp "${parts[0]}" "$WORK/corrupt.tlp"
printf '\x55' | dd of="$WORK/corrupt.tlp" bs=1 seek=2000 conv=notrunc 2>/dev/null
expect_status 2 "checksum mismatch" -- merge "$WORK/corrupt.tlp" --csv out.csv
head -c 3000 "${parts[0]}" >"$WORK/truncated.tlp"
expect_status 2 "corrupt.tlp" -- merge "$WORK/corrupt.tlp" "${parts[1]}" --csv out.csv
expect_status 2 "checksum mismatch" -- merge "$WORK/truncated.tlp" --csv out.csv
expect_status 2 "not a tracklab partial result" -- merge "$WORK/one.csv" --csv out.csv
expect_status 2 "merge writes nothing without" -- merge "${parts[0]}"
# Sample-range errors of render.
expect_status 2 "A must be a multiple of the chunk size" -- "${run[@]}" --sample-range 5:3000 --partial p.tlp
expect_status 2 "--sample-range '5:3' needs A < B" -- "${run[@]}" --sample-range 5:3 --partial p.tlp
expect_status 2 "B must be a multiple of 1024 or the run's --samples" -- "${run[@]}" --sample-range 0:3000 --partial p.tlp
expect_status 2 "must be a whole number from 0 to 281474976710656" -- "${run[@]}" --sample-range 0:9223372036854775808 --partial p.tlp
expect_status 2 "--tile 0:20,0:5 leaves the 13x11 plane" -- "${run[@]}" --tile 0:20,0:5 --partial p.tlp
# Sample ranges of one tile from different kernel variants (lane widths) do not add up to
# any render bit for bit: refused. Tiles may differ (they are independent).
"$TRACKLAB" render -q --profile bump --size 6x4 --samples 4096 --sample-range 0:2048 --lanes 1 \
    --partial "$WORK/lanes1.tlp"
"$TRACKLAB" render -q --profile bump --size 6x4 --samples 4096 --sample-range 2048:4096 --lanes 16 \
    --partial "$WORK/lanes16.tlp"
expect_status 2 "their sum would match no render bit for bit; render every sample range of a tile with the same --lanes" -- \
    merge "$WORK/lanes1.tlp" "$WORK/lanes16.tlp" --csv out.csv
"$TRACKLAB" render -q --profile bump --size 6x4 --samples 4096 --tile 0:3,0:4 --lanes 1 --partial "$WORK/left.tlp"
"$TRACKLAB" render -q --profile bump --size 6x4 --samples 4096 --tile 3:6,0:4 --lanes 16 --partial "$WORK/right.tlp"
"$TRACKLAB" merge -q "$WORK/left.tlp" "$WORK/right.tlp" --csv "$WORK/tiles.csv" &&
    [ "$(csv_rows "$WORK/tiles.csv" | wc -l)" -eq 25 ] && pass ||
    fail "tiles rendered at different lane widths do not merge"
finish
