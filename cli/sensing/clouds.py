"""Point clouds: reading files, the table removed, the object's cluster, normals.

A depth image back-projects to world points (:meth:`cli.sensing.sensors.Camera.back_project`);
a user's cloud comes from a PLY, ``.xyz`` text or ``.npy`` file (N x 3 metres, z up). Then:

1. **table removal**: the table's height is known (``table_z``); a RANSAC plane through the
   cloud checks it: a horizontal plane within 2 cm of it is taken as the measured table
   height, and everything within a noise-based margin above it is dropped;
2. **the object** is the largest connected cluster of occupied 1 cm voxels (outliers and
   stray table fringes fall away);
3. **normals** by principal components of each point's nearest neighbours, turned away from
   the cloud's centre (all three shapes are convex).

>>> import numpy as np
>>> rng = np.random.default_rng(0)
>>> table = np.c_[rng.uniform(-0.2, 0.2, (500, 2)), np.zeros(500)]
>>> ball = rng.normal(size=(400, 3)); ball = 0.04 * ball / np.linalg.norm(ball, axis=1)[:, None]
>>> ball = ball[ball[:, 2] > -0.03] + [0, 0, 0.04]
>>> cloud = object_cloud(np.vstack([table, ball]), sigma=0.001)
>>> len(cloud.points) > 300, round(cloud.table_z, 3)
(True, 0.0)
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cli.sensing import SensingError, require

__all__ = ["Cloud", "MIN_POINTS", "object_cloud", "estimate_normals", "read_cloud",
           "check_points", "table_plane"]

#: Fewer object points than this is no view of an object.
MIN_POINTS = 30
#: Points kept for fitting (a seeded subsample of larger clusters).
MAX_POINTS = 1500
_VOXEL = 0.01
_NEIGHBOURS = 24


@dataclass(frozen=True)
class Cloud:
    """The object's points (N, 3), their unit normals, and the table height used."""

    points: np.ndarray
    normals: np.ndarray
    table_z: float
    table_checked: bool


def check_points(points: np.ndarray, where: str) -> np.ndarray:
    """``points`` as a finite (N, 3) float array with at least :data:`MIN_POINTS` rows, or a
    :class:`SensingError` naming ``where``."""
    array = np.asarray(points, dtype=float)
    if array.ndim != 2 or array.shape[1] != 3:
        raise SensingError(f"{where}: expected N x 3 coordinates (x, y, z in metres); "
                           f"got an array of shape {array.shape}")
    bad = ~np.isfinite(array).all(axis=1)
    if bad.any():
        raise SensingError(f"{where}: point {int(np.argmax(bad)) + 1} has a coordinate that "
                           "is not a finite number (NaN or inf); expected finite metres")
    if len(array) < MIN_POINTS:
        raise SensingError(f"{where}: {len(array)} points; expected at least {MIN_POINTS}")
    return array


def table_plane(points: np.ndarray, table_z: float, tol: float, rng: np.random.Generator,
                iterations: int = 60) -> float | None:
    """RANSAC: the height of the dominant plane if it is horizontal (within 5 degrees) and
    within 2 cm of ``table_z``, else ``None`` (no table in the cloud, or not where expected)."""
    if len(points) < 3:
        return None
    if len(points) > 3000:
        points = points[rng.choice(len(points), 3000, replace=False)]
    best, best_count = None, 0
    for _ in range(iterations):
        a, b, c = points[rng.choice(len(points), 3, replace=False)]
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n)
        if norm < 1e-12:
            continue
        n /= norm
        count = int((np.abs((points - a) @ n) < tol).sum())
        if count > best_count:
            best, best_count = (n, a), count
    if best is None:
        return None
    n, a = best
    if abs(n[2]) < math.cos(math.radians(5.0)):
        return None
    near = points[np.abs((points - a) @ n) < tol]
    height = float(np.median(near[:, 2]))
    return height if abs(height - table_z) < 0.02 else None


def _largest_cluster(points: np.ndarray, voxel: float) -> np.ndarray:
    """Mask of the points in the largest 26-connected cluster of occupied voxels."""
    from scipy import ndimage

    idx = np.floor((points - points.min(axis=0)) / voxel).astype(np.int64)
    shape = idx.max(axis=0) + 1
    if np.prod(shape) > 50_000_000:  # a huge sparse cloud: fall back to no clustering
        return np.ones(len(points), dtype=bool)
    grid = np.zeros(shape, dtype=bool)
    grid[tuple(idx.T)] = True
    labels, count = ndimage.label(grid, structure=np.ones((3, 3, 3)))
    if count <= 1:
        return np.ones(len(points), dtype=bool)
    point_labels = labels[tuple(idx.T)]
    sizes = np.bincount(point_labels, minlength=count + 1)
    sizes[0] = 0
    return point_labels == int(sizes.argmax())


def estimate_normals(points: np.ndarray, k: int = _NEIGHBOURS) -> np.ndarray:
    """Unit normals by PCA of each point's ``k`` nearest neighbours, pointing away from the
    cloud's centre."""
    from scipy.spatial import cKDTree

    k = min(k, len(points))
    _, nbr = cKDTree(points).query(points, k=k)
    local = points[nbr] - points[nbr].mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", local, local)
    _, vecs = np.linalg.eigh(cov)
    normals = vecs[:, :, 0]
    centre = points.mean(axis=0)
    flip = np.einsum("ij,ij->i", normals, points - centre) < 0
    normals[flip] *= -1
    return normals


