"""Run one net over many input rows at once with numpy, and many runs on any backend.

Guards print from the checked tree as numpy column expressions (:class:`NumpyPrinter`, each
distinct sub-expression once, params baked in), evaluated once per chunk of rows (data places
are read-only). The net then fires step by step over all rows at once (a
:func:`~petri.codegen.cascade`'s fired sequences are the first path codes, as in
:mod:`petri.jit`). Rows where anything unusual happens (a conflict, the step bound, zero or
several outcomes, a division by zero) are re-run on the single-run path: they get its result
or its :class:`~petri.errors.RunError`, which then names the first such row.
"""
from __future__ import annotations

import os
import threading
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from petri.codegen import NetTables, cascade, outcome_table
from petri.engine import Machine, RunResult, compile as compile_net, run_stage
from petri.errors import BackendError, InputError, RunError
from petri.guards import Printer
from petri.model import FlatNet, Net
from petri.semantics import TOKEN_TESTS

__all__ = ["BatchMachine", "BatchResult", "Runs", "DEFAULT_CHUNK", "BACKENDS", "run_many", "rerun"]

DEFAULT_CHUNK = 8192
"""Rows per chunk: small enough that a chunk's columns stay in cache."""
_MAX_PATHS = 1 << 16


@dataclass(frozen=True, eq=False)
class Runs(Sequence):
    """Many runs of one net, as columns (:meth:`BatchMachine.run`, :func:`run_many`).

    Per row, ``outcome`` indexes :attr:`outcome_labels` (-1: none, a failed run or a net
    without outcome places), ``stage`` :attr:`stage_labels` (which may hold ``None``), ``path``
    :attr:`path_labels` (fired transition paths). ``runs[i]`` is row ``i``'s
    :class:`~petri.engine.RunResult` (replayed from its path) or its
    :class:`~petri.errors.RunError`; ``backend`` is the one that ran them.
    """

    outcome: np.ndarray
    stage: np.ndarray
    path: np.ndarray
    outcome_labels: tuple[str, ...]
    stage_labels: tuple[str | None, ...]
    path_labels: tuple[tuple[str, ...], ...]
    errors: Mapping[int, RunError]
    """The rows whose run failed, by index."""
    machine: Machine = field(repr=False)
    backend: str = "numpy"
    results: tuple[RunResult | RunError, ...] | None = field(default=None, repr=False)
    """Each row's own result where the backend built one (``interpreter``, ``compiled``)."""

    def __len__(self) -> int:
        return len(self.outcome)

    def __getitem__(self, i):  # type: ignore[override]
        if self.results is not None:
            return self.results[i]
        if isinstance(i, slice):
            return tuple(self[j] for j in range(len(self))[i])
        i = range(len(self))[i]  # an IndexError past the end, as a tuple gives
        if i in self.errors:
            return self.errors[i]
        return self.machine.replay(self.path_labels[self.path[i]])

    def result(self, i: int) -> RunResult:
        """Row ``i``'s :class:`~petri.engine.RunResult`, or its RunError raised."""
        r = self[i]
        if isinstance(r, RunError):
            raise r
        return r

    def row(self, i: int) -> tuple[str | None, tuple[str, ...], str | None]:
        """Row ``i`` as ``Machine.run_vector`` gives it: ``(outcome, fired, stage)``."""
        code = self.outcome[i]
        return (None if code < 0 else self.outcome_labels[code], self.path_labels[self.path[i]],
                self.stage_labels[self.stage[i]])

    @property
    def outcomes(self) -> tuple[str | None, ...]:
        """Each row's outcome label (``None`` for a failed run or a run without one)."""
        return tuple(None if c < 0 else self.outcome_labels[c] for c in self.outcome.tolist())

    @property
    def paths(self) -> tuple[tuple[str, ...] | None, ...]:
        """Each row's fired transition paths (``None`` for a failed run)."""
        return tuple(None if i in self.errors else self.path_labels[c]
                     for i, c in enumerate(self.path.tolist()))


BatchResult = Runs
"""The old name of :class:`Runs` (what :meth:`BatchMachine.run` returned)."""


