#!/usr/bin/env python3
"""Analytic reference values of tracklab's transmittance estimators.

For every configuration of a W x H plane this writes the exact mean, variance, log10
variance and cost of an estimator on [0, 1], the predicted relative standard deviation of
an N-sample variance, the skewness of the N-sample mean and variance, and the flags of the
bounding and non-negative regions, all from closed forms:

    rrt             residual ratio tracking (x mubar, y mu_c): the Poisson-process moments
                    E[(Y/T)^k] = exp( int sum_{j=2..k} C(k,j) (-(mu - mu_c))^j / mubar^(j-1) )
                    (Novak, Selle, Jarosz 2014), this file;
    delta, weighted-delta, next-flight, ray-marching, jackknife: the closed forms in
                    scripts/reference_estimators.py (their docstrings give the formulas).

The profile integrals are composite Gauss-Legendre quadrature straight from the profile
definitions. The script shares no code with the C program and needs only numpy.

    reference.py [--estimator NAME] --profile NAME|FILE.csv [--transmittance T|none]
                 [--size WxH] [--x LO:HI] [--y LO:HI] [--samples N] --out FILE.csv
    reference.py --committed-set DIR

--mubar, --mu-c and --steps are aliases of --x / --y for the estimators with those
parameters; --estimator defaults to rrt.
"""

import argparse
import decimal
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

import reference_estimators as est
from reference_estimators import DIGITS, gauss_legendre

# Committed reference set (tests/reference/<estimator>/, written by --committed-set). The
# ctest suite runs the C program with exactly these parameters: change both together.
# The sizes are chosen so that no pixel centre lies exactly on a bounding or non-negative
# line for any built-in profile (write_committed_set checks this).
COMMITTED_TRANSMITTANCES = {"T25": 0.25, "T05": 0.05}  # file suffix -> T
COMMITTED_SAMPLES = 20000
# rrt, weighted-delta, next-flight: mubar (x) and mu_c (y) both over 0:mu_max.
COMMITTED_WIDTH = 20
COMMITTED_HEIGHT = 16
# delta: one row, mubar over 0:2 mu_max.
COMMITTED_DELTA_WIDTH = 20
COMMITTED_DELTA_MUBAR = 2.0  # x mu_max
# ray-marching, jackknife: one row, steps 1..16, one column each.
COMMITTED_STEPS = (1, 16)

# Quadrature for the built-in shapes: uniform panels (their edges include z = 0.5,
# where the step jumps) with QUAD_POINTS Gauss-Legendre points on each
# (reference_estimators.QUAD_POINTS = 8).
QUAD_PANELS = 8192

# Digits for the alternating sums of the skewness columns (they cancel up to ~40 digits
# when W is nearly constant).
SKEW_DIGITS = DIGITS  # 80

# Above this exponent exp() would overflow a double (ln(DBL_MAX) = 709.78).
EXP_LIMIT = 700.0


# ---------------------------------------------------------------- profiles

def _gauss(z, centre, width):
    return np.exp(-(z - centre) ** 2 / (2.0 * width ** 2))


@dataclass(frozen=True)
class Shape:
    """A built-in shape g(z) on [0, 1], where it attains its extrema, and its interior
    turning points (g is monotone between them: a level crosses each piece at most once)."""
    g: Callable[[np.ndarray], np.ndarray]
    argmin: float
    argmax: float
    turns: tuple = ()


# The extrema are known analytically; evaluating g there gives min and max exactly as
# the formula (with its double constants) defines them, e.g. cos: 1 - 0.9 at z = 0.1.
SHAPES = {
    "const": Shape(lambda z: np.ones_like(z), 0.0, 0.0),
    "ramp_up": Shape(lambda z: z, 0.0, 1.0),
    "ramp_down": Shape(lambda z: 1.0 - z, 1.0, 0.0),
    "step": Shape(lambda z: np.where(z < 0.5, 0.25, 1.0), 0.0, 0.5),
    "bump": Shape(lambda z: 0.1 + _gauss(z, 0.5, 0.1), 0.0, 0.5, (0.5,)),
    "spike": Shape(lambda z: 0.05 + _gauss(z, 0.32, 0.02), 1.0, 0.32, (0.32,)),
    "hole": Shape(lambda z: 1.0 - 0.9 * _gauss(z, 0.5, 0.1), 0.5, 0.0, (0.5,)),
    "cos": Shape(lambda z: 1.0 + 0.9 * np.cos(10.0 * np.pi * z), 0.1, 0.0,
                 tuple(k / 10 for k in range(1, 10))),
    "expfall": Shape(lambda z: np.exp(-5.0 * z), 1.0, 0.0),
}


