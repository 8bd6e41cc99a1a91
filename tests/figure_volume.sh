#!/usr/bin/env bash
# Figure 5 (python -m tracklab.volume_figure, what scripts/figures --volumes runs) on a tiny
# sweep of the cloud: the sweep's table, each estimator's image at the sweep's best row (its
# grid and control in the image's metadata), the figure and its manifest, --compose-only
# from what is there, and bad input (exit 2, one line, nothing left behind).
#   figure_volume.sh TRACKLAB PYTHON
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-}
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
if [ -z "$PYTHON" ] || [ ! -x "$PYTHON" ] ||
    ! "$PYTHON" -c "import numpy, matplotlib, pandas" 2>/dev/null; then
    skip "no project Python with numpy, matplotlib, pandas at '$PYTHON'"
fi
cd "$WORK" || exit 1
export PYTHONPATH="$ROOT/python"
figure() { "$PYTHON" -m tracklab.volume_figure "$@"; }
small=(--sweep-size 4x4 --size 6x5 --samples 1024 --majorant-grid 1,4 --control mean,none
    --estimators rrt,delta,ray-marching --dpi 40)

if figure --tracklab "$TRACKLAB" --out fig "${small[@]}" 2>stderr && [ ! -s stderr ]; then
    pass
else
    fail "volume_figure: $(cat stderr)"
fi
want="estimators.json figure5.json figure5.pdf figure5.png images sweep.csv sweep.md"
[ "$(ls fig | tr '\n' ' ')" = "$want " ] && pass || fail "fig holds: $(ls fig | tr '\n' ' ')"

# Each image is the sweep's best row of its estimator, rendered at --size; the manifest
# says so; the PNG has the manifest's size.
if "$PYTHON" - fig <<'EOF'; then pass; else fail "figure 5's images or manifest"; fi
import csv, json, struct, sys
from pathlib import Path
d = Path(sys.argv[1])
rows = list(csv.DictReader(l for l in open(d / "sweep.csv") if not l.startswith("#")))
best = {r["estimator"]: r for r in rows if r["best"] == "1"}
assert sorted(best) == ["delta", "ray-marching", "rrt"], sorted(best)
m = json.load(open(d / "figure5.json"))
assert m["figure"] == 5 and sorted(m["estimators"]) == sorted(best), m["estimators"]
for e, r in best.items():
    meta = dict(l[2:].rstrip("\n").split(": ", 1) for l in open(d / "images" / f"{e}.csv")
                if l.startswith("# ") and ": " in l)
    assert meta["estimator"] == e and (meta["width"], meta["height"]) == ("6", "5"), meta
    grid = int(r["majorant_grid"])
    assert f"majorant grid {grid}," in meta["image_choice"], (e, r, meta["image_choice"])
    if r["control"] != "-":
        assert meta["image_choice"].endswith(f"control {r['control']}"), meta["image_choice"]
    assert m["best"][e]["majorant_grid"] == grid and m["best"][e]["control"] == r["control"]
    assert set(m["efficiency_by_grid"][e]) == {"1", "4"}  # every estimator runs on segments
with open(d / "figure5.png", "rb") as f:
    head = f.read(24)
assert list(struct.unpack(">II", head[16:24])) == m["image_size_px"], m["image_size_px"]
assert (d / "figure5.pdf").read_bytes()[:5] == b"%PDF-"
EOF

# --compose-only draws the same figure from what is there (and the README's preview).
cp fig/figure5.json before.json
if figure --out fig --compose-only --dpi 40 --preview preview.png 2>stderr &&
    cmp -s fig/figure5.json before.json && [ "$(head -c 4 preview.png | tail -c 3)" = PNG ]; then
    pass
else
    fail "--compose-only: $(cat stderr); manifest $(diff before.json fig/figure5.json | head -3)"
fi

# expect_error STATUS PART ARGS...: one stderr line with PART, the status, no directory new.
expect_error() {
    local status=$1 part=$2
    shift 2
    figure "$@" 2>stderr >/dev/null
    local got=$?
    if [ "$got" -eq "$status" ] && [ "$(wc -l <stderr)" -eq 1 ] && grep -qF -- "$part" stderr &&
        [ ! -e bad ]; then
        pass
    else
        fail "volume_figure $*: status $got, want $status with '$part'; $(cat stderr);" \
            "$(ls -d bad 2>/dev/null)"
    fi
}
expect_error 2 "sweep.csv is missing" --out bad --compose-only
expect_error 2 "--majorant-grid" --tracklab "$TRACKLAB" --out bad "${small[@]}" --majorant-grid 0
expect_error 2 "cannot run it" --tracklab "$WORK/no-such-binary" --out bad "${small[@]}"
expect_error 2 "--tracklab BIN is needed" --out bad
expect_error 2 "give a .png file" --out bad --compose-only --preview p.jpg
finish
