#!/usr/bin/env python3
"""The composer (python -m tracklab.figures) never fails on what a render can hold:

    PYTHON tests/python/test_compose.py TRACKLAB SET...

Each SET is a figure set of the real program (tracklab figure --estimators all --plots no,
tiny planes, a different sample count each: tests/figure_compose.sh makes them). Checks
that figures 1-4 and the table are composed from every set, from a copy with planes
removed (an estimator, a profile, single planes), from a single profile and from planes
of a single configuration; and, property-style, that rows with zero, denormal, NaN and
infinite values in every numeric column (and in the time the metadata record) compose,
with the table's invariants: exact configurations marked, ranked first among the trusted
and never given a relative efficiency; relative efficiencies finite in (0, 1]; ranks
1..n.
"""

import contextlib
import csv as csvmod
import io
import json
import math
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import testlib  # noqa: E402

testlib.require("numpy", "pandas", "matplotlib", "PIL")
TRACKLAB, WORK = testlib.setup()
SETS = [Path(s) for s in sys.argv[2:]]
if not SETS:
    print(f"usage: PYTHON {sys.argv[0]} TRACKLAB SET...", file=sys.stderr)
    sys.exit(2)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import numpy as np  # noqa: E402

from tracklab import _plotting as P  # noqa: E402
from tracklab import figures as F  # noqa: E402
from tracklab.render import load  # noqa: E402

checks = testlib.Checks("test_compose")
DPI = 12  # the drawing is what is tested, not its looks: small and fast
SPECIAL = {"zero": 0.0, "denormal": 5e-324, "nan": math.nan, "inf": math.inf,
           "-inf": -math.inf}
NUMBER_COLUMNS = ("T", "rank", "x", "y", "error", "lookups_per_sample", "efficiency",
                  "ref_efficiency", "relative_efficiency", "samples", "time_per_sample_s",
                  "time_efficiency", "rrt_mu_c", "rrt_S", "rrt_time_mubar_90",
                  "rrt_time_mubar_99")


def estimators_of(d):
    return ["rrt"] + sorted(p.name for p in Path(d).iterdir() if p.is_dir())


def compose(data, out, *extra, formats="png"):
    """python -m tracklab.figures in this process: (status, stderr). PNG alone: what is
    tested is composing (test_figures checks the PDFs), and the PDFs' fonts took a third
    of the time."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        status = P.run_cli(F.PROGRAM, F.main, ["--data", str(data), "--out", str(out),
                                               "--dpi", str(DPI), "--formats", formats,
                                               *map(str, extra)])
    return status, err.getvalue()


def table(out):
    with open(out / "figure4_table.csv", encoding="utf-8") as f:
        return list(csvmod.DictReader(f))


def check_rows(rows, where):
    """The table's invariants on rows as the CSV gives them (text)."""
    groups = {}
    for r in rows:
        for c in NUMBER_COLUMNS:
            if r[c]:
                float(r[c])  # every number cell reads back (inf allowed: an exact one)
        groups.setdefault((r["profile"], r["T"]), []).append(r)
    for key, g in groups.items():
        g.sort(key=lambda r: int(r["rank"]))
        assert [int(r["rank"]) for r in g] == list(range(1, len(g) + 1)), (where, key)
        order = [(r["trusted"] != "yes", r["exact_to_rounding"] != "yes") for r in g]
        assert order == sorted(order), f"{where} {key}: trusted, then exact, first: {order}"
        for r in g:
            rel = r["relative_efficiency"]
            if r["exact_to_rounding"] == "yes" or r["trusted"] != "yes":
                assert rel == "", f"{where}: an exact or untrusted optimum rated: {r}"
            if rel:
                assert 0 < float(rel) <= 1.0, f"{where}: relative efficiency {rel}"
            if r["exact_to_rounding"] == "yes":
                assert r["time_efficiency"] == "", f"{where}: exact divided by: {r}"
    return groups


def check_listed(rows, data):
    """A row per plane, but for planes with nothing to rate (at 2 samples weighted delta
    tracking may score 0 twice everywhere: a zero variance with the mean off T)."""
    listed = {(r["estimator"], r["profile"], float(r["T"])) for r in rows}
    comp, _ = F.load_comparison(data)
    for e, planes in comp.items():
        for (n, tag), r in planes.items():
            if (e, n, F.TRANSMITTANCES[tag]) not in listed:
                assert np.isnan(F.efficiency_grid(r)).all(), (e, n, tag)


