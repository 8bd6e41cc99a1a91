#!/usr/bin/env python3
"""Figures 1-3 of the residual ratio tracking (RRT) study from a plane set.

Reads the per-plane CSVs that `tracklab figure --out DIR` writes (<profile>_T25.csv and
<profile>_T05.csv for the 9 built-in profiles) and draws

  figure1  const, ramp_up, ramp_down, step, bump  } the supplement's figures 1 and 2:
  figure2  spike, hole, cos, expfall              } (a) profile mu(z), (b) measured mean,
           (c) measured log10 variance at T = 25%, (d)-(f) the same at T = 5%;
  figure3  all 9 profiles, what the supplement could not show, per T: (a) analytic and
           (b) measured log10 variance, (c) z-score of the measured mean, (d) log10 of the
           predicted relative sd of the sample variance (reliable below 0.1).

each as PNG, PDF and a JSON manifest (rows, panel titles, image size, colour ranges).
Every map has mubar_r horizontal and mu_c vertical (growing upwards) in physical units,
the smallest bounding majorant mubar = max(mu_max - mu_c, mu_c - mu_min) as a yellow
polyline and the non-negative-weights line mubar = mu_max - mu_c as a white dashed line;
the variance maps also mark the best constant control mu_c = mean(mu).

Colour ranges, fixed and the same for every plane of a figure (values outside clamp to
the end colours; a sample variance of 0, log10 = -inf, shows as the bottom colour):

  mean                 0 to 2T for the column's T (T mid-scale)     MEAN_RANGE_FACTOR
  log10 variance       -4 to 4 (measured and analytic alike)        LOG10_VARIANCE_RANGE
  z-score of the mean  -5 to 5, diverging                           ZSCORE_RANGE
  log10 relsd of s^2   -3 to 3, contour at relsd = 0.1              LOG10_RELSD_RANGE

    plot_figures.py --data DIR --out DIR [--figures 1,2,3] [--dpi N] [--preview PATH]

Exit status: 0 done, 1 an output could not be written, 2 bad arguments or a missing or
malformed input (then nothing is written). Outputs are written atomically.
"""

import argparse
import contextlib
import functools
import io
import json
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np
from matplotlib import colormaps, patheffects
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator
from PIL import Image  # matplotlib's own dependency (Pillow)

sys.path.insert(0, str(Path(__file__).resolve().parent))
import reference  # noqa: E402  (scripts/ is not a package)

# ------------------------------------------------------------- colour ranges

MEAN_RANGE_FACTOR = 2.0  # mean maps span 0 to MEAN_RANGE_FACTOR * T
# Measured log10 variances on 64 x 64 planes (2048 samples): 1st to 99th percentile -3 to
# 3.6 for every profile but const, whose valley at mu_c = mu reaches -6.3 (the perfect
# control, Var -> 0); the maximum is 6.3. Above 4 the variance has exploded and the
# sample variance is unreliable anyway (see LOG10_RELSD_RANGE); below -4 only that valley
# lies. So -4 to 4 spends the colours on the structure every profile shares.
LOG10_VARIANCE_RANGE = (-4.0, 4.0)
ZSCORE_RANGE = (-5.0, 5.0)
# Predicted relsd of the N-sample variance (N = 2048): 10^-2.5 in the best configurations,
# up to inf (beyond double) far left of the V; 10^3 already means "meaningless".
LOG10_RELSD_RANGE = (-3.0, 3.0)
RELSD_TRUSTED = 0.1  # the sample variance is reliable where relsd is below this
MISSING_COLOUR = "0.6"  # grey for NaN values (e.g. a z-score 0/0)

PREVIEW_DPI = 72  # --preview: figure 1 for the README, about 1040 px wide,
PREVIEW_COLOURS = 256  # quantised to a palette: about 200 KB even for 256 x 256 planes
DEFAULT_DPI = 100

# ------------------------------------------------------------------ data set

FIGURE_ROWS = {
    1: ("const", "ramp_up", "ramp_down", "step", "bump"),
    2: ("spike", "hole", "cos", "expfall"),
    3: tuple(reference.SHAPES),
}
TRANSMITTANCES = {"T25": 0.25, "T05": 0.05}  # file suffix -> T, column-group order
REQUIRED_COLUMNS = ("ix", "iy", "mu_c", "mubar", "samples", "mean", "variance",
                    "ref_relsd_variance", "zscore")
