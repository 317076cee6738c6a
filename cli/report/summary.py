"""``report.md`` of a simulation run: settings, the landmarks of SPEC section 5 checked in
this run's timeline, counts per stage and decision, the plots and the trace picture.
"""
from __future__ import annotations

import os
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from cli.atomic import atomic_write_text
from cli.report.landmarks import Landmark, landmarks

if TYPE_CHECKING:  # pragma: no cover
    from cli.report.simulate import SimulationResult

__all__ = ["Landmark", "landmarks", "landmark_headline", "render_report", "write_report",
           "stages_in_net_order", "FIGURE_TITLES"]

FIGURE_TITLES = {
    "fig08_observers.png": "Observer truths (paper Figure 8)",
    "fig09_observer_masses.png": "Observer masses (paper Figure 9)",
    "fig10_observers_compared.png": "Observer 1 vs observer 2 per shape (paper Figure 10)",
    "fig11_fused_masses.png": "Fused masses (paper Figure 11)",
    "fig12_decisions.png": "Decision over time (paper Figure 12)",
}


def _table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def _runs(decision: Sequence[str | None]) -> int:
    """Number of times the held decision changes to another shape."""
    return sum(1 for a, b in zip(decision, decision[1:]) if None not in (a, b) and a != b)


def stages_in_net_order(net: Any) -> tuple[str, ...]:
    """The stage labels of ``net`` in the order a token meets them: breadth first from the
    initially marked places, transitions of one place in priority and file order.

    >>> import nets, petri
    >>> stages_in_net_order(petri.load(nets.path("decision")))
    ('gate', 'sub_p1', 'sub_p2', 'sub_p3', 'D')
    """
    from petri._common import as_flat

    flat = as_flat(net)
    by_input: dict[str, list[Any]] = {}
    for t in sorted(flat.transitions, key=lambda t: t.priority):
        for place in t.inputs:
            by_input.setdefault(place, []).append(t)
    seen_places = [p for p, n in flat.initial_marking.items() if n]
    stages: dict[str, None] = {}
    done: set[str] = set()
    i = 0
    while i < len(seen_places):
        for t in by_input.get(seen_places[i], ()):
            if t.path in done:
                continue
            done.add(t.path)
            if t.stage:
                stages.setdefault(t.stage, None)
            seen_places += [p for p in t.outputs if p not in seen_places]
        i += 1
    stages.update((t.stage, None) for t in flat.transitions if t.stage)  # unreachable ones last
    return tuple(stages)


def _holds(result: "SimulationResult") -> str:
    """``the net held on 120 of 1001 frames (12.0%): gate 118, sub_p2 2``."""
    n = result.frames
    by_stage = Counter(step for outcome, step in zip(result.outcome, result.step)
                       if outcome == "hold")
    total = sum(by_stage.values())
    order = _stage_order(result, by_stage)
    where = ", ".join(f"{st or 'no stage'} {by_stage[st]}" for st in order if by_stage.get(st))
    return (f"The net held on {total} of {n} frames (hold fraction {total / n:.1%})"
            + (f", by stage: {where}" if where else ""))


def _stage_order(result: "SimulationResult", counts: Any) -> list[str]:
    known = list(stages_in_net_order(result.net)) if result.net is not None else []
    return known + sorted(set(counts) - set(known), key=str)


def landmark_headline(marks: Sequence[Landmark]) -> str:
    """``8/8 hold``, or ``3/3 checkable landmarks hold (5 not in this run)``.

    >>> landmark_headline([Landmark("a", "x", "x", True), Landmark("b", "y", "-", None)])
    '1/1 checkable landmarks hold (1 not in this run)'
    """
    checked = [lm for lm in marks if lm.checked]
    passed = sum(1 for lm in checked if lm.ok)
    if len(checked) == len(marks):
        return f"{passed}/{len(marks)} hold"
    return (f"{passed}/{len(checked)} checkable landmarks hold "
            f"({len(marks) - len(checked)} not in this run)")


