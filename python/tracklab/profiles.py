"""The extinction profile mu(z) of a render, for plotting it.

The C program records a profile's table in the metadata (profile_knots, small linear tables;
every table in a partial result, whose header's profile_kind says whether it is cubic) but not the formula of a built-in shape, so the nine
built-in shapes g(z) are restated here as the supplement defines them (scripts/reference.py
has the same, independently of the C code); mu = scale * g with the scale from the
metadata (mu_max / max g, or the partial result's profile_scale).
"""

import numpy as np


def _gauss(z, centre, width):
    return np.exp(-(z - centre) ** 2 / (2.0 * width ** 2))


# name -> (g, z where g is largest)
BUILTIN = {
    "const": (lambda z: np.ones_like(z), 0.0),
    "ramp_up": (lambda z: z, 1.0),
    "ramp_down": (lambda z: 1.0 - z, 0.0),
    "step": (lambda z: np.where(z < 0.5, 0.25, 1.0), 0.5),
    "bump": (lambda z: 0.1 + _gauss(z, 0.5, 0.1), 0.5),
    "spike": (lambda z: 0.05 + _gauss(z, 0.32, 0.02), 0.32),
    "hole": (lambda z: 1.0 - 0.9 * _gauss(z, 0.5, 0.1), 0.0),
    "cos": (lambda z: 1.0 + 0.9 * np.cos(10.0 * np.pi * z), 0.0),
    "expfall": (lambda z: np.exp(-5.0 * z), 0.0),
}
NAMES = tuple(BUILTIN)


def cubic_table(kz, kg, z):
    """g at z of a cubic table (the C program's TL_PROFILE_CUBIC: 3m + 1 knots, piece j from
    kz[3j] to kz[3j + 3] in Bernstein form with control points kg[3j .. 3j + 3])."""
    z = np.asarray(z, dtype=float)
    ends = kz[::3]
    j = np.clip(np.searchsorted(ends, z, side="right") - 1, 0, len(ends) - 2)
    w = (z - ends[j]) / (ends[j + 1] - ends[j])
    v = 1.0 - w
    b0, b1, b2, b3 = (kg[3 * j + k] for k in range(4))
    return v * v * (v * b0 + 3.0 * w * b1) + w * w * (3.0 * v * b2 + w * b3)


def cubic_depth(kz, kg):
    """int_0^1 g of a cubic table: each piece's span times the mean of its control points."""
    kz, kg = np.asarray(kz, dtype=float), np.asarray(kg, dtype=float)
    spans = kz[3::3] - kz[:-1:3]
    means = (kg[:-1:3] + kg[1::3] + kg[2::3] + kg[3::3]) / 4.0
    return float(np.sum(spans * means))


def profile_function(name, mu_max, knots=None, scale=None, cubic=False):
    """mu(z) as a vectorised function, or None where the shape is unknown.

    knots: (z, g) arrays of a table profile, linear between them or, cubic, the control
    points of a cubic table; scale: mu / g where known, else derived from mu_max (the
    largest mu) and the largest g.
    """
    if knots is not None:
        kz, kg = (np.asarray(a, dtype=float) for a in knots)
        s = scale if scale is not None else (mu_max / kg.max() if kg.max() > 0 else 1.0)
        if cubic:
            return lambda z: s * cubic_table(kz, kg, z)
        return lambda z: s * np.interp(np.asarray(z, dtype=float), kz, kg)
    if name in BUILTIN:
        g, argmax = BUILTIN[name]
        gmax = float(g(np.array([argmax]))[0])
        s = scale if scale is not None else mu_max / gmax
        return lambda z: s * g(np.asarray(z, dtype=float))
    return None
