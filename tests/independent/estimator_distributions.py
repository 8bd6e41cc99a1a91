#!/usr/bin/env python3
"""Every estimator's distribution against its second implementation in numpy
(tests/independent/estimators.py, from the papers), each side with its own random numbers,
on a few configurations (PLANES) at T = 0.7 of three built-in profiles per estimator, the
next three for the next estimator, so that together they cover every profile
(--all-profiles: every estimator on every profile). For unbiased ray marching, which has no
closed-form variance, this is the independent check of its distribution.

    PYTHON tests/independent/estimator_distributions.py TRACKLAB [--planted-bias F]
                                   [--estimators A,B] [--all-profiles]

Per configuration, with n samples a side:
- means: z = (mean_program - mean_numpy) / sqrt(var_p / n + var_np / n + (rounding mean)^2),
  the program's rounding column bounding its arithmetic's relative error;
- variances: (var_p - var_np) / sqrt((var_p r_p)^2 + (var_np r_np)^2 + (2 rounding var_p)^2
  + (rounding mean)^4), r the relative sd of each sample variance from that side's measured
  fourth moment (the rounding terms: a relative error of every sample, as a factor and as
  noise of its own);
- for the estimators whose descriptor says unbiased, the numpy mean against the exact
  T = exp(-int mu): the numpy side itself is checked, not only its agreement.
The rule for heavy tails, where these statistics are not close to normal: a mean is
compared where the numpy sample's variance has a relative sd below 0.1 and its skewness
over sqrt(n) is below 0.1 (or its variance is 0), a variance where both sides' relative sds
are below 0.1 and neither variance is 0 (an exact configuration has no variance to compare;
its means still are, within the rounding). Every estimator must have a compared mean, and
every estimator tracklab lists a numpy implementation and a plane here.

False alarms: |z| beyond the two-sided Bonferroni bound for a family-wise rate of 1e-3 over
every planned comparison (skipped ones included). Power: n is sized from a numpy pilot of
each configuration so that an estimator's mean comparisons, k of them, see a 1% bias of
either side with probability 0.999 together (each with 1 - 0.001^(1/k)); the report gives
the probability the samples drawn achieve. At most 2^21 samples a plane, beyond which the
plane is refused as too noisy for this check.

The planted bias: the same comparisons are made again with the numpy samples times F
(1.01 by default, --planted-bias), which must fail a mean comparison of every estimator.
Both sides use fixed seeds, so the outcome is reproducible; the rates above are those of a
seed drawn at random."""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from estimators import ESTIMATORS  # noqa: E402
from media import SHAPES, render, scale_for  # noqa: E402

TRANSMITTANCE = 0.7
FAMILY_FALSE_ALARM = 1e-3
DETECTED_BIAS = 0.01
POWER = 0.999
PILOT_SAMPLES = 4096
MIN_SAMPLES, MAX_SAMPLES = 8192, 1 << 21
NORMAL_RELSD, NORMAL_SKEWNESS = 0.1, 0.1
PROGRAM_SEED, NUMPY_SEED = 16, 20261224
PROFILES_EACH = 3


def two_centres(a, b):
    """LO:HI of a two-pixel axis whose pixel centres are a and b."""
    return f"{1.5 * a - 0.5 * b!r}:{1.5 * b - 0.5 * a!r}"


# Each estimator's plane, from the profile's mu_max and optical depth tau: the render's size
# and axes. The configurations span bounding and not bounding mubar, with and without a
# control, small and larger strata, and stay clear of heavy tails at T = 0.7.
def collision_plane(mu_max, tau):
    return "2x2", ["--mubar", two_centres(0.75 * mu_max, 1.5 * mu_max),
                   "--mu-c", two_centres(0.0, tau)]


PLANES = {
    "rrt": collision_plane,
    "weighted-delta": collision_plane,
    "next-flight": collision_plane,
    "power-series": collision_plane,
    "delta": lambda mu_max, tau: ("2x1", ["--mubar", two_centres(0.75 * mu_max, 1.5 * mu_max)]),
    "unbiased-ray-marching": lambda mu_max, tau: ("2x2", ["--steps", "1:2",
                                                          "--p-z", two_centres(0.3, 0.7)]),
    "ray-marching": lambda mu_max, tau: ("2x1", ["--steps", "3:4"]),
    "jackknife": lambda mu_max, tau: ("2x1", ["--steps", "2:3"]),
}


