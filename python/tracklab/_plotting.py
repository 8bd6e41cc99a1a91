"""What the figure modules share: publication settings (TrueType fonts, 7 pt and more),
a layout engine for fixed-width figures (column 3.4 in, page 7 in), overlay styles, map
drawing at native resolution, atomic output and the command-line error convention."""

import argparse
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import textwrap
from pathlib import Path

import numpy as np

from .errors import ComposeError, TracklabError

LAYOUT_WIDTHS = {"column": 3.4, "page": 7.0}  # inches
MIN_FONT = 7.0  # points: no text is smaller
FONT = 7.0
TITLE_FONT = 9.0
HEADER_FONT = 7.0

# Every text is DejaVu Sans (matplotlib's own), embedded as TrueType (Type 42, shown by
# pdffonts as "CID TrueType"); mathtext uses the same font, so no Type 3 glyphs.
RC = {
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "dejavusans",
    "mathtext.default": "it",
    "font.size": FONT,
    "axes.titlesize": FONT,
    "axes.labelsize": FONT,
    "xtick.labelsize": FONT,
    "ytick.labelsize": FONT,
    "legend.fontsize": FONT,
    "axes.linewidth": 0.6,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.minor.width": 0.4,
    "ytick.minor.width": 0.4,
    "xtick.major.size": 2.5,
    "ytick.major.size": 2.5,
    "xtick.minor.size": 1.5,
    "ytick.minor.size": 1.5,
    "xtick.major.pad": 1.5,
    "ytick.major.pad": 1.5,
    "axes.labelpad": 1.5,
    "image.interpolation": "none",
    "savefig.pad_inches": 0.0,
}

# The colour convention of the maps (README.md, "Colour convention"), which the C bare maps
# are built from too: the colour map of the mean and the log10 variance, the colour of cells
# without a finite value, and each overlay style's colour and dashes in drawing order.
MAP_STYLE = json.loads(Path(__file__).with_name("map_style.json").read_text(encoding="utf-8"))
COLOUR_MAP = MAP_STYLE["colour_map"]
MISSING_COLOUR = MAP_STYLE["nonfinite"]

# Symbols (mathtext with DejaVu Sans glyphs).
SYMBOLS = {
    "mubar": r"$\bar\mu_r$", "mu_c": r"$\mu_c$", "steps": "steps $M$", "p_z": "$p_z$",
    "cmf_threshold": "CMF threshold",
}


def symbol(name):
    """Axis label of a parameter."""
    return SYMBOLS.get(name, name.replace("_", " ")) if name else ""


def rc_context():
    import matplotlib
    return matplotlib.rc_context(RC)


# ------------------------------------------------------------------ overlay styles

def outlined(width):
    from matplotlib import patheffects
    return [patheffects.withStroke(linewidth=width, foreground="black", alpha=0.8)]


LINE_WIDTH, BOUNDING_WIDTH = 0.9, 1.2  # points: the bounding line stands out


def line_styles():
    """Overlay style of each metadata line style, in drawing order (later ones on top): the
    convention's colour and dashes (in line widths, as matplotlib scales them), the figures'
    widths and a dark outline."""
    styles = {}
    for line in MAP_STYLE["lines"]:
        width = BOUNDING_WIDTH if line["style"] == "bounding" else LINE_WIDTH
        styles[line["style"]] = dict(
            color=line["colour"], lw=width,
            ls=(0, tuple(line["dashes"])) if line["dashes"] else "solid",
            path_effects=outlined(width + 1.0))
    return styles


TRUST_STYLE = dict(colors="#ff3b30", linewidths=1.1, linestyles="solid")
STYLE_LABELS = {
    "bounding": "smallest bounding majorant",
    "nonnegative": "edge of non-negative weights",
    "optimum": "best constant control / optimum",
}


def draw_lines(ax, render, styles=("bounding", "nonnegative", "optimum")):
    """The render's overlay polylines of the given styles (clipped to the axes)."""
    for style, kw in line_styles().items():
        for line in render.lines.values():
            if line.style == style and style in styles:
                ax.plot(line.x, line.y, **kw)


def draw_vertical_lines(ax, render, styles=("bounding", "nonnegative", "optimum")):
    """One-row planes: a line of constant x (its y spans 0..1) as a vertical line."""
    from matplotlib.colors import same_color
    for style, kw in line_styles().items():
        kw.pop("path_effects")
        if same_color(kw["color"], "white"):  # on the line plot's white background
            kw["color"] = "0.35"
        for line in render.lines.values():
            if line.style == style and style in styles and len(line.x) and \
                    np.allclose(line.x, line.x[0]):
                ax.axvline(line.x[0], **kw)


def legend_handles(styles, extra=()):
    from matplotlib.lines import Line2D
    st = line_styles()
    handles = [Line2D([], [], **st[s], label=label) for s, label in styles]
    return handles + list(extra)


# ------------------------------------------------------------------ maps

