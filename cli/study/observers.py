"""Observations -> a decision with the JSON of SPEC section 11 (``sense`` and ``match``).

The sensors' scores become truths in the frame's order (:mod:`cli.study.hypotheses`; the
frame of ``--frame``, else the one beside ``--net``, else the shipped one), their
reliabilities relative to the best one's the Shafer discounts
(:func:`cli.sensing.fitting.relative`; unless the user gives ``--reliability``), a sensor that
saw nothing a missing observer (``None``); the pipeline decides, and each ``observers`` entry
gets the sensor's ``truths`` (keyed by hypothesis id), ``points`` and ``masses`` (plus
``sensor`` and ``reliability`` for ``sense``).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cli.study.hypotheses import Hypotheses, of_frame

__all__ = ["decide_observations", "run_pipeline"]


def run_pipeline(args: Any, reliability: Sequence[float] | None = None) -> tuple[Any, Hypotheses]:
    """The :class:`cli.pipeline.Pipeline` of the run options in ``args`` (``--rule``,
    ``--param(s)``, ``--net``, ``--frame``, ``--task``) and its frame's :class:`Hypotheses`;
    a bad option or a frame the front end cannot sense is refused here, before the sensing."""
    from cli.pipeline.params import collect
    from cli.pipeline import Pipeline

    pipeline = Pipeline(rule=args.rule, params=collect(args.param, args.params), net=args.net,
                        reliability=reliability, frame=getattr(args, "frame", None),
                        task=getattr(args, "task", None))
    return pipeline, of_frame(pipeline.spec)


def decide_observations(observations: Sequence[Any], args: Any, sensor_keys: bool = True,
                        true_kind: str | None = None) -> dict[str, Any]:
    """Decide from ``observations`` (:class:`cli.sensing.observe.Observation`) with the run
    options in ``args`` (see :func:`run_pipeline`; ``--reliability``); ``true_kind``: the
    shape model of the object (``sense``), reported as ``true_shape``, its hypothesis id
    (``null`` when the frame has none for it)."""
    from cli.sensing.fitting import relative

    alpha = args.reliability if args.reliability is not None else tuple(
        round(a, 6) for a in relative([o.reliability for o in observations]))
    pipeline, hypotheses = run_pipeline(args, alpha)
    rows = [hypotheses.truths(o.scores) for o in observations]
    decision = pipeline.decide(list(rows))
    out = decision.to_json()
    if true_kind is not None:
        out = {**out, "true_shape": hypotheses.id_of(true_kind)}
    entries = []
    for o, row, a, masses in zip(observations, rows, alpha, out["observers"]):
        entry: dict[str, Any] = {"sensor": o.sensor} if sensor_keys else {}
        entry["truths"] = dict(zip(hypotheses.ids, row)) if row is not None else None
        entry["points"] = o.points
        if sensor_keys:
            entry["reliability"] = a
        entry["masses"] = masses
        entries.append(entry)
    out["observers"] = entries
    return out
