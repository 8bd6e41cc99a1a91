"""Panels of any single render (tracklab plot FILE --out FILE.png|.pdf):

    python -m tracklab.plot RENDER.csv|.exr|.tlp --out FILE.png|.pdf
                            [--layout page|column] [--dpi N]

(a) measured mean (0 to 2T; an image run's, its rays' transmittances, 0 to 1), (b)
measured log10 variance (colour range from the finite values' 1st to 99th percentiles),
(c) z-score of the mean (-5 to 5; a partial result has no closed forms, so there it is
(mean - T) / the measured standard error), (d) reliability:
log10 of the predicted relative sd of the sample variance with its 0.1 contour where the
estimator has closed forms, else the measured one. Maps have the estimator's x parameter
horizontal and its y parameter growing upwards, with the overlay lines of the metadata;
one-row planes (one-parameter estimators) are drawn as line plots instead. Built-in and
CSV profiles, default and custom axes alike: everything comes from the file's metadata.

Exit status: 0 done, 1 the output could not be written, 2 a missing or malformed input or
a bad argument (one line on stderr, nothing written).
"""

import math
import sys
from pathlib import Path

import numpy as np

from . import _plotting as P
from .errors import InputError
from .render import load

PROGRAM = "tracklab.plot"
MEAN_RANGE_FACTOR = 2.0
ZSCORE_RANGE = (-5.0, 5.0)
LOG10_RELSD_RANGE = (-3.0, 3.0)
RELSD_TRUSTED = 0.1
DEFAULT_DPI = 200


def panel_values(r):
    """[(key, title, values, (lo, hi), cmap, colour-bar label, lines, contour)]."""
    t = r.transmittance
    panels = []
    mean = r.grid("mean")
    if r.metadata.get("medium") == "image":  # every pixel its own ray: transmittances
        panels.append(("mean", "mean (transmittance)", mean, (0.0, 1.0), P.COLOUR_MAP,
                       "mean, 0 to 1", (), False, None))
    elif t:
        panels.append(("mean", "mean", mean / t, (0.0, MEAN_RANGE_FACTOR),
                       P.COLOUR_MAP, "mean, 0 to 2T", ("bounding", "nonnegative"), False,
                       ([0, 1, 2], ["0", "T", "2T"])))
    else:
        lo, hi = P.finite_range(mean, step=0.05)
        panels.append(("mean", "mean", mean, (lo, hi), P.COLOUR_MAP, "mean",
                       ("bounding", "nonnegative"), False, None))
    with np.errstate(divide="ignore", invalid="ignore"):
        logv = r.grid("log10_variance") if r.has("log10_variance") else \
            np.log10(r.grid("variance"))
    panels.append(("log10_variance", "log10 variance", logv,
                   P.finite_range(logv), P.COLOUR_MAP, "log10 variance",
                   ("bounding", "nonnegative", "optimum"), False, None))
    if r.has("zscore"):
        z, label = r.grid("zscore"), "z = (mean \u2212 E) / s.e."
    elif t:
        with np.errstate(divide="ignore", invalid="ignore"):
            z = (mean - t) / np.sqrt(r.grid("variance") / r.grid("samples"))
        label = "(mean \u2212 T) / measured s.e."
    else:
        z, label = None, None
    if z is not None:
        panels.append(("zscore", "z-score of the mean", z, ZSCORE_RANGE, "RdBu_r", label,
                       ("bounding", "nonnegative"), False, ([-5, 0, 5], None)))
    ref = r.grid("ref_relsd_variance") if r.has("ref_relsd_variance") else None
    if ref is not None and np.isfinite(ref).any():
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.log10(ref)
        title, label = "reliability", "log10 predicted relsd of s\u00b2"
    elif r.has("relsd_variance"):
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.log10(r.grid("relsd_variance"))
        title, label = "reliability", "log10 measured relsd of s\u00b2"
    else:
        rel = None
    if rel is not None:
        panels.append(("reliability", title, rel, LOG10_RELSD_RANGE, "cividis", label,
                       ("bounding", "nonnegative"), True, ([-3, -1, 1, 3], None)))
    return panels


def title_of(r):
    t = f"T = {r.transmittance:.4g}" if r.transmittance else "T unknown"
    axes = f"{r.x_name}" + (f" \u00d7 {r.y_name}" if r.y_name else "")
    tile = f", tile {r.metadata['tile']}" if r.tile else ""
    name = Path(r.path).name if r.path else "<stdin>"
    return (f"{r.estimator} on {r.profile}, {t}: {axes}, {r.shape[1]} \u00d7 "
            f"{r.shape[0]}{tile}, N = {r.samples} ({name})")


