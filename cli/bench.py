"""Measure the pipeline's speed on this machine (issue 5; SPEC section 8).

- single-frame latency of :meth:`cli.pipeline.Pipeline.decide` (trace off): median and p99
  over ``calls`` calls, one ``perf_counter_ns`` pair per call;
- batch throughput of :meth:`~cli.pipeline.Pipeline.run_frames` over ``frames`` frames, and
  the peak resident memory of a fresh child process that does only that batch run
  (``resource.getrusage`` in the child);
- the hand-written baseline (:mod:`cli.bench_baseline`) on the same frames, so the ratios
  come from one run;
- for n = 4 beside n = 3 (SPEC section 10, rule ``classic``): batch frames per second
  (``batch_frames_per_s_n4``: ``run_frames`` with the observer and fused mass arrays) and the
  single-frame median, on a generated four-shape cascade; and the decision-only batch path
  (``run_frames(masses=False)``, what ``decide --input`` with the slim CSV/Parquet columns
  runs) on the same frames: ``batch_decisions_per_s_n3``, ``batch_decisions_per_s_n4`` and
  their ratio ``batch_n4_over_n3_time_per_decision``;
- ``scale``: ``classic`` fusion of 10 sources on n = 4 and n = 5 (5 focal elements per
  source, drawn seeded from the unions of hypotheses) and the hyper-power set n = 5.

``frame`` (``bench --frame``, default the shipped one) is the frame of the pipeline whose
single-frame latency, batch throughput and memory are measured, on SPEC section 10's scenario
for its n (the paper's for n = 3); the baseline is the hand-written shipped cascade whatever
the frame, and the n = 4 figures always use the generated four-shape cascade.
"""
from __future__ import annotations

import json
import random
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from cli.bench_baseline import decide_baseline
from cli.pipeline import Pipeline
from cli.pipeline.scenario import paper_observers, scenario_observers

__all__ = ["single_latency", "baseline_latency", "batch_throughput", "peak_memory",
           "scale", "run_all", "scenario_truths", "four_shape_pipeline", "n4_figures"]

_CHILD = """\
import json, resource, sys, time
import numpy as np
from cli.pipeline import Pipeline
from cli.bench import scenario_truths
frames = int(sys.argv[1])
p = Pipeline(frame=sys.argv[2] if len(sys.argv) > 2 else None)
truths = scenario_truths(frames, p.spec.n)
start = time.perf_counter()
p.run_frames(truths)
seconds = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print(json.dumps({"seconds": seconds, "peak_mib": peak}))
"""


def scenario_truths(frames: int, n: int = 3) -> np.ndarray:
    """``frames`` frames of the scenario of ``n`` hypotheses (two observers; the paper's for
    n = 3, SPEC section 10's otherwise), repeated over 10 s."""
    t = (np.arange(frames, dtype=np.float64) % 1001) * 0.01
    return paper_observers(t) if n == 3 else scenario_observers(t, n)


def _timed(fn: Callable[[Any], Any], items: list[Any]) -> list[float]:
    clock = time.perf_counter_ns
    out = []
    for item in items:
        t0 = clock()
        fn(item)
        out.append((clock() - t0) / 1000.0)
    return out


def _stats(us: list[float]) -> tuple[float, float]:
    us = sorted(us)
    return statistics.median(us), us[min(len(us) - 1, int(0.99 * len(us)))]


def _frames(calls: int, n: int = 3) -> list[list[tuple[float, ...]]]:
    truths = scenario_truths(calls, n)
    return [[tuple(map(float, row)) for row in frame] for frame in truths]


def single_latency(calls: int = 20_000, frame: Any = None) -> tuple[float, float]:
    """Median and p99 (µs) of one ``Pipeline.decide`` call on the scenario's frames."""
    p = Pipeline(frame=frame)
    items = _frames(calls, p.spec.n)
    _timed(p.decide, items[:200])  # warm up
    return _stats(_timed(p.decide, items))


def baseline_latency(calls: int = 20_000) -> tuple[float, float]:
    """Median and p99 (µs) of the hand-written baseline on the same frames."""
    items = _frames(calls)
    _timed(decide_baseline, items[:200])
    return _stats(_timed(decide_baseline, items))


