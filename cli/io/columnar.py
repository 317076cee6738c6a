"""Deciding blocks of frames as columns, with the sequence state carried across blocks.

:class:`BlockDecider` turns each :class:`~cli.io.blocks.FrameBlock` into a
:class:`ResultBlock`: the plain rows on the batch path (:meth:`cli.pipeline.Pipeline.run_frames`,
memoryless), every other row on the single-frame path (:func:`cli.io.frames.decide_record`,
the one ``stream`` uses), then the sequence semantics over the whole block at once
(:func:`cli.sequence.advance_codes`): hold keeps the decision, undecided before the first,
``dwell``, a reset line or a change of ``object`` starts a new sequence; a bad row is
answered and leaves the state unchanged. Labels (outcomes, stages, fired paths, shapes) are
small tables and the rows carry codes into them, so a block of a million rows is a few
numpy arrays.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cli.io.blocks import FrameBlock
from cli.io.frames import FrameRecord, decide_record
from cli.sequence import SequenceState, advance_codes

__all__ = ["FRAME", "ERROR", "RESET", "Labels", "ResultBlock", "BlockDecider"]

#: Row kinds of a :class:`ResultBlock`.
FRAME, ERROR, RESET = 0, 1, 2


class Labels:
    """A growing table of labels (any hashable), each with a stable code."""

    def __init__(self, labels: Sequence[Any] = ()) -> None:
        self.items: list[Any] = []
        self._codes: dict[Any, int] = {}
        for label in labels:
            self.code(label)

    def code(self, label: Any) -> int:
        """The code of ``label`` (added when new)."""
        code = self._codes.get(label)
        if code is None:
            code = self._codes[label] = len(self.items)
            self.items.append(label)
        return code

    def remap(self, labels: Sequence[Any]) -> np.ndarray:
        """The codes of ``labels``, as an array indexable by the labels' own positions."""
        return np.array([self.code(x) for x in labels], dtype=np.int64)

    def __len__(self) -> int:
        return len(self.items)


@dataclass
class ResultBlock:
    """The answers of one block, row by row as columns (see the module doc).

    ``kind`` FRAME/ERROR/RESET; ``outcome``, ``step``, ``fired`` codes into the decider's
    :class:`Labels`; ``decision`` 0 (undecided) or 1 + the index of a shape in
    :attr:`BlockDecider.shapes`; ``observers`` (B, W, E_obs) and ``truths`` (B, W, n) with NaN
    rows for missing observers, ``width`` each row's observer count; ``fused`` (B, E);
    ``errors`` the message of each bad row by position.
    """

    line: np.ndarray
    t: np.ndarray
    kind: np.ndarray
    outcome: np.ndarray
    step: np.ndarray
    fired: np.ndarray
    decision: np.ndarray
    observers: np.ndarray
    width: np.ndarray
    fused: np.ndarray
    truths: np.ndarray
    errors: dict[int, str] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.line)