PROGRAM = "plot_figures.py"


class InputError(Exception):
    """A missing or malformed input: reported in one line, exit status 2."""


@dataclass
class Plane:
    """One measured plane: CSV columns as (H, W) arrays (row 0 = largest mu_c)."""
    name: str
    tag: str
    transmittance: float
    columns: dict
    mubar_range: tuple
    mu_c_range: tuple
    samples: int
    profile: reference.Profile

    @property
    def size(self):
        """(W, H) of the plane."""
        return self.columns["mean"].shape[::-1]

    @property
    def extent(self):
        """imshow extent (left, right, bottom, top) in physical units."""
        return (*self.mubar_range, *self.mu_c_range)

    @functools.cached_property
    def mean_mu(self):
        """int_0^1 mu: the mean of mu and the best constant control."""
        return reference.central_moments(self.profile)[0]

    @functools.cached_property
    def analytic_log10_variance(self):
        """Closed-form log10 Var[Y] on the same pixel centres (finite in log space)."""
        table = reference.plane_table(self.profile, self.size, self.mu_c_range,
                                      self.mubar_range, self.samples, skewness=False)
        return table["ref_log10_variance"]


def input_path(data_dir, name, tag):
    """DIR/<profile>_<tag>.csv, as tracklab figure names it."""
    return Path(data_dir) / f"{name}_{tag}.csv"


def needed_planes(figures):
    """(profile, tag) pairs the chosen figures read, in a stable order."""
    names = [n for n in reference.SHAPES if any(n in FIGURE_ROWS[f] for f in figures)]
    return [(n, tag) for n in names for tag in TRANSMITTANCES]


def check_inputs_exist(data_dir, planes):
    """Raise InputError naming the first missing CSV and the command that writes it."""
    missing = [input_path(data_dir, n, t) for n, t in planes
               if not input_path(data_dir, n, t).is_file()]
    if missing:
        more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
        raise InputError(f"missing input {missing[0]}{more}: run "
                         f"`build/tracklab figure --out {data_dir}` to write the planes")


def read_csv(path):
    """Columns of a plane CSV by name (floats; 'inf' allowed)."""
    try:
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read the plane CSV: {e}") from e
    absent = [c for c in REQUIRED_COLUMNS if c not in header]
    if absent or data.shape[1] != len(header) or len(data) == 0:
        raise InputError(f"{path}: not a tracklab plane CSV (needs the columns "
                         + ",".join(REQUIRED_COLUMNS) + ")")
    return {name: data[:, i] for i, name in enumerate(header)}


def to_grid(path, flat):
    """Flat columns -> (H, W) arrays indexed [iy, ix]."""
    ix, iy = flat["ix"].astype(int), flat["iy"].astype(int)
    width, height = ix.max() + 1, iy.max() + 1
    if ix.min() < 0 or iy.min() < 0 or len(ix) != width * height or \
            len(np.unique(iy * width + ix)) != len(ix):
        raise InputError(f"{path}: rows do not cover a full {width} x {height} plane")
    grid = {}
    for name, values in flat.items():
        grid[name] = np.empty((height, width))
        grid[name][iy, ix] = values
    return grid


def axis_range(centres):
    """(LO, HI) of an axis from its W pixel centres LO + (i + 0.5)/W (HI - LO).

    The centres may run downwards (mu_c: row 0 on top); a single centre c is taken as
    the default axis 0:2c.
    """
    n = len(centres)
    if n == 1:
        return 0.0, 2.0 * centres[0]
    step = (centres[-1] - centres[0]) / (n - 1)
    lo = centres[0] - 0.5 * step
    ends = (lo, lo + n * step)
    return min(ends), max(ends)


def check_uniform(path, what, centres, lo, hi, descending):
    """Raise InputError unless the centres are the uniform ones of [lo, hi]."""
    n = len(centres)
    frac = (np.arange(n) + 0.5) / n
    expect = hi - frac * (hi - lo) if descending else lo + frac * (hi - lo)
    if not np.allclose(centres, expect, rtol=0.0, atol=1e-9 * max(1.0, abs(hi - lo))):
        raise InputError(f"{path}: the {what} pixel centres are not a uniform axis")


