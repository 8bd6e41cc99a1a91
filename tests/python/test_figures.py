#!/usr/bin/env python3
"""python -m tracklab.figures on a tiny figure set of the real program:

    PYTHON tests/python/test_figures.py TRACKLAB

(TRACKLAB_FIGURE_SET=DIR reuses a set made by testlib.make_figure_set.) Figures 1-4 and 4b
as PNG, PDF and manifest, the figure-4 table (CSV and Markdown), the README preview, both
layouts, TrueType fonts only (pdffonts), maps at native resolution (pdfimages), no text
below 7 pt, --figures subsets, and input errors: exit 2, one stderr line naming the file,
nothing written.
"""

import csv as csvmod
import io
import json
import os
import shutil
import struct
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import testlib  # noqa: E402

testlib.require("numpy", "pandas", "matplotlib", "PIL")
TRACKLAB, WORK = testlib.setup()
KNOWN = testlib.estimators(TRACKLAB)

checks = testlib.Checks("test_figures")
DPI = 30  # small and fast: sizes are checked against whatever dpi it is
FIG_ROWS = {1: ["const", "ramp_up", "ramp_down", "step", "bump"],
            2: ["spike", "hole", "cos", "expfall"]}
FIG_ROWS[3] = FIG_ROWS[1] + FIG_ROWS[2]
PANELS = {1: 6, 2: 6, 3: 8}
SIZE = (16, 12)
WIDTHS = {"page": 7.0, "column": 3.4}  # inches, as the README promises

data = Path(os.environ.get("TRACKLAB_FIGURE_SET") or WORK / "data")
if not (data / "bump_T25.csv").is_file():
    how = testlib.make_figure_set(TRACKLAB, data, size=f"{SIZE[0]}x{SIZE[1]}")
    print(f"test_figures: figure set from {how}")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return list(struct.unpack(">II", head[16:24]))


def figures(*args):
    return testlib.python_module("tracklab.figures", *map(str, args))


def listing(d):
    return sorted(os.listdir(d)) if Path(d).is_dir() else None


# ---- everything, page layout
out = WORK / "fig"
p = figures("--data", data, "--out", out, "--dpi", DPI, "--preview", WORK / "pre" / "f1.png")
checks.check(p.returncode == 0 and not p.stderr, f"figures failed: {p.returncode} {p.stderr}")
STEMS = ["figure1", "figure2", "figure3", "figure4", "figure4b"]


def t_files():
    want = sorted([f"{s}.{e}" for s in STEMS for e in ("png", "pdf", "json")]
                  + ["figure4_table.csv", "figure4_table.md"])
    assert listing(out) == want, listing(out)
    assert listing(WORK / "pre") == ["f1.png"], listing(WORK / "pre")


def manifest(stem, d=out):
    with open(d / f"{stem}.json", encoding="utf-8") as f:
        return json.load(f)


def t_manifests_1_to_3():
    for f in (1, 2, 3):
        m = manifest(f"figure{f}")
        assert m["figure"] == f and m["rows"] == FIG_ROWS[f], m["rows"]
        assert len(m["panels"]) == PANELS[f] and all(m["panels"]), m["panels"]
        assert png_size(out / f"figure{f}.png") == m["image_size_px"]
        assert m["dpi"] == DPI and m["layout"] == "page" and m["size_in"][0] == 7.0
        assert m["plane_size"] == list(SIZE), m["plane_size"]
        lo, hi = m["colour_ranges"]["log10_variance"]
        assert lo < hi
        assert (out / f"figure{f}.pdf").read_bytes()[:5] == b"%PDF-"


def t_manifest_4():
    for part in ("4", "4b"):
        m = manifest(f"figure{part}")
        assert m["figure"] == part and len(m["rows"]) == 9, m["rows"]
        assert m["estimators"][0] == "rrt" and sorted(m["estimators"]) == sorted(KNOWN), \
            m["estimators"]
        assert len(m["panels"]) == 9
        assert png_size(out / f"figure{part}.png") == m["image_size_px"]
        assert all(r["best"] for r in m["row_best"]), m["row_best"]


