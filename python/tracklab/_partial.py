"""The partial-result format (.tlp, host/io/partial.h): exact statistics of a run or a
part of one. Little-endian:

  8 bytes magic "\\x89TLP\\r\\n\\x1a\\n", u32 version (1 a plane run's, 2 an image run's),
  u32 H, H bytes of a flat JSON header (zeros to a multiple of 8), count x (u32 plane
  index, u32 flags: bit 0 double precision), knot_count x (f64 z, f64 g), count x
  slot_count records (the blocks, configuration-major), count records (the tail, where
  has_tail), snapshot_count x count records, then in version 2 the rays section: count x
  (u32 K knots, u32 S segments), then ray_values f64: per configuration K z, K g and, where
  S > 0, S + 1 boundaries, S majorants, S controls; last a u32 CRC-32 of every byte before
  it. A record: u64 count, lookups, nonfinite, truncated; f64 mean, m2, m3, m4; and where
  the header's record_bytes is 80 (an image run's rays with majorant segments) u64
  crossings and the sum of their squares.

The final statistics of a configuration are its blocks folded left to right with the
pairwise formulas, then the tail (tracklab.moments.fold).
"""

import json
import struct
import zlib

import numpy as np

from .errors import InputError
from .metadata import typed
from .moments import FIELDS, RECORD_DTYPE, RECORD_DTYPE_CROSSINGS, Moments, fold
from .profiles import cubic_depth
from .render import Render, index_columns

MAGIC = b"\x89TLP\r\n\x1a\n"
VERSIONS = (1, 2)  # a plane run's, an image run's (with its rays)


