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

pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "FAIL: $*" >&2
}

finish() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
}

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
