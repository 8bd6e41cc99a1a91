#!/usr/bin/env bash
# Adding an estimator is one file and one line: in a copy of the source tree,
#   figure_toy_estimator.sh TRACKLAB PYTHON SOURCE_DIR [BUILD_DIR]
# adds two toy estimators (kernels/estimators/toy_*.h, made from delta.h, and a line each in
# list.h), one declared unbiased and one biased, builds, and checks that tracklab
# estimators (and --json) lists them, that they render, that ctest has their per-estimator
# tests, and that figure 4's table has their rows, the biased one's error Var + N bias^2.
# No consumer may keep its own list of estimators for this to pass. Without the project's
# Python the figure check is skipped (77), a failure when CI is set.
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-}
SOURCE=${2:-}
PREBUILT_FROM=${3:-} # the suite's build directory, whose unchanged objects the copy links
cd "$WORK" || exit 1
if [ -z "$SOURCE" ] || [ ! -f "$SOURCE/kernels/estimators/list.h" ]; then
    echo "figure_toy_estimator: no source tree at '$SOURCE'" >&2
    exit 1
fi

# The copy: the source tree without build outputs (build, build-sanitize, build-fuzz, ...)
# and environments.
mkdir src
tar -C "$SOURCE" --exclude='./build*' --exclude=./.venv --exclude=./.git --exclude=./out \
    -cf - . | tar -C src -xf -
for toy in toy_biased toy_unbiased; do
    upper=$(echo "$toy" | tr a-z A-Z)
    # The toys take the defaults for how plots show them (delta's own label and colour go).
    sed "s/delta/$toy/g; s/DELTA/$upper/g; s/\.name = \"$toy\"/.name = \"$(cli_name $toy)\"/
         /\.short_label = \|\.colour = \|\.marker = /d" \
        src/kernels/estimators/delta.h >"src/kernels/estimators/$toy.h"
done
sed -i 's/\.unbiased = 0,/.unbiased = 1,/' src/kernels/estimators/toy_unbiased.h
printf 'TL_ESTIMATOR(101, toy_biased)\nTL_ESTIMATOR(102, toy_unbiased)\n' \
    >>src/kernels/estimators/list.h

# Unoptimised (the property is what is built, not its speed), and linking the suite's
# objects where they would come out the same: those whose sources include no estimator
# (their dependency files say) and that do not name the source tree (__FILE__, the Python
# paths), which the copy names differently. The rest, some 12 units, is compiled.
reusable=()
if [ -n "$PREBUILT_FROM" ]; then
    while read -r object; do
        [ -f "$object.d" ] && ! grep -q 'kernels/estimators/' "$object.d" &&
            ! grep -qF "$SOURCE/" "$object" && reusable+=("$object")
    done < <(find "$PREBUILT_FROM/CMakeFiles" -path '*/tracklab_*.dir/host/*' -name '*.o')
fi
prebuilt=$(IFS=';' && echo "${reusable[*]}")
if cmake -S src -B src/build -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG=-O0 \
    -DCMAKE_CXX_FLAGS_DEBUG=-O0 ${PYTHON:+-DTRACKLAB_PYTHON="$PYTHON"} \
    -DTRACKLAB_PREBUILT_OBJECTS="$prebuilt" >build.log 2>&1 &&
    cmake --build src/build --parallel 2 --target tracklab >>build.log 2>&1; then
    pass
else
    fail "building the copy with the toys failed: $(tail -n 20 build.log)"
    finish
    exit 1
fi
TOY=$WORK/src/build/tracklab

# Listed, in text and in the descriptor, with the unbiased flag of its file.
listed=$("$TOY" estimators | awk '/^[^ ]/ { print $1 }' | tr '\n' ' ')
case "$listed" in *"toy-biased "*"toy-unbiased "*) pass ;; *) fail "tracklab estimators: $listed" ;; esac
"$TOY" estimators --json descriptors.json && grep -q '"name": "toy-unbiased"' descriptors.json &&
    pass || fail "tracklab estimators --json lacks the toys"

# ctest's per-estimator tests include the toys.
tests=$(ctest --test-dir src/build -N 2>/dev/null | grep -c 'toy_biased\|toy-biased')
[ "$tests" -gt 0 ] && pass || fail "no per-estimator ctest test for toy-biased"

# They render, in figure sets too.
if "$TOY" figure --quiet --out set --estimators toy-biased,toy-unbiased --size 3x2 \
    --samples 64 --plots no 2>stderr; then
    pass
else
    fail "figure --estimators toy-biased,toy-unbiased: $(cat stderr)"
fi

# Figure 4's table has their rows; the biased toy's error counts its bias.
if [ -z "$PYTHON" ] || ! "$PYTHON" -c "import numpy, matplotlib, pandas, PIL" 2>/dev/null; then
    echo "figure_toy_estimator: no project Python at '$PYTHON': figure 4 not checked"
    [ -n "${CI:-}" ] && fail "CI without the project's Python"
    finish
    exit $([ -n "${CI:-}" ] && echo 1 || echo 77)
fi
"$TOY" estimators --json set/estimators.json
if PYTHONPATH=$WORK/src/python "$PYTHON" -m tracklab.figures --data set --out fig --figures 4 --formats png \
    --dpi 20 2>stderr; then
    pass
else
    fail "figure 4 with the toys: $(cat stderr)"
fi
kind() { awk -F, -v e="$1" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    $c["estimator"] == e { print $c["error_kind"] }' fig/figure4_table.csv | sort -u; }
[ "$(kind toy-biased)" = "Var + N bias^2" ] && pass ||
    fail "toy-biased in the table: '$(kind toy-biased)'"
[ "$(kind toy-unbiased)" = "variance" ] && pass ||
    fail "toy-unbiased in the table: '$(kind toy-unbiased)'"
grep -q '"TB efficiency"' fig/figure4.json && pass || fail "figure 4 lacks the toy's panel"
finish