def draw_map(ax, render, values, lo, hi, cmap_name):
    """values (the render's grid shape) clamped to [lo, hi], one flat cell per
    configuration (interpolation 'none': a PDF embeds the plane as it is)."""
    from matplotlib import colormaps
    cmap = colormaps[cmap_name].with_extremes(bad=MISSING_COLOUR)
    with np.errstate(invalid="ignore"):
        shown = np.clip(values, lo, hi)
    image = ax.imshow(shown, origin="upper", extent=render.extent, cmap=cmap, vmin=lo,
                      vmax=hi, interpolation="none", aspect="auto", resample=False)
    left, right, bottom, top = render.extent
    ax.set_xlim(left, right)
    ax.set_ylim(bottom, top)
    return image


def draw_contour(ax, render, values, level, **style):
    """Contour at level through the pixel centres (inf clamps, NaN counts as above)."""
    v = np.where(np.isnan(values), np.inf, values)
    v = np.clip(v, -300.0, 300.0)
    if min(v.shape) < 2 or not v.min() < level < v.max():
        return False
    ax.contour(render.x, render.y, v, levels=[level], **style)
    return True


def colorbar(fig, cax, lo, hi, cmap_name, label, ticks=None, ticklabels=None):
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    bar = fig.colorbar(ScalarMappable(Normalize(lo, hi), cmap_name), cax=cax,
                       orientation="horizontal", extend="both")
    if ticks is not None:
        bar.set_ticks(ticks)
        if ticklabels is not None:
            bar.set_ticklabels(ticklabels)
    if bar.solids is not None:  # vector in a PDF, not a raster at the figure's dpi
        bar.solids.set_rasterized(False)
    bar.ax.tick_params(labelsize=FONT, length=2, pad=1.2)
    bar.set_label(label, fontsize=FONT, labelpad=1.5)
    bar.outline.set_linewidth(0.5)
    return bar


def ticks(ax, n=4):
    from matplotlib.ticker import MaxNLocator
    ax.xaxis.set_major_locator(MaxNLocator(n, steps=[1, 2, 2.5, 5, 10]))
    ax.yaxis.set_major_locator(MaxNLocator(n, steps=[1, 2, 2.5, 5, 10]))


