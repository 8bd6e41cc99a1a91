"""An image run (render --volume without --ray: one ray per pixel) against an independent
reference: the built-ins written as .vdb by `tracklab volumes make` and one converted to
NanoVDB, read back with Debian's pyopenvdb; every pixel's ray computed here from the voxels
(trilinear, and for the cloud the nearest-voxel filter too, and a pinhole camera's rays with
either filter: trilinear mu is cubic along them),
its exact transmittance against the T column, and the closed forms of scripts/reference.py
(numpy, no code shared with the program) at the run's fixed parameters against the reference
columns, to 1e-9; on majorant grids, each ray's segments found here from the voxels and the
closed forms summed over them (RRT's, delta's, weighted delta and next-flight tracking's, and
ray marching's in the majorant's depth), to 1e-9; the measured means against them by
tests/check_plane.c.

    python3 volume_image_reference.py TRACKLAB CHECK_PLANE VOLUME_FIXTURES REFERENCE_PY
"""
import csv
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

from volume_checks import (Checks, camera_ray_index, camera_ray_knots, camera_ray_trilinear,
                           ray_knots, require_libraries)

np, vdb = require_libraries()
TRACKLAB, CHECK_PLANE, FIXTURES, REFERENCE_PY = sys.argv[1:5]
sys.path.insert(0, os.path.dirname(os.path.abspath(REFERENCE_PY)))  # its own modules
spec = importlib.util.spec_from_file_location("reference", REFERENCE_PY)
reference = importlib.util.module_from_spec(spec)
spec.loader.exec_module(reference)
check = Checks()
SIZE = 5
SAMPLES = 20000
TOLERANCE = 1e-9
COMPARED = ("ref_mean", "ref_variance", "ref_cost")


def run(*args):
    return subprocess.run(args, capture_output=True, text=True, timeout=600)