def build(r, layout, dpi):
    panels = panel_values(r)
    sheet = P.Sheet(P.LAYOUT_WIDTHS[layout])
    sheet.text(title_of(r), size=P.FONT + 1)
    sheet.space(0.06)
    per_line = len(panels) if layout == "page" else 2
    for start in range(0, len(panels), per_line):
        group = panels[start:start + per_line]
        cells = [(0.42, 1.0)] * per_line
        for (x, y, w, h), panel in zip(sheet.row(cells, advance=False, aspect=0.0),
                                       group):
            sheet.text_at(x + w / 2, y + P.FONT * 1.2 / 72.0, f"({P.panel_letter(panels.index(panel))}) {panel[1]}",
                          ha="center", va="baseline", fontweight="bold")
        sheet.space(P.FONT * 1.6 / 72.0)
        rects = sheet.row(cells, aspect=0.85 if not r.one_row else 0.75)
        for rect, panel in zip(rects, group):
            sheet.axes(rect, lambda ax, p=panel: draw_panel(ax, r, p))
        sheet.space(0.36)
        if not r.one_row:
            bars = sheet.row(cells, height=0.08)
            for rect, panel in zip(bars, group):
                def bar(fig, frac, point, rect=rect, panel=panel):
                    ticks = panel[8] or (None, None)
                    P.colorbar(fig, fig.add_axes(frac(rect)), *panel[3], panel[4],
                               panel[5], *ticks)
                sheet.later(bar)
            sheet.space(0.36)
        else:
            sheet.space(0.06)
    entries = []
    for name, line in r.lines.items():
        if line.style not in P.line_styles():
            continue
        label = (P.STYLE_LABELS[line.style] if line.style != "optimum" else
                 "best constant control" if name == "best_control" else
                 f"{name.replace('_', ' ')} (optimum)")
        if (line.style, label) not in entries:
            entries.append((line.style, label))
    handles = P.legend_handles(entries)
    if handles:
        top = sheet.y
        rows = math.ceil(len(handles) / (3 if layout == "page" else 1))
        sheet.space(rows * P.FONT * 1.55 / 72.0 + 0.04)

        def legend(fig, frac, point):
            fig.legend(handles=handles, loc="upper center",
                       bbox_to_anchor=point(sheet.width / 2, top), frameon=False,
                       ncol=3 if layout == "page" else 1, fontsize=P.FONT,
                       handlelength=3.0, borderaxespad=0.0)
        sheet.later(legend)
    return sheet.build(dpi=dpi)


def draw_panel(ax, r, panel):
    key, title, values, (lo, hi), cmap, label, lines, contour, _ = panel
    if r.one_row:
        draw_line_panel(ax, r, key, values, (lo, hi), label, contour)
        return
    P.ticks(ax, 4)
    P.draw_map(ax, r, values, lo, hi, cmap)
    P.draw_lines(ax, r, lines)
    if contour:
        P.draw_contour(ax, r, values, math.log10(RELSD_TRUSTED), **P.TRUST_STYLE)
    ax.set_xlabel(P.symbol(r.x_name))
    ax.set_ylabel(P.symbol(r.y_name))


def draw_line_panel(ax, r, key, values, limits, label, contour):
    x = r.x
    v = values[0]
    ax.plot(x, v, color="black", lw=0.9, marker="o", ms=1.8)
    if key == "mean":
        ax.axhline(1.0 if r.transmittance else np.nan, color="#ff5cf0", lw=0.8, ls="--")
        if r.has("ref_mean") and r.transmittance:
            ax.plot(x, r.grid("ref_mean")[0] / r.transmittance, color="#1f77b4", lw=0.8,
                    ls="--")
        ax.set_ylabel("mean / T" if r.transmittance else "mean")
    elif key == "log10_variance":
        if r.has("ref_log10_variance"):
            ax.plot(x, r.grid("ref_log10_variance")[0], color="#1f77b4", lw=0.8, ls="--")
        ax.set_ylabel("log10 variance")
    elif key == "zscore":
        ax.axhspan(-2, 2, color="0.85", lw=0)
        ax.set_ylim(*limits)
        ax.set_ylabel("z-score")
    else:
        ax.axhline(math.log10(RELSD_TRUSTED), color=P.TRUST_STYLE["colors"], lw=0.9)
        ax.set_ylabel("log10 relsd of s\u00b2")
    P.draw_vertical_lines(ax, r)
    ax.set_xlim(*r.extent[:2])
    ax.set_xlabel(P.symbol(r.x_name))
    ax.grid(alpha=0.3, lw=0.4)


def parse_args(argv):
    p = P.argument_parser(PROGRAM, __doc__)
    p.add_argument("render", help="a .csv, .exr or .tlp file of tracklab render")
    P.add_output_arguments(p, DEFAULT_DPI)
    args = p.parse_args(argv)
    P.check_output_arguments(p, args)
    return args


def main(argv=None):
    args = parse_args(argv)
    r = load(args.render)
    if not r.has("mean") or not r.has("variance"):
        raise InputError(f"{args.render}: needs the mean and variance columns")
    if not args.out.parent.is_dir():  # as render: refused before plotting, never created
        raise InputError(f"--out {args.out}: directory does not exist; create it first")
    with P.rc_context():
        fig = build(r, args.layout, args.dpi)
    P.save_figure(fig, args.out, P.output_format(args.out), args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(P.run_cli(PROGRAM, main))