def load_plane(data_dir, name, tag):
    """Read, grid and validate one plane CSV."""
    path = input_path(data_dir, name, tag)
    grid = to_grid(path, read_csv(path))
    mubar_1d, mu_c_1d = grid["mubar"][0, :], grid["mu_c"][:, 0]
    mubar_range, mu_c_range = axis_range(mubar_1d), axis_range(mu_c_1d)
    check_uniform(path, "mubar", mubar_1d, *mubar_range, descending=False)
    check_uniform(path, "mu_c", mu_c_1d, *mu_c_range, descending=True)
    samples = np.unique(grid["samples"])
    if len(samples) != 1 or samples[0] < 2:
        raise InputError(f"{path}: expected one sample count >= 2 for the whole plane")
    t = TRANSMITTANCES[tag]
    return Plane(name, tag, t, grid, mubar_range, mu_c_range, int(samples[0]),
                 reference.builtin_profile(name, t))


def load_planes(data_dir, figures):
    """Every plane the figures need, keyed (profile, tag); InputError if any is bad."""
    planes = needed_planes(figures)
    check_inputs_exist(data_dir, planes)
    return {(n, t): load_plane(data_dir, n, t) for n, t in planes}


# ------------------------------------------------------------------ columns

def measured_log10_variance(plane):
    """log10 of the N-sample variance."""
    with np.errstate(divide="ignore"):
        return np.log10(plane.columns["variance"])  # 0 -> -inf -> bottom colour


def log10_relsd(plane):
    """log10 of the predicted relative sd of the N-sample variance (inf stays inf)."""
    with np.errstate(divide="ignore"):
        return np.log10(plane.columns["ref_relsd_variance"])


@dataclass(frozen=True)
class MapKind:
    """A map quantity: values, fixed colour range, colour map and overlays."""
    key: str
    title: str
    label: str  # colour-bar label; {lo} and {hi} are filled in
    cmap: str
    values: Callable
    limits: Callable  # transmittance -> (lo, hi)
    best_control: bool = False  # mark mu_c = mean(mu)
    trust_contour: bool = False  # contour relsd = RELSD_TRUSTED


MEAN = MapKind(
    "mean", "mean (measured)", "mean, {lo:g} to {hi:g} (0 to 2T)",
    "viridis", lambda p: p.columns["mean"],
    lambda t: (0.0, MEAN_RANGE_FACTOR * t))
LOG10_VARIANCE = MapKind(
    "log10_variance", "log10 var. (measured)", "log10 variance, {lo:g} to {hi:g}",
    "viridis", measured_log10_variance, lambda t: LOG10_VARIANCE_RANGE, best_control=True)
ANALYTIC_LOG10_VARIANCE = MapKind(
    "analytic_log10_variance", "log10 var. (analytic)",
    "log10 variance, {lo:g} to {hi:g}", "viridis",
    lambda p: p.analytic_log10_variance, lambda t: LOG10_VARIANCE_RANGE, best_control=True)
ZSCORE = MapKind(
    "zscore", "z-score of the mean", "z = (mean - T) / sqrt(Var/N), {lo:g} to {hi:g}",
    "RdBu_r", lambda p: p.columns["zscore"], lambda t: ZSCORE_RANGE)
LOG10_RELSD = MapKind(
    "log10_relsd", "log10 relsd of s\u00b2",
    "log10 relsd of sample var., {lo:g} to {hi:g}", "cividis", log10_relsd,
    lambda t: LOG10_RELSD_RANGE, trust_contour=True)


@dataclass(frozen=True)
class Column:
    """One column of a figure: a map kind (None: the profile plot) at one T."""
    kind: Optional[MapKind]
    tag: str

    @property
    def transmittance(self):
        return TRANSMITTANCES[self.tag]

    def title(self, letter):
        what = self.kind.title if self.kind else "profile \u03bc(z)"
        return f"({letter}) {what}, {self.transmittance:.0%}"

    def limits(self):
        return self.kind.limits(self.transmittance) if self.kind else None


def columns_for(figure):
    """The columns of a figure: the same group of kinds at T = 25%, then 5%."""
    kinds = ((None, MEAN, LOG10_VARIANCE) if figure in (1, 2) else
             (ANALYTIC_LOG10_VARIANCE, LOG10_VARIANCE, ZSCORE, LOG10_RELSD))
    return [Column(k, tag) for tag in TRANSMITTANCES for k in kinds]


