"""The built-in extinction profiles as the README defines them, mu(z) = scale g(z) on [0, 1],
and what the independent checks share about running tracklab and reading its CSV. Nothing
here is taken from the C sources."""

import math
import subprocess

import numpy as np

SHAPES = {
    "const": lambda z: np.ones_like(z),
    "ramp_up": lambda z: z,
    "ramp_down": lambda z: 1.0 - z,
    "step": lambda z: np.where(z < 0.5, 0.25, 1.0),
    "bump": lambda z: 0.1 + np.exp(-0.5 * ((z - 0.5) / 0.1) ** 2),
    "spike": lambda z: 0.05 + np.exp(-0.5 * ((z - 0.32) / 0.02) ** 2),
    "hole": lambda z: 1.0 - 0.9 * np.exp(-0.5 * ((z - 0.5) / 0.1) ** 2),
    "cos": lambda z: 1.0 + 0.9 * np.cos(10 * np.pi * z),
    "expfall": lambda z: np.exp(-5.0 * z),
}


def integral(g, lo, hi, intervals=1 << 17):
    """Composite Simpson of g over [lo, hi]."""
    z = np.linspace(lo, hi, intervals + 1)
    w = np.full(z.size, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    # the ends nudged inside: a jump at an end counts with the value of this side
    inside = np.clip(z, lo + 1e-13, hi - 1e-13)
    return float(np.sum(w * g(inside)) * (hi - lo) / (3 * intervals))


def moments_of(shape, scale):
    """int mu and int mu^2 (split at the step's jump, so that Simpson stays exact)."""
    g = SHAPES[shape]
    pieces = [(0.0, 0.5), (0.5, 1.0)]
    tau = sum(integral(lambda z: scale * g(z), lo, hi) for lo, hi in pieces)
    m2 = sum(integral(lambda z: (scale * g(z)) ** 2, lo, hi) for lo, hi in pieces)
    return tau, m2


def scale_for(shape, transmittance):
    """The scale that gives the shape the optical depth -ln T."""
    unit, _ = moments_of(shape, 1.0)
    return -math.log(transmittance) / unit


def read_csv(path):
    """The metadata (# key: value lines) and the rows (dicts of floats) of a tracklab CSV."""
    meta, rows = {}, []
    with open(path) as f:
        lines = f.read().splitlines()
    data = [line for line in lines if not line.startswith("#")]
    for line in lines:
        if line.startswith("# ") and ": " in line:
            key, value = line[2:].split(": ", 1)
            meta[key] = value
    header = data[0].split(",")
    for line in data[1:]:
        rows.append(dict(zip(header, map(float, line.split(",")))))
    return meta, rows


def render(tracklab, out, *options):
    """tracklab render --quiet OPTIONS --csv OUT, read back."""
    subprocess.run([tracklab, "render", "--quiet", *options, "--csv", out], check=True)
    return read_csv(out)
