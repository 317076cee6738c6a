"""Run one net over many input rows at once with numpy (issue 5, item 2).

Guards are compiled from the checked tree into numpy array expressions (common
sub-expressions computed once, params baked in as numbers); since data places are read-only,
each guard is evaluated once per chunk of rows. Markings are int arrays and transitions fire
by priority row-wise. A net whose one token visits each place at most once (a cascade such
as the shipped decision net) runs place by place in topological order, so each transition
is looked at once per chunk; other nets run step by step until no row has an enabled
transition.

Rows where anything unusual happens (a conflict at equal priority, the step bound, zero or
several outcomes, a division by zero in a guard) are re-run on the single-run path, so they
get its result or its :class:`~petri.errors.RunError`, which then names the first such row.
"""
from __future__ import annotations

import os
import threading
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from petri.codegen import (
    NetTables, TransitionTable, acyclic_state_machine, outcome_table, place_order, token_trie,
    transitions_by_place,
)
from petri.engine import Machine, RunResult, compile as compile_net
from petri.errors import BackendError, InputError, RunError
from petri.semantics import TOKEN_TESTS
from petri.guards import Name, Node, Printer
from petri.model import FlatNet, Net

__all__ = ["BatchMachine", "BatchResult", "DEFAULT_CHUNK", "BACKENDS", "run_many"]

DEFAULT_CHUNK = 8192
"""Rows per chunk: small enough that a chunk's columns stay in cache."""
_MAX_PATHS = 1 << 16


@dataclass(frozen=True)
class BatchResult:
    """Per row: ``outcome`` indexes :attr:`outcomes`, ``stage`` indexes :attr:`stages`
    (which may hold ``None``), ``path`` indexes :attr:`paths` (fired transition paths)."""

    outcome: np.ndarray
    stage: np.ndarray
    path: np.ndarray
    outcomes: tuple[str, ...]
    stages: tuple[str | None, ...]
    paths: tuple[tuple[str, ...], ...]
    errors: Mapping[int, RunError] = field(default_factory=dict)
    """The rows whose run failed, by index (their codes are -1)."""
    machine: Machine | None = field(default=None, repr=False, compare=False)

    def __len__(self) -> int:
        return len(self.outcome)

    def result(self, i: int) -> RunResult:
        """Row ``i`` as a :class:`~petri.engine.RunResult` (final marking replayed from the
        fired path), or its :class:`~petri.errors.RunError` raised."""
        if i in self.errors:
            raise self.errors[i]
        assert self.machine is not None
        return self.machine.replay(self.paths[self.path[i]])

    def row(self, i: int) -> tuple[str, tuple[str, ...], str | None]:
        """Row ``i`` as ``Machine.run_vector`` gives it: ``(outcome, fired, stage)``."""
        return (self.outcomes[self.outcome[i]], self.paths[self.path[i]],
                self.stages[self.stage[i]])


# ----------------------------------------------------------------------------- guards
class NumpyPrinter(Printer):
    """All guards of a net as one numpy function (the operator table's ``numpy`` column),
    each distinct sub-expression computed once, params baked in as numbers."""

    backend = "numpy"

    def __init__(self, params: Sequence[float]) -> None:
        super().__init__(self._leaf)
        self.params = params
        self.lines: list[str] = []
        self.memo: dict[str, str] = {}
        self.consts: list[float] = []
        self.table: Mapping[str, tuple[str, int]] = {}

    def number(self, value: float) -> str:
        value = float(value)
        if np.isfinite(value):
            return repr(value)
        self.consts.append(value)
        return f"k{len(self.consts) - 1}"

    def _leaf(self, node: Node) -> str:
        kind, i = self.table[node.id if isinstance(node, Name) else node.text]  # type: ignore[union-attr]
        return f"c[{int(i)}]" if kind == "v" else self.number(self.params[i])

    def wrap(self, text: str) -> str:
        name = self.memo.get(text)
        if name is None:
            name = self.memo[text] = f"t{len(self.memo)}"
            self.lines.append(f"    {name} = {text}")
        return name


