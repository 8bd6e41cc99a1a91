"""Exact per-configuration statistics: the records of a partial result (.tlp) and the
pairwise merge the C program folds them with (core/moments.c), vectorised over
configurations.

A record is (count, lookups, nonfinite, truncated, mean, m2, m3, m4): samples with a finite
weight, lookups of all samples, samples whose weight was not finite, samples stopped at
the point cap, their mean and the sums of (Y - mean)^k for k = 2, 3, 4; an image run's on
majorant segments adds (crossings, crossings_squared), the segment ends its samples' walks
crossed and the sum of each sample's count squared (0 in records without them). The merge is
Pebay's (2008, eq. 3.1 and following), written in the C program's order of operations so
that folding gives the same doubles.
"""

from dataclasses import dataclass

import numpy as np

RECORD_DTYPE = np.dtype([("count", "<u8"), ("lookups", "<u8"), ("nonfinite", "<u8"),
                         ("truncated", "<u8"), ("mean", "<f8"), ("m2", "<f8"),
                         ("m3", "<f8"), ("m4", "<f8")])
RECORD_DTYPE_CROSSINGS = np.dtype(RECORD_DTYPE.descr + [("crossings", "<u8"),
                                                        ("crossings_squared", "<u8")])
FIELDS = RECORD_DTYPE_CROSSINGS.names


@dataclass
class Moments:
    """Statistics of N configurations, one array element each."""
    count: np.ndarray      # uint64
    lookups: np.ndarray    # uint64
    nonfinite: np.ndarray  # uint64
    truncated: np.ndarray  # uint64
    mean: np.ndarray
    m2: np.ndarray
    m3: np.ndarray
    m4: np.ndarray
    crossings: np.ndarray          # uint64
    crossings_squared: np.ndarray  # uint64

    @classmethod
    def empty(cls, n):
        return cls(*(np.zeros(n, dtype=RECORD_DTYPE_CROSSINGS[name]) for name in FIELDS))

    @classmethod
    def from_records(cls, records):
        """From a structured array of RECORD_DTYPE or RECORD_DTYPE_CROSSINGS (any shape:
        taken flat)."""
        r = np.ascontiguousarray(records).reshape(-1)
        return cls(*(r[name].copy() if name in r.dtype.names
                     else np.zeros(len(r), dtype=np.uint64) for name in FIELDS))

    def merged(self, other):
        """self merged with other (other's samples after self's), as moments_merge."""
        a, b = self, other
        out = Moments(a.count.copy(), a.lookups + b.lookups, a.nonfinite + b.nonfinite,
                      a.truncated + b.truncated, a.mean.copy(), a.m2.copy(), a.m3.copy(),
                      a.m4.copy(), a.crossings + b.crossings,
                      a.crossings_squared + b.crossings_squared)
        take_b = (a.count == 0) & (b.count != 0)
        both = (a.count != 0) & (b.count != 0)
        for name in ("count", "mean", "m2", "m3", "m4"):
            getattr(out, name)[take_b] = getattr(b, name)[take_b]
        if np.any(both):
            i = both
            na, nb = a.count[i].astype(float), b.count[i].astype(float)
            n = na + nb
            with np.errstate(all="ignore"):  # inf and NaN sums propagate as in C
                delta = b.mean[i] - a.mean[i]
                d_n = delta / n
                d2 = delta * d_n * na * nb
                m4 = (a.m4[i] + b.m4[i] + d2 * d_n * d_n * (na * na - na * nb + nb * nb)
                      + 6.0 * d_n * d_n * (na * na * b.m2[i] + nb * nb * a.m2[i])
                      + 4.0 * d_n * (na * b.m3[i] - nb * a.m3[i]))
                m3 = (a.m3[i] + b.m3[i] + d2 * d_n * (na - nb)
                      + 3.0 * d_n * (na * b.m2[i] - nb * a.m2[i]))
                out.m2[i] = a.m2[i] + b.m2[i] + d2
                out.m3[i] = m3
                out.m4[i] = m4
                out.mean[i] = a.mean[i] + d_n * nb
            out.count[i] = a.count[i] + b.count[i]
        return out

    # ---- the derived statistics of core/result.c

    @property
    def measured(self):
        """Configurations with statistics: samples, none non-finite or truncated."""
        return (self.count > 0) & (self.nonfinite == 0) & (self.truncated == 0)

    def result_mean(self):
        return np.where(self.measured, self.mean, np.nan)

    def variance(self):
        """The sample variance m2 / (count - 1), NaN below two samples or unmeasured."""
        n = self.count.astype(float)
        with np.errstate(all="ignore"):
            v = self.m2 / (n - 1.0)
        return np.where(self.measured & (self.count > 1), v, np.nan)

    def cost(self):
        """Lookups per sample, over all samples (counted or not)."""
        total = (self.count + self.nonfinite + self.truncated).astype(float)
        with np.errstate(all="ignore"):
            return np.where(total > 0, self.lookups.astype(float) / total, np.nan)

    def crossings_per_sample(self):
        """Segment ends crossed per sample, over all samples (counted or not)."""
        total = (self.count + self.nonfinite + self.truncated).astype(float)
        with np.errstate(all="ignore"):
            return np.where(total > 0, self.crossings.astype(float) / total, np.nan)

    def crossings_variance(self):
        """The sample variance of a sample's crossings, NaN below two samples."""
        n = (self.count + self.nonfinite + self.truncated).astype(float)
        c = self.crossings.astype(float)
        with np.errstate(all="ignore"):
            v = np.maximum(self.crossings_squared.astype(float) - c * c / n, 0.0) / (n - 1.0)
        return np.where(n > 1.0, v, np.nan)

    def relsd_variance(self):
        """Relative sd of the sample variance from the measured fourth moment."""
        n = self.count.astype(float)
        s2 = self.variance()
        with np.errstate(all="ignore"):
            var_s2 = (self.m4 / n - s2 * s2 * (n - 3.0) / (n - 1.0)) / n
            r = np.sqrt(np.maximum(var_s2, 0.0)) / s2
        return np.where((n > 3.0) & (s2 > 0.0), r, np.nan)

    def skewness(self):
        n = self.count.astype(float)
        with np.errstate(all="ignore"):
            s = (self.m3 / n) / np.power(self.m2 / n, 1.5)
        return np.where(self.measured & (self.m2 > 0.0), s, np.nan)


def fold(blocks, tail=None):
    """The fold of core/moments.c: blocks (a list of Moments) left to right, then tail."""
    out = Moments.empty(len(blocks[0].count) if blocks else len(tail.count))
    for b in blocks:
        out = out.merged(b)
    if tail is not None:
        out = out.merged(tail)
    return out