FIGURE_TITLES = {
    1: "Figure 1. Residual ratio tracking over the plane of configurations: expected "
       "value and log10 variance, T = 25% (a-c) and 5% (d-f)",
    2: "Figure 2. Residual ratio tracking over the plane of configurations: expected "
       "value and log10 variance, T = 25% (a-c) and 5% (d-f)",
    3: "Figure 3. What the supplement could not show: analytic vs measured variance, "
       "bias check of the mean, and where the sample variance can be trusted",
}

# ------------------------------------------------------------------ layout

@dataclass(frozen=True)
class Layout:
    """Fixed panel geometry in inches: rows of square panels, room for all labels."""
    rows: int
    columns: int
    group: int  # columns per transmittance; an extra gap separates the groups
    panel: float = 1.7
    left: float = 0.62  # left of every panel: y tick labels and label
    group_gap: float = 0.3
    right: float = 0.4
    top: float = 1.0  # title, legend, column titles
    caption: float = 0.34  # caption line above every row
    below: float = 0.46  # x tick labels and label under every row
    bottom: float = 0.8  # colour bars with ticks and label

    @property
    def pitch(self):
        return self.caption + self.panel + self.below

    @property
    def size(self):
        """(width, height) in inches."""
        groups = math.ceil(self.columns / self.group)
        width = self.columns * (self.left + self.panel) + (groups - 1) * self.group_gap
        return width + self.right, self.top + self.rows * self.pitch + self.bottom

    def x(self, col):
        """Left edge of a column's panels, inches from the left."""
        gaps = (col // self.group) * self.group_gap
        return self.left + col * (self.left + self.panel) + gaps

    def frac(self, x, y_from_top, w=0.0, h=0.0):
        """Figure-fraction rectangle of a box given from the top-left in inches."""
        width, height = self.size
        return [x / width, 1.0 - (y_from_top + h) / height, w / width, h / height]

    def panel_rect(self, row, col):
        y = self.top + row * self.pitch + self.caption
        return self.frac(self.x(col), y, self.panel, self.panel)

    def colorbar_rect(self, col):
        y = self.top + self.rows * self.pitch + 0.05
        return self.frac(self.x(col), y, self.panel, 0.12)

    def caption_xy(self, row):
        y = self.top + row * self.pitch + self.caption - 0.1
        return self.frac(0.3 * self.left, y)[:2]

    def column_title_xy(self, col):
        return self.frac(self.x(col) + 0.5 * self.panel, self.top - 0.06)[:2]

    def line_xy(self, y_from_top):
        return self.frac(0.0, y_from_top)[1]


# ------------------------------------------------------------------ drawing

def outlined(width):
    """Path effect: a dark outline, so light lines stay visible on any colour."""
    return [patheffects.withStroke(linewidth=width, foreground="black", alpha=0.8)]


BOUNDING_STYLE = dict(color="#ffe100", lw=1.5, path_effects=outlined(2.7))
NONNEGATIVE_STYLE = dict(color="white", lw=1.1, ls=(0, (4, 2.5)),
                         path_effects=outlined(2.3))
BEST_CONTROL_STYLE = dict(color="#ff5cf0", lw=1.1, ls=(0, (6, 2, 1.5, 2)),
                          path_effects=outlined(2.3))
TRUST_STYLE = dict(colors="#ff3b30", linewidths=1.4, linestyles="solid")


def bounding_polyline(profile, c_lo, c_hi):
    """Vertices of mubar = max(mu_max - mu_c, mu_c - mu_min) for mu_c in [c_lo, c_hi].

    The function is piecewise linear with its kink (the V's vertex) at the midrange,
    so the end points and the vertex describe it exactly.
    """
    vertex = 0.5 * (profile.mu_min + profile.mu_max)
    mu_c = [c_lo] + ([vertex] if c_lo < vertex < c_hi else []) + [c_hi]
    mubar = [max(profile.mu_max - c, c - profile.mu_min) for c in mu_c]
    return mubar, mu_c


def draw_overlays(ax, plane, kind):
    """The bounding V, the non-negative line and the kind's own marks (clipped)."""
    (c_lo, c_hi), p = plane.mu_c_range, plane.profile
    ax.plot(*bounding_polyline(p, c_lo, c_hi), **BOUNDING_STYLE)
    ax.plot([p.mu_max - c_lo, p.mu_max - c_hi], [c_lo, c_hi], **NONNEGATIVE_STYLE)
    if kind.best_control:
        ax.axhline(plane.mean_mu, **BEST_CONTROL_STYLE)
    if kind.trust_contour:
        draw_trust_contour(ax, plane)


def draw_trust_contour(ax, plane):
    """Contour log10 relsd = log10 RELSD_TRUSTED through the pixel centres."""
    values = log10_relsd(plane)
    values = np.where(np.isnan(values), np.inf, values)
    values = np.clip(values, -300.0, 300.0)  # inf (beyond double) -> large
    level = math.log10(RELSD_TRUSTED)
    if min(values.shape) < 2 or not values.min() < level < values.max():
        return
    (b_lo, b_hi), (c_lo, c_hi) = plane.mubar_range, plane.mu_c_range
    w, h = plane.size
    x = b_lo + (np.arange(w) + 0.5) / w * (b_hi - b_lo)
    y = c_hi - (np.arange(h) + 0.5) / h * (c_hi - c_lo)
    ax.contour(x, y, values, levels=[level], **TRUST_STYLE)


def draw_map(ax, plane, column):
    """One map panel: clamped values, physical axes (mu_c upwards) and overlays."""
    lo, hi = column.limits()
    values = np.clip(column.kind.values(plane), lo, hi)  # +-inf clamp to the ends
    cmap = colormaps[column.kind.cmap].with_extremes(bad=MISSING_COLOUR)  # NaN
    ax.imshow(values, origin="upper", extent=plane.extent, cmap=cmap, vmin=lo, vmax=hi,
              interpolation="none", aspect="auto")  # see set_map_interpolation
    draw_overlays(ax, plane, column.kind)
    ax.set_xlim(plane.mubar_range)
    ax.set_ylim(plane.mu_c_range)
    ax.set_xlabel(r"$\bar\mu_r$", labelpad=1)
    ax.set_ylabel(r"$\mu_c$", labelpad=1)


def draw_profile(ax, plane, mu_top):
    """mu(z) on [0, 1] with its mean (the best constant control) dotted."""
    z = np.linspace(0.0, 1.0, 4001)
    ax.plot(z, plane.profile.mu(z), color="black", lw=1.2)
    ax.axhline(plane.mean_mu, **BEST_CONTROL_STYLE)
    ax.set_xlim(0.0, 1.0)
    ax.set_xticks([0.0, 0.5, 1.0])
    ax.set_ylim(0.0, mu_top)
    ax.grid(alpha=0.3, lw=0.5)
    ax.set_xlabel("z", labelpad=1)
    ax.set_ylabel(r"$\mu(z)$", labelpad=1)


def draw_panel(ax, plane, column, mu_top):
    """Dispatch one panel of the grid."""
    ax.xaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(MaxNLocator(4, steps=[1, 2, 2.5, 5, 10]))
    ax.tick_params(labelsize=7, length=2.5, pad=1.5)
    if column.kind is None:
        draw_profile(ax, plane, mu_top)
    else:
        draw_map(ax, plane, column)


def draw_colorbar(fig, rect, column):
    """Horizontal colour bar for a map column, labelled with quantity and range."""
    lo, hi = column.limits()
    cax = fig.add_axes(rect)
    mappable = ScalarMappable(Normalize(lo, hi), column.kind.cmap)
    bar = fig.colorbar(mappable, cax=cax, orientation="horizontal", extend="both")
    if column.kind is MEAN:
        bar.set_ticks([lo, 0.5 * (lo + hi), hi])
    bar.ax.tick_params(labelsize=7, length=2, pad=1.5)
    bar.set_label(column.kind.label.format(lo=lo, hi=hi), fontsize=7.5, labelpad=2)


def profile_stats(plane):
    """'mean m, min a, max b' of mu at the plane's T."""
    p = plane.profile
    return f"mean {plane.mean_mu:.4g}, min {p.mu_min:.4g}, max {p.mu_max:.4g}"


def caption(name, planes):
    """Caption of one row: profile statistics per T and the sample count."""
    row = [planes[(name, tag)] for tag in TRANSMITTANCES]
    stats = "; ".join(f"T = {p.transmittance:.0%}: {profile_stats(p)}" for p in row)
    counts = sorted({p.samples for p in row})
    n = " / ".join(str(c) for c in counts)
    dash = "   \u2014   "
    return f"{name}{dash}\u03bc(z) at {stats}{dash}N = {n} samples per configuration"


def legend_handles(columns):
    """Proxy lines for the overlays the figure uses."""
    handles = [
        Line2D([], [], **BOUNDING_STYLE, label="smallest bounding majorant "
               r"$\bar\mu_r = \max(\mu_{max} - \mu_c,\ \mu_c - \mu_{min})$"),
        Line2D([], [], **NONNEGATIVE_STYLE, label="non-negative weights "
               r"$\bar\mu_r = \mu_{max} - \mu_c$"),
        Line2D([], [], **BEST_CONTROL_STYLE,
               label=r"mean of $\mu$ = best constant control $\mu_c$"),
    ]
    if any(c.kind and c.kind.trust_contour for c in columns):
        handles.append(Line2D([], [], color=TRUST_STYLE["colors"], lw=1.4,
                              label=f"relsd of the sample variance = {RELSD_TRUSTED:g} "
                                    "(reliable below)"))
    return handles


def build_figure(figure, planes, dpi):
    """Draw one figure; returns it with its manifest."""
    rows, columns = FIGURE_ROWS[figure], columns_for(figure)
    layout = Layout(len(rows), len(columns), len(columns) // len(TRANSMITTANCES))
    fig = Figure(figsize=layout.size, dpi=dpi)
    fig.text(0.5, layout.line_xy(0.28), FIGURE_TITLES[figure], ha="center", fontsize=11)
    fig.legend(handles=legend_handles(columns), loc="center", frameon=False, fontsize=7.5,
               ncol=4, bbox_to_anchor=(0.5, layout.line_xy(0.6)), handlelength=3.5)
    titles = [c.title(chr(ord("a") + i)) for i, c in enumerate(columns)]
    for col, title in enumerate(titles):
        fig.text(*layout.column_title_xy(col), title, ha="center", va="bottom",
                 fontsize=8.5, fontweight="bold")
        if columns[col].kind:
            draw_colorbar(fig, layout.colorbar_rect(col), columns[col])
    for row, name in enumerate(rows):
        mu_top = 1.08 * max(planes[(name, t)].profile.mu_max for t in TRANSMITTANCES)
        fig.text(*layout.caption_xy(row), caption(name, planes), fontsize=8)
        for col, column in enumerate(columns):
            ax = fig.add_axes(layout.panel_rect(row, col))
            draw_panel(ax, planes[(name, column.tag)], column, mu_top)
    return fig, manifest(figure, rows, columns, titles, planes, fig)


def manifest(figure, rows, columns, titles, planes, fig):
    """What tests and readers need to know about a figure without looking at it."""
    width, height = fig.canvas.get_width_height()
    any_plane = planes[(rows[0], next(iter(TRANSMITTANCES)))]
    return {
        "figure": figure,
        "title": FIGURE_TITLES[figure],
        "files": {"png": f"figure{figure}.png", "pdf": f"figure{figure}.pdf"},
        "rows": list(rows),
        "panels": titles,
        "panel_details": [
            {"title": t, "quantity": c.kind.key if c.kind else "profile",
             "transmittance": c.transmittance,
             "colour_map": c.kind.cmap if c.kind else None,
             "range": list(c.limits()) if c.kind else None}
            for t, c in zip(titles, columns)],
        "image_size_px": [width, height],
        "dpi": fig.dpi,
        "colour_ranges": {
            "mean": f"0 to {MEAN_RANGE_FACTOR:g}T",
            "log10_variance": list(LOG10_VARIANCE_RANGE),
            "zscore": list(ZSCORE_RANGE),
            "log10_relsd_variance": list(LOG10_RELSD_RANGE),
            "relsd_trusted": RELSD_TRUSTED,
        },
        "plane_size": list(any_plane.size),
        "samples": sorted({p.samples for (n, _), p in planes.items() if n in rows}),
    }


# ------------------------------------------------------------------ output

def current_umask():
    """The process's umask (reading it means setting it, so set it back)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path, write):
    """write(tmp) into a temporary file beside path, then rename it into place."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~current_umask())  # mkstemp made it 0600
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def set_map_interpolation(fig, dpi):
    """One flat cell per configuration where a panel has the pixels for it at this dpi
    ('none': also embeds the plane as it is in a PDF); otherwise an anti-aliasing filter,
    not a random pick of one configuration in several (which also bloats the PNG)."""
    width_in, height_in = fig.get_size_inches()
    for ax in fig.axes:
        box = ax.get_position()
        for image in ax.images:
            rows, cols = image.get_array().shape[:2]
            enough = (box.width * width_in * dpi >= cols and
                      box.height * height_in * dpi >= rows)
            image.set_interpolation("none" if enough else "antialiased")


def save_figure(fig, path, fmt, dpi):
    """Save as PNG or PDF at the dpi, atomically; PDFs without a creation date."""
    set_map_interpolation(fig, dpi)
    metadata = {"CreationDate": None} if fmt == "pdf" else None  # reproducible PDFs
    write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=dpi, metadata=metadata))


