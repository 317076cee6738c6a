"""Fit a sphere, a box and a cylinder to an object's cloud and score each: a sensor's truths.

For each shape (SPEC section 11):

1. **hypotheses guided by the normals**: a sphere from an algebraic fit; a cylinder's axis from
   the normals (the direction most normals are perpendicular to: the smallest principal axis
   of the normals, the commonest cross product of pairs of normals, and the vertical), its
   circle from the side points; a box's frame from the dominant normal and the dominant
   normal perpendicular to it, or from the vertical and the points' spread (boxes rest on a
   face). Sizes start from the points' extents, each at least the shape's lower size limit,
   so a box seen from one face does not collapse to a plate;
2. **robust least squares** (scipy, soft-L1) on the signed distance to the *finite* shape
   (:meth:`cli.sensing.shapes.Solid.sdf`) plus a term that lets the solid rest on the table
   (its lowest point at the table's height), with the sizes held inside the limits;
3. **an MSAC score**: each point contributes ``max(0, 1 - d**2 / tol**2)`` if the model's
   normal there is within 25 degrees of the point's, else 0, averaged over the points, times
   a factor that falls from 1 when the solid floats above or sinks into the table; the
   tolerance is ``max(3 mm, 2.5 sigma)`` from the sensor's depth noise.

The best of each shape's hypotheses gives that shape's score in [0, 1]: the three scores are the
sensor's truths (template-matching percentages in the paper's words).

>>> import numpy as np
>>> from cli.sensing.shapes import Solid
>>> ball = Solid("sphere", np.array([0.0, 0.0, 0.04]), np.eye(3), (0.04,))
>>> rng = np.random.default_rng(1)
>>> p = rng.normal(size=(600, 3)); p /= np.linalg.norm(p, axis=1)[:, None]
>>> p = p[p[:, 2] > 0.0] * 0.04 + ball.center
>>> fit = fit_shapes(p, ball.normals(p), sigma=0.001)
>>> max(fit.scores, key=fit.scores.get), round(fit.models["sphere"].size[0], 3)
('sphere', 0.04)
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from cli.sensing import SensingError, require
from cli.sensing.shapes import KINDS, Solid, rotation_from_vector

__all__ = ["Fit", "SizeLimits", "SENSE_LIMITS", "MATCH_LIMITS", "fit_shapes", "score",
           "tolerance", "reliability", "relative"]

_NORMAL_COS = math.cos(math.radians(25.0))
_FIT_POINTS = 300
_COVER_DIST = 0.012  # metres: a face sample this near a point is covered
_SUPPORT_SCALE = 0.01  # metres: how fast the score falls when a solid floats or sinks


@dataclass(frozen=True)
class SizeLimits:
    """Radius / half extent limits (m); ``thin`` is a box's least half thickness."""

    low: float
    high: float
    thin: float


#: Limits for simulated scenes (2-8 cm objects, a little slack for noise).
SENSE_LIMITS = SizeLimits(0.012, 0.10, 0.003)
#: Limits for user clouds (SPEC section 11: objects of 1-12 cm radius or half extent).
MATCH_LIMITS = SizeLimits(0.01, 0.12, 0.003)


@dataclass(frozen=True)
class Fit:
    """Each shape's best model and score (the truths), and the tolerance used."""

    scores: dict[str, float]
    models: dict[str, Solid]
    tol: float


def tolerance(sigma: float) -> float:
    """The inlier tolerance for depth noise ``sigma`` (m): max(3 mm, 2.5 sigma)."""
    return max(0.003, 2.5 * sigma)


def reliability(points: int, sigma: float, fill: float = 1.0) -> float:
    """A sensor's absolute reliability from its object point count, its depth noise and the
    fraction ``fill`` of the object's image its holes and dropouts left:
    ``(1 - exp(-points / 40)) / (1 + (sigma / 5 mm)**8) * min(1, fill / 0.8)**4``.

    Near 1 for a well-sampled, low-noise, hole-free view; it falls steeply past 4 mm of
    noise (where the tolerance of the score, 2.5 sigma, nears the size of the smaller
    objects), for views of a few dozen points, and for views riddled with holes (a
    Kinect whose holes leave half of a cylinder reads flat patches as a box). The
    constants were chosen on a pilot study of seed 7 (docs/sensing.md); the discount fusion
    uses is :func:`relative` of these.

    >>> round(reliability(1000, 0.0025), 3), round(reliability(300, 0.007), 3)
    (0.996, 0.063)
    >>> round(reliability(1000, 0.0017, fill=0.5), 3)
    0.153
    """
    return float((1.0 - math.exp(-points / 40.0)) / (1.0 + (sigma / 0.005) ** 8)
                 * min(1.0, max(0.0, fill) / 0.8) ** 4)