def t_table():
    with open(out / "figure4_table.csv", encoding="utf-8") as f:
        rows = list(csvmod.DictReader(f))
    assert len(rows) == 9 * 2 * len(KNOWN), len(rows)
    for key in ("profile", "T", "estimator", "x_param", "x", "error_kind", "error",
                "lookups_per_sample", "efficiency", "relative_efficiency", "rank"):
        assert key in rows[0], key
    groups = {}
    for r in rows:
        groups.setdefault((r["profile"], r["T"]), []).append(r)
    assert len(groups) == 18
    for g in groups.values():
        assert sorted(r["estimator"] for r in g) == sorted(KNOWN)
        g.sort(key=lambda r: int(r["rank"]))
        rated = [r for r in g if r["trusted"] == "yes" and r["exact_to_rounding"] == "no"]
        if rated:  # the first trusted optimum that is not exact is the yardstick
            assert float(rated[0]["relative_efficiency"]) == 1.0, rated[0]
        order = [(r["trusted"] != "yes", r["exact_to_rounding"] != "yes") for r in g]
        assert order == sorted(order), "trusted optima rank first, exact ones first of those"
        for r in g:
            rel = float(r["relative_efficiency"] or "nan")
            assert (rel <= 1.0) == (r in rated), r
            assert r["error_kind"] == ("Var + N bias^2" if KNOWN[r["estimator"]]["biased"]
                                       else "variance"), r
            # On const, ray marching's only bias is rounding: exact up to rounding.
            if r["profile"] == "const" and r["estimator"] in ("ray-marching", "jackknife"):
                assert r["exact_to_rounding"] == "yes", r
    rrt = [r for r in rows if r["estimator"] == "rrt" and r["profile"] == "bump"]
    # The wall-time model is fitted to the planes' measured seconds, which a loaded machine
    # may leave without a fit (empty fields): asserted only where there is one.
    for r in rrt:
        if r["rrt_time_mubar_90"]:
            assert 0 < float(r["rrt_time_mubar_90"]) < float(r["rrt_time_mubar_99"]), r
    md = (out / "figure4_table.md").read_text(encoding="utf-8")
    assert md.count("\n## ") == 19 and "Wall-time model" in md, md[:200]


def t_preview():
    m = manifest("figure1")
    sys.path.insert(0, str(testlib.PACKAGE_DIR))
    from tracklab import figures as F
    size = png_size(WORK / "pre" / "f1.png")
    want = [s / m["dpi"] * F.PREVIEW_DPI for s in m["image_size_px"]]
    slack = F.PREVIEW_DPI / m["dpi"] + 1  # the manifest's pixels are rounded at its dpi
    assert all(abs(a - b) <= slack for a, b in zip(size, want)), (size, want)
    assert os.path.getsize(WORK / "pre" / "f1.png") < 400000


def pdf_tool(name):
    return shutil.which(name)


def t_pdffonts():
    if not pdf_tool("pdffonts"):
        print("test_figures: note: pdffonts missing (poppler-utils), font check skipped")
        return
    pdfs = sorted(out.glob("*.pdf"))
    assert len(pdfs) == len(STEMS), f"composed PDFs: {[p.name for p in pdfs]}"
    for pdf in pdfs:
        p = testlib.run(["pdffonts", pdf])
        assert p.returncode == 0, p.stderr
        fonts = p.stdout.splitlines()[2:]
        assert fonts, f"{pdf.name}: no fonts"
        bad = [f for f in fonts if "Type 3" in f]
        assert not bad, f"{pdf.name}: Type 3 fonts {bad}"
        assert all("TrueType" in f for f in fonts), f"{pdf.name}: {fonts}"


def images(pdf):
    p = testlib.run(["pdfimages", "-list", pdf])
    assert p.returncode == 0, p.stderr
    out_rows = []
    for line in p.stdout.splitlines()[2:]:
        cols = line.split()
        out_rows.append((cols[2], int(cols[3]), int(cols[4])))
    return out_rows


def t_pdfimages_native():
    if not pdf_tool("pdfimages"):
        print("test_figures: note: pdfimages missing (poppler-utils), image check skipped")
        return
    one_row = (SIZE[0], 1)
    for f, maps in ((1, 5 * 4), (2, 4 * 4), (3, 9 * 8)):
        imgs = [(w, h) for kind, w, h in images(out / f"figure{f}.pdf") if kind == "image"]
        assert len(imgs) == maps, (f, len(imgs))
        assert set(imgs) == {SIZE}, (f, set(imgs))
    for part in ("4", "4b"):
        imgs = {(w, h) for kind, w, h in images(out / f"figure{part}.pdf")}
        assert imgs <= {SIZE, one_row}, imgs


def t_text_sizes():
    """No text below 7 pt in any figure as written, in both layouts: the manifests record
    the smallest text as drawn (tick labels included), page layout from the composition
    above, the column layout's narrowest panels (figure 3 holds every row of figures 1 and
    2) and figure 4 composed here."""
    col = WORK / "column-3-4"
    p = figures("--data", data, "--out", col, "--dpi", DPI, "--figures", "3,4", "--layout",
                "column", "--formats", "png")
    assert p.returncode == 0 and not p.stderr, p.stderr
    written = [(out, s, "page") for s in STEMS] + [
        (col, s, "column") for s in ("figure3", "figure4", "figure4b")]
    for d, stem, layout in written:
        m = manifest(stem, d)
        assert m["layout"] == layout and m["size_in"][0] == WIDTHS[layout], m
        smallest = m["smallest_text_pt"]
        assert smallest is not None and smallest >= 7, f"{d.name}/{stem}: text at {smallest} pt"


