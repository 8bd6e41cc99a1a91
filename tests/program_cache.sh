#!/usr/bin/env bash
# The program cache (host/cl/program_cache.h): a render keeps its program's binary, the next
# render loads it (-v says so) with the same data rows as a build from source; the default
# directory is $XDG_CACHE_HOME/tracklab/programs, TRACKLAB_PROGRAM_CACHE names another and,
# empty, keeps nothing; a truncated, damaged or misplaced file is removed and built again,
# and a cache that cannot be written never breaks a render; renders started together
# leave one whole file per program.
#   program_cache.sh TRACKLAB
. "$(dirname "$0")/lib.sh"
cd "$WORK" || exit 1
export XDG_CACHE_HOME=$WORK/xdg
unset TRACKLAB_PROGRAM_CACHE

render() { # render CSV ESTIMATOR [ENV...]: -v's lines in CSV.err
    local csv=$1 estimator=$2
    shift 2
    env "$@" "$TRACKLAB" render -v --estimator "$estimator" --profile bump \
        --size "$(plane_size "$estimator" 4 3)" --samples 256 --seed 3 --csv "$csv" \
        2>"$csv.err" </dev/null
}
kept() { grep -q 'the binary kept by an earlier run' "$1.err"; }
same_rows() { cmp -s <(csv_rows "$1") <(csv_rows "$2"); }
programs=$XDG_CACHE_HOME/tracklab/programs
only_file() { find "$1" -name '*.clbin' | head -n 1; }

# Kept in the default directory, loaded by the next run, the same rows as from source.
if render source.csv rrt TRACKLAB_PROGRAM_CACHE= && ! kept source.csv && [ ! -e "$programs" ]; then
    pass
else
    fail "TRACKLAB_PROGRAM_CACHE empty: a binary was kept or the render failed"
fi
if render first.csv rrt && ! kept first.csv && [ -n "$(only_file "$programs")" ] &&
    render second.csv rrt && kept second.csv && same_rows source.csv second.csv; then
    pass
else
    fail "the kept binary: not kept in $programs, not loaded, or other rows"
fi
# an rrt render's programs: its kernels and the loop-cap probe (host/cl/device_runner.c)
count=$(find "$programs" -name '*.clbin' | wc -l)
file=$(ls -S "$programs"/*.clbin | head -n 1) # the kernels' (the probe is the smaller)
size=$(stat -c %s "$file")

# A truncated file, then one with a byte of its binary changed: built again and rewritten.
truncate -s $((size / 2)) "$file"
# (The binary's size may differ from the first: PoCL puts in it every work-group function
# its cache holds by then, and the suite's other tests add some.)
if render truncated.csv rrt && ! kept truncated.csv && same_rows source.csv truncated.csv &&
    render rewritten.csv rrt && kept rewritten.csv; then
    pass
else
    fail "a truncated binary: loaded, or not built and kept again"
fi
offset=$(($(stat -c %s "$file") - 100))
byte=$(od -An -tu1 -j "$offset" -N 1 "$file" | tr -d ' ')
# shellcheck disable=SC2059 # the format is the flipped byte, in octal
printf "\\$(printf %03o $((byte ^ 255)))" | dd of="$file" bs=1 seek="$offset" conv=notrunc 2>/dev/null
if render damaged.csv rrt && ! kept damaged.csv && same_rows source.csv damaged.csv &&
    render after.csv rrt && kept after.csv; then
    pass
else
    fail "a damaged binary: loaded, or not built and kept again"
fi

# Another key's file in this key's place (delta's binary named as rrt's): built again.
render delta.csv delta && cp "$(find "$programs" -name '*.clbin' -newer "$file" | head -n 1)" "$file"
if render misplaced.csv rrt && ! kept misplaced.csv && same_rows source.csv misplaced.csv; then
    pass
else
    fail "another key's binary was loaded"
fi

# A directory that cannot be made (under a regular file): the render works, keeps nothing.
: >plain-file
if render unwritable.csv rrt TRACKLAB_PROGRAM_CACHE="$WORK/plain-file/programs" &&
    same_rows source.csv unwritable.csv; then
    pass
else
    fail "a cache that cannot be written broke the render: $(tail -n 2 unwritable.csv.err)"
fi

# Renders started together on an empty directory: every one works, one whole file per program
# is left, nothing half-written.
for i in 1 2 3; do
    render "together$i.csv" rrt TRACKLAB_PROGRAM_CACHE="$WORK/together" &
done
status=0
for job in $(jobs -p); do wait "$job" || status=1; done
if [ "$status" -eq 0 ] && [ "$(find together -type f | wc -l)" -eq "$count" ] &&
    render together.csv rrt TRACKLAB_PROGRAM_CACHE="$WORK/together" && kept together.csv &&
    same_rows source.csv together.csv; then
    pass
else
    fail "renders started together: status $status, files $(find together -type f | tr '\n' ' ')"
fi
finish
