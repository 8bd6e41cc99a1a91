#!/usr/bin/env bash
# The kernels most tests share, compiled into the suite's PoCL cache before any other test
# starts (every other test DEPENDS on this one): every estimator's default kernels, float
# and double, with each of its samplings. Tests started together on an empty cache each
# compiled them, since PoCL does not hold back a second build of what it is building. Two
# builds at a time, one per core.
#   kernel_cache.sh TRACKLAB
. "$(dirname "$0")/lib.sh"

# One line per kernel: ESTIMATOR SAMPLING PRECISION.
kernels() {
    "$TRACKLAB" estimators | awk '/^[^ ]/ {
        line = $0
        sub(/.*samplings: /, "", line)
        sub(/;.*/, "", line)
        gsub(/ \(default\)/, "", line)
        n = split(line, s, " ")
        for (i = 1; i <= n; i++) {
            print $1, s[i], "float"
            print $1, s[i], "double"
        }
    }'
}

build_kernel() { # ESTIMATOR SAMPLING PRECISION
    "$TRACKLAB" render --quiet --estimator "$1" --sampling "$2" --precision "$3" \
        --profile const --transmittance 0.5 --size "$(plane_size "$1" 2 2)" --samples 2 \
        --csv "$WORK/$1-$2-$3.csv" 2>"$WORK/$1-$2-$3.err" || {
        echo "kernel_cache: $1 $2 $3: $(cat "$WORK/$1-$2-$3.err")"
        return 1
    }
}
export -f build_kernel plane_size
export TRACKLAB WORK

count=0
while read -r estimator sampling precision; do
    count=$((count + 1))
    echo "$estimator $sampling $precision"
done < <(kernels) >"$WORK/kernels.txt"
if xargs -P 2 -L 1 bash -c 'build_kernel "$@"' _ <"$WORK/kernels.txt"; then
    pass
else
    fail "a shared kernel did not build"
fi
[ "$count" -ge 16 ] && pass || fail "only $count kernels listed: $(cat "$WORK/kernels.txt")"
echo "kernel_cache: $count kernels"
finish