class BlockDecider:
    """Decides blocks in order for one input (one sequence, SPEC section 12)."""

    def __init__(self, pipeline: Any, dwell: int = 1, previous: str | None = None,
                 tolerance: float = 1e-6, masses: bool = True) -> None:
        self.pipeline = pipeline
        #: False: the writer reads no mass, so a block all on the batch path runs decisions
        #: only (its ResultBlock's ``observers`` and ``fused`` are then ``None``)
        self.masses = masses
        self.dwell = dwell
        self.tolerance = tolerance
        self.shapes: tuple[str, ...] = tuple(pipeline.grasps)
        self.outcomes = Labels()
        self.stages = Labels()
        self.paths = Labels()
        self._shape_code = {s: i + 1 for i, s in enumerate(self.shapes)}
        if previous is not None:
            pipeline.sequence(previous=previous)  # refuses a previous that is not a shape
        self.fresh = SequenceState(self._shape_code[previous] if previous else None)
        self.state = self.fresh
        self.last_obj: Any = None
        self.pending_reset = False
        self._n_obs = len(pipeline.observer_elements)
        self._fused_index = {e: i for i, e in enumerate(pipeline.fused_elements)}
        self._obs_index = {e: i for i, e in enumerate(pipeline.observer_elements)}

    def shape_code_of_outcome(self) -> np.ndarray:
        """For each outcome code, its shape code (0 when the outcome is not a shape)."""
        return np.array([self._shape_code.get(o, 0) for o in self.outcomes.items], dtype=np.int64)

    def decide(self, block: FrameBlock) -> ResultBlock:
        """The answers of ``block``; the sequence state moves on to its end."""
        reliability = self.pipeline.reliability
        if not block.records and (reliability is None or len(reliability) == block.truths.shape[1]):
            return self._decide_plain(block)
        return self._decide_mixed(block)

    def _decide_plain(self, block: FrameBlock) -> ResultBlock:
        """A block whose rows are all plain frames: the batch path, no copies."""
        count = len(block)
        results = self.pipeline.run_frames(block.truths, dwell=1, masses=self.masses)
        outcome = _codes(results.outcome, self.outcomes)
        kind = np.zeros(count, dtype=np.int8)
        decision = self._advance(kind, None, outcome, block.obj)
        return ResultBlock(block.line, block.t, kind, outcome, _codes(results.step, self.stages),
                           _codes(results.fired, self.paths), decision, results.observers,
                           np.full(count, block.truths.shape[1], dtype=np.int64), results.fused,
                           block.truths, {})

    def _advance(self, kind: np.ndarray, frames: np.ndarray | None, outcome: np.ndarray,
                 obj: np.ndarray | None) -> np.ndarray:
        """The decision codes of a block's rows (0 on rows that are no frame) after the
        sequence semantics; the state moves on. ``frames``: the rows that are frames
        (``None``: every row)."""
        if frames is None:
            if not len(kind):
                return np.zeros(0, dtype=np.int64)
            restart = self._restarts(kind, np.arange(len(kind)), obj) \
                if self.pending_reset or obj is not None else None
            codes = self.shape_code_of_outcome()[outcome]
            decision, self.state = advance_codes(codes, self.dwell, self.state, restart,
                                                 self.fresh)
            return decision
        decision = np.zeros(len(kind), dtype=np.int64)
        if len(frames):
            restart = self._restarts(kind, frames, obj)
            codes = self.shape_code_of_outcome()[outcome[frames]]
            out, self.state = advance_codes(codes, self.dwell, self.state, restart, self.fresh)
            decision[frames] = out
        elif (kind == RESET).any():
            self.pending_reset = True
        return decision

    def _decide_mixed(self, block: FrameBlock) -> ResultBlock:
        """A block with rows for the single-frame path (bad rows, resets, mappings...)."""
        count = len(block)
        width = block.truths.shape[1]
        n = block.truths.shape[2]
        records = dict(block.records)
        reliability = self.pipeline.reliability
        if reliability is not None and len(reliability) != width:
            for i in range(count):  # every row reports the mismatch, as one by one
                records.setdefault(i, _record_of(block, i))
        plain = np.ones(count, dtype=bool)
        plain[list(records)] = False
        batch = np.flatnonzero(plain)
        kind = np.zeros(count, dtype=np.int8)
        outcome = np.zeros(count, dtype=np.int64)
        step = np.zeros(count, dtype=np.int64)
        fired = np.zeros(count, dtype=np.int64)
        wide = max([width] + [len(r.observers) for r in records.values() if r.observers is not None])
        truths = block.truths
        if wide > width:
            truths = np.full((count, wide, n), np.nan)
            truths[:, :width] = block.truths
        observers = np.full((count, wide, self._n_obs), np.nan)
        fused = np.zeros((count, len(self._fused_index)))
        widths = np.full(count, width, dtype=np.int64)
        t = block.t.copy()
        errors: dict[int, str] = {}
        if len(batch):
            results = self.pipeline.run_frames(block.truths[batch], dwell=1)
            outcome[batch] = _codes(results.outcome, self.outcomes)
            step[batch] = _codes(results.step, self.stages)
            fired[batch] = _codes(results.fired, self.paths)
            observers[batch, :width] = results.observers
            fused[batch] = results.fused
        obj = block.obj
        if obj is not None:
            obj = obj.copy()
        for i, record in records.items():
            if record.line != block.line[i]:  # pragma: no cover - a reader's bug
                raise AssertionError("record out of place")
            t[i] = np.nan if record.t is None else record.t
            if record.error is not None:
                kind[i], errors[i] = ERROR, record.error
                continue
            if record.reset:
                kind[i] = RESET
                continue
            try:
                decided = decide_record(self.pipeline, record, self.tolerance)
            except ValueError as exc:
                kind[i], errors[i] = ERROR, str(exc)
                continue
            self._fill(i, decided, outcome, step, fired, observers, widths, fused)
            if record.observers is not None:
                if truths is block.truths:
                    truths = truths.copy()
                truths[i] = np.nan
                for k, item in enumerate(record.observers):
                    if item is not None:
                        truths[i, k] = [item[h] for h in self.pipeline.hypotheses] \
                            if isinstance(item, dict) else item
            if obj is not None:
                obj[i] = record.obj
            elif record.obj is not None:
                obj = np.full(count, None, dtype=object)
                obj[i] = record.obj
        decision = self._advance(kind, np.flatnonzero(kind == FRAME), outcome, obj)
        return ResultBlock(block.line, t, kind, outcome, step, fired, decision, observers,
                           widths, fused, truths, errors)

    def _restarts(self, kind: np.ndarray, frames: np.ndarray, obj: np.ndarray | None) -> np.ndarray:
        """Which frames start a new sequence: after a reset line, or on a new object
        (``None``: none does)."""
        restart = None
        if self.pending_reset or len(frames) < len(kind):
            restart = self._after_resets(kind, frames)
        if obj is not None:
            restart = self._new_objects(frames, obj, restart)
        return restart

    def _after_resets(self, kind: np.ndarray, frames: np.ndarray) -> np.ndarray:
        resets = np.cumsum(kind == RESET)
        before = np.concatenate([[0], resets[frames][:-1]])
        restart = resets[frames] > before
        if self.pending_reset:
            restart[0] = True
        self.pending_reset = bool(resets[-1] > resets[frames[-1]])
        return restart

    def _new_objects(self, frames: np.ndarray, obj: np.ndarray,
                     restart: np.ndarray | None) -> np.ndarray | None:
        values = obj[frames]
        given = np.flatnonzero(np.not_equal(values, None))
        if len(given):
            seen = values[given]
            previous = np.empty(len(given), dtype=object)
            previous[0] = self.last_obj
            previous[1:] = seen[:-1]
            changed = np.not_equal(seen, previous).astype(bool)
            if self.last_obj is None:
                changed[0] = False
            if changed.any():
                if restart is None:
                    restart = np.zeros(len(frames), dtype=bool)
                restart[given[changed]] = True
            self.last_obj = seen[-1]
        return restart

    def _fill(self, i: int, decided: Any, outcome: np.ndarray, step: np.ndarray,
              fired: np.ndarray, observers: np.ndarray, widths: np.ndarray,
              fused: np.ndarray) -> None:
        outcome[i] = self.outcomes.code(decided.outcome)
        step[i] = self.stages.code(decided.step)
        fired[i] = self.paths.code(tuple(decided.fired))
        widths[i] = len(decided.observers)
        if len(decided.observers) > observers.shape[1]:  # pragma: no cover - widths agree
            raise AssertionError("observer count beyond the block's width")
        for k, masses in enumerate(decided.observers):
            if masses is not None:
                observers[i, k] = [masses[e] for e in self._obs_index]
        fused[i] = [decided.fused.get(e, 0.0) for e in self._fused_index]


def _codes(column: Any, labels: Labels) -> np.ndarray:
    """Codes into ``labels`` for a result column (a LabelColumn or a list)."""
    codes = getattr(column, "codes", None)
    if codes is not None:
        return labels.remap([tuple(x) if isinstance(x, list) else x for x in column.labels])[codes]
    return np.array([labels.code(tuple(x) if isinstance(x, list) else x) for x in column],
                    dtype=np.int64)


def _record_of(block: FrameBlock, i: int) -> FrameRecord:
    """Row ``i`` of a block's columns as a record (for the single-frame path)."""
    observers = tuple(None if np.isnan(row).all() else [float(v) for v in row]
                      for row in block.truths[i])
    t = None if np.isnan(block.t[i]) else float(block.t[i])
    obj = block.obj[i] if block.obj is not None else None
    return FrameRecord(int(block.line[i]), t=t, observers=observers, obj=obj)