def render_report(result: "SimulationResult", *, figures: Sequence[Path] = (),
                  trace: Path | None = None, trace_note: str = "") -> str:
    """The Markdown text of ``report.md`` (file links are relative to the report's folder)."""
    s = result.settings
    marks = landmarks(result.timeline)
    params = ", ".join(f"`{k}={v:g}`" for k, v in sorted(s.params.items())) or "defaults"
    lines = ["# Simulation report", "",
             f"The paper's scenario (SPEC section 2): {result.observers} observers, "
             f"{result.frames} frames, t = {result.t[0]:.2f} .. {result.t[-1]:.2f} s.", ""]
    lines += _table(["setting", "value"], [
        ("t_end", f"{s.t_end:g} s"), ("dt", f"{s.dt:g} s"), ("frames", result.frames),
        ("rule", f"`{s.rule}`"), ("net", f"`{s.net}`"), ("params", params),
        ("dwell", f"{s.dwell} frame(s)"),
        ("traced frame", "none" if result.trace_index is None
         else f"t = {result.t[result.trace_index]:.2f} s"),
    ])
    if tuple(result.hypotheses) == ("Sp", "Pa", "Cy"):
        lines += ["", f"## Landmarks (SPEC section 5): {landmark_headline(marks)}", "",
                  "Checked in this run's `timeline.csv`. They are the paper's, for its scenario "
                  "over 0-10 s with the default rule, params and dwell; other settings may "
                  "legitimately move them. A landmark at a time this run has no frame for "
                  "(after its end, or off its `dt` grid) is not checked (n/a).", ""]
        lines += _table(["", "landmark", "expected", "found in this run"],
                        [(lm.status, lm.name, lm.expected, lm.found) for lm in marks])
    else:
        lines += ["", "## Landmarks", "", "The paper's landmarks are for its frame "
                  "(Sp, Pa, Cy); this run's frame is "
                  f"{', '.join(f'{h} ({result.name_of(h)})' for h in result.hypotheses)} "
                  "with the scenario of SPEC section 10, so none is checked.", ""]

    n = result.frames
    stage_counts = Counter(result.step)
    lines += ["", "## Stages", "", "Which stage of the net produced each frame's outcome.", ""]
    lines += _table(["stage", "frames", "share"],
                    [(st, stage_counts.get(st, 0), f"{stage_counts.get(st, 0) / n:.1%}")
                     for st in _stage_order(result, stage_counts)])
    dec_counts = Counter(result.decision)
    lines += ["", "## Decisions", "",
              f"{_holds(result)}; the held decision changed {_runs(result.decision)} time(s).",
              ""]
    lines += _table(["decision", "frames", "share"],
                    [(f"{result.name_of(d)} (`{d}`)", dec_counts.get(d, 0),
                      f"{dec_counts.get(d, 0) / n:.1%}") for d in result.hypotheses]
                    + [("undecided", dec_counts.get(None, 0), f"{dec_counts.get(None, 0) / n:.1%}")])

    if figures:
        lines += ["", "## Plots", ""]
        for f in figures:
            title = FIGURE_TITLES.get(f.name, f.stem)
            lines += [f"### {title}", "", f"![{title}]({f.name})", ""]
    lines += ["", "## Trace", ""]
    if result.trace_index is not None and result.traced is not None:
        i, d = result.trace_index, result.traced
        lines += [f"The net's firing trace at t = {result.t[i]:.2f} s: outcome `{d.outcome}`, "
                  f"decision {result.name_of(d.decision) if d.decision else 'undecided'} (step `{d.step}`), fired "
                  + ", ".join(f"`{p}`" for p in d.fired) + ".", ""]
    if trace is not None and trace.suffix == ".svg":
        lines += [f"![firing trace]({trace.name})", ""]
    elif trace is not None:
        lines += [f"[{trace.name}]({trace.name})", ""]
    if trace_note:
        lines += [trace_note, ""]
    lines += ["See `docs/reading-traces.md` for how to read the picture.", ""]
    return "\n".join(lines)


def write_report(result: "SimulationResult", path: str | os.PathLike[str], *,
                 figures: Sequence[Path] = (), trace: Path | None = None,
                 trace_note: str = "") -> Path:
    """Write ``report.md`` atomically; returns its path."""
    atomic_write_text(path, render_report(result, figures=figures, trace=trace,
                                          trace_note=trace_note))
    return Path(path)
