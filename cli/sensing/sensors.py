"""Depth cameras and the two sensor models of SPEC section 11 (stereo-like, Kinect-like).

Rendering is an exact analytic ray caster (:meth:`cli.sensing.shapes.Solid.intersect` and the
table plane): one ray through each pixel *centre* (u + 0.5, v + 0.5), so there is no half-pixel
offset, and the depth is the camera-frame z of the hit, linear, with no depth buffer to undo.
It gives the surface normal too, which the Kinect model needs for its incidence holes. At
320x240 a view costs a few milliseconds of CPU.

Sensor models (figures from ``notes/sensing-facts.md``):

* :class:`Stereo`: baseline 12 cm, Gaussian disparity noise (0.25 px: depth error
  ``z**2 / (f b) * sigma_d``, growing with z squared), the occlusion band (points the second
  camera cannot see), dropouts at depth edges, texture-less blobs with no match, 1 % outliers.
* :class:`Kinect`: f = 580 px at 640 wide, projector 7.5 cm beside the camera, axial noise
  1.2 mm + 1.9 mm (z - 0.4 m)^2 (Nguyen et al. 2012), disparity quantised to 1/8 px (on the
  native 580 px sensor), holes past 70 degrees of incidence and in the projector's shadow, a
  0.5-4 m range gate.

Each model's :meth:`sigma` is its depth noise at depth z: fitting tolerances and the sensor's
reliability come from it.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np

from cli.sensing.shapes import Solid, intersect_plane

__all__ = ["Camera", "View", "render", "Stereo", "Kinect", "SENSORS", "CONDITIONS",
           "sensors_for"]


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: ``position`` (world), ``R`` (columns: the camera's x right, y down
    and z forward axes in the world), image ``width`` x ``height`` and focal length ``f`` (px).

    >>> cam = Camera.looking_at([0, 0, 1.0], [0, 0, 0], 4, 2, f=2.0)
    >>> cam.rays().shape
    (8, 3)
    """

    position: np.ndarray
    R: np.ndarray
    width: int
    height: int
    f: float

    @classmethod
    def looking_at(cls, position, target, width: int, height: int, f: float) -> "Camera":
        position = np.asarray(position, dtype=float)
        forward = np.asarray(target, dtype=float) - position
        forward /= np.linalg.norm(forward)
        up = np.array([0.0, 0.0, 1.0])
        right = np.cross(forward, up)
        if np.linalg.norm(right) < 1e-9:  # looking straight down
            right = np.array([1.0, 0.0, 0.0])
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        return cls(position, np.stack([right, down, forward], axis=1), int(width), int(height),
                   float(f))

    @classmethod
    def orbit(cls, distance: float, elevation_deg: float, azimuth_deg: float, width: int,
              height: int, f: float, target=(0.0, 0.0, 0.03)) -> "Camera":
        """A camera ``distance`` from ``target``, ``elevation_deg`` above the table, at
        ``azimuth_deg`` around it."""
        el, az = np.radians(elevation_deg), np.radians(azimuth_deg)
        offset = distance * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        return cls.looking_at(np.asarray(target) + offset, target, width, height, f)

    def shifted(self, dx: float) -> "Camera":
        """The same camera moved ``dx`` metres along its own x axis (a stereo pair's second
        eye, a Kinect's projector)."""
        return replace(self, position=self.position + dx * self.R[:, 0])

    def rays(self) -> np.ndarray:
        """One ray direction per pixel centre, row-major (H*W, 3), scaled so that the ray
        parameter of a hit is its depth (camera z)."""
        return _pixel_grid(self.width, self.height, self.f) @ self.R.T

    def back_project(self, depth: np.ndarray) -> np.ndarray:
        """World points (N, 3) of the finite pixels of a depth image (row-major order)."""
        z = depth.ravel()
        keep = np.nonzero(np.isfinite(z))[0]
        grid = _pixel_grid(self.width, self.height, self.f)[keep]
        return self.position + (grid * z[keep, None]) @ self.R.T


@functools.lru_cache(maxsize=8)
def _pixel_grid(width: int, height: int, f: float) -> np.ndarray:
    """Camera-frame rays (x/z, y/z, 1) through the pixel centres, row-major (read-only)."""
    u = (np.arange(width) + 0.5 - width / 2.0) / f
    v = (np.arange(height) + 0.5 - height / 2.0) / f
    uu, vv = np.meshgrid(u, v)
    grid = np.stack([uu.ravel(), vv.ravel(), np.ones(uu.size)], axis=1)
    grid.setflags(write=False)
    return grid