def relative(reliabilities: Sequence[float]) -> tuple[float, ...]:
    """The Shafer discounts of sensors observing the same scene: each reliability over the
    largest (relative reliabilities, Smarandache, Dezert and Tacnet 2010), so the better
    sensor is not discounted and the worse one by how much worse it is. Discounting both by
    their absolute reliabilities would put the weak sensors' doubt on total ignorance, which
    the decision net's gate reads as "too uncertain" and holds on, even when the better
    sensor alone is sure. All zero (no sensor saw anything) stays zero.

    >>> relative([0.5, 0.25]), relative([0.0, 0.0])
    ((1.0, 0.5), (0.0, 0.0))
    """
    top = max(reliabilities, default=0.0)
    return tuple(float(a) / top if top > 0 else 0.0 for a in reliabilities)


def score(solid: Solid, points: np.ndarray, normals: np.ndarray, tol: float,
          table_z: float | None = 0.0, tree=None) -> float:
    """The MSAC-style score of ``solid`` on the cloud (see the module docstring), in [0, 1]."""
    d = solid.sdf(points)
    agree = np.abs(np.einsum("ij,ij->i", solid.normals(points), normals)) >= _NORMAL_COS
    s = float(np.mean(np.maximum(0.0, 1.0 - (d / tol) ** 2) * agree))
    if table_z is not None:
        gap = max(0.0, abs(solid.lowest_z() - table_z) - tol)
        s *= math.exp(-0.5 * (gap / _SUPPORT_SCALE) ** 2)
    return s * top_coverage(solid, points, tree)


def top_coverage(solid: Solid, points: np.ndarray, tree=None) -> float:
    """How much of the solid's flat face that looks up (a box's top face, an upright
    cylinder's cap) has points near it, as ``min(1, covered / 0.9)**2``; 1 for a solid with no
    such face. A sensor above the table sees such a face whole, so a model whose top face
    is much larger than the points (an upright disc around a box's top) is not the shape."""
    if solid.kind == "sphere":
        return 1.0
    cos20 = math.cos(math.radians(20.0))
    if solid.kind == "box":
        k = int(np.abs(solid.R[2]).argmax())
        if abs(solid.R[2, k]) < cos20:
            return 1.0
        others = [j for j in range(3) if j != k]
        u = np.linspace(-0.95, 0.95, 7)
        a, b = (x.ravel() for x in np.meshgrid(u * solid.size[others[0]], u * solid.size[others[1]]))
        top = np.sign(solid.R[2, k]) * solid.size[k]
        local = np.zeros((len(a), 3))
        local[:, others[0]], local[:, others[1]], local[:, k] = a, b, top
    else:
        if abs(solid.R[2, 2]) < cos20:
            return 1.0
        r, h = solid.size
        ang = np.linspace(0, 2 * np.pi, 12, endpoint=False)
        rad = np.array([0.4, 0.7, 0.95]) * r
        x = np.concatenate([[0.0], (rad[:, None] * np.cos(ang)).ravel()])
        y = np.concatenate([[0.0], (rad[:, None] * np.sin(ang)).ravel()])
        local = np.stack([x, y, np.full(len(x), np.sign(solid.R[2, 2]) * h)], axis=1)
    samples = solid.center + local @ solid.R.T
    if tree is None:
        from scipy.spatial import cKDTree

        tree = cKDTree(points)
    dist, _ = tree.query(samples)
    covered = float(np.mean(dist < _COVER_DIST))
    return min(1.0, covered / 0.9) ** 2


# -- frames and small helpers ---------------------------------------------------------------
def _basis(axis: np.ndarray) -> np.ndarray:
    """A rotation whose third column is ``axis``."""
    a = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(a, helper)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(a, e1), a], axis=1)


def _frame(d1: np.ndarray, d2: np.ndarray) -> np.ndarray:
    d1 = d1 / np.linalg.norm(d1)
    d2 = d2 - (d2 @ d1) * d1
    d2 /= np.linalg.norm(d2)
    return np.stack([d1, d2, np.cross(d1, d2)], axis=1)


def _dominant(directions: np.ndarray, cos: float, rng: np.random.Generator,
              trials: int = 150) -> np.ndarray | None:
    """The sign-free direction that most of ``directions`` lie within acos(cos) of (their
    mean, signs aligned), or ``None`` for no directions."""
    if len(directions) == 0:
        return None
    cand = directions[rng.choice(len(directions), min(trials, len(directions)), replace=False)]
    votes = (np.abs(cand @ directions.T) >= cos).sum(axis=1)
    best = cand[int(votes.argmax())]
    near = directions[np.abs(directions @ best) >= cos]
    near = near * np.sign(near @ best)[:, None]
    mean = near.mean(axis=0)
    return mean / np.linalg.norm(mean)