def save_preview(fig, path):
    """Figure at PREVIEW_DPI as a palette PNG (a third of the RGBA size), atomically."""
    set_map_interpolation(fig, PREVIEW_DPI)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=PREVIEW_DPI)
    buffer.seek(0)
    with Image.open(buffer) as image:
        palette = image.convert("RGB").quantize(
            PREVIEW_COLOURS, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    write_atomic(path, lambda tmp: palette.save(tmp, format="PNG", optimize=True))


def save_json(data, path):
    """Write data as indented UTF-8 JSON, atomically."""
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, ensure_ascii=False)
            f.write("\n")
    write_atomic(path, write)


def write_figure(figure, planes, out, dpi, preview):
    """Render one figure into out/ (PNG, PDF, JSON) and/or the preview PNG."""
    fig, info = build_figure(figure, planes, dpi)
    if out is not None:
        save_figure(fig, out / f"figure{figure}.png", "png", dpi)
        save_figure(fig, out / f"figure{figure}.pdf", "pdf", dpi)
        save_json(info, out / f"figure{figure}.json")
    if preview is not None:
        save_preview(fig, preview)


# --------------------------------------------------------------------- CLI

def parse_figures(text):
    """'1,3' -> [1, 3]; only figures 1, 2 and 3 exist."""
    try:
        figures = sorted({int(f) for f in text.split(",") if f.strip()})
    except ValueError:
        figures = []
    if not figures or any(f not in FIGURE_ROWS for f in figures):
        raise argparse.ArgumentTypeError(f"expected a list of 1, 2, 3, got {text!r}")
    return figures