def read_partial(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read the partial result: {e.strerror}") from None
    if len(data) < 24 or data[:8] != MAGIC:
        raise InputError(f"{path}: not a tracklab partial result (no magic)")
    version, hlen = struct.unpack_from("<II", data, 8)
    if version not in VERSIONS:
        raise InputError(f"{path}: partial-result format version {version}, this reader "
                         f"knows {', '.join(map(str, VERSIONS))}")
    if struct.unpack_from("<I", data, len(data) - 4)[0] != zlib.crc32(data[:-4]):
        raise InputError(f"{path}: checksum mismatch (the file is damaged or truncated)")
    try:
        header = json.loads(data[16:16 + hlen].decode("utf-8"))
        count, slots = _whole(header["count"]), _whole(header["slot_count"])
        knots = _whole(header["knot_count"])
        has_tail = _whole(header["has_tail"])
        snaps = [_whole(s) for s in header["snapshots"]]
        image = version == 2
        dtype = {d.itemsize: d for d in (RECORD_DTYPE, RECORD_DTYPE_CROSSINGS)}.get(
            _whole(header.get("record_bytes", 64)))
        if dtype is None or (dtype is RECORD_DTYPE_CROSSINGS and not image):
            raise ValueError("record_bytes")
        ray_values = _whole(header["ray_values"]) if image else 0
        if image != (header.get("medium") == "image"):
            raise ValueError("medium")
    except (ValueError, OverflowError, KeyError, TypeError, AttributeError,
            UnicodeDecodeError):
        raise InputError(f"{path}: its header is not readable or lacks fields") from None
    # The limits the C reader keeps (host/io/partial.c), checked before any size is computed.
    if not (0 < count <= 16384 * 16384 and 0 <= knots <= 1 << 24 and 0 <= slots <= 130
            and has_tail in (0, 1) and all(s > 0 for s in snaps)
            and (not image or 4 * count <= ray_values <= 1 << 34)):
        raise InputError(f"{path}: its header's count, knot_count, slot_count, has_tail, "
                         "snapshots or ray_values are out of range (damaged or crafted)")
    at = (16 + hlen + 7) // 8 * 8
    need = (at + count * 8 + knots * 16
            + count * (slots + has_tail + len(snaps)) * dtype.itemsize + 4
            + (count * 8 + ray_values * 8 if image else 0))
    if need != len(data):
        raise InputError(f"{path}: its length does not match its header (truncated?)")
    index_flags = np.frombuffer(data, dtype="<u4", count=2 * count, offset=at).reshape(-1, 2)
    at += count * 8
    knot_table = np.frombuffer(data, dtype="<f8", count=2 * knots, offset=at).reshape(-1, 2)
    at += knots * 16

    def records(n):
        nonlocal at
        r = np.frombuffer(data, dtype=dtype, count=n, offset=at)
        at += n * dtype.itemsize
        return r

    blocks = records(count * slots).reshape(count, slots)
    tail = records(count) if has_tail else None
    snapshot_records = [records(count) for _ in snaps]
    rays = _rays(path, data, at, count, ray_values) if image else None

    meta_items = [(k[5:], v) for k, v in header.items() if k.startswith("meta.")]
    if not meta_items:
        raise InputError(f"{path}: the header has no meta.* provenance (an older format?)")
    metadata = typed(meta_items)
    stub = Render(path, "tlp", metadata, {})
    h, w = stub.shape
    if count != h * w:
        raise InputError(f"{path}: {count} configurations for a {w} x {h} "
                         + ("tile" if stub.tile else "plane"))
    x0, _, y0, _ = stub.tile or (0, 0, 0, 0)
    plane_index = index_flags[:, 0].astype(np.int64)
    piy, pix = np.divmod(plane_index, stub.width)
    local = (piy - y0) * w + (pix - x0)
    if (pix < x0).any() or (pix >= x0 + w).any() or (piy < y0).any() or \
            (piy >= y0 + h).any() or len(np.unique(local)) != count:
        raise InputError(f"{path}: its configuration indices do not cover the "
                         + ("tile" if stub.tile else "plane") + " once each")
    order = np.argsort(local, kind="stable")

    final = fold([Moments.from_records(blocks[:, s]) for s in range(slots)],
                 Moments.from_records(tail) if tail is not None else None)
    final = _reorder(final, order)
    precision = np.where(index_flags[:, 0 + 1] & 1, 64, 32)[order]
    t = stub.transmittance
    cubic = header.get("profile_kind") == "cubic"  # an image's rays are all of its kind
    if rays is not None:  # an image: each pixel's own ray, exactly (linear or cubic pieces)
        rays = [rays[i] for i in order]
        depth = np.array([cubic_depth(z, g) if cubic else
                          float(np.sum(0.5 * (g[1:] + g[:-1]) * np.diff(z)))
                          for z, g, _, _, _ in rays])
        t = np.exp(-depth)
    columns, names = _columns(stub, final, precision, t)
    if rays is not None:
        columns.update({"T": t, "depth": depth})
        names += ["T", "depth"]
    if dtype is RECORD_DTYPE_CROSSINGS:
        columns.update({"crossings": final.crossings_per_sample(),
                        "crossings_variance": final.crossings_variance()})
        names += ["crossings", "crossings_variance"]
    snapshots = []
    for n, rec in zip(snaps, snapshot_records):
        m = _reorder(Moments.from_records(rec), order)
        snapshots.append((n, _columns(stub, m, precision, t)[0]))
    knots_zg = (knot_table[:, 0].copy(), knot_table[:, 1].copy()) if knots else None
    scale = header.get("profile_scale")
    r = Render(path, "tlp", metadata, columns, order=names, snapshots=snapshots,
               moments=final, knots=knots_zg,
               profile_scale=float(scale) if isinstance(scale, (int, float)) else None,
               cubic_knots=cubic)
    r.header = {k: v for k, v in header.items() if not k.startswith("meta.")}
    r.rays = rays  # an image's: (z, g, boundaries, majorants, controls) row by row
    return r


def _rays(path, data, at, count, values):
    """An image run's rays section, its counts checked against ray_values as the C reader
    checks them (host/io/partial.c); the values' own checks are the C reader's."""
    table = np.frombuffer(data, dtype="<u4", count=2 * count, offset=at).reshape(-1, 2)
    knots, segments = table[:, 0].astype(np.int64), table[:, 1].astype(np.int64)
    sizes = 2 * knots + np.where(segments > 0, 3 * segments + 1, 0)
    if (knots < 2).any() or (knots > 1 << 24).any() or (segments > 1 << 24).any() or \
            int(sizes.sum()) != values:
        raise InputError(f"{path}: its rays' knot and segment counts are out of range or do "
                         "not add up to its ray_values (damaged or crafted)")
    v = np.frombuffer(data, dtype="<f8", count=values, offset=at + count * 8)
    rays, start = [], 0
    for k, s, size in zip(knots, segments, sizes):
        z, g = v[start:start + k], v[start + k:start + 2 * k]
        b = v[start + 2 * k:start + 2 * k + s + 1] if s else v[:0]
        rate = v[start + 2 * k + s + 1:start + 2 * k + 2 * s + 1] if s else v[:0]
        control = v[start + 2 * k + 2 * s + 1:start + size] if s else v[:0]
        rays.append((z, g, b, rate, control))
        start += size
    return rays


def _whole(value):
    """A header number that must be a whole number (true and false are 1 and 0)."""
    if not isinstance(value, (int, float)) or value != value or int(value) != value:
        raise ValueError(value)
    return int(value)


def _reorder(m, order):
    return Moments(*(getattr(m, f)[order] for f in FIELDS))


def _columns(r, m, precision, transmittance):
    """The measured columns of the CSV, computed from the moments as core/result.c does
    (the closed-form ref_* columns and the z-scores against them need the C program)."""
    h, w = r.shape
    cols = index_columns(r)
    mean, variance, cost = m.result_mean(), m.variance(), m.cost()
    with np.errstate(all="ignore"):
        bias = mean - transmittance if transmittance is not None else np.full(h * w, np.nan)
        n = m.count.astype(np.float64)
        error = np.fmax(variance, n * bias * bias) if r.biased else variance
        cols.update({
            "samples": m.count.astype(np.int64),
            "mean": mean,
            "variance": variance,
            "cost": cost,
            "log10_variance": np.log10(variance),
            "efficiency": 1.0 / (error * cost),
            "bias": bias,
            "precision": precision,
            "relsd_variance": m.relsd_variance(),
            "skewness": m.skewness(),
            "nonfinite": m.nonfinite.astype(np.int64),
            "truncated": m.truncated.astype(np.int64),
            "lookups": m.lookups.astype(np.int64),
        })
    return cols, list(cols)
