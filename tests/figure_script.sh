#!/usr/bin/env bash
# scripts/plot_figures.py draws figures 1-3 from a plane set the real program renders:
#   figure_script.sh TRACKLAB_BINARY PYTHON
# PYTHON is the project's virtual environment (.venv/bin/python, with numpy and matplotlib);
# without it the test is skipped (exit 77). Checks: PNG, PDF and manifest of every figure,
# PNG size = manifest, the manifest's rows and panels, no temporary files left, --figures,
# --preview, and that a missing or malformed input exits 2 with one line on stderr and
# writes nothing.
. "$(dirname "$0")/lib.sh"
PYTHON=${1:-}
SCRIPT="$(cd "$(dirname "$0")/.." && pwd)/scripts/plot_figures.py"

if [ -z "$PYTHON" ] || [ ! -x "$PYTHON" ]; then
    echo "figure_script: skipped: no executable Python given ('$PYTHON'); create the" \
        "project's .venv (scripts/lib.sh, python_env) to run it"
    exit 77
fi
if ! "$PYTHON" -c "import numpy, matplotlib" 2>/dev/null; then
    echo "figure_script: skipped: $PYTHON lacks numpy or matplotlib" \
        "(scripts/requirements.txt)"
    exit 77
fi

FIG1_ROWS="const ramp_up ramp_down step bump"
FIG2_ROWS="spike hole cos expfall"
FIG3_ROWS="$FIG1_ROWS $FIG2_ROWS"
DPI=50
PREVIEW_DPI=$("$PYTHON" -c "import sys; sys.path.insert(0, sys.argv[1]); import plot_figures
print(plot_figures.PREVIEW_DPI)" "$(dirname "$SCRIPT")")
PREVIEW_LIMIT=400000

# check.py STEM ROWS PANELS [DPI]: STEM.png, .pdf and .json agree; prints what is wrong.
cat >"$WORK/check.py" <<'EOF'
import json, struct, sys

def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        raise SystemExit(f"{path} is not a PNG")
    return list(struct.unpack(">II", head[16:24]))

stem, rows, panels = sys.argv[1], sys.argv[2].split(), int(sys.argv[3])
problems = []
with open(stem + ".json", encoding="utf-8") as f:
    m = json.load(f)
if png_size(stem + ".png") != m["image_size_px"]:
    problems.append(f"PNG is {png_size(stem + '.png')}, manifest says {m['image_size_px']}")
with open(stem + ".pdf", "rb") as f:
    if f.read(5) != b"%PDF-":
        problems.append("the PDF does not start with %PDF-")
if m["rows"] != rows:
    problems.append(f"rows {m['rows']}, want {rows}")
if len(m["panels"]) != panels or not all(isinstance(t, str) and t for t in m["panels"]):
    problems.append(f"panels {m['panels']}, want {panels} titles")
lo, hi = m["colour_ranges"]["log10_variance"]
if not lo < hi:
    problems.append(f"log10 variance range {lo} to {hi}")
if len(sys.argv) > 4 and m["dpi"] != float(sys.argv[4]):
    problems.append(f"dpi {m['dpi']}, want {sys.argv[4]}")
if problems:
    raise SystemExit("; ".join(problems))
EOF

# check_figure DIR N ROWS PANELS: one figure's files exist and agree with its manifest.
check_figure() {
    local stem="$1/figure$2"
    if "$PYTHON" "$WORK/check.py" "$stem" "$3" "$4" "$DPI" 2>"$WORK/check.err"; then
        pass
    else
        fail "figure $2: $(cat "$WORK/check.err")"
    fi
}

# expect_files DIR NAME...: DIR holds exactly these files (no temporaries left behind).
expect_files() {
    local dir=$1 got want
    shift
    got=$(ls -A "$dir" 2>/dev/null | sort | tr '\n' ' ')
    want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
    if [ "$got" = "$want" ]; then
        pass
    else
        fail "$dir holds '$got', want '$want'"
    fi
}

# expect_input_error DATA PART: the script exits 2 with one stderr line naming PART and
# writes neither the output directory nor the preview.
expect_input_error() {
    local data=$1 part=$2 out="$WORK/error-out"
    rm -rf "$out" "$WORK/error-preview.png"
    "$PYTHON" "$SCRIPT" --data "$data" --out "$out" --preview "$WORK/error-preview.png" \
        >"$WORK/stdout" 2>"$WORK/stderr"
    local status=$? lines
    lines=$(wc -l <"$WORK/stderr")
    if [ "$status" -ne 2 ]; then
        fail "$data: exit status $status, want 2; stderr: $(cat "$WORK/stderr")"
    elif [ "$lines" -ne 1 ] || ! grep -qF -- "$part" "$WORK/stderr"; then
        fail "$data: want one stderr line naming '$part', got: $(cat "$WORK/stderr")"
    elif [ -e "$out" ] || [ -e "$WORK/error-preview.png" ]; then
        fail "$data: outputs were written despite the input error"
    else
        pass
    fi
}

# The plane set, rendered by the real program (small and fast).
if "$TRACKLAB" figure --out "$WORK/data" --size 16x12 --samples 256 --quiet \
    >"$WORK/render.log" 2>&1; then
    pass
else
    fail "tracklab figure failed: $(tail -n 5 "$WORK/render.log")"
    finish
    exit 1
fi

# All three figures and the README preview.
if "$PYTHON" "$SCRIPT" --data "$WORK/data" --out "$WORK/fig" --dpi "$DPI" \
    --preview "$WORK/preview/figure1.png" 2>"$WORK/stderr"; then
    if [ -s "$WORK/stderr" ]; then
        fail "plot_figures.py wrote to stderr: $(cat "$WORK/stderr")"
    else
        pass
    fi
else
    fail "plot_figures.py failed: $(cat "$WORK/stderr")"
fi
check_figure "$WORK/fig" 1 "$FIG1_ROWS" 6
check_figure "$WORK/fig" 2 "$FIG2_ROWS" 6
check_figure "$WORK/fig" 3 "$FIG3_ROWS" 8
expect_files "$WORK/fig" figure{1,2,3}.{png,pdf,json}
expect_files "$WORK/preview" figure1.png

# The preview is figure 1 at PREVIEW_DPI and small enough for the README.
if "$PYTHON" - "$WORK/preview/figure1.png" "$WORK/fig/figure1.json" "$PREVIEW_DPI" \
    "$PREVIEW_LIMIT" <<'EOF' 2>"$WORK/check.err"; then
import json, os, struct, sys
png, manifest, dpi, limit = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
with open(png, "rb") as f:
    head = f.read(24)
if head[:8] != b"\x89PNG\r\n\x1a\n":
    sys.exit("the preview is not a PNG")
size = struct.unpack(">II", head[16:24])
with open(manifest, encoding="utf-8") as f:
    m = json.load(f)
want = [s / m["dpi"] * dpi for s in m["image_size_px"]]
if any(abs(s - w) > 1 for s, w in zip(size, want)):
    sys.exit(f"preview is {list(size)} pixels, want about {want}")
if os.path.getsize(png) >= limit:
    sys.exit(f"preview has {os.path.getsize(png)} bytes, want below {limit}")
EOF
    pass
else
    fail "preview: $(cat "$WORK/check.err")"
fi

# --figures draws only what it names, and needs only that figure's inputs.
mkdir -p "$WORK/partial"
cp "$WORK"/data/*.csv "$WORK/partial/"
rm "$WORK/partial/bump_T05.csv"
if "$PYTHON" "$SCRIPT" --data "$WORK/partial" --out "$WORK/fig2" --dpi "$DPI" --figures 2 \
    2>"$WORK/stderr"; then
    pass
else
    fail "--figures 2 without bump (not in figure 2) failed: $(cat "$WORK/stderr")"
fi
expect_files "$WORK/fig2" figure2.{png,pdf,json}

# A missing input, and a malformed one, stop everything before anything is drawn.
expect_input_error "$WORK/partial" "bump_T05.csv"
mkdir -p "$WORK/broken"
cp "$WORK"/data/*.csv "$WORK/broken/"
head -n 5 "$WORK/data/cos_T25.csv" | cut -d, -f1-6 >"$WORK/broken/cos_T25.csv"
expect_input_error "$WORK/broken" "cos_T25.csv"

finish
