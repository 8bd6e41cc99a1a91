"""Figures of a tracklab figure set (tracklab figure --out DIR [--estimators all]).

    python -m tracklab.figures --data DIR --out DIR [--figures 1,2,3,4] [--preview PATH]
                               [--dpi N] [--layout page|column]

Reads DIR/<profile>_T25.csv and _T05.csv (residual ratio tracking, the 9 built-in
profiles) and, for figure 4, DIR/<estimator>/<profile>_T25.csv and _T05.csv of the other
estimators, and draws

  figure1  const, ramp_up, ramp_down, step, bump  } the supplement's figures 1 and 2: (a)
  figure2  spike, hole, cos, expfall              } profile mu(z), (b) measured mean, (c)
           measured log10 variance at T = 25%, (d)-(f) the same at T = 5%;
  figure3  all 9 profiles per T: (a) analytic and (b) measured log10 variance, (c) z-score
           of the measured mean, (d) log10 of the predicted relative sd of the sample
           variance with its 0.1 contour (reliable below);
  figure4  "Which estimator, at what cost" (T = 25%; figure4b: T = 5%): per profile, the
           error (variance; for biased estimators max(s^2, N (mean - T)^2), an estimate of
           Var + N bias^2 at the plane's N) against the
           lookups per sample of every estimator at its best second parameter, and each
           estimator's efficiency map (log10 efficiency relative to the row's best) with
           its optimum; and figure4_table.csv / .md: every estimator's best configuration
           per profile and T, its efficiency relative to the best estimator, the fitted
           wall-time model seconds = c0 samples + c1 lookups and, for rrt, the mubar the
           wall-time model recommends at mu_c = mean of mu.

each as PNG, PDF (TrueType fonts, maps at their native resolution) and a JSON manifest.
Maps have the estimator's x parameter horizontal and its y parameter growing upwards in
physical units, with the overlay lines the metadata carry, in the colours of the colour
convention (README.md; python/tracklab/map_style.json).

Fixed colour ranges (values outside clamp to the end colours):

  mean                 0 to 2T (T mid-scale)
  log10 variance       -4 to 4 (measured and analytic alike)
  z-score of the mean  -5 to 5, diverging
  log10 relsd of s^2   -3 to 3, contour at relsd = 0.1
  log10 efficiency     -4 to 0 relative to the best estimator of the row

A missing plane leaves its panels empty (figure 4: its estimator out of that row), with
one note on stderr naming it; figure 4 compares the estimators it finds in DIR, labelled by
DIR/estimators.json (tracklab estimators --json) where tracklab figure left it.

Exit status: 0 done, 1 an output could not be written or a plane could not be drawn from
(the message names it), 2 bad arguments, a malformed input, or no plane for any figure
asked for (then nothing is written). Outputs are written atomically.
"""

import argparse
import functools
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from . import _plotting as P
from .errors import ComposeError, InputError
from .profiles import NAMES as PROFILES
from .render import Render, load

PROGRAM = "tracklab.figures"

MEAN_RANGE_FACTOR = 2.0
LOG10_VARIANCE_RANGE = (-4.0, 4.0)
ZSCORE_RANGE = (-5.0, 5.0)
LOG10_RELSD_RANGE = (-3.0, 3.0)
LOG10_EFFICIENCY_RANGE = (-4.0, 0.0)
RELSD_TRUSTED = 0.1  # a sample variance is reliable where its relsd is below this

DEFAULT_DPI = 200  # page layout: 1400 px wide
PREVIEW_DPI = 150  # --preview: figure 1, about 1050 px wide (page layout)
PREVIEW_COLOURS = 256

FIGURE_ROWS = {
    1: ("const", "ramp_up", "ramp_down", "step", "bump"),
    2: ("spike", "hole", "cos", "expfall"),
    3: PROFILES,
}
TRANSMITTANCES = {"T25": 0.25, "T05": 0.05}

# The estimators' descriptors (tracklab estimators --json), which tracklab figure writes
# into the run directory: how figure 4 labels, colours and marks each estimator.
DESCRIPTORS = "estimators.json"
FALLBACK_MARKERS = "os^vDPX*h<>p"  # a directory without descriptors: by order
FIGURE4_PARTS = {"4": "T25", "4b": "T05"}

Y_LABEL_GAP = 0.36  # inches left of a panel with y tick labels and label
SHARED_GAP = 0.07  # between panels that share the y axis
GROUP_EXTRA = 0.12  # more between the T groups
CAPTION_H = 0.15
BELOW_TICKS = 0.15  # x tick labels
BELOW_LABEL = 0.27  # x tick labels and label


def input_path(data_dir, name, tag, estimator="rrt"):
    """DIR/<profile>_<tag>.csv for rrt, DIR/<estimator>/<profile>_<tag>.csv otherwise."""
    d = Path(data_dir)
    return (d if estimator == "rrt" else d / estimator) / f"{name}_{tag}.csv"


def load_plane(data_dir, name, tag, estimator="rrt", columns=None):
    """Read and check one plane of the set (only these columns, where given)."""
    path = input_path(data_dir, name, tag, estimator)
    if not path.is_file():
        raise InputError(f"missing input {path}: run `tracklab figure --out {data_dir}"
                         + (" --estimators all" if estimator != "rrt" else "")
                         + "` to write the planes")
    r = load(path, columns)
    if r.estimator != estimator:
        raise InputError(f"{path}: holds estimator {r.estimator}, expected {estimator}")
    if r.profile != name:
        raise InputError(f"{path}: holds profile {r.profile}, expected {name}")
    t = TRANSMITTANCES[tag]
    if r.transmittance is None or abs(r.transmittance - t) > 1e-6 * t:
        raise InputError(f"{path}: transmittance {r.transmittance}, expected {t}")
    if r.tile is not None:
        raise InputError(f"{path}: a tile ({r.metadata['tile']}), not a whole plane")
    if not r.samples or r.samples < 2:
        raise InputError(f"{path}: expected a sample count >= 2")
    return r


def needed_planes(figures):
    names = [n for n in PROFILES if any(n in FIGURE_ROWS[f] for f in figures if f in
                                        FIGURE_ROWS)]
    return [(n, tag) for n in names for tag in TRANSMITTANCES]


def load_rrt(data_dir, figures):
    """({(profile, tag): Render}, [missing paths]) of the rrt planes figures 1-3 need:
    a missing plane leaves its panels empty; one that is there must be readable."""
    planes, missing = {}, []
    columns = ("mean", "log10_variance", "ref_log10_variance", "ref_log10_relsd_variance",
               "zscore")
    for n, tag in needed_planes(figures):
        if not input_path(data_dir, n, tag).is_file():
            missing.append(input_path(data_dir, n, tag))
            continue
        r = load_plane(data_dir, n, tag, columns=columns)
        for col in columns:
            if not r.has(col):
                raise InputError(f"{input_path(data_dir, n, tag)}: lacks the column {col}")
        planes[(n, tag)] = r
    return planes, missing


def grid_rows(figure, planes):
    """The profiles of a figure with at least one plane."""
    return [n for n in FIGURE_ROWS[figure] if any((n, t) in planes for t in TRANSMITTANCES)]


def has_planes(d):
    return any(d.glob(f"*_{tag}.csv") for tag in TRANSMITTANCES)


def estimators_present(data_dir):
    """The estimators with planes in DIR: rrt in DIR itself, every other in DIR/<name>/
    (found there, not from a list: an estimator added to the program is in figure 4)."""
    d = Path(data_dir)
    subdirs = sorted(p.name for p in d.iterdir() if p.is_dir() and has_planes(p)) \
        if d.is_dir() else []
    return ["rrt"] + [e for e in subdirs if e != "rrt"]


