"""The decision methods the study compares (SPEC section 11), on the same observations.

- ``stereo``, ``kinect``: that sensor alone, the shape of its highest truth;
- ``average``: the highest mean truth of the sensors that saw the object;
- ``weighted``: the highest reliability-weighted mean truth;
- ``dempster``, ``pcr5``: the rule's fusion of the (discounted) observer masses on Shafer's
  model, the shape of the highest pignistic probability;
- ``classic+net``, ``paper+net``: the rule's fusion and the decision net (SPEC section 5);
  a ``hold`` is no decision (``paper+net`` only for frames of three hypotheses, SPEC
  section 10).

The hypotheses are those of the frame (:class:`cli.study.hypotheses.Hypotheses`, default the
shipped Sp, Pa, Cy): truths, labels and the confusion matrices use its ids.

Fusion discounts each observer by its reliability (Shafer discounting, SPEC section 2). A
pipeline carries one reliability per observer, so frames are grouped by their reliabilities
rounded to :data:`RELIABILITY_STEP` and each group is decided on the batch path
(:meth:`cli.pipeline.Pipeline.decide_frames`). No decision (a hold, or no sensor saw the
object) counts against accuracy and towards ``hold_rate``. ``ms_per_object`` is the CPU time
of the sensing the method needs (the drop excluded) plus that of its decisions.
"""
from __future__ import annotations

import time
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from cli.study.hypotheses import SHIPPED, Hypotheses

__all__ = ["METHODS", "CONDITIONS", "RELIABILITY_STEP", "NO_DECISION", "evaluate",
           "condition_arrays", "pignistic_choice", "score_choices"]

#: The methods, in report order.
METHODS = ("stereo", "kinect", "average", "weighted", "dempster", "pcr5", "classic+net",
           "paper+net")
#: The study's conditions (the names of :data:`cli.sensing.sensors.CONDITIONS`).
CONDITIONS = ("nominal", "far", "noisy_stereo", "kinect_holes")
#: Reliabilities are rounded to this step to share a pipeline between frames.
RELIABILITY_STEP = 0.05
#: The column of the confusion matrix for "no decision".
NO_DECISION = "hold"
_FUSION = {"dempster": "dempster", "pcr5": "pcr5", "classic+net": "classic", "paper+net": "paper"}


def condition_arrays(records: Sequence[dict[str, Any]], condition: str,
                     hypotheses: Hypotheses = SHIPPED):
    """Truths (N, 2, n; NaN for a missing observer), reliabilities (N, 2), labels (N,) and
    the sensing CPU seconds (N, 2) of ``condition``."""
    n = len(records)
    t = np.full((n, 2, len(hypotheses.ids)), np.nan)
    a = np.zeros((n, 2))
    cpu = np.zeros((n, 2))
    labels = []
    for i, r in enumerate(records):
        labels.append(hypotheses.label(r["shape"]))
        for j, o in enumerate(r["conditions"][condition]):
            row = hypotheses.truths(o["scores"])
            if row is not None:
                t[i, j] = row
            a[i, j] = o["reliability"]
            cpu[i, j] = o["cpu_s"]
    return t, a, np.array(labels, dtype=object), cpu


def _argmax(values: np.ndarray, ids: Sequence[str]) -> np.ndarray:
    """The hypothesis of each row's highest value (first on ties); NO_DECISION for NaN rows."""
    out = np.full(len(values), NO_DECISION, dtype=object)
    ok = ~np.isnan(values).all(axis=1)
    out[ok] = np.array(ids, dtype=object)[np.nanargmax(values[ok], axis=1)]
    return out


def pignistic_choice(fused: dict[str, float], ids: Sequence[str] = SHIPPED.ids) -> str:
    """The hypothesis of the highest pignistic probability of masses on Shafer's model
    (keys are unions such as ``Sp|Pa``).

    >>> pignistic_choice({"Sp": 0.2, "Pa|Cy": 0.5, "Sp|Pa|Cy": 0.3})
    'Pa'
    """
    bet = dict.fromkeys(ids, 0.0)
    for key, m in fused.items():
        atoms = key.split("|")
        for h in atoms:
            bet[h] += m / len(atoms)
    return max(ids, key=lambda h: bet[h])


