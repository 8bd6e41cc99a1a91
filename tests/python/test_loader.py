#!/usr/bin/env python3
"""tracklab.load round trips on renders of the real program:

    PYTHON tests/python/test_loader.py TRACKLAB

The CSV, EXR and partial result (.tlp) of one render agree (axes, metadata, values: the
.tlp's folded moments give the CSV's doubles exactly, the EXR's floats to float
precision); pandas.read_csv(comment='#') reads the CSV; `render --csv -` pipes into the
loader; snapshots, tiles, an image run's tile, one-row planes, integer axes, CSV profiles
with custom axes; broken inputs raise InputError with one line naming the file.
"""

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import testlib  # noqa: E402

testlib.require("numpy", "pandas")
TRACKLAB, WORK = testlib.setup()
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import tracklab  # noqa: E402

checks = testlib.Checks("test_loader")
try:
    import OpenEXR  # noqa: F401
    HAVE_EXR = True
except ImportError:
    HAVE_EXR = False
    print("test_loader: note: no OpenEXR package, EXR checks skipped")

MEASURED = ("mean", "variance", "cost", "samples", "relsd_variance", "efficiency", "bias",
            "precision", "nonfinite", "truncated")
# float32 in the EXR: relative agreement where the double is within the float range
FLOAT_CHECKED = ("mean", "variance", "cost", "ref_mean", "ref_variance", "zscore",
                 "log10_variance", "ref_log10_variance", "ref_cost", "efficiency", "bias")