def naming_plane(fn):
    """Report a failure to draw from a plane as a ComposeError naming the plane (the
    first Render argument), not as a traceback: the planes stay, and the message says
    which one holds the value the composer could not use."""
    @functools.wraps(fn)
    def wrapper(*args, **kw):
        try:
            return fn(*args, **kw)
        except ComposeError:
            raise
        except Exception as e:  # noqa: BLE001 -- any value the composer mishandles
            r = next((a for a in list(args) + list(kw.values()) if isinstance(a, Render)),
                     None)
            where = f"{r.source} ({r.estimator}, {r.profile})" if r else "figure"
            raise ComposeError(f"{where}: {fn.__name__} failed: {type(e).__name__}: {e} "
                               "(the planes are kept; please report this with the plane)"
                               ) from e
    return wrapper


# ============================================================ figures 1 to 3

@dataclass(frozen=True)
class MapKind:
    key: str
    title: str
    short: str  # column header
    label: str  # colour bar
    cmap: str
    values: Callable
    limits: Callable  # T -> (lo, hi)
    lines: tuple = ("bounding", "nonnegative")
    trust_contour: bool = False
    ticks: Optional[Callable] = None  # T -> (ticks, labels)


def _log10_relsd(r):
    return r.grid("ref_log10_relsd_variance")


MEAN = MapKind("mean", "mean (measured)", "mean", "mean, 0 to 2T", P.COLOUR_MAP,
               lambda r: r.grid("mean") / r.transmittance,
               lambda t: (0.0, MEAN_RANGE_FACTOR),
               ticks=lambda t: ([0.0, 1.0, 2.0], ["0", "T", "2T"]))
_VAR_TICKS = ([-4.0, -2.0, 0.0, 2.0, 4.0], None)
LOG10_VARIANCE = MapKind("log10_variance", "log10 var. (measured)", "log10 var.",
                         "log10 variance\n(measured)", P.COLOUR_MAP,
                         lambda r: r.grid("log10_variance"),
                         lambda t: LOG10_VARIANCE_RANGE,
                         lines=("bounding", "nonnegative", "optimum"),
                         ticks=lambda t: _VAR_TICKS)
ANALYTIC_LOG10_VARIANCE = MapKind("analytic_log10_variance", "log10 var. (analytic)",
                                  "analytic", "log10 variance\n(analytic)", P.COLOUR_MAP,
                                  lambda r: r.grid("ref_log10_variance"),
                                  lambda t: LOG10_VARIANCE_RANGE,
                                  lines=("bounding", "nonnegative", "optimum"),
                                  ticks=lambda t: _VAR_TICKS)
ZSCORE = MapKind("zscore", "z-score of the mean", "z-score", "z-score of\nthe mean",
                 "RdBu_r", lambda r: r.grid("zscore"), lambda t: ZSCORE_RANGE,
                 ticks=lambda t: ([-5.0, 0.0, 5.0], None))
LOG10_RELSD = MapKind("log10_relsd", "log10 relsd of s\u00b2", "relsd s\u00b2",
                      "log10 relsd of\nsample variance", "cividis", _log10_relsd,
                      lambda t: LOG10_RELSD_RANGE, trust_contour=True,
                      ticks=lambda t: ([-3.0, -1.0, 1.0, 3.0], None))


@dataclass(frozen=True)
class Column:
    kind: Optional[MapKind]  # None: the profile plot
    tag: str

    @property
    def transmittance(self):
        return TRANSMITTANCES[self.tag]

    def title(self, letter, with_t=True):
        what = self.kind.title if self.kind else "profile \u03bc(z)"
        return f"({letter}) {what}" + (f", {self.transmittance:.0%}" if with_t else "")

    def short(self, letter):
        return f"({letter}) " + (self.kind.short if self.kind else "\u03bc(z)")

    def limits(self):
        return self.kind.limits(self.transmittance) if self.kind else None


def kinds_for(figure):
    return ((None, MEAN, LOG10_VARIANCE) if figure in (1, 2) else
            (ANALYTIC_LOG10_VARIANCE, LOG10_VARIANCE, ZSCORE, LOG10_RELSD))


def columns_for(figure):
    return [Column(k, tag) for tag in TRANSMITTANCES for k in kinds_for(figure)]


FIGURE_TITLES = {
    1: "Figure 1. Residual ratio tracking over the plane of configurations: expected "
       "value and log10 variance, T = 25% (a-c) and 5% (d-f)",
    2: "Figure 2. Residual ratio tracking over the plane of configurations: expected "
       "value and log10 variance, T = 25% (a-c) and 5% (d-f)",
    3: "Figure 3. What the supplement could not show: analytic vs measured variance, "
       "bias check of the mean, and where the sample variance can be trusted",
}


def profile_stats(r):
    mu = r.mean_mu
    return (f"mean {mu:.4g}, min {r.metadata['mu_min']:.4g}, "
            f"max {r.metadata['mu_max']:.4g}")


def caption(name, planes, tags):
    rows = [planes[(name, tag)] for tag in tags if (name, tag) in planes]
    stats = "; ".join(f"T = {r.transmittance:.0%}: {profile_stats(r)}" for r in rows)
    n = " / ".join(str(c) for c in sorted({r.samples for r in rows}))
    return f"{name} \u2014 \u03bc(z) at {stats} \u2014 N = {n}"


def cell_gaps(kinds, group_index):
    """(gap, weight) cells of one T group: y labels on the profile and the first map."""
    cells, first_map = [], True
    for k in kinds:
        if k is None:
            gap = Y_LABEL_GAP
        elif first_map:
            gap, first_map = Y_LABEL_GAP, False
        else:
            gap = SHARED_GAP
        cells.append((gap, 1.0))
    if group_index:
        cells[0] = (cells[0][0] + GROUP_EXTRA, 1.0)
    return cells


@naming_plane
def draw_profile(ax, r, mu_top, xlabel):
    z = np.linspace(0.0, 1.0, 2001)
    mu = r.mu(z)
    if mu is not None:
        ax.plot(z, mu, color="black", lw=1.0)
    ax.axhline(r.mean_mu, **P.line_styles()["optimum"])
    ax.set_xlim(0.0, 1.0)
    ax.set_xticks([0.0, 0.5, 1.0], ["0", "0.5", "1"])
    ax.set_ylim(0.0, mu_top)
    ax.grid(alpha=0.3, lw=0.4)
    ax.set_ylabel("\u03bc(z)")
    if xlabel:
        ax.set_xlabel("z")


@naming_plane
def draw_kind_map(ax, r, kind, show_y, xlabel):
    lo, hi = kind.limits(r.transmittance)
    P.draw_map(ax, r, kind.values(r), lo, hi, kind.cmap)
    P.draw_lines(ax, r, kind.lines)
    if kind.trust_contour:
        P.draw_contour(ax, r, kind.values(r), math.log10(RELSD_TRUSTED), **P.TRUST_STYLE)
    if xlabel:
        ax.set_xlabel(P.symbol(r.x_name))
    if show_y:
        ax.set_ylabel(P.symbol(r.y_name))
    else:
        ax.tick_params(labelleft=False)


