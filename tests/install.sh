#!/usr/bin/env bash
# Installing into a prefix: the program runs from there in any directory, with its manual
# page, its OpenVDB module and its plotting package where the program looks for them:
#   install.sh BUILD_DIR [PYTHON]   (PYTHON: the project's, for the plot; skipped without)
set -u
build=$1 python=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }

if cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1; then
    pass
else
    fail "cmake --install: $(tail -n 5 "$work/install.log")"
fi
tracklab=$work/prefix/bin/tracklab
[ -x "$tracklab" ] && pass || fail "no $tracklab"
man_page=$(find "$work/prefix" -name tracklab.1 | head -n 1)
if [ -n "$man_page" ] && cmp -s "$man_page" <("$tracklab" help --man); then
    pass
else
    fail "the installed manual page is missing or not the program's"
fi
package=$work/prefix/share/tracklab/python/tracklab
[ -f "$package/__init__.py" ] && [ -z "$(find "$package" -name __pycache__)" ] && pass ||
    fail "the plotting package is not installed under share/tracklab/python"

# The installed program in an unrelated directory: a render, and the figure module's
# compose step found beside it (where the project's Python is there).
mkdir -p "$work/elsewhere" && cd "$work/elsewhere" || exit 1
if "$tracklab" render -q --profile bump --size 8x8 --samples 1024 --csv plane.csv --exr plane.exr &&
    [ -s plane.csv ] && [ -s plane.exr ]; then
    pass
else
    fail "the installed program does not render"
fi
if "$tracklab" plot --help >/dev/null 2>&1; then pass; else fail "plot --help"; fi
# The OpenVDB reader, a module loaded on first use, found where the install put it; a
# program without its module fails with the module named (exit 1), and does all else.
if env -u TRACKLAB_OPENVDB_MODULE "$tracklab" volumes make cloud --out cloud.vdb &&
    env -u TRACKLAB_OPENVDB_MODULE "$tracklab" volumes cloud.vdb | grep -q '^density: type float'; then
    pass
else
    fail "the installed program does not write and read an OpenVDB file"
fi
cp "$tracklab" "$work/alone"
env -u TRACKLAB_OPENVDB_MODULE "$work/alone" volumes cloud.vdb >/dev/null 2>"$work/alone.err"
status=$?
if [ "$status" -eq 1 ] && [ "$(wc -l <"$work/alone.err")" -eq 1 ] &&
    grep -q 'cannot load the OpenVDB reader tracklab_openvdb.so: .*TRACKLAB_OPENVDB_MODULE' \
        "$work/alone.err" &&
    env -u TRACKLAB_OPENVDB_MODULE "$work/alone" render -q --profile bump --size 2x2 --samples 64 \
        --csv alone.csv; then
    pass
else
    fail "a program without its module: status $status, $(cat "$work/alone.err")"
fi
# Writing a .vdb without the module: exit 1, and nothing left, not even a temporary file.
mkdir "$work/made" && cd "$work/made" || exit 1
env -u TRACKLAB_OPENVDB_MODULE "$work/alone" volumes make cloud --out made.vdb 2>/dev/null
status=$?
if [ "$status" -eq 1 ] && [ -z "$(ls -A)" ]; then
    pass
else
    fail "volumes make without the module: status $status, left: $(ls -A | tr '\n' ' ')"
fi
cd "$work/elsewhere" || exit 1
if [ -n "$python" ] && [ -x "$python" ]; then
    if TRACKLAB_PYTHON=$python "$tracklab" plot plane.csv --out panels.png >"$work/plot.log" 2>&1 &&
        [ -s panels.png ]; then
        pass
    else
        fail "the installed program's plot: $(tail -n 3 "$work/plot.log")"
    fi
fi
# The install stands alone: the prefix moved elsewhere (the original deleted), no
# TRACKLAB_PYTHON, and PATH only what is named. The installed program never uses the build's
# Python or the source tree's python/: with no python3 on PATH it says what it needs (exit
# 1), though the build's .venv is still there; with one (a python3 that runs the project's
# Python, standing for a system Python with the requirements) it plots and composes.
moved=$work/moved
cp -a "$work/prefix" "$moved" && rm -rf "$work/prefix"
tracklab=$moved/bin/tracklab
mkdir -p "$work/empty" "$work/shim"
env -u TRACKLAB_PYTHON PATH="$work/empty" "$tracklab" plot plane.csv --out none.png \
    >/dev/null 2>"$work/stderr"
status=$?
if [ "$status" -eq 1 ] && grep -q "needs a Python with numpy, matplotlib" "$work/stderr" &&
    [ "$(wc -l <"$work/stderr")" -eq 1 ] && [ ! -e none.png ]; then
    pass
else
    fail "plot without a Python: status $status, $(cat "$work/stderr")"
fi
if [ -n "$python" ] && [ -x "$python" ]; then
    printf '#!/bin/sh\nexec "%s" "$@"\n' "$python" >"$work/shim/python3"
    chmod +x "$work/shim/python3"
    if env -u TRACKLAB_PYTHON PATH="$work/shim" "$tracklab" plot plane.csv --out moved.png \
        >"$work/plot.log" 2>&1 && [ -s moved.png ]; then
        pass
    else
        fail "the moved install's plot: $(tail -n 3 "$work/plot.log")"
    fi
    # The composer found from the moved prefix is what is tested, not its drawing: this
    # python3 composes figure 1 alone, small, in PNG (the whole set at the default dpi
    # with its PDFs took most of this test's time).
    mkdir -p "$work/figure-shim"
    printf '#!/bin/sh\nexec "%s" "$@" --figures 1 --dpi 12 --formats png\n' "$python" \
        >"$work/figure-shim/python3"
    chmod +x "$work/figure-shim/python3"
    if "$tracklab" figure --quiet --out set --size 4x3 --samples 64 --plots no &&
        env -u TRACKLAB_PYTHON PATH="$work/figure-shim" "$tracklab" figure --quiet --out set \
            --compose-only >"$work/figure.log" 2>&1 && [ -s set/figure1.png ]; then
        pass
    else
        fail "the moved install's figure --compose-only: $(tail -n 3 "$work/figure.log")"
    fi
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