@dataclass(frozen=True)
class Profile:
    """Extinction mu(z) on [0, 1] with the panel edges to integrate it on (the step's
    jump and a table's knots are edges) and its turning points."""
    mu: Callable[[np.ndarray], np.ndarray]
    edges: np.ndarray
    mu_min: float
    mu_max: float
    turns: tuple = ()


def integrate(f, edges):
    """int_0^1 f by composite Gauss-Legendre on the given panels."""
    x, w = gauss_legendre(edges)
    return math.fsum(w * f(x))


def scale_for(f, edges, transmittance):
    """Factor s with int_0^1 s f = -ln T; 1 when transmittance is None."""
    if transmittance is None:
        return 1.0
    return -math.log(transmittance) / integrate(f, edges)


def builtin_profile(name, transmittance):
    """Built-in shape scaled to the transmittance (or left as is for None)."""
    shape = SHAPES[name]
    edges = np.linspace(0.0, 1.0, QUAD_PANELS + 1)
    assert 0.5 in edges  # the step's discontinuity must be a panel edge
    s = scale_for(shape.g, edges, transmittance)
    g_at = lambda z: float(shape.g(np.array([z]))[0])
    return Profile(mu=lambda z: s * shape.g(z), edges=edges,
                   mu_min=s * g_at(shape.argmin), mu_max=s * g_at(shape.argmax),
                   turns=shape.turns)


