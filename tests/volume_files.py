"""Volume files read by tracklab against the library itself (Debian's pyopenvdb), on files
written by OpenVDB: `tracklab volumes` lists what pyopenvdb reports; mu at random world
points and exact optical depths of random rays agree with an independent reference
(trilinear interpolation of pyopenvdb's voxels, Gauss-Legendre with 2 points between the
ray's crossings of the voxel-centre planes, exact for the cubics there) to 1e-9; a NanoVDB
conversion gives the same numbers; bad files are refused with exit 2 and one line.

    python3 volume_files.py TRACKLAB VOLUME_PROBE VOLUME_FIXTURES
"""
import os
import re
import subprocess
import sys
import tempfile

from volume_checks import Checks, require_libraries

np, vdb = require_libraries()
TRACKLAB, PROBE, FIXTURES = sys.argv[1:4]
TIMEOUT = 60  # seconds; a reader that hangs on a bad file fails instead of stalling ctest
check = Checks()


def run(*args, stdin=None):
    return subprocess.run(args, input=stdin, capture_output=True, text=True, timeout=TIMEOUT)


rng = np.random.default_rng(7)


def affine_transform():
    """Rotation, shear, non-uniform scale and translation: rows as OpenVDB takes them
    (row vectors, the translation in the last row)."""
    m = np.array([[0.08, -0.015, 0.005], [0.02, 0.07, -0.01], [-0.01, 0.01, 0.12]])
    rows = [list(m[i]) + [0.0] for i in range(3)] + [[0.3, -0.2, -1.1, 1.0]]
    return vdb.createLinearTransform(rows)


def random_grid(name, shape=(10, 12, 9), offset=(-4, 3, 7), half=False):
    values = rng.uniform(0, 2, shape).astype(np.float32)
    values[rng.uniform(size=shape) < 0.2] = 0  # inactive where 0: holes inside the box
    grid = vdb.FloatGrid()
    grid.copyFromArray(values, ijk=offset)
    grid.name = name
    grid.transform = affine_transform()
    grid.saveFloatAsHalf = half
    return grid


def bad_grids():
    grids = []
    for name, value in (("negative", -0.5), ("nan", float("nan"))):
        g = vdb.FloatGrid()
        g.name = name
        a = g.getAccessor()
        a.setValueOn((1, 2, 3), 1.0)
        a.setValueOn((2, 2, 3), value)
        grids.append(g)
    g = vdb.FloatGrid()
    g.name = "empty"
    grids.append(g)
    g = vdb.FloatGrid(0.5)
    g.name = "foggy"
    g.getAccessor().setValueOn((0, 0, 0), 1.0)
    grids.append(g)
    g = vdb.Vec3SGrid()
    g.name = "velocity"
    g.getAccessor().setValueOn((0, 0, 0), (1, 0, 0))
    grids.append(g)
    g = vdb.FloatGrid()
    g.name = "frustum"
    g.getAccessor().setValueOn((0, 0, 0), 1.0)
    g.transform = vdb.createFrustumTransform(xyzMin=(0, 0, 0), xyzMax=(10, 10, 10), taper=0.5,
                                             depth=5)
    grids.append(g)
    return grids


def dense_of(grid):
    """The grid's voxels over its active box padded by one voxel, and that box's origin."""
    lo, hi = grid.evalActiveVoxelBoundingBox()
    origin = np.array(lo) - 1
    array = np.zeros(np.array(hi) - np.array(lo) + 3, dtype=np.float32)
    grid.copyToArray(array, ijk=tuple(int(c) for c in origin))
    return array.astype(np.float64), origin


def trilinear(dense, origin, p):
    """mu at index-space points p (rows), 0 outside the padded box."""
    q = p - origin
    base = np.floor(q).astype(np.int64)
    f = q - base
    total = np.zeros(len(p))
    for corner in range(8):
        d = np.array([corner & 1, corner >> 1 & 1, corner >> 2 & 1])
        idx = base + d
        ok = np.all((idx >= 0) & (idx < dense.shape), axis=1)
        w = np.prod(np.where(d == 1, f, 1 - f), axis=1)
        vals = np.zeros(len(p))
        vals[ok] = dense[idx[ok, 0], idx[ok, 1], idx[ok, 2]]
        total += w * vals
    return total


def to_index(grid, world):
    return np.array(grid.transform.worldToIndex(tuple(float(c) for c in world)))


