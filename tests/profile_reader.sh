#!/usr/bin/env bash
# Every malformed profile file is rejected with exit status 2, one line naming the file
# (and line) and the problem, and no output.
. "$(dirname "$0")/lib.sh"

case_file() { # NAME CONTENT: writes a profile into the work area, prints its path
    printf '%b' "$2" >"$WORK/$1"
    echo "$WORK/$1"
}
render() { echo render --profile "$1" --size 4x4 --samples 64 --csv out.csv --exr out.exr; }

expect_status 2 "cannot read profile" -- $(render "$WORK/absent.csv")
expect_status 2 "empty file" -- $(render "$(case_file empty.csv '')")
expect_status 2 "header 'z,mu', got 'z,sigma'" -- $(render "$(case_file header.csv 'z,sigma\n0,1\n1,1\n')")
expect_status 2 "no_header.csv:1: the first line must be the header" -- $(render "$(case_file no_header.csv '0,1\n1,1\n')")
expect_status 2 "one.csv: needs at least two knots" -- $(render "$(case_file one.csv 'z,mu\n0,1\n')")
expect_status 2 "fields.csv:2: expected two numbers" -- $(render "$(case_file fields.csv 'z,mu\n0,1,2\n1,1\n')")
expect_status 2 "fields2.csv:3: expected two numbers" -- $(render "$(case_file fields2.csv 'z,mu\n0,1\n1\n')")
expect_status 2 "text.csv:3: mu 'abc' is not a number" -- $(render "$(case_file text.csv 'z,mu\n0,1\n0.5,abc\n1,1\n')")
expect_status 2 "negative.csv:3: mu = -1 must be >= 0" -- $(render "$(case_file negative.csv 'z,mu\n0,1\n0.5,-1\n1,1\n')")
expect_status 2 "infinite.csv:3: mu 'inf' is not finite" -- $(render "$(case_file infinite.csv 'z,mu\n0,1\n0.5,inf\n1,1\n')")
expect_status 2 "nan.csv:3: mu 'nan' is not finite" -- $(render "$(case_file nan.csv 'z,mu\n0,1\n0.5,nan\n1,1\n')")
expect_status 2 "huge.csv:3: mu '1e999' is beyond the double range" -- $(render "$(case_file huge.csv 'z,mu\n0,1\n0.5,1e999\n1,1\n')")
expect_status 2 "nul.csv: contains a NUL byte, so it is not a text file" -- $(render "$(case_file nul.csv 'z,mu\n0,1\0\n1,1\n')")
# Bytes that are not printable are quoted, never echoed raw (no terminal escapes get out).
expect_status 2 "binary.csv:1: the first line must be the header 'z,mu', got '\\x1b[31mred\\xff'" -- $(render "$(case_file binary.csv '\033[31mred\377\n0,1\n')")
expect_status 2 "order.csv:4: z = 0.4 does not increase" -- $(render "$(case_file order.csv 'z,mu\n0,1\n0.5,1\n0.4,1\n1,1\n')")
expect_status 2 "repeat.csv: a jump (two knots at one z) at z = 0: jumps must lie inside (0, 1)" -- $(render "$(case_file repeat.csv 'z,mu\n0,1\n0,2\n1,1\n')")
expect_status 2 "end.csv: a jump (two knots at one z) at z = 1" -- $(render "$(case_file end.csv 'z,mu\n0,1\n1,1\n1,2\n')")
expect_status 2 "thrice.csv:5: z = 0.5 comes a third time (a jump is two knots at one z)" -- $(render "$(case_file thrice.csv 'z,mu\n0,1\n0.5,1\n0.5,2\n0.5,3\n1,1\n')")
expect_status 2 "range.csv:3: z = 1.5 lies outside [0, 1]" -- $(render "$(case_file range.csv 'z,mu\n0,1\n1.5,1\n')")
expect_status 2 "start.csv: knots must run from z = 0 to z = 1, found 0.1 to 1" -- $(render "$(case_file start.csv 'z,mu\n0.1,1\n1,1\n')")
expect_status 2 "end.csv: knots must run from z = 0 to z = 1, found 0 to 0.9" -- $(render "$(case_file end.csv 'z,mu\n0,1\n0.9,1\n')")
expect_status 2 "zero optical depth" -- $(render "$(case_file zero.csv 'z,mu\n0,0\n1,0\n')")
expect_status 2 "mu_max = 0" -- $(render "$(case_file zero2.csv 'z,mu\n0,0\n1,0\n')") --transmittance none
expect_status 2 "is a directory, not a regular file" -- $(render "$WORK")
mkfifo "$WORK/fifo.csv"
expect_status 2 "fifo.csv: it is a special file, not a regular file" -- $(render "$WORK/fifo.csv")
expect_status 2 "/dev/zero: it is a special file" -- $(render /dev/zero)

# Accepted: a UTF-8 byte order mark, comments, blank lines, CRLF line ends, spaces around
# values, a denormal value (read as itself).
good=$(case_file good.csv '\357\273\277# a tent\nz,mu\r\n\n0, 1\r\n0.5 ,3\n0.75,4e-310\n1,1\n')
dir="$WORK/good" && mkdir -p "$dir"
if (cd "$dir" && "$TRACKLAB" render --profile "$good" --transmittance none --size 4x4 \
    --samples 64 --quiet --csv out.csv) && [ -s "$dir/out.csv" ]; then
    pass
else
    fail "a valid profile with comments, blank lines and CRLF was rejected"
fi
finish
