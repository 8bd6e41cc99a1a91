"""One render of the C program (a plane, or a tile of one) read from its CSV, EXR or
partial result (.tlp), with the axes taken from its metadata.

    import tracklab
    r = tracklab.load("bump_T25.csv")            # or .exr, .tlp, "-" (stdin)
    print(r.estimator, r.profile, r.transmittance, r.x_name, r.y_name)
    v = r.grid("variance")                        # (H, W): row 0 = the largest y
    best = r.frame().nlargest(1, "efficiency")    # pandas, one row per configuration
"""

import io
import math
import os
import sys
from dataclasses import dataclass

import numpy as np

from .errors import InputError
from .metadata import parse_pairs
from .profiles import profile_function

# Whether an axis holds whole numbers (core/plane.c: x = lo + floor((i + 0.5)
# (hi - lo + 1) / W)) and whether the estimator is unbiased come from the metadata
# (x_integer, y_integer, unbiased: the estimator's descriptor, tracklab estimators), never
# from a list of names here.
MAX_PLANE_SIDE = 16384  # the C program's --size limit: a larger side is damage, not a plane

# CSV column -> EXR channel, where they differ (tracklab columns).
EXR_CHANNELS = {
    "mean": "mc.mean", "variance": "mc.variance", "cost": "mc.cost",
    "ref_mean": "ref.mean", "ref_variance": "ref.variance",
    "ref_relsd_variance": "ref.relsd_variance", "log10_variance": "mc.log10_variance",
    "ref_log10_variance": "ref.log10_variance",
    "ref_log10_relsd_variance": "ref.log10_relsd_variance", "ref_cost": "ref.cost",
    "ref_cost_variance": "ref.cost_variance",
    "efficiency": "mc.efficiency", "ref_efficiency": "ref.efficiency", "bias": "mc.bias",
    "relsd_variance": "mc.relsd_variance", "skewness": "mc.skewness",
    "T": "ref.T", "depth": "ref.depth", "crossings": "mc.crossings",
    "crossings_variance": "mc.crossings_variance", "ref_crossings": "ref.crossings",
    "ref_crossings_variance": "ref.crossings_variance",
}
CSV_COLUMNS = {exr: csv for csv, exr in EXR_CHANNELS.items()}
CSV_COLUMNS["Y"] = "mean"


def column_name(name):
    """The CSV column name of a CSV column or EXR channel name."""
    return CSV_COLUMNS.get(name, name)


@dataclass(frozen=True)
class Line:
    """An overlay polyline of the metadata (line.NAME), in plane coordinates."""
    name: str
    style: str  # bounding | nonnegative | optimum
    x: np.ndarray
    y: np.ndarray


def axis_centres(lo, hi, count, integer=False, downwards=False):
    """Pixel-centre values of an axis, exactly as core/plane.c computes them."""
    i = np.arange(count, dtype=float)
    if integer:
        v = lo + np.floor((i + 0.5) * (hi - lo + 1.0) / count)
        return hi + lo - v if downwards else v
    t = (i + 0.5) / count * (hi - lo)
    return hi - t if downwards else lo + t


def parse_tile(text, width, height, source):
    """'X0:X1,Y0:Y1' -> (x0, x1, y0, y1), checked against the plane."""
    try:
        xs, ys = text.split(",")
        x0, x1 = (int(v) for v in xs.split(":"))
        y0, y1 = (int(v) for v in ys.split(":"))
    except ValueError:
        raise InputError(f"{source}: metadata tile {text!r} is not 'X0:X1,Y0:Y1'") from None
    if not (0 <= x0 < x1 <= width and 0 <= y0 < y1 <= height):
        raise InputError(f"{source}: metadata tile {text!r} lies outside the "
                         f"{width} x {height} plane")
    return x0, x1, y0, y1