def grid_legend(columns):
    handles = P.legend_handles([
        ("bounding", "smallest bounding majorant "
                     r"$\bar\mu_r = \max(\mu_{max} - \mu_c,\ \mu_c - \mu_{min})$"),
        ("nonnegative", r"non-negative weights $\bar\mu_r = \mu_{max} - \mu_c$"),
        ("optimum", r"mean of $\mu$ = best constant control $\mu_c$"),
    ])
    if any(c.kind and c.kind.trust_contour for c in columns):
        from matplotlib.lines import Line2D
        handles.append(Line2D([], [], color=P.TRUST_STYLE["colors"], lw=1.1,
                              label=f"relsd of the sample variance = {RELSD_TRUSTED:g} "
                                    "(reliable below)"))
    return handles


def add_legend(sheet, handles, ncol):
    rows = math.ceil(len(handles) / ncol)
    top = sheet.y
    height = rows * P.FONT * 1.55 / 72.0 + 0.04
    sheet.space(height)

    def draw(fig, frac, point):
        x, y = point(sheet.width / 2, top)
        fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(x, y),
                   frameon=False, ncol=ncol, fontsize=P.FONT, handlelength=3.0,
                   borderaxespad=0.0, borderpad=0.1, columnspacing=1.2, labelspacing=0.3,
                   handletextpad=0.5)
    sheet.later(draw)


def build_grid_figure(figure, planes, layout, dpi):
    """Figures 1 to 3: one line of panels per profile (page) or per profile and T
    (column), colour bars at the bottom."""
    rows, columns = grid_rows(figure, planes), columns_for(figure)
    kinds = kinds_for(figure)
    tags = list(TRANSMITTANCES)
    sheet = P.Sheet(P.LAYOUT_WIDTHS[layout])
    sheet.text(FIGURE_TITLES[figure], size=P.TITLE_FONT)
    sheet.space(0.04)
    add_legend(sheet, grid_legend(columns), 2 if layout == "page" else 1)
    titles = [c.title(P.panel_letter(i)) for i, c in enumerate(columns)]
    if layout == "page":
        groups = [tags]  # one line holds both T groups
    else:
        groups = [[t] for t in tags]  # a line per T
    cells_line = []
    for gi, _ in enumerate(groups[0]):
        cells_line += cell_gaps(kinds, gi)
    header_y = sheet.y
    sheet.space((2.6 if layout == "page" else 1.3) * P.HEADER_FONT / 72.0)
    first_rects = None
    lines = [(name, g) for name in rows for g in groups]
    for li, (name, line_tags) in enumerate(lines):
        last = li == len(lines) - 1
        one = planes.get((name, line_tags[0]))
        text = caption(name, planes, tags) if layout == "page" else \
            f"{name}, T = {TRANSMITTANCES[line_tags[0]]:.0%} \u2014 " + (
                f"\u03bc: {profile_stats(one)} \u2014 N = {one.samples}" if one
                else "no plane")
        sheet.text(text, size=P.FONT, x=0.05, ha="left", width=sheet.width - 0.1)
        sheet.space(0.03)
        rects = sheet.row(cells_line)
        first_rects = first_rects or rects
        mu_top = 1.08 * max(float(planes[(name, t)].metadata["mu_max"]) for t in tags
                            if (name, t) in planes)
        col_index = 0
        for tag in line_tags:
            for ki, kind in enumerate(kinds):
                r = planes.get((name, tag))
                rect = rects[col_index]
                col_index += 1
                show_y = kind is None or ki == (1 if kinds[0] is None else 0)

                # bound now: the axes are drawn at build time, after the loop
                def draw(ax, r=r, kind=kind, show_y=show_y, last=last, w=rect[2],
                         top=mu_top, absent=f"no plane {name}_{tag}"):
                    P.ticks(ax, 4 if w > 0.8 else 3)
                    if r is None:
                        draw_missing(ax, absent)
                    elif kind is None:
                        draw_profile(ax, r, top, last)
                    else:
                        draw_kind_map(ax, r, kind, show_y, last)
                sheet.axes(rect, draw)
        sheet.space(BELOW_LABEL if last else BELOW_TICKS)
    # column titles above the first line, and the T of each group (page layout)
    ncols = len(kinds)
    if layout == "page":
        header_titles = [c.short(P.panel_letter(i)) for i, c in enumerate(columns)]
        for g, tag in enumerate(tags):
            group = first_rects[g * ncols:(g + 1) * ncols]
            left, right = group[0][0], group[-1][0] + group[-1][2]
            sheet.text_at((left + right) / 2, header_y + P.HEADER_FONT * 1.1 / 72.0,
                          f"T = {TRANSMITTANCES[tag]:.0%}", ha="center", va="baseline",
                          fontsize=P.HEADER_FONT + 0.5, fontweight="bold")
    else:
        header_titles = [c.short(P.panel_letter(i)) for i, c in enumerate(columns[:ncols])]
    title_y = header_y + (2.4 if layout == "page" else 1.1) * P.HEADER_FONT / 72.0
    for (x, _, w, _), title in zip(first_rects, header_titles):
        sheet.text_at(x + w / 2, title_y, title, ha="center", va="baseline",
                      fontsize=P.HEADER_FONT, fontweight="bold")
    # colour bars
    sheet.space(0.05)
    bar_rects = sheet.row(cells_line, height=0.08)
    line_columns = columns if layout == "page" else columns[:len(kinds)]
    for rect, column in zip(bar_rects, line_columns):
        if column.kind is None:
            continue

        def bar(fig, frac, point, rect=rect, column=column):
            lo, hi = column.limits()
            tk = column.kind.ticks(column.transmittance) if column.kind.ticks else (None,
                                                                                    None)
            P.colorbar(fig, fig.add_axes(frac(rect)), lo, hi, column.kind.cmap,
                       column.kind.label, *tk)
        sheet.later(bar)
    sheet.space(0.44)
    fig = sheet.build(dpi=dpi)
    return fig, grid_manifest(figure, rows, columns, titles, planes, fig, layout)


def grid_manifest(figure, rows, columns, titles, planes, fig, layout):
    width, height = fig.canvas.get_width_height()
    any_plane = next(planes[(n, t)] for n in rows for t in TRANSMITTANCES if (n, t) in planes)
    return {
        "figure": figure,
        "title": FIGURE_TITLES[figure],
        "files": {"png": f"figure{figure}.png", "pdf": f"figure{figure}.pdf"},
        "layout": layout,
        "size_in": [round(float(s), 3) for s in fig.get_size_inches()],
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
        "plane_size": [any_plane.width, any_plane.height],
        "samples": sorted({p.samples for (n, _), p in planes.items() if n in rows}),
        "sources": sorted(f"{n}_{t}.csv" for (n, t) in planes if n in rows),
        "missing": sorted(f"{n}_{t}.csv" for n in FIGURE_ROWS[figure] for t in TRANSMITTANCES
                          if (n, t) not in planes),
        "tracklab_version": any_plane.metadata.get("version"),
    }


# ============================================================ figure 4

def trusted_mask(r):
    """Configurations whose sample variance can be trusted: the predicted relsd of the
    sample variance below RELSD_TRUSTED where a closed form exists, else the measured
    one (itself unreliable in heavy tails: the best available), and, where the closed
    form gives the variance, a sample variance within a factor of 2 of it; and every
    configuration exact up to rounding (exact_grid)."""
    relsd = r.grid("ref_relsd_variance") if r.has("ref_relsd_variance") else None
    measured = r.grid("relsd_variance") if r.has("relsd_variance") else None
    if relsd is None:
        relsd = np.full(r.shape, np.nan)
    if measured is None:
        measured = np.full(r.shape, np.nan)
    use = np.where(np.isnan(relsd), measured, relsd)
    with np.errstate(all="ignore"):
        ok = use < RELSD_TRUSTED
        if r.has("ref_variance"):
            # a closed-form variance the sample variance misses by more than a factor
            # of 2 (next-flight: 1e-14 measured where the truth overflows a double)
            ref, var = r.grid("ref_variance"), r.grid("variance")
            ratio = var / ref
            floor = 100.0 * (r.transmittance * FLOAT_EPSILON[32]) ** 2
            agree = (np.isnan(ref) | ((ratio > 0.5) & (ratio < 2.0))
                     | ((np.maximum(var, ref) <= floor) & (var >= 0)))
            ok &= agree
        # an exact configuration's zero (or rounding) sample variance is the truth, though
        # its relsd is 0 / 0
        return ok | exact_grid(r)