def _div(a: Any, b: Any, bad: np.ndarray) -> Any:
    """``a / b`` elementwise; rows with a zero divisor (a ZeroDivisionError) are marked bad."""
    zero = np.asarray(b) == 0
    if zero.any():
        bad |= zero
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.divide(a, b)


def _compile_guards(tables: NetTables, params: Sequence[float]):
    gc = NumpyPrinter(params)
    names = []
    for t in tables.transitions:
        gc.table = t.leaf
        names.append("True" if t.guard is None else gc.expr(t.guard))
    source = "def guards(c, bad):\n" + "\n".join(gc.lines) + (
        "\n" if gc.lines else "") + f"    return ({', '.join(names)}{',' if names else ''})\n"
    namespace: dict[str, Any] = {"__builtins__": {}, "_div": _div, "_np": np}
    namespace.update({f"k{i}": v for i, v in enumerate(gc.consts)})
    exec(compile(source, "<petri generated batch guards>", "exec"), namespace)  # noqa: S102
    return namespace["guards"]


# ----------------------------------------------------------------------------- firing
class BatchMachine:
    """A net run over arrays of rows: ``run(values)`` with ``values`` of shape (N, inputs).

    Parameters
    ----------
    net : Machine, Net or FlatNet
    params : mapping, optional
        Param overrides, bound once (an unknown name is an InputError).
    chunk : int
        Rows per chunk.
    threads : int, optional
        Worker threads over chunks (numpy releases the GIL); default: the CPU count, at most 2.

    Examples
    --------
    >>> from petri.loader import load
    >>> bm = BatchMachine(load('''
    ... net: tiny
    ... params: {t: 0.5}
    ... reads: {x: null}
    ... places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}
    ... transitions:
    ...   - {id: up, in: [start], out: [hi], guard: x > t, stage: cmp}
    ...   - {id: down, in: [start], out: [lo], priority: 1}
    ... '''))
    >>> r = bm.run(np.array([[0.7], [0.2]]))
    >>> [r.row(i) for i in range(2)]
    [('high', ('tiny/up',), 'cmp'), ('low', ('tiny/down',), None)]
    """

    def __init__(self, net: Machine | Net | FlatNet, params: Mapping[str, Any] | None = None,
                 *, chunk: int = DEFAULT_CHUNK, threads: int | None = None) -> None:
        self.machine = net if isinstance(net, Machine) else compile_net(net)
        self.bound = self.machine.bind(params)
        self.inputs = self.machine.inputs
        self.chunk = int(chunk)
        self.threads = max(1, min(2, os.cpu_count() or 1) if threads is None else int(threads))
        tables = self.machine.codegen_tables()
        self._tables = tables
        if not self.machine.net.outcome_places:
            raise BackendError(f"the numpy backend runs nets with outcome places only; net "
                               f"{self.machine.net.name!r} has none")
        self._guards = _compile_guards(tables, tuple(self.bound.params.values()))
        places = self.machine.places
        flat = self.machine.net
        labels = [flat.places[p].outcome for p in places]
        self.outcomes, outcome_of = outcome_table(labels)
        self._outcome_of = np.array(list(outcome_of) + [-1], dtype=np.int16)
        self._k_of_path = {t.path: k for k, t in enumerate(flat.transitions)}
        self._lock = threading.Lock()
        self._paths: list[tuple[int, ...]] = []
        self._path_index: dict[tuple[int, ...], int] = {}
        self._token = self._plan_token() if acyclic_state_machine(tables) else None

    # -- the plan for cascades: one token, each place visited at most once ---------------
    def _plan_token(self):
        tables = self._tables
        by_place = transitions_by_place(tables)
        start = tables.initial.index(1)
        order = place_order(tables)
        trie = token_trie(tables, _MAX_PATHS)
        if trie is None:
            return None
        nodes, nxt = trie
        k1 = len(tables.transitions)
        table = np.zeros(len(nodes) * k1, dtype=np.int32)
        for (node, k), to in nxt.items():
            table[node * k1 + k] = to
        for _, fired in nodes:
            self._path_id(fired)
        levels = {}
        for p in order:
            ts = by_place.get(p, [])
            lv: dict[int, list[int]] = {}
            for t in ts:
                lv.setdefault(t.priority, []).append(t.k)
            if lv:
                levels[p] = list(lv.values())
        small = np.int8 if len(nodes) < 128 else np.int16 if len(nodes) < 32768 else np.int32
        place_of = np.array([p for p, _ in nodes], dtype=small)
        order = [p for p in order if p in levels]
        at_place: dict[int, list[int]] = {}
        for i, (p, _) in enumerate(nodes):
            at_place.setdefault(p, []).append(i)
        unique = None
        if all(len(at_place.get(p, ())) == 1 for p in order):
            unique = {p: at_place[p][0] for p in order}
        return start, order, levels, table.astype(small), k1, place_of, unique

    def _path_id(self, fired: tuple[int, ...]) -> int:
        with self._lock:
            i = self._path_index.get(fired)
            if i is None:
                i = self._path_index[fired] = len(self._paths)
                self._paths.append(fired)
            return i

    # -- running ------------------------------------------------------------------------
    def run(self, values: np.ndarray, *, errors: dict[int, RunError] | None = None
            ) -> BatchResult:
        """Decide every row of ``values`` (shape ``(N, len(inputs))``, ``inputs`` order).

        A row whose run fails raises its :class:`~petri.errors.RunError` (naming the row),
        or, with ``errors`` given, is recorded there by row index (its codes are then -1, 0).
        """
        v = np.asarray(values, dtype=float)
        if v.ndim != 2 or v.shape[1] != len(self.inputs):
            raise InputError(f"values must have shape (rows, {len(self.inputs)}) over "
                             f"{', '.join(self.inputs)}; got {v.shape}")
        starts = range(0, len(v), self.chunk)

        def one(a: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            cols = np.ascontiguousarray(v[a:a + self.chunk].T)
            return self.run_columns(list(cols), offset=a, rows=v[a:a + self.chunk],
                                    errors=errors)

        if self.threads > 1 and len(starts) > 1:
            with ThreadPoolExecutor(self.threads) as pool:
                parts = list(pool.map(one, starts))
        else:
            parts = [one(a) for a in starts]
        if not parts:
            empty = np.zeros(0, dtype=np.int32)
            return self.result_of(empty, empty, errors)
        return self.result_of(np.concatenate([p[0] for p in parts]),
                              np.concatenate([p[1] for p in parts]), errors)

    @property
    def fired_sequences(self) -> tuple[tuple[int, ...], ...]:
        """The fired sequences (transition indices) seen so far; path codes index this table."""
        return tuple(self._paths)

    def result_of(self, outcome: np.ndarray, path: np.ndarray,
                  errors: Mapping[int, RunError] | None = None) -> BatchResult:
        """The :class:`BatchResult` of outcome and path indices from :meth:`run_columns`."""
        stages, stage_of = self._stages()
        return BatchResult(outcome, stage_of[path], path, self.outcomes, stages,
                           tuple(tuple(self.machine.net.transitions[k].path for k in f)
                                 for f in self._paths), dict(errors or {}), self.machine)

    def _stages(self) -> tuple[tuple[str | None, ...], np.ndarray]:
        flat = self.machine.net
        stages: list[str | None] = [None]
        of = []
        for fired in self._paths:
            s = next((flat.transitions[k].stage for k in reversed(fired)
                      if flat.transitions[k].stage is not None), None)
            if s not in stages:
                stages.append(s)
            of.append(stages.index(s))
        return tuple(stages), np.array(of, dtype=np.int16)

    def run_columns(self, cols: Sequence[np.ndarray], *, offset: int = 0,
                    rows: np.ndarray | None = None,
                    errors: dict[int, RunError] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """One chunk given as input columns: ``(outcome index, path index)`` per row.

        Paths index the machine's table of fired sequences (see :meth:`run`); ``offset``
        numbers the rows in error messages; ``rows`` (the chunk as ``(n, inputs)``) is only
        needed to re-run unusual rows (taken from ``cols`` when absent).
        """
        n = len(cols[0]) if len(cols) else (0 if rows is None else len(rows))
        bad = np.zeros(n, dtype=bool)
        with np.errstate(invalid="ignore", over="ignore"):
            guards = self._guards(cols, bad)
        guards = [np.broadcast_to(np.asarray(g, dtype=bool), (n,)) for g in guards]
        if self._token is not None:
            outcome, path = self._fire_token(guards, bad, n)
        else:
            outcome, path = self._fire_steps(guards, bad, n)
        if bad.any():
            self._redo(np.flatnonzero(bad), cols, rows, offset, outcome, path, errors)
        return outcome, path

    def _fire_token(self, guards: list[np.ndarray], bad: np.ndarray, n: int):
        start, order, levels, table, k1, place_of, unique = self._token
        node = np.zeros(n, dtype=place_of.dtype if unique else np.int32)
        first = True
        for p in order:
            if unique is not None:  # one trie node per place: destinations are constants
                at = np.ones(n, dtype=bool) if first else node == unique[p]
            else:
                at = np.ones(n, dtype=bool) if first else place_of[node] == p
            first = False
            if not at.any():
                continue
            choice = None if unique is not None else np.full(n, -1, dtype=np.int32)
            for level in levels[p]:
                seen = None
                for k in level:
                    e = at & guards[k]  # rows at p where k is enabled
                    if seen is None:
                        seen = e
                    else:  # equal priority: the single path decides (unless choice: first)
                        if self._tables.choice != "first":
                            bad |= seen & e
                        e &= ~seen
                        seen = seen | e
                    if unique is not None:
                        np.copyto(node, table[unique[p] * k1 + k], where=e)
                    else:
                        choice[e] = k
                at &= ~seen
            if choice is not None:
                fired = choice >= 0
                node = np.where(fired, table[node * k1 + np.maximum(choice, 0)], node)
        if len(order) > self.machine.max_steps:
            depth = np.array([len(f) for f in self._paths], dtype=np.int32)
            bad |= depth[node] > self.machine.max_steps
        # node ids are path ids: they were registered in trie order
        outcome = self._outcome_of[place_of[node]]
        bad |= outcome < 0
        return outcome.astype(np.int32), node.astype(np.int32)

    def _fire_steps(self, guards: list[np.ndarray], bad: np.ndarray, n: int):
        tables = self._tables
        marking = np.repeat(np.array(tables.initial, dtype=np.int64)[:, None], n, axis=1)
        levels: dict[int, list[TransitionTable]] = {}
        for t in sorted(tables.transitions, key=lambda t: (t.priority, t.k)):
            levels.setdefault(t.priority, []).append(t)
        history = []
        for step in range(tables.max_steps + 1):
            found = np.zeros(n, dtype=bool)
            choice = np.full(n, -1, dtype=np.int32)
            for level in levels.values():
                count = np.zeros(n, dtype=np.uint8)
                for t in level:
                    e = guards[t.k] & ~found
                    for i, op, b in t.tests:  # petri.semantics.conditions
                        e &= TOKEN_TESTS[op](marking[i], b)
                    count += e
                    choice[e & (choice < 0)] = t.k
                if tables.choice != "first":  # several: the single path decides
                    bad |= count > 1
                found |= count > 0
            if not found.any():
                break
            if step == tables.max_steps:
                bad |= found
                break
            for t in tables.transitions:
                rows = choice == t.k
                if rows.any():
                    for i, w in t.inputs:
                        marking[i] -= rows * w
                    for i, w in t.outputs:
                        marking[i] += rows * w
            history.append(choice)
        outcome = np.full(n, -1, dtype=np.int32)
        count = np.zeros(n, dtype=np.int32)
        for i, label in enumerate(self._outcome_of[:-1]):
            if label >= 0:
                hit = marking[i] > 0
                count += hit
                outcome[hit] = label
        bad |= count != 1
        path = np.zeros(n, dtype=np.int32)
        if history:
            seq = np.stack(history, axis=1)
            uniq, inverse = np.unique(seq, axis=0, return_inverse=True)
            ids = np.array([self._path_id(tuple(int(k) for k in u if k >= 0)) for u in uniq])
            path = ids[inverse.reshape(-1)].astype(np.int32)
        else:
            path[:] = self._path_id(())
        return outcome, path

    def _redo(self, rows_idx: np.ndarray, cols, rows, offset: int,
              outcome: np.ndarray, path: np.ndarray,
              errors: dict[int, RunError] | None = None) -> None:
        """Re-run unusual rows on the single-run path; its RunError names the first row
        (or goes into ``errors``)."""
        for i in rows_idx:
            x = [float(c[i]) for c in cols] if rows is None else [float(v) for v in rows[i]]
            try:
                label, fired, _ = self.bound.run_vector(x)
            except RunError as exc:
                if errors is None:
                    raise type(exc)(f"row {offset + int(i)}: {exc}") from None
                errors[offset + int(i)] = exc
                outcome[i], path[i] = -1, self._path_id(())
                continue
            outcome[i] = self.outcomes.index(label)
            path[i] = self._path_id(tuple(self._k_of_path[p] for p in fired))


BACKENDS = ("auto", "interpreter", "compiled", "numpy", "numba")
"""The backends of :func:`run_many`: ``auto`` is numpy when it accepts the net, else compiled."""


def run_many(machine: Machine, rows: Any, *, params: Mapping[str, Any] | None = None,
             backend: str = "auto") -> tuple[list[RunResult | RunError], str]:
    """Run ``machine`` once per row of ``rows`` (``(N, inputs)`` numbers, ``inputs`` order)
    on ``backend``; per row its :class:`~petri.engine.RunResult` or its
    :class:`~petri.errors.RunError`, and the backend used. Every backend gives equal results
    (the fast ones replay their fired paths); ``numpy`` and ``numba`` refuse a net they
    cannot express with :class:`~petri.errors.BackendError`.

    >>> from petri.loader import load
    >>> m = compile_net(load(_TINY_NET))
    >>> results, used = run_many(m, [[0.7], [0.2]])
    >>> used, [r.outcome for r in results]
    ('numpy', ['high', 'low'])
    """
    if backend not in BACKENDS:
        raise InputError(f"unknown backend {backend!r}: expected one of {', '.join(BACKENDS)}")
    v = np.asarray(rows, dtype=float).reshape(len(rows), len(machine.inputs))
    if backend == "auto":
        try:
            return run_many(machine, v, params=params, backend="numpy")
        except BackendError:
            backend = "compiled"
    errors: dict[int, RunError] = {}
    if backend in ("interpreter", "compiled"):
        run = machine.interpret if backend == "interpreter" else machine.run
        out: list[RunResult | RunError] = []
        for x in v:
            try:
                out.append(run(dict(zip(machine.inputs, x.tolist())), params))
            except RunError as exc:
                out.append(exc)
        return out, backend
    if backend == "numpy":
        batch = BatchMachine(machine, params).run(v, errors=errors)
    else:
        from petri import jit

        if not jit.available():
            raise BackendError("the numba backend needs numba, which is not installed")
        net = jit.JitNet(machine)
        outcome, path = net.run(v, params, errors=errors)
        ts = machine.net.transitions
        paths = tuple(tuple(ts[k].path for k in f) for f in net.paths)
        batch = BatchResult(outcome, np.zeros(len(v), dtype=np.int16), path, net.outcomes,
                            (None,), paths, errors, machine)
    return [errors[i] if i in errors else batch.result(i) for i in range(len(v))], backend


_TINY_NET = """
net: tiny
params: {t: 0.5}
reads: {x: null}
places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}
transitions:
  - {id: up, in: [start], out: [hi], guard: x > t}
  - {id: down, in: [start], out: [lo], priority: 1}
"""
