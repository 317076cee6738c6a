"""Learn the decision net's thresholds (hold, t_A, t_B, t_C) from labelled frames.

Input: a CSV with the columns of ``decide --input`` (``obsK.ID`` for each hypothesis id of
the frame, ``obsK.Sp``, ``obsK.Pa``, ``obsK.Cy`` for the shipped one, per observer K; empty
cells for a missing observer) and ``label`` (the true shape: an id or a shape name of the
frame, e.g. ``Sp`` or ``sphere``, or ``box`` for the parallelepiped); other columns are ignored. ``study --out`` writes such a file (``frames.csv``).

Search: coordinate descent over a grid (0.05 to 0.95 in steps of 0.05) for each threshold in
turn, two sweeps; each candidate is scored on the batch path
(:meth:`cli.pipeline.Pipeline.run_frames`) by its outcome per frame (a ``hold`` is no
decision). Objectives: ``accuracy`` (correct outcomes over all frames: a hold counts as
wrong) or ``precision`` (correct over decided frames, among candidates whose hold rate is at
most ``max_hold``). A candidate only replaces the current value when it scores strictly
better, so ties keep the defaults. With a Dask client the candidates of each step are scored
on the cluster.
"""
from __future__ import annotations

import csv
import io
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cli.errors import CliError
from cli.study.hypotheses import SHIPPED, Hypotheses

__all__ = ["THRESHOLDS", "GRID", "OBJECTIVES", "Labelled", "Score", "read_labelled",
           "score_params", "calibrate"]

#: The params learnt.
THRESHOLDS = ("hold", "t_A", "t_B", "t_C")
#: The values tried for each.
GRID = tuple(round(0.05 * i, 2) for i in range(1, 20))
OBJECTIVES = ("accuracy", "precision")
_OBS = re.compile(r"^obs([1-9][0-9]*)\.([A-Za-z_][A-Za-z0-9_]*)$")


class CalibrateError(CliError, ValueError):
    """A labelled file that cannot be used (exit status 2)."""


@dataclass(frozen=True)
class Labelled:
    """Truths (F, O, 3; NaN for a missing observer) and labels (F,) of hypothesis ids."""

    truths: np.ndarray
    labels: np.ndarray


@dataclass(frozen=True)
class Score:
    accuracy: float
    hold_rate: float
    precision: float

    def to_json(self) -> dict[str, float]:
        return {"accuracy": round(self.accuracy, 6), "hold_rate": round(self.hold_rate, 6),
                "precision": round(self.precision, 6)}


def read_labelled(text: str, where: str, hypotheses: Hypotheses = SHIPPED) -> Labelled:
    """Parse a labelled CSV (see the module docstring) with the columns ``obsK.ID`` of the
    frame's ids (``hypotheses``, default the shipped frame's); :class:`CalibrateError` with
    the line for a bad cell.

    >>> data = read_labelled("obs1.Sp,obs1.Pa,obs1.Cy,label\\n0.9,0.1,0.2,Sp\\n,,,Pa\\n", "x.csv")
    >>> data.truths.shape, data.labels.tolist()
    ((2, 1, 3), ['Sp', 'Pa'])
    """
    reader = csv.reader(io.StringIO(text))
    ids = hypotheses.ids
    n = len(ids)
    want = ", ".join(f"obsK.{h}" for h in ids)
    header = next(reader, None)
    if header is None:
        raise CalibrateError(f"{where}: empty file; expected a CSV header with {want}, label")
    header = [h.strip().lstrip("\ufeff") for h in header]
    columns: dict[tuple[int, str], int] = {}
    for i, name in enumerate(header):
        m = _OBS.match(name)
        if m and m.group(2) in ids:
            columns[(int(m.group(1)), m.group(2))] = i
    observers = sorted({k for k, _ in columns})
    if not observers or "label" not in header:
        raise CalibrateError(f"{where}:1: expected columns {want} (K = 1, 2, "
                             "...) and label; got " + ", ".join(header[:12]))
    for k in observers:
        for h in ids:
            if (k, h) not in columns:
                raise CalibrateError(f"{where}:1: observer {k} has no column obs{k}.{h}")
    at = header.index("label")
    rows, labels = [], []
    for line, cells in enumerate(reader, 2):
        if not any(c.strip() for c in cells):
            continue
        if len(cells) < len(header):
            raise CalibrateError(f"{where}:{line}: {len(cells)} cells; expected {len(header)}")
        try:
            labels.append(hypotheses.label(cells[at]))
        except ValueError as exc:
            raise CalibrateError(f"{where}:{line}: label: {exc}") from None
        frame = []
        for k in observers:
            texts = [cells[columns[(k, h)]].strip() for h in ids]
            if all(t in ("", "null") for t in texts):
                frame.append([np.nan] * n)
                continue
            try:
                values = [float(t) for t in texts]
            except ValueError:
                raise CalibrateError(f"{where}:{line}: observer {k}: expected numbers in "
                                     f"[0, 1] or {n} empty cells, got {texts}") from None
            if not all(0.0 <= v <= 1.0 for v in values):
                raise CalibrateError(f"{where}:{line}: observer {k}: truths {values} are not "
                                     "all in [0, 1]")
            frame.append(values)
        rows.append(frame)
    if not rows:
        raise CalibrateError(f"{where}: no labelled frames after the header")
    return Labelled(np.array(rows, dtype=float), np.array(labels, dtype=object))