def reference_depth(grid, dense, origin, o, d, t0, t1):
    io = to_index(grid, o)
    idir = to_index(grid, o + d) - io
    ts = [t0, t1]
    for a in range(3):
        if idir[a] == 0:
            continue
        pa, pb = sorted((io[a] + t0 * idir[a], io[a] + t1 * idir[a]))
        for plane in range(int(np.floor(pa)) + 1, int(np.ceil(pb))):
            t = (plane - io[a]) / idir[a]
            if t0 < t < t1:
                ts.append(t)
    ts = np.sort(ts)
    a, b = ts[:-1], ts[1:]
    distance = np.linalg.norm(d)  # world length per unit of t
    nodes = np.array([-1, 1]) / np.sqrt(3)
    total = 0.0
    for n in nodes:
        t = 0.5 * (a + b) + 0.5 * (b - a) * n
        p = io[None, :] + t[:, None] * idir[None, :]
        total += np.sum(0.5 * (b - a) * trilinear(dense, origin, p))
    return total * distance


def world_box(grid):
    lo, hi = grid.evalActiveVoxelBoundingBox()
    corners = [[(hi if c >> a & 1 else lo)[a] + (0.5 if c >> a & 1 else -0.5) for a in range(3)]
               for c in range(8)]
    world = np.array([grid.transform.indexToWorld(tuple(float(x) for x in c)) for c in corners])
    return world.min(axis=0), world.max(axis=0)


NUMBER = r"(-?[0-9.e+-]+|nan|inf)"


def check_listing(path, grids):
    out = run(TRACKLAB, "volumes", path)
    check(out.returncode == 0, f"volumes {path}: exit {out.returncode}: {out.stderr}")
    lines = {line.split(":")[0]: line for line in out.stdout.splitlines()}
    for g in grids:
        line = lines.get(g.name, "")
        check(f"{g.activeVoxelCount()} active voxels" in line,
              f"{g.name}: {g.activeVoxelCount()} active voxels, listed: {line}")
        lo, hi = g.evalActiveVoxelBoundingBox()
        check(f"index [{lo[0]}, {lo[1]}, {lo[2]}] to [{hi[0]}, {hi[1]}, {hi[2]}]" in line,
              f"{g.name}: index box {lo} {hi}, listed: {line}")
        m = re.search(r"world \[(.*?)\] to \[(.*?)\]", line)
        wlo, whi = world_box(g)
        ok = m and np.allclose([float(x) for x in m.group(1).split(",")], wlo, rtol=1e-8,
                               atol=1e-12) and np.allclose(
            [float(x) for x in m.group(2).split(",")], whi, rtol=1e-8, atol=1e-12)
        check(ok, f"{g.name}: world box {wlo} {whi}, listed: {line}")
        vmin, vmax = g.evalMinMax()
        m = re.search(r"min " + NUMBER + ", max " + NUMBER, line)
        check(m and np.isclose(float(m.group(1)), vmin, rtol=1e-8) and
              np.isclose(float(m.group(2)), vmax, rtol=1e-8),
              f"{g.name}: min {vmin} max {vmax}, listed: {line}")


def random_queries(grid, rays=300, points=2000):
    """Random world points and rays (pairs of ends) over the grid's world box widened by a
    fifth on each side: many rays miss, graze or start inside."""
    lo, hi = world_box(grid)
    pad = 0.2 * (hi - lo)
    return rng.uniform(lo - pad, hi + pad, (points, 3)), rng.uniform(lo - pad, hi + pad,
                                                                      (rays, 2, 3))