def read_run(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    meta = dict(line[2:].split(": ", 1) for line in lines if line.startswith("# "))
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    return meta, rows


def close(a, b):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= TOLERANCE * max(abs(a), abs(b)) + 1e-300


PROFILES = {}


def ray_reference_profile(z, mu, work):
    """scripts/reference.py's profile of the knots, made once per ray (its moments take most
    of this test's time), kept with its central moments."""
    key = (z.tobytes(), mu.tobytes())
    if key not in PROFILES:
        knots = os.path.join(work, "ray.csv")
        with open(knots, "w") as f:
            f.write("z,mu\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(z, mu)))
        profile = reference.file_profile(knots, None)
        PROFILES[key] = (profile, {})
    return PROFILES[key]


def central_moments_once(profile, orders=(2, 3, 4)):
    """reference.central_moments, computed once per profile and orders."""
    for kept, memo in PROFILES.values():
        if kept is profile:
            if orders not in memo:
                memo[orders] = CENTRAL_MOMENTS(profile, orders)
            return memo[orders]
    return CENTRAL_MOMENTS(profile, orders)


CENTRAL_MOMENTS = reference.central_moments
reference.central_moments = central_moments_once


def reference_row(estimator, z, mu, params, work):
    """scripts/reference.py's columns for one configuration on the ray's knots."""
    profile, _ = ray_reference_profile(z, mu, work)
    e = reference.ESTIMATORS[estimator]
    x = np.array([[params[e.x.name]]])
    y = np.array([[params[e.y.name]]]) if e.y else None
    if e.moments is None:
        table = reference.rrt_table(profile, x, y, SAMPLES, skewness=False)
    else:
        table = reference.moments_table(e, profile, x, y, SAMPLES, skewness=False)
    return {k: float(np.ravel(table[k])[0]) for k in COMPARED}


def check_image(path, label, grid, view, scale, estimator, work, nearest=False):
    axis, sign = "xyz".index(view[1]), 1 if view[0] == "+" else -1
    out = os.path.join(work, "image.csv")
    got = run(TRACKLAB, "render", "-q", "--estimator", estimator, "--volume", path, "--view",
              view, "--density-scale", repr(scale), "--size", f"{SIZE}x{SIZE}", "--samples",
              str(SAMPLES), "--seed", "5", "--csv", out,
              *(["--filter", "nearest"] if nearest else []))
    check(got.returncode == 0, f"{label} {estimator}: exit {got.returncode}, {got.stderr}")
    if got.returncode != 0:
        return
    meta, rows = read_run(out)
    check(len(rows) == SIZE * SIZE and meta.get("medium") == "image",
          f"{label} {estimator}: {len(rows)} rows, medium {meta.get('medium')}")
    e = reference.ESTIMATORS[estimator]
    names = [e.x.name] + ([e.y.name] if e.y else [])
    params = {n: float(meta[n]) for n in names}
    if "mubar" in params:
        # One global majorant: the largest voxel, in the rays' units (times the length of
        # the support, the active box widened by one voxel each side, along the view).
        lo, hi = grid.evalActiveVoxelBoundingBox()
        step = abs(grid.transform.indexToWorld((1.0, 1.0, 1.0))[axis] -
                   grid.transform.indexToWorld((0.0, 0.0, 0.0))[axis])
        majorant = scale * grid.evalMinMax()[1] * step * (hi[axis] - lo[axis] + 2)
        check(abs(params["mubar"] - majorant) <= 1e-12 * majorant,
              f"{label} {estimator}: mubar {params['mubar']!r}, the largest voxel gives "
              f"{majorant!r}")
    worst, empty = 0.0, 0
    for row in rows:
        ix, iy = int(row["ix"]), int(row["iy"])
        u, v = (ix + 0.5) / SIZE, (iy + 0.5) / SIZE
        check(float(row["u"]) == u and float(row["v"]) == v,
              f"{label} pixel ({ix}, {iy}): u, v {row['u']}, {row['v']}, expected {u}, {v}")
        z, mu = ray_knots(grid, axis, sign, u, v, scale, nearest)
        depth = float(np.sum(0.5 * (mu[1:] + mu[:-1]) * np.diff(z)))  # exact: mu is linear
        empty += depth == 0.0
        check(close(float(row["T"]), math.exp(-depth)),
              f"{label} pixel ({ix}, {iy}): T {row['T']}, exact {math.exp(-depth)!r}")
        for n in names:
            check(float(row[n]) == params[n], f"{label} pixel ({ix}, {iy}): {n} {row[n]} "
                  f"differs from the run's {params[n]!r}")
        # A ray that meets no density is not tracked (the program's convention, as a
        # renderer skips empty space): T = 1 exactly, at no cost.
        ours = reference_row(estimator, z, mu, params, work) if depth > 0.0 else \
            {"ref_mean": 1.0, "ref_variance": 0.0, "ref_cost": 0.0}
        for k in COMPARED:
            theirs = float(row[k])
            ok = close(theirs, ours[k])
            if not ok:
                check(False, f"{label} {estimator} pixel ({ix}, {iy}): {k} {theirs!r}, "
                      f"reference.py {ours[k]!r}")
            elif not math.isnan(ours[k]) and ours[k] != 0.0:
                worst = max(worst, abs(theirs - ours[k]) / abs(ours[k]))
    check(int(meta["empty_rays"]) == empty,
          f"{label}: {meta['empty_rays']} empty rays in the metadata, {empty} here")
    statistics = run(CHECK_PLANE, out)
    check(statistics.returncode == 0, f"{label} {estimator}: the means against the closed "
          f"forms: {(statistics.stdout + statistics.stderr)[-600:]}")
    print(f"{label} {estimator}: {len(rows)} rays ({empty} empty), reference columns within "
          f"{worst:.2g}; {statistics.stdout.strip().splitlines()[-1] if statistics.stdout else ''}")


def cubic_profile(pieces, mu):
    """scripts/reference.py's profile of a ray whose mu is a cubic between the pieces' ends
    (trilinear along a camera's ray), on those ends and its uniform panels."""
    edges = np.union1d(pieces, np.linspace(0.0, 1.0, reference.QUAD_PANELS + 1))
    values = mu(edges)
    return reference.Profile(mu=mu, edges=edges, mu_min=float(values.min()),
                             mu_max=float(values.max()))


def check_camera_image(path, grid, estimator, work, nearest, cells=None):
    """A pinhole camera's image: every pixel's exact T against its ray computed here (for
    the nearest voxel its steps, for trilinear interpolation its cubic pieces integrated by
    4-point Gauss-Legendre, exact for cubics), each ray's majorant the largest voxel times its
    own length (one segment per ray: the rays differ in length), rays that miss the support
    empty, for trilinear rays the reference columns of scripts/reference.py on the rays'
    cubics at each ray's own majorant and control, and the means against the closed forms
    (check_plane). With cells, on a majorant grid of that many: every ray's pieces split
    at the cells' ends keep its T, and the means keep to the segments' closed forms."""
    eye, target, fov, scale = (2.2, 0.9, 1.6), (0.5, 0.5, 0.5), 35.0, 3.0
    spec = ",".join(map(repr, eye)) + ":" + ",".join(map(repr, target)) + f":{fov!r}"
    label = f"camera {spec} {'nearest' if nearest else 'trilinear'} {estimator}" + \
        (f" grid {cells}" if cells else "")
    out = os.path.join(work, "camera.csv")
    got = run(TRACKLAB, "render", "-q", "--estimator", estimator, "--volume", path, "--camera",
              spec, *(["--filter", "nearest"] if nearest else []), "--density-scale",
              repr(scale), "--size", f"{SIZE}x{SIZE}", "--samples", str(SAMPLES), "--seed", "5",
              "--csv", out, *(["--majorant-grid", str(cells)] if cells else []))
    check(got.returncode == 0, f"{label}: exit {got.returncode}, {got.stderr}")
    if got.returncode != 0:
        return
    meta, rows = read_run(out)
    top = scale * grid.evalMinMax()[1]
    e = reference.ESTIMATORS[estimator]
    names = [e.x.name] + ([e.y.name] if e.y else [])
    nodes, weights = np.polynomial.legendre.leggauss(4)
    empty, compared, worst = 0, 0, 0.0
    for row in rows:
        u, v = float(row["u"]), float(row["v"])
        where = f"{label} pixel ({row['ix']}, {row['iy']})"
        if nearest:
            z, mu, length = camera_ray_knots(grid, eye, target, fov, u, v, scale,
                                             with_length=True)
            depth = float(np.sum(0.5 * (mu[1:] + mu[:-1]) * np.diff(z)))
            cubic = None
        else:
            cubic = camera_ray_trilinear(grid, eye, target, fov, u, v, scale)
            depth, length = 0.0, 0.0
            if cubic is not None:
                pieces, mu = cubic
                a, b = pieces[:-1, None], pieces[1:, None]
                z = 0.5 * (a + b) + 0.5 * (b - a) * nodes[None, :]
                depth = math.fsum((0.5 * (b - a) * weights[None, :] *
                                   mu(z.ravel()).reshape(z.shape)).ravel())
                length = camera_ray_index(grid, eye, target, fov, u, v)[4]
        empty += depth == 0.0
        check(close(float(row["T"]), math.exp(-depth)),
              f"{where}: T {row['T']}, exact {math.exp(-depth)!r}")
        if depth > 0.0 and "mubar" in row and not cells:
            check(close(float(row["mubar"]), top * length),
                  f"{where}: mubar {row['mubar']}, the largest voxel times the ray's length "
                  f"{top * length!r}")
        if cubic is None or depth == 0.0 or cells:
            continue
        profile = cubic_profile(*cubic)
        x = np.array([[float(row[e.x.name])]])
        y = np.array([[float(row[e.y.name])]]) if e.y else None
        if e.moments is None:
            table = reference.rrt_table(profile, x, y, SAMPLES, skewness=False)
        else:
            table = reference.moments_table(e, profile, x, y, SAMPLES, skewness=False)
        for k in COMPARED:
            ours, theirs = float(np.ravel(table[k])[0]), float(row[k])
            check(close(theirs, ours), f"{where}: {k} {theirs!r}, reference.py {ours!r}")
            if ours != 0.0 and not math.isnan(ours):
                worst = max(worst, abs(theirs - ours) / abs(ours))
        compared += 1
    check(int(meta["empty_rays"]) == empty,
          f"{label}: {meta['empty_rays']} empty rays in the metadata, {empty} here")
    statistics = run(CHECK_PLANE, out)
    check(statistics.returncode == 0, f"{label}: the means against the closed "
          f"forms: {(statistics.stdout + statistics.stderr)[-600:]}")
    print(f"{label}: {len(rows)} rays ({empty} empty), T exact"
          + (f", reference columns of {compared} rays within {worst:.2g}" if compared else ""))


def hat_weights(edges, count):
    """W[c, i]: the integral over cell c ([edges[c], edges[c + 1]]) of voxel i's hat
    max(0, 1 - |x - i|), voxels 0 .. count - 1 in the cells' own coordinates."""
    def antiderivative(x):  # of the hat centred at 0
        x = np.clip(x, -1.0, 1.0)
        return np.where(x <= 0.0, 0.5 * (x + 1.0) ** 2, 1.0 - 0.5 * (1.0 - x) ** 2)
    i = np.arange(count)[None, :]
    return antiderivative(edges[1:, None] - i) - antiderivative(edges[:-1, None] - i)


CELLS = {}


def majorant_cells(grid, cells, scale):
    """majorant_cells_of, computed once per grid, cell count and scale."""
    key = (id(grid), cells, scale)
    if key not in CELLS:
        CELLS[key] = majorant_cells_of(grid, cells, scale)
    return CELLS[key]


def majorant_cells_of(grid, cells, scale):
    """Each cell's bound (the largest voxel whose hat reaches into it) and exact mean of mu,
    over the support (the active box widened by one voxel), with its cell edges per axis in
    index coordinates relative to the support's corner."""
    lo, hi = (np.array(b) for b in grid.evalActiveVoxelBoundingBox())
    lo, hi = lo - 1, hi + 1
    dense = np.zeros(hi - lo + 1, dtype=np.float32)
    grid.copyToArray(dense, ijk=tuple(int(c) for c in lo))
    dense = scale * dense.astype(np.float64)
    n = hi - lo  # the support's span in voxels
    edges = [np.arange(cells + 1) * (n[a] / cells) for a in range(3)]
    # The largest voxel of each cell's box, one axis at a time (a max over a box is the max
    # of the maxima along each axis in turn).
    top = dense
    for a in range(3):
        slabs = []
        for c in range(cells):
            first = max(int(np.floor(edges[a][c] - 1.0)) + 1, 0)
            last = min(int(np.ceil(edges[a][c + 1] + 1.0)) - 1, dense.shape[a] - 1)
            slabs.append(np.take(top, range(first, last + 1), axis=a).max(axis=a))
        top = np.stack(slabs, axis=a)
    w = [hat_weights(edges[a], dense.shape[a]) / np.diff(edges[a])[:, None] for a in range(3)]
    # One axis at a time (optimize): the contraction as written is cells^3 x voxels^3 terms.
    mean = np.einsum("xi,yj,zk,ijk->xyz", w[0], w[1], w[2], dense, optimize=True)
    return top, mean, edges, n


def linear_pieces(z, mu, a, b, levels=()):
    """[a, b] cut at the knots (mu is linear between them) and where mu crosses one of the
    levels, each piece with its Gauss-Legendre nodes (8) and weights: (x, w) pairs."""
    nodes, weights = np.polynomial.legendre.leggauss(8)
    cut = list(np.union1d(z[(z > a) & (z < b)], [a, b]))
    for p, q in zip(list(cut[:-1]), list(cut[1:])):
        mp, mq = np.interp([p, q], z, mu)
        cut += [p + (level - mp) / (mq - mp) * (q - p) for level in levels
                if (mp - level) * (mq - level) < 0.0]
    cut = np.unique(cut)
    for p, q in zip(cut[:-1], cut[1:]):
        yield 0.5 * (p + q) + 0.5 * (q - p) * nodes, 0.5 * (q - p) * weights


def weighted_delta_a2(z, mu, bounds, rates, controls):
    """log E[(Y/T)^2] of weighted delta tracking on the segments: sum_i mubar_i int_i
    (|1 - a| (|a| + |1 - a|) - 1 + 2 a), a = (mu - mu_c,i) / mubar_i, exact per piece
    between the kinks at a = 0 and 1 (a polynomial of degree 2 there)."""
    total = 0.0
    for s, (rate, c) in enumerate(zip(rates, controls)):
        if rate <= 0.0:
            continue
        for x, w in linear_pieces(z, mu, bounds[s], bounds[s + 1], (c, c + rate)):
            a = (np.interp(x, z, mu) - c) / rate
            total += float(np.sum(w * rate * (abs(1 - a) * (abs(a) + abs(1 - a)) - 1 + 2 * a)))
    return total


def ray_marching_moments(z, mu, bounds, rates, steps):
    """Ray marching in the majorant's depth: M strata of y = (majorant depth) / Lambda, each
    cut into its segments' pieces, where mu' = Lambda mu / mubar_i and dy = mubar_i / Lambda
    dz; the mean prod_j E[exp(-mu'/M)] and the variance from each stratum's own."""
    lengths = rates * np.diff(bounds)
    total = float(np.sum(lengths))
    starts = np.concatenate(([0.0], np.cumsum(lengths))) / total
    log_mean, log_relative = 0.0, 0.0
    for j in range(steps):
        ya, yb = j / steps, (j + 1) / steps
        values, weights = [], []
        for s, rate in enumerate(rates):
            lo, hi = max(ya, starts[s]), min(yb, starts[s + 1])
            if rate <= 0.0 or not hi > lo:
                continue
            xa = bounds[s] + (lo - starts[s]) * total / rate
            xb = min(bounds[s + 1], bounds[s] + (hi - starts[s]) * total / rate)
            for x, w in linear_pieces(z, mu, xa, xb):
                values.append(total * np.interp(x, z, mu) / rate)
                weights.append(w * rate / total)
        e, w = np.exp(-np.concatenate(values) / steps), steps * np.concatenate(weights)
        mean = float(np.sum(w * e))
        log_mean += math.log(mean)
        log_relative += math.log1p(float(np.sum(w * (e - mean) ** 2)) / mean ** 2)
    mean = math.exp(log_mean)
    return mean, mean * mean * math.expm1(log_relative)


def linear_integrals(r0, slope, d):
    """int_0^d r and int_0^d r^2 of the linear r = r0 + slope t."""
    return d * (r0 + 0.5 * slope * d), r0 * r0 * d + r0 * slope * d * d + slope ** 2 * d ** 3 / 3.0


def next_flight_variance(z, mu, bounds, rates, controls):
    """Next-flight tracking's variance on the segments, from its renewal equation (local in
    t): exp(-2 C) int_0^1 exp(-B(t)) mubar (a - r m / mubar)^2 dt with r = mu - mu_c,i,
    B = int_0^t (2 r - r^2 / mubar), a = exp(-(majorant depth from t to 1)), m = exp(-int_t^1
    r), C the controls' depth; the running integrals exact on each linear piece (r linear),
    the outer one by Gauss-Legendre."""
    residual_depth = sum(float(np.sum(w * (np.interp(x, z, mu) - c)))
                         for s, c in enumerate(controls)
                         for x, w in linear_pieces(z, mu, bounds[s], bounds[s + 1]))
    majorant_depth = float(np.sum(rates * np.diff(bounds)))
    b, r_before, m_before, total = 0.0, 0.0, 0.0, 0.0
    for s, (rate, c) in enumerate(zip(rates, controls)):
        cut = np.union1d(z[(z > bounds[s]) & (z < bounds[s + 1])], bounds[s:s + 2])
        for p, q in zip(cut[:-1], cut[1:]):
            rp, rq = np.interp([p, q], z, mu) - c
            k = (rq - rp) / (q - p)
            for x, w in linear_pieces(z, mu, p, q) if rate > 0.0 else ():
                d = x - p
                r1, r2 = linear_integrals(rp, k, d)
                beta = b + 2.0 * r1 - r2 / rate
                a = np.exp(-(majorant_depth - m_before - rate * d))
                m = np.exp(-(residual_depth - r_before - r1))
                term = a - (rp + k * d) * m / rate
                total += float(np.sum(w * np.exp(-beta) * rate * term ** 2))
            r1, r2 = linear_integrals(rp, k, q - p)
            b += 2.0 * r1 - r2 / rate if rate > 0.0 else 0.0
            r_before += r1
            m_before += rate * (q - p)
    return math.exp(-2.0 * float(np.sum(controls * np.diff(bounds)))) * total


def segment_columns(estimator, grid, view, u, v, scale, cells, control, steps):
    """The ray's segments through the cells and the closed forms over them, from the voxels:
    rrt's variance T^2 expm1(sum_i int_i (mu - mu_c,i)^2 / mubar_i) and cost sum_i mubar_i
    |i|; delta's cost int mubar(z) exp(-int_0^z mu); weighted delta tracking's and next-flight
    tracking's variances; ray marching's mean and variance in the majorant's depth."""
    axis, sign = "xyz".index(view[1]), 1 if view[0] == "+" else -1
    z, mu = ray_knots(grid, axis, sign, u, v, scale)
    top, mean, edges, n = majorant_cells(grid, cells, scale)
    step = abs(grid.transform.indexToWorld((1.0, 1.0, 1.0))[axis] -
               grid.transform.indexToWorld((0.0, 0.0, 0.0))[axis])
    length = step * n[axis]
    first, second = (axis + 1) % 3, (axis + 2) % 3
    # The ray's cell across the view (pixel centres never lie on a cell edge here).
    across = {first: int(u * cells), second: int((1.0 - v) * cells)}
    bounds = np.arange(cells + 1) / cells
    rates, controls = [], []
    for k in range(cells):
        c = [0, 0, 0]
        c[first], c[second] = across[first], across[second]
        c[axis] = k if sign > 0 else cells - 1 - k
        rates.append(top[tuple(c)] * length)
        controls.append(mean[tuple(c)] * length if control == "mean" else 0.0)
    rates, controls = np.array(rates), np.array(controls)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    residual, walk, depth_so_far = 0.0, 0.0, 0.0
    for s in range(cells):
        cut = np.union1d(z[(z > bounds[s]) & (z < bounds[s + 1])], bounds[s:s + 2])
        for a, b in zip(cut[:-1], cut[1:]):
            ma, mb = np.interp([a, b], z, mu)
            ra, rb = ma - controls[s], mb - controls[s]
            if rates[s] > 0.0:
                residual += (b - a) / 3.0 * (ra * ra + ra * rb + rb * rb) / rates[s]
            x = 0.5 * (a + b) + 0.5 * (b - a) * nodes
            m = np.interp(x, z, mu)
            tau = depth_so_far + (x - a) * (ma + 0.5 * (m - ma))  # linear mu: exact
            walk += 0.5 * (b - a) * np.sum(weights * rates[s] * np.exp(-tau))
            depth_so_far += 0.5 * (b - a) * (ma + mb)
    t = math.exp(-depth_so_far)
    majorant_depth = float(np.sum(rates * np.diff(bounds)))
    control_depth = float(np.sum(controls * np.diff(bounds)))
    if estimator == "rrt":
        return {"mubar": majorant_depth, "mu_c": control_depth, "ref_mean": t,
                "ref_variance": t * t * math.expm1(residual), "ref_cost": majorant_depth}, \
            depth_so_far
    if estimator == "weighted-delta":
        a2 = weighted_delta_a2(z, mu, bounds, rates, controls)
        return {"mubar": majorant_depth, "mu_c": control_depth, "ref_mean": t,
                "ref_variance": t * t * math.expm1(a2)}, depth_so_far
    if estimator == "next-flight":
        return {"mubar": majorant_depth, "mu_c": control_depth, "ref_mean": t,
                "ref_variance": next_flight_variance(z, mu, bounds, rates, controls),
                "ref_cost": majorant_depth}, depth_so_far
    if estimator == "ray-marching":
        m, variance = ray_marching_moments(z, mu, bounds, rates, steps) if depth_so_far > 0.0 \
            else (1.0, 0.0)
        return {"ref_mean": m, "ref_variance": variance, "ref_cost": float(steps)}, depth_so_far
    return {"mubar": majorant_depth, "ref_mean": t, "ref_variance": t * (1.0 - t),
            "ref_cost": walk}, depth_so_far


def check_segments(path, label, grid, view, scale, estimator, cells, control, work):
    out = os.path.join(work, "segments.csv")
    got = run(TRACKLAB, "render", "-q", "--estimator", estimator, "--volume", path, "--view",
              view, "--density-scale", repr(scale), "--size", f"{SIZE}x{SIZE}", "--samples",
              str(SAMPLES), "--majorant-grid", str(cells),
              *(["--control", control] if control else []), "--csv", out)
    check(got.returncode == 0, f"{label} {estimator} grid {cells}: {got.stderr}")
    if got.returncode != 0:
        return
    _, rows = read_run(out)
    worst = 0.0
    for row in rows:
        u, v = float(row["u"]), float(row["v"])
        steps = int(float(row["steps"])) if "steps" in row else 0
        ours, depth = segment_columns(estimator, grid, view, u, v, scale, cells, control, steps)
        if depth == 0.0:
            continue  # empty: checked above
        for k, value in ours.items():
            ok = close(float(row[k]), value)
            check(ok, f"{label} {estimator} grid {cells} {control} pixel ({row['ix']}, "
                  f"{row['iy']}): {k} {row[k]}, from the voxels {value!r}")
            if ok and value != 0.0:
                worst = max(worst, abs(float(row[k]) - value) / abs(value))
    statistics = run(CHECK_PLANE, out)
    check(statistics.returncode == 0, f"{label} {estimator} grid {cells}: "
          f"{(statistics.stdout + statistics.stderr)[-600:]}")
    print(f"{label} {estimator} on a {cells}^3 majorant grid, control {control}: columns "
          f"within {worst:.2g} of the voxels' segments")


with tempfile.TemporaryDirectory() as work:
    volumes = []
    for name in ("sphere", "cloud", "slab"):
        path = os.path.join(work, name + ".vdb")
        made = run(TRACKLAB, "volumes", "make", name, "--out", path)
        check(made.returncode == 0, f"volumes make {name}: {made.stderr}")
        volumes.append((name, path))
    nano = os.path.join(work, "cloud.nvdb")
    converted = run(FIXTURES, "nanovdb", volumes[1][1], "density", nano)
    check(converted.returncode == 0, f"converting the cloud to NanoVDB: {converted.stderr}")
    every = ("rrt", "weighted-delta", "next-flight", "delta", "ray-marching", "jackknife")
    some = ("rrt", "delta", "jackknife")
    cases = [(volumes[0], "+z", 3.0, some), (volumes[1], "-x", 2.0, every),
             (volumes[2], "+y", 1.0, some), (("cloud.nvdb", nano), "+z", 4.0, some)]
    for (name, path), view, scale, estimators in cases:
        grid = vdb.read(volumes[1][1] if path == nano else path, "density")
        for estimator in estimators:
            check_image(path, f"{name} {view} x{scale}", grid, view, scale, estimator, work)
    # The nearest-voxel filter: every ray a step function (pixel centres of a 5x5 image lie
    # off the voxels' faces).
    for estimator in ("rrt", "weighted-delta", "ray-marching"):
        check_image(volumes[1][1], "cloud -x x2.0 nearest", vdb.read(volumes[1][1], "density"),
                    "-x", 2.0, estimator, work, nearest=True)
    for estimator in ("rrt", "delta"):
        for nearest in (True, False):
            check_camera_image(volumes[1][1], vdb.read(volumes[1][1], "density"), estimator,
                               work, nearest)
    check_camera_image(volumes[1][1], vdb.read(volumes[1][1], "density"), "rrt", work, False,
                       cells=8)
    # Majorant grids: each ray's segments found here from the voxels (cells' bounds and
    # exact means, the cells the ray crosses) and the closed forms summed over them.
    cloud = vdb.read(volumes[1][1], "density")
    for estimator, view, cells, control in (("rrt", "+z", 16, "mean"), ("rrt", "-x", 8, "none"),
                                             ("delta", "+y", 16, None),
                                             ("weighted-delta", "+z", 16, "mean"),
                                             ("next-flight", "+y", 8, "mean"),
                                             ("ray-marching", "-x", 8, None)):
        check_segments(volumes[1][1], f"cloud {view}", cloud, view, 3.0, estimator, cells,
                       control, work)

sys.exit(check.finish())
