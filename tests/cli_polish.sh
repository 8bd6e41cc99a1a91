#!/usr/bin/env bash
# The command line's manners: help for every command (tracklab help COMMAND, COMMAND --help),
# "did you mean" for near misses, -q / -v / -V, a closing line naming what was written,
# --json - on stdout, the man page, and listings that match what the program writes:
#   cli_polish.sh TRACKLAB
. "$(dirname "$0")/lib.sh"
source_dir=$(cd "$(dirname "$0")/.." && pwd)

# Every command listed by 'tracklab help' has a help page, the same both ways.
commands=$("$TRACKLAB" help | awk '/^commands:/ { on = 1; next } on && NF == 0 { on = 0 } on { print $1 }')
[ "$(echo "$commands" | wc -w)" -ge 9 ] && pass || fail "tracklab help lists: $commands"
for c in $commands; do
    if "$TRACKLAB" help "$c" >"$WORK/a" 2>&1 && "$TRACKLAB" "$c" --help >"$WORK/b" 2>&1 &&
        cmp -s "$WORK/a" "$WORK/b" && grep -q "^usage: tracklab $c" "$WORK/a"; then
        pass
    else
        fail "help for $c: $(head -3 "$WORK/a")"
    fi
done

# Near misses are named.
expect_status 2 "did you mean 'render'" -- rendr --profile bump
expect_status 2 "did you mean '--profile'" -- render --profil bump
expect_status 2 "did you mean 'rrt'" -- render --estimator rtt --profile bump
expect_status 2 "did you mean 'bump'" -- render --profile bmp
expect_status 2 "did you mean 'weighted-delta'" -- render --estimator weighted_delta --profile bump

# -V and --version print the version CMake configured.
version=$("$TRACKLAB" -V)
[ "$version" = "$("$TRACKLAB" --version)" ] && [[ $version =~ ^tracklab\ [0-9]+\.[0-9]+\.[0-9]+ ]] &&
    pass || fail "version: '$version'"

# Default: a closing line naming the files; -q: nothing; -v: the kernels and the rounds.
cd "$WORK" || exit 1
"$TRACKLAB" render --profile bump --size 8x8 --samples 2048 --csv a.csv --exr a.exr 2>"$WORK/err"
tail -n 1 "$WORK/err" | grep -q "wrote a.csv, a.exr$" && pass || fail "closing line: $(tail -n 1 "$WORK/err")"
"$TRACKLAB" render -q --profile bump --size 8x8 --samples 2048 --csv a.csv 2>"$WORK/err"
[ ! -s "$WORK/err" ] && pass || fail "-q printed: $(cat "$WORK/err")"
"$TRACKLAB" render -v --profile bump --size 8x8 --samples 4096 --batch 1 --csv a.csv 2>"$WORK/err"
if grep -q "kernel for 64 configurations: rrt" "$WORK/err" &&
    [ "$(grep -c "^tracklab: round [0-9]*: samples" "$WORK/err")" -eq 4 ] &&
    grep -q "^tracklab: time: .* s in all; kernels .* s, outside them .* s (.*%): medium .* s, devices .* s, closed forms .* s, planning .* s, kernel builds .* s, writing .* s, the rest .* s$" "$WORK/err"; then
    pass
else
    fail "-v printed: $(cat "$WORK/err")"
fi

# --json - is the summary on stdout (and nothing else there).
"$TRACKLAB" render -q --profile bump --size 8x8 --samples 2048 --json - >"$WORK/summary.json"
if python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))
assert s["configurations"] == 64 and s["samples"] == 64 * 2048, s
assert s["metadata"]["estimator"] == "rrt" and s["outputs"] == ["-"], s' "$WORK/summary.json"; then
    pass
else
    fail "--json -: $(head -c 300 "$WORK/summary.json")"
fi
expect_status 2 "the same file" -- render --profile bump --size 8x8 --csv - --json -

# --dry-run: the plan on stdout after every check, and nothing written.
"$TRACKLAB" render --profile spike --transmittance 0.05 --size 16x8 --tile 2:6,0:8 \
    --csv plan.csv --png plan --dry-run >"$WORK/plan.json" 2>"$WORK/err"