@dataclass
class Best:
    """An estimator's best configuration on one plane."""
    estimator: str
    render: object
    iy: int
    ix: int
    efficiency: float
    error: float
    cost: float
    trusted: bool

    @functools.cached_property
    def exact(self):
        """Exact up to rounding (exact_grid)."""
        return bool(exact_grid(self.render)[self.iy, self.ix])

    @property
    def rank_key(self):
        """Trusted optima first (an untrusted one's efficiency is a guess), exact ones
        first among those (their efficiency measures rounding, or is infinite), then by
        efficiency."""
        return (not self.trusted, not self.exact, -self.efficiency)

    @property
    def x(self):
        return float(self.render.x[self.ix])

    @property
    def y(self):
        return None if self.render.one_row else float(self.render.y[self.iy])

    def params(self, digits=3):
        r = self.render
        s = f"{r.x_name} = {self.x:.{digits}g}"
        if not r.one_row:
            s += f", {r.y_name} = {self.y:.{digits}g}"
        return s


def error_grid(r):
    """The error per sample at each configuration's budget of N samples, as the program's
    efficiency column counts it (core/result.c): the variance, or for biased estimators
    max(s^2, N (mean - T)^2), an estimate of Var + N bias^2 (a bias does not average
    away)."""
    v = r.grid("variance")
    if r.biased:
        b = r.grid("mean") - r.transmittance
        return np.fmax(v, r.grid("samples") * b * b)
    return v


def cost_grid(r):
    """Expected lookups per sample (ref_cost), measured where no closed form."""
    c = r.grid("cost")
    if r.has("ref_cost"):
        ref = r.grid("ref_cost")
        c = np.where(np.isfinite(ref), ref, c)
    return c


def efficiency_grid(r):
    """Efficiency 1 / (error x lookups) with the error of error_grid and the lookups of
    cost_grid; +inf where the error is exactly zero (an exact estimator) or the product
    underflows; NaN where there is no measurement to rate: an error that is NaN, infinite
    or negative, zero with the mean off T, or lookups that are not a positive finite
    number."""
    err, cost = error_grid(r), cost_grid(r)
    with np.errstate(all="ignore"):
        rated = np.isfinite(err) & (err >= 0) & np.isfinite(cost) & (cost > 0)
        rated &= (err > 0) | exact_grid(r)  # zero error with the mean off T: degenerate
        e = 1.0 / (err * cost)
    return np.where(rated & (e > 0), e, np.nan)


FLOAT_EPSILON = {32: 2.0 ** -24, 64: 2.0 ** -53}


def exact_grid(r):
    """Where the estimator is exact up to rounding: the error as max(s^2, N (mean - T)^2)
    (for every estimator: a zero sample variance whose mean misses T is a degenerate
    measurement, not an exact one) at most the rounding floor of the per-sample
    arithmetic, 100 (T eps)^2, or N bias^2 with the bias at the program's bound on rounding
    (the rounding column, relative to T). There the efficiency says more about float
    arithmetic than about the estimator."""
    t = r.transmittance
    bits = r.grid("precision") if r.has("precision") else np.full(r.shape, 64.0)
    eps = np.where(bits == 64, FLOAT_EPSILON[64], FLOAT_EPSILON[32])  # unknown: coarser
    n = r.grid("samples")
    with np.errstate(all="ignore"):
        floor = 100.0 * (t * eps) ** 2
        if r.has("rounding"):
            bias = r.grid("rounding") * t
            floor = np.where(np.isfinite(bias) & (n > 0), np.fmax(floor, n * bias * bias),
                             floor)
        var, dev = r.grid("variance"), n * (r.grid("mean") - t) ** 2
        return np.isfinite(var) & (var >= 0) & np.isfinite(dev) & (np.fmax(var, dev) <= floor)


@naming_plane
def best_of(estimator, r):
    """The configuration of largest efficiency among the trusted ones (all where none
    is), an infinite efficiency (zero error) included; None where nothing is rated."""
    eff = efficiency_grid(r)
    ok = trusted_mask(r) & ~np.isnan(eff)
    trusted = bool(ok.any())
    pool = np.where(ok, eff, np.nan) if trusted else eff
    if np.isnan(pool).all():
        return None
    iy, ix = np.unravel_index(int(np.nanargmax(pool)), pool.shape)
    return Best(estimator, r, int(iy), int(ix), float(eff[iy, ix]),
                float(error_grid(r)[iy, ix]), float(cost_grid(r)[iy, ix]), trusted)


@naming_plane
def curve_of(r):
    """(cost, error) per x column at the row of best (trusted) efficiency."""
    eff = efficiency_grid(r)
    ok = trusted_mask(r) & np.isfinite(eff)
    err, cost = error_grid(r), cost_grid(r)
    xs, ys = [], []
    for ix in range(r.shape[1]):
        col = np.where(ok[:, ix], eff[:, ix], np.nan)
        if not np.isfinite(col).any():
            continue
        iy = int(np.nanargmax(col))
        if np.isfinite(cost[iy, ix]) and cost[iy, ix] > 0 and err[iy, ix] > 0:
            xs.append(cost[iy, ix])
            ys.append(err[iy, ix])
    order = np.argsort(xs)
    return np.asarray(xs)[order], np.asarray(ys)[order]


# What figure 4 and its table read of each plane.
COMPARISON_COLUMNS = ("mean", "variance", "cost", "efficiency", "ref_mean", "ref_variance",
                      "ref_cost", "ref_efficiency", "ref_relsd_variance", "relsd_variance",
                      "precision", "rounding", "bias", "zscore", "log10_variance")


@dataclass(frozen=True)
class Style:
    short: str
    colour: str
    marker: str


class Comparison(dict):
    """{estimator: {(profile, tag): Render}} with each estimator's Style."""
    styles = {}

    def style(self, e):
        if e in self.styles:
            return self.styles[e]
        i = list(self).index(e) if e in self else 0
        return Style(e, f"C{i % 10}", FALLBACK_MARKERS[i % len(FALLBACK_MARKERS)])


def load_styles(data_dir):
    """{name: Style} from DIR/estimators.json where tracklab figure wrote it, else {}."""
    path = Path(data_dir) / DESCRIPTORS
    if not path.is_file():
        return {}
    import json
    try:
        with open(path, encoding="utf-8") as f:
            items = json.load(f)["estimators"]
        return {d["name"]: Style(d["short_label"], d["colour"], d["marker"]) for d in items}
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise InputError(f"{path}: not the estimators' descriptors of tracklab estimators "
                         f"--json ({type(e).__name__}: {e}); delete it or write it again")