def same_float(a, b, rtol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = np.isfinite(a) & (np.abs(a) < 3.0e38)
    if not np.array_equal(np.isnan(a), np.isnan(b)):
        return False
    # below the normal floats (1.2e-38) a float keeps fewer digits
    return bool(np.all(np.abs(a[ok] - b[ok]) <= rtol * np.abs(a[ok]) + 1.2e-38 * (rtol > 0)))


# ---- one render in all formats, with snapshots
base = WORK / "bump"
testlib.render(TRACKLAB, "--profile", "bump", "--transmittance", "0.05", "--size", "20x14",
               "--samples", "3072", "--snapshots", "1024,2048", "--csv", f"{base}.csv",
               "--exr", f"{base}.exr", "--partial", f"{base}.tlp")
csv = tracklab.load(f"{base}.csv")
tlp = tracklab.load(f"{base}.tlp")


def t_axes():
    assert csv.x_name == "mubar" and csv.y_name == "mu_c", (csv.x_name, csv.y_name)
    assert csv.shape == (14, 20) and tlp.shape == (14, 20)
    lo, hi = csv.metadata["x_lo"], csv.metadata["x_hi"]
    assert np.allclose(csv.x, lo + (np.arange(20) + 0.5) / 20 * (hi - lo), rtol=0, atol=0)
    assert csv.y[0] > csv.y[-1], "y runs top to bottom (largest first)"
    frame = csv.frame()
    assert np.array_equal(csv.grid("mubar")[0], csv.x)
    assert np.array_equal(csv.grid("mu_c")[:, 0], csv.y)
    assert np.array_equal(tlp.x, csv.x) and np.array_equal(tlp.y, csv.y)
    assert list(frame.columns[:4]) == ["ix", "iy", "mu_c", "mubar"], list(frame.columns)


def t_metadata_types():
    m = csv.metadata
    assert isinstance(m["width"], int) and isinstance(m["samples"], int)
    assert isinstance(m["x_lo"], float) and isinstance(m["transmittance"], float)
    assert isinstance(m["profile_hash"], str) and isinstance(m["estimator"], str)
    assert math.isclose(csv.transmittance, 0.05, rel_tol=1e-12)
    assert csv.estimator == "rrt" and csv.profile == "bump" and csv.samples == 3072
    assert tlp.metadata == csv.metadata, {k for k in csv.metadata
                                          if tlp.metadata.get(k) != csv.metadata[k]}
    assert set(csv.lines) >= {"bounding", "nonnegative", "best_control"}
    assert csv.lines["bounding"].style == "bounding"


def t_tlp_exact():
    for name in MEASURED:
        a, b = csv.grid(name), tlp.grid(name)
        assert np.array_equal(a, b, equal_nan=True), f"{name}: max diff " \
            f"{np.nanmax(np.abs(a - b))}"
    m = tlp.moments
    assert m.count.shape == (14 * 20,)
    assert np.array_equal(tlp.count, csv.grid("samples"))


def t_snapshots():
    assert sorted(csv.snapshots) == [1024, 2048], sorted(csv.snapshots)
    assert sorted(tlp.snapshots) == [1024, 2048]
    for n in (1024, 2048):
        a, b = csv.snapshots[n], tlp.snapshots[n]
        assert (a["samples"] == n).all()
        for col in ("mean", "variance", "cost"):
            assert np.array_equal(a[col].to_numpy(), b[col].to_numpy(), equal_nan=True), col
    assert (csv.frame()["samples"] == 3072).all()


def t_exr():
    if not HAVE_EXR:
        return
    exr = tracklab.load(f"{base}.exr")
    assert exr.shape == csv.shape and np.array_equal(exr.x, csv.x) and \
        np.array_equal(exr.y, csv.y)
    diff = {k for k in csv.metadata if exr.metadata.get(k) != csv.metadata[k]}
    assert not diff, f"metadata differ: {diff}"
    assert set(exr.metadata) - set(csv.metadata) <= {"saturated"}
    for name in FLOAT_CHECKED:
        assert exr.has(name), f"EXR lacks {name}"
        assert same_float(csv.grid(name), exr.grid(name), 1.2e-7), name
    assert np.array_equal(exr.grid("Y"), exr.grid("mc.mean"))


def t_pandas_comment():
    df = pd.read_csv(f"{base}.csv", comment="#")
    assert len(df) == 3 * 20 * 14, len(df)
    assert list(df.columns) == csv.columns
    final = df.iloc[-280:]
    assert np.allclose(final["mean"].to_numpy(), csv.frame()["mean"].to_numpy(),
                       rtol=1e-15, equal_nan=True)


def t_stdin_pipe():
    script = ("import sys, tracklab; r = tracklab.load(sys.stdin); "
              "print(r.estimator, r.shape[1], r.shape[0], r.x_name, "
              "int(r.frame()['samples'].iloc[0]))")
    cmd = (f"'{TRACKLAB}' render --quiet --profile step --size 6x5 --samples 1024 --csv - "
           f"| '{sys.executable}' -c \"{script}\"")
    p = testlib.run(["bash", "-c", cmd])
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["rrt", "6", "5", "mubar", "1024"], p.stdout
    p = testlib.run(["bash", "-c", cmd.replace("tracklab.load(sys.stdin)",
                                               "tracklab.load('-')")])
    assert p.returncode == 0 and p.stdout.split()[0] == "rrt", p.stderr


def t_tile():
    stem = WORK / "tile"
    testlib.render(TRACKLAB, "--profile", "cos", "--size", "16x12", "--samples", "1024",
                   "--tile", "4:9,2:7", "--csv", f"{stem}.csv", "--partial", f"{stem}.tlp",
                   *(["--exr", f"{stem}.exr"] if HAVE_EXR else []))
    full = WORK / "full.csv"
    testlib.render(TRACKLAB, "--profile", "cos", "--size", "16x12", "--samples", "1024",
                   "--csv", full)
    whole = tracklab.load(full)
    for suffix in (("csv", "tlp", "exr") if HAVE_EXR else ("csv", "tlp")):
        t = tracklab.load(f"{stem}.{suffix}")
        assert t.tile == (4, 9, 2, 7) and t.shape == (5, 5), (suffix, t.tile, t.shape)
        assert np.array_equal(t.x, whole.x[4:9]) and np.array_equal(t.y, whole.y[2:7])
        tol = 0 if suffix != "exr" else 1.2e-7
        assert same_float(whole.grid("mean")[2:7, 4:9], t.grid("mean"), tol), suffix
        left, right, bottom, top = t.extent
        assert left < t.x[0] < right and bottom < t.y[-1] < t.y[0] < top


def t_one_row_integer_axis():
    for est, axis in (("ray-marching", "steps"), ("delta", "mubar")):
        path = WORK / f"{est}.csv"
        testlib.render(TRACKLAB, "--estimator", est, "--profile", "expfall", "--size",
                       "8x1", "--samples", "1024", "--csv", path, "--partial",
                       WORK / f"{est}.tlp")
        r = tracklab.load(path)
        assert r.one_row and r.y_name is None and r.shape == (1, 8), (r.y_name, r.shape)
        assert r.x_name == axis
        assert np.array_equal(r.grid(axis)[0], r.x)
        p = tracklab.load(WORK / f"{est}.tlp")
        assert np.array_equal(p.x, r.x) and np.array_equal(p.grid("mean"), r.grid("mean"),
                                                          equal_nan=True)
        # Both are biased: the efficiency counts the error at the budget, max(s^2, N b^2).
        n, b = r.grid("samples"), r.grid("mean") - r.transmittance
        want = 1.0 / (np.fmax(r.grid("variance"), n * b * b) * r.grid("cost"))
        for got in (r.grid("efficiency"), p.grid("efficiency")):
            assert np.allclose(got, want, rtol=1e-12), (got, want)
        if axis == "steps":
            assert np.array_equal(r.x, np.floor(r.x)), r.x
            assert r.x_integer and r.extent[0] == r.metadata["x_lo"] - 0.5


def t_csv_profile_custom_axes():
    prof = WORK / "medium.csv"
    prof.write_text("z,mu\n0,1\n0.3,4\n0.6,0.5\n1,2\n")
    path = WORK / "medium_render.csv"
    testlib.render(TRACKLAB, "--profile", prof, "--transmittance", "none", "--mubar",
                   "0.5:8", "--mu-c", "-2:6", "--size", "10x6", "--samples", "1024",
                   "--csv", path, "--partial", WORK / "medium.tlp")
    for r in (tracklab.load(path), tracklab.load(WORK / "medium.tlp")):
        assert r.x_range == (0.5, 8.0) and r.y_range == (-2.0, 6.0), (r.x_range, r.y_range)
        assert np.isclose(r.x[0], 0.5 + 0.5 / 10 * 7.5) and np.isclose(r.y[0],
                                                                        6 - 0.5 / 6 * 8)
        mu = r.mu(np.array([0.0, 0.3, 0.45, 1.0]))
        assert np.allclose(mu, [1.0, 4.0, 2.25, 2.0]), mu


def t_image_tile():
    """An image run's tile (format version 2): the measured columns exactly (the walks'
    crossings too), each pixel's own T and depth from its ray's knots to rounding, the rays
    of the tile's pixels."""
    stem = WORK / "image"
    testlib.render(TRACKLAB, "--volume", "cloud", "--size", "12x10", "--majorant-grid", "4",
                   "--samples", "1024", "--tile", "3:9,2:7", "--csv", f"{stem}.csv",
                   "--partial", f"{stem}.tlp")
    c, t = tracklab.load(f"{stem}.csv"), tracklab.load(f"{stem}.tlp")
    assert t.tile == (3, 9, 2, 7) and t.shape == (5, 6), (t.tile, t.shape)
    assert len(t.rays) == 30 and all(len(b) == len(m) + 1 > 1 for _, _, b, m, _ in t.rays)
    # The crossings of its walks through the grid's segments, from the 80-byte records.
    assert t.header["record_bytes"] == 80 and c.grid("crossings").max() > 0
    for name in ("mean", "variance", "samples", "u", "v", "crossings", "crossings_variance"):
        assert np.array_equal(c.grid(name), t.grid(name), equal_nan=True), name
    # The same integral of mu (linear between knots) summed in another order than the C
    # program's: a sum of n positive terms rounds to within about n ulps, T = exp(-depth)
    # as much (its relative error is the depth's absolute one, depth below 1 here).
    n = max(len(z) for z, _, _, _, _ in t.rays)
    assert c.grid("depth").max() < 1.0
    for name in ("T", "depth"):
        assert np.allclose(c.grid(name), t.grid(name), rtol=4 * n * 2.0 ** -52, atol=0), name


def t_cubic_image():
    """A camera's image of trilinear rays, whose knots are cubic tables' control points
    (header profile_kind cubic): each pixel's T and depth from its pieces' integrals to
    rounding, and mu(z) of the run's profile (its densest ray) the pieces' cubics, not their
    control polygon."""
    stem = WORK / "cubic"
    testlib.render(TRACKLAB, "--volume", "cloud", "--density-scale", "3", "--camera",
                   "2.2,0.9,1.6:0.5,0.5,0.5:35", "--size", "8x8", "--majorant-grid", "4",
                   "--samples", "512", "--csv", f"{stem}.csv", "--partial", f"{stem}.tlp")
    c, t = tracklab.load(f"{stem}.csv"), tracklab.load(f"{stem}.tlp")
    assert t.header["profile_kind"] == "cubic", t.header["profile_kind"]
    n = max(len(z) for z, _, _, _, _ in t.rays)
    for name in ("T", "depth"):
        assert np.allclose(c.grid(name), t.grid(name), rtol=4 * n * 2.0 ** -52, atol=0), name
    # The control polygon is no cubic: in the piece farthest from a line (its inner control
    # points off the chord's thirds) mu at the middle differs from the polygon's.
    z, g = t.profile_knots
    bend = [abs(g[3 * j + 1] - (2 * g[3 * j] + g[3 * j + 3]) / 3) +
            abs(g[3 * j + 2] - (g[3 * j] + 2 * g[3 * j + 3]) / 3) for j in range(len(z) // 3)]
    j = int(np.argmax(bend))
    zj, gj = z[3 * j:3 * j + 4], g[3 * j:3 * j + 4]
    middle = 0.5 * (zj[0] + zj[3])
    polygon = float(np.interp(middle, zj, gj))
    bernstein = 0.125 * (gj[0] + 3 * gj[1] + 3 * gj[2] + gj[3])  # w = 1/2
    got = float(t.mu(np.array([middle]))[0]) / t.metadata["profile_scale"]
    assert abs(got - bernstein) <= 1e-12 * abs(bernstein), (got, bernstein)
    assert abs(polygon - bernstein) > 1e-6 * abs(bernstein), (polygon, bernstein)


def expect_input_error(path, part):
    try:
        tracklab.load(path)
    except tracklab.InputError as e:
        text = str(e)
        assert "\n" not in text and part in text, text
        return
    raise AssertionError(f"{path}: loaded without an error")


def t_broken_inputs():
    expect_input_error(WORK / "nothing.csv", "nothing.csv")
    data = Path(f"{base}.tlp").read_bytes()
    (WORK / "cut.tlp").write_bytes(data[:-100])
    expect_input_error(WORK / "cut.tlp", "checksum")
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0xFF
    (WORK / "flip.tlp").write_bytes(bytes(flipped))
    expect_input_error(WORK / "flip.tlp", "checksum")
    (WORK / "fake.tlp").write_bytes(b"not a partial result at all, honestly")
    expect_input_error(WORK / "fake.tlp", "fake.tlp")
    text = Path(f"{base}.csv").read_text().splitlines()
    (WORK / "short.csv").write_text("\n".join(text[:-3]) + "\n")
    expect_input_error(WORK / "short.csv", "short.csv")
    (WORK / "nometa.csv").write_text("\n".join(line for line in text
                                               if not line.startswith("#")) + "\n")
    expect_input_error(WORK / "nometa.csv", "metadata")
    body = [line for line in text if not line.startswith("# x_hi")]
    (WORK / "noxhi.csv").write_text("\n".join(body) + "\n")
    expect_input_error(WORK / "noxhi.csv", "x_hi")
    moved = [line.replace("# x_hi: ", "# x_hi: 1") if line.startswith("# x_hi") else line
             for line in text]
    (WORK / "moved.csv").write_text("\n".join(moved) + "\n")
    expect_input_error(WORK / "moved.csv", "axis")
    (WORK / "fake.exr").write_bytes(b"v/1\x01" + b"\0" * 64)
    try:
        tracklab.load(WORK / "fake.exr")
    except tracklab.TracklabError as e:
        assert "fake.exr" in str(e) or "OpenEXR" in str(e), str(e)
    else:
        raise AssertionError("a broken EXR loaded")


for name, fn in list(globals().items()):
    if name.startswith("t_") and callable(fn):
        checks.run(name[2:], fn)
checks.finish(WORK)