def score_params(data: Labelled, params: Mapping[str, float], pipeline_args: Mapping[str, Any]) -> Score | None:
    """Accuracy, hold rate and precision of ``params`` on ``data`` (``None``: the net
    refuses these values, e.g. outside a declared range)."""
    from cli.pipeline import Pipeline, PipelineError

    base = dict(pipeline_args.get("params") or {})
    try:
        pipeline = Pipeline(rule=pipeline_args.get("rule", "paper"), params={**base, **params},
                            net=pipeline_args.get("net", "decision"),
                            reliability=pipeline_args.get("reliability"),
                            frame=pipeline_args.get("frame"))
    except PipelineError:
        return None
    outcome = np.array(list(pipeline.run_frames(data.truths).outcome), dtype=object)
    decided = np.isin(outcome, pipeline.spec.ids)
    correct = outcome == data.labels
    n = len(outcome)
    return Score(float(correct.sum()) / n, 1.0 - float(decided.sum()) / n,
                 float(correct.sum()) / max(1, int(decided.sum())))


def _value(score: Score | None, objective: str, max_hold: float) -> float:
    if score is None:
        return -1.0
    if objective == "precision":
        return score.precision if score.hold_rate <= max_hold else -1.0
    return score.accuracy


def _score_one(task: tuple[Labelled, dict[str, float], dict[str, Any]]) -> Score | None:
    data, params, args = task
    return score_params(data, params, args)


def calibrate(data: Labelled, pipeline_args: Mapping[str, Any], objective: str = "accuracy",
              max_hold: float = 0.2, sweeps: int = 2, dask_client: Any = None) -> dict[str, Any]:
    """The thresholds that maximise ``objective`` on ``data``; returns ``params``, the
    ``before`` and ``after`` scores and the number of candidates tried."""
    from cli.pipeline import Pipeline

    if objective not in OBJECTIVES:
        raise CalibrateError(f"unknown objective {objective!r}; expected one of {', '.join(OBJECTIVES)}")
    args = dict(pipeline_args)
    start_pipeline = Pipeline(rule=args.get("rule", "paper"), params=args.get("params") or {},
                              net=args.get("net", "decision"), reliability=args.get("reliability"),
                              frame=args.get("frame"))
    current = {k: float(start_pipeline.params[k]) for k in THRESHOLDS if k in start_pipeline.params}
    missing = [k for k in THRESHOLDS if k not in current]
    if missing:
        raise CalibrateError(f"net {args.get('net', 'decision')} has no param {', '.join(missing)}; "
                             "calibrate learns hold, t_A, t_B, t_C of a decision net")
    before = score_params(data, current, args)
    best = _value(before, objective, max_hold)
    tried = 1
    for _ in range(sweeps):
        changed = False
        for name in THRESHOLDS:
            candidates = [{**current, name: v} for v in GRID if v != current[name]]
            tasks = [(data, c, args) for c in candidates]
            if dask_client is not None:
                from cli import cluster

                scores = cluster.map_ordered(dask_client, _score_one, tasks)
            else:
                scores = [_score_one(t) for t in tasks]
            tried += len(candidates)
            for cand, sc in zip(candidates, scores):
                value = _value(sc, objective, max_hold)
                if value > best + 1e-12:
                    best, current, changed = value, cand, True
        if not changed:
            break
    after = score_params(data, current, args)
    return {"params": current, "before": before.to_json() if before else None,
            "after": after.to_json() if after else None, "candidates": tried,
            "frames": int(len(data.labels)), "objective": objective}


def params_yaml(result: Mapping[str, Any], source: str, rule: str) -> str:
    """The params file ``--params`` takes, with the before/after scores as comments."""
    b, a = result["before"], result["after"]
    lines = [f"# dsmt-grasp calibrate: {result['frames']} labelled frames from {source}, "
             f"rule {rule}, objective {result['objective']}",
             f"# before: accuracy {b['accuracy']:.4f}, hold rate {b['hold_rate']:.4f}",
             f"# after:  accuracy {a['accuracy']:.4f}, hold rate {a['hold_rate']:.4f}"]
    lines += [f"{k}: {v:g}" for k, v in result["params"].items()]
    return "\n".join(lines) + "\n"


def read_labelled_file(path: str, hypotheses: Hypotheses = SHIPPED) -> Labelled:
    """:func:`read_labelled` of a file (``-`` = stdin)."""
    import sys

    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise CalibrateError(f"--input {path}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise CalibrateError(f"--input {path}: not UTF-8 text") from None
    return read_labelled(text, path, hypotheses)
