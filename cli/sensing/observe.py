"""One sensor's observation end to end: depth view -> object cloud -> fitted shapes -> truths.

:func:`observe_scene` renders a scene through a sensor model, :func:`observe_points` starts
from a user's cloud; both return an :class:`Observation` whose ``scores`` (one per shape kind,
in [0, 1]) are that sensor's truths and whose ``reliability`` is its Shafer discount. A sensor
that sees no object (too few points above the table) is a *missing* observer: ``scores`` is
``None`` (SPEC section 2), not an error.
"""
from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass, replace

import numpy as np

from cli.sensing import SensingError
from cli.sensing.clouds import Cloud, object_cloud
from cli.sensing.fitting import MATCH_LIMITS, SENSE_LIMITS, Fit, SizeLimits, fit_shapes, reliability
from cli.sensing.scene import Scene
from cli.sensing.sensors import View

__all__ = ["Observation", "observe_scene", "observe_points", "estimate_sigma", "one_blas_thread"]


@dataclass(frozen=True)
class Observation:
    """What one sensor made of a scene (``scores`` ``None``: it saw no object)."""

    sensor: str
    scores: dict[str, float] | None
    points: int
    reliability: float
    sigma: float
    cpu_s: float
    fit: Fit | None = None
    cloud: Cloud | None = None
    view: View | None = None
    why_missing: str | None = None
    fill: float = 1.0


def one_blas_thread():
    """A context in which BLAS uses one thread: the many small (N, 3) products here would
    otherwise spin a second thread and cost several times the CPU (measured: 17 ms against
    0.7 ms for a 76,800-point product). A no-op without threadpoolctl."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - threadpoolctl comes with the sense extra
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def observe_scene(scene: Scene, sensor, width: int, height: int, rng: np.random.Generator,
                  keep: bool = False) -> Observation:
    """Render ``scene`` through ``sensor`` (a :mod:`cli.sensing.sensors` model) and fit."""
    start = time.process_time()
    with one_blas_thread():
        view = sensor.measure(scene.solid, width, height, rng, scene.table_z)
        points = view.camera.back_project(view.depth)
        obs = _fit(sensor.name, points, view.sigma, scene.table_z, SENSE_LIMITS,
                   int(rng.integers(2**31)), start, view)
    return replace(obs, view=view) if keep else obs


def observe_points(name: str, points: np.ndarray, table_z: float = 0.0,
                   sigma: float | None = None, limits: SizeLimits = MATCH_LIMITS,
                   seed: int = 0) -> Observation:
    """Fit a user's cloud (world metres, z up). ``sigma`` defaults to the noise measured on
    the cloud (:func:`estimate_sigma`). Raises :class:`SensingError` for a cloud with no
    object in it (the user gave it: nothing to decide from is an error here)."""
    start = time.process_time()
    with one_blas_thread():
        noise = estimate_sigma(points, table_z) if sigma is None else sigma
        cloud = object_cloud(points, noise, table_z, seed=seed, where=name)
        fit = fit_shapes(cloud.points, cloud.normals, noise, cloud.table_z, limits, seed)
    return Observation(name, fit.scores, len(cloud.points), reliability(len(cloud.points), noise),
                       noise, time.process_time() - start, fit, cloud)


def estimate_sigma(points: np.ndarray, table_z: float = 0.0, k: int = 12,
                   sample: int = 2000) -> float:
    """The cloud's depth noise (m), at least 0.5 mm: the robust spread (1.4826 MAD) of the
    table points' heights when the cloud has at least 200 points within 2 cm of the table,
    else the median distance of points to the plane of their ``k`` nearest neighbours."""
    near = points[np.abs(points[:, 2] - table_z) < 0.02, 2]
    if len(near) >= 200:
        centre = np.median(near)
        return max(0.0005, float(1.4826 * np.median(np.abs(near - centre))))
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(0)
    pick = points if len(points) <= sample else points[rng.choice(len(points), sample, replace=False)]
    _, nbr = cKDTree(points).query(pick, k=min(k, len(points)))
    local = points[nbr] - points[nbr].mean(axis=1, keepdims=True)
    smallest = np.linalg.eigvalsh(np.einsum("nki,nkj->nij", local, local) / local.shape[1])[:, 0]
    return max(0.0005, float(np.median(np.sqrt(np.maximum(smallest, 0.0)))))


def _fit(name: str, points: np.ndarray, sigma: float, table_z: float, limits: SizeLimits,
         seed: int, start: float, view: View) -> Observation:
    try:
        cloud = object_cloud(points, sigma, table_z, seed=seed, where=name)
    except SensingError as exc:  # the sensor saw no object: a missing observer
        return Observation(name, None, 0, 0.0, sigma, time.process_time() - start,
                           why_missing=str(exc))
    fit = fit_shapes(cloud.points, cloud.normals, sigma, cloud.table_z, limits, seed)
    fill = view.fill_ratio(cloud.points)
    alpha = reliability(len(cloud.points), sigma, fill)
    return Observation(name, fit.scores, len(cloud.points), alpha, sigma,
                       time.process_time() - start, fit, cloud, fill=fill)
