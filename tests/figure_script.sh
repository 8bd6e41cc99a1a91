#!/usr/bin/env bash
# The Python package (python/tracklab) on the real program's outputs:
#   figure_script.sh TRACKLAB_BINARY PYTHON
# PYTHON is the project's virtual environment (.venv/bin/python: numpy, matplotlib, pillow,
# pandas, OpenEXR from scripts/requirements.txt); without it the test is skipped (exit 77).
# Makes one small figure set (tracklab figure, and tracklab render for what figure cannot
# do yet), then runs tests/python/test_figures.py with that set: figures 1-4 with
# manifests, table, layouts, fonts and image sizes, the wrapper scripts/plot_figures.py, and
# the input errors (exit 2, nothing written). Missing and removed planes are
# tests/python/test_compose.py's (figure_compose).
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-}
ROOT="$(cd "$(dirname "$0")/.." && pwd)"

if [ -z "$PYTHON" ] || [ ! -x "$PYTHON" ]; then
    skip "no executable Python given ('$PYTHON'); create the project's .venv" \
        "(scripts/lib.sh, python_env) to run it"
fi
if ! "$PYTHON" -c "import numpy, matplotlib, pandas, PIL" 2>/dev/null; then
    skip "$PYTHON lacks numpy, matplotlib, pandas or pillow (scripts/requirements.txt)"
fi
export POCL_CACHE_DIR=${POCL_CACHE_DIR:-$WORK/pocl}
mkdir -p "$POCL_CACHE_DIR"

# The figure set, rendered by the real program (small and fast: what the figures are tested
# for does not depend on the samples), shared by the tests.
SET="$WORK/data"
if "$PYTHON" -c 'import sys; sys.path.insert(0, sys.argv[1]); import testlib
print(testlib.make_figure_set(sys.argv[2], sys.argv[3], size="16x12", samples=256))' \
    "$ROOT/tests/python" "$TRACKLAB" "$SET" >"$WORK/set.log" 2>&1; then
    pass
    echo "figure_script: figure set from $(tail -n 1 "$WORK/set.log")"
else
    fail "making the figure set failed: $(tail -n 5 "$WORK/set.log")"
    finish
    exit 1
fi

# The figure tests on the same set (the loader's and the plots' run as tests of their own).
export TRACKLAB_FIGURE_SET="$SET"
for test in "$ROOT"/tests/python/test_figures.py; do
    name=$(basename "$test" .py)
    "$PYTHON" "$test" "$TRACKLAB" >"$WORK/$name.out" 2>&1
    status=$?
    summary=$(tail -n 1 "$WORK/$name.out")
    # a skip (77) is no pass: this Python has the packages (checked above)
    if [ "$status" -eq 0 ]; then
        pass
        echo "figure_script: $name: $summary"
    else
        fail "$name (status $status): $(grep -v '^  ' "$WORK/$name.out" | tail -n 8)"
    fi
    grep '^test_.*: note:' "$WORK/$name.out" | sed 's/^/figure_script: /'
done

finish