if python3 -c 'import json, sys
p = json.load(open(sys.argv[1]))
assert (p["width"], p["height"], p["configurations"], p["tile"]) == (16, 8, 32, [2, 6, 0, 8]), p
assert p["outputs"] == ["plan.csv", "plan.mean.png", "plan.log10_variance.png"], p
assert p["expected_lookups"] > 0 and p["devices"], p' "$WORK/plan.json" && [ ! -e plan.csv ] &&
    [ ! -s "$WORK/err" ]; then
    pass
else
    fail "--dry-run: $(cat "$WORK/plan.json" "$WORK/err")"
fi
expect_status 2 "needs LO < HI" -- render --profile bump --mu-c 1:1 --csv x.csv --dry-run
expect_status 2 "takes no arguments" -- version extra

# 'tracklab columns' lists every column a render writes, in order (a plane run: not those
# of image runs, nor those of image runs on majorant segments).
"$TRACKLAB" render -q --estimator rrt --profile bump --size 4x4 --samples 1024 --csv all.csv
listed=$("$TRACKLAB" columns | awk 'NR > 1 && /^[^ ]/ && !/image runs/ { print $1 }' |
    sed 's/^y_param$/mu_c/; s/^x_param$/mubar/')
written=$(csv_rows all.csv | head -n 1 | tr , '\n')
[ "$listed" = "$written" ] && pass || fail "columns: listed $(echo $listed), written $(echo $written)"
# An image run on majorant segments writes them all.
"$TRACKLAB" render -q --volume cloud --size 2x2 --samples 1024 --majorant-grid 2 --csv image.csv
listed=$("$TRACKLAB" columns | awk 'NR > 1 && /^[^ ]/ { print $1 }' | sed 's/^y_param$/mu_c/; s/^x_param$/mubar/')
written=$(csv_rows image.csv | head -n 1 | tr , '\n')
[ "$listed" = "$written" ] && pass || fail "image columns: listed $(echo $listed), written $(echo $written)"

# The README's column table is the program's.
readme_columns=$(awk '/^\| CSV column \|/ { on = 1; next } on && !/^\|/ { on = 0 }
    on && /^\| `/ { split($0, f, "`"); print f[2] }' "$source_dir/README.md")
program_columns=$("$TRACKLAB" columns | awk 'NR > 1 && /^[^ ]/ { print $1 }')
[ -n "$program_columns" ] && [ "$readme_columns" = "$program_columns" ] && pass ||
    fail "README columns: $(echo $readme_columns) vs the program's $(echo $program_columns)"

# 'tracklab estimators' names every estimator of kernels/estimators/list.h.
list=$source_dir/kernels/estimators/list.h
want=$(sed -n 's/^TL_ESTIMATOR([0-9]*, *\([a-z_]*\)).*/\1/p' "$list" | tr _ - | sort)
got=$("$TRACKLAB" estimators | awk '/^[^ ]/ { print $1 }' | sort)
[ -n "$want" ] && [ "$want" = "$got" ] && pass || fail "estimators: want $(echo $want), got $(echo $got)"
# The README's table of estimators (not the bench's, which also starts with 'estimator').
readme_estimators=$(awk '/^\| estimator \| plane/ { on = 1; next } on && !/^\|/ { on = 0 }
    on && /^\| `/ { split($0, f, "`"); print f[2] }' "$source_dir/README.md" | sort)
[ "$readme_estimators" = "$got" ] && pass || fail "README estimators: $(echo $readme_estimators)"

# The man page: every command and every render option, and valid roff where man is here.
"$TRACKLAB" help --man >"$WORK/tracklab.1"
head -n 1 "$WORK/tracklab.1" | grep -q '^\.TH TRACKLAB 1' && pass || fail "man page header"
missing=""
for c in $commands; do grep -q "^\.B $c" "$WORK/tracklab.1" || missing="$missing $c"; done
for o in $("$TRACKLAB" help render | grep -o -- '--[a-z][a-z-]*' | sort -u); do
    grep -qF -- "${o//-/\\-}" "$WORK/tracklab.1" || missing="$missing $o"
done
[ -z "$missing" ] && pass || fail "the man page lacks:$missing"
if command -v man >/dev/null && command -v groff >/dev/null; then
    warnings=$(MANWIDTH=80 man --warnings -l "$WORK/tracklab.1" 2>&1 >/dev/null)
    [ -z "$warnings" ] && pass || fail "man warns: $warnings"
fi
finish