def check_reference(spec, grid, label, queries=None):
    dense, origin = dense_of(grid)
    world_points, ends = queries or random_queries(grid)
    points, rays = len(world_points), len(ends)
    queries = [f"point {p[0]!r} {p[1]!r} {p[2]!r}" for p in world_points]
    queries += [f"ray {a[0]!r} {a[1]!r} {a[2]!r} {b[0] - a[0]!r} {b[1] - a[1]!r} {b[2] - a[2]!r}"
                f" 0 1" for a, b in ends]
    out = run(PROBE, spec, stdin="\n".join(queries) + "\n")
    check(out.returncode == 0, f"{label}: probe exit {out.returncode}: {out.stderr}")
    got = np.array([float(x) for x in out.stdout.split()])
    check(len(got) == len(queries), f"{label}: {len(got)} answers to {len(queries)} queries")
    if len(got) != len(queries):
        return got
    index = np.array([to_index(grid, p) for p in world_points])
    want_mu = trilinear(dense, origin, index)
    scale = dense.max()
    bad = np.abs(got[:points] - want_mu) > 1e-9 * scale
    check(not bad.any(), f"{label}: {bad.sum()} of {points} lookups differ from pyopenvdb's by "
          f"more than 1e-9 x max (largest {np.abs(got[:points] - want_mu).max():.3g})")
    want_depth = np.array([reference_depth(grid, dense, origin, a, b - a, 0.0, 1.0)
                           for a, b in ends])
    error = np.abs(got[points:] - want_depth) / np.maximum(np.abs(want_depth), 1e-300)
    hits = np.count_nonzero(want_depth)
    check(np.all((error <= 1e-9) | (want_depth == got[points:])),
          f"{label}: optical depths differ by up to {error.max():.3g} (relative)")
    check(hits > rays // 4, f"{label}: only {hits} of {rays} rays hit the volume")
    print(f"{label}: {points} lookups, largest difference {np.abs(got[:points] - want_mu).max():.3g}"
          f"; {hits} of {rays} rays hit, largest relative depth difference {error.max():.3g}")
    return got


def view_ray(grid, view, u, v):
    """The documented orthographic view: along world axis a through the support's world box
    (active box widened by one voxel in index space), image axes the next two cyclically,
    U from the low end, V from the high end; returns the ray's origin and direction."""
    lo, hi = grid.evalActiveVoxelBoundingBox()
    corners = [[(hi[a] + 1) if c >> a & 1 else (lo[a] - 1) for a in range(3)] for c in range(8)]
    world = np.array([grid.transform.indexToWorld(tuple(float(x) for x in c)) for c in corners])
    wlo, whi = world.min(axis=0), world.max(axis=0)
    a, sign = "xyz".index(view[1]), 1 if view[0] == "+" else -1
    h, w = (a + 1) % 3, (a + 2) % 3
    origin, direction = np.zeros(3), np.zeros(3)
    origin[h] = wlo[h] + u * (whi[h] - wlo[h])
    origin[w] = whi[w] - v * (whi[w] - wlo[w])
    origin[a] = wlo[a] if sign > 0 else whi[a]
    direction[a] = sign * (whi[a] - wlo[a])
    return origin, direction


def read_profile(path):
    rows = [line.strip() for line in open(path) if not line.startswith("#")]
    check(rows[0] == "z,mu", f"{path}: header {rows[0]!r}")
    return np.array([[float(x) for x in row.split(",")] for row in rows[1:]])


def check_profiles(spec, grid, label, work):
    """Rays exported as profiles: z from 0 to 1 strictly increasing; between knots the
    linear interpolation is L mu along the ray (the reference), and the knots' trapezoids
    sum to the ray's exact optical depth; the program reads the file as a profile."""
    dense, origin = dense_of(grid)
    worst_mu = worst_depth = 0
    for view in ("+z", "-z", "+x", "-x", "+y", "-y"):
        for _ in range(3):
            u, v = rng.uniform(size=2)
            out_path = os.path.join(work, "ray.csv")
            out = run(TRACKLAB, "profile", "--volume", spec, "--view", view, "--ray",
                      f"{u!r},{v!r}", "--out", out_path)
            check(out.returncode == 0, f"{label} {view} {u},{v}: {out.stderr}")
            if out.returncode:
                continue
            knots = read_profile(out_path)
            z, mu = knots[:, 0], knots[:, 1]
            check(z[0] == 0 and z[-1] == 1 and np.all(np.diff(z) > 0),
                  f"{label} {view}: z not strictly increasing from 0 to 1")
            o, d = view_ray(grid, view, u, v)
            length = np.abs(d).max()
            t = rng.uniform(size=200)
            index = np.array([to_index(grid, o + ti * d) for ti in t])
            want = length * trilinear(dense, origin, index)
            error = np.abs(np.interp(t, z, mu) - want).max() / (length * dense.max())
            depth = reference_depth(grid, dense, origin, o, d, 0.0, 1.0)
            trapezoids = np.sum(np.diff(z) * (mu[1:] + mu[:-1]) / 2)
            depth_error = abs(trapezoids - depth) / max(depth, 1e-300)
            check(error <= 1e-9, f"{label} {view} {u},{v}: profile differs from L mu by {error:.3g}")
            check(depth_error <= 1e-9 or depth == trapezoids,
                  f"{label} {view} {u},{v}: profile depth {trapezoids!r}, exact {depth!r}")
            worst_mu, worst_depth = max(worst_mu, error), max(worst_depth, depth_error)
    out = run(TRACKLAB, "render", "--profile", out_path, "--transmittance", "none", "--size",
              "4x4", "--samples", "64", "--mubar", "1:2", "--mu-c", "0:1", "--dry-run")
    check(out.returncode == 0, f"{label}: render refuses the exported profile: {out.stderr}")
    print(f"{label}: 18 rays exported; largest |profile - L mu| / (L max) {worst_mu:.3g}, "
          f"largest relative depth difference {worst_depth:.3g}")


def expect_refusal(args, wanted, label):
    try:
        out = run(*args)
    except subprocess.TimeoutExpired:
        check(False, f"{label}: no answer within {TIMEOUT} s")
        return
    lines = out.stderr.strip().splitlines()
    check(out.returncode == 2 and len(lines) == 1 and wanted in out.stderr and not out.stdout,
          f"{label}: want exit 2 and one line with '{wanted}', got {out.returncode}: "
          f"{out.stderr.strip()!r} stdout {out.stdout!r}")


def main():
    with tempfile.TemporaryDirectory() as work:
        return run_all(work)


def run_all(work):
    good = os.path.join(work, "good.vdb")
    grids = [random_grid("density"), random_grid("half", half=True)]
    vdb.write(good, grids)
    # What the file holds (the half grid rounded to half), read back by the library itself.
    stored = {g.name: g for g in vdb.readAll(good)[0]}
    check_listing(good, stored.values())
    queries = random_queries(stored["density"])
    vdb_depths = check_reference(good, stored["density"], "density", queries)
    check_reference(good + ":half", stored["half"], "half (float as half on disk)")

    nano = os.path.join(work, "density.nvdb")
    out = run(FIXTURES, "nanovdb", good, "density", nano)
    check(out.returncode == 0, f"converting to NanoVDB: {out.stderr}")
    check_listing(nano, [stored["density"]])
    nano_depths = check_reference(nano, stored["density"], "density as NanoVDB", queries)
    check(len(nano_depths) == len(vdb_depths) and
          np.allclose(nano_depths, vdb_depths, rtol=1e-12, atol=0),
          "the NanoVDB conversion answers differently from the OpenVDB file")

    double = os.path.join(work, "double.vdb")
    check(run(FIXTURES, "double", double).returncode == 0, "writing the double grid")
    out = run(TRACKLAB, "volumes", double + ":density")
    check(out.returncode == 0 and "type double" in out.stdout and
          "grid 'density' is double: loaded as float" in out.stderr,
          f"a double grid loads with a note: {out.returncode} {out.stdout} {out.stderr}")
    # A process reads its volume once, however many questions it asks of it: an image's
    # rays and its grid lookups (and advise's runs, one per estimator) print one note.
    out = run(TRACKLAB, "render", "--volume", double + ":density", "--size", "4x4",
              "--samples", "1024", "--lookup", "grid", "--csv", os.path.join(work, "d.csv"))
    check(out.returncode == 0 and out.stderr.count("loaded as float") == 1,
          f"the double grid read once by an image with grid lookups: {out.stderr}")

    # The built-ins written through OpenVDB: read back, they are the built-ins bit for bit,
    # and pyopenvdb's reference agrees with them.
    for name in ("sphere", "cloud", "slab"):
        made = os.path.join(work, name + ".vdb")
        out = run(TRACKLAB, "volumes", "make", name, "--out", made)
        check(out.returncode == 0 and not out.stdout and not out.stderr,
              f"volumes make {name}: {out.returncode} {out.stdout} {out.stderr}")
        grid = vdb.read(made, "density")
        check_listing(made, [grid])
        queries = random_queries(grid, rays=200, points=500)
        from_file = check_reference(made, grid, f"{name} written by 'volumes make'", queries)
        builtin = check_reference(name, grid, f"built-in {name}", queries)
        check(np.array_equal(from_file, builtin), f"{name}: the file answers differently")
    expect_refusal([TRACKLAB, "volumes", "make", "ball", "--out", os.path.join(work, "b.vdb")],
                   "no built-in volume 'ball' (sphere, cloud, slab)", "make an unknown built-in")
    expect_refusal([TRACKLAB, "volumes", "make", "cloud", "--out", os.path.join(work, "c.nvdb")],
                   "name the OpenVDB file FILE.vdb", "make into a .nvdb")
    expect_refusal([TRACKLAB, "volumes", "make", "cloud", "--out",
                    os.path.join(work, "absent", "c.vdb")], "its directory does not exist",
                   "make into a missing directory")

    # Rays as profiles: the built-ins and an axis-aligned grid with its own scale per axis
    # and an offset; the sheared grid's rays are cubic between planes, which no z,mu
    # profile holds: refused.
    aligned = os.path.join(work, "aligned.vdb")
    g = random_grid("density", shape=(7, 5, 9), offset=(3, -2, 5))
    g.transform = vdb.createLinearTransform([[0.05, 0, 0, 0], [0, 0.08, 0, 0], [0, 0, 0.03, 0],
                                             [0.1, -0.3, 0.2, 1]])
    vdb.write(aligned, [g])
    check_profiles(aligned, vdb.read(aligned, "density"), "axis-aligned grid", work)
    for name in ("slab", "cloud"):
        check_profiles(name, vdb.read(os.path.join(work, name + ".vdb"), "density"),
                       f"built-in {name}", work)
    ray_csv = os.path.join(work, "refused.csv")
    for args, wanted in (
            (["--volume", good, "--view", "+z", "--ray", "0.5,0.5"],
             "cubic between voxel-centre planes"),
            (["--volume", "slab", "--view", "+z", "--ray", "0.5,1.5"],
             "U and V must lie in [0, 1]"),
            (["--volume", "slab", "--view", "z", "--ray", "0.5,0.5"],
             "give +x, -x, +y, -y, +z or -z"),
            (["--view", "+z", "--ray", "0.5,0.5"], "--view is an option of a volume's medium: give --volume")):
        expect_refusal([TRACKLAB, "profile", *args, "--out", ray_csv], wanted,
                       f"profile {' '.join(args)}")
        check(not os.path.exists(ray_csv), f"profile {' '.join(args)} left {ray_csv}")

    bad = os.path.join(work, "bad.vdb")
    vdb.write(bad, bad_grids())
    out = run(TRACKLAB, "volumes", bad)
    check(out.returncode == 0 and len(out.stdout.splitlines()) == 6 and
          "not linear" in out.stdout, f"listing every grid of bad.vdb: {out.stdout}{out.stderr}")
    for spec, wanted in (("negative", "has 1 negative, infinite or NaN voxels, the first at "
                          "(2, 2, 3) (-0.5)"),
                         ("nan", "has 1 negative, infinite or NaN voxels, the first at (2, 2, 3)"),
                         ("empty", "grid 'empty' is empty"),
                         ("foggy", "has background 0.5; only background 0"),
                         ("velocity", "holds vec3s values, not a scalar density"),
                         ("frustum", "transform; only linear transforms are supported"),
                         ("missing", "no grid 'missing' (the file has: empty, foggy, frustum, "
                          "nan, negative, velocity)")):
        expect_refusal([TRACKLAB, "volumes", f"{bad}:{spec}"], wanted, f"grid {spec}")
        expect_refusal([PROBE, f"{bad}:{spec}"], wanted, f"probe, grid {spec}")

    text = os.path.join(work, "notes.vdb")
    with open(text, "w") as f:
        f.write("not a volume\n")
    expect_refusal([TRACKLAB, "volumes", text], "not an OpenVDB (.vdb) or NanoVDB (.nvdb) file",
                   "a text file")
    expect_refusal([TRACKLAB, "volumes", os.path.join(work, "absent.vdb")],
                   "no such volume file, and not a built-in volume (sphere, cloud, slab)",
                   "a missing file")
    data = open(good, "rb").read()
    for keep in (9, 40, 70, 130, len(data) // 3, len(data) // 2, len(data) - 100, len(data) - 1):
        cut = os.path.join(work, f"cut{keep}.vdb")
        with open(cut, "wb") as f:
            f.write(data[:keep])
        for args in ([TRACKLAB, "volumes", cut], [TRACKLAB, "volumes", cut + ":density"]):
            expect_refusal(args, "", f"{' '.join(args[1:])} (truncated to {keep} bytes)")
    nano_data = open(nano, "rb").read()
    for keep in (12, len(nano_data) // 2, len(nano_data) - 1):
        cut = os.path.join(work, f"cut{keep}.nvdb")
        with open(cut, "wb") as f:
            f.write(nano_data[:keep])
        expect_refusal([TRACKLAB, "volumes", cut + ":density"], "NanoVDB cannot read it",
                       f"NanoVDB truncated to {keep} bytes")

    return check.finish()


if __name__ == "__main__":
    sys.exit(main())