def t_subsets_and_column_layout():
    """--figures subsets, one of them in the column layout (figure 4's column width is
    t_text_sizes'), from planes without estimator subdirectories."""
    part = WORK / "partial"
    part.mkdir()
    for f in data.glob("*.csv"):
        shutil.copy(f, part)
    (part / "bump_T05.csv").unlink()  # not in figure 2
    col = WORK / "col"
    p = figures("--data", part, "--out", col, "--dpi", DPI, "--figures", "2",
                "--layout", "column")
    assert p.returncode == 0 and not p.stderr, p.stderr
    assert listing(col) == ["figure2.json", "figure2.pdf", "figure2.png"], listing(col)
    m = manifest("figure2", col)
    assert m["layout"] == "column" and m["size_in"][0] == 3.4, m["size_in"]
    assert png_size(col / "figure2.png") == m["image_size_px"]
    d = WORK / "fig1"
    shutil.copy(data / "bump_T05.csv", part)
    p = figures("--data", part, "--out", d, "--dpi", DPI, "--figures", "1", "--formats", "png")
    assert p.returncode == 0 and listing(d) == ["figure1.json", "figure1.png"], \
        (p.stderr, listing(d))


def expect_input_error(args, part, out_dir, preview=None):
    p = figures(*args)
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert len(lines) == 1 and part in lines[0], p.stderr
    assert not Path(out_dir).exists(), f"{out_dir} was written"
    assert preview is None or not Path(preview).exists()


def t_input_errors():
    bad_out, pre = WORK / "err-out", WORK / "err-pre.png"
    part = WORK / "partial2"
    shutil.copytree(data, part)
    empty = WORK / "empty"
    empty.mkdir()
    expect_input_error(["--data", empty, "--out", bad_out, "--preview", pre], "missing input",
                       bad_out, pre)
    text = (data / "cos_T25.csv").read_text().splitlines()
    (part / "cos_T25.csv").write_text("\n".join(text[:40]) + "\n1,2,3\n")
    expect_input_error(["--data", part, "--out", bad_out], "cos_T25.csv", bad_out)
    shutil.copy(data / "cos_T25.csv", part)
    only_rrt = WORK / "only-rrt"
    only_rrt.mkdir()
    for f in data.glob("*.csv"):
        shutil.copy(f, only_rrt)
    expect_input_error(["--data", only_rrt, "--out", bad_out, "--figures", "4"],
                       "subdirector", bad_out)
    expect_input_error(["--data", WORK / "no-such-dir", "--out", bad_out], "no-such-dir",
                       bad_out)
    expect_input_error(["--data", data, "--out", bad_out, "--figures", "7"], "7", bad_out)
    expect_input_error(["--data", data, "--out", bad_out, "--formats", "png,svg"], "svg",
                       bad_out)
    shutil.copy(data / "bump_T25.csv", part / "bump_T05.csv")  # the wrong T
    expect_input_error(["--data", part, "--out", bad_out], "bump_T05.csv", bad_out)


def t_wrapper_script():
    d = WORK / "wrapped"
    p = testlib.run([sys.executable, testlib.ROOT / "scripts" / "plot_figures.py", "--data",
                     data, "--out", d, "--dpi", DPI, "--figures", "2", "--formats", "png"])
    assert p.returncode == 0, p.stderr
    assert listing(d) == ["figure2.json", "figure2.png"], listing(d)


def t_tracklab_figure_composes():
    """tracklab figure runs the module itself (python -m tracklab.figures on its --out),
    through a Python that notes its arguments and composes figure 1 alone, small and in PNG
    (the drawing is no part of what is tested, and took most of this check's time)."""
    d = WORK / "composed"
    noted = WORK / "python-arguments"
    wrapper = WORK / "noting-python"
    wrapper.write_text(f'#!/bin/sh\nprintf "%s\\n" "$*" >>"{noted}"\n'
                       f'exec "{sys.executable}" "$@" --dpi 12 --formats png --figures 1\n')
    wrapper.chmod(0o755)
    env = dict(os.environ, TRACKLAB_PYTHON=str(wrapper))
    p = testlib.run([TRACKLAB, "figure", "--out", d, "--size", "4x3", "--samples", "64",
                     "--quiet"], env=env)
    # this Python has the packages (required above): not composing is a failure
    assert p.returncode == 0 and "not composed" not in p.stderr, p.stderr
    assert noted.read_text() == f"-m tracklab.figures --data {d} --out {d} --figures 1,2,3\n", \
        noted.read_text()
    assert (d / "figure1.png").is_file() and (d / "figure1.json").is_file(), listing(d)


for name, fn in list(globals().items()):
    if name.startswith("t_") and callable(fn):
        checks.run(name[2:], fn)
checks.finish(WORK)