class Render:
    """A render: metadata, axes and one value per configuration for every column.

    Attributes: path, format ('csv', 'exr' or 'tlp'), metadata (typed dict), estimator,
    profile, transmittance, samples, x_name, y_name (None for one-row planes), width and
    height (of the whole plane), tile ((x0, x1, y0, y1) or None), shape ((rows, columns)
    of what the file holds), x and y (pixel-centre parameter values of those columns and
    rows; y top to bottom, NaN for a one-row plane), lines (name -> Line), snapshots
    (samples -> DataFrame, for CSV and partial results recorded with --snapshots).
    """

    def __init__(self, path, fmt, metadata, columns, order=None, snapshots=None,
                 moments=None, knots=None, profile_scale=None, attributes=None,
                 cubic_knots=False):
        self.path = path
        self.format = fmt
        self.metadata = metadata
        self.attributes = attributes or {}  # EXR: software, capDate, comments
        self._source = path if path is not None else "<stdin>"
        self._check_metadata()
        self._columns = columns  # name -> flat array in grid order (iy outer, ix inner)
        self._order = list(order) if order is not None else list(columns)
        self._snapshots = snapshots or []  # [(samples, {name: flat array})]
        self.moments = moments  # tlp: tracklab.moments.Moments of the final statistics
        self._knots = knots
        self._cubic_knots = cubic_knots  # knots: a cubic table's control points
        self._profile_scale = profile_scale
        n = self.shape[0] * self.shape[1]
        for name, values in columns.items():
            if len(values) != n:
                raise InputError(f"{self._source}: column {name} has {len(values)} values "
                                 f"for {n} configurations")

    @property
    def source(self):
        """The file (or stream) the render was read from, for messages."""
        return self._source

    # ---- metadata

    def _need(self, key, kind):
        if key not in self.metadata:
            raise InputError(f"{self._source}: the metadata lack '{key}' (not written by "
                             "tracklab render?)")
        value = self.metadata[key]
        if kind is float and isinstance(value, int):
            value = float(value)
        if not isinstance(value, kind) or (kind is float and not math.isfinite(value)):
            raise InputError(f"{self._source}: metadata {key} = {value!r} is not "
                             f"{'a number' if kind is float else 'an integer' if kind is int else 'text'}")
        return value

    def _check_metadata(self):
        self.estimator = self._need("estimator", str)
        self.x_name = self._need("x_param", str)
        self.width = self._need("width", int)
        self.height = self._need("height", int)
        if not (1 <= self.width <= MAX_PLANE_SIDE and 1 <= self.height <= MAX_PLANE_SIDE):
            raise InputError(f"{self._source}: metadata size {self.width} x {self.height} is not "
                             f"a plane tracklab makes (1 to {MAX_PLANE_SIDE} a side)")
        self.x_range = (self._need("x_lo", float), self._need("x_hi", float))
        if "y_param" in self.metadata:
            self.y_name = self._need("y_param", str)
            self.y_range = (self._need("y_lo", float), self._need("y_hi", float))
        else:
            if self.height != 1:
                raise InputError(f"{self._source}: no y_param but {self.height} rows")
            self.y_name = None
            self.y_range = (0.0, 1.0)  # the overlays' y coordinates of one-row planes
        tile = self.metadata.get("tile")
        self.tile = (parse_tile(str(tile), self.width, self.height, self._source)
                     if tile else None)
        x0, x1, y0, y1 = self.tile or (0, self.width, 0, self.height)
        self.shape = (y1 - y0, x1 - x0)
        self.x_integer = bool(self.metadata.get("x_integer", False))
        self.y_integer = bool(self.metadata.get("y_integer", False))
        self.x = axis_centres(*self.x_range, self.width, self.x_integer)[x0:x1]
        if self.y_name is None:
            self.y = np.full(1, np.nan)
        else:
            self.y = axis_centres(*self.y_range, self.height, self.y_integer,
                                  downwards=True)[y0:y1]
        self.profile = self.metadata.get("profile")
        t = self.metadata.get("transmittance")
        self.transmittance = float(t) if isinstance(t, (int, float)) else None
        s = self.metadata.get("samples")
        self.samples = int(s) if isinstance(s, int) else None
        self.lines = self._parse_lines()

    def _parse_lines(self):
        lines = {}
        for key, value in self.metadata.items():
            if not key.startswith("line."):
                continue
            style, _, points = str(value).partition(" ")
            try:
                xs, ys = parse_pairs(points, key)
            except ValueError as e:
                raise InputError(f"{self._source}: metadata {e}") from None
            lines[key[5:]] = Line(key[5:], style, np.array(xs), np.array(ys))
        return lines

    # ---- geometry

    @property
    def one_row(self):
        """True for a one-parameter estimator's plane (a single row)."""
        return self.y_name is None

    @property
    def extent(self):
        """imshow extent (left, right, bottom, top) of what the file holds, in parameter
        units: pixel edges of real axes, whole numbers +- 0.5 at the ends of integer ones."""
        def edges(lo, hi, count, integer, first, last, downwards):
            if integer:
                lo, hi = lo - 0.5, hi + 0.5
            step = (hi - lo) / count
            if downwards:
                return hi - last * step, hi - first * step
            return lo + first * step, lo + last * step
        x0, x1, y0, y1 = self.tile or (0, self.width, 0, self.height)
        left, right = edges(*self.x_range, self.width, self.x_integer, x0, x1, False)
        if self.one_row:
            return left, right, 0.0, 1.0
        bottom, top = edges(*self.y_range, self.height, self.y_integer, y0, y1, True)
        return left, right, bottom, top

    # ---- values

    @property
    def columns(self):
        """Names of the columns the render holds, in the file's order."""
        return list(self._order)

    def has(self, name):
        return column_name(name) in self._columns

    def grid(self, name):
        """(rows, columns) array of a column (CSV name or EXR channel name)."""
        key = column_name(name)
        if key not in self._columns:
            raise KeyError(f"{self._source} has no column {name!r} (it has: "
                           + ", ".join(self._order) + ")")
        return np.asarray(self._columns[key], dtype=float).reshape(self.shape)

    @property
    def mean(self):
        return self.grid("mean")

    @property
    def variance(self):
        return self.grid("variance")

    @property
    def count(self):
        """Samples in the statistics of each configuration."""
        return self.grid("samples")

    def frame(self):
        """A pandas DataFrame, one row per configuration (iy outer, ix inner)."""
        return _frame(self._columns, self._order)

    @property
    def snapshots(self):
        """samples -> DataFrame of the statistics at that sample count (--snapshots),
        without the final statistics (frame()); empty where none were recorded."""
        return {n: _frame(cols, self._order) for n, cols in self._snapshots}

    def snapshot_grids(self, name):
        """[(samples, grid)] of a column over the snapshots and the final statistics."""
        key = column_name(name)
        out = [(n, np.asarray(cols[key], dtype=float).reshape(self.shape))
               for n, cols in self._snapshots if key in cols]
        out.append((self.samples, self.grid(key)))
        return out

    @property
    def biased(self):
        """The estimator's descriptor says it is biased (metadata unbiased: 0): its error
        is then Var + N bias^2 and efficiency uses it. Unknown (no key): unbiased."""
        return not bool(self.metadata.get("unbiased", 1))

    # ---- the profile

    @property
    def profile_knots(self):
        """(z, g) arrays of a table profile where the file records them, else None."""
        if self._knots is not None:
            return self._knots
        text = self.metadata.get("profile_knots")
        if not text:
            return None
        try:
            z, g = parse_pairs(str(text), "profile_knots")
        except ValueError as e:
            raise InputError(f"{self._source}: metadata {e}") from None
        return np.array(z), np.array(g)

    def mu(self, z):
        """mu(z) of the render's profile, or None where the file does not define it."""
        f = profile_function(self.profile, float(self.metadata.get("mu_max", 1.0)),
                             self.profile_knots, self._profile_scale,
                             cubic=self._cubic_knots and self._knots is not None)
        return None if f is None else f(z)

    @property
    def mean_mu(self):
        """int_0^1 mu: the optical depth, the mean of mu, the best constant control."""
        d = self.metadata.get("depth")
        return float(d) if isinstance(d, (int, float)) else None

    def __repr__(self):
        y = f" x {self.y_name}" if self.y_name else ""
        return (f"<tracklab.Render {self.format} {self._source!s}: {self.estimator} on "
                f"{self.profile}, T={self.transmittance}, {self.x_name}{y}, "
                f"{self.shape[1]}x{self.shape[0]}>")


