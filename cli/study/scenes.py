"""Many seeded scenes, each observed by both sensors under every study condition.

Object ``i`` of a study with seed ``S`` is scene seed ``S * 100003 + i``; its shape cycles
sphere, box, cylinder (those of the frame) so every shape is equally represented. The scene (the physics drop) is
shared by the conditions, so they are compared on the same objects; each (object,
condition) pair has its own seeded noise. The work runs on ``workers`` processes (the
sensing code holds the GIL) or, with ``dask``, on a Dask cluster (:mod:`cli.cluster`);
results come back in object order, so a study does not depend on which worker was faster.

Each record is plain data (it crosses process boundaries)::

    {"index": i, "seed": s, "shape": "box",
     "conditions": {"nominal": [{"sensor": "stereo", "scores": {...} | None, "points": n,
                                 "reliability": a, "absolute_reliability": r, "sigma": s,
                                 "fill": f, "cpu_s": t}, {...kinect...}], ...}}

``reliability`` is the Shafer discount fusion uses: the sensor's absolute reliability ``r``
(:func:`cli.sensing.fitting.reliability`) relative to the better sensor's
(:func:`cli.sensing.fitting.relative`).
"""
from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any

__all__ = ["scene_seed", "shape_of", "observe_object", "observe_objects", "DEFAULT_RESOLUTION"]

#: The study's default depth-image size (width, height).
DEFAULT_RESOLUTION = (320, 240)


def scene_seed(seed: int, index: int) -> int:
    """The scene seed of object ``index`` in a study seeded ``seed``."""
    return int(seed) * 100003 + int(index)


def shape_of(index: int, kinds: Sequence[str] | None = None) -> str:
    """Object ``index``'s shape kind (cycling through ``kinds``, default the three)."""
    from cli.sensing.shapes import KINDS

    kinds = KINDS if kinds is None else kinds
    return kinds[index % len(kinds)]


def observe_object(task: tuple[Any, ...]) -> dict[str, Any]:
    """One object: its scene and each condition's two observations (a worker's job);
    ``task`` is ``(index, seed, conditions, (width, height)[, kinds])``."""
    import numpy as np

    from cli.sensing.fitting import relative
    from cli.sensing.observe import observe_scene
    from cli.sensing.scene import make_scene
    from cli.sensing.sensors import sensors_for

    index, seed, conditions, (width, height) = task[:4]
    s = scene_seed(seed, index)
    scene = make_scene(shape_of(index, task[4] if len(task) > 4 else None), s)
    out: dict[str, Any] = {"index": index, "seed": s, "shape": scene.shape,
                           "size": list(scene.solid.size), "conditions": {}}
    for c, condition in enumerate(conditions):
        rng = np.random.default_rng(np.random.SeedSequence([s, 7919, c]))
        seen = [observe_scene(scene, sensor, width, height, rng)
                for sensor in sensors_for(condition)]
        discounts = relative([o.reliability for o in seen])
        out["conditions"][condition] = [
            {"sensor": o.sensor, "scores": o.scores, "points": o.points,
             "reliability": round(a, 6), "absolute_reliability": round(o.reliability, 6),
             "sigma": o.sigma, "fill": round(o.fill, 6), "cpu_s": o.cpu_s}
            for o, a in zip(seen, discounts)]
    return out


def observe_objects(objects: int, seed: int, conditions: Sequence[str],
                    resolution: tuple[int, int] = DEFAULT_RESOLUTION, workers: int = 1,
                    dask: str | bool | None = None, progress=None,
                    kinds: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Observe ``objects`` scenes under ``conditions`` (see the module docstring); ``kinds``
    the shape models the objects cycle through (default all three, in their order).

    ``dask``: ``None``/``False`` for processes on this machine, ``True`` for a local Dask
    cluster, or a scheduler address."""
    extra = () if kinds is None else (tuple(kinds),)
    tasks = [(i, seed, tuple(conditions), tuple(resolution), *extra) for i in range(objects)]
    if dask not in (None, False):
        from cli import cluster

        address = None if dask is True else str(dask)
        with cluster.client(address, workers=workers, processes=True) as client:
            return cluster.map_ordered(client, observe_object, tasks)
    if workers <= 1 or objects <= 1:
        return [_tick(progress, observe_object(t)) for t in tasks]
    with ProcessPoolExecutor(max_workers=workers, initializer=_one_thread) as pool:
        chunk = max(1, min(8, objects // (4 * workers)))
        return [_tick(progress, r) for r in pool.map(observe_object, tasks, chunksize=chunk)]


def _tick(progress, record):
    if progress is not None:
        progress(record)
    return record


def _one_thread() -> None:
    """Worker start: one BLAS/OpenMP thread per process (the processes are the parallelism)."""
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[name] = "1"


def default_workers() -> int:
    """Both cores of this machine (at most 4)."""
    return max(1, min(4, os.cpu_count() or 1))


def flatten(records: Iterable[dict[str, Any]], condition: str) -> list[dict[str, Any]]:
    """Each record's observations under ``condition`` with the object's index and shape."""
    return [{"index": r["index"], "shape": r["shape"], "observers": r["conditions"][condition]}
            for r in records]
