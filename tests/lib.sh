# Shared helpers for the shell tests. Each test script is called as
#   SCRIPT TRACKLAB_BINARY [ARGS...]
# and prints "N passed, M failed" at the end.
set -u
TRACKLAB=$1
shift
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
passed=0
failed=0
. "$(dirname "${BASH_SOURCE[0]}")/skip.sh"

pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "FAIL: $*" >&2
}

finish() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}

# The command-line name of an estimator from its identifier: weighted_delta -> weighted-delta.
cli_name() { echo "$1" | tr _ -; }

# plane_size ESTIMATOR WIDTH HEIGHT: WIDTHxHEIGHT, or WIDTHx1 for an estimator whose plane has
# one axis (its line in "tracklab estimators" says "x 1 row").
plane_size() {
    "$TRACKLAB" estimators | awk -v e="$1" -v w="$2" -v h="$3" \
        '/^[^ ]/ && $1 == e { print w "x" (($0 ~ / x 1 row/) ? 1 : h) }'
}

# The CSV's data rows (without the "# key: value" lines).
csv_rows() { grep -v '^#' "$1"; }

# csv_columns FILE NAME...: those columns of the data rows, space-separated, no header.
csv_columns() {
    local file=$1
    shift
    csv_rows "$file" | awk -F, -v names="$*" 'NR == 1 {
            n = split(names, want, " ")
            for (i = 1; i <= NF; i++) column[$i] = i
            for (k = 1; k <= n; k++) if (!(want[k] in column)) { print "no column " want[k] > "/dev/stderr"; exit 1 }
            next
        }
        { line = $column[want[1]]; for (k = 2; k <= n; k++) line = line " " $column[want[k]]; print line }'
}

# csv_meta FILE KEY: the value of a "# KEY: value" line.
csv_meta() { sed -n "s/^# $2: //p" "$1"; }

# expect_status STATUS MESSAGE_PART -- ARGS...: runs tracklab ARGS in an empty directory and
# checks the exit status, that stderr is one line containing MESSAGE_PART, and that no file
# was left behind.
expect_status() {
    local status=$1 part=$2
    shift 3
    local dir="$WORK/case"
    rm -rf "$dir" && mkdir -p "$dir"
    (cd "$dir" && "$TRACKLAB" "$@" >"$WORK/stdout" 2>"$WORK/stderr")
    local got=$?
    local lines
    lines=$(wc -l <"$WORK/stderr")
    if [ "$got" -ne "$status" ]; then
        fail "tracklab $* exited $got, want $status; stderr: $(cat "$WORK/stderr")"
    elif [ "$lines" -ne 1 ] || ! grep -qF -- "$part" "$WORK/stderr"; then
        fail "tracklab $*: want one line with '$part', got: $(cat "$WORK/stderr")"
    elif [ -n "$(ls -A "$dir")" ]; then
        fail "tracklab $* left files: $(ls -A "$dir")"
    else
        pass
    fi
}

# with_deadline SECONDS COMMAND...: runs the command, failing (status 124) if it is still
# running after SECONDS.
with_deadline() {
    local seconds=$1
    shift
    timeout --kill-after=5 "$seconds" "$@"
}

# render_like_reference REFERENCE.csv OUTPUT.csv ESTIMATOR PROFILE T [OPTIONS...]: renders a
# plane with the committed-set parameters of scripts/reference.py (the reference CSV's
# "# render: ..." line) and seed 2014.
render_like_reference() {
    local reference=$1 out=$2 estimator=$3 profile=$4 transmittance=$5
    shift 5
    local options
    options=$(csv_meta "$reference" render)
    [ -n "$options" ] || { echo "$reference has no '# render:' line" >&2; return 1; }
    # shellcheck disable=SC2086 # the options are words
    "$TRACKLAB" render --quiet --estimator "$(cli_name "$estimator")" --profile "$profile" \
        --transmittance "$transmittance" $options --seed 2014 --csv "$out" "$@"
}

# render_parts "TILES" "RANGES" RENDER_ARGS...: renders each tile in each sample range as a
# partial result in $WORK (a render that fails is a failed check), their paths in the
# array `parts`, tile by tile.
render_parts() {
    local tiles=$1 ranges=$2 tile range part
    shift 2
    parts=()
    for tile in $tiles; do
        for range in $ranges; do
            part="$WORK/part_${tile//[:,]/_}_${range/:/_}.tlp"
            "$TRACKLAB" "$@" --tile "$tile" --sample-range "$range" --partial "$part" ||
                fail "render tile $tile, samples $range"
            parts+=("$part")
        done
    done
}

# write_bump_csv FILE: the built-in bump, 0.1 + exp(-(z - 0.5)^2 / 0.02), sampled at 20001
# knots. Linear interpolation misses it by at most h^2/8 max|g''| = (5e-5)^2 / 8 * 100 =
# 3e-8, a relative 3e-7 of its smallest value (0.1); the closed forms put the integrals into
# exponents of up to a few hundred, hence an analytic tolerance of 1e-4 against the bump's.
write_bump_csv() {
    awk 'BEGIN { print "z,mu"; for (i = 0; i <= 20000; i++) { z = i / 20000;
         printf "%.17g,%.17g\n", z, 0.1 + exp(-(z - 0.5) ^ 2 / (2 * 0.01)) } }' >"$1"
}