def read_knots(path):
    """Knots (z, mu) of a profile file: header 'z,mu', z increasing from 0 to 1; a z given
    twice is a jump (mu is the second value from there on), never at 0 or 1."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().replace(" ", "")
        if header != "z,mu":
            raise ValueError(f"{path}: header must be 'z,mu', not {header!r}")
        rows = [line.split(",") for line in f if line.strip()]
    try:
        z, mu = (np.array(col, dtype=float) for col in zip(*rows))
    except ValueError as e:  # wrong column count or a non-number
        raise ValueError(f"{path}: every line must be 'z,mu' with two numbers") from e
    step = np.diff(z)
    if (len(z) < 2 or z[0] != 0.0 or z[-1] != 1.0 or np.any(step < 0.0) or step[0] == 0.0
            or step[-1] == 0.0 or np.any((step[1:] == 0.0) & (step[:-1] == 0.0))):
        raise ValueError(f"{path}: z must increase from 0 to 1, a z at most twice inside")
    if not np.all(np.isfinite(mu)) or np.any(mu < 0.0):
        raise ValueError(f"{path}: mu must be finite and non-negative")
    return z, mu


def file_profile(path, transmittance):
    """Piecewise-linear profile through the knots of a file, optionally scaled.

    The panels are the knot intervals (so no kink is inside one) cut further at the
    built-ins' uniform grid: the integrands are exponentials of mu, which one Gauss-Legendre
    rule per interval misses where mu climbs steeply across a wide interval (a volume ray
    through a sharp edge).
    """
    z, knots = read_knots(path)
    edges = np.union1d(z, np.linspace(0.0, 1.0, QUAD_PANELS + 1))
    s = scale_for(lambda x: np.interp(x, z, knots), edges, transmittance)
    return Profile(mu=lambda x: s * np.interp(x, z, knots), edges=edges,
                   mu_min=s * float(knots.min()), mu_max=s * float(knots.max()))


def load_profile(spec, transmittance):
    """Profile from a built-in name or a CSV path."""
    if spec in SHAPES:
        return builtin_profile(spec, transmittance)
    if Path(spec).is_file():
        return file_profile(spec, transmittance)
    raise ValueError(f"unknown profile {spec!r}: not a file, and not one of "
                     + ", ".join(SHAPES))


# ----------------------------------------------------------------- moments

def central_moments(profile, orders=(2, 3, 4)):
    """m = int mu and C_j = int (mu - m)^j for the given orders j."""
    x, w = gauss_legendre(profile.edges)
    v = profile.mu(x)
    m = math.fsum(w * v)
    return m, [math.fsum(w * (v - m) ** j) for j in orders]


def residual_moments(m, central, mu_c):
    """R_j = int (mu - mu_c)^j, j = 2, 3, 4, by the binomial shift of the C_j.

    Shifting central moments keeps R_j accurate when mu_c is near the mean.
    """
    c2, c3, c4 = central
    d = m - mu_c
    r2 = c2 + d ** 2
    r3 = c3 + 3.0 * c2 * d + d ** 3
    r4 = c4 + 4.0 * c3 * d + 6.0 * c2 * d ** 2 + d ** 4
    return r2, r3, r4


# ---------------------------------------------------- estimator statistics

def log_expm1(a):
    """ln(exp(a) - 1) for a >= 0, finite wherever ln(exp(a) - 1) is (-inf at 0)."""
    with np.errstate(divide="ignore"):
        return a + np.log(-np.expm1(-a))


def exp_tail(x):
    """exp(x) - 1 - x, accurate also for small |x| (series where expm1(x) - x cancels)."""
    x = np.asarray(x, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        out = np.expm1(x) - x
    small = np.abs(x) < 0.5
    xs = x[small]
    term = 0.5 * xs * xs
    total = term.copy()
    for n in range(3, 24):  # 0.5^n / n! < 1e-16 * 0.5^2 / 2 by n = 20
        term = term * xs / n
        total += term
    out[small] = total
    return out


def variance(log_t, a2):
    """Var[Y] = T^2 expm1(A2) and its log10 (finite even where Var overflows)."""
    large = a2 >= EXP_LIMIT
    with np.errstate(over="ignore", divide="ignore"):
        # ln expm1(A2), for large A2 as A2 + ln(-expm1(-A2)); -inf where A2 = 0.
        log_expm1_a2 = np.where(large, log_expm1(a2), np.log(np.expm1(a2)))
        var = np.where(large, np.exp(2.0 * log_t + log_expm1_a2),
                       np.exp(2.0 * log_t) * np.expm1(a2))
    # log10 T^2 as 2 ln T / ln 10: stays finite even if T underflows.
    log10_var = (2.0 * log_t + log_expm1_a2) / math.log(10.0)
    return var, log10_var


def relsd_of_sample_variance(a2, a3, a4, m4, n):
    """Predicted relative standard deviation of the unbiased N-sample variance.

    W = Y / T has log E[W^k] = A_k. Its central fourth moment is
        mu4 = E[W^4] - 4 E[W^3] + 6 E[W^2] - 3
            = expm1(A4) - 4 expm1(A3) + 6 expm1(A2)          (the -3 cancels the 1s)
            = M4 + tail(A4) - 4 tail(A3) + 6 tail(A2),
    with tail(x) = exp(x) - 1 - x and M4 = A4 - 4 A3 + 6 A2 = R4 / mubar^3. The last
    form also removes the cancellation of the terms linear in A_k, which dominates
    when the A_k are small (mu_c near the mean, large mubar).
    Var[s^2] = (mu4 - v^2 (N-3)/(N-1)) / N with v = Var[W] = expm1(A2); the relative
    sd sqrt(Var[s^2]) / v does not depend on T.
    """
    c = (n - 3) / (n - 1)
    ok = a4 < EXP_LIMIT  # then also 2 A2 <= A4 (Cauchy-Schwarz): v^2 is finite
    relsd = np.zeros_like(a2)
    v = np.expm1(a2[ok])
    mu4 = m4[ok] + exp_tail(a4[ok]) - 4.0 * exp_tail(a3[ok]) + 6.0 * exp_tail(a2[ok])
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.sqrt(np.maximum(mu4 - v * v * c, 0.0) / n) / v
    relsd[ok] = np.where(v > 0.0, r, 0.0)  # v == 0: the estimator is exact
    relsd[~ok] = relsd_log_space(a2[~ok], a3[~ok], a4[~ok], n, c)
    return relsd


def relsd_log_space(a2, a3, a4, n, c):
    """relsd where exp(A4) overflows a double, computed through logarithms.

    mu4 and v^2 are then beyond the double range, but their ratio, the relsd, often
    is not, so it is worth computing. E[W^3] <= E[W^4]^(3/4) and E[W^2] <= E[W^4]^(1/2), so once A4 > 700 the terms
    exp(A3), exp(A2) and the constants are below exp(A4) by factors e^-175 or more and
    ln mu4 = A4 (up to the negligible correction below). Then
        ln relsd = (ln(mu4 - c v^2) - ln N) / 2 - ln v,
    ln v = ln expm1(A2) taken in log space too. Only if ln relsd itself exceeds the
    double range is inf written (the sample variance is then meaningless anyway).
    """
    with np.errstate(over="ignore", under="ignore"):
        log_mu4 = a4 + np.log1p(-4.0 * np.exp(a3 - a4) + 6.0 * np.exp(a2 - a4)
                                - 3.0 * np.exp(-a4))
        log_v = log_expm1(a2)
        log_var_n = log_mu4 + np.log1p(-c * np.exp(2.0 * log_v - log_mu4))
        return np.exp(0.5 * (log_var_n - math.log(n)) - log_v)


def sampling_skewness(m, central, mu_c, mubar, n):
    """Skewness of the N-sample mean and of the N-sample variance of Y.

    The 5-sigma tests of the suite assume both are nearly normal. A small relsd of the
    sample variance bounds the kurtosis of the mean, not the skewness of either: a
    configuration can have relsd 0.07 and a sample variance of skewness 1e5 (a rare huge
    sample inflates s^2). With m_j = E[(W - 1)^j], W = Y / T, and X = (W - 1)^2:
        skew(mean) = m_3 / (m_2^1.5 sqrt(N)),
        skew(s^2) ~ skew(X) / sqrt(N) = (m_6 - 3 m_2 m_4 + 2 m_2^3) / ((m_4 - m_2^2)^1.5 sqrt(N)).
    m_j = sum_i C(j,i) (-1)^(j-i) E[W^i], E[W^i] = exp(A_i) from the residual integrals
    R_j (central[] holds C_2..C_6 of mu). The sums cancel badly when W is nearly constant,
    so they are taken in SKEW_DIGITS-digit decimals from the exactly converted R_j.
    Returns (0, 0) where Var[Y] = 0 (the estimator is exact).
    """
    with decimal.localcontext() as ctx:
        ctx.prec = SKEW_DIGITS
        ctx.Emax = decimal.MAX_EMAX
        d = decimal.Decimal(m) - decimal.Decimal(mu_c)
        c = [decimal.Decimal(1), decimal.Decimal(0)] + [decimal.Decimal(x) for x in central]
        # int (-(mu - mu_c))^j = (-1)^j sum_i C(j,i) C_i d^(j-i)
        neg_r = [(-1) ** j * sum(math.comb(j, i) * c[i] * d ** (j - i) for i in range(j + 1))
                 for j in range(7)]
        b = decimal.Decimal(mubar)
        log_ew = [sum((math.comb(k, j) * neg_r[j] / b ** (j - 1) for j in range(2, k + 1)),
                      decimal.Decimal(0)) for k in range(7)]
        ew = [x.exp() for x in log_ew]
        mom = [sum(math.comb(j, i) * (-1) ** (j - i) * ew[i] for i in range(j + 1))
               for j in range(7)]
        return skewness_from_moments(mom, n)


def skewness_from_moments(mom, n):
    """(skew(mean), skew(s^2)) of N samples from the decimal central moments mom[j] =
    E[(W - 1)^j], j = 0..6, of W = Y / E[Y] (as in sampling_skewness); (0, 0) where
    Var[Y] = 0."""
    with decimal.localcontext() as ctx:
        ctx.prec = SKEW_DIGITS
        ctx.Emax = decimal.MAX_EMAX
        if mom[2] <= 0:
            return 0.0, 0.0
        root_n = decimal.Decimal(n).sqrt()
        skew_mean = mom[3] / (mom[2] ** decimal.Decimal(1.5) * root_n)
        var_x = mom[4] - mom[2] ** 2
        if var_x <= 0:
            return float(skew_mean), 0.0
        skew_x = mom[6] - 3 * mom[2] * mom[4] + 2 * mom[2] ** 3
        return float(skew_mean), float(skew_x / (var_x ** decimal.Decimal(1.5) * root_n))


def rrt_table(profile, mubar, mu_c, samples, skewness=True):
    """The reference columns of RRT, vectorized over the plane (arrays (H, W))."""
    m, central = central_moments(profile)
    r2, r3, r4 = residual_moments(m, central, mu_c)
    a2 = r2 / mubar
    a3 = 3.0 * r2 / mubar - r3 / mubar ** 2
    a4 = 6.0 * r2 / mubar - 4.0 * r3 / mubar ** 2 + r4 / mubar ** 3
    var, log10_var = variance(-m, a2)
    relsd = relsd_of_sample_variance(a2, a3, a4, r4 / mubar ** 3, samples)

    table = {
        "ref_mean": np.full_like(mubar, math.exp(-m)),
        "ref_variance": var,
        "ref_log10_variance": log10_var,
        "ref_relsd_variance": relsd,
        "ref_cost": mubar,  # one lookup per tentative collision, E[K] = mubar
    }
    if skewness:
        _, central6 = central_moments(profile, orders=(2, 3, 4, 5, 6))
        skew = np.array([sampling_skewness(m, central6, c, b, samples)
                         for c, b in zip(mu_c.ravel(), mubar.ravel())])
        table["ref_skew_mean"] = skew[:, 0].reshape(mubar.shape)
        table["ref_skew_variance"] = skew[:, 1].reshape(mubar.shape)
    return table


# ------------------------------------------------------- other estimators

@dataclass(frozen=True)
class Axis:
    """A plane axis: the estimator's parameter (CSV column, as the C program names it)."""
    name: str
    integer: bool
    default: Callable[[Profile], tuple]  # (lo, hi) of the committed set for a profile