@dataclass(frozen=True)
class View:
    """What a sensor measured: its ``depth`` image (NaN where it has no value), the camera,
    and its noise ``sigma`` (m) at the object's depth."""

    sensor: str
    depth: np.ndarray
    camera: Camera
    sigma: float
    truth_depth: np.ndarray = field(repr=False)

    def fill_ratio(self, points: np.ndarray) -> float:
        """The fraction of pixels with a depth in the image box the object ``points``
        (world) project to: what the sensor's holes and dropouts left of the object."""
        if len(points) == 0:
            return 0.0
        cam = (points - self.camera.position) @ self.camera.R
        u = cam[:, 0] / cam[:, 2] * self.camera.f + self.camera.width / 2.0
        v = cam[:, 1] / cam[:, 2] * self.camera.f + self.camera.height / 2.0
        u0, u1 = np.clip(np.percentile(u, [2, 98]).astype(int), 0, self.camera.width - 1)
        v0, v1 = np.clip(np.percentile(v, [2, 98]).astype(int), 0, self.camera.height - 1)
        box = self.depth[v0:v1 + 1, u0:u1 + 1]
        return float(np.isfinite(box).mean()) if box.size else 0.0


def _cast(solid: Solid, origin: np.ndarray, dirs: np.ndarray, table_z: float):
    """Depth, normal and object mask of each ray against the solid and the table plane; the
    exact intersection runs only on rays that pass the solid's bounding sphere."""
    t = intersect_plane(origin, dirs, table_z)
    n = np.tile(np.array([0.0, 0.0, 1.0]), (len(dirs), 1))
    o = np.broadcast_to(np.asarray(origin, dtype=float), dirs.shape)
    rel = solid.center - o
    along = np.einsum("ij,ij->i", rel, dirs) / np.einsum("ij,ij->i", dirs, dirs)
    miss2 = np.einsum("ij,ij->i", rel, rel) - along ** 2 * np.einsum("ij,ij->i", dirs, dirs)
    bound = float(np.linalg.norm(solid.size)) if solid.kind != "sphere" else solid.size[0]
    near = np.nonzero(miss2 <= bound * bound * 1.0001)[0]
    on_obj = np.zeros(len(dirs), dtype=bool)
    if len(near):
        t_obj, n_obj = solid.intersect(o[near], dirs[near])
        hit = t_obj < t[near]
        rows = near[hit]
        t[rows], n[rows], on_obj[rows] = t_obj[hit], n_obj[hit], True
    return t, n, on_obj


def render(solid: Solid, camera: Camera, table_z: float = 0.0, rays: np.ndarray | None = None):
    """Exact depth (H, W; inf where a ray meets nothing), normals (H, W, 3) and the object
    mask of a view of ``solid`` on the table."""
    rays = camera.rays() if rays is None else rays
    t, n, on_obj = _cast(solid, camera.position, rays, table_z)
    shape = (camera.height, camera.width)
    return t.reshape(shape), n.reshape(*shape, 3), on_obj.reshape(shape)


def _hidden_from(solid: Solid, camera: Camera, depth: np.ndarray, eye: np.ndarray,
                 table_z: float, rays: np.ndarray) -> np.ndarray:
    """Pixels whose surface point the point ``eye`` cannot see (the occlusion band of a
    stereo pair, the shadow of a projector)."""
    flat = depth.ravel()
    seen = np.nonzero(np.isfinite(flat))[0]
    points = camera.position + rays[seen] * flat[seen, None]
    t, _, _ = _cast(solid, eye, points - eye, table_z)
    hidden = np.zeros(flat.shape, dtype=bool)
    hidden[seen] = t < 1.0 - 1e-6
    return hidden.reshape(depth.shape)


def _blobs(shape: tuple[int, int], count: float, radius_frac: tuple[float, float],
           rng: np.random.Generator, near: np.ndarray | None = None) -> np.ndarray:
    """A mask of ``count`` (on average) round blobs, placed on ``near`` pixels if given."""
    h, w = shape
    mask = np.zeros(shape, dtype=bool)
    n = rng.poisson(count)
    if n == 0:
        return mask
    if near is not None and near.any():
        rows, cols = np.nonzero(near)
        pick = rng.integers(len(rows), size=n)
        centres = np.stack([rows[pick], cols[pick]], axis=1).astype(float)
    else:
        centres = rng.uniform([0, 0], [h, w], size=(n, 2))
    yy, xx = np.mgrid[0:h, 0:w]
    for (cy, cx), r in zip(centres, rng.uniform(*radius_frac, size=n) * w):
        mask |= (yy - cy) ** 2 + (xx - cx) ** 2 <= r * r
    return mask


