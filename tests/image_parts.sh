#!/usr/bin/env bash
# Image runs (render --volume without --ray) in parts: split by tiles and sample ranges and
# merged, in one step or two, they give the one-piece run's data rows byte for byte (and its
# EXR, which holds the CSV's numbers); snapshots merge exactly; a run killed after its first
# checkpoint, or one (or a tile) that ended at fewer samples, resumed from its partial file
# alone (or with the run's options, checked against it) gives the uninterrupted run's rows; parts of
# another volume, majorant grid, density scale, view, size or control are refused with exit
# status 2, one line naming the file and the field, and no output.
#   image_parts.sh TRACKLAB TEST_EXR_MATCHES_CSV
. "$(dirname "$0")/lib.sh"
exr_matches_csv=$1
medium=(--volume cloud --size 12x10 --estimator rrt --majorant-grid 4 --control mean)
run=(render --quiet "${medium[@]}" --samples 5000 --seed 5)

"$TRACKLAB" "${run[@]}" --csv "$WORK/one.csv" --exr "$WORK/one.exr" || fail "one piece"
# same_rows A B: both CSVs have data rows (more than the header), and the same ones.
same_rows() { [ "$(csv_rows "$1" | wc -l)" -gt 1 ] && cmp -s <(csv_rows "$1") <(csv_rows "$2"); }

# 3 tiles (one of them full width) x 2 sample ranges (the last ends mid-chunk).
render_parts "0:5,0:4 5:12,0:4 0:12,4:10" "0:2048 2048:5000" "${run[@]}"
if "$TRACKLAB" merge --quiet "${parts[@]}" --csv "$WORK/merged.csv" --exr "$WORK/merged.exr" &&
    same_rows "$WORK/merged.csv" "$WORK/one.csv" &&
    "$exr_matches_csv" "$WORK/merged.exr" "$WORK/merged.csv" >/dev/null &&
    "$exr_matches_csv" "$WORK/one.exr" "$WORK/one.csv" >/dev/null &&
    [ "$(csv_meta "$WORK/merged.csv" empty_rays)" = "$(csv_meta "$WORK/one.csv" empty_rays)" ] &&
    [ "$(csv_meta "$WORK/merged.csv" image_choice)" = "$(csv_meta "$WORK/one.csv" image_choice)" ]; then
    pass
else
    fail "tiles x ranges of an image merged differ from the one-piece run"
fi
# In two steps: the ranges of each tile to --partial, then the tiles.
tiles=()
for t in 0 1 2; do
    "$TRACKLAB" merge --quiet "${parts[@]:$((2 * t)):2}" --partial "$WORK/tile$t.tlp" ||
        fail "merge the ranges of tile $t"
    tiles+=("$WORK/tile$t.tlp")
done
if "$TRACKLAB" merge --quiet "${tiles[@]}" --csv "$WORK/two_step.csv" &&
    same_rows "$WORK/two_step.csv" "$WORK/one.csv"; then
    pass
else
    fail "an image merged in two steps differs"
fi

# Snapshots, from the parts that begin at sample 0 (2 tiles x 2 ranges).
"$TRACKLAB" "${run[@]}" --snapshots 1024,2048 --csv "$WORK/one_snapshots.csv" ||
    fail "one piece with snapshots"
snap_parts=()
for tile in 0:12,0:4 0:12,4:10; do
    "$TRACKLAB" "${run[@]}" --snapshots 1024,2048 --tile "$tile" --sample-range 0:3072 \
        --partial "$WORK/s_${tile//[:,]/_}_a.tlp" &&
        "$TRACKLAB" "${run[@]}" --tile "$tile" --sample-range 3072:5000 \
            --partial "$WORK/s_${tile//[:,]/_}_b.tlp" ||
        fail "render the snapshot parts of tile $tile"
    snap_parts+=("$WORK/s_${tile//[:,]/_}_a.tlp" "$WORK/s_${tile//[:,]/_}_b.tlp")
done
if "$TRACKLAB" merge --quiet "${snap_parts[@]}" --csv "$WORK/merged_snapshots.csv" &&
    [ "$(csv_rows "$WORK/merged_snapshots.csv" | wc -l)" -eq $((1 + 3 * 12 * 10)) ] &&
    same_rows "$WORK/merged_snapshots.csv" "$WORK/one_snapshots.csv"; then
    pass