@dataclass(frozen=True)
class Estimator:
    name: str          # on the command line
    directory: str     # tests/reference/<directory>/
    x: Axis
    y: Optional[Axis]  # None: a one-row plane
    flags: tuple       # flag columns
    size: tuple        # committed (and default) W x H
    moments: Optional[Callable] = None  # (profile, log T, x, y) -> est.Moments; None: rrt


def residual_flags(profile, mubar, mu_c):
    """Majorant of |mu - mu_c| (bounding) and weights >= 0 (non-negative)."""
    return {"bounding": mubar >= np.maximum(profile.mu_max - mu_c, mu_c - profile.mu_min),
            "nonnegative": mubar >= profile.mu_max - mu_c}


def residual_lines(profile, mu_c):
    return [profile.mu_max - mu_c, mu_c - profile.mu_min]


def delta_flags(profile, mubar, _):
    return {"bounding": mubar >= profile.mu_max}


MUBAR = Axis("mubar", False, lambda p: (0.0, p.mu_max))
MU_C = Axis("mu_c", False, lambda p: (0.0, p.mu_max))
DELTA_MUBAR = Axis("mubar", False, lambda p: (0.0, COMMITTED_DELTA_MUBAR * p.mu_max))
STEPS = Axis("steps", True, lambda p: COMMITTED_STEPS)
STEPS_SIZE = (COMMITTED_STEPS[1] - COMMITTED_STEPS[0] + 1, 1)
RESIDUAL_FLAGS = ("bounding", "nonnegative")

