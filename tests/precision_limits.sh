#!/usr/bin/env bash
# Inputs where float per-sample arithmetic went wrong, or never finished, give the right answer
# in double or a clear refusal, each within a deadline:  precision_limits.sh TRACKLAB CHECK_PLANE
. "$(dirname "$0")/lib.sh"
check_plane=$1

# The value of column NAME in the first data row of a CSV.
column() {
    grep -v '^#' "$1" | awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i }
                                              NR == 2 { print $c }'
}

# expect_right NAME DEADLINE RENDER OPTIONS...: the render finishes in time, runs in double,
# and its first configuration's mean lies within 5 standard errors of T (the closed-form
# variance), where float put it thousands away.
expect_right() {
    local name=$1 deadline=$2
    shift 2
    if with_deadline "$deadline" "$TRACKLAB" render --quiet --csv "$WORK/$name.csv" "$@" &&
        [ "$(column "$WORK/$name.csv" precision)" = 64 ] &&
        awk -v z="$(column "$WORK/$name.csv" zscore)" 'BEGIN { exit !(z > -5 && z < 5) }'; then
        pass
    else
        fail "$name: precision $(column "$WORK/$name.csv" precision 2>/dev/null), z $(column "$WORK/$name.csv" zscore 2>/dev/null)"
    fi
}

# expect_plane NAME DEADLINE RENDER OPTIONS...: the same for a plane, checked statistically.
expect_plane() {
    local name=$1 deadline=$2
    shift 2
    if with_deadline "$deadline" "$TRACKLAB" render --quiet --csv "$WORK/$name.csv" "$@" &&
        [ "$(column "$WORK/$name.csv" precision)" = 64 ] &&
        "$check_plane" "$WORK/$name.csv" >"$WORK/$name.log" 2>&1; then
        pass
    else
        fail "$name: precision $(column "$WORK/$name.csv" precision 2>/dev/null), $(tail -n 3 "$WORK/$name.log" 2>/dev/null)"
    fi
}

# A weight factor that rounds to a float step (mean 0.19 against 0.25 in float).
expect_right huge_mubar 60 --profile const --mubar 2e7:2.000001e7 --mu-c 0:0.0001 --size 1x1 \
    --samples 16
# Steps that could not move a float x past 0.5 (a hang in float).
expect_right stuck_steps 60 --profile const --mubar 1e8:1.00001e8 --mu-c 0:1 --size 1x1 --samples 2
# A feature narrower than float resolution in z (it vanished in float: mean 1 against 0.25):
# the table runs in double. Estimators that see such a spike need ~1e9 lookups per sample
# (RRT's weights explode below mubar ~ mu_max, and are refused there), so delta tracking,
# whose weights never overflow, checks the run against its closed form.
printf 'z,mu\n0,1\n0.499999999,1\n0.5,1000000000\n0.500000001,1\n1,1\n' >"$WORK/narrow.csv"
expect_plane narrow_spike 60 --estimator delta --profile "$WORK/narrow.csv" \
    --transmittance 0.25 --size 4x1 --mubar 1:8 --samples 20000
# Knot values beyond float's range (every sample was dropped in float).
printf 'z,mu\n0,1e39\n1,2e39\n' >"$WORK/huge.csv"
expect_plane huge_knots 60 --profile "$WORK/huge.csv" --transmittance 0.25 --size 4x4 \
    --samples 20000 --precision auto

# Refusals, at once.
expect_status 2 "round the weight by up to" -- render --profile const --mubar 1e9:2e9 \
    --mu-c 0:1 --size 1x1 --samples 2 --precision float --csv out.csv
expect_status 2 "more than --max-lookups" -- render --profile const --mubar 1e9:2e9 --mu-c 0:1 \
    --size 1x1 --samples 2 --max-lookups 1e8 --csv out.csv
expect_status 2 "leaves the range of double" -- render --profile bump --mubar 0:1e-300 \
    --size 64x64 --samples 4096 --csv out.csv
# A table's jumps (two knots at one z) count half a float step in z each: two of 1000 here.
printf 'z,mu\n0,0\n0.5,0\n0.5,1000\n0.52,1000\n0.52,0\n1,0\n' >"$WORK/jumps.csv"
expect_status 2 "features too narrow for the z resolution of float (a bias of up to 5.96e-05" \
    -- render --estimator delta --profile "$WORK/jumps.csv" --transmittance none --size 2x1 \
    --samples 1024 --precision float --csv out.csv
printf 'z,mu\n0,1e6\n1,1e6\n' >"$WORK/million.csv"
expect_status 2 "is below the double range" -- render --profile "$WORK/million.csv" \
    --transmittance none --csv out.csv

# A tiny transmittance: z-scores stay finite (relative arithmetic), and measured means are
# held against T.
if with_deadline 60 "$TRACKLAB" render --quiet --profile const --transmittance 1e-300 --size 8x8 \
    --samples 2048 --csv "$WORK/tiny.csv" &&
    ! grep -v '^#' "$WORK/tiny.csv" | cut -d, -f12 | grep -q inf; then
    pass
else
    fail "T = 1e-300: an infinite z-score"
fi
finish