def check_set(out, estimators, profiles, where, figures="1,2,3,4", formats="png"):
    stems = [f for f in figures.split(",")] + (["4b"] if "4" in figures else [])
    want = {f"figure{s}.{e}" for s in stems
            for e in formats.split(",") + ["json"]} | {"figure4_table.csv", "figure4_table.md"}
    got = {p.name for p in out.iterdir()}
    assert want <= got, f"{where}: missing {sorted(want - got)}"
    unasked = {p for p in got if p.split(".")[-1] in F.FORMATS} - want
    assert not unasked, f"{where}: --formats {formats} wrote {sorted(unasked)}"
    for stem in stems:  # the manifest names the files written, no others
        with open(out / f"figure{stem}.json", encoding="utf-8") as f:
            files = json.load(f)["files"]
        assert files == {e: f"figure{stem}.{e}" for e in formats.split(",")}, (where, files)
    rows = table(out)
    groups = check_rows(rows, where)
    got = {r["estimator"] for r in rows}
    assert got == set(estimators), (where, sorted(got))
    assert {p for p, _ in groups} == set(profiles), (where, sorted(groups))
    with open(out / "figure4.json", encoding="utf-8") as f:
        assert sorted(json.load(f)["estimators"]) == sorted(estimators)
    return rows


# ---- every set (sample counts), every estimator: figures 1-4 from the first set, figure 4
# and the table (what the sample count changes: zero and rounding errors) from the others
for i, data in enumerate(SETS):
    def t_set(data=data, figures="1,2,3,4" if i == 0 else "4"):
        out = WORK / f"out-{data.name}"
        status, err = compose(data, out, "--figures", figures)
        assert status == 0 and not err, (status, err)
        rows = check_set(out, estimators_of(data), testlib.PROFILES, data.name, figures)
        check_listed(rows, data)
        # on const, ray marching's only error is rounding, at any sample count
        rm = [r for r in rows if r["profile"] == "const" and r["estimator"] == "ray-marching"]
        assert all(r["exact_to_rounding"] == "yes" and r["trusted"] == "yes" for r in rm), rm
    checks.run(f"figures 1-4 from {data.name}", t_set)

BASE = SETS[-1]


def t_planes_removed():
    d = WORK / "removed"
    shutil.copytree(BASE, d)
    shutil.rmtree(d / "jackknife")  # an estimator
    for e in estimators_of(d)[1:]:  # a profile of every estimator but rrt
        (d / e / "spike_T25.csv").unlink()
    (d / "cos_T25.csv").unlink()  # planes of figure 2 and of figure 4
    (d / "delta" / "bump_T05.csv").unlink()
    out = WORK / "out-removed"
    status, err = compose(d, out, "--figures", "2")
    assert status == 0, (status, err)
    assert err.count("\n") == 1 and "missing" in err and "cos_T25.csv" in err, err
    with open(out / "figure2.json", encoding="utf-8") as f:
        assert json.load(f)["missing"] == ["cos_T25.csv"]
    # Figure 4's estimators and table from what is left, in this process, not drawn: the
    # set it is taken from is drawn whole above, and the drawing took most of this check.
    comp, _ = F.load_comparison(d)
    assert sorted(comp) == sorted(estimators_of(d)) and "jackknife" not in comp, sorted(comp)
    rows = compose_in_memory(comp, "removed", draw=False)
    assert {r["estimator"] for r in rows} == set(estimators_of(d)), rows
    assert not any(r["estimator"] == "delta" and r["profile"] == "bump" and r["T"] == 0.05
                   for r in rows)
    spike = [r["estimator"] for r in rows if r["profile"] == "spike" and r["T"] == 0.25]
    assert spike == ["rrt"], spike


def t_single_profile():
    d = WORK / "single-profile"
    for e in estimators_of(BASE):
        sub = d if e == "rrt" else d / e
        sub.mkdir(parents=True, exist_ok=True)
        for tag in testlib.TAGS:
            shutil.copy((BASE if e == "rrt" else BASE / e) / f"bump_{tag}.csv", sub)
    out = WORK / "out-single-profile"
    status, err = compose(d, out, "--figures", "1,3,4")
    assert status == 0 and "missing" in err, (status, err)
    rows = table(out)
    check_rows(rows, "single profile")
    assert {r["profile"] for r in rows} == {"bump"} and len(rows) == 2 * len(
        estimators_of(d)), len(rows)
    with open(out / "figure1.json", encoding="utf-8") as f:
        assert json.load(f)["rows"] == ["bump"]
    # figure 2 holds no bump: asked for alone, nothing can be drawn: exit 2 naming a plane
    status, err = compose(d, WORK / "out-single-2", "--figures", "2")
    assert status == 2 and "missing input" in err, (status, err)


