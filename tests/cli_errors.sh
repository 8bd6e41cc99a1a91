#!/usr/bin/env bash
# Bad options: exit status 2, a one-line message naming the problem, and no output files.
. "$(dirname "$0")/lib.sh"

r="render --profile bump --size 4x4 --samples 64 --csv out.csv --exr out.exr"
expect_status 2 "unknown command 'rendr': did you mean 'render'?" -- rendr
expect_status 2 "unknown option '--bogus'" -- $r --bogus
expect_status 2 "did you mean '--samples'?" -- $r --sampels 8
expect_status 2 "--exr is not an option of 'tracklab bench'" -- bench --exr x.exr
expect_status 2 "render needs --profile" -- render --csv out.csv
expect_status 2 "unknown profile 'bumpy'" -- render --profile bumpy --csv out.csv
expect_status 2 "render writes nothing without" -- render --profile bump
expect_status 2 "--transmittance 1 must lie strictly between 0 and 1" -- $r --transmittance 1
expect_status 2 "--transmittance 0 must lie" -- $r --transmittance 0
expect_status 2 "'abc' is not a number" -- $r --transmittance abc
expect_status 2 "the built-in 'bump' needs a transmittance" -- $r --transmittance none
expect_status 2 "--mubar is an axis of rrt" -- $r --mubar 3
expect_status 2 "--mubar '2:1' needs LO < HI" -- $r --mubar 2:1
expect_status 2 "'a' is not a number" -- $r --mubar a:1
expect_status 2 "rrt's mubar must be above 0" -- $r --mubar=-4:1
expect_status 2 "'nan' is not a finite double" -- $r --mu-c nan:1
expect_status 2 "rrt's mu_c must be -700 to 700" -- $r --mu-c=-2000:1
expect_status 2 "--size '0x4' must be a whole number from 1" -- $r --size 0x4
expect_status 2 "--size '4x' must be WIDTHxHEIGHT" -- $r --size 4x
expect_status 2 "--size '4by4' must be WIDTHxHEIGHT" -- $r --size 4by4
expect_status 2 "--samples '1' must be a whole number from 2" -- $r --samples 1
expect_status 2 "--samples '-5' must be a whole number" -- $r --samples -5
expect_status 2 "--seed '4294967296' must be a whole number" -- $r --seed 4294967296
expect_status 2 "--samples needs a value" -- render --profile bump --csv out.csv --samples
expect_status 2 "no OpenCL device matches --device 'no-such-device'" -- $r --device no-such-device
expect_status 2 "no OpenCL device matches --device '99'" -- $r --device 99
expect_status 2 "--device needs an index or part of a device name" -- $r --device ""
expect_status 2 "directory does not exist" -- $r --csv missing/dir/out.csv
expect_status 2 "is a directory" -- $r --csv .
expect_status 2 "figure needs --out DIR" -- figure
expect_status 2 "unexpected argument 'extra'" -- devices extra
expect_status 2 "--repeat '0' must be a whole number" -- bench --repeat 0
expect_status 2 "--batch is not an option of 'tracklab bench'" -- bench --batch 2
# A value that looks like an option is an option, unless given with '='.
expect_status 2 "--csv needs a value FILE.csv|- but got the option '--exr'" -- $r --csv --exr x.exr
# A 100-digit number is a number too long, not a malformed range.
hundred=$(printf '1%.0s' $(seq 100))
expect_status 2 "rrt's mubar must be above 0 to 1e+15" -- $r --mubar "0:$hundred"

# The estimators: an unknown name lists the valid ones, a parameter an estimator does not
# take and one out of its range name the estimator.
expect_status 2 "unknown estimator 'rtt' (did you mean 'rrt'?): use one of rrt, delta" -- $r --estimator rtt
expect_status 2 "delta takes no --mu-c: its parameters are --mubar" -- $r --estimator delta --mu-c 0:1 --size 4x1
expect_status 2 "ray-marching takes no --mubar" -- $r --estimator ray-marching --mubar 0:1
expect_status 2 "ray-marching's steps must be 1 to 1e+06" -- $r --estimator ray-marching --steps 0:4 --size 5x1
expect_status 2 "--steps 1.5:4 must be whole numbers" -- $r --estimator ray-marching --steps 1.5:4 --size 3x1
expect_status 2 "delta has one axis, so its plane has one row" -- $r --estimator delta
expect_status 2 "--cmf-threshold 1.5: power-series's cmf_threshold must be above 0 to" -- $r --estimator power-series --cmf-threshold 1.5
expect_status 2 "--sampling 'poisson': delta supports tracking" -- $r --estimator delta --size 4x1 --sampling poisson
expect_status 2 "--precision 'half' must be one of auto, float, double" -- $r --precision half
expect_status 2 "--lanes '3' must be 1, 4, 8, 16 or auto" -- $r --lanes 3
expect_status 2 "--accumulate 'single' must be one of double, float-float, auto" -- $r --accumulate single

