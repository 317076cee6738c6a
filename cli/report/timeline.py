"""``timeline.csv``: one row per frame of a simulation (SPEC section 7, issue 4).

Columns: ``t``; ``obs1.Sp, obs1.Pa, obs1.Cy, obs2.Sp, ...`` (observer truths);
``m1.<element>, ..., m2.<element>, ...`` (each observer's masses on its seven elements);
``m.<element>`` (the fused masses, canonical element names); ``outcome``; ``decision``
(an empty cell while undecided); ``step``. Floats are written in their shortest exact form.

:class:`Timeline` is the part of a run that the landmarks of SPEC section 5 are read from;
:func:`read_timeline` gets it back from a written ``timeline.csv``.
"""
from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from cli.atomic import atomic_open

__all__ = ["Timeline", "timeline_columns", "write_timeline_csv", "read_timeline"]


@dataclass(frozen=True)
class Timeline:
    """Per-frame times, net outcomes, held decisions (``None`` = undecided) and stages."""

    t: tuple[float, ...]
    outcome: tuple[str, ...]
    decision: tuple[str | None, ...]
    step: tuple[str, ...]

    def __post_init__(self) -> None:
        sizes = {len(self.t), len(self.outcome), len(self.decision), len(self.step)}
        if len(sizes) != 1:
            raise ValueError(f"Timeline: columns of unequal length {sorted(sizes)}")

    def __len__(self) -> int:
        return len(self.t)

    def index_at(self, t: float, tolerance: float = 1e-6) -> int | None:
        """The index of the frame at time ``t`` (within ``tolerance`` s), or ``None``."""
        best = min(range(len(self.t)), key=lambda i: abs(self.t[i] - t), default=None)
        if best is None or abs(self.t[best] - t) > tolerance:
            return None
        return best


def timeline_columns(hypotheses: Sequence[str], observers: int,
                     observer_elements: Sequence[str], fused_elements: Sequence[str]) -> list[str]:
    """The header of ``timeline.csv``, in column order."""
    cols = ["t"]
    cols += [f"obs{i}.{h}" for i in range(1, observers + 1) for h in hypotheses]
    cols += [f"m{i}.{e}" for i in range(1, observers + 1) for e in observer_elements]
    cols += [f"m.{e}" for e in fused_elements]
    return cols + ["outcome", "decision", "step"]


def _num(x: float) -> str:
    x = float(x)
    return "" if math.isnan(x) else repr(x)


def write_timeline_csv(path: str | os.PathLike[str], header: Sequence[str],
                       rows: Iterable[Sequence[object]]) -> None:
    """Write ``header`` and ``rows`` (floats, strings, ``None`` for an empty cell) atomically."""
    with atomic_open(path, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(header)
        for row in rows:
            writer.writerow(["" if v is None else _num(v) if isinstance(v, float) else v
                             for v in row])


def read_timeline(path: str | os.PathLike[str]) -> Timeline:
    """Read the ``t``, ``outcome``, ``decision`` and ``step`` columns of a ``timeline.csv``."""
    with open(path, encoding="utf-8-sig", newline="") as f:
        reader = csv.DictReader(f)
        missing = {"t", "outcome", "decision", "step"} - set(reader.fieldnames or ())
        if missing:
            raise ValueError(f"{path}: missing column(s) {', '.join(sorted(missing))}; "
                             f"expected the header of a dsmt-grasp timeline.csv")
        t, outcome, decision, step = [], [], [], []
        for row in reader:
            try:
                t.append(float(row["t"]))
            except (TypeError, ValueError):
                raise ValueError(f"{path}:{reader.line_num}: column t: expected a number, "
                                 f"got {row['t']!r}") from None
            outcome.append(row["outcome"])
            decision.append(row["decision"] or None)
            step.append(row["step"])
    return Timeline(tuple(t), tuple(outcome), tuple(decision), tuple(step))