def t_single_configuration():
    d = WORK / "single-configuration"
    for e in ("rrt", "delta", "unbiased-ray-marching"):
        sub = d if e == "rrt" else d / e
        sub.mkdir(parents=True, exist_ok=True)
        for tag, t in testlib.TAGS.items():
            testlib.render(TRACKLAB, "--estimator", e, "--profile", "const",
                           "--transmittance", t, "--size", "1x1", "--samples", 2,
                           "--csv", sub / f"const_{tag}.csv")
    out = WORK / "out-single-configuration"
    status, err = compose(d, out, "--figures", "1,3,4")
    assert status == 0, (status, err)
    rows = table(out)
    check_rows(rows, "single configuration")
    check_listed(rows, d)
    assert rows, "no row"


# ---- property: special values in every numeric column
def planes_of(data, profile):
    """{estimator: {(profile, tag): Render}} of one profile, every column read."""
    return {e: {(profile, tag): load((data if e == "rrt" else data / e) / f"{profile}_{tag}.csv")
                for tag in testlib.TAGS} for e in estimators_of(data)}


def poisoned(comp, column, values):
    """A copy of comp with the column (or the metadata seconds) set to values (cycled)
    in every plane that has it."""
    out = {}
    for e, planes in comp.items():
        out[e] = {}
        for key, r in planes.items():
            r2 = object.__new__(type(r))
            r2.__dict__.update(r.__dict__)
            r2.metadata = dict(r.metadata)
            r2._columns = dict(r._columns)
            if column == "seconds":
                r2.metadata["seconds"] = values[0]
            elif column in r2._columns:
                n = len(r2._columns[column])
                r2._columns[column] = np.resize(np.asarray(values, dtype=float), n)
            out[e][key] = r2
    return out


def compose_in_memory(comp, what, draw=True):
    models = {e: F.fit_time_model(list(comp[e].values())) for e in comp}
    rows = F.comparison_rows(comp, models)
    text = F.table_csv(rows)
    F.table_md(rows, models)
    check_rows(list(csvmod.DictReader(io.StringIO(text))), what)
    if draw:
        planes = {key: r for key, r in comp["rrt"].items()}
        with P.rc_context():
            for fig in (F.build_figure4("4", comp, "page", DPI)[0],
                        F.build_grid_figure(3, planes, "page", DPI)[0]):
                fig.savefig(io.BytesIO(), format="png", dpi=DPI)
    return rows


def t_special_values():
    """Every numeric column holding each special value (and one of each, cycled) through
    the table; the drawing (slow) with every column holding them at once, each column's
    cycle shifted so that cells mix them."""
    comp = planes_of(SETS[0], "bump")
    columns = sorted({c for planes in comp.values() for r in planes.values()
                      for c in r.columns} | {"seconds"})
    cases = [(name, [v]) for name, v in SPECIAL.items()]
    cases.append(("mixed", list(SPECIAL.values()) + [1.0]))
    failures, tried = [], 0

    def attempt(what, fn):
        nonlocal tried
        tried += 1
        try:
            fn()
        except Exception as e:  # report every case, not only the first
            failures.append(f"{what}: {type(e).__name__}: {e}")

    for column in columns:
        for name, values in cases:
            attempt(f"{column} = {name}", lambda: compose_in_memory(
                poisoned(comp, column, values), f"{column}={name}", draw=False))
    for name, values in cases:
        every = comp
        for k, column in enumerate(columns):
            every = poisoned(every, column, np.roll(values, k))
        attempt(f"every column = {name} (drawn)",
                lambda: compose_in_memory(every, f"all={name}"))
    assert not failures, f"{len(failures)} of {tried} cases failed: " + "; ".join(
        failures[:6])
    print(f"test_compose: {tried} special-value cases over {len(columns)} columns")


def t_zero_variance_is_exact():
    """A plane whose errors are exactly zero with the mean at T: exact, ranked first,
    efficiency inf, never divided by (the ZeroDivisionError of issue 19)."""
    comp = planes_of(SETS[0], "bump")
    exactly = poisoned(comp, "variance", [0.0])
    for planes in exactly.values():
        for r in planes.values():
            r._columns["mean"] = np.full(len(r._columns["mean"]), r.transmittance)
    rows = compose_in_memory(exactly, "exact")
    assert rows and all(r["exact_to_rounding"] and r["efficiency"] == math.inf and
                        r["relative_efficiency"] is None and r["time_efficiency"] is None
                        for r in rows), rows[:2]
    # the mean off T with a zero variance is a degenerate measurement, not exact
    off = poisoned(comp, "variance", [0.0])
    for planes in off.values():
        for r in planes.values():
            r._columns["mean"] = np.full(len(r._columns["mean"]), 0.5 * r.transmittance)
    assert not any(r["exact_to_rounding"] for r in compose_in_memory(off, "degenerate"))


checks.run("planes removed", t_planes_removed)
checks.run("a single profile", t_single_profile)
checks.run("a single configuration", t_single_configuration)
checks.run("special values in every numeric column", t_special_values)
checks.run("zero error: exact, not divided by", t_zero_variance_is_exact)
checks.finish(WORK)
