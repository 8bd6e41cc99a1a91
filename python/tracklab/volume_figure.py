"""Figure 5, estimators on a volume: a sweep of majorant grids and controls on a view's
image, and every estimator's image at its best.

    python -m tracklab.volume_figure --tracklab BIN --out DIR [--volume NAME|FILE[:GRID]]
        [--view AXIS] [--density-scale S] [--samples N] [--sweep-size WxH] [--size WxH]
        [--majorant-grid LIST] [--control LIST] [--estimators LIST] [--dpi N]
        [--preview FILE.png] [--compose-only]

Runs `tracklab sweep` on the view's image (DIR/sweep.csv and sweep.md: every estimator,
majorant grid and control of the lists), renders each estimator's best row of the sweep
(the least image error x lookups per ray, the sweep's `best`) as an image run at --size
(DIR/images/ESTIMATOR.csv), and draws DIR/figure5.png, .pdf and .json:

(a) and (b): every estimator's image efficiency against the majorant grid resolution N
(N^3 cells), relative to the best of all, counted in lookups, 1 / (error x lookups per
ray), and in the kernel's measured seconds, 1 / (error x seconds), which also charge the
segments a finer grid makes a sample walk; for each N the best of the controls. An
estimator that does not run on majorant segments has one point at N = 1, continued as a
dashed line. pbrt-v4's grid media use 16^3 cells (marked).

(c) every estimator's images at its best: the measured transmittance (the volume's
shadow, 0 to 1), log10 of the variance, and log10 of the efficiency 1 / (variance x
lookups) per pixel; rays that miss the density (T = 1 at no cost) are grey.

--preview also writes the figure as a small palette PNG (the README's). --compose-only
draws the figure from what DIR holds. Bad arguments or inputs: one line and
exit 2, nothing written; a run of tracklab that fails: its message and exit 1.
"""

import csv
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import _plotting as P
from .errors import ComposeError, InputError
from .figures import DESCRIPTORS, Style, load_styles
from .render import load

PROGRAM = "tracklab.volume_figure"
DEFAULT_DPI = 300
PREVIEW_DPI = 150  # --preview: about 1050 px wide (page layout), as figure 1's
PBRT_CELLS = 16  # pbrt-v4's majorant grid for its grid media (16^3)
SWEEP_CSV, SWEEP_MD, IMAGES = "sweep.csv", "sweep.md", "images"
GRIDS = "1,2,4,8,16,32,64"
CONTROLS = "mean,none,mid,min"
MAP_ROWS = (("T", "measured T", "T"), ("log10_variance", "log$_{10}$ variance", "variance"),
            ("log10_efficiency", "log$_{10}$ efficiency", "efficiency"))


def run_tracklab(binary, *args):
    """A run of the program; its failure ends this one with its own message and status."""
    try:
        p = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
    except OSError as e:
        raise InputError(f"--tracklab {binary}: cannot run it ({e.strerror}); give the "
                         "tracklab binary (build/tracklab)")
    if p.returncode != 0:
        said = p.stderr.strip().splitlines()
        message = f"{Path(binary).name} {args[0]} failed: {said[-1] if said else p.returncode}"
        raise (InputError if p.returncode == 2 else ComposeError)(message)
    return p.stdout


def medium_args(args):
    out = ["--volume", args.volume, "--view", args.view, "--density-scale", args.density_scale,
           "--samples", args.samples, "--quiet"]
    return [str(a) for a in out]


def read_sweep(path):
    """The sweep's rows, numbers as floats; InputError naming the file where unusable."""
    try:
        with open(path, encoding="utf-8") as f:
            rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
        for r in rows:
            for key in ("majorant_grid", "error", "lookups", "seconds", "best"):
                r[key] = float(r[key])
    except OSError as e:
        raise InputError(f"{path}: cannot read it ({e.strerror}): run without --compose-only")
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(f"{path}: not a table of tracklab sweep ({type(e).__name__}: {e}); "
                         "write it again without --compose-only")
    if not rows:
        raise InputError(f"{path}: no rows: run the sweep again without --compose-only")
    return rows


def best_rows(rows):
    """{estimator: its best row}, in the sweep's order."""
    best = {}
    for r in rows:
        if r["best"] and r["estimator"] not in best:
            best[r["estimator"]] = r
    return best


def render_best(args, best, images):
    images.mkdir(parents=True, exist_ok=True)
    for e, r in best.items():
        control = [] if r["control"] == "-" else ["--control", r["control"]]
        run_tracklab(args.tracklab, "render", *medium_args(args), "--size", args.size,
                     "--estimator", e, "--majorant-grid", int(r["majorant_grid"]), *control,
                     "--csv", images / f"{e}.csv")


def efficiency_curves(rows):
    """{estimator: {N: (1 / (error x lookups), 1 / (error x seconds))}}, the best control
    at each N."""
    curves = {}
    for r in rows:
        by_lookups, by_time = (1.0 / (r["error"] * r[cost]) if r["error"] * r[cost] > 0
                               else math.inf for cost in ("lookups", "seconds"))
        at = curves.setdefault(r["estimator"], {})
        n = int(r["majorant_grid"])
        old = at.get(n, (-math.inf, -math.inf))
        at[n] = (max(old[0], by_lookups), max(old[1], by_time))
    return curves