ESTIMATORS = {e.name: e for e in [
    Estimator("rrt", "rrt", MUBAR, MU_C, RESIDUAL_FLAGS,
              (COMMITTED_WIDTH, COMMITTED_HEIGHT)),
    Estimator("delta", "delta", DELTA_MUBAR, None, ("bounding",),
              (COMMITTED_DELTA_WIDTH, 1), lambda p, t, x, y: est.delta_moments(p, x)),
    Estimator("weighted-delta", "weighted_delta", MUBAR, MU_C, RESIDUAL_FLAGS,
              (COMMITTED_WIDTH, COMMITTED_HEIGHT), est.weighted_delta_moments),
    Estimator("next-flight", "next_flight", MUBAR, MU_C, RESIDUAL_FLAGS,
              (COMMITTED_WIDTH, COMMITTED_HEIGHT), est.next_flight_moments),
    Estimator("ray-marching", "ray_marching", STEPS, None, (), STEPS_SIZE,
              lambda p, t, x, y: est.ray_marching_moments(p, int(x))),
    Estimator("jackknife", "jackknife", STEPS, None, (), STEPS_SIZE,
              lambda p, t, x, y: est.jackknife_moments(p, int(x))),
]}
NO_CLOSED_FORMS = ("power-series", "unbiased-ray-marching")


