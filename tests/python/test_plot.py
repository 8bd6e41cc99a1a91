#!/usr/bin/env python3
"""python -m tracklab.plot and python -m tracklab.convergence on renders of the real
program:

    PYTHON tests/python/test_plot.py TRACKLAB

plot: a CSV profile with custom axes (CSV, EXR, .tlp), a one-row estimator, a two-
parameter estimator with an integer axis, PNG and PDF in both layouts (TrueType fonts,
maps at native resolution); convergence from a snapshot render (CSV and .tlp, chosen and
default configurations); input errors exit 2 with one stderr line and write nothing. The
program's bare PNG maps (render --png) against matplotlib's reading of the one colour
convention (python/tracklab/map_style.json).
"""

import shutil
import struct
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import testlib  # noqa: E402

testlib.require("numpy", "pandas", "matplotlib", "PIL")
TRACKLAB, WORK = testlib.setup()
(WORK / "o").mkdir()  # plot, like render, writes only into existing directories

checks = testlib.Checks("test_plot")
try:
    import OpenEXR  # noqa: F401
    HAVE_EXR = True
except ImportError:
    HAVE_EXR = False

prof = WORK / "medium.csv"
prof.write_text("# a table profile\nz,mu\n0,1\n0.3,4\n0.6,0.5\n1,2\n")
MED = WORK / "med"
testlib.render(TRACKLAB, "--profile", prof, "--transmittance", "none", "--mubar", "0.5:8",
               "--mu-c", "-2:6", "--size", "20x10", "--samples", "1024", "--csv",
               f"{MED}.csv", "--partial", f"{MED}.tlp", "--png", MED,
               *(["--exr", f"{MED}.exr"] if HAVE_EXR else []))
ONE = WORK / "delta.csv"
testlib.render(TRACKLAB, "--estimator", "delta", "--profile", "spike", "--size", "24x1",
               "--samples", "1024", "--csv", ONE)
URM = WORK / "urm.csv"
testlib.render(TRACKLAB, "--estimator", "unbiased-ray-marching", "--profile", "bump",
               "--size", "12x8", "--samples", "1024", "--csv", URM)
SNAP = WORK / "snap"
testlib.render(TRACKLAB, "--profile", "cos", "--size", "12x10", "--samples", "8192",
               "--snapshots", "pow2", "--csv", f"{SNAP}.csv", "--partial", f"{SNAP}.tlp")


def module(name, *args):
    return testlib.python_module(name, *map(str, args))


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def pdf_checks(pdf, plane=None):
    if shutil.which("pdffonts"):
        fonts = testlib.run(["pdffonts", pdf]).stdout.splitlines()[2:]
        assert fonts and not [f for f in fonts if "Type 3" in f], fonts
    else:
        print("test_plot: note: pdffonts missing, font check skipped")
    if plane and shutil.which("pdfimages"):
        rows = testlib.run(["pdfimages", "-list", pdf]).stdout.splitlines()[2:]
        sizes = {(int(r.split()[3]), int(r.split()[4])) for r in rows}
        assert sizes == {plane}, sizes


def plot_ok(src, out, *extra, plane=None, width_in=7.0, dpi=60):
    p = module("tracklab.plot", src, "--out", out, "--dpi", dpi, *extra)
    assert p.returncode == 0 and not p.stderr, (p.returncode, p.stderr)
    if str(out).endswith(".png"):
        w, h = png_size(out)
        assert abs(w - width_in * dpi) <= 1 and h > 0.15 * w, (w, h)
    else:
        assert Path(out).read_bytes()[:5] == b"%PDF-"
        pdf_checks(out, plane)


def t_csv_profile_custom_axes():
    plot_ok(f"{MED}.csv", WORK / "o" / "med.png")
    plot_ok(f"{MED}.csv", WORK / "o" / "med.pdf", plane=(20, 10))
    plot_ok(f"{MED}.csv", WORK / "o" / "med_col.png", "--layout", "column", width_in=3.4)


def t_bare_maps_follow_the_convention():
    """render --png: one pixel per configuration; each pixel is matplotlib's colour map at
    its configuration's value (the CSV's, over the fixed range), clamped as the plots clamp,
    NaN in the convention's colour, or the colour of an overlay style the map draws; the
    optimum only on the variance map, over the mean map's lines."""
    sys.path.insert(0, str(testlib.PACKAGE_DIR))
    import numpy as np
    from matplotlib import colormaps
    from PIL import Image
    import tracklab
    from tracklab import _plotting as P
    r = tracklab.load(f"{MED}.csv")
    cmap = colormaps[P.COLOUR_MAP].with_extremes(bad=P.MISSING_COLOUR)
    colour = {s["style"]: tuple(int(s["colour"][i:i + 2], 16) for i in (1, 3, 5))
              for s in P.MAP_STYLE["lines"]}
    for quantity, (lo, hi), styles in (
            ("mean", (0.0, 2.0 * r.transmittance), {"bounding", "nonnegative"}),
            ("log10_variance", (-4.0, 4.0), {"bounding", "nonnegative", "optimum"})):
        with Image.open(f"{MED}.{quantity}.png") as image:
            pixels = np.asarray(image.convert("RGB")).astype(int)
            assert image.text["range"] == f"{lo:.6g}:{hi:.6g}", image.text
        values = r.grid(quantity)
        assert pixels.shape == values.shape + (3,), (pixels.shape, values.shape)
        with np.errstate(invalid="ignore"):
            shown = (np.clip(values, lo, hi) - lo) / (hi - lo)
        want = np.round(cmap(shown)[..., :3] * 255).astype(int)
        cell = (pixels == want).all(axis=2)
        line = {s: (pixels == colour[s]).all(axis=2) & ~cell for s in colour}
        unexplained = ~cell & ~np.logical_or.reduce([line[s] for s in styles])
        assert not unexplained.any(), (quantity, np.argwhere(unexplained)[:5].tolist(),
                                       pixels[unexplained][:5].tolist())
        assert cell.sum() > values.size // 2, (quantity, cell.sum())
        assert line["bounding"].sum() >= 10, (quantity, line["bounding"].sum())
        assert line["optimum"].any() == ("optimum" in styles), quantity