def load_comparison(data_dir):
    """({estimator: {(profile, tag): Render}}, [missing plane paths]) of the planes
    present: figure 4 compares what the directory holds (an estimator or a profile may be
    missing), 2-D planes first, rrt first of all. A plane that is there but unreadable is
    an InputError naming it."""
    present = estimators_present(data_dir)
    if len(present) < 2:
        raise InputError(f"{data_dir}: no estimator subdirectories (figure 4 needs "
                         "`tracklab figure --estimators all`)")
    out, missing = {}, []
    for e in present:
        planes = {}
        for n in PROFILES:
            for tag in TRANSMITTANCES:
                path = input_path(data_dir, n, tag, e)
                if not path.is_file():
                    missing.append(path)
                    continue
                r = load_plane(data_dir, n, tag, e, columns=COMPARISON_COLUMNS)
                for col in ("mean", "variance", "cost"):
                    if not r.has(col):
                        raise InputError(f"{path}: lacks the column {col}")
                planes[(n, tag)] = r
        if planes:
            out[e] = planes
    if len(out) < 2:
        raise InputError(f"{data_dir}: planes of fewer than two estimators (figure 4 "
                         "needs `tracklab figure --estimators all`)")
    one_row = {e: next(iter(p.values())).one_row for e, p in out.items()}
    styles = load_styles(data_dir)
    listed = list(styles)  # the program's order, where it left its descriptors
    order = sorted(out, key=lambda e: (e != "rrt", one_row[e],
                                       listed.index(e) if e in listed else len(listed), e))
    comp = Comparison((e, out[e]) for e in order)
    comp.styles = styles
    return comp, missing


def rank(bests):
    """(ranked optima, top): the optima in table order (Best.rank_key), and the
    efficiency others are measured against: the best trusted one's that is not exact
    (an exact one's is rounding or infinite and never divides), else the best one's that
    is not exact; NaN where there is none."""
    ranked = sorted((b for b in bests if b), key=lambda b: b.rank_key)
    inexact = [b for b in ranked if not b.exact and math.isfinite(b.efficiency)]
    pool = [b for b in inexact if b.trusted] or inexact
    return ranked, max((b.efficiency for b in pool), default=math.nan)


def relative_efficiency(best, top):
    """best's efficiency / top, where both are rates to compare: trusted, not exact."""
    if best is None or not best.trusted or best.exact or not (0 < top < math.inf):
        return None
    return best.efficiency / top


def reciprocal(x):
    """1 / x for a positive finite x (inf where that overflows), else None."""
    if x is None or not (0 < x < math.inf):
        return None
    return 1.0 / x


def fit_time_model(planes):
    """seconds = c0 samples + c1 lookups by least squares over the planes (both >= 0)."""
    a, b = [], []
    for r in planes:  # planes without a usable time or count say nothing of the model
        cost = r.grid("cost")
        samples = float(r.width * r.height * r.samples)
        lookups = float(np.sum(cost[np.isfinite(cost) & (cost >= 0)])) * r.samples
        seconds = r.metadata.get("seconds")
        if isinstance(seconds, (int, float)) and math.isfinite(seconds) and seconds >= 0 \
                and math.isfinite(lookups):
            a.append([samples, lookups])
            b.append(float(seconds))
    a, b = np.array(a, dtype=float).reshape(-1, 2), np.array(b, dtype=float)
    candidates = []
    if len(b) >= 2 and np.linalg.matrix_rank(a) == 2:
        c, *_ = np.linalg.lstsq(a, b, rcond=None)
        if (c >= 0).all():
            candidates.append(c)
    for j in (0, 1):  # one term only
        col = a[:, j]
        if col @ col > 0:
            c = np.zeros(2)
            c[j] = max(0.0, (col @ b) / (col @ col))
            candidates.append(c)
    if not candidates:
        return {"c0": None, "c1": None, "r2": None, "planes": len(b)}
    best = min(candidates, key=lambda c: float(np.sum((a @ c - b) ** 2)))
    ss = float(np.sum((b - b.mean()) ** 2))
    r2 = 1.0 - float(np.sum((a @ best - b) ** 2)) / ss if ss > 0 else None
    return {"c0": float(best[0]), "c1": float(best[1]), "r2": r2, "planes": len(b),
            "seconds_total": float(b.sum())}


@naming_plane
def rrt_control_variance(r):
    """S = int (mu - mean mu)^2, from ref_variance: S(mu_c) = mubar log1p(V / T^2) =
    S + (mean - mu_c)^2 at every configuration with a finite closed form."""
    if not r.has("ref_variance"):
        return None
    v = r.grid("ref_variance")
    t = r.transmittance
    mubar = np.broadcast_to(r.x, r.shape)
    mu_c = np.broadcast_to(r.y[:, None], r.shape)
    with np.errstate(all="ignore"):
        s = mubar * np.log1p(v / (t * t)) - (r.mean_mu - mu_c) ** 2
    ok = np.isfinite(v) & (v > 0) & (v < 1e300)
    # the configurations nearest mu_c = mean: least cancellation
    if not ok.any():
        return None
    dist = np.abs(mu_c - r.mean_mu)
    near = ok & (dist <= np.min(dist[ok]) + 1e-12)
    return float(np.median(s[near]))


def rrt_wall_time(s, t, c0, c1):
    """Var x time per sample = T^2 expm1(S / mubar) (c0 + c1 mubar) at mu_c = mean of mu.

    It falls monotonically in mubar towards T^2 S c1 (expm1(u) and expm1(u)/u grow in
    u = S / mubar), so there is no finite optimum: report the mubar at which the
    wall-time efficiency reaches 90% and 99% of its limit."""
    if s is None or not (0 < s < math.inf) or c1 is None or c0 is None or \
            not (0 < c1 < math.inf) or not (0 <= c0 < math.inf):
        return None
    limit = t * t * s * c1

    def cost(m):
        u = s / m
        return math.inf if u > 700.0 else t * t * math.expm1(u) * (c0 + c1 * m)

    out = {"S": s, "limit_efficiency": 1.0 / limit}
    for share in (0.9, 0.99):
        target = limit / share
        lo, hi = s / 700.0, max(1.0, s)
        while cost(hi) > target:
            hi *= 2.0
            if hi > 1e15:
                break
        for _ in range(200):
            mid = math.sqrt(lo * hi)
            if cost(mid) > target:
                lo = mid
            else:
                hi = mid
        out[f"mubar_{int(share * 100)}"] = hi
    return out


def comparison_rows(comp, models):
    """The table: per profile and T, every estimator's best configuration."""
    rows = []
    for n in PROFILES:
        for tag, t in TRANSMITTANCES.items():
            ranked, top = rank(best_of(e, comp[e][(n, tag)]) for e in comp
                               if (n, tag) in comp[e])
            for place, b in enumerate(ranked, 1):
                r = b.render
                m = models.get(b.estimator, {})
                time_per_sample = (m["c0"] + m["c1"] * b.cost
                                   if m.get("c0") is not None else None)
                ref_eff = (float(r.grid("ref_efficiency")[b.iy, b.ix])
                           if r.has("ref_efficiency") else None)
                row = {
                    "profile": n, "T": t, "estimator": b.estimator, "rank": place,
                    "x_param": r.x_name, "x": b.x, "y_param": r.y_name or "",
                    "y": b.y, "error_kind": "Var + N bias^2" if r.biased else "variance",
                    "error": b.error, "lookups_per_sample": b.cost,
                    "efficiency": b.efficiency, "ref_efficiency": ref_eff,
                    # an untrusted optimum's measured efficiency cannot be compared,
                    # an exact one's is rounding
                    "relative_efficiency": relative_efficiency(b, top),
                    "trusted": b.trusted, "exact_to_rounding": b.exact,
                    "samples": r.samples,
                    "time_per_sample_s": time_per_sample,
                    "time_efficiency": (None if b.exact or time_per_sample is None
                                        else reciprocal(b.error * time_per_sample)),
                }
                if b.estimator == "rrt" and not r.one_row:
                    wt = rrt_wall_time(rrt_control_variance(r), t, m.get("c0"), m.get("c1"))
                    row.update({"rrt_mu_c": r.mean_mu,
                                "rrt_S": wt["S"] if wt else None,
                                "rrt_time_mubar_90": wt["mubar_90"] if wt else None,
                                "rrt_time_mubar_99": wt["mubar_99"] if wt else None})
                rows.append(row)
    return rows


