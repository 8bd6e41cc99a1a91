#!/usr/bin/env python3
"""The power-series estimator's closed-form variance (pseries-cmf, Georgiev et al. 2019),
derived here from the estimator's definition and summed in numpy, against the program's
ref_variance on every built-in profile at T = 25% and 5%:

    PYTHON tests/independent/power_series_variance.py TRACKLAB

With f = lambda + mu_c - mu, a = int f, b = int f^2 over the unit segment, term n is
F_n / (n! P_n) with F_n the product of f at n independent uniform points (term n reusing
term n - 1's), kept with probability P_n (1 up to the fixed order D, then the product of
min(1, lambda / k) over k = D+1..n). Kept terms are nested, so for n <= m
E[I_n I_m F_n F_m] = P_m b^n a^(m-n), and with Y = exp(-lambda - mu_c) sum_n I_n F_n /
(n! P_n):
    E[Y^2] = exp(-2 (lambda + mu_c)) (sum_n b^n / (n!^2 P_n)
                                      + 2 sum_{n<m} b^n a^(m-n) / (n! m! P_n)),
and Var = E[Y^2] - T^2. Nothing here is taken from the C sources: the profiles are the
README's shapes, integrated by composite Simpson on 2^17 intervals. The agreement asked
for, 1e-7 relative, is far above the quadrature's error (below 1e-10 here) and far below
any mistake in a term of the series (a planted 1% in the variance is 1e-2).
"""

import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from estimators import poisson_fixed_order  # noqa: E402
from media import SHAPES, moments_of, render  # noqa: E402

TOLERANCE = 1e-7


def variance(lam, mu_c, tau, m2, threshold):
    c = lam + mu_c
    a, b = c - tau, c * c - 2.0 * c * tau + m2
    d = poisson_fixed_order(lam, threshold)
    count = int(min(1500, 60 + 6 * (b / lam + abs(a) + lam)))
    n = np.arange(count)
    log_fact = np.array([math.lgamma(k + 1.0) for k in n])
    keep = np.where(n > d, np.log(np.minimum(1.0, lam / np.maximum(n, 1))), 0.0)
    log_p = np.cumsum(keep)
    log_row = n * math.log(b) - log_fact - log_p - c  # b^n / (n! P_n), times exp(-c)
    diagonal = np.exp(log_row - log_fact - c)
    # The terms n < m, b^n a^(m-n) / (n! m! P_n) exp(-2c), summed in one pass over the upper
    # triangle, their logarithms added before any exp (each factor alone may overflow).
    m, k = n[None, :], n[None, :] - n[:, None]
    upper = k > 0
    log_a = math.log(abs(a)) if a != 0.0 else -np.inf
    log_terms = np.where(upper, log_row[:, None] + np.where(upper, k, 1) * log_a - log_fact[m] - c, -np.inf)
    signs = np.where((k % 2 == 1) & (a < 0.0), -1.0, 1.0)
    cross = 2.0 * float(np.sum(signs * np.exp(log_terms)))
    return float(np.sum(diagonal) + cross - math.exp(-2.0 * tau))


def main():
    tracklab = sys.argv[1]
    failures = compared = 0
    worst = 0.0
    with tempfile.TemporaryDirectory() as work:
        for shape in SHAPES:
            for t in ("0.25", "0.05"):
                out = os.path.join(work, f"{shape}_{t}.csv")
                meta, rows = render(tracklab, out, "--estimator", "power-series", "--profile",
                                    shape, "--transmittance", t, "--size", "4x3", "--samples",
                                    "16")
                tau, m2 = moments_of(shape, float(meta["profile_scale"]))
                if abs(tau - float(meta["depth"])) > 1e-9 * tau:
                    print(f"FAIL: {shape} T={t}: int mu {tau!r}, program's depth "
                          f"{meta['depth']}", file=sys.stderr)
                    failures += 1
                for r in rows:
                    if not r["mubar"] > 0.0:
                        continue
                    want = variance(r["mubar"], r["mu_c"], tau, m2,
                                    float(meta["cmf_threshold"]))
                    got = r["ref_variance"]
                    compared += 1
                    # E[Y^2] - T^2 cancels: an absolute allowance of 1e-13 T^2 beside it
                    allowed = TOLERANCE * abs(want) + 1e-13 * math.exp(-2.0 * tau)
                    worst = max(worst, abs(got - want) / allowed)
                    if not abs(got - want) <= allowed:
                        failures += 1
                        print(f"FAIL: {shape} T={t} mubar={r['mubar']:.6g} mu_c={r['mu_c']:.6g}:"
                              f" program {got!r}, numpy {want!r}", file=sys.stderr)
    print(f"{compared} configurations compared, {failures} failed (largest difference "
          f"{worst:.3g} of its allowance)")
    return 0 if compared and not failures else 1


if __name__ == "__main__":
    sys.exit(main())