def _depth_edges(depth: np.ndarray, jump: float) -> np.ndarray:
    """Pixels next to a depth discontinuity larger than ``jump`` metres."""
    d = np.where(np.isfinite(depth), depth, 1e3)
    pad = np.pad(d, 1, mode="edge")
    stack = np.stack([pad[1 + dy:1 + dy + d.shape[0], 1 + dx:1 + dx + d.shape[1]]
                      for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    return (stack.max(axis=0) - stack.min(axis=0)) > jump


@dataclass(frozen=True)
class Stereo:
    """A stereo-like sensor (see the module docstring); angles in degrees, lengths in m."""

    distance: float = 0.6
    elevation: float = 40.0
    azimuth: float = 0.0
    hfov: float = 60.0
    baseline: float = 0.12
    disparity_noise: float = 0.25
    outliers: float = 0.01
    blobs: float = 1.0
    edge_dropout: float = 0.7
    name: str = "stereo"

    def camera(self, width: int, height: int) -> Camera:
        f = width / 2.0 / np.tan(np.radians(self.hfov) / 2.0)
        return Camera.orbit(self.distance, self.elevation, self.azimuth, width, height, f)

    def sigma(self, z: float, f: float) -> float:
        """Depth noise at depth ``z`` for focal length ``f`` (px)."""
        return z * z / (f * self.baseline) * self.disparity_noise

    def measure(self, solid: Solid, width: int, height: int, rng: np.random.Generator,
                table_z: float = 0.0) -> View:
        cam = self.camera(width, height)
        rays = cam.rays()
        depth, _, on_obj = render(solid, cam, table_z, rays)
        truth = depth.copy()
        fb = cam.f * self.baseline
        disparity = fb / depth + rng.normal(0.0, self.disparity_noise, depth.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.where(disparity > 0, fb / disparity, np.nan)
        hole = _hidden_from(solid, cam, depth, cam.shifted(self.baseline).position, table_z,
                             rays)
        hole |= _depth_edges(depth, 0.01) & (rng.random(depth.shape) < self.edge_dropout)
        hole |= _blobs(depth.shape, self.blobs, (0.01, 0.03), rng, near=on_obj)
        out = rng.random(depth.shape) < self.outliers
        z = np.where(out, z * rng.uniform(0.85, 1.15, depth.shape), z)
        z = np.where(hole | ~np.isfinite(depth), np.nan, z)
        z_obj = float(np.median(truth[on_obj])) if on_obj.any() else self.distance
        return View(self.name, z, cam, self.sigma(z_obj, cam.f), truth)


@dataclass(frozen=True)
class Kinect:
    """A Kinect-like structured-light sensor (see the module docstring)."""

    distance: float = 0.9
    elevation: float = 55.0
    azimuth: float = 75.0
    native_f: float = 580.0
    native_width: int = 640
    baseline: float = 0.075
    max_incidence: float = 70.0
    near: float = 0.5
    far: float = 4.0
    speckle_holes: float = 0.0
    blobs: float = 0.0
    name: str = "kinect"

    def camera(self, width: int, height: int) -> Camera:
        f = self.native_f * width / self.native_width
        return Camera.orbit(self.distance, self.elevation, self.azimuth, width, height, f)

    def sigma(self, z: float, f: float | None = None) -> float:
        axial = 0.0012 + 0.0019 * (z - 0.4) ** 2
        step = z * z / (self.native_f * self.baseline) / 8.0  # one 1/8 px disparity step
        return float(np.hypot(axial, step / np.sqrt(12.0)))

    def measure(self, solid: Solid, width: int, height: int, rng: np.random.Generator,
                table_z: float = 0.0) -> View:
        cam = self.camera(width, height)
        rays = cam.rays()
        depth, normals, on_obj = render(solid, cam, table_z, rays)
        truth = depth.copy()
        grid = rays.reshape(*depth.shape, 3)
        cos = np.abs(np.einsum("ijk,ijk->ij", grid, normals)) / np.linalg.norm(grid, axis=2)
        hole = cos < np.cos(np.radians(self.max_incidence))
        hole |= _hidden_from(solid, cam, depth, cam.shifted(self.baseline).position, table_z,
                             rays)
        hole |= (depth < self.near) | (depth > self.far)
        if self.speckle_holes:
            hole |= rng.random(depth.shape) < self.speckle_holes
        if self.blobs:
            hole |= _blobs(depth.shape, self.blobs, (0.015, 0.04), rng, near=on_obj)
        axial = 0.0012 + 0.0019 * (depth - 0.4) ** 2
        with np.errstate(invalid="ignore", divide="ignore"):
            z = depth + rng.normal(0.0, 1.0, depth.shape) * np.where(np.isfinite(axial), axial, 0.0)
            fb = self.native_f * self.baseline
            z = fb / (np.round(fb / z * 8.0) / 8.0)
        z = np.where(hole | ~np.isfinite(depth), np.nan, z)
        z_obj = float(np.median(truth[on_obj])) if on_obj.any() else self.distance
        return View(self.name, z, cam, self.sigma(z_obj), truth)


#: The two sensors, in observer order (obs1 = stereo, obs2 = Kinect).
SENSORS = ("stereo", "kinect")

#: The study's sensor conditions (SPEC section 11): each a (stereo, kinect) pair.
CONDITIONS: dict[str, tuple[Stereo, Kinect]] = {
    "nominal": (Stereo(), Kinect()),
    "far": (Stereo(distance=1.0), Kinect(distance=1.6)),
    "noisy_stereo": (Stereo(disparity_noise=0.6, outliers=0.05, blobs=3.0), Kinect()),
    "kinect_holes": (Stereo(), Kinect(max_incidence=45.0, speckle_holes=0.45, blobs=4.0)),
}


def sensors_for(condition: str) -> tuple[Stereo, Kinect]:
    """The (stereo, kinect) sensors of a study condition."""
    try:
        return CONDITIONS[condition]
    except KeyError:
        raise ValueError(f"unknown condition {condition!r}; expected one of "
                         f"{', '.join(CONDITIONS)}") from None
