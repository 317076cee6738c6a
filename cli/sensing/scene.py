"""A seeded scene: one sphere, box or cylinder dropped on a table with physics (pybullet).

The object's size is one a hand grasps (SPEC section 11: 2-8 cm radius or half extent, boxes
at least 8 mm thick); it is dropped from a random orientation a few centimetres above the table
(z = 0) and simulated headless on the CPU until it rests on a face or side. Rolling and
spinning friction are 0, so boxes and cylinders do not freeze tilted on an edge. The table is
an infinite plane, so the resting pose is moved back over the drop point (a cylinder that
rolled stays where the cameras look).
"""
from __future__ import annotations

import contextlib
import os
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from cli.sensing import SensingError, require
from cli.sensing.shapes import KINDS, Solid

__all__ = ["Scene", "make_scene", "random_size", "drop", "SHAPE_CHOICES"]

#: What ``--shape`` takes.
SHAPE_CHOICES = (*KINDS, "random")

_STEP = 1.0 / 240.0
_MAX_STEPS = 1200


@dataclass(frozen=True)
class Scene:
    """One object resting on the table (z = ``table_z``)."""

    solid: Solid
    seed: int
    table_z: float = 0.0

    @property
    def shape(self) -> str:
        return self.solid.kind


def random_size(kind: str, rng: np.random.Generator) -> tuple[float, ...]:
    """A graspable size for ``kind`` (metres): radius / half extents / (radius, half length)."""
    if kind == "sphere":
        return (float(rng.uniform(0.02, 0.08)),)
    if kind == "cylinder":
        return (float(rng.uniform(0.02, 0.06)), float(rng.uniform(0.02, 0.08)))
    if kind == "box":
        big = rng.uniform(0.02, 0.08, size=2)
        thick = rng.uniform(0.006, 0.06)
        return tuple(float(x) for x in rng.permutation([*big, thick]))
    raise SensingError(f"unknown shape {kind!r}; expected one of {', '.join(SHAPE_CHOICES)}")


_CLIENT: int | None = None


def _bullet():
    """pybullet, connected once per process in DIRECT mode (its banner kept off stdout)."""
    global _CLIENT
    require("pybullet", what="the physics drop")
    with _quiet():
        import pybullet
        if _CLIENT is None or not pybullet.isConnected(_CLIENT):
            _CLIENT = pybullet.connect(pybullet.DIRECT)
    return pybullet, _CLIENT


@contextlib.contextmanager
def _quiet():
    """Point stdout and stderr at /dev/null for a moment (pybullet's C code prints a
    build banner on import, which must not reach a command's one-line output)."""
    saved = []
    try:
        for fd in (1, 2):
            saved.append((fd, os.dup(fd)))
        null = os.open(os.devnull, os.O_WRONLY)
        for fd, _ in saved:
            os.dup2(null, fd)
        os.close(null)
    except OSError:  # pragma: no cover - no descriptors to redirect
        pass
    try:
        yield
    finally:
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)


def drop(kind: str, size: tuple[float, ...], rng: np.random.Generator) -> Solid:
    """Drop a solid of ``kind`` and ``size`` from a random orientation; its resting pose."""
    pb, client = _bullet()
    pb.resetSimulation(physicsClientId=client)
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setTimeStep(_STEP, physicsClientId=client)
    plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
    pb.createMultiBody(0, plane, physicsClientId=client)
    if kind == "sphere":
        shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=size[0], physicsClientId=client)
    elif kind == "box":
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(size), physicsClientId=client)
    else:
        shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=size[0], height=2 * size[1],
                                        physicsClientId=client)
    start_xy = rng.uniform(-0.02, 0.02, size=2)
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    height = float(np.linalg.norm(size)) + 0.02
    body = pb.createMultiBody(0.2, shape, basePosition=[*start_xy, height],
                              baseOrientation=quat.tolist(), physicsClientId=client)
    for b in (0, body):
        pb.changeDynamics(b, -1, lateralFriction=0.6, rollingFriction=0.0, spinningFriction=0.0,
                          restitution=0.1, physicsClientId=client)
    still = 0
    for _ in range(_MAX_STEPS):
        pb.stepSimulation(physicsClientId=client)
        v, w = pb.getBaseVelocity(body, physicsClientId=client)
        still = still + 1 if max(map(abs, (*v, *w))) < 1e-3 else 0
        if still >= 10:
            break
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    R = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
    center = np.array([start_xy[0], start_xy[1], pos[2]])
    solid = Solid(kind, center, R, tuple(size))
    # rest exactly on the table (the contact solver leaves a fraction of a millimetre)
    return Solid(kind, center - [0.0, 0.0, solid.lowest_z()], R, tuple(size))


def make_scene(shape: str = "random", seed: int = 0, kinds: Sequence[str] = KINDS) -> Scene:
    """The scene of ``seed``: its shape (drawn from ``kinds`` when ``random``), size and
    resting pose.

    >>> s = make_scene("sphere", seed=3)
    >>> s.shape, round(s.solid.lowest_z(), 6)
    ('sphere', 0.0)
    """
    if shape not in SHAPE_CHOICES:
        raise SensingError(f"unknown shape {shape!r}; expected one of {', '.join(SHAPE_CHOICES)}")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 11]))
    kind = kinds[int(rng.integers(len(kinds)))] if shape == "random" else shape
    solid = drop(kind, random_size(kind, rng), rng)
    return Scene(solid, int(seed))
