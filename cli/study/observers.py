"""Observations -> a decision with the JSON of SPEC section 11 (``sense`` and ``match``).

The sensors' scores become truths in hypothesis order (:mod:`cli.study.hypotheses`), their
reliabilities relative to the best one's the Shafer discounts
(:func:`cli.sensing.fitting.relative`; unless the user gives ``--reliability``), a sensor that
saw nothing a missing observer (``None``); the pipeline decides, and each ``observers`` entry
gets the sensor's ``truths`` (keyed by hypothesis id), ``points`` and ``masses`` (plus
``sensor`` and ``reliability`` for ``sense``).
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from cli.study.hypotheses import HYPOTHESES, truths

__all__ = ["decide_observations"]


def decide_observations(observations: Sequence[Any], args: Any, sensor_keys: bool = True,
                        true_shape: str | None = None) -> dict[str, Any]:
    """Decide from ``observations`` (:class:`cli.sensing.observe.Observation`) with the run
    options in ``args`` (``--rule``, ``--param(s)``, ``--net``, ``--reliability``)."""
    from cli.pipeline.params import collect
    from cli.pipeline import Pipeline

    rows = [truths(o.scores) for o in observations]
    from cli.sensing.fitting import relative

    alpha = args.reliability if args.reliability is not None else tuple(
        round(a, 6) for a in relative([o.reliability for o in observations]))
    pipeline = Pipeline(rule=args.rule, params=collect(args.param, args.params), net=args.net,
                        reliability=alpha)
    decision = pipeline.decide(list(rows))
    out = decision.to_json()
    if true_shape is not None:
        out = {**out, "true_shape": true_shape}
    entries = []
    for o, row, a, masses in zip(observations, rows, alpha, out["observers"]):
        entry: dict[str, Any] = {"sensor": o.sensor} if sensor_keys else {}
        entry["truths"] = dict(zip(HYPOTHESES, row)) if row is not None else None
        entry["points"] = o.points
        if sensor_keys:
            entry["reliability"] = a
        entry["masses"] = masses
        entries.append(entry)
    out["observers"] = entries
    return out