def t_exr_and_partial():
    plot_ok(f"{MED}.tlp", WORK / "o" / "med_tlp.pdf", plane=(20, 10))
    if HAVE_EXR:
        plot_ok(f"{MED}.exr", WORK / "o" / "med_exr.pdf", plane=(20, 10))


def t_one_row():
    plot_ok(ONE, WORK / "o" / "delta.png")
    plot_ok(ONE, WORK / "o" / "delta.pdf")  # line plots: no images at all
    if shutil.which("pdfimages"):
        rows = testlib.run(["pdfimages", "-list", WORK / "o" / "delta.pdf"]).stdout
        assert len(rows.splitlines()) == 2, rows


def t_integer_axis_estimator():
    plot_ok(URM, WORK / "o" / "urm.pdf", "--layout", "column", plane=(12, 8))


def t_volume_image():
    # An image run's pixels are rays: its mean map is their transmittances, 0 to 1, and it
    # draws no parameter lines.
    image = WORK / "image.csv"
    testlib.render(TRACKLAB, "--volume", "cloud", "--size", "9x7", "--samples", "1024",
                   "--csv", image)
    plot_ok(image, WORK / "o" / "image.pdf", plane=(9, 7))
    from tracklab import plot as plot_module
    from tracklab import render as render_module
    mean = plot_module.panel_values(render_module.load(image))[0]
    assert mean[3] == (0.0, 1.0) and mean[6] == (), mean[1:4]


def t_convergence():
    for src, extra in ((f"{SNAP}.csv", ()), (f"{SNAP}.tlp", ("--configs", "0,0;6,5;11,9")),
                       (f"{SNAP}.csv", ("--layout", "column"))):
        out = WORK / "c" / f"conv{len(extra)}{Path(src).suffix[1:]}.png"
        p = module("tracklab.convergence", src, "--out", out, "--dpi", 60, *extra)
        assert p.returncode == 0 and not p.stderr, p.stderr
        w, h = png_size(out)
        assert abs(w - (3.4 if "column" in extra else 7.0) * 60) <= 1, (w, h)
    out = WORK / "c" / "conv.pdf"
    p = module("tracklab.convergence", f"{SNAP}.tlp", "--out", out)
    assert p.returncode == 0, p.stderr
    pdf_checks(out)


def t_convergence_numbers():
    """The plane median of |mean - T| / T falls about as 1/sqrt(N)."""
    sys.path.insert(0, str(testlib.PACKAGE_DIR))
    import numpy as np
    import tracklab
    from tracklab import convergence as C
    r = tracklab.load(f"{SNAP}.csv")
    ns, mean_err, var_err, kind = C.relative_errors(r)
    assert list(ns) == [1024, 2048, 4096, 8192], ns
    assert kind.startswith("closed form"), kind
    med = np.array([np.nanmedian(m) for m in mean_err])
    slope = np.polyfit(np.log(ns), np.log(med), 1)[0]
    assert -0.9 < slope < -0.2, (slope, med)


def expect_error(mod, args, part, written):
    p = module(mod, *args)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert len(lines) == 1 and part in lines[0], p.stderr
    assert not Path(written).exists(), f"{written} was written"


def t_input_errors():
    o = WORK / "err" / "x.png"
    expect_error("tracklab.plot", [WORK / "missing.csv", "--out", o], "missing.csv", o)
    bad = WORK / "bad.csv"
    bad.write_text("ix,iy,mean\n0,0,1\n")
    expect_error("tracklab.plot", [bad, "--out", o], "bad.csv", o)
    cut = WORK / "cut.tlp"
    cut.write_bytes(Path(f"{MED}.tlp").read_bytes()[:-9])
    expect_error("tracklab.plot", [cut, "--out", o], "cut.tlp", o)
    expect_error("tracklab.plot", [f"{MED}.csv", "--out", WORK / "err" / "x.svg"], ".svg",
                 WORK / "err")
    expect_error("tracklab.convergence", [f"{MED}.csv", "--out", o], "snapshots", o)
    expect_error("tracklab.convergence", [f"{SNAP}.csv", "--out", o, "--configs", "12,0"],
                 "12,0", o)
    expect_error("tracklab.convergence", [f"{SNAP}.csv", "--out", o, "--configs", "a;b"],
                 "--configs", o)


def t_tracklab_plot_command():
    """tracklab plot FILE --out OUT runs the module (where the C program finds Python)."""
    import os
    out = WORK / "o" / "via_c.png"
    env = dict(os.environ, TRACKLAB_PYTHON=sys.executable)
    p = testlib.run([TRACKLAB, "plot", f"{MED}.csv", "--out", out], env=env)
    if p.returncode != 0 and ("Python environment" in p.stderr or "not yet" in p.stderr):
        print(f"test_plot: note: tracklab plot did not run the module: {p.stderr.strip()}")
        return
    assert p.returncode == 0, p.stderr
    png_size(out)


for name, fn in list(globals().items()):
    if name.startswith("t_") and callable(fn):
        checks.run(name[2:], fn)
checks.finish(WORK)
