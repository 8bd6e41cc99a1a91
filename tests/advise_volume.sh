#!/usr/bin/env bash
# tracklab advise on volumes: one ray (--ray, a profile; --verify as for profiles) and the
# image of a view (its rays' errors and costs summed; --verify renders the image). A given cost model keeps it off the device; the optimum of the
# summed closed forms is at least as efficient as any fixed choice, and a ray's advice is
# the advice for the same ray exported as a CSV profile.
#   advise_volume.sh TRACKLAB
. "$(dirname "$0")/lib.sh"
cd "$WORK" || exit 1
model=(--cost-model 10,2 --estimators rrt,delta)

if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 "${model[@]}" --json image.json &&
    python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
assert d["profile"] == "cloud view +z, image 4x4 (12 rays meet density, 4 miss it)", d["profile"]
names = sorted(e["estimator"] for e in d["estimators"])
assert names == ["delta", "rrt"], names' image.json; then
    pass
else
    fail "advise on an image: $(head -c 400 image.json)"
fi
# The free optimum against fixed parameters, on the same summed closed forms.
best=$(python3 -c 'import json, sys
print([e for e in json.load(open(sys.argv[1]))["estimators"] if e["estimator"] == "rrt"][0]["efficiency"])' image.json)
for fixed in "--mubar 20 --mu-c 1" "--mubar 5 --mu-c 0.2" "--mubar 50 --mu-c 0.1"; do
    # shellcheck disable=SC2086 # the fixed parameters' words
    "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2 \
        --estimators rrt $fixed --json fixed.json
    python3 -c 'import json, sys
e = json.load(open(sys.argv[1]))["estimators"][0]["efficiency"]
assert float(sys.argv[2]) >= e * (1 - 1e-9), (sys.argv[2], e)' fixed.json "$best" &&
        pass || fail "the image's optimum $best is less efficient than $fixed: $(cat fixed.json)"
done

# One ray: the same advice as its exported profile.
"$TRACKLAB" profile --volume slab --view -y --ray 0.5,0.45 --density-scale 2 --out ray.csv -q
"$TRACKLAB" advise -q --volume slab --view -y --ray 0.5,0.45 --density-scale 2 "${model[@]}" --csv a.csv
"$TRACKLAB" advise -q --profile ray.csv --transmittance none "${model[@]}" --csv b.csv
if [ -s a.csv ] && cmp -s <(grep -v '^#' a.csv | cut -d, -f1-8) <(grep -v '^#' b.csv | cut -d, -f1-8); then
    pass
else
    fail "a ray's advice differs from its profile's: $(head -3 a.csv b.csv)"
fi

# --verify on a ray of a built-in volume, held as tests/advise.sh holds profiles
# (tests/advise_verified.py).
if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --ray 0.5,0.5 --cost-model 10,2 \
    --estimators rrt,weighted-delta,next-flight,delta,ray-marching,jackknife --budget 65536 \
    --verify --json verify.json >verify.txt 2>err.txt &&
    python3 "$(dirname "$0")/advise_verified.py" verify.json
then
    pass
else
    fail "verify on a cloud ray: $(cat err.txt verify.txt)"
fi

# --verify on an image: the recommendation rendered on every ray, the figures summed as
# the prediction sums them.
if "$TRACKLAB" advise -q --volume cloud --density-scale 4 --size 4x4 --cost-model 10,2 \
    --estimators rrt,delta,ray-marching --budget 65536 --verify --json image_verify.json \
    >image_verify.txt 2>err.txt &&
    python3 "$(dirname "$0")/advise_verified.py" image_verify.json 3 &&
    grep -q "image 4x4 (12 rays meet density, 4 miss it)" image_verify.txt
then
    pass
else
    fail "verify on a cloud image: $(cat err.txt image_verify.txt)"
fi
expect_status 2 "at most 1024 rays (32x32)" -- advise --volume cloud --size 64x64 --cost-model 10,2
expect_status 2 "none of the estimators has closed forms for an image" -- \
    advise --volume cloud --size 4x4 --cost-model 10,2 --estimators unbiased-ray-marching
finish