def _circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic (Kasa) circle fit: centre and radius."""
    A = np.c_[2 * xy, np.ones(len(xy))]
    b = (xy ** 2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    centre = sol[:2]
    return centre, float(math.sqrt(max(sol[2] + centre @ centre, 1e-12)))


# -- hypotheses -----------------------------------------------------------------------------
def _sphere_hypotheses(p, n, lim, table_z):
    A = np.c_[2 * p, np.ones(len(p))]
    sol, *_ = np.linalg.lstsq(A, (p ** 2).sum(axis=1), rcond=None)
    c = sol[:3]
    r = float(np.clip(math.sqrt(max(sol[3] + c @ c, 1e-12)), lim.low, lim.high))
    out = [Solid("sphere", c, np.eye(3), (r,))]
    # resting on the table, below the points' middle
    r2 = float(np.clip((p[:, 2].max() - (table_z if table_z is not None else p[:, 2].min())) / 2,
                       lim.low, lim.high))
    mid = np.median(p, axis=0)
    out.append(Solid("sphere", np.array([mid[0], mid[1], p[:, 2].max() - r2]), np.eye(3), (r2,)))
    return out


def _cylinder_axes(n, rng):
    """Axis candidates: the dominant normal (a cap seen), the direction the other normals
    are most perpendicular to (the side), the same over all normals, the vertical, and the
    commonest cross product of two normals."""
    cos15 = math.cos(math.radians(15.0))
    axes = [np.linalg.eigh(n.T @ n)[1][:, 0], np.array([0.0, 0.0, 1.0])]
    cap = _dominant(n, cos15, rng)
    if cap is not None:
        axes.append(cap)
        rest = n[np.abs(n @ cap) < cos15]
        if len(rest) >= 10:
            axes.append(np.linalg.eigh(rest.T @ rest)[1][:, 0])
    i = rng.integers(len(n), size=(300, 2))
    cross = np.cross(n[i[:, 0]], n[i[:, 1]])
    norm = np.linalg.norm(cross, axis=1)
    cross = cross[norm > 0.3] / norm[norm > 0.3, None]
    d = _dominant(cross, math.cos(math.radians(10.0)), rng)
    if d is not None:
        axes.append(d)
    return axes


def _cylinder_hypotheses(p, n, lim, table_z, rng):
    out = []
    for axis in _cylinder_axes(n, rng):
        R = _basis(axis)
        q = p @ R
        side = np.abs(n @ R[:, 2]) < 0.5
        if side.sum() < 10:
            side = np.ones(len(p), dtype=bool)
        centre, r = _circle(q[side, :2])
        lo, hi = np.percentile(q[:, 2], [1, 99])
        h = float(np.clip((hi - lo) / 2, lim.low, lim.high))
        r = float(np.clip(r, lim.low, lim.high))
        c = R @ np.array([centre[0], centre[1], (lo + hi) / 2])
        out.append(Solid("cylinder", c, R, (r, h)))
    return out


def _box_frames(p, n, rng):
    frames = []
    cos15 = math.cos(math.radians(15.0))
    d1 = _dominant(n, cos15, rng)
    if d1 is not None:
        perp = n[np.abs(n @ d1) < math.sin(math.radians(15.0))]
        d2 = _dominant(perp, cos15, rng) if len(perp) >= 10 else None
        if d2 is None:
            flat = p - np.outer(p @ d1, d1)
            d2 = np.linalg.eigh(np.cov(flat.T))[1][:, -1]
        frames.append(_frame(d1, d2))
    z = np.array([0.0, 0.0, 1.0])
    horizontal = n[np.abs(n[:, 2]) < 0.3]
    d2 = _dominant(horizontal, cos15, rng) if len(horizontal) >= 10 else None
    if d2 is None:
        d2 = np.r_[np.linalg.eigh(np.cov(p[:, :2].T))[1][:, -1], 0.0]
    frames.append(_frame(z, d2))
    return frames


def _box_hypotheses(p, n, lim, table_z, rng):
    out = []
    for R in _box_frames(p, n, rng):
        q = p @ R
        lo, hi = np.percentile(q, [1, 99], axis=0)
        mid = (lo + hi) / 2
        half = np.clip((hi - lo) / 2, lim.thin, lim.high)
        # a face seen alone: the box lies behind it, away from the viewer-facing normal
        for k in range(3):
            if (hi - lo)[k] / 2 < lim.thin * 1.5:
                facing = float(np.sign(np.mean(n @ R[:, k]))) or 1.0
                mid[k] -= facing * half[k]
        c = R @ mid
        solid = Solid("box", c, R, tuple(float(x) for x in half))
        out.append(_rest_vertical(solid, p, lim, table_z))
    return out


def _rest_vertical(box: Solid, p, lim, table_z):
    """A box with a vertical axis, stretched down so that it stands on the table."""
    if table_z is None:
        return box
    k = int(np.abs(box.R[2]).argmax())
    if abs(box.R[2, k]) < 0.9:
        return box
    top = float(p[:, 2].max())
    half = list(box.size)
    half[k] = float(np.clip((top - table_z) / 2, lim.thin, lim.high))
    c = box.center.copy()
    c[2] = table_z + half[k]
    return Solid("box", c, box.R, tuple(half))


# -- least squares --------------------------------------------------------------------------
def _pack(solid: Solid) -> np.ndarray:
    return np.r_[solid.center, np.zeros(3), solid.size]


def _unpack(x: np.ndarray, start: Solid) -> Solid:
    R = rotation_from_vector(x[3:6]) @ start.R if start.kind != "sphere" else start.R
    return Solid(start.kind, x[:3], R, tuple(float(v) for v in x[6:]))


def _refine(start: Solid, p: np.ndarray, lim, tol: float, table_z: float | None) -> Solid:
    from scipy.optimize import least_squares

    if start.kind == "box":
        low = [lim.thin] * 3
    else:
        low = [lim.low] * len(start.size)
    high = [lim.high] * len(start.size)
    x0 = _pack(start)
    x0[6:] = np.clip(x0[6:], np.array(low) + 1e-6, np.array(high) - 1e-6)
    lo_b = np.r_[[-np.inf] * 3, [-math.pi] * 3, low]
    hi_b = np.r_[[np.inf] * 3, [math.pi] * 3, high]
    weight = math.sqrt(len(p)) / 4.0

    def residuals(x):
        solid = _unpack(x, start)
        d = solid.sdf(p)
        if table_z is None:
            return d
        return np.r_[d, weight * (solid.lowest_z() - table_z)]

    if start.kind == "sphere":
        x0, lo_b, hi_b = np.r_[x0[:3], x0[6:]], np.r_[lo_b[:3], lo_b[6:]], np.r_[hi_b[:3], hi_b[6:]]
        inner = residuals

        def residuals(x):  # noqa: F811 - the sphere has no rotation
            return inner(np.r_[x[:3], 0.0, 0.0, 0.0, x[3:]])

    result = least_squares(residuals, x0, bounds=(lo_b, hi_b), loss="soft_l1", f_scale=tol,
                           max_nfev=25 * len(x0), x_scale="jac")
    x = result.x if start.kind != "sphere" else np.r_[result.x[:3], 0.0, 0.0, 0.0, result.x[3:]]
    return _unpack(x, start)


def fit_shapes(points: np.ndarray, normals: np.ndarray, sigma: float,
               table_z: float | None = 0.0, limits: SizeLimits = SENSE_LIMITS,
               seed: int = 0) -> Fit:
    """Fit and score the three shapes on a cloud (see the module docstring).

    ``table_z`` is the height the object rests on (``None``: no table term). Raises
    :class:`SensingError` for a cloud too small to fit."""
    require("scipy", what="shape fitting")
    points = np.asarray(points, dtype=float)
    if len(points) < 10:
        raise SensingError(f"{len(points)} object points; expected at least 10 to fit a shape")
    rng = np.random.default_rng(seed)
    tol = tolerance(sigma)
    pick = (np.arange(len(points)) if len(points) <= _FIT_POINTS
            else rng.choice(len(points), _FIT_POINTS, replace=False))
    sub, sub_normals = points[pick], normals[pick]
    hyps = {"sphere": _sphere_hypotheses(points, normals, limits, table_z),
            "cylinder": _cylinder_hypotheses(points, normals, limits, table_z, rng),
            "box": _box_hypotheses(points, normals, limits, table_z, rng)}
    scores: dict[str, float] = {}
    models: dict[str, Solid] = {}
    from scipy.spatial import cKDTree

    tree = cKDTree(points)
    for kind in KINDS:
        ranked = sorted(hyps[kind], key=lambda s: -score(s, sub, sub_normals, tol, table_z, tree))
        best, best_score = ranked[0], -1.0
        for start in ranked[:2]:
            solid = _refine(start, sub, limits, tol, table_z)
            s = score(solid, points, normals, tol, table_z, tree)
            if s > best_score:
                best, best_score = solid, s
        scores[kind] = round(best_score, 6)
        models[kind] = best
    return Fit(scores, models, tol)