def _best(run: Callable[[Any], Any], item: Any, repeats: int) -> float:
    """The least wall time (s) of ``repeats`` calls ``run(item)``, the least disturbed by
    other load (as ``timeit`` advises)."""
    return _best_times(run, item, repeats)[0]


def _best_times(run: Callable[[Any], Any], item: Any, repeats: int) -> tuple[float, float]:
    """The least wall time and the least CPU time of this process (both threads' work,
    whatever the other load) of ``repeats`` calls ``run(item)``, in seconds."""
    wall = cpu = float("inf")
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        run(item)
        wall = min(wall, time.perf_counter() - start)
        cpu = min(cpu, time.process_time() - start_cpu)
    return wall, cpu


def batch_throughput(frames: int = 1_000_000, repeats: int = 10,
                     frame: Any = None) -> tuple[float, str]:
    """Frames per second of ``Pipeline.run_frames`` over ``frames`` scenario frames (the
    best of ``repeats`` runs, the least disturbed by other load, as ``timeit`` advises) and
    the batch backend that ran them (``numba`` or ``numpy``, see :mod:`cli.pipeline.fastpath`)."""
    p = Pipeline(frame=frame)
    p.run_frames(scenario_truths(1000, p.spec.n))  # compile (or load the numba cache) once
    truths = scenario_truths(frames, p.spec.n)
    return frames / _best(p.run_frames, truths, repeats), p.last_backend or "numpy"


def four_shape_pipeline(backend: str = "auto") -> Pipeline:
    """A pipeline of four hypotheses (the shipped three and a cone, rule ``classic``) on
    the cascade :mod:`cli.pipeline.netgen` writes for it, in a temporary folder."""
    import tempfile
    from pathlib import Path

    from cli.pipeline.frame import parse
    from cli.pipeline.netgen import write_cascade

    spec = parse({"frame": "bench-four", "hypotheses": [
        {"id": h, "name": n, "grasp": {"type": g, "family": "power"}} for h, n, g in (
            ("Sp", "sphere", "spherical"), ("Pa", "parallelepiped", "prismatic"),
            ("Cy", "cylinder", "cylindrical"), ("Co", "cone", "lateral"))]}, "<bench frame>")
    folder = Path(tempfile.mkdtemp(prefix="dsmt-bench-"))
    write_cascade(spec, folder)
    return Pipeline(frame=folder / "frame.yaml", backend=backend)


def n4_figures(frames: int = 200_000, calls: int = 5_000, repeats: int = 10) -> dict[str, Any]:
    """SPEC section 10's speed for n = 4 beside n = 3, both ``classic``: batch frames per
    second (scenario of SPEC section 10) and the single-frame median (µs); n = 3 also on the
    ``compiled`` backend, the one ``auto`` takes for n = 4. Each batch figure is the best of
    ``repeats`` runs, as :func:`batch_throughput`'s: on shared cores the short n = 3 run
    (about 7 ms) finds an undisturbed window more often than the n = 4 one, so a best of
    three measured the load as much as the ratio. ``batch_cpu_ns_per_frame_*`` is the
    least CPU time of the process per frame (both threads), and
    ``batch_n4_over_n3_cpu_per_frame`` its ratio: the work a frame costs, whatever share of
    the two cores the run got."""
    out: dict[str, Any] = {}
    t = (np.arange(frames, dtype=np.float64) % 1001) * 0.01
    runs = ((3, "n3_classic", Pipeline(rule="classic")), (4, "n4", four_shape_pipeline()),
            (3, "n3_classic_compiled", Pipeline(rule="classic", backend="compiled")))
    decisions = {"n3_classic": "n3", "n4": "n4"}  # the decision-only figures' keys
    for n, key, pipe in runs:
        truths = scenario_observers(t, n)
        pipe.run_frames(truths[:1000])
        wall, cpu = _best_times(pipe.run_frames, truths, repeats)
        out[f"batch_frames_per_s_{key}"] = frames / wall
        out[f"batch_cpu_ns_per_frame_{key}"] = cpu / frames * 1e9
        out[f"batch_backend_{key}"] = pipe.last_backend
        if key in decisions:
            pipe.run_frames(truths[:1000], masses=False)  # compile the decision-only variant
            seconds = _best(lambda x: pipe.run_frames(x, masses=False), truths, repeats)
            out[f"batch_decisions_per_s_{decisions[key]}"] = frames / seconds
        items = [[tuple(map(float, o)) for o in row] for row in truths[:calls]]
        _timed(pipe.decide, items[:100])
        out[f"single_us_median_{key}"] = _stats(_timed(pipe.decide, items))[0]
    out["batch_n4_over_n3_time_per_frame"] = (out["batch_frames_per_s_n3_classic"]
                                              / out["batch_frames_per_s_n4"])
    out["batch_n4_over_n3_cpu_per_frame"] = (out["batch_cpu_ns_per_frame_n4"]
                                             / out["batch_cpu_ns_per_frame_n3_classic"])
    out["batch_n4_over_n3_time_per_decision"] = (out["batch_decisions_per_s_n3"]
                                                 / out["batch_decisions_per_s_n4"])
    out["batch_n4_over_n3_compiled_time_per_frame"] = (
        out["batch_frames_per_s_n3_classic_compiled"] / out["batch_frames_per_s_n4"])
    out["single_n4_over_n3_time_per_frame"] = (out["single_us_median_n4"]
                                               / out["single_us_median_n3_classic"])
    return out