def flags_of(estimator, profile, x, y):
    if not estimator.flags:
        return {}
    rule = delta_flags if estimator.y is None else residual_flags
    return {k: v.astype(int) for k, v in rule(profile, x, y).items()}


def line_margin(estimator, profile, x, y):
    """Smallest |x - line| / mu_max over the pixels, for the lines of the flags."""
    if not estimator.flags:
        return math.inf
    lines = [profile.mu_max] if estimator.y is None else residual_lines(profile, y)
    return min(float(np.min(np.abs(x - line))) for line in lines) / profile.mu_max


def skewness_of(central, samples):
    """skewness_from_moments, NaN without closed forms. Also NaN for the sample variance
    where (W - 1)^2 is constant to the moments' accuracy (a symmetric two-point W, as ray
    marching of the step with the jump mid-stratum): the first-order skewness skew(X)/sqrt(N)
    is 0/0 there, and the sample variance, whose fluctuation is then of second order
    (chi-square like), is far from normal."""
    if central is None:
        return math.nan, math.nan
    skew_mean, skew_variance = skewness_from_moments(central, samples)
    with decimal.localcontext() as ctx:
        ctx.prec, ctx.Emax = SKEW_DIGITS, decimal.MAX_EMAX
        if central[2] > 0 and central[4] - central[2] ** 2 <= central[2] ** 2 / 10 ** 12:
            return skew_mean, math.nan
    return skew_mean, skew_variance


def moments_table(estimator, profile, x, y, samples, skewness=True):
    """The reference columns of a non-RRT estimator from its per-configuration Moments."""
    log_t = -central_moments(profile)[0]
    ys = y if y is not None else np.zeros_like(x, dtype=float)
    res = [estimator.moments(profile, log_t, xv, yv) for xv, yv in zip(x.ravel(), ys.ravel())]
    col = lambda f: np.array([f(r) for r in res], dtype=float).reshape(x.shape)
    log_mean, a2 = col(lambda r: r.log_mean), col(lambda r: r.a2)
    var, log10_var = variance(log_mean, a2)
    if res[0].a3 is not None:
        relsd = relsd_of_sample_variance(a2, col(lambda r: r.a3), col(lambda r: r.a4),
                                         col(lambda r: r.m4), samples)
    else:
        relsd = np.full_like(a2, math.nan)
    mean = np.array([math.exp(v) for v in log_mean.ravel()]).reshape(x.shape)  # as rrt's T
    table = {"ref_mean": mean, "ref_variance": var,
             "ref_log10_variance": log10_var, "ref_relsd_variance": relsd,
             "ref_cost": col(lambda r: r.cost)}
    if skewness:
        skew = np.array([skewness_of(r.central, samples) for r in res])
        table["ref_skew_mean"] = skew[:, 0].reshape(x.shape)
        table["ref_skew_variance"] = skew[:, 1].reshape(x.shape)
    return table


# ------------------------------------------------------------------- plane

def axis_values(lo, hi, count, integer, downwards=False):
    """Pixel centres as the C program places them (x left to right, y downwards)."""
    i = np.arange(count)
    if integer:
        v = lo + np.floor((i + 0.5) * (hi - lo + 1.0) / count)
        return (hi + lo - v if downwards else v).astype(np.int64)
    t = (i + 0.5) / count * (hi - lo)
    return hi - t if downwards else lo + t


def columns(estimator):
    params = ([estimator.y.name] if estimator.y else []) + [estimator.x.name]
    return (["ix", "iy"] + params + ["samples", "ref_mean", "ref_variance",
            "ref_log10_variance", "ref_relsd_variance", "ref_cost"]
            + list(estimator.flags) + ["ref_skew_mean", "ref_skew_variance"])