def _fused_choices(rule: str, frames: np.ndarray, alpha: np.ndarray, use_net: bool,
                   pipeline_args: dict[str, Any], cache: dict,
                   ids: Sequence[str] = SHIPPED.ids) -> tuple[np.ndarray, float]:
    """Each frame's choice under ``rule`` (net outcome, or pignistic argmax) and the CPU
    seconds spent deciding (pipelines built once per reliability group, not counted)."""
    from cli.pipeline import Pipeline, PipelineError

    out = np.full(len(frames), NO_DECISION, dtype=object)
    keys = np.round(alpha / RELIABILITY_STEP) * RELIABILITY_STEP
    groups: dict[tuple[float, ...], list[int]] = {}
    for i, key in enumerate(map(tuple, keys.round(6).tolist())):
        groups.setdefault(key, []).append(i)
    spent = 0.0
    for key, rows in groups.items():
        pipeline = cache.get((rule, key))
        if pipeline is None:
            pipeline = cache[(rule, key)] = Pipeline(rule=rule, reliability=key, **pipeline_args)
        batch = [[None if np.isnan(o).all() else tuple(float(x) for x in o) for o in frames[i]]
                 for i in rows]
        start = time.process_time()
        try:
            decisions = pipeline.decide_frames(batch)
        except PipelineError:  # e.g. Dempster's total conflict: decide frame by frame
            decisions = []
            for frame in batch:
                try:
                    decisions.append(pipeline.decide(frame))
                except PipelineError:
                    decisions.append(None)
        for i, d in zip(rows, decisions):
            if d is None:
                continue
            if use_net:
                out[i] = d.outcome if d.outcome in ids else NO_DECISION
            elif any(v > 0 for v in d.fused.values()):
                out[i] = pignistic_choice(d.fused, ids)
        spent += time.process_time() - start
    return out, spent


def score_choices(choices: np.ndarray, labels: np.ndarray,
                  ids: Sequence[str] = SHIPPED.ids) -> dict[str, Any]:
    """Accuracy, hold rate and the confusion matrix (true id -> chosen id or hold -> count)."""
    n = max(1, len(labels))
    confusion = {h: {c: 0 for c in (*ids, NO_DECISION)} for h in ids}
    for truth, choice in zip(labels, choices):
        confusion[truth][choice] += 1
    return {"accuracy": round(float(np.mean(choices == labels)) if len(labels) else 0.0, 6),
            "hold_rate": round(float(np.sum(choices == NO_DECISION)) / n, 6),
            "confusion": confusion}


def evaluate(records: Sequence[dict[str, Any]], conditions: Sequence[str] = CONDITIONS,
             methods: Sequence[str] = METHODS,
             pipeline_args: dict[str, Any] | None = None,
             hypotheses: Hypotheses = SHIPPED) -> dict[str, dict[str, dict[str, Any]]]:
    """``methods[condition][method]`` -> ``accuracy``, ``hold_rate``, ``confusion``,
    ``ms_per_object`` (see the module docstring; ``pipeline_args`` go to each
    :class:`cli.pipeline.Pipeline`, its ``frame`` that of ``hypotheses``)."""
    pipeline_args = dict(pipeline_args or {})
    ids = hypotheses.ids
    if len(ids) != 3:  # rule paper is defined for three hypotheses only
        methods = [m for m in methods if m != "paper+net"]
    result: dict[str, dict[str, dict[str, Any]]] = {}
    n = max(1, len(records))
    cache: dict = {}  # (rule, reliabilities) -> Pipeline, shared by the conditions
    for condition in conditions:
        t, alpha, labels, cpu = condition_arrays(records, condition, hypotheses)
        both = float(cpu.sum()) / n
        result[condition] = {}
        for method in methods:
            start = time.process_time()
            if method in ("stereo", "kinect"):
                j = 0 if method == "stereo" else 1
                choices, sensing = _argmax(t[:, j], ids), float(cpu[:, j].sum()) / n
            elif method == "average":
                with warnings.catch_warnings():  # a frame no sensor saw: NaN, no decision
                    warnings.simplefilter("ignore", RuntimeWarning)
                    choices = _argmax(np.nanmean(t, axis=1), ids)
                sensing = both
            elif method == "weighted":
                w = np.where(np.isnan(t[:, :, 0]), 0.0, alpha)
                with np.errstate(all="ignore"):
                    mean = np.nansum(t * w[:, :, None], axis=1) / w.sum(axis=1)[:, None]
                choices, sensing = _argmax(mean, ids), both
            else:
                choices, spent = _fused_choices(_FUSION[method], t, alpha, method.endswith("+net"),
                                                pipeline_args, cache, ids)
                result[condition][method] = {
                    **score_choices(choices, labels, ids),
                    "ms_per_object": round(1000.0 * (both + spent / n), 3)}
                continue
            spent = time.process_time() - start
            result[condition][method] = {**score_choices(choices, labels, ids),
                                         "ms_per_object": round(1000.0 * (sensing + spent / n), 3)}
    return result