def pixel_maps(render):
    """{row key: (H, W) values}; rays that miss the density are NaN (grey)."""
    mean, variance = render.grid("mean"), render.grid("variance")
    cost = render.grid("cost")
    empty = render.grid("depth") == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        maps = {"T": mean, "log10_variance": np.log10(variance),
                "log10_efficiency": -np.log10(variance * cost)}
    for key in ("log10_variance", "log10_efficiency"):
        maps[key] = np.where(empty | ~np.isfinite(maps[key]), np.nan, maps[key])
    return maps


def build_figure(rows, best, renders, styles, layout, dpi, title):
    curves = efficiency_curves(rows)
    order = list(best)
    sheet = P.Sheet(P.LAYOUT_WIDTHS[layout])
    sheet.text(f"Figure 5. Estimators on a volume: {title}", size=P.TITLE_FONT, weight="bold")
    sheet.space(0.08)
    grids = sorted({n for c in curves.values() for n in c})

    def style(e):
        return styles.get(e, Style(e, "black", "o"))

    def curve_panel(k, label, letter):
        def draw(ax):
            best_k = max(v[k] for c in curves.values() for v in c.values() if math.isfinite(v[k]))
            for e in order:
                short, colour, marker = style(e).short, style(e).colour, style(e).marker
                ns = sorted(curves[e])
                ys = [curves[e][n][k] / best_k for n in ns]
                ax.plot(ns, ys, color=colour, marker=marker, ms=3.0, lw=0.9, label=short)
                if len(ns) == 1 and len(grids) > 1:
                    ax.plot([grids[0], grids[-1]], [ys[0]] * 2, color=colour, lw=0.7, ls="--")
            ax.axvline(PBRT_CELLS, color="0.4", lw=0.7, ls=":")
            ax.text(PBRT_CELLS, 0.98, "pbrt-v4 ", fontsize=P.FONT, color="0.3", va="top",
                    ha="right", transform=ax.get_xaxis_transform())
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")
            ax.set_xticks(grids, [str(n) for n in grids])
            ax.set_xlabel("majorant grid N (N$^3$ cells)")
            ax.set_ylabel(label)
            ax.set_title(f"({letter})", loc="left", fontsize=P.FONT)
        return draw

    width = sheet.width
    gap = 0.55 if width > 4 else 0.45
    rects = sheet.row([(gap, 1.0), (gap, 1.0)], aspect=0.72)
    sheet.axes(rects[0], curve_panel(0, "efficiency / best, lookups", "a"))
    sheet.axes(rects[1], curve_panel(1, "efficiency / best, seconds", "b"))
    sheet.space(0.42)

    def legend(fig, frac, point):
        from matplotlib.lines import Line2D
        handles = [Line2D([], [], color=style(e).colour, marker=style(e).marker, ms=3.0,
                          lw=0.9, label=style(e).short) for e in order]
        fig.legend(handles=handles, loc="upper center", bbox_to_anchor=point(width / 2, legend_y),
                   ncol=min(len(handles), 8), fontsize=P.FONT, frameon=False,
                   handlelength=1.8, columnspacing=1.0)
    legend_y = sheet.y
    sheet.later(legend)
    sheet.space(0.28 * math.ceil(len(order) / 8))
    sheet.text("(c) each estimator's image at its best grid and control", size=P.FONT,
               x=0.05, ha="left")

    label_w = 0.22
    maps = {e: pixel_maps(renders[e]) for e in order}
    ranges = {"T": (0.0, 1.0)}
    for key in ("log10_variance", "log10_efficiency"):
        ranges[key] = P.finite_range(np.concatenate([maps[e][key].ravel() for e in order]))
    heads = sheet.row([(label_w if i == 0 else 0.04, 1.0) for i in range(len(order))],
                      height=0.3, advance=False)
    for (x, y, w, h), e in zip(heads, order):
        r = best[e]
        grid = int(r["majorant_grid"])
        control = "" if r["control"] == "-" else f", {r['control']}"
        sheet.text_at(x + w / 2, y + 0.12, style(e).short, ha="center", va="baseline")
        sheet.text_at(x + w / 2, y + 0.25, f"N = {grid}{control}", ha="center",
                      va="baseline")
    sheet.space(0.32)
    for key, label, short in MAP_ROWS:
        cells = sheet.row([(label_w if i == 0 else 0.04, 1.0) for i in range(len(order))],
                          aspect=renders[order[0]].height / renders[order[0]].width)
        sheet.text_at(label_w - 0.06, cells[0][1] + cells[0][3] / 2, short, ha="center",
                      va="center", rotation=90)
        lo, hi = ranges[key]
        for rect, e in zip(cells, order):
            def draw(ax, e=e, key=key, lo=lo, hi=hi):
                P.draw_map(ax, renders[e], maps[e][key], lo, hi, P.COLOUR_MAP)
                ax.set_xticks([])
                ax.set_yticks([])
            sheet.axes(rect, draw)
        sheet.space(0.06)
        bar = sheet.row([(label_w + 0.9, 1.0), (0.9, 0.0)], height=0.07)[0]
        sheet.later(lambda fig, frac, point, bar=bar, lo=lo, hi=hi, label=label:
                    P.colorbar(fig, fig.add_axes(frac(bar)), lo, hi, P.COLOUR_MAP, label))
        sheet.space(0.36)
    fig = sheet.build(dpi=dpi)
    width_px, height_px = fig.canvas.get_width_height()
    manifest = {
        "figure": 5, "title": title, "layout": layout, "dpi": dpi,
        "size_in": [round(float(v), 3) for v in fig.get_size_inches()],
        "image_size_px": [width_px, height_px],
        "estimators": order,
        "best": {e: {"majorant_grid": int(best[e]["majorant_grid"]),
                     "control": best[e]["control"], "error": best[e]["error"],
                     "lookups": best[e]["lookups"]} for e in order},
        "efficiency_by_grid": {e: {str(n): [P.json_number(v) for v in curves[e][n]]
                                   for n in sorted(curves[e])} for e in order},
        "colour_ranges": {k: list(v) for k, v in ranges.items()},
        "image_size": [renders[order[0]].width, renders[order[0]].height],
        "pbrt_cells": PBRT_CELLS,
    }
    return fig, manifest