TABLE_COLUMNS = ("profile", "T", "estimator", "rank", "x_param", "x", "y_param", "y",
                 "error_kind", "error", "lookups_per_sample", "efficiency",
                 "ref_efficiency", "relative_efficiency", "trusted",
                 "exact_to_rounding", "samples",
                 "time_per_sample_s", "time_efficiency", "rrt_mu_c", "rrt_S",
                 "rrt_time_mubar_90", "rrt_time_mubar_99")


def _cell(v, digits=4):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.{digits}g}"
    return str(v)


def table_csv(rows):
    lines = [",".join(TABLE_COLUMNS)]
    for row in rows:
        lines.append(",".join(_cell(row.get(c), 10) for c in TABLE_COLUMNS))
    return "\n".join(lines) + "\n"


def table_md(rows, models):
    out = ["# Which estimator, at what cost", "",
           "Per profile and T, every estimator's best configuration: the one of largest "
           "measured efficiency 1 / (error x lookups per sample) among those whose sample "
           f"variance can be trusted (predicted relsd of s^2 below {RELSD_TRUSTED:g}, "
           "measured where no closed form, and within a factor of 2 of the closed-form "
           "variance where there is one; `trusted: no` where no configuration qualifies"
           " and the best of all is shown, without a relative efficiency: a sample variance "
           "there is typically far below the true one, see ref_efficiency). Error: the variance, for biased estimators "
           "Var + N bias^2 at the plane's N samples (a bias does not average away), estimated "
           "as max(s^2, N (mean - T)^2) as the program's efficiency column does. Lookups: "
           "expected per sample (closed form), "
           "measured where none. Relative: efficiency / the best estimator's. `exact`: "
           "the error is at the rounding floor of the per-sample arithmetic (a variance of "
           "at most 100 (T eps)^2, eps = 2^-24 in float, and a bias within the rounding "
           "column's bound) or zero (efficiency inf): such an "
           "estimator is exact on this profile up to rounding, and its efficiency "
           "measures float arithmetic, not the estimator; the ranking among exact ones "
           "means nothing.", ""]
    for n in PROFILES:
        for tag, t in TRANSMITTANCES.items():
            sel = [r for r in rows if r["profile"] == n and r["T"] == t]
            if not sel:
                continue
            out += [f"## {n}, T = {t:.0%}", "",
                    "| rank | estimator | parameters | error | value | lookups/sample | "
                    "efficiency | relative | trusted | exact |",
                    "|---:|---|---|---|---:|---:|---:|---:|---|---|"]
            for r in sel:
                params = f"{r['x_param']} = {_cell(r['x'])}"
                if r["y_param"]:
                    params += f", {r['y_param']} = {_cell(r['y'])}"
                out.append(f"| {r['rank']} | {r['estimator']} | {params} | "
                           f"{r['error_kind']} | {_cell(r['error'])} | "
                           f"{_cell(r['lookups_per_sample'])} | {_cell(r['efficiency'])} | "
                           f"{_cell(r['relative_efficiency'], 3)} | {_cell(r['trusted'])} | "
                           f"{_cell(r['exact_to_rounding'])} |")
            rrt = next((r for r in sel if r["estimator"] == "rrt"), None)
            if rrt and rrt.get("rrt_time_mubar_90"):
                out += ["", f"rrt at mu_c = mean of mu = {_cell(rrt['rrt_mu_c'])} "
                        f"(S = {_cell(rrt['rrt_S'])}): Var x wall time falls with mubar "
                        "towards its limit and has no finite minimum; the wall-time model "
                        f"reaches 90% of the limit's efficiency at mubar = "
                        f"{_cell(rrt['rrt_time_mubar_90'])}, 99% at "
                        f"{_cell(rrt['rrt_time_mubar_99'])}."]
            out.append("")
    out += ["## Wall-time model", "",
            "seconds = c0 x samples + c1 x lookups, least squares (non-negative) over each "
            "estimator's planes (samples = width x height x samples, lookups = sum of "
            "cost x samples, seconds from the metadata).", "",
            "| estimator | planes | c0 (s/sample) | c1 (s/lookup) | c0/c1 (lookups) | R^2 |",
            "|---|---:|---:|---:|---:|---:|"]
    for e, m in models.items():
        ratio = m["c0"] / m["c1"] if m.get("c1") else None
        out.append(f"| {e} | {m['planes']} | {_cell(m['c0'])} | {_cell(m['c1'])} | "
                   f"{_cell(ratio)} | {_cell(m['r2'], 3)} |")
    return "\n".join(out) + "\n"


def draw_curves(ax, comp, name, tag, bests, xlabel):
    exact = []
    for e in comp:
        r = comp[e].get((name, tag))
        if r is None:
            continue
        xs, ys = curve_of(r)
        if len(xs):
            ax.plot(xs, ys, color=style_of(comp, e).colour, lw=0.9,
                    marker=style_of(comp, e).marker,
                    ms=2.0 if len(xs) > 40 else 2.6, markevery=max(1, len(xs) // 12))
        b = bests.get(e)
        if b and b.error > 0 and math.isfinite(b.cost):
            ax.plot([b.cost], [b.error], ls="none", marker=style_of(comp, e).marker, ms=5.0,
                    mfc=style_of(comp, e).colour, mec="black", mew=0.6)
        if b and b.exact:
            exact.append(style_of(comp, e).short)
    if exact:
        ax.text(0.98, 0.04, "exact: " + ", ".join(exact), transform=ax.transAxes,
                ha="right", va="bottom", fontsize=P.FONT)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, lw=0.4, which="major")
    ax.set_ylabel("variance, or Var + N bias$^2$")
    if xlabel:
        ax.set_xlabel("lookups per sample")
    from matplotlib.ticker import LogLocator, NullFormatter
    ax.xaxis.set_major_locator(LogLocator(numticks=4))
    ax.yaxis.set_major_locator(LogLocator(numticks=4))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())


def relative_label(best, top):
    """log10 of an estimator's best efficiency relative to the row's best, as text."""
    if best is None:
        return "\u2014"
    if best.exact:
        return "exact"
    if not (0 < top < math.inf) or not (0 < best.efficiency < math.inf):
        return "\u2014"
    v = math.log10(best.efficiency / top)
    if v == 0:
        return "best"
    return "\u22480" if abs(v) < 0.05 else f"{v:.1f}".replace("-", "\u2212")


def draw_missing(ax, what):
    """An empty thumbnail where the directory has no plane."""
    ax.set_xticks([])
    ax.set_yticks([])
    ax.text(0.5, 0.5, what, transform=ax.transAxes, ha="center", va="center",
            fontsize=P.FONT, color="0.4")