def _runs_of(machine: Machine, labels: tuple[str, ...], outcome: np.ndarray, path: np.ndarray,
             sequences: Sequence[Sequence[int]], errors: Mapping[int, RunError] | None = None,
             backend: str = "numpy", results: tuple[RunResult | RunError, ...] | None = None
             ) -> Runs:
    """The :class:`Runs` of outcome codes (into ``labels``) and path codes, ``sequences[code]``
    being a fired sequence of transition indices (its stage: its last transition's with one)."""
    ts = machine.net.transitions
    last = [run_stage([ts[k] for k in f]) for f in sequences]
    stages = tuple(dict.fromkeys([None, *last]))
    of = np.array([stages.index(s) for s in last], dtype=np.int16)
    return Runs(outcome, of[path], path, labels, stages,
                tuple(tuple(ts[k].path for k in f) for f in sequences), dict(errors or {}),
                machine, backend, results)


# ----------------------------------------------------------------------------- guards
class NumpyPrinter(Printer):
    """All guards of a net as one numpy function (the operator table's ``numpy`` column),
    each distinct sub-expression computed once, params baked in as numbers."""

    backend = "numpy"

    def __init__(self, params: Sequence[float]) -> None:
        super().__init__(params=params)
        self.lines: list[str] = []
        self.memo: dict[str, str] = {}

    def value(self, i: int) -> str:
        return f"c[{int(i)}]"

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
    names = [gc.guard(t) for t in tables.transitions]
    source = "def guards(c, bad):\n" + "\n".join(gc.lines) + (
        "\n" if gc.lines else "") + f"    return ({', '.join(names)}{',' if names else ''})\n"
    namespace: dict[str, Any] = {"__builtins__": {}, "_div": _div, "_np": np}
    namespace.update({f"k{i}": v for i, v in enumerate(gc.consts)})
    exec(compile(source, "<petri generated batch guards>", "exec"), namespace)  # noqa: S102
    return namespace["guards"]