else
    fail "merged snapshots of an image differ from the one-piece run's"
fi

# A run that ended at 2048 samples (snapshot 1024 taken), resumed to 5000 from its file
# alone and with the run's options: the run of 5000 with that snapshot.
"$TRACKLAB" "${run[@]}" --snapshots 1024 --csv "$WORK/snap1024.csv" || fail "one piece, snapshot 1024"
"$TRACKLAB" render --quiet "${medium[@]}" --samples 2048 --seed 5 --snapshots 1024 \
    --checkpoint "$WORK/short.tlp" || fail "the run of 2048 samples"
if "$TRACKLAB" render --quiet --resume "$WORK/short.tlp" --samples 5000 --csv "$WORK/resumed.csv" &&
    same_rows "$WORK/resumed.csv" "$WORK/snap1024.csv" &&
    "$TRACKLAB" "${run[@]}" --resume "$WORK/short.tlp" --csv "$WORK/resumed_options.csv" &&
    same_rows "$WORK/resumed_options.csv" "$WORK/snap1024.csv"; then
    pass
else
    fail "an image run of 2048 samples resumed to 5000 differs from the run of 5000"
fi

# The same for a tile: its partial holds only its own rays.
"$TRACKLAB" "${run[@]}" --tile 3:9,2:7 --csv "$WORK/tile.csv" || fail "one tile"
"$TRACKLAB" render --quiet "${medium[@]}" --samples 2048 --seed 5 --tile 3:9,2:7 \
    --partial "$WORK/short_tile.tlp" || fail "the tile of 2048 samples"
if "$TRACKLAB" render --quiet --resume "$WORK/short_tile.tlp" --samples 5000 \
    --csv "$WORK/tile_resumed.csv" && same_rows "$WORK/tile_resumed.csv" "$WORK/tile.csv"; then
    pass
else
    fail "a tile of 2048 samples resumed to 5000 differs from the tile's run of 5000"
fi

# Killed outright after its first checkpoint, resumed from it: the uninterrupted rows.
long=(render --quiet "${medium[@]}" --samples 60000 --seed 5) # about 1 s here
"$TRACKLAB" "${long[@]}" --csv "$WORK/long.csv" || fail "the uninterrupted long run"
"$TRACKLAB" "${long[@]}" --checkpoint "$WORK/killed.tlp" --checkpoint-every 0.1 \
    --csv "$WORK/never.csv" 2>/dev/null &
pid=$!
waited=0
until [ -s "$WORK/killed.tlp" ] || [ $waited -ge 300 ]; do
    sleep 0.05
    waited=$((waited + 1))
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null
status=$?
if [ "$status" -ne 137 ]; then
    fail "the long run was not killed midway (exit $status): no checkpoint seen in time"
elif "$TRACKLAB" render --quiet --resume "$WORK/killed.tlp" --csv "$WORK/long_resumed.csv" &&
    same_rows "$WORK/long_resumed.csv" "$WORK/long.csv"; then
    pass
else
    fail "the killed image run resumed differs from the uninterrupted one"
fi

# Parts of another medium: each refused, naming the file and the field.
first="$WORK/part_0_5_0_4_0_2048.tlp"
other=(render --quiet --samples 5000 --seed 5 --estimator rrt --tile 5:12,0:4 --sample-range 0:2048)
for case in "sphere|--volume sphere --size 12x10 --majorant-grid 4|another medium: the rays' digest" \
    "grid|--volume cloud --size 12x10 --majorant-grid 2|another majorant grid (2, not 4)" \
    "density|--volume cloud --size 12x10 --majorant-grid 4 --density-scale 2|another density scale (2, not 1)" \
    "view|--volume cloud --size 12x10 --majorant-grid 4 --view -z|another view (-z, not +z)" \
    "size|--volume cloud --size 12x11 --majorant-grid 4|another image size (12x11, not 12x10)" \
    "control|--volume cloud --size 12x10 --majorant-grid 4 --control min|another control (min, not mean)" \
    "filter|--volume cloud --size 12x10 --majorant-grid 4 --filter nearest|another filter (nearest, not trilinear)" \
    "camera|--volume cloud --size 12x10 --majorant-grid 4 --filter nearest --camera 2,0.5,0.5:0.5,0.5,0.5:40|another view (camera, not +z)"; do
    IFS='|' read -r name options message <<<"$case"
    # shellcheck disable=SC2086 # the options' words
    "$TRACKLAB" "${other[@]}" $options --partial "$WORK/$name.tlp" || fail "render the $name part"
    expect_status 2 "merge: $WORK/$name.tlp does not belong with $first: $message" -- \
        merge "$first" "$WORK/$name.tlp" --csv out.csv
