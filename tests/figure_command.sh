#!/usr/bin/env bash
# tracklab figure as a command: the set for several estimators at one --size (one-row planes
# take its width), options that only some estimators take, refusals before anything is
# written, and --compose-only on planes that exist (with PYTHON, the project's):
#   figure_command.sh TRACKLAB [PYTHON]
. "$(dirname "$0")/lib.sh"
python=${1:-}
cd "$WORK" || exit 1

# delta and the jackknife have one axis: --size 8x6 gives them 8x1 planes; --mu-c is rrt's.
if "$TRACKLAB" figure --quiet --out set --estimators delta,jackknife --size 8x6 \
    --samples 1024 --mu-c 0:3 --plots no; then
    pass
else
    fail "figure --estimators delta,jackknife --size 8x6"
fi
count() { find "$1" -maxdepth 1 -name '*.csv' | wc -l; }
[ "$(count set)" -eq 18 ] && [ "$(count set/delta)" -eq 18 ] && [ "$(count set/jackknife)" -eq 18 ] &&
    pass || fail "planes: $(count set) rrt, $(count set/delta) delta, $(count set/jackknife) jackknife"
[ "$(csv_meta set/bump_T25.csv width)x$(csv_meta set/bump_T25.csv height)" = 8x6 ] &&
    [ "$(csv_meta set/delta/bump_T25.csv width)x$(csv_meta set/delta/bump_T25.csv height)" = 8x1 ] &&
    [ "$(csv_meta set/bump_T25.csv y_hi)" = 3 ] && pass || fail "plane sizes or the mu_c axis"

# Refusals come before any plane is rendered: nothing is written, no directory made.
expect_status 2 "no estimator of the figure set takes --steps" -- figure --out refused \
    --estimators delta --steps 4
expect_status 2 "cannot run in float precision" -- figure --out refused --precision float \
    --size 64x64 --samples 1024
expect_status 2 "unknown estimator" -- figure --out refused --estimators delta,nope

# --compose-only composes from the planes there (needs the project's Python), here at a
# small dpi, in PNG alone and figures 1 and 4 alone (appended by a wrapper: the drawing is
# not what is tested).
if [ -n "$python" ] && [ -x "$python" ] && "$python" -c 'import tracklab.figures' 2>/dev/null; then
    printf '#!/bin/sh\nexec "%s" "$@" --dpi 12 --formats png --figures 1,4\n' "$python" >small-python
    chmod +x small-python
    if TRACKLAB_PYTHON=$WORK/small-python "$TRACKLAB" figure --quiet --out set --compose-only \
        --preview set/preview.png && [ -s set/figure1.png ] && [ -s set/figure4.png ] &&
        [ -s set/figure4_table.csv ] && [ -s set/preview.png ]; then
        pass
    else
        fail "--compose-only"
    fi
fi
expect_status 2 "is not a directory of rendered planes" -- figure --out missing --compose-only
expect_status 2 "must name a .png file" -- figure --out refused --preview p.jpg
expect_status 2 "its directory does not exist" -- figure --out refused --preview nowhere/p.png
finish