def parse_dpi(text):
    dpi = int(text)
    if not 10 <= dpi <= 600:
        raise argparse.ArgumentTypeError("dpi must lie in 10..600")
    return dpi


def parse_args(argv):
    p = argparse.ArgumentParser(prog=PROGRAM, description=__doc__.split("\n\n")[0])
    p.add_argument("--data", required=True, type=Path,
                   help="directory with <profile>_T25.csv and _T05.csv (tracklab figure)")
    p.add_argument("--out", type=Path, help="output directory (created)")
    p.add_argument("--figures", type=parse_figures, default=[1, 2, 3],
                   help="comma-separated figures to draw (default 1,2,3)")
    p.add_argument("--dpi", type=parse_dpi, default=DEFAULT_DPI,
                   help="PNG resolution (default %(default)s)")
    p.add_argument("--preview", type=Path, metavar="PATH",
                   help=f"also write figure 1 as a small PNG (dpi {PREVIEW_DPI}, "
                   f"{PREVIEW_COLOURS} colours) for the README")
    args = p.parse_args(argv)
    if args.out is None and args.preview is None:
        p.error("nothing to write: give --out DIR and/or --preview PATH")
    return args


def main(argv=None):
    args = parse_args(argv)
    figures = args.figures if args.out is not None else []
    wanted = sorted(set(figures) | ({1} if args.preview is not None else set()))
    try:
        planes = load_planes(args.data, wanted)
    except InputError as e:
        print(f"{PROGRAM}: {e}", file=sys.stderr)
        return 2
    try:
        for target in filter(None, (args.out, args.preview and args.preview.parent)):
            target.mkdir(parents=True, exist_ok=True)
        for figure in wanted:
            write_figure(figure, planes, args.out if figure in figures else None, args.dpi,
                         args.preview if figure == 1 else None)
    except OSError as e:
        print(f"{PROGRAM}: cannot write the figures: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