def normal_quantile(p):
    return statistics.NormalDist().inv_cdf(p)


class Sample:
    """The moments of one side's n samples that the comparisons need."""

    def __init__(self, n, mean, variance, relsd_variance, skewness):
        self.n, self.mean, self.variance = n, mean, variance
        self.relsd_variance, self.skewness = relsd_variance, skewness

    @classmethod
    def of(cls, y):
        n, mean = y.size, float(np.mean(y))
        d = y - mean
        d2 = d * d
        m2, m3, m4 = float(np.mean(d2)), float(np.mean(d2 * d)), float(np.mean(d2 * d2))
        variance = m2 * n / (n - 1)
        spread = math.sqrt(max(m4 - m2 * m2 * (n - 3) / (n - 1), 0.0) / n)  # sd of the variance
        relsd = spread / m2 if m2 > 0 else math.nan
        skewness = m3 / m2**1.5 if m2 > 0 else 0.0
        return cls(n, mean, variance, relsd, skewness)

    @classmethod
    def of_row(cls, row):
        return cls(int(row["samples"]), row["mean"], row["variance"], row["relsd_variance"],
                   row["skewness"])

    def scaled(self, factor):
        return Sample(self.n, self.mean * factor, self.variance * factor**2, self.relsd_variance,
                      self.skewness)

    def normal_mean(self):
        return (self.relsd_variance < NORMAL_RELSD and abs(self.skewness) / math.sqrt(self.n)
                < NORMAL_SKEWNESS) or self.variance == 0.0

    def normal_variance(self):
        return self.variance > 0.0 and self.relsd_variance < NORMAL_RELSD


def draw(estimator, mu, params, n, rng, chunk=1 << 16):
    """n samples of the numpy estimator, in chunks that bound the padded arrays."""
    return np.concatenate([ESTIMATORS[estimator](mu, params, min(chunk, n - done), rng)
                           for done in range(0, n, chunk)])


def samples_for(pilot, z_total):
    """Samples a side for the mean comparison to see DETECTED_BIAS with z_total sigmas."""
    if pilot.variance == 0.0:
        return MIN_SAMPLES
    need = 2.0 * pilot.variance * (z_total / (DETECTED_BIAS * pilot.mean)) ** 2
    need *= 1.2  # the pilot's variance is itself uncertain (a few % at 4096 samples)
    return max(MIN_SAMPLES, int(math.ceil(need / 1024.0)) * 1024)


def detection(shift, bound):
    """P(|z| >= bound) for z ~ N(shift, 1)."""
    normal = statistics.NormalDist()
    return normal.cdf(shift - bound) + normal.cdf(-shift - bound)


def planned_configurations(size, options):
    """The parameter values of the plane's pixels: two-centre axes and whole-number axes."""
    axes = {}
    for flag, text in zip(options[::2], options[1::2]):
        name = flag[2:].replace("-", "_")
        lo, hi = map(float, text.split(":"))
        if name == "steps":
            axes[name] = [float(v) for v in range(int(lo), int(hi) + 1)]
        else:
            axes[name] = [lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)]
    names = list(axes)
    grid = np.meshgrid(*(axes[n] for n in names), indexing="ij")
    return [dict(zip(names, values)) for values in zip(*(g.ravel() for g in grid))]


class Comparisons:
    """Every comparison's z with its verdict, per estimator, at the Bonferroni bound."""

    def __init__(self, planned):
        self.bound = normal_quantile(1.0 - FAMILY_FALSE_ALARM / (2.0 * planned))
        self.planned = planned
        self.made = {}
        self.failures = []

    def add(self, estimator, kind, where, z, planted):
        self.made.setdefault((estimator, kind, planted), []).append(abs(z))
        if not abs(z) < self.bound and not planted:
            self.failures.append(f"{estimator} {where}: {kind} z = {z:.3g}")
        return not abs(z) < self.bound

    def count(self, estimator, kind, planted=False):
        return len(self.made.get((estimator, kind, planted), []))

    def largest(self, estimator, kind, planted=False):
        return max(self.made.get((estimator, kind, planted), [0.0]))


