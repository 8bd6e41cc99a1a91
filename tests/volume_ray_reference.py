"""A volume ray's medium against an independent reference: built-ins written as .vdb by
`tracklab volumes make`, read back with Debian's pyopenvdb; the ray's knots computed here
from the voxels (bilinear interpolation across the view, the voxel-centre planes along it;
for the nearest-voxel filter the voxel across it and its faces along it, also for a pinhole
camera's ray) against `tracklab profile`, and the closed forms of scripts/reference.py (numpy, no code
shared with the program) on those knots against the reference columns of `tracklab render
--volume` (tests/check_plane.c, 1e-9) for every estimator it covers; a trilinear camera ray
(cubic between the planes) the same way, on the cubic computed here; a rotated grid's image
against its closed forms.

    python3 volume_ray_reference.py TRACKLAB CHECK_PLANE REFERENCE_PY
"""
import importlib.util
import math
import os
import subprocess
import sys
import tempfile

from volume_checks import (Checks, camera_ray_knots, camera_ray_trilinear, ray_knots,
                           read_csv_knots, require_libraries)

np, vdb = require_libraries()
TRACKLAB, CHECK_PLANE, REFERENCE = sys.argv[1:4]
sys.path.insert(0, os.path.dirname(os.path.abspath(REFERENCE)))  # its own modules
spec = importlib.util.spec_from_file_location("reference", REFERENCE)
reference_py = importlib.util.module_from_spec(spec)
spec.loader.exec_module(reference_py)
check = Checks()


def run(*args):
    return subprocess.run(args, capture_output=True, text=True, timeout=600)


# Estimators scripts/reference.py covers, with their plane (x range, y range, size) in units
# of the ray's mu_max.
PLANES = {
    "rrt": ("--mubar", (0.3, 2.0), "--mu-c", (0.0, 1.0), "6x5"),
    "weighted-delta": ("--mubar", (0.3, 2.0), "--mu-c", (0.0, 1.0), "6x5"),
    "next-flight": ("--mubar", (0.3, 2.0), "--mu-c", (0.0, 1.0), "6x5"),
    "delta": ("--mubar", (1.0, 3.0), None, None, "6x1"),
    "ray-marching": ("--steps", None, None, None, "8x1"),
    "jackknife": ("--steps", None, None, None, "8x1"),
}

