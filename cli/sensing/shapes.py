"""The three solids (sphere, box, cylinder) written once: ray hits, signed distance, normals.

The scene renders them, the fitting fits them: both read this one definition, so a rendered
object and a fitted model mean the same thing. A :class:`Solid` has a ``kind``, a ``center``
(world, metres), a rotation ``R`` (columns: the solid's axes in the world; a cylinder's axis
is its local z) and ``size``: ``(r,)`` for a sphere, the half extents ``(a, b, c)`` for a box,
``(r, h)`` (radius, half length) for a cylinder.

>>> import numpy as np
>>> ball = Solid("sphere", np.array([0.0, 0.0, 0.05]), np.eye(3), (0.05,))
>>> round(float(ball.sdf(np.array([[0.0, 0.0, 0.12]]))[0]), 9)
0.02
>>> round(ball.lowest_z(), 6)
0.0
>>> t, n = ball.intersect(np.array([0.0, 0.0, 1.0]), np.array([[0.0, 0.0, -1.0]]))
>>> round(float(t[0]), 9), n[0].round(9).tolist()
(0.9, [0.0, 0.0, 1.0])
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["KINDS", "Solid", "intersect_plane", "rotation_from_vector"]

#: The shape kinds, in the order truths are reported.
KINDS = ("sphere", "box", "cylinder")


def rotation_from_vector(v: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation matrix of the rotation vector ``v`` (axis * angle, radians)."""
    v = np.asarray(v, dtype=float)
    angle = float(np.linalg.norm(v))
    if angle < 1e-12:
        return np.eye(3)
    k = v / angle
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def intersect_plane(origin: np.ndarray, dirs: np.ndarray, height: float) -> np.ndarray:
    """Ray parameter where each ray ``origin + t * dir`` meets the plane z = ``height``
    from above (``inf`` where it does not)."""
    dz = dirs[..., 2]
    oz = np.broadcast_to(origin, dirs.shape)[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (height - oz) / dz
    return np.where((dz < 0) & (t > 0), t, np.inf)


@dataclass(frozen=True)
class Solid:
    """One solid in the world frame (see the module docstring for ``size``)."""

    kind: str
    center: np.ndarray
    R: np.ndarray
    size: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown shape {self.kind!r}; expected one of {', '.join(KINDS)}")

    # -- frames -------------------------------------------------------------------------
    def to_local(self, points: np.ndarray) -> np.ndarray:
        """World points (N, 3) in the solid's own frame."""
        return (points - self.center) @ self.R

    # -- geometry -----------------------------------------------------------------------
    def sdf(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of each point to the solid's surface (negative inside)."""
        q = self.to_local(points)
        if self.kind == "sphere":
            return np.linalg.norm(q, axis=1) - self.size[0]
        if self.kind == "box":
            d = np.abs(q) - np.asarray(self.size)
        else:
            r, h = self.size
            d = np.stack([np.hypot(q[:, 0], q[:, 1]) - r, np.abs(q[:, 2]) - h], axis=1)
        outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
        return outside + np.minimum(d.max(axis=1), 0.0)

    def normals(self, points: np.ndarray) -> np.ndarray:
        """The outward normal of the surface nearest each point (world frame, unit)."""
        q = self.to_local(points)
        if self.kind == "sphere":
            n = q
        elif self.kind == "box":
            d = np.abs(q) - np.asarray(self.size)
            axis = d.argmax(axis=1)
            n = np.zeros_like(q)
            n[np.arange(len(q)), axis] = np.sign(q[np.arange(len(q)), axis])
        else:
            r, h = self.size
            rho = np.hypot(q[:, 0], q[:, 1])
            side = (rho - r) > (np.abs(q[:, 2]) - h)
            n = np.where(side[:, None], np.stack([q[:, 0], q[:, 1], np.zeros(len(q))], axis=1),
                         np.stack([np.zeros(len(q)), np.zeros(len(q)), np.sign(q[:, 2])], axis=1))
        n = n @ self.R.T
        norm = np.linalg.norm(n, axis=1, keepdims=True)
        return n / np.where(norm > 0, norm, 1.0)

    def lowest_z(self) -> float:
        """The height of the solid's lowest point (world z): where it rests on a table."""
        cz = float(self.center[2])
        if self.kind == "sphere":
            return cz - self.size[0]
        if self.kind == "box":
            return cz - float(np.abs(self.R[2]) @ np.asarray(self.size))
        r, h = self.size
        az = abs(float(self.R[2, 2]))
        return cz - h * az - r * float(np.sqrt(max(0.0, 1.0 - az * az)))

    def intersect(self, origin: np.ndarray, dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """First hit of each ray ``origin + t * dir`` (t > 0): ``t`` (``inf`` for a miss) and
        the outward normal there (world frame; zeros for a miss). ``origin`` is one point
        (3,) or one per ray (N, 3); ``dirs`` (N, 3) need not be unit vectors."""
        o = np.broadcast_to((np.asarray(origin, dtype=float) - self.center) @ self.R, dirs.shape)
        d = dirs @ self.R
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            if self.kind == "sphere":
                t, n = _hit_sphere(o, d, self.size[0])
            elif self.kind == "box":
                t, n = _hit_box(o, d, np.asarray(self.size))
            else:
                t, n = _hit_cylinder(o, d, *self.size)
        n = n @ self.R.T
        return t, n

    def describe(self) -> dict[str, object]:
        """The solid as JSON-friendly data (metres, the axes as rows)."""
        names = {"sphere": ("radius",), "box": ("half_x", "half_y", "half_z"),
                 "cylinder": ("radius", "half_length")}[self.kind]
        out: dict[str, object] = {"shape": self.kind,
                                  "center": [round(float(x), 5) for x in self.center]}
        out.update({k: round(float(v), 5) for k, v in zip(names, self.size)})
        if self.kind == "cylinder":
            out["axis"] = [round(float(x), 4) for x in self.R[:, 2]]
        return out


def _first_positive(t1: np.ndarray, t2: np.ndarray) -> np.ndarray:
    t1 = np.where(t1 > 1e-9, t1, np.inf)
    t2 = np.where(t2 > 1e-9, t2, np.inf)
    return np.minimum(t1, t2)


def _hit_sphere(o: np.ndarray, d: np.ndarray, r: float) -> tuple[np.ndarray, np.ndarray]:
    a = np.einsum("ij,ij->i", d, d)
    b = np.einsum("ij,ij->i", o, d)
    c = np.einsum("ij,ij->i", o, o) - r * r
    disc = b * b - a * c
    root = np.sqrt(np.where(disc >= 0, disc, np.nan))
    t = _first_positive((-b - root) / a, (-b + root) / a)
    t = np.where(np.isfinite(t), t, np.inf)
    n = o + np.where(np.isfinite(t), t, 0.0)[:, None] * d
    return t, np.where(np.isfinite(t)[:, None], n / r, 0.0)


def _hit_box(o: np.ndarray, d: np.ndarray, e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t1 = (-e - o) / d
    t2 = (e - o) / d
    lo = np.minimum(t1, t2)
    hi = np.maximum(t1, t2)
    lo = np.where(np.isnan(lo), -np.inf, lo)
    hi = np.where(np.isnan(hi), np.inf, hi)
    t_in = lo.max(axis=1)
    t_out = hi.min(axis=1)
    hit = (t_out >= t_in) & (t_in > 1e-9)
    t = np.where(hit, t_in, np.inf)
    axis = lo.argmax(axis=1)
    n = np.zeros_like(o)
    rows = np.arange(len(o))
    n[rows, axis] = -np.sign(d[rows, axis])
    return t, np.where(hit[:, None], n, 0.0)


def _hit_cylinder(o: np.ndarray, d: np.ndarray, r: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = o[:, 0] * d[:, 0] + o[:, 1] * d[:, 1]
    c = o[:, 0] ** 2 + o[:, 1] ** 2 - r * r
    disc = b * b - a * c
    root = np.sqrt(np.where(disc >= 0, disc, np.nan))
    ts = (-b - root) / a
    zs = o[:, 2] + ts * d[:, 2]
    t_side = np.where((ts > 1e-9) & (np.abs(zs) <= h), ts, np.inf)
    t_caps = []
    for z in (h, -h):
        tc = (z - o[:, 2]) / d[:, 2]
        x = o[:, 0] + tc * d[:, 0]
        y = o[:, 1] + tc * d[:, 1]
        t_caps.append(np.where((tc > 1e-9) & (x * x + y * y <= r * r), tc, np.inf))
    t_cap = np.minimum(*t_caps)
    t = np.minimum(t_side, t_cap)
    t = np.where(np.isnan(t), np.inf, t)
    p = o + np.where(np.isfinite(t), t, 0.0)[:, None] * d
    side = t_side <= t_cap
    n_side = np.stack([p[:, 0] / r, p[:, 1] / r, np.zeros(len(p))], axis=1)
    n_cap = np.stack([np.zeros(len(p)), np.zeros(len(p)), np.sign(p[:, 2])], axis=1)
    n = np.where(side[:, None], n_side, n_cap)
    return t, np.where(np.isfinite(t)[:, None], n, 0.0)