def compare(comparisons, estimator, where, program, numpy_side, rounding, exact, planted):
    """The comparisons of one configuration; returns whether its mean comparison failed."""
    caught = False
    if numpy_side.normal_mean():
        se = math.sqrt(program.variance / program.n + numpy_side.variance / numpy_side.n
                       + (rounding * program.mean) ** 2)
        diff = program.mean - numpy_side.mean
        z = diff / se if se > 0 else (0.0 if diff == 0 else math.inf)
        caught = comparisons.add(estimator, "mean", where, z, planted)
        if exact is not None:
            se = math.sqrt(numpy_side.variance / numpy_side.n) + 1e-13 * exact
            comparisons.add(estimator, "numpy mean vs T", where, (numpy_side.mean - exact) / se,
                            planted)
    if program.normal_variance() and numpy_side.normal_variance():
        # rounding: a relative error of each sample, in the variance as a factor and as noise
        se = math.hypot(program.variance * program.relsd_variance,
                        numpy_side.variance * numpy_side.relsd_variance,
                        2.0 * rounding * program.variance, (rounding * program.mean) ** 2)
        comparisons.add(estimator, "variance", where, (program.variance - numpy_side.variance) / se,
                        planted)
    return caught


def profiles_of(estimator, listed, every):
    """Three profiles per estimator, the next three for the next one in tracklab's list, so
    that the estimators together cover every profile; or every profile."""
    shapes = list(SHAPES)
    if every:
        return shapes
    first = PROFILES_EACH * listed.index(estimator)
    return [shapes[(first + k) % len(shapes)] for k in range(PROFILES_EACH)]


def descriptors(tracklab):
    out = subprocess.run([tracklab, "estimators", "--json", "-"], check=True,
                         capture_output=True, text=True).stdout
    return {e["name"]: e for e in json.loads(out)["estimators"]}


class Plane:
    """One render: an estimator on a profile at TRANSMITTANCE, a few configurations."""

    def __init__(self, estimator, shape):
        self.estimator, self.shape = estimator, shape
        self.scale = scale_for(shape, TRANSMITTANCE)
        mu_max = self.scale * float(np.max(SHAPES[shape](np.linspace(0.0, 1.0, 1 << 16))))
        self.size, self.options = PLANES[estimator](mu_max, -math.log(TRANSMITTANCE))
        self.configurations = planned_configurations(self.size, self.options)

    def mu(self, z):
        return self.scale * SHAPES[self.shape](z)

    def draw(self, params, n, rng):
        return draw(self.estimator, self.mu, {**FIXED, **params}, n, rng)


FIXED = {"cmf_threshold": 0.99}  # the program's default, checked against its metadata