@naming_plane
def draw_efficiency(ax, r, best, top):
    """log10 efficiency relative to this estimator's own optimum (-4 to 0), untrusted
    configurations washed out, the optimum starred, and log10 of the optimum relative to
    the row's best estimator in the corner."""
    eff = efficiency_grid(r)
    own = best.efficiency if best else float("nan")
    with np.errstate(all="ignore"):
        if own == math.inf:
            rel = np.where(eff == math.inf, 0.0, -np.inf)
        else:
            rel = np.log10(eff / own)
    rel = np.where(np.isnan(eff), np.nan, rel)
    lo, hi = LOG10_EFFICIENCY_RANGE
    trusted = trusted_mask(r)
    ax.set_xticks([])
    ax.set_yticks([])
    label = relative_label(best, top)
    if r.one_row:
        x = r.x
        v = np.clip(rel[0], lo - 0.2, hi + 0.2)
        ax.plot(x, np.where(trusted[0], v, np.nan), color="black", lw=0.9)
        ax.plot(x, np.where(trusted[0], np.nan, v), color="0.6", lw=0.7, ls=":")
        P.draw_vertical_lines(ax, r, ("bounding",))
        ax.set_ylim(lo - 0.3, hi + 0.6)
        ax.set_xlim(*r.extent[:2])
        if best and not np.isnan(rel[0, best.ix]):
            ax.plot([best.x], [np.clip(rel[0, best.ix], lo, hi)], marker="*", ms=6.5,
                    mfc="white", mec="black", mew=0.6, ls="none")
        ax.text(0.04, 0.96, label, transform=ax.transAxes, ha="left", va="top",
                fontsize=P.FONT)
        return
    P.draw_map(ax, r, rel, lo, hi, "magma")
    shade = np.zeros(r.shape + (4,))
    shade[~trusted] = (1.0, 1.0, 1.0, 0.45)
    ax.imshow(shade, origin="upper", extent=r.extent, interpolation="none", aspect="auto")
    P.draw_lines(ax, r, ("bounding",))
    if best:
        ax.plot([best.x], [best.y], marker="*", ms=7.0, mfc="white", mec="black",
                mew=0.6, ls="none")
    left, right, bottom, top_ = r.extent
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top_)
    ax.text(0.04, 0.96, label, transform=ax.transAxes, ha="left", va="top",
            fontsize=P.FONT, color="white", path_effects=P.outlined(1.5))


def style_of(comp, e):
    """How figure 4 shows estimator e (comp a Comparison, or a plain dict: by order)."""
    return (comp if isinstance(comp, Comparison) else Comparison(comp)).style(e)


def figure4_profiles(comp, tag):
    """The profiles of which some estimator has a plane at this T, in the set's order."""
    return [n for n in PROFILES if any((n, tag) in planes for planes in comp.values())]


def build_figure4(part, comp, layout, dpi):
    """Figure 4 (T = 25%) or 4b (T = 5%): per profile, error against cost and the
    efficiency maps."""
    tag = FIGURE4_PARTS[part]
    t = TRANSMITTANCES[tag]
    estimators = list(comp)
    profiles = figure4_profiles(comp, tag)
    sheet = P.Sheet(P.LAYOUT_WIDTHS[layout])
    sheet.text(f"Figure {part}. Which estimator, at what cost (T = {t:.0%})",
               size=P.TITLE_FONT)
    sheet.text("Left: error (variance; for biased estimators max(s^2, N (mean - T)^2), "
               "an estimate of Var + N bias^2 at the plane's N samples) "
               "against lookups per sample, each estimator at its best second parameter, "
               "its optimum enlarged. Right: log10 efficiency relative to the estimator's "
               "own optimum (star); washed out: sample variance not trusted; corner: "
               "log10 of the optimum's efficiency relative to the row's best estimator.",
               size=P.FONT)
    sheet.space(0.03)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=style_of(comp, e).colour, marker=style_of(comp, e).marker,
                      ms=3.5, lw=0.9, label=f"{style_of(comp, e).short} {e}")
               for e in estimators]
    add_legend(sheet, handles, 4 if layout == "page" else 2)
    thumbs = len(estimators)
    if layout == "page":
        cells = [(0.44, 2.1)] + [(0.05 if i else 0.16, 1.0) for i in range(thumbs)]
    header_y = sheet.y
    sheet.space(P.HEADER_FONT * 1.3 / 72.0)
    first = None
    row_info = []
    for ri, name in enumerate(profiles):
        last = ri == len(profiles) - 1
        planes = {e: comp[e].get((name, tag)) for e in estimators}
        bests = {e: best_of(e, planes[e]) if planes[e] else None for e in estimators}
        ranked, top = rank(bests.values())
        text = f"{name}, T = {t:.0%}"
        exact = [b for b in ranked if b.exact]
        rest = [b for b in ranked if not b.exact]
        if exact:
            text += (": exact up to rounding: "
                     + ", ".join(f"{b.estimator} ({b.params()})" for b in exact))
            if rest:
                text += f"; best of the others {rest[0].estimator} ({rest[0].params()})"
        elif ranked:
            text += f": best {ranked[0].estimator} ({ranked[0].params()})"
            ratio = relative_efficiency(rest[1], rest[0].efficiency) if len(rest) > 1 \
                else None
            if ratio:
                text += (f"; next {rest[1].estimator}, efficiency ratio "
                         f"{1.0 / ratio:.3g}")
        absent = [e for e in estimators if planes[e] is None]
        if absent:
            text += "; no plane: " + ", ".join(absent)
        sheet.text(text, size=P.FONT, x=0.05, ha="left", width=sheet.width - 0.1)
        sheet.space(0.03)
        row_info.append({"profile": name, "best": ranked[0].estimator if ranked else None,
                         "best_efficiency": P.json_number(top),
                         "exact_to_rounding": [b.estimator for b in exact]})
        if layout == "page":
            rects = sheet.row(cells, aspect=1.0)
            curve_rect = rects[0]
            # the curve panel as tall as the thumbnails
            thumb_h = rects[1][3]
            rects = [(curve_rect[0], curve_rect[1], curve_rect[2], thumb_h)] + rects[1:]
            sheet.y += thumb_h - rects[1][3]
            first = first or rects
            sheet.axes(rects[0], lambda ax, n=name, b=bests, l=last:
                       draw_curves(ax, comp, n, tag, b, l))
            for e, rect in zip(estimators, rects[1:]):
                sheet.axes(rect, lambda ax, r=planes[e], b=bests[e], tp=top:
                           draw_efficiency(ax, r, b, tp) if r else
                           draw_missing(ax, "no plane"))
            sheet.space(BELOW_LABEL if last else BELOW_TICKS + 0.02)
        else:
            # the curve panel beside the thumbnails in rows of four
            per_line = 4
            lines = math.ceil(thumbs / per_line)
            cells = [(0.44, 2.3)] + [(0.04 if i else 0.1, 1.0) for i in range(per_line)]
            rects = sheet.row(cells, aspect=1.0, advance=False)
            size, gap = rects[1][2], 0.05
            x, y, w, _ = rects[0]
            sheet.axes((x, y, w, lines * size + (lines - 1) * gap),
                       lambda ax, n=name, b=bests, l=last: draw_curves(ax, comp, n, tag,
                                                                        b, l))
            for k, e in enumerate(estimators):
                tx, _, tw, _ = rects[1 + k % per_line]
                ty = y + (k // per_line) * (size + gap)
                sheet.axes((tx, ty, tw, size), lambda ax, r=planes[e], b=bests[e], tp=top,
                           e=e: (draw_efficiency(ax, r, b, tp) if r else
                                 draw_missing(ax, "no plane"),
                                 ax.text(0.96, 0.04, style_of(comp, e).short,
                                         transform=ax.transAxes,
                                         ha="right", va="bottom", fontsize=P.FONT,
                                         color="white", path_effects=P.outlined(1.5))))
            sheet.space(lines * size + (lines - 1) * gap)
            sheet.space(BELOW_LABEL if last else BELOW_TICKS + 0.02)
    if layout == "page":
        for e, (x, _, w, _) in zip(estimators, first[1:]):
            sheet.text_at(x + w / 2, header_y + P.HEADER_FONT * 1.1 / 72.0,
                          style_of(comp, e).short,
                          ha="center", va="baseline", fontsize=P.HEADER_FONT,
                          fontweight="bold")
        sheet.text_at(first[0][0] + first[0][2] / 2, header_y + P.HEADER_FONT * 1.1 / 72.0,
                      "error against cost", ha="center", va="baseline",
                      fontsize=P.HEADER_FONT, fontweight="bold")
    sheet.space(0.05)
    bar_rect = sheet.row([(sheet.width * 0.25, 1.0), (sheet.width * 0.25, 0.0)],
                         height=0.08)[0]
    sheet.later(lambda fig, frac, point: P.colorbar(
        fig, fig.add_axes(frac(bar_rect)), *LOG10_EFFICIENCY_RANGE, "magma",
        "log10 efficiency relative to the estimator's own optimum"))
    sheet.space(0.34)
    fig = sheet.build(dpi=dpi)
    width, height = fig.canvas.get_width_height()
    manifest = {
        "figure": part,
        "title": f"Which estimator, at what cost: T = {t:.0%}",
        "files": {"png": f"figure{part}.png", "pdf": f"figure{part}.pdf"},
        "layout": layout,
        "size_in": [round(float(s), 3) for s in fig.get_size_inches()],
        "rows": [f"{n}_{tag}" for n in profiles],
        "panels": ["error against cost"] + [f"{style_of(comp, e).short} efficiency"
                                            for e in estimators],
        "estimators": estimators,
        "row_best": row_info,
        "image_size_px": [width, height],
        "dpi": fig.dpi,
        "colour_ranges": {"log10_relative_efficiency": list(LOG10_EFFICIENCY_RANGE)},
        "relsd_trusted": RELSD_TRUSTED,
        "plane_sizes": {e: [next(iter(comp[e].values())).width,
                            next(iter(comp[e].values())).height] for e in estimators},
        "samples": sorted({r.samples for e in estimators for r in comp[e].values()}),
    }
    return fig, manifest


# ============================================================ output and CLI

FORMATS = ("png", "pdf")


def write_figure(stem, fig, manifest, out, dpi, formats=FORMATS):
    """The figure in each format, and its manifest naming the files written."""
    for fmt in formats:
        P.save_figure(fig, out / f"{stem}.{fmt}", fmt, dpi)
    manifest = dict(manifest, files={f: n for f, n in manifest["files"].items() if f in formats},
                    smallest_text_pt=P.smallest_text_pt(fig))
    P.save_json(manifest, out / f"{stem}.json")


def parse_formats(text):
    formats = [f.strip() for f in text.split(",") if f.strip()]
    if not formats or any(f not in FORMATS for f in formats):
        raise argparse.ArgumentTypeError(f"expected a list of png, pdf, got {text!r}")
    return tuple(f for f in FORMATS if f in formats)


def parse_figures(text):
    try:
        figures = sorted({int(f) for f in text.split(",") if f.strip()})
    except ValueError:
        figures = []
    if not figures or any(f not in (1, 2, 3, 4) for f in figures):
        raise argparse.ArgumentTypeError(f"expected a list of 1, 2, 3, 4, got {text!r}")
    return figures


def parse_dpi(text):
    try:
        dpi = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"dpi must be a whole number, not {text!r}")
    if not 10 <= dpi <= 1200:
        raise argparse.ArgumentTypeError("dpi must lie in 10..1200")
    return dpi