with tempfile.TemporaryDirectory() as work:
    # The last three with the nearest-voxel filter, their points off the voxels' faces, the
    # last a pinhole camera's ray (axis "camera", its eye, target and angle for the sign).
    cases = [("cloud", 2, 1, 0.5, 0.5, 4.0, False), ("cloud", 0, -1, 0.35, 0.6, 3.0, False),
             ("slab", 2, 1, 0.3, 0.7, 1.0, False), ("slab", 1, -1, 0.5, 0.45, 2.0, False),
             ("cloud", 2, 1, 0.37, 0.61, 4.0, True), ("slab", 1, -1, 0.3, 0.42, 2.0, True),
             ("cloud", "camera", ((2.2, 0.9, 1.6), (0.5, 0.5, 0.5), 35.0), 0.6, 0.45, 3.0, True)]
    for case, (name, axis, sign, u, v, scale, nearest) in enumerate(cases):
        path = os.path.join(work, name + ".vdb")
        if not os.path.exists(path):
            made = run(TRACKLAB, "volumes", "make", name, "--out", path)
            check(made.returncode == 0, f"volumes make {name}: {made.stderr}")
        grid = vdb.read(path, "density")
        if axis == "camera":
            eye, target, fov = sign
            spec = ",".join(map(repr, eye)) + ":" + ",".join(map(repr, target)) + f":{fov!r}"
            view, looking = "camera " + spec, ["--camera", spec]
            z, mu = camera_ray_knots(grid, eye, target, fov, u, v, scale)
        else:
            view = ("+" if sign > 0 else "-") + "xyz"[axis]
            looking = ["--view", view]
            z, mu = ray_knots(grid, axis, sign, u, v, scale, nearest)
        medium = ["--volume", path, *looking, "--ray", f"{u},{v}", "--density-scale",
                  str(scale)] + (["--filter", "nearest"] if nearest else [])
        exported = run(TRACKLAB, "profile", *medium)
        check(exported.returncode == 0, f"profile {medium}: {exported.stderr}")
        theirs = read_csv_knots(exported.stdout)
        # The camera's crossings come from its own arithmetic here, the views' exactly.
        z_tolerance = 1e-12 if axis == "camera" else 1e-15
        same_z = theirs.shape == (2, len(z)) and np.max(np.abs(theirs[0] - z)) <= z_tolerance
        check(same_z and np.max(np.abs(theirs[1] - mu)) <= 1e-12 * np.max(mu),
              f"{name} {view} {u},{v}{' nearest' if nearest else ''}: knots differ from the "
              f"voxels' "
              f"({theirs.shape}, largest difference "
              f"{np.max(np.abs(theirs[1] - mu)) if same_z else 'n/a'})")
        knots = os.path.join(work, "knots.csv")
        with open(knots, "w") as f:
            f.write("z,mu\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(z, mu)))
        top = float(np.max(mu))
        # Each estimator on every other case: on both volumes, one view of each (every
        # case's knots are compared above; the planes took most of the test's time).
        for j, (estimator, (x_option, x_range, y_option, y_range, size)) in enumerate(
                PLANES.items()):
            if (j + case) % 2:
                continue
            axes = []
            if x_range:
                axes += [x_option, f"{x_range[0] * top!r}:{x_range[1] * top!r}"]
            else:
                axes += [x_option, "1:8"]
            if y_range:
                axes += [y_option, f"{y_range[0] * top!r}:{y_range[1] * top!r}"]
            reference = os.path.join(work, "reference.csv")
            plane = os.path.join(work, "plane.csv")
            ref = run(sys.executable, REFERENCE, "--estimator", estimator, "--profile", knots,
                      "--transmittance", "none", "--size", size, "--samples", "20000",
                      *axes, "--out", reference)
            got = run(TRACKLAB, "render", "-q", "--estimator", estimator, *medium, "--size",
                      size, "--samples", "20000", "--seed", "11", *axes, "--csv", plane)
            compared = run(CHECK_PLANE, plane, reference) if ref.returncode == 0 and \
                got.returncode == 0 else None
            check(compared is not None and compared.returncode == 0,
                  f"{estimator} on {name} {view} {u},{v}: "
                  f"{ref.stderr[-300:]}{got.stderr[-300:]}"
                  f"{(compared.stdout + compared.stderr)[-600:] if compared else ''}")

    # A pinhole camera's ray with trilinear interpolation: cubic between the voxel-centre
    # planes, which `tracklab profile` does not write as z,mu knots; its planes against
    # scripts/reference.py on the cubic computed here from the voxels.
    path = os.path.join(work, "cloud.vdb")
    eye, target, fov, u, v, scale = (2.2, 0.9, 1.6), (0.5, 0.5, 0.5), 35.0, 0.6, 0.45, 3.0
    spec = ",".join(map(repr, eye)) + ":" + ",".join(map(repr, target)) + f":{fov!r}"
    medium = ["--volume", path, "--camera", spec, "--ray", f"{u},{v}", "--density-scale",
              str(scale)]
    out = os.path.join(work, "never.csv")
    refused = run(TRACKLAB, "profile", *medium, "--out", out)
    check(refused.returncode == 2 and len(refused.stderr.splitlines()) == 1 and
          "cubic between voxel-centre planes" in refused.stderr and not os.path.exists(out),
          f"profile of a trilinear camera ray: exit {refused.returncode}, {refused.stderr}")
    pieces, mu = camera_ray_trilinear(vdb.read(path, "density"), eye, target, fov, u, v, scale)
    edges = np.union1d(pieces, np.linspace(0.0, 1.0, reference_py.QUAD_PANELS + 1))
    fine = mu(np.linspace(0.0, 1.0, 200001))
    profile = reference_py.Profile(mu=mu, edges=edges, mu_min=float(fine.min()),
                                mu_max=float(fine.max()))
    top = profile.mu_max
    for estimator in ("rrt", "next-flight", "delta", "jackknife"):
        x_option, x_range, y_option, y_range, size = PLANES[estimator]
        e = reference_py.ESTIMATORS[estimator]
        x = (x_range[0] * top, x_range[1] * top) if x_range else (1.0, 8.0)
        y = (y_range[0] * top, y_range[1] * top) if y_range else None
        width, height = (int(n) for n in size.split("x"))
        table, _ = reference_py.plane_table(e, profile, (width, height), x, y, 20000)
        ours = os.path.join(work, "reference.csv")
        reference_py.write_csv(ours, e, table)
        axes = [x_option, f"{x[0]!r}:{x[1]!r}"] + ([y_option, f"{y[0]!r}:{y[1]!r}"] if y else [])
        plane = os.path.join(work, "plane.csv")
        got = run(TRACKLAB, "render", "-q", "--estimator", estimator, *medium, "--size", size,
                  "--samples", "20000", "--seed", "11", *axes, "--csv", plane)
        compared = run(CHECK_PLANE, plane, ours) if got.returncode == 0 else None
        check(compared is not None and compared.returncode == 0,
              f"{estimator} on the trilinear camera ray {u},{v}: {got.stderr[-300:]}"
              f"{(compared.stdout + compared.stderr)[-600:] if compared else ''}")

    # A rotated grid: its views' rays cross the voxel-centre planes of every axis, so they
    # are cubic tables too; the means keep to their closed forms, and no z,mu profile of them
    # is written.
    rotated = vdb.FloatGrid()
    rotated.name = "density"
    rotated.getAccessor().setValueOn((1, 2, 3), 1.0)
    rotated.getAccessor().setValueOn((2, 2, 3), 0.5)
    c, s = 0.1 * math.cos(0.5), 0.1 * math.sin(0.5)  # 0.5 rad about x: +z rays cross planes
    rotated.transform = vdb.createLinearTransform(
        [[0.1, 0.0, 0.0, 0.0], [0.0, c, s, 0.0], [0.0, -s, c, 0.0], [0.0, 0.0, 0.0, 1.0]])
    path = os.path.join(work, "rotated.vdb")
    vdb.write(path, grids=[rotated])
    image = os.path.join(work, "rotated.csv")
    rendered = run(TRACKLAB, "render", "-q", "--volume", path, "--density-scale", "40",
                   "--size", "6x6", "--samples", "20000", "--csv", image)
    compared = run(CHECK_PLANE, image) if rendered.returncode == 0 else None
    check(compared is not None and compared.returncode == 0,
          f"a rotated grid's image: exit {rendered.returncode}, {rendered.stderr[-300:]}"
          f"{(compared.stdout + compared.stderr)[-600:] if compared else ''}")
    refused = run(TRACKLAB, "profile", "--volume", path, "--out", out)
    check(refused.returncode == 2 and len(refused.stderr.splitlines()) == 1 and
          "cubic between voxel-centre planes" in refused.stderr and not os.path.exists(out),
          f"profile of a rotated grid's ray: exit {refused.returncode}, {refused.stderr}")

sys.exit(check.finish())