class Check:
    """The comparisons of every plane, and what a planted bias of the numpy side does."""

    def __init__(self, tracklab, listed, planes, planted_bias):
        self.tracklab, self.listed, self.planes = tracklab, listed, planes
        self.planted_bias = planted_bias
        planned = sum(len(p.configurations) * (2 + listed[p.estimator]["unbiased"])
                      for p in planes)
        self.comparisons = Comparisons(planned)
        self.caught = {p.estimator: 0 for p in planes}
        self.missed = {p.estimator: 1.0 for p in planes}  # P(a 1% bias passes every mean)
        self.problems = []

    def samples(self, plane, rng):
        """A side's samples for the plane, from a numpy pilot of each configuration: the
        mean comparisons of the estimator together see a 1% bias with probability POWER."""
        count = sum(len(p.configurations) for p in self.planes if p.estimator == plane.estimator)
        z_power = normal_quantile(1.0 - (1.0 - POWER) ** (1.0 / count))
        z_total = self.comparisons.bound + z_power
        return max(samples_for(Sample.of(plane.draw(c, PILOT_SAMPLES, rng)), z_total)
                   for c in plane.configurations)

    def run(self, plane, seed, work):
        pilot_rng, rng = (np.random.default_rng(s) for s in seed.spawn(2))
        n = self.samples(plane, pilot_rng)
        where = f"{plane.estimator} on {plane.shape}"
        if n > MAX_SAMPLES:
            self.problems.append(f"{where}: {n} samples needed, too noisy for this check")
            return
        out = os.path.join(work, f"{plane.estimator}_{plane.shape}.csv")
        meta, rows = render(self.tracklab, out, "--estimator", plane.estimator, "--profile",
                            plane.shape, "--transmittance", repr(TRANSMITTANCE), "--size",
                            plane.size, *plane.options, "--samples", str(n), "--seed",
                            str(PROGRAM_SEED))
        if abs(float(meta["profile_scale"]) / plane.scale - 1.0) > 1e-9:
            self.problems.append(f"{where}: scale {meta['profile_scale']}, numpy {plane.scale!r}")
        for name, value in FIXED.items():
            if name in meta and float(meta[name]) != value:
                self.problems.append(f"{where}: {name} {meta[name]}, numpy {value}")
        descriptor = self.listed[plane.estimator]
        exact = TRANSMITTANCE if descriptor["unbiased"] else None
        names = [p["name"] for p in descriptor["params"] if p["role"] != "fixed"]
        for row in rows:
            params = {name: row[name] for name in names}
            here = f"on {plane.shape}, " + ", ".join(f"{k} {v:.6g}" for k, v in params.items())
            numpy_side = Sample.of(plane.draw(params, n, rng))
            program = Sample.of_row(row)
            compare(self.comparisons, plane.estimator, here, program, numpy_side,
                    row["rounding"], exact, planted=False)
            self.caught[plane.estimator] += compare(
                self.comparisons, plane.estimator, here, program,
                numpy_side.scaled(self.planted_bias), row["rounding"], None, planted=True)
            se = math.sqrt(program.variance / n + numpy_side.variance / n
                           + (row["rounding"] * program.mean) ** 2)
            shift = DETECTED_BIAS * numpy_side.mean / se if se > 0 else math.inf
            self.missed[plane.estimator] *= 1.0 - detection(shift, self.comparisons.bound)

    def report(self):
        c = self.comparisons
        print(f"T = {TRANSMITTANCE}, {len(self.planes)} planes; {c.planned} planned comparisons, "
              f"each |z| < {c.bound:.3f} (family-wise false alarms {FAMILY_FALSE_ALARM:g})")
        for e in self.caught:
            means = c.count(e, "mean")
            print(f"  {e}: {means} means (largest |z| {c.largest(e, 'mean'):.2f}), "
                  f"{c.count(e, 'variance')} variances (largest {c.largest(e, 'variance'):.2f}), "
                  f"{c.count(e, 'numpy mean vs T')} numpy means vs T (largest "
                  f"{c.largest(e, 'numpy mean vs T'):.2f}); a {DETECTED_BIAS:.0%} bias missed with "
                  f"probability {self.missed[e]:.2g}; numpy x {self.planted_bias:g}: "
                  f"{self.caught[e]} of {c.count(e, 'mean', True)} means fail (largest |z| "
                  f"{c.largest(e, 'mean', True):.3g})")
            if not means:
                self.problems.append(f"{e}: no mean compared")
            if not self.caught[e]:
                self.problems.append(f"{e}: numpy x {self.planted_bias:g} passes every mean "
                                     "comparison (the check cannot see that bias)")
        for line in c.failures + self.problems:
            print(f"FAIL: {line}", file=sys.stderr)
        return 1 if c.failures or self.problems else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("tracklab")
    parser.add_argument("--planted-bias", type=float, default=1.0 + DETECTED_BIAS,
                        help="the factor on the numpy samples that must be caught")
    parser.add_argument("--estimators", help="a comma-separated subset (default all)")
    parser.add_argument("--all-profiles", action="store_true",
                        help="every estimator on every profile (default: three each)")
    args = parser.parse_args()
    listed = descriptors(args.tracklab)
    missing = [name for name in listed if name not in ESTIMATORS or name not in PLANES]
    if missing:
        print(f"FAIL: no numpy implementation or plane for {', '.join(missing)}: add one to "
              "tests/independent/estimators.py and PLANES here", file=sys.stderr)
        return 1
    chosen = args.estimators.split(",") if args.estimators else list(listed)
    unknown = [name for name in chosen if name not in listed]
    if unknown:
        print(f"unknown estimator {', '.join(unknown)}: 'tracklab estimators' lists them",
              file=sys.stderr)
        return 2
    planes = [Plane(e, shape) for e in chosen
              for shape in profiles_of(e, list(listed), args.all_profiles)]
    check = Check(args.tracklab, listed, planes, args.planted_bias)
    seeds = np.random.SeedSequence(NUMPY_SEED).spawn(len(planes))
    with tempfile.TemporaryDirectory() as work:
        for plane, seed in zip(planes, seeds):
            check.run(plane, seed, work)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