def index_columns(r):
    """ix, iy and the parameter columns of a render's rows (row-major over its tile), from
    its metadata: for the formats that store no such columns (EXR, partial results)."""
    h, w = r.shape
    x0, _, y0, _ = r.tile or (0, 0, 0, 0)
    iy, ix = np.divmod(np.arange(h * w), w)
    cols = {"ix": ix + x0, "iy": iy + y0}
    if r.y_name:
        cols[r.y_name] = r.y[iy]
    cols[r.x_name] = r.x[ix]
    return cols


def _frame(columns, order):
    import pandas as pd
    return pd.DataFrame({name: columns[name] for name in order}, columns=list(order))


def load(source, columns=None):
    """Read a render: a path to a .csv, .exr or .tlp file, '-' or a text stream for a CSV
    on standard input (tracklab render ... --csv -). Raises tracklab.InputError (or
    MissingDependency for an EXR without the OpenEXR package). columns: for a CSV, read
    only these (and the axes and sample counts), which is several times faster."""
    if source == "-" or source is sys.stdin:
        from ._csv import read_csv
        return read_csv(sys.stdin, None, columns)
    if isinstance(source, io.IOBase) or hasattr(source, "read"):
        from ._csv import read_csv
        return read_csv(source, getattr(source, "name", None), columns)
    path = os.fspath(source)
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    with open(path, "rb") as f:
        head = f.read(8)
    if head == b"\x89TLP\r\n\x1a\n":
        from ._partial import read_partial
        return read_partial(path)
    if head[:4] == b"\x76\x2f\x31\x01":
        from ._exr import read_exr
        return read_exr(path)
    if path.lower().endswith((".tlp", ".exr")):
        raise InputError(f"{path}: not a {path.rsplit('.', 1)[1]} file (wrong magic bytes)")
    from ._csv import read_csv
    return read_csv(path, path, columns)