def peak_memory(frames: int = 1_000_000, frame: Any = None) -> dict[str, float]:
    """``{"seconds", "peak_mib"}`` of a fresh process doing only the batch run."""
    extra = [] if frame is None else [str(frame)]
    out = subprocess.run([sys.executable, "-c", _CHILD, str(frames), *extra],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def scale(seed: int = 0) -> dict[str, Any]:
    """``classic`` fusion of 10 sources on n = 4, 5 and the hyper-power set of n = 5."""
    from dsmt import Frame, Mass, combine
    from dsmt.lattice import hyperpower

    rng = random.Random(seed)
    rows = []
    for n in (4, 5):
        frame = Frame(tuple(f"h{i}" for i in range(n)))
        unions = []
        for bits in range(1, 2 ** n):
            unions.append("|".join(frame.names[i] for i in range(n) if bits >> i & 1))
        sources = []
        for _ in range(10):
            focal = rng.sample(unions, 5)
            weights = [rng.random() + 0.01 for _ in focal]
            total = sum(weights)
            sources.append(Mass(frame, {e: w / total for e, w in zip(focal, weights)}))
        start = time.perf_counter()
        combine(sources, "classic")
        rows.append({"n": n, "sources": 10, "seconds": time.perf_counter() - start})
    start = time.perf_counter()
    hyperpower(Frame(tuple(f"h{i}" for i in range(5))))
    return {"scale": rows, "hyperpower_n5_seconds": time.perf_counter() - start}


def run_all(frames: int = 1_000_000, calls: int = 20_000, frame: Any = None) -> dict[str, Any]:
    """Every figure of ``dsmt-grasp bench`` in one run, with the ratios (``frame``: see the
    module docstring)."""
    single_median, single_p99 = single_latency(calls, frame)
    base_median, base_p99 = baseline_latency(calls)
    per_s, backend = batch_throughput(frames, frame=frame)
    child = peak_memory(frames, frame)
    base_per_s = 1e6 / base_median
    n4 = n4_figures(min(frames, 200_000), min(calls, 5_000))
    spec = Pipeline(frame=frame).spec
    return {
        **n4,
        "frame": spec.label,
        "frame_ids": list(spec.ids),
        "single_us_median": single_median,
        "single_us_p99": single_p99,
        "baseline_us_median": base_median,
        "baseline_us_p99": base_p99,
        "batch_frames_per_s": per_s,
        "batch_frames": frames,
        "batch_backend": backend,
        "batch_peak_mib": child["peak_mib"],
        "batch_child_seconds": child["seconds"],
        "baseline_frames_per_s": base_per_s,
        "single_over_baseline": single_median / base_median,
        "batch_over_baseline": per_s / base_per_s,
    }