def render_all(args, out):
    """The sweep and the best images into out; a failed run leaves nothing it made."""
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: not a directory; give a directory to write into")
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    try:
        run_tracklab(args.tracklab, "estimators", "--json", out / DESCRIPTORS)
        run_tracklab(args.tracklab, "sweep", *medium_args(args), "--size", args.sweep_size,
                     "--majorant-grid", args.majorant_grid, "--control", args.control,
                     "--estimators", args.estimators, "--csv", out / SWEEP_CSV,
                     "--out", out / SWEEP_MD)
        render_best(args, best_rows(read_sweep(out / SWEEP_CSV)), out / IMAGES)
    except BaseException:
        if made:
            shutil.rmtree(out, ignore_errors=True)
        raise


def parse_args(argv):
    p = P.argument_parser(PROGRAM, __doc__)
    p.add_argument("--tracklab", type=Path, help="the tracklab binary (not with --compose-only)")
    p.add_argument("--out", type=Path, required=True, help="output directory (created)")
    p.add_argument("--volume", default="cloud")
    p.add_argument("--view", default="+z")
    p.add_argument("--density-scale", default="4")
    p.add_argument("--samples", default="4096")
    p.add_argument("--sweep-size", default="32x32")
    p.add_argument("--size", default="64x64")
    p.add_argument("--majorant-grid", default=GRIDS)
    p.add_argument("--control", default=CONTROLS)
    p.add_argument("--estimators", default="all")
    p.add_argument("--dpi", type=int, default=DEFAULT_DPI)
    p.add_argument("--layout", choices=("page", "column"), default="page")
    p.add_argument("--preview", type=Path, metavar="FILE.png")
    p.add_argument("--compose-only", action="store_true")
    args = p.parse_args(argv)
    if not 10 <= args.dpi <= 1200:
        p.error("--dpi must lie in 10..1200")
    if args.preview and P.output_format(args.preview) != "png":
        p.error(f"--preview {args.preview}: give a .png file")
    if not args.compose_only and args.tracklab is None:
        p.error("--tracklab BIN is needed to render (or give --compose-only)")
    return args


def main(argv=None):
    args = parse_args(argv)
    out = args.out
    if args.compose_only and not (out / SWEEP_CSV).is_file():
        raise InputError(f"--compose-only: {out / SWEEP_CSV} is missing: run without "
                         "--compose-only to sweep and render")
    if not args.compose_only:
        render_all(args, out)
    rows = read_sweep(out / SWEEP_CSV)
    best = best_rows(rows)
    renders = {}
    for e in best:
        path = out / IMAGES / f"{e}.csv"
        if not path.is_file():
            raise InputError(f"{path} is missing: run without --compose-only to render it")
        renders[e] = load(path)
        if renders[e].metadata.get("medium") != "image":
            raise InputError(f"{path}: not an image run of a volume; render it again")
    styles = load_styles(out)  # {} where DIR has no descriptors
    first = renders[next(iter(best))]
    title = first.profile.split(",")[0] + f", {first.width}x{first.height} rays"
    with P.rc_context():
        fig, manifest = build_figure(rows, best, renders, styles, args.layout, args.dpi, title)
    P.save_figure(fig, out / "figure5.png", "png", args.dpi)
    P.save_figure(fig, out / "figure5.pdf", "pdf", args.dpi)
    P.save_json(manifest, out / "figure5.json")
    if args.preview:
        P.save_palette_png(fig, args.preview, PREVIEW_DPI, 256)
    return 0


if __name__ == "__main__":
    sys.exit(P.run_cli(PROGRAM, main))