def plane_axes(estimator, profile, size, x_range, y_range):
    """(x, y) pixel values, shape (H, W); y None for a one-row estimator."""
    width, height = size
    x_lo, x_hi = x_range or estimator.x.default(profile)
    if estimator.x.integer:
        if x_lo != math.floor(x_lo) or x_hi != math.floor(x_hi) or x_lo < 1 or x_hi < x_lo:
            raise ValueError(f"{estimator.x.name} {x_lo:g}:{x_hi:g} must be whole numbers "
                             ">= 1, LO <= HI")
        if width > x_hi - x_lo + 1:
            raise ValueError(f"{width} columns, but {estimator.x.name} {x_lo:g}:{x_hi:g} "
                             "has fewer values")
    x_1d = axis_values(x_lo, x_hi, width, estimator.x.integer)
    if estimator.x.name == "mubar" and np.any(x_1d <= 0.0):
        raise ValueError("every pixel centre needs mubar > 0")
    if estimator.y is None:
        if height != 1:
            raise ValueError(f"{estimator.name} has one axis: give --size {width}x1")
        if y_range is not None:
            raise ValueError(f"{estimator.name} has no y axis")
        return x_1d[None, :], None
    y_lo, y_hi = y_range or estimator.y.default(profile)
    y_1d = axis_values(y_lo, y_hi, height, estimator.y.integer, downwards=True)
    return np.meshgrid(x_1d, y_1d)


def plane_table(estimator, profile, size, x_range, y_range, samples, skewness=True):
    """All columns of the CSV as arrays of shape (H, W): row iy, column ix.

    skewness=False leaves out the two skewness columns, which take high-precision
    arithmetic per configuration (seconds for a test plane, minutes for 256 x 256).
    """
    x, y = plane_axes(estimator, profile, size, x_range, y_range)
    iy, ix = np.indices(x.shape)
    if estimator.moments is None:
        table = rrt_table(profile, x, y, samples, skewness)
    else:
        table = moments_table(estimator, profile, x, y, samples, skewness)
    table.update({"ix": ix, "iy": iy, estimator.x.name: x,
                  "samples": np.full_like(ix, samples)})
    if estimator.y is not None:
        table[estimator.y.name] = y
    table.update(flags_of(estimator, profile, x, y))
    return table, line_margin(estimator, profile, x, y)


def format_value(x):
    """Integers as is, floats with 17 significant digits (inf as 'inf', NaN as 'nan')."""
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return "%.17g" % x


def write_csv(path, estimator, table, render=None):
    """Write the table, rows iy outer and ix inner; render: the tracklab render options of
    the same plane, as a '# render: ...' line first (the test suite renders with them)."""
    names = columns(estimator)
    flat = [table[name].ravel() for name in names]  # C order: iy outer, ix inner
    with open(path, "w", encoding="utf-8", newline="\n") as f:
        if render:
            f.write(f"# render: {render}\n")
        f.write(",".join(names) + "\n")
        for row in zip(*flat):
            f.write(",".join(format_value(x) for x in row) + "\n")


# --------------------------------------------------------------------- CLI

def parse_range(text):
    lo, sep, hi = text.partition(":")
    if not sep:
        raise argparse.ArgumentTypeError(f"expected LO:HI, got {text!r}")
    return float(lo), float(hi)


def parse_size(text):
    w, sep, h = text.lower().partition("x")
    if not sep or int(w) < 1 or int(h) < 1:
        raise argparse.ArgumentTypeError(f"expected WxH, got {text!r}")
    return int(w), int(h)


DEFAULT_T = object()  # --transmittance not given (None already means 'none')


def parse_transmittance(text):
    if text.lower() == "none":
        return None
    t = float(text)
    if not 0.0 < t < 1.0:
        raise argparse.ArgumentTypeError("transmittance must lie in (0, 1)")
    return t


def parse_samples(text):
    n = int(text)
    if n < 2:
        raise argparse.ArgumentTypeError("samples must be >= 2")
    return n


def write_plane(estimator, spec, transmittance, size, x_range, y_range, samples, out):
    """Reference CSV of one plane; the axes default to the committed ones."""
    profile = load_profile(spec, transmittance)
    table, _ = plane_table(estimator, profile, size or estimator.size, x_range, y_range,
                           samples)
    write_csv(out, estimator, table)


def committed_render_options(estimator):
    """The options that make tracklab render a committed plane: its size, the axes where
    they differ from the program's defaults (0:mu_max, delta's 0:2 mu_max, steps 1:32)."""
    w, h = estimator.size
    options = [f"--size {w}x{h}"]
    if estimator.x.name == "steps":
        options.append(f"--steps {COMMITTED_STEPS[0]}:{COMMITTED_STEPS[1]}")
    options.append(f"--samples {COMMITTED_SAMPLES}")
    return " ".join(options)


