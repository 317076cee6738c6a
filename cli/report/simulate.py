"""A simulation run of the paper's scenario (SPEC sections 2, 5 and 7; paper Section 6).

:func:`simulate` runs a :class:`cli.pipeline.Pipeline` over the scenario's frames (through
``Pipeline.run_frames``, the batch path) and returns a :class:`SimulationResult`;
:func:`write_outputs` writes ``timeline.csv``, the plots like the paper's Figures 8-12,
``trace.svg``, ``viewer.html`` and ``report.md`` into a folder, every file atomically.

>>> from cli.pipeline import Pipeline
>>> result = simulate(Pipeline(), t_end=0.1)
>>> result.frames, result.decision[6:8]
(11, (None, 'Pa'))
"""
from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cli.pipeline.scenario import scenario_observers, time_grid
from cli.report.timeline import Timeline, timeline_columns, write_timeline_csv

__all__ = ["Settings", "SimulationResult", "simulate", "write_timeline", "write_trace",
           "write_simulation_viewer", "write_outputs", "OUTPUT_FILES"]

# The files write_outputs makes, in the order it makes them (plots only with plots=True).
OUTPUT_FILES = ("timeline.csv", "fig08_observers.png", "fig09_observer_masses.png",
                "fig10_observers_compared.png", "fig11_fused_masses.png", "fig12_decisions.png",
                "trace.svg", "viewer.html", "report.md")


