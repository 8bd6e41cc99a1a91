#!/usr/bin/env python3
"""The README's colour convention table says what python/tracklab/map_style.json defines
(the colour map, the colour of non-finite cells, and each overlay style's colour and
dashes in drawing order):

    python3 tests/readme_map_style.py README.md python/tracklab/map_style.json
"""

import json
import re
import sys

DASH_WORDS = {0: "solid", 2: "dashed", 4: "dash-dotted"}


def table_rows(readme):
    """The cells of each row of the table under '### Colour convention'."""
    section = readme.split("### Colour convention\n", 1)[1].split("\n#", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| ")]
    return [[c.strip() for c in row.strip("|").split("|")] for row in rows[1:]]  # no header


def expected_rows(style):
    rows = [["colour map", style["colour_map"], ""],
            ["a cell without a finite value", f"grey `{style['nonfinite']}`", ""]]
    for line in style["lines"]:
        dashes = ", ".join(f"{d:g}" for d in line["dashes"])
        rows.append([line["style"], f"`{line['colour']}`",
                     f"{DASH_WORDS[len(line['dashes'])]} {dashes}".strip()])
    return rows


def main(readme_path, style_path):
    with open(readme_path, encoding="utf-8") as f:
        rows = table_rows(f.read())
    with open(style_path, encoding="utf-8") as f:
        want = expected_rows(json.load(f))
    got = []
    for what, colour, line in rows:
        name = re.match(r"`([a-z_]+)`:", what)
        hex_colour = re.search(r"`#[0-9a-f]{6}`", colour)
        got.append([name.group(1) if name else what,
                    colour if not name or not hex_colour else hex_colour.group(0), line])
    failures = [f"README row {g} should be {w}" for g, w in zip(got, want) if g != w]
    if len(got) != len(want):
        failures.append(f"README has {len(got)} rows, map_style.json {len(want)}")
    for message in failures:
        print(f"FAIL: {message}", file=sys.stderr)
    print(f"{len(want) - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
