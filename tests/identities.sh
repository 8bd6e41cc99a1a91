#!/usr/bin/env bash
# Identities between estimators on common random numbers (--stream), and configurations the
# closed forms call exact:  identities.sh TRACKLAB
#
# - weighted delta tracking with mu_c = 0 and a bounding mubar is delta tracking decision for
#   decision: on delta's stream, the same mean, variance and cost bit for bit;
# - power series with Poisson orders is residual ratio tracking: on RRT's stream, the same
#   lookups (cost bit for bit) and the same weights up to rounding. With mu_c = 0 and mubar
#   at least twice mu_max every factor lies in [1/2, 1], so a weight of K factors differs by
#   at most 12 (K + 1) u relatively (u = 2^-53, both in double); the means by 12 u (cost + 1)
#   plus each run's summation error, at most 1100 u (a chunk of 1024 sums, then the merges);
# - zero variance: RRT and weighted delta with mu_c = mu on a constant medium, the power
#   series with mubar + mu_c = mu, ray marching, the jackknife and unbiased ray marching on a
#   constant medium. Every sample is the same number up to rounding: the sample sd and the
#   mean's error lie within the rounding column's relative bound (|zscore| <= 1), and the
#   variance is exactly 0 where nothing rounds.
. "$(dirname "$0")/lib.sh"

render() { # OUTPUT ARGS...
    local out=$1
    shift
    "$TRACKLAB" render --quiet --samples 8192 --seed 5 --csv "$WORK/$out" "$@" || fail "render $*"
}

# mu_max of a profile at a transmittance, from a rendered plane's metadata.
render probe.csv --estimator delta --profile bump --transmittance 0.05 --size 2x1
mu_max=$(csv_meta "$WORK/probe.csv" mu_max)
double() { awk -v a="$1" -v f="$2" 'BEGIN { printf "%.17g", a * f }'; }

# Weighted delta = delta.
render wd.csv --estimator weighted-delta --stream delta --profile bump --transmittance 0.05 \
    --size 12x1 --mubar "$mu_max:$(double "$mu_max" 3)" --mu-c -1:1
render delta.csv --estimator delta --profile bump --transmittance 0.05 \
    --size 12x1 --mubar "$mu_max:$(double "$mu_max" 3)"
if [ "$(csv_columns "$WORK/wd.csv" mu_c | sort -u)" = 0 ] &&
    cmp -s <(csv_columns "$WORK/wd.csv" mubar mean variance cost) \
        <(csv_columns "$WORK/delta.csv" mubar mean variance cost); then
    pass
else
    fail "weighted delta (mu_c = 0, bounding) on delta's stream is not delta tracking"
fi

# Poisson-order power series = RRT with Poisson sampling.
range=(--mubar "$(double "$mu_max" 2):$(double "$mu_max" 4)" --mu-c -1:1)
render ps.csv --estimator power-series --sampling poisson --stream rrt --precision double \
    --profile bump --transmittance 0.05 --size 12x1 "${range[@]}"
render rrt.csv --estimator rrt --sampling poisson --precision double --profile bump \
    --transmittance 0.05 --size 12x1 "${range[@]}"
if cmp -s <(csv_columns "$WORK/ps.csv" mubar cost) <(csv_columns "$WORK/rrt.csv" mubar cost); then
    pass
else
    fail "power series (poisson) on RRT's stream looks up other points than RRT"
fi
if paste -d' ' <(csv_columns "$WORK/ps.csv" mean cost) <(csv_columns "$WORK/rrt.csv" mean) |
    awk '{ u = 2 ^ -53; limit = (12 * ($2 + 1) + 2 * 1100) * u * $1
           if (!($1 > 0) || ($1 - $3 > limit || $3 - $1 > limit)) {
               printf "means %.17g and %.17g differ beyond %.3g\n", $1, $3, limit > "/dev/stderr"; bad = 1 } }
         END { exit bad }'; then
    pass
else
    fail "power series (poisson) and RRT means differ beyond rounding"
fi
closed_forms=(ref_mean ref_variance ref_relsd_variance ref_cost ref_cost_variance)
if cmp -s <(csv_columns "$WORK/ps.csv" "${closed_forms[@]}") \
    <(csv_columns "$WORK/rrt.csv" "${closed_forms[@]}"); then
    pass
else
    fail "power series (poisson) has other closed forms than RRT's"
fi

# Zero variance. For the constant medium at T = 1/4, mu = ln 4; an axis LO:HI of one
# configuration sits at (LO + HI) / 2, exactly V for 0:2V.
mu=1.3862943611198906
two_mu=2.7725887222397811
exact() { # NAME ARGS...
    local name=$1
    shift
    render exact.csv --profile const --transmittance 0.25 "$@"
    if csv_columns "$WORK/exact.csv" mean variance zscore rounding |
        awk '$2 > ($4 * $1) ^ 2 || !($3 >= -1 && $3 <= 1) { bad = 1 } END { exit bad }'; then
        pass
    else
        fail "$name is not exact: $(csv_columns "$WORK/exact.csv" mean variance zscore | head -3)"
    fi
}
exact "rrt (mu_c = mu)" --estimator rrt --size 6x1 --mu-c "0:$two_mu"
exact "rrt (mu_c = mu, poisson)" --estimator rrt --sampling poisson --size 6x1 --mu-c "0:$two_mu"
exact "weighted delta (mu_c = mu)" --estimator weighted-delta --size 6x1 --mu-c "0:$two_mu"
exact "power series (mubar + mu_c = mu)" --estimator power-series --size 1x1 \
    --mubar "0:$mu" --mu-c "0:$mu"
exact "ray marching" --estimator ray-marching --size 8x1
exact "jackknife" --estimator jackknife --size 8x1
exact "unbiased ray marching" --estimator unbiased-ray-marching --size 8x4
exact "rrt (double)" --estimator rrt --size 6x1 --mu-c "0:$two_mu" --precision double
render bits.csv --estimator rrt --profile const --transmittance 0.25 --size 6x1 --mu-c "0:$two_mu"
if [ "$(csv_columns "$WORK/bits.csv" mean variance | sort -u)" = "0.25 0" ]; then
    pass
else
    fail "rrt (mu_c = mu, float) is not exactly 1/4 with no variance"
fi
finish
