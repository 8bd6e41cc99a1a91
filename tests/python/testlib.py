"""Shared helpers of the Python package's tests (tests/python/test_*.py):

    PYTHON tests/python/test_NAME.py TRACKLAB

Each test prints "N passed, M failed" and exits 1 on a failure, 77 (skipped, with the
reason) where the Python lacks the packages. The package under test is the repository's
python/tracklab (put first on sys.path), not an installed copy.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PACKAGE_DIR = ROOT / "python"
PROFILES = ("const", "ramp_up", "ramp_down", "step", "bump", "spike", "hole", "cos",
            "expfall")
TAGS = {"T25": 0.25, "T05": 0.05}
SKIP = 77


def estimators(tracklab):
    """{name: {"one_row": bool, "biased": bool}} of the program's estimators, from
    `tracklab estimators` (the program's list is the one source: no copy here)."""
    p = run([tracklab, "estimators"])
    if p.returncode != 0:
        raise RuntimeError(f"tracklab estimators: {p.stderr.strip()}")
    out = {}
    for line in p.stdout.splitlines():
        if line and not line[0].isspace():
            out[line.split()[0]] = {"one_row": " x 1 row" in line,
                                    "biased": "; biased;" in line}
    return out


def require(*modules):
    """Exit 77 with the reason unless every module imports; under CI (CI set), where
    scripts/test has installed them, exit 1: a skip there would hide a broken set-up."""
    missing = []
    for m in modules:
        try:
            __import__(m)
        except ImportError:
            missing.append(m)
    if missing:
        print(f"{Path(sys.argv[0]).stem}: skipped: {sys.executable} lacks "
              f"{', '.join(missing)} (scripts/requirements.txt)")
        sys.exit(1 if os.environ.get("CI") else SKIP)


def setup():
    """(tracklab binary, work directory) from argv; the package on sys.path."""
    if len(sys.argv) < 2:
        print(f"usage: PYTHON {sys.argv[0]} TRACKLAB", file=sys.stderr)
        sys.exit(2)
    sys.path.insert(0, str(PACKAGE_DIR))
    os.environ["PYTHONPATH"] = str(PACKAGE_DIR) + (
        os.pathsep + os.environ["PYTHONPATH"] if os.environ.get("PYTHONPATH") else "")
    os.environ.setdefault("POCL_CACHE_DIR", tempfile.mkdtemp(prefix="tracklab-pocl-"))
    Path(os.environ["POCL_CACHE_DIR"]).mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="tracklab-pytest-"))
    return os.path.abspath(sys.argv[1]), work


class Checks:
    """pass/fail counting with the suite's closing line."""

    def __init__(self, name):
        self.name = name
        self.passed = 0
        self.failed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print(f"FAIL: {what}", file=sys.stderr)
        return ok

    def run(self, what, fn):
        """fn() raising AssertionError (or anything) counts as a failure; prints its time,
        so that a check grown beyond what it needs is seen."""
        start = time.monotonic()
        try:
            fn()
        except Exception as e:  # report, go on with the next check
            import traceback
            self.check(False, f"{what}: {type(e).__name__}: {e}\n"
                       + "".join(traceback.format_exc().splitlines(True)[-4:]))
        else:
            self.check(True, what)
        print(f"{self.name}: {what}: {time.monotonic() - start:.1f} s")

    def finish(self, work=None):
        if work is not None:
            shutil.rmtree(work, ignore_errors=True)
        if not self.passed and not self.failed:
            self.check(False, "nothing was checked")  # never a vacuous pass
        print(f"{self.passed} passed, {self.failed} failed")
        sys.exit(1 if self.failed else 0)


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)


def python_module(module, *args):
    """`python -m MODULE ARGS` run in this process, as a CompletedProcess (status, stdout,
    stderr): every command of the package is main(argv) under _plotting.run_cli, which
    gives its exit status, so a call saves starting Python and importing matplotlib
    (seconds each, most of a small plot's time). A crash raises here, a failed check."""
    import contextlib
    import importlib
    import io
    plotting = importlib.import_module("tracklab._plotting")
    command = importlib.import_module(module)
    argv = [str(a) for a in args]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            status = plotting.run_cli(command.PROGRAM, command.main, argv)
        except SystemExit as e:  # --help
            status = e.code if isinstance(e.code, int) else int(e.code is not None)
    return subprocess.CompletedProcess([sys.executable, "-m", module, *argv], status,
                                       out.getvalue(), err.getvalue())


def render(tracklab, *args):
    p = run([tracklab, "render", "--quiet", *args])
    if p.returncode != 0:
        raise RuntimeError(f"tracklab render {' '.join(map(str, args))}: {p.stderr.strip()}")
    return p


def make_figure_set(tracklab, out, size="16x12", samples=1024, estimators=True):
    """A figure set in out/ from `tracklab figure --out DIR --plots no` (with --estimators
    all); where the figure command cannot render the other estimators at this size, their
    planes come from `tracklab render` (one-row estimators at Wx1). Returns how."""
    out = Path(out)
    base = [tracklab, "figure", "--out", out, "--size", size, "--samples", samples,
            "--quiet", "--plots", "no"]
    if estimators:
        p = run(base + ["--estimators", "all"])
        if p.returncode == 0 and (out / "jackknife" / "bump_T25.csv").is_file():
            return "tracklab figure --estimators all"
        shutil.rmtree(out, ignore_errors=True)
        said = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else str(p.returncode)
    p = run(base)
    if p.returncode != 0:
        raise RuntimeError(f"tracklab figure failed: {p.stderr.strip()}")
    if not estimators:
        return "tracklab figure"
    width = size.split("x")[0]
    known = estimators(tracklab)
    for e in (e for e in known if e != "rrt"):
        d = out / e
        d.mkdir(parents=True, exist_ok=True)
        for name in PROFILES:
            for tag, t in TAGS.items():
                render(tracklab, "--estimator", e, "--profile", name, "--transmittance", t,
                       "--size", f"{width}x1" if known[e]["one_row"] else size,
                       "--samples", samples, "--csv", d / f"{name}_{tag}.csv")
    return f"tracklab figure + tracklab render per estimator (figure --estimators all: {said})"
