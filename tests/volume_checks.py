"""What the volume tests under Debian's system Python share (its python3-openvdb is built
for that Python, not the project's environment): the libraries or a skip, and the checks'
tally."""
import math
import os
import sys


def require_libraries():
    """numpy and pyopenvdb, or exit: skipped (77), or failed where CI is set, since
    scripts/test installs them."""
    try:
        import numpy
        import pyopenvdb
    except ImportError as missing:
        print(f"skipped: {missing} (Debian: python3-openvdb, python3-numpy)")
        sys.exit(1 if os.environ.get("CI") else 77)
    return numpy, pyopenvdb


class Checks:
    """check(condition, message) counts a pass or prints the failure; finish() prints the
    tally and returns the exit status."""

    def __init__(self):
        self.passed = 0
        self.failures = []

    def __call__(self, condition, message):
        if condition:
            self.passed += 1
        else:
            self.failures.append(message)
            print("FAIL:", message, file=sys.stderr)

    def finish(self):
        print(f"{self.passed} passed, {len(self.failures)} failed")
        return 1 if self.failures else 0


def ray_knots(grid, axis, sign, u, v, scale, nearest=False):
    """z and mu of the ray: the view's image across the active box widened by one voxel
    centre on each side (the trilinear support), 0,0 at the top left; the image's axes the
    other two in cyclic order (for z: x, y; for x: y, z; for y: z, x). Trilinear: mu is
    linear between the voxel centres, the knots; nearest: the voxel whose cube holds the
    point, a step function, two knots at each face where the value changes."""
    import numpy as np

    lo, hi = (np.array(b) for b in grid.evalActiveVoxelBoundingBox())
    lo, hi = lo - 1, hi + 1
    dense = np.zeros(hi - lo + 1, dtype=np.float32)
    grid.copyToArray(dense, ijk=tuple(int(c) for c in lo))
    dense = dense.astype(np.float64)
    a = np.array(grid.transform.indexToWorld((1.0, 1.0, 1.0))) - np.array(
        grid.transform.indexToWorld((0.0, 0.0, 0.0)))
    b = np.array(grid.transform.indexToWorld((0.0, 0.0, 0.0)))
    w_lo, w_hi = np.minimum(a * lo + b, a * hi + b), np.maximum(a * lo + b, a * hi + b)
    first, second = (axis + 1) % 3, (axis + 2) % 3
    point = np.zeros(3)
    point[first] = (w_lo[first] + u * (w_hi[first] - w_lo[first]) - b[first]) / a[first]
    point[second] = (w_hi[second] - v * (w_hi[second] - w_lo[second]) - b[second]) / a[second]
    count = int(hi[axis] - lo[axis]) + 1
    forward = (sign > 0) == (a[axis] > 0)
    along = np.arange(count) if forward else np.arange(count)[::-1]
    mu = np.zeros(count)
    f = point - lo
    length = w_hi[axis] - w_lo[axis]
    if nearest:
        return step_knots(dense, f, axis, first, second, along, length * scale)
    base = np.floor(f).astype(int)
    frac = f - base
    for dj in (0, 1):
        for dk in (0, 1):
            idx = [None] * 3
            idx[first], idx[second] = base[first] + dj, base[second] + dk
            weight = (frac[first] if dj else 1 - frac[first]) * (
                frac[second] if dk else 1 - frac[second])
            if 0 <= idx[first] < dense.shape[first] and 0 <= idx[second] < dense.shape[second]:
                line = dense[tuple(idx[k] if k != axis else slice(None) for k in range(3))]
                mu += weight * line[along]
    z = np.arange(count) / (count - 1)
    return z, length * scale * mu


def step_knots(dense, f, axis, first, second, along, unit):
    """The nearest voxels along the ray at box coordinates f across it: voxel j of the line
    (0 .. count - 1, in the ray's order) holds z in [(j - 1/2), (j + 1/2)] / (count - 1)."""
    import numpy as np

    count = len(along)
    values = np.zeros(count)
    idx = [None] * 3
    idx[first], idx[second] = (int(np.floor(f[k] + 0.5)) for k in (first, second))
    if 0 <= idx[first] < dense.shape[first] and 0 <= idx[second] < dense.shape[second]:
        values = unit * dense[tuple(idx[k] if k != axis else slice(None) for k in range(3))][along]
    z, mu = [0.0], [values[0]]
    for j in range(1, count):
        if values[j] != values[j - 1]:
            face = (j - 0.5) / (count - 1)
            z += [face, face]
            mu += [values[j - 1], values[j]]
    return np.array(z + [1.0]), np.array(mu + [values[-1]])


