"""Sequence semantics: from one outcome per frame to the decision the hand acts on.

SPEC section 5: decision(t) = outcome(t) when it is a shape, else decision(t-1); before the
first shape decision the hand is undecided (``None``). With ``dwell`` N, a new shape replaces
the current decision only after it has been the outcome for N consecutive frames (this also
delays the first decision); any other outcome (``hold``) breaks a run of equal outcomes.
``dwell = 1`` is the paper's behaviour.

The state is an immutable value and :func:`advance` a pure function: it is the definition.
:func:`advance_codes` is the same semantics over whole columns of outcome codes (numpy, no
per-frame Python), with restarts (a new object) and the state carried from one block of a
long log to the next; the tests check it equals :func:`advance` frame by frame.

>>> state = SequenceState()
>>> decisions = []
>>> for outcome in ["hold", "Cy", "hold", "Sp", "Sp"]:
...     state = advance(state, outcome, is_shape=outcome != "hold", dwell=2)
...     decisions.append(state.decision)
>>> decisions
[None, None, None, None, 'Sp']
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence as SequenceABC
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

__all__ = ["SequenceState", "Sequence", "LabelColumn", "advance", "advance_codes", "decisions",
           "check_dwell", "forward_fill"]


@dataclass(frozen=True)
class SequenceState:
    """The decision in force, and the run of a different shape that may replace it."""

    decision: str | None = None
    candidate: str | None = None
    run: int = 0


def check_dwell(dwell: object) -> int:
    """``dwell`` as an int >= 1, or ``ValueError``."""
    if isinstance(dwell, bool) or not isinstance(dwell, int) or dwell < 1:
        raise ValueError(f"dwell must be an integer >= 1 (frames), got {dwell!r}")
    return dwell


def advance(state: SequenceState, outcome: str, is_shape: bool, dwell: int = 1) -> SequenceState:
    """The state after one frame whose net outcome is ``outcome``.

    ``is_shape`` says whether ``outcome`` names a shape (a row of the grasp table); any
    other outcome keeps the decision and breaks the candidate's run.
    """
    if not is_shape:
        return SequenceState(state.decision)
    if outcome == state.decision:
        return SequenceState(state.decision)
    run = state.run + 1 if outcome == state.candidate else 1
    if run >= dwell:
        return SequenceState(outcome)
    return SequenceState(state.decision, outcome, run)


def decisions(outcomes: Iterable[str], is_shape: Callable[[str], bool], dwell: int = 1,
              start: SequenceState | None = None) -> list[str | None]:
    """The decision after each of ``outcomes``, from ``start`` (default undecided)."""
    dwell = check_dwell(dwell)
    state = start or SequenceState()
    result: list[str | None] = []
    for outcome in outcomes:
        state = advance(state, outcome, is_shape(outcome), dwell)
        result.append(state.decision)
    return result


class LabelColumn(SequenceABC):
    """A per-frame column of labels kept as codes into a small table (``labels[codes[i]]``).

    A million frames stay one int array until someone iterates; compares equal to any
    sequence with the same items.

    >>> col = LabelColumn(np.array([1, 0, 1]), ("hold", "Sp"))
    >>> col[0], list(col), col == ["Sp", "hold", "Sp"]
    ('Sp', ['Sp', 'hold', 'Sp'], True)
    """

    __slots__ = ("codes", "labels")

    def __init__(self, codes: np.ndarray, labels: SequenceABC[Any]) -> None:
        self.codes = np.asarray(codes)
        self.labels = tuple(labels)

    def __len__(self) -> int:
        return len(self.codes)

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, slice):
            return LabelColumn(self.codes[index], self.labels)
        return self.labels[self.codes[index]]

    def __iter__(self):
        table = np.empty(len(self.labels), dtype=object)
        table[:] = self.labels
        return iter(table[self.codes].tolist())

    def tolist(self) -> list[Any]:
        return list(self)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SequenceABC) and not isinstance(other, str):
            return len(self) == len(other) and list(self) == list(other)
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"LabelColumn({len(self)} frames over {self.labels!r})"


def advance_codes(codes: np.ndarray, dwell: int = 1, state: SequenceState | None = None,
                  restart: np.ndarray | None = None, fresh: SequenceState | None = None,
                  ) -> tuple[np.ndarray, SequenceState]:
    """:func:`advance` over a column: ``codes[i]`` is frame i's outcome as a shape code
    (``1, 2, ...``) or ``0`` for an outcome that is not a shape (``hold``).

    Returns the decision code after each frame (``0`` undecided) and the state after the last
    one; the state's ``decision`` and ``candidate`` are codes too (``None`` for 0). Frame i
    with ``restart[i]`` starts a new sequence from ``fresh`` (default undecided) before it is
    pushed; the first frame continues from ``state``.

    How: a decision changes only where a run of equal shape outcomes reaches ``dwell`` frames
    (a run is cut by any other outcome and by a restart). While a shape is the candidate, the
    previous frames had that outcome, so the candidate's count is the position in its run;
    the run that continues the carried candidate adds the carried count. A run of the shape
    already decided "confirms" it again, which changes nothing. The decisions are then a
    forward fill of the confirmations, starting each sequence from its start decision.

    >>> advance_codes(np.array([0, 2, 0, 1, 1]), dwell=2)[0].tolist()
    [0, 0, 0, 0, 1]
    >>> out, end = advance_codes(np.array([3, 3, 1]), dwell=2, restart=np.array([0, 0, 1], bool))
    >>> out.tolist(), end
    ([0, 3, 0], SequenceState(decision=None, candidate=1, run=1))
    """
    dwell = check_dwell(dwell)
    state = state or SequenceState()
    fresh = fresh or SequenceState()
    codes = np.asarray(codes, dtype=np.int64)
    n = len(codes)
    if n == 0:
        return np.zeros(0, dtype=np.int64), state
    seg = np.zeros(n, dtype=bool) if restart is None else np.asarray(restart, dtype=bool).copy()
    if seg[0]:
        state = fresh
    seg[0] = True
    run_start = seg.copy()
    run_start[1:] |= codes[1:] != codes[:-1]
    firsts = np.flatnonzero(run_start)
    run_id = np.cumsum(run_start) - 1
    count = np.arange(1, n + 1) - firsts[run_id]
    if state.candidate and codes[0] == state.candidate:  # the carried candidate's run goes on
        count[:firsts[1] if len(firsts) > 1 else n] += state.run
    event = (codes > 0) & (count == dwell)
    value = np.where(event, codes, -1)
    base = np.full(n, fresh.decision or 0, dtype=np.int64)
    base[0] = state.decision or 0
    starts = seg & ~event
    value[starts] = base[starts]
    where = np.where(value >= 0, np.arange(n), 0)
    np.maximum.accumulate(where, out=where)
    out = value[where]
    last, decision, run = int(codes[-1]), int(out[-1]), int(count[-1])
    if last == 0 or last == decision or run >= dwell:
        end = SequenceState(decision or None)
    else:
        end = SequenceState(decision or None, last, run)
    return out, end


def forward_fill(outcomes: np.ndarray, shape: np.ndarray, labels: SequenceABC[str],
                 dwell: int = 1, start: str | None = None) -> SequenceABC[str | None]:
    """:func:`decisions` over arrays: ``outcomes`` indexes ``labels``; ``shape[i]`` says
    whether ``labels[i]`` is a shape. Returns a :class:`LabelColumn` (:func:`advance_codes`).

    >>> list(forward_fill(np.array([0, 2, 0, 1]), np.array([False, True, True]), ("hold", "Sp", "Cy")))
    [None, 'Cy', 'Cy', 'Sp']
    """
    outcomes = np.asarray(outcomes)
    shape = np.asarray(shape, dtype=bool)
    # shape code of each label: its index + 1, or 0; the start decision gets its own code
    table = np.where(shape, np.arange(1, len(labels) + 1), 0)
    names: list[Any] = [None, *labels]
    first = SequenceState()
    if start is not None:
        names.append(start)
        first = SequenceState(len(names) - 1)
    codes, _ = advance_codes(table[outcomes], dwell, first, fresh=first)
    return LabelColumn(codes, names)


class Sequence:
    """A pipeline with memory: push one frame at a time, get the decision after the sequence
    semantics (hold keeps the decision, undecided before the first, dwell).

    Made by :meth:`cli.pipeline.Pipeline.sequence`. A frame that raises (bad input) leaves
    the state unchanged.
    """

    def __init__(self, pipeline: Any, dwell: int = 1, previous: str | None = None) -> None:
        self.pipeline = pipeline
        self.dwell = check_dwell(dwell)
        self._start = SequenceState(previous)
        self._state = self._start
        self.t: float | None = None

    @property
    def state(self) -> SequenceState:
        """The current state (decision in force, candidate shape and its run)."""
        return self._state

    def push(self, observers: Any, t: float | None = None, trace: bool = False) -> Any:
        """Decide the next frame from observer truths (see ``Pipeline.decide``)."""
        return self.push_decision(self.pipeline.decide(observers, trace=trace), t)

    def push_masses(self, mapping: Any, t: float | None = None, trace: bool = False, **kwargs: Any) -> Any:
        """Decide the next frame from fused masses (see ``Pipeline.decide_masses``)."""
        return self.push_decision(self.pipeline.decide_masses(mapping, trace=trace, **kwargs), t)

    def reset(self) -> None:
        """Back to the start (undecided, or the ``previous`` decision given at creation)."""
        self._state = self._start
        self.t = None

    def push_decision(self, decision: Any, t: float | None = None) -> Any:
        """Advance with a frame already decided without memory (``Pipeline.decide`` or
        ``Pipeline.decide_frames``): the same decision with the sequence semantics applied."""
        self._state = advance(self._state, decision.outcome,
                              self.pipeline.is_shape(decision.outcome), self.dwell)
        self.t = t
        if decision.decision == self._state.decision:  # shape and grasp already describe it
            return decision
        return self.pipeline.describe(replace(decision, decision=self._state.decision))
