#!/usr/bin/env bash
# Bad options: exit status 2, a one-line message naming the problem, and no output files.
. "$(dirname "$0")/lib.sh"

r="render --profile bump --size 4x4 --samples 64 --csv out.csv --exr out.exr"
expect_status 2 "unknown command 'rendr'" -- rendr
expect_status 2 "unknown argument '--bogus'" -- $r --bogus
expect_status 2 "render needs --profile" -- render --csv out.csv
expect_status 2 "unknown profile 'bumpy'" -- render --profile bumpy --csv out.csv
expect_status 2 "writes nothing without --exr PATH, --csv PATH or --png PATH" -- render --profile bump
expect_status 2 "--transmittance 1 must lie strictly between 0 and 1" -- $r --transmittance 1
expect_status 2 "--transmittance 0 must lie" -- $r --transmittance 0
expect_status 2 "--transmittance 'abc' is not a finite number" -- $r --transmittance abc
expect_status 2 "the built-in 'bump' needs a transmittance" -- $r --transmittance none
expect_status 2 "--mubar '3' must be LO:HI" -- $r --mubar 3
expect_status 2 "--mubar '2:1' needs LO < HI" -- $r --mubar 2:1
expect_status 2 "--mubar 'a:1' is not a finite number" -- $r --mubar a:1
expect_status 2 "mubar must be > 0" -- $r --mubar -4:1
expect_status 2 "--mu-c 'nan:1' is not a finite number" -- $r --mu-c nan:1
expect_status 2 "--mu-c -800:1 leaves the range -700:700" -- $r --mu-c -800:1
expect_status 2 "--size '0x4' must be a whole number from 1" -- $r --size 0x4
expect_status 2 "--size '4x' must be WIDTHxHEIGHT" -- $r --size 4x
expect_status 2 "--size '4by4' must be WIDTHxHEIGHT" -- $r --size 4by4
expect_status 2 "--samples '1' must be a whole number from 2" -- $r --samples 1
expect_status 2 "--samples '-5' must be a whole number" -- $r --samples -5
expect_status 2 "--seed '4294967296' must be a whole number" -- $r --seed 4294967296
expect_status 2 "--samples needs a value" -- render --profile bump --csv out.csv --samples
expect_status 2 "no OpenCL device matches --device 'no-such-device'" -- $r --device no-such-device
expect_status 2 "no OpenCL device matches --device '99'" -- $r --device 99
expect_status 2 "directory does not exist" -- $r --csv missing/dir/out.csv
expect_status 2 "is a directory" -- $r --csv .
expect_status 2 "figure needs --out DIR" -- figure
expect_status 2 "unknown argument 'extra'" -- devices extra
expect_status 2 "--repeat '0' must be a whole number" -- bench --repeat 0
finish