def camera_ray_index(grid, eye, target, fov, u, v):
    """A pinhole camera's ray through (u, v) in the grid's index space: from the eye towards
    forward + (2u - 1) s right + (1 - 2v) s up (s = tan(fov / 2), up +y, or +z where the camera
    looks along y), cut to the support (the active box widened by one voxel). Returns
    (o, d, enter, leave, world length of the cut, the active voxels as a dense array, the
    array's first index), or None where the ray misses the support."""
    import numpy as np

    eye, target = np.array(eye, dtype=float), np.array(target, dtype=float)
    forward = (target - eye) / np.linalg.norm(target - eye)
    up = np.array([0.0, 0.0, 1.0]) if abs(forward[1]) > 0.999 else np.array([0.0, 1.0, 0.0])
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    spread = math.tan(math.radians(fov) / 2)
    direction = forward + (2 * u - 1) * spread * right + (1 - 2 * v) * spread * up
    o = np.array(grid.transform.worldToIndex(tuple(eye)))
    d = np.array(grid.transform.worldToIndex(tuple(eye + direction))) - o
    lo, hi = (np.array(b, dtype=float) for b in grid.evalActiveVoxelBoundingBox())
    box_lo, box_hi = lo - 1, hi + 1
    enter, leave = 0.0, math.inf
    for a in range(3):
        if d[a] == 0:
            if not box_lo[a] <= o[a] <= box_hi[a]:
                return None
            continue
        ta, tb = sorted(((box_lo[a] - o[a]) / d[a], (box_hi[a] - o[a]) / d[a]))
        enter, leave = max(enter, ta), min(leave, tb)
    if not enter < leave:
        return None
    ilo = np.array(lo, dtype=int)
    dense = np.zeros(np.array(hi, dtype=int) - ilo + 1, dtype=np.float32)
    grid.copyToArray(dense, ijk=tuple(int(c) for c in ilo))
    length = np.linalg.norm(direction) * (leave - enter)
    return o, d, enter, leave, length, dense, ilo


def plane_cuts(o, d, enter, leave, offset):
    """The t in (enter, leave) where the ray crosses a plane at a whole index coordinate
    plus offset (0: voxel centres, 0.5: voxel faces), with the ends, sorted."""
    import numpy as np

    cuts = [enter, leave]
    for a in range(3):
        if d[a] == 0:
            continue
        pa, pb = sorted((o[a] + enter * d[a], o[a] + leave * d[a]))
        for plane in np.arange(math.floor(pa + offset) + 1 - offset, pb, 1.0):
            t = (plane - o[a]) / d[a]
            if enter < t < leave:
                cuts.append(t)
    return np.unique(cuts)


def camera_ray_knots(grid, eye, target, fov, u, v, scale, with_length=False):
    """z and mu of a pinhole camera's ray through (u, v) (camera_ray_index) with the
    nearest-voxel filter, constant between crossings of the voxels' faces; z = 0 to 1 across
    the cut, mu times its world length (returned too with_length). A ray that misses the
    support: mu = 0."""
    import numpy as np

    ray = camera_ray_index(grid, eye, target, fov, u, v)
    if ray is None:
        return (np.array([0.0, 1.0]), np.zeros(2)) + ((0.0,) if with_length else ())
    o, d, enter, leave, length, dense, ilo = ray
    cuts = plane_cuts(o, d, enter, leave, 0.5)
    values = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        voxel = np.floor(o + 0.5 * (a + b) * d + 0.5).astype(int) - ilo
        inside = np.all(voxel >= 0) and np.all(voxel < dense.shape)
        values.append(scale * length * float(dense[tuple(voxel)]) if inside else 0.0)
    z, mu = [0.0], [values[0]]
    for k in range(1, len(values)):
        if values[k] != values[k - 1]:
            at = (cuts[k] - enter) / (leave - enter)
            z += [at, at]
            mu += [values[k - 1], values[k]]
    knots = (np.array(z + [1.0]), np.array(mu + [values[-1]]))
    return knots + ((length,) if with_length else ())


def camera_ray_trilinear(grid, eye, target, fov, u, v, scale):
    """The trilinear mu of a pinhole camera's ray through (u, v) (camera_ray_index), z = 0
    to 1 across the cut and mu times its world length: (pieces, mu) with pieces the z where the
    ray crosses a voxel-centre plane (with 0 and 1; mu is a cubic between consecutive ones) and
    mu(z) for an array of z, interpolated here from the voxels; None where the ray misses the
    support."""
    import numpy as np

    ray = camera_ray_index(grid, eye, target, fov, u, v)
    if ray is None:
        return None
    o, d, enter, leave, length, dense, ilo = ray
    cuts = plane_cuts(o, d, enter, leave, 0.0)
    padded = np.pad(dense.astype(float), 2)  # the background around the voxels

    def mu(z):
        shape = np.shape(z)
        t = enter + np.ravel(np.asarray(z, dtype=float)) * (leave - enter)
        q = o[None, :] + t[:, None] * d[None, :] - ilo[None, :] + 2
        base = np.floor(q).astype(int)
        f = q - base
        total = np.zeros(len(t))
        for corner in range(8):
            bit = np.array([corner & 1, corner >> 1 & 1, corner >> 2 & 1])
            weight = np.prod(np.where(bit[None, :] == 1, f, 1 - f), axis=1)
            at = base + bit[None, :]
            total += weight * padded[at[:, 0], at[:, 1], at[:, 2]]
        return (scale * length * total).reshape(shape)

    return (cuts - enter) / (leave - enter), mu


def read_csv_knots(text):
    """The knots of `tracklab profile`'s CSV (z,mu) as an array of shape (2, n)."""
    import numpy as np

    rows = [line.split(",") for line in text.splitlines() if line and line[0] != "#"]
    assert rows[0] == ["z", "mu"], rows[0]
    return np.array([[float(x) for x in r] for r in rows[1:]]).T