def write_committed_set(directory):
    """Every estimator with closed forms, every built-in profile at every committed T:
    DIR/<estimator>/<profile>_<suffix>.csv."""
    for estimator in ESTIMATORS.values():
        sub = Path(directory) / estimator.directory
        sub.mkdir(parents=True, exist_ok=True)
        for name in SHAPES:
            for suffix, t in COMMITTED_TRANSMITTANCES.items():
                profile = load_profile(name, t)
                table, margin = plane_table(estimator, profile, estimator.size, None, None,
                                            COMMITTED_SAMPLES)
                if margin < 1e-6:  # a pixel centre (nearly) on a flag line
                    raise ValueError(f"{estimator.name} {name} T={t}: a pixel centre lies "
                                     f"{margin:.3g} mu_max from a flag line")
                write_csv(sub / f"{name}_{suffix}.csv", estimator, table,
                          committed_render_options(estimator))


def axis_option(args, estimator, axis, generic):
    """The range given for an axis: --x/--y or the parameter's own option."""
    given = {o: getattr(args, o.lstrip("-").replace("-", "_"))
             for o in ("--mubar", "--mu-c", "--steps")}
    own = axis and "--" + axis.name.replace("_", "-")
    ranges = [r for r in (generic, given.get(own)) if r is not None]
    if len(ranges) > 1:
        raise ValueError(f"give {own} or its alias, not both")
    return ranges[0] if ranges else None


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--profile", help="built-in name (" + ", ".join(SHAPES)
                      + ") or a CSV file with header z,mu (piecewise linear)")
    what.add_argument("--committed-set", metavar="DIR",
                      help="write the committed reference set into DIR/<estimator>/")
    p.add_argument("--estimator", default="rrt",
                   help="one of " + ", ".join(ESTIMATORS) + " (default %(default)s)")
    p.add_argument("--transmittance", type=parse_transmittance, default=DEFAULT_T,
                   help="scale the profile so that T = exp(-int mu) is this; 'none' "
                   "keeps the values (default: 0.25 for built-ins, none for files)")
    p.add_argument("--size", type=parse_size,
                   help="plane size WxH (default: the committed size, "
                   f"{COMMITTED_WIDTH}x{COMMITTED_HEIGHT} for rrt)")
    p.add_argument("--x", type=parse_range, help="x axis LO:HI (default: the committed "
                   "axis, 0:mu_max for mubar; a negative LO needs the form --x=LO:HI)")
    p.add_argument("--y", type=parse_range, help="y axis LO:HI (default 0:mu_max)")
    p.add_argument("--mubar", type=parse_range, help="alias of the mubar axis' --x")
    p.add_argument("--mu-c", type=parse_range, help="alias of the mu_c axis' --y")
    p.add_argument("--steps", type=parse_range, help="alias of the steps axis' --x")
    p.add_argument("--samples", type=parse_samples, default=COMMITTED_SAMPLES,
                   help="N of the sample variance (default %(default)s)")
    p.add_argument("--out", help="output CSV (with --profile)")
    args = p.parse_args(argv)

    if args.committed_set:
        write_committed_set(args.committed_set)
        return 0
    if not args.out:
        p.error("--profile needs --out")
    if args.estimator in NO_CLOSED_FORMS:
        p.error(f"{args.estimator} has no closed forms beyond its cost")
    if args.estimator not in ESTIMATORS:
        p.error(f"unknown estimator {args.estimator!r}: not one of " + ", ".join(ESTIMATORS))
    estimator = ESTIMATORS[args.estimator]
    t = args.transmittance
    if t is DEFAULT_T:
        t = 0.25 if args.profile in SHAPES else None
    try:
        params = {a.name for a in (estimator.x, estimator.y) if a}
        for option, name in (("mubar", "mubar"), ("mu_c", "mu_c"), ("steps", "steps")):
            if getattr(args, option) is not None and name not in params:
                raise ValueError(f"{estimator.name} has no parameter {name}")
        x_range = axis_option(args, estimator, estimator.x, args.x)
        y_range = axis_option(args, estimator, estimator.y, args.y)
        write_plane(estimator, args.profile, t, args.size, x_range, y_range, args.samples,
                    args.out)
    except (OSError, ValueError) as e:
        print(f"reference.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