# ----------------------------------------------------------------------------- firing
class BatchMachine:
    """A net run over arrays of rows: ``run(values)`` with ``values`` of shape (N, inputs).

    ``net`` is a Machine, Net or FlatNet; ``params`` overrides are bound once (an unknown name
    is an InputError); ``chunk`` rows go per chunk, over ``threads`` worker threads (numpy
    releases the GIL; default: the CPU count, at most 2).

    Examples
    --------
    >>> from petri.engine import _TINY
    >>> from petri.loader import load
    >>> r = BatchMachine(load(_TINY)).run(np.array([[0.7], [0.2]]))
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
        flat = self.machine.net
        if not flat.outcome_places:
            raise BackendError(f"the numpy backend runs nets with outcome places only; net "
                               f"{flat.name!r} has none")
        self._tables: NetTables = self.machine.codegen_tables()
        self._guards = _compile_guards(self._tables, tuple(self.bound.params.values()))
        self.outcomes, self._outcome_of = outcome_table([flat.places[p].outcome
                                                         for p in self.machine.places])
        self._lock = threading.Lock()
        self._paths: list[tuple[int, ...]] = []
        self._path_index: dict[tuple[int, ...], int] = {}
        plan = cascade(self._tables, _MAX_PATHS)
        self._trie = None if plan is None else np.array(plan.next, dtype=np.int32)
        for fired in plan.paths if plan is not None else ():  # a cascade's trie: the first codes
            self._path_id(fired)

    def _path_id(self, fired: tuple[int, ...]) -> int:
        with self._lock:
            i = self._path_index.get(fired)
            if i is None:
                i = self._path_index[fired] = len(self._paths)
                self._paths.append(fired)
            return i

    def run(self, values: np.ndarray, *, errors: dict[int, RunError] | None = None) -> Runs:
        """Decide every row of ``values`` (shape ``(N, len(inputs))``, ``inputs`` order).

        A row whose run fails raises its :class:`~petri.errors.RunError` (naming the row),
        or, with ``errors`` given, is recorded there by row index (its codes are then -1, 0).
        """
        v = np.asarray(values, dtype=float)
        if v.ndim != 2 or v.shape[1] != len(self.inputs):
            raise InputError(f"values must have shape (rows, {len(self.inputs)}) over "
                             f"{', '.join(self.inputs)}; got {v.shape}")
        starts = range(0, len(v), self.chunk)

        def one(a: int) -> tuple[np.ndarray, np.ndarray]:
            cols = np.ascontiguousarray(v[a:a + self.chunk].T)
            return self.run_columns(list(cols), offset=a, rows=v[a:a + self.chunk],
                                    errors=errors)

        if self.threads > 1 and len(starts) > 1:
            with ThreadPoolExecutor(self.threads) as pool:
                parts = list(pool.map(one, starts))
        else:
            parts = [one(a) for a in starts]
        empty = [np.zeros(0, dtype=np.int32)]
        return self.result_of(np.concatenate([p[0] for p in parts] or empty),
                              np.concatenate([p[1] for p in parts] or empty), errors)

    @property
    def fired_sequences(self) -> tuple[tuple[int, ...], ...]:
        """The fired sequences (transition indices) seen so far; path codes index this table."""
        return tuple(self._paths)

    def result_of(self, outcome: np.ndarray, path: np.ndarray,
                  errors: Mapping[int, RunError] | None = None) -> Runs:
        """The :class:`Runs` of outcome and path indices from :meth:`run_columns`."""
        return _runs_of(self.machine, self.outcomes, outcome, path, self.fired_sequences,
                        errors)

    def run_columns(self, cols: Sequence[np.ndarray], *, offset: int = 0,
                    rows: np.ndarray | None = None,
                    errors: dict[int, RunError] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """One chunk given as input columns: ``(outcome index, path index)`` per row.

        ``offset`` numbers the rows in error messages; ``rows`` (the chunk as ``(n, inputs)``)
        is only needed to re-run unusual rows (taken from ``cols`` when absent).
        """
        n = len(cols[0]) if len(cols) else (0 if rows is None else len(rows))
        bad = np.zeros(n, dtype=bool)
        with np.errstate(invalid="ignore", over="ignore"):
            guards = self._guards(cols, bad)
        guards = [np.broadcast_to(np.asarray(g, dtype=bool), (n,)) for g in guards]
        outcome, path = self._fire(guards, bad, n)
        if bad.any():
            row = (lambda i: [c[i] for c in cols]) if rows is None else rows.__getitem__
            rerun(self.bound, np.flatnonzero(bad), row, outcome, path, self.outcomes,
                  self._path_id, errors, offset)
        return outcome, path

    def _fire(self, guards: list[np.ndarray], bad: np.ndarray, n: int):
        """The firing rule over all rows at once, step by step (:mod:`petri.semantics`):
        ``(outcome index, path index)`` per row; unusual rows are marked in ``bad``."""
        tables = self._tables
        marking = np.repeat(np.array(tables.initial, dtype=np.int64)[:, None], n, axis=1)
        levels = tables.levels()
        history = []
        node = np.zeros(n, dtype=np.int32)  # a cascade's trie node: the path code so far
        for step in range(tables.max_steps + 1):
            most = marking.max(axis=1, initial=0)  # transitions whose inputs no row holds: skipped
            found = np.zeros(n, dtype=bool)
            choice = np.full(n, -1, dtype=np.int32)
            looked = []
            for level in levels:
                seen = np.zeros(n, dtype=bool)
                for t in level:
                    if any(most[i] < w for i, w in t.inputs):
                        continue
                    looked.append(t)
                    e = guards[t.k] & ~found
                    for i, op, b in t.tests:  # petri.semantics.conditions
                        e &= TOKEN_TESTS[op](marking[i], b)
                    if tables.choice == "first":
                        e &= ~seen
                    else:  # several enabled: the single path decides
                        bad |= seen & e
                    seen |= e
                    np.copyto(choice, t.k, where=e)
                found |= seen
            if not found.any():
                break
            if step == tables.max_steps:
                bad |= found
                break
            for t in looked:
                rows = choice == t.k
                if rows.any():
                    for i, w in t.inputs:
                        marking[i] -= rows * w
                    for i, w in t.outputs:
                        marking[i] += rows * w
            if self._trie is not None:  # a cascade: its trie node is the path code
                after = self._trie[node * len(tables.transitions) + np.maximum(choice, 0)]
                node = np.where(choice >= 0, after, node)
            else:
                history.append(choice)
        outcome = np.full(n, -1, dtype=np.int32)
        count = np.zeros(n, dtype=np.int32)
        for i, label in enumerate(self._outcome_of):
            if label >= 0:
                hit = marking[i] > 0
                count += hit
                outcome[hit] = label
        bad |= count != 1
        if self._trie is not None:
            return outcome, node
        fired = np.stack(history or [np.full(n, -1, dtype=np.int32)], axis=1)  # -1: none
        base = len(tables.transitions) + 1
        if base ** fired.shape[1] < 2 ** 63:  # each sequence as one number: a 1-D unique
            digits = base ** np.arange(fired.shape[1], dtype=np.int64)
            _, first, inverse = np.unique((fired + 1) @ digits, return_index=True,
                                          return_inverse=True)
            uniq = fired[first]
        else:
            uniq, inverse = np.unique(fired, axis=0, return_inverse=True)
        ids = np.array([self._path_id(tuple(int(k) for k in u if k >= 0)) for u in uniq])
        return outcome, ids[inverse.reshape(-1)].astype(np.int32)


def rerun(bound: Any, rows: Sequence[int], row: Any, outcome: np.ndarray, path: np.ndarray,
          outcomes: Sequence[str], path_code: Any, errors: dict[int, RunError] | None = None,
          offset: int = 0) -> None:
    """Re-run the unusual ``rows`` (``row(i)``: their input values) on ``bound.run_vector``,
    writing their codes (``path_code(fired transition indices)``); a RunError names the first
    row, or goes into ``errors`` (codes -1 and the empty path)."""
    k_of = {t.path: k for k, t in enumerate(bound.machine.net.transitions)}
    for i in rows:
        try:
            label, paths, _ = bound.run_vector([float(x) for x in row(i)])
        except RunError as exc:
            if errors is None:
                raise type(exc)(f"row {offset + int(i)}: {exc}") from None
            errors[offset + int(i)] = exc
            outcome[i], path[i] = -1, path_code(())
            continue
        outcome[i], path[i] = outcomes.index(label), path_code(tuple(k_of[p] for p in paths))


BACKENDS = ("auto", "interpreter", "compiled", "numpy", "numba")
"""The backends of :func:`run_many`: ``auto`` is numpy when it accepts the net, else compiled."""


def run_many(machine: Machine, rows: Any, *, params: Mapping[str, Any] | None = None,
             backend: str = "auto") -> Runs:
    """Run ``machine`` once per row of ``rows`` (``(N, inputs)`` numbers, ``inputs`` order)
    on ``backend``: the :class:`Runs`. Every backend gives equal results (the fast ones
    replay their fired paths); ``numpy`` and ``numba`` refuse a net they cannot express
    with :class:`~petri.errors.BackendError`.

    >>> from petri.engine import _TINY
    >>> from petri.loader import load
    >>> runs = run_many(compile_net(load(_TINY)), [[0.7], [0.2]])
    >>> runs.backend, runs.outcomes, runs[1].fired
    ('numpy', ('high', 'low'), ('tiny/down',))
    """
    if backend not in BACKENDS:
        raise InputError(f"unknown backend {backend!r}: expected one of {', '.join(BACKENDS)}")
    v = np.asarray(rows, dtype=float).reshape(len(rows), len(machine.inputs))
    if backend == "auto":
        try:
            return run_many(machine, v, params=params, backend="numpy")
        except BackendError:
            backend = "compiled"
    if backend in ("interpreter", "compiled"):
        run = machine.interpret if backend == "interpreter" else machine.run
        out: list[RunResult | RunError] = []
        for x in v:
            try:
                out.append(run(dict(zip(machine.inputs, x.tolist())), params))
            except RunError as exc:
                out.append(exc)
        return _runs_of_results(machine, tuple(out), backend)
    errors: dict[int, RunError] = {}
    if backend == "numpy":
        return BatchMachine(machine, params).run(v, errors=errors)
    from petri import jit

    if not jit.available():
        raise BackendError("the numba backend needs numba, which is not installed")
    net = jit.JitNet(machine)
    outcome, path = net.run(v, params, errors=errors)
    return _runs_of(machine, net.outcomes, outcome, path, net.paths, errors, backend)


def _runs_of_results(machine: Machine, results: tuple[RunResult | RunError, ...], backend: str
                     ) -> Runs:
    """The :class:`Runs` of each row's own result, their columns coded as a fast backend's."""
    labels = outcome_table([machine.net.places[p].outcome for p in machine.places])[0]
    label_code = {label: i for i, label in enumerate(labels)} | {None: -1}
    k_of = {t.path: k for k, t in enumerate(machine.net.transitions)}
    fired = [tuple(k_of[p] for p in getattr(r, "fired", ())) for r in results]
    code = {f: i for i, f in enumerate(dict.fromkeys(fired))}
    outcome = np.array([label_code[getattr(r, "outcome", None)] for r in results], dtype=np.int32)
    errors = {i: r for i, r in enumerate(results) if isinstance(r, RunError)}
    return _runs_of(machine, labels, outcome, np.array([code[f] for f in fired], dtype=np.int32),
                    tuple(code), errors, backend, results)