# Messages print numbers so that they show what is wrong: %g would say "found 0 to 1",
# "999999:1e+06" and "optical depth inf".
printf 'z,mu\n0,1\n0.99999999999999989,1\n' >"$WORK/short.csv"
expect_status 2 "knots must run from z = 0 to z = 1, found 0 to 0.9999999999999999" -- \
    $r --profile "$WORK/short.csv"
expect_status 2 "--steps 999999:1000001 puts pixel centres at 999999 to 1000001, but ray-marching's steps must be 1 to 1e+06" -- \
    $r --estimator ray-marching --steps 999999:1000001 --size 3x1
printf 'z,mu\n0,1e-310\n1,1e-310\n' >"$WORK/subnormal.csv"
expect_status 2 "has optical depth 1e-310, too small to scale to transmittance 0.25" -- \
    $r --profile "$WORK/subnormal.csv"
# Names that cannot go verbatim into the metadata (JSON, CSV comments, EXR, .tlp).
cp "$WORK/short.csv" "$WORK/"$'latin1-\xe9.csv'
expect_status 2 "--profile $WORK/latin1-\xe9.csv: the name is not UTF-8 text" -- \
    $r --profile "$WORK/"$'latin1-\xe9.csv'
expect_status 2 "--json a\x0ab.json: the name is not UTF-8 text" -- $r --json $'a\nb.json'
# (UTF-8 names pass that check: this one fails only later, as two outputs on one file.)
expect_status 2 "--exr caf\xc3\xa9.dat writes to the same file as another output" -- \
    $r --csv $'caf\xc3\xa9.dat' --exr $'caf\xc3\xa9.dat'
# '-' is standard output, which cannot take two PNG files.
expect_status 2 "--png -: the maps are two PNG files, which cannot go to standard output" -- $r --png -
mkfifo "$WORK/previews.fifo"
expect_status 2 "--png $WORK/previews.fifo: the maps are two PNG files, which cannot go to" -- \
    $r --png "$WORK/previews.fifo"
if [ -z "$(find "$WORK" -name 'previews.fifo.*')" ]; then pass; else fail "--png FIFO wrote $(find "$WORK" -name 'previews.fifo.*')"; fi
# plot checks its output as render does, before any plotting (so without Python), and
# creates no directory.
"$TRACKLAB" render --quiet --profile bump --size 4x3 --samples 64 --csv "$WORK/plotted.csv"
expect_status 2 "--out missing/x.png: directory does not exist; create it first" -- \
    plot "$WORK/plotted.csv" --out missing/x.png
expect_status 2 "plot --out dir: give a file name ending in .png or .pdf" -- plot "$WORK/plotted.csv" --out dir
expect_status 2 "plot --out $WORK/plotted.csv: give a file name ending in .png or .pdf" -- plot "$WORK/plotted.csv" --out "$WORK/plotted.csv"
ln -s plotted.csv "$WORK/plotted.png"
expect_status 2 "--out $WORK/plotted.png is the same file as the input plot $WORK/plotted.csv" -- \
    plot "$WORK/plotted.csv" --out "$WORK/plotted.png"

# A kernel that does not build (a test hook breaks it): exit 1, the device named, its build
# log on stderr, and no output file.
mkdir -p "$WORK/broken"
(cd "$WORK/broken" && TRACKLAB_TEST_BROKEN_KERNEL=1 "$TRACKLAB" render --profile bump \
    --size 4x4 --samples 64 --csv out.csv 2>"$WORK/broken.err")
status=$?
if [ "$status" -eq 1 ] && grep -q "OpenCL build log of device \[" "$WORK/broken.err" &&
    grep -q "a broken kernel, as the test hook" "$WORK/broken.err" &&
    grep -q "the kernel failed to build on device \[" "$WORK/broken.err" &&
    [ -z "$(ls -A "$WORK/broken")" ]; then
    pass
else
    fail "broken kernel: status $status, files $(ls -A "$WORK/broken"), stderr $(head -c 600 "$WORK/broken.err")"
fi
finish