def parse_args(argv):
    p = P.argument_parser(PROGRAM, __doc__)
    p.add_argument("--data", required=True, type=Path,
                   help="directory of a figure set (tracklab figure --out DIR)")
    p.add_argument("--out", type=Path, help="output directory (created)")
    p.add_argument("--figures", type=parse_figures, default=None,
                   help="comma-separated figures (default 1,2,3 and 4 when DIR has "
                        "estimator subdirectories)")
    p.add_argument("--dpi", type=parse_dpi, default=DEFAULT_DPI,
                   help="PNG resolution (default %(default)s)")
    p.add_argument("--formats", type=parse_formats, default=FORMATS,
                   help="comma-separated files to write of each figure: png, pdf (default "
                        "both; png alone draws in about half the time)")
    p.add_argument("--layout", choices=("page", "column"), default="page",
                   help="figure width: page 7 in (default) or column 3.4 in")
    p.add_argument("--preview", type=Path, metavar="PATH",
                   help=f"also write figure 1 as a small PNG (dpi {PREVIEW_DPI}, "
                        f"{PREVIEW_COLOURS} colours) for the README")
    args = p.parse_args(argv)
    if args.out is None and args.preview is None:
        p.error("nothing to write: give --out DIR and/or --preview PATH")
    return args


def main(argv=None):
    args = parse_args(argv)
    if not args.data.is_dir():
        raise InputError(f"{args.data}: no such directory (run `tracklab figure --out "
                         f"{args.data}`)")
    if args.figures is None:
        figures = [1, 2, 3] + ([4] if len(estimators_present(args.data)) > 1 else [])
    else:
        figures = args.figures
    if args.out is None:
        figures = []
    grid = sorted(f for f in set(figures) | ({1} if args.preview else set()) if f != 4)
    # everything is read before anything is written
    planes, missing = load_rrt(args.data, grid)
    comp, missing4 = load_comparison(args.data) if 4 in figures else (None, [])
    missing = sorted(set(missing) | set(missing4))
    drawable = [f for f in grid if grid_rows(f, planes)]
    parts = {p: t for p, t in FIGURE4_PARTS.items() if comp and figure4_profiles(comp, t)}
    if missing and (grid or comp) and not (drawable or parts):
        raise InputError(f"missing input {missing[0]} (and every other plane of the figures"
                         f"): run `tracklab figure --out {args.data}` to write the planes")
    if missing:  # the figures show what is there, empty panels where a plane is not
        print(f"{PROGRAM}: note: {len(missing)} plane(s) missing, their panels left empty "
              f"(first {missing[0]}); figures "
              f"{', '.join(map(str, drawable + list(parts))) or 'none'} drawn",
              file=sys.stderr)
    drawn = []
    with P.rc_context():
        for f in drawable:
            drawn.append((f"figure{f}", f) + build_grid_figure(f, planes, args.layout,
                                                               args.dpi))
        if comp:
            models = {e: fit_time_model(list(comp[e].values())) for e in comp}
            rows = comparison_rows(comp, models)
            for part in parts:
                drawn.append((f"figure{part}", part) + build_figure4(part, comp,
                                                                     args.layout, args.dpi))
    for target in filter(None, (args.out, args.preview and args.preview.parent)):
        target.mkdir(parents=True, exist_ok=True)
    for stem, f, fig, manifest in drawn:
        wanted = 4 if isinstance(f, str) else f
        if args.out is not None and wanted in figures:
            write_figure(stem, fig, manifest, args.out, args.dpi, args.formats)
        if args.preview is not None and f == 1:
            P.save_palette_png(fig, args.preview, PREVIEW_DPI, PREVIEW_COLOURS)
    if comp:
        P.save_text(table_csv(rows), args.out / "figure4_table.csv")
        P.save_text(table_md(rows, models), args.out / "figure4_table.md")
    return 0


if __name__ == "__main__":
    sys.exit(P.run_cli(PROGRAM, main))