@dataclass(frozen=True)
class Settings:
    """What a run was made with (shown in ``report.md``)."""

    t_end: float
    dt: float
    rule: str
    net: str
    dwell: int
    params: Mapping[str, float] = field(default_factory=dict)
    trace_at: float | None = None


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Everything per frame: times, truths (F, O, n), observer masses (F, O, 7), fused
    masses (F, E), net outcome, held decision (``None`` = undecided), stage, fired paths;
    and the traced frame (``trace_index``, its :class:`cli.pipeline.Decision` with a trace)."""

    settings: Settings
    hypotheses: tuple[str, ...]
    observer_elements: tuple[str, ...]
    fused_elements: tuple[str, ...]
    t: np.ndarray
    truths: np.ndarray
    observer_masses: np.ndarray
    fused: np.ndarray
    outcome: tuple[str, ...]
    decision: tuple[str | None, ...]
    step: tuple[str, ...]
    fired: tuple[tuple[str, ...], ...]
    trace_index: int | None = None
    traced: Any = None
    net: Any = field(default=None, repr=False)
    pipeline: Any = field(default=None, repr=False)
    names: tuple[str, ...] = ()

    def name_of(self, hypothesis: str) -> str:
        """The shape name of a hypothesis id (the frame file's, SPEC section 10)."""
        if hypothesis in self.hypotheses and len(self.names) == len(self.hypotheses):
            return self.names[self.hypotheses.index(hypothesis)]
        return hypothesis

    @property
    def frames(self) -> int:
        return len(self.t)

    @property
    def observers(self) -> int:
        return self.truths.shape[1]

    @property
    def timeline(self) -> Timeline:
        """The part the landmarks are read from (:func:`cli.report.landmarks.landmarks`)."""
        return Timeline(tuple(float(x) for x in self.t), self.outcome, self.decision, self.step)

    def fused_of(self, element: str) -> np.ndarray:
        """The fused mass of ``element`` (canonical name) over the frames."""
        return self.fused[:, self.fused_elements.index(element)]


def _pipeline_settings(pipeline: Any) -> tuple[str, str, dict[str, float]]:
    """The rule, the net (its file) and the effective params of ``pipeline``."""
    import nets

    net = Path(getattr(pipeline, "net_path", None) or "decision")
    shipped = net.parent.resolve() == nets.DIRECTORY and net.stem in nets.names()
    params = {k: float(v) for k, v in dict(getattr(pipeline, "params", None) or {}).items()}
    return str(pipeline.rule), net.stem if shipped else str(net), params


def simulate(pipeline: Any, t_end: float = 10.0, dt: float = 0.01, dwell: int = 1,
             trace_at: float | None = None) -> SimulationResult:
    """Run ``pipeline`` over the paper's scenario from 0 to ``t_end`` s in steps of ``dt``.

    ``dwell`` is the sequence semantics' dwell (SPEC section 5). With ``trace_at``, the frame
    nearest that time is decided once more with a firing trace (the previous frame's decision
    given as the one to keep), for :func:`write_trace`.
    """
    if not isinstance(dwell, int) or dwell < 1:
        raise ValueError(f"dwell must be an integer >= 1 frame, got {dwell!r}")
    t = time_grid(t_end, dt)
    hypotheses = tuple(pipeline.hypotheses)
    truths = scenario_observers(t, len(hypotheses))
    runs = pipeline.run_frames(truths, dwell=dwell)
    decision = tuple(None if d is None else str(d) for d in runs.decision)
    trace_index = traced = None
    if trace_at is not None:
        trace_index = int(np.argmin(np.abs(t - float(trace_at))))
        previous = decision[trace_index - 1] if trace_index > 0 else None
        traced = pipeline.decide([list(map(float, row)) for row in truths[trace_index]],
                                 previous=previous, trace=True)
    rule, net, params = _pipeline_settings(pipeline)
    return SimulationResult(
        settings=Settings(float(t_end), float(dt), rule, net, dwell, params, trace_at),
        hypotheses=hypotheses,
        observer_elements=tuple(pipeline.observer_elements),
        fused_elements=tuple(pipeline.fused_elements),
        t=t,
        truths=truths,
        observer_masses=np.asarray(runs.observers, dtype=np.float64),
        fused=np.asarray(runs.fused, dtype=np.float64),
        outcome=tuple(str(o) for o in runs.outcome),
        decision=decision,
        step=tuple(str(s) for s in runs.step),
        fired=tuple(tuple(f) for f in runs.fired),
        trace_index=trace_index,
        traced=traced,
        net=getattr(pipeline, "net", None),
        pipeline=pipeline,
        names=tuple(pipeline.spec.name_of(h) for h in hypotheses),
    )


def write_timeline(result: SimulationResult, path: str | os.PathLike[str]) -> Path:
    """Write ``timeline.csv`` (columns: :func:`cli.report.timeline.timeline_columns`) atomically."""
    header = timeline_columns(result.hypotheses, result.observers,
                              result.observer_elements, result.fused_elements)

    def rows():
        for i in range(result.frames):
            yield ([float(result.t[i])]
                   + [float(x) for x in result.truths[i].reshape(-1)]
                   + [float(x) for x in result.observer_masses[i].reshape(-1)]
                   + [float(x) for x in result.fused[i]]
                   + [result.outcome[i], result.decision[i], result.step[i]])

    write_timeline_csv(path, header, rows())
    return Path(path)


def write_trace(result: SimulationResult, folder: str | os.PathLike[str],
                render: bool = True, **options: Any) -> tuple[Path | None, str]:
    """Write the traced frame's picture: ``trace.svg``, or ``trace.dot`` where Graphviz's
    ``dot`` is missing (or ``render`` is false). Returns (path or None, a one-line note)."""
    from cli.report.tracepic import write_trace_picture

    if result.traced is None or result.trace_index is None or result.traced.trace is None:
        return None, "No frame was traced (no --trace-at)."
    net = result.net
    if net is None:
        from cli.netref import load_net

        net = load_net(result.settings.net)
    return write_trace_picture(net, result.traced.trace, Path(folder), "trace", render=render,
                               **options)


def write_simulation_viewer(result: SimulationResult, path: str | os.PathLike[str]) -> Path:
    """Write ``viewer.html`` (SPEC section 13) for the run, opened at the traced frame."""
    from cli.report.viewer import simulation_rows, write_viewer

    s = result.settings
    settings = {"rule": s.rule, "net": s.net, "frames": result.frames, "dt": f"{s.dt:g} s",
                "dwell": s.dwell}
    return write_viewer(result.pipeline, simulation_rows(result), path,
                        title="dsmt-grasp simulate: the paper's scenario", settings=settings,
                        start=result.trace_index or 0)


def write_outputs(result: SimulationResult, folder: str | os.PathLike[str], *,
                  plots: bool = True,
                  progress: Callable[[str], None] | None = None,
                  trace_options: Mapping[str, Any] | None = None) -> list[Path]:
    """Write every output of a run into ``folder`` (made if needed); returns the paths written.

    ``progress`` is called with a file's name after each file is written.
    """
    from cli.report import plots as plotting
    from cli.report.summary import write_report

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    tick = progress or (lambda name: None)
    written = [write_timeline(result, out / "timeline.csv")]
    tick("timeline.csv")
    figures: list[Path] = []
    if plots:
        for name, draw in plotting.FIGURES:
            figures.append(draw(result, out / name))
            tick(name)
    trace_path, trace_note = write_trace(result, out, **dict(trace_options or {}))
    if trace_path is not None:
        written.append(trace_path)
    tick(trace_path.name if trace_path else "trace")
    if result.pipeline is not None:
        written.append(write_simulation_viewer(result, out / "viewer.html"))
        tick("viewer.html")
    written += figures
    written.append(write_report(result, out / "report.md", figures=figures,
                                trace=trace_path, trace_note=trace_note))
    tick("report.md")
    return written