def object_cloud(points: np.ndarray, sigma: float, table_z: float = 0.0,
                 seed: int = 0, where: str = "cloud") -> Cloud:
    """The object's cloud from raw world points (see the module docstring).

    Raises :class:`SensingError` when fewer than :data:`MIN_POINTS` object points remain
    (nothing above the table)."""
    require("scipy", what="point-cloud processing")
    rng = np.random.default_rng(seed)
    margin = max(0.003, 2.5 * sigma)
    measured = table_plane(points, table_z, max(0.002, 2.0 * sigma), rng)
    z0 = table_z if measured is None else measured
    above = points[points[:, 2] > z0 + margin]
    if len(above) < MIN_POINTS:
        raise SensingError(f"{where}: {len(above)} points above the table (z > "
                           f"{z0 + margin:.3f} m); expected at least {MIN_POINTS} object points")
    obj = above[_largest_cluster(above, _VOXEL)]
    if len(obj) < MIN_POINTS:
        raise SensingError(f"{where}: the largest cluster has {len(obj)} points; "
                           f"expected at least {MIN_POINTS}")
    extent = obj.max(axis=0) - obj.min(axis=0)
    if np.sort(extent)[-2] < 0.005:
        raise SensingError(f"{where}: the object points lie on a line "
                           f"(extent {extent.round(4).tolist()} m); expected a surface")
    if len(obj) > MAX_POINTS:
        obj = obj[np.sort(rng.choice(len(obj), MAX_POINTS, replace=False))]
    return Cloud(obj, estimate_normals(obj), z0, measured is not None)


# -- files --------------------------------------------------------------------------------
def read_cloud(path: str | Path) -> np.ndarray:
    """The points of a PLY (ASCII or binary), ``.xyz``/``.txt`` (x y z per line, more columns
    ignored) or ``.npy`` (N x 3) file, as a finite (N, 3) array; :class:`SensingError` for a
    file that is not one."""
    path = Path(path)
    where = str(path)
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            try:
                data = np.load(path, allow_pickle=False)
            except ValueError as exc:
                raise SensingError(f"{where}: not a numeric .npy array ({exc})") from None
        elif suffix == ".ply":
            data = _read_ply(path.read_bytes(), where)
        elif suffix in (".xyz", ".txt", ".pts", ".csv"):
            data = _read_xyz(path.read_text(encoding="utf-8", errors="strict"), where)
        else:
            raise SensingError(f"{where}: unknown cloud format {suffix or '(no extension)'!r}; "
                               "expected .ply, .xyz or .npy")
    except OSError as exc:
        raise SensingError(f"{where}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise SensingError(f"{where}: not a text .xyz file (not UTF-8)") from None
    if not np.issubdtype(np.asarray(data).dtype, np.number):
        raise SensingError(f"{where}: expected numbers, got an array of {np.asarray(data).dtype}")
    return check_points(data, where)


def _read_xyz(text: str, where: str) -> np.ndarray:
    rows = []
    for number, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line or line.startswith(("#", "//")):
            continue
        parts = line.replace(",", " ").split()
        if len(parts) < 3:
            raise SensingError(f"{where}:{number}: expected x y z, got {line[:40]!r}")
        try:
            rows.append([float(p) for p in parts[:3]])
        except ValueError:
            raise SensingError(f"{where}:{number}: expected numbers x y z, got {line[:40]!r}") from None
    return np.array(rows, dtype=float).reshape(-1, 3)


_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


def _read_ply(data: bytes, where: str) -> np.ndarray:
    if not data.startswith(b"ply"):
        raise SensingError(f"{where}: not a PLY file (it does not start with 'ply')")
    end = data.find(b"end_header")
    if end < 0:
        raise SensingError(f"{where}: PLY header has no end_header line")
    body_start = data.index(b"\n", end) + 1
    header = data[:end].decode("ascii", errors="replace").splitlines()
    fmt, count, props, element = None, None, [], None
    for number, line in enumerate(header, 1):
        words = line.split()
        if not words:
            continue
        if words[0] == "format" and len(words) >= 2:
            fmt = words[1]
        elif words[0] == "element" and len(words) >= 3:
            element = words[1]
            if element == "vertex":
                try:
                    count = int(words[2])
                except ValueError:
                    raise SensingError(f"{where}:{number}: bad vertex count {words[2]!r}") from None
        elif words[0] == "property" and element == "vertex":
            if words[1] == "list":
                raise SensingError(f"{where}:{number}: list properties on vertices are not supported")
            if len(words) < 3 or words[1] not in _PLY_TYPES:
                raise SensingError(f"{where}:{number}: unknown PLY property type in {line!r}")
            props.append((words[2], _PLY_TYPES[words[1]]))
        elif words[0] == "element" and count is not None and element != "vertex":
            pass
    names = [p[0] for p in props]
    if count is None or not {"x", "y", "z"} <= set(names):
        raise SensingError(f"{where}: PLY header declares no vertex element with x, y, z")
    body = data[body_start:]
    if fmt == "ascii":
        lines = body.decode("ascii", errors="replace").split("\n")[:count]
        try:
            table = np.array([[float(v) for v in ln.split()[:len(names)]] for ln in lines])
        except ValueError:
            raise SensingError(f"{where}: PLY vertex data is not numbers") from None
        if table.shape != (count, len(names)):
            raise SensingError(f"{where}: PLY declares {count} vertices with {len(names)} "
                               "properties; the data does not match")
        return table[:, [names.index(a) for a in "xyz"]]
    if fmt in ("binary_little_endian", "binary_big_endian"):
        order = "<" if fmt == "binary_little_endian" else ">"
        dtype = np.dtype([(n, order + t) for n, t in props])
        if len(body) < dtype.itemsize * count:
            raise SensingError(f"{where}: PLY declares {count} vertices but the file is too short")
        table = np.frombuffer(body, dtype=dtype, count=count)
        return np.stack([table[a].astype(float) for a in "xyz"], axis=1)
    raise SensingError(f"{where}: unknown PLY format {fmt!r}; expected ascii or binary")