def finite_range(values, lo_q=1.0, hi_q=99.0, fallback=(-4.0, 4.0), step=0.5):
    """A colour range from the finite values' percentiles, widened to multiples of step."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return fallback
    lo, hi = np.percentile(v, [lo_q, hi_q])
    lo, hi = math.floor(lo / step) * step, math.ceil(hi / step) * step
    if hi <= lo:
        lo, hi = lo - step, hi + step
    return float(lo), float(hi)


# ------------------------------------------------------------------ layout

def char_width(size):
    """Average width in inches of a DejaVu Sans character of running text at size
    points (a little generous)."""
    return 0.54 * size / 72.0


def wrap(text, width_in, size):
    return textwrap.wrap(text, max(10, int(width_in / char_width(size)))) or [""]


class Sheet:
    """A figure of fixed width whose height grows as rows are added: boxes are placed in
    inches from the top left, and drawn once the height is known (build)."""

    def __init__(self, width, right=0.06, top=0.05):
        self.width = width
        self.right = right
        self.y = top
        self._items = []

    def space(self, h):
        self.y += h

    def text(self, s, size=FONT, x=None, ha="center", weight="normal", width=None,
             color="black", wrap_text=True, line_gap=1.22):
        """Wrapped text starting at the current height (x: inches, default the centre)."""
        width = width or (self.width - 0.1)
        lines = wrap(s, width, size) if wrap_text else [s]
        x = self.width / 2 if x is None else x
        for line in lines:
            self.y += size * line_gap / 72.0
            self._items.append(("text", (x, self.y - 0.2 * size / 72.0, line,
                                         dict(fontsize=size, ha=ha, va="baseline",
                                              fontweight=weight, color=color))))
        return len(lines)

    def text_at(self, x, y, s, **kw):
        """Text at (x, y) inches from the top left, not moving the current height."""
        kw.setdefault("fontsize", FONT)
        self._items.append(("text", (x, y, s, kw)))

    def row(self, cells, height=None, aspect=1.0, advance=True):
        """Boxes side by side: cells = [(gap before, relative width)]; the width left
        after the gaps and the right margin is shared by the relative widths. Returns
        [(x, y, w, h)] in inches."""
        gaps = sum(c[0] for c in cells)
        weights = sum(c[1] for c in cells)
        unit = (self.width - self.right - gaps) / weights
        h = height if height is not None else unit * aspect
        rects, x = [], 0.0
        for gap, weight in cells:
            x += gap
            rects.append((x, self.y, unit * weight, h))
            x += unit * weight
        if advance:
            self.y += h
        return rects

    def axes(self, rect, draw):
        """An axes in rect (inches), drawn by draw(ax) at build time."""
        self._items.append(("axes", (rect, draw)))

    def later(self, draw):
        """draw(fig, to_fraction) at build time (legends, colour bars)."""
        self._items.append(("call", draw))

    def build(self, bottom=0.04, dpi=100):
        from matplotlib.figure import Figure
        height = self.y + bottom
        fig = Figure(figsize=(self.width, height), dpi=dpi)

        def frac(rect):
            x, y, w, h = rect
            return [x / self.width, 1.0 - (y + h) / height, w / self.width, h / height]

        def point(x, y):
            return x / self.width, 1.0 - y / height

        for kind, payload in self._items:
            if kind == "text":
                x, y, s, kw = payload
                fig.text(*point(x, y), s, **kw)
            elif kind == "axes":
                rect, draw = payload
                draw(fig.add_axes(frac(rect)))
            else:
                payload(fig, frac, point)
        return fig


# ------------------------------------------------------------------ output

def current_umask():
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
        os.chmod(tmp, 0o666 & ~current_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def set_map_interpolation(fig, dpi, fmt):
    """PDF: every map as it is ('none': pdfimages reports the plane's W x H). PNG: one
    flat cell per configuration where the panel has the pixels for it, otherwise an
    anti-aliasing filter rather than a random pick of one configuration in several."""
    width_in, height_in = fig.get_size_inches()
    for ax in fig.axes:
        box = ax.get_position()
        for image in ax.images:
            rows, cols = image.get_array().shape[:2]
            enough = (box.width * width_in * dpi >= cols and
                      box.height * height_in * dpi >= rows)
            image.set_interpolation("none" if fmt == "pdf" or enough else "antialiased")


def save_figure(fig, path, fmt, dpi):
    """PNG or PDF at dpi, atomically; PDFs without a creation date (reproducible)."""
    with rc_context():
        set_map_interpolation(fig, dpi, fmt)
        metadata = {"CreationDate": None} if fmt == "pdf" else None
        write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=dpi,
                                                   metadata=metadata))


def smallest_text_pt(fig):
    """The smallest font size (pt) of the visible text in fig as last drawn (tick labels
    exist only once drawn), None if it holds none: what the manifests record, so that the
    7 pt rule is checked on the figures as written."""
    from matplotlib.text import Text
    sizes = [t.get_fontsize() for t in fig.findobj(Text)
             if t.get_visible() and t.get_text().strip()]
    return min(sizes) if sizes else None


def save_palette_png(fig, path, dpi, colours=256):
    """The figure at dpi as a palette PNG (a third of the RGBA size), atomically."""
    from PIL import Image
    with rc_context():
        set_map_interpolation(fig, dpi, "png")
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=dpi)
    buffer.seek(0)
    with Image.open(buffer) as image:
        palette = image.convert("RGB").quantize(
            colours, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    write_atomic(path, lambda tmp: palette.save(tmp, format="PNG", optimize=True))


def save_json(data, path):
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, ensure_ascii=False, allow_nan=False,
                      default=_json_default)
            f.write("\n")
    write_atomic(path, write)


def _json_default(o):
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o).__name__)


def save_text(text, path):
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
    write_atomic(path, write)


class _Parser(argparse.ArgumentParser):
    """Bad arguments raise TracklabError, so that run_cli gives them exit status 2."""

    def error(self, message):
        raise TracklabError(message)


def argument_parser(program, doc):
    """The parser of `python -m PROGRAM`, described by the first paragraph of its doc."""
    return _Parser(prog=f"python -m {program}", description=doc.split("\n\n")[0])


def add_output_arguments(parser, default_dpi):
    """--out FILE.png|.pdf, --layout and --dpi, as every plotting command takes them."""
    parser.add_argument("--out", required=True, type=Path, help="FILE.png or FILE.pdf")
    parser.add_argument("--layout", choices=("page", "column"), default="page")
    parser.add_argument("--dpi", type=int, default=default_dpi)


def check_output_arguments(parser, args):
    if output_format(args.out) is None:
        parser.error(f"--out {args.out}: give a .png or .pdf file")
    if not 10 <= args.dpi <= 1200:
        parser.error("--dpi must lie in 10..1200")


def output_format(path):
    """'png' or 'pdf' from a file name, else None."""
    suffix = Path(path).suffix.lower()
    return {".png": "png", ".pdf": "pdf"}.get(suffix)


def run_cli(program, main, argv=None):
    """main(argv) with the project's convention: an unusable input is one stderr line and
    exit 2 (nothing written); an output that cannot be written, or a plane the figures
    could not be drawn from (ComposeError, naming it), exit 1."""
    try:
        return main(argv)
    except ComposeError as e:
        print(f"{program}: {e}", file=sys.stderr)
        return 1
    except TracklabError as e:
        print(f"{program}: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"{program}: cannot write the output: {e}", file=sys.stderr)
        return 1


def panel_letter(i):
    return chr(ord("a") + i)


def json_number(v):
    """A float for JSON (None where not finite)."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None