done
# A camera's image in parts, and resumed from a part alone (the filter and the camera come
# from the file), with each filter (trilinear rays are cubic tables there): the one-piece rows.
for filter in nearest trilinear; do
    camera=(render --quiet --volume cloud --size 12x10 --majorant-grid 4 --filter "$filter"
        --seed 5 --camera 2.2,0.9,1.6:0.5,0.5,0.5:35)
    f=${filter:0:1}
    "$TRACKLAB" "${camera[@]}" --samples 5000 --csv "$WORK/$f.csv" &&
        "$TRACKLAB" "${camera[@]}" --samples 5000 --tile 0:12,0:4 --partial "$WORK/${f}_a.tlp" &&
        "$TRACKLAB" "${camera[@]}" --samples 2048 --tile 0:12,4:10 --partial "$WORK/${f}_b.tlp" &&
        "$TRACKLAB" render --quiet --resume "$WORK/${f}_b.tlp" --samples 5000 \
            --partial "$WORK/${f}_c.tlp" ||
        fail "render the $filter filter's parts"
    if "$TRACKLAB" merge --quiet "$WORK/${f}_a.tlp" "$WORK/${f}_c.tlp" --csv "$WORK/${f}_merged.csv" &&
        same_rows "$WORK/${f}_merged.csv" "$WORK/$f.csv" &&
        { [ "$filter" = trilinear ] ||
            csv_meta "$WORK/${f}_merged.csv" image_choice | grep -q ", filter nearest$"; }; then
        pass
    else
        fail "the $filter filter's camera image in parts differs from the one-piece run"
    fi
done
# A camera looking along +z: its central ray runs along an index axis, yet it is a cubic
# table like the image's others (a partial holds rays of one kind), and merges to its rows.
axis=(render --quiet --volume cloud --density-scale 3 --size 5x5 --majorant-grid 4 --seed 5
    --camera 0.5,0.5,-1.5:0.5,0.5,0.5:30 --samples 2048)
if "$TRACKLAB" "${axis[@]}" --csv "$WORK/axis.csv" --partial "$WORK/axis.tlp" &&
    "$TRACKLAB" merge --quiet "$WORK/axis.tlp" --csv "$WORK/axis_merged.csv" &&
    same_rows "$WORK/axis_merged.csv" "$WORK/axis.csv"; then
    pass
else
    fail "a camera along an axis: its partial does not merge to its rows"
fi
"$TRACKLAB" "${camera[@]/35/36}" --samples 5000 --tile 0:12,4:10 --partial "$WORK/t_d.tlp" ||
    fail "render another camera's part"
expect_status 2 "does not belong with $WORK/t_a.tlp: another camera (2.2,0.9,1.6:0.5,0.5,0.5:36, \
not 2.2,0.9,1.6:0.5,0.5,0.5:35)" -- merge "$WORK/t_a.tlp" "$WORK/t_d.tlp" --csv out.csv
"$TRACKLAB" render --quiet --profile bump --size 12x10 --samples 5000 --partial "$WORK/plane.tlp" ||
    fail "render a plane's part"
# The format's version: 2 for an image run's file (its rays), still 1 for a plane's.
version() { od -An -tu4 -j8 -N4 "$1" | tr -d ' '; }
if [ "$(version "$first")" = 2 ] && [ "$(version "$WORK/plane.tlp")" = 1 ]; then
    pass
else
    fail "format versions $(version "$first") (image) and $(version "$WORK/plane.tlp") (plane), not 2 and 1"
fi
expect_status 2 "another medium (a plane, not an image)" -- merge "$first" "$WORK/plane.tlp" --csv out.csv
expect_status 2 "belongs to another run: another density scale (1, not 3)" -- render --quiet \
    "${medium[@]}" --density-scale 3 --samples 2048 --seed 5 --resume "$WORK/short.tlp" --csv out.csv
expect_status 2 "takes the run from the file: drop --majorant-grid" -- render \
    --resume "$WORK/short.tlp" --majorant-grid 2 --csv out.csv
finish
