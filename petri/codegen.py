"""Generated Python for a :class:`~petri.engine.Machine`, and the tables every fast backend reads.

The source is printed from the checked guard tree (:class:`PythonPrinter`) and from numbers
and identifiers of our own (``v0`` inputs, ``p0`` params, ``m0`` marking, ``t0``
temporaries); user text (names, paths, labels) never enters it. The function fires by
priority like the interpreter, each guard evaluated at most once per run; anything unusual
(a conflict, the step bound, an exception, a bad input) hands the run to
``Machine.interpret``, so results and errors are the interpreter's. :func:`cascade` is the
plan of an acyclic state machine: :mod:`petri.jit` walks it, and its fired sequences are the
first path codes of :mod:`petri.jit` and :mod:`petri.batch` alike.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from graphlib import CycleError, TopologicalSorter
from itertools import groupby
from typing import TYPE_CHECKING, Any

from petri.guards import Node, Op, Printer

if TYPE_CHECKING:  # pragma: no cover
    from petri.engine import Machine

__all__ = ["NetTables", "TransitionTable", "Cascade", "BoundMachine", "generate_source",
           "build_run", "acyclic_state_machine", "cascade", "outcome_table",
           "MAX_SOURCE"]

MAX_SOURCE = 2_000_000
"""Nets whose generated source would be larger run on the interpreter only."""
_MEMO_LIMIT = 4096


@dataclass(frozen=True)
class TransitionTable:
    """One transition as the interpreter and the generators see it: place indices, guard.

    ``leaf`` maps each operand text of the guard to ``("v", i)`` (input ``i``) or ``("p", j)``
    (param ``j``); ``tests`` are :func:`petri.semantics.conditions` as ``(place, test, bound)``;
    ``evaluate`` is the guard's closure (:meth:`petri.guards.Guard.compile`), ``text`` its
    text, ``operands`` its ``(operand text, env key)`` pairs, ``where`` its file location.
    """

    k: int
    priority: int
    inputs: tuple[tuple[int, int], ...]
    outputs: tuple[tuple[int, int], ...]
    guard: Node | None
    leaf: dict[str, tuple[str, int]]
    tests: tuple[tuple[int, str, int], ...] = ()
    path: str = ""
    stage: str | None = None
    evaluate: Callable[[Mapping[str, float]], bool] | None = None
    text: str | None = None
    operands: tuple[tuple[str, str], ...] = ()
    where: str = ""


@dataclass(frozen=True)
class NetTables:
    """What the generators need of a compiled net (``Machine.codegen_tables()``)."""

    initial: tuple[int, ...]
    transitions: tuple[TransitionTable, ...]
    n_inputs: int
    n_params: int
    max_steps: int
    choice: str = "error"

    def levels(self, ts: Sequence[TransitionTable] | None = None
               ) -> list[list[TransitionTable]]:
        """``ts`` (default: all) grouped by priority, lowest number first, file order within."""
        ordered = sorted(self.transitions if ts is None else ts, key=lambda t: (t.priority, t.k))
        return [list(level) for _, level in groupby(ordered, key=lambda t: t.priority)]


# --------------------------------------------------------------------------- cascades


def acyclic_state_machine(tables: NetTables) -> bool:
    """One token that visits each place at most once: then a guard is never re-examined."""
    if sum(tables.initial) != 1:
        return False
    for t in tables.transitions:
        if (len(t.inputs) != 1 or len(t.outputs) > 1 or any(w != 1 for _, w in t.inputs + t.outputs)
                or t.tests not in ((), ((t.inputs[0][0], ">=", 1),))):  # inhibitors, capacities
            return False
    try:
        _topological(tables.transitions)
    except CycleError:
        return False
    return True


def _topological(ts: Sequence[TransitionTable]) -> list[int]:
    """The places of ``ts`` (one input, at most one output each) in topological order."""
    before: dict[int, set[int]] = {}
    for t in ts:
        before.setdefault(t.inputs[0][0], set())
        for q, _ in t.outputs:
            before.setdefault(q, set()).add(t.inputs[0][0])
    return list(TopologicalSorter(before).static_order())


@dataclass(frozen=True)
class Cascade:
    """An :func:`acyclic_state_machine` as the numpy and numba backends walk it.

    ``order``: the places with transitions reachable from ``start``, topologically;
    ``levels[p]``: their priority levels. The trie of fired sequences numbers the path codes:
    node ``i`` has fired ``paths[i]``; ``next[i * n_transitions + k]`` is the node after ``k``
    fires; ``nodes_at[p]`` the nodes that leave the token on place ``p``.
    """

    start: int
    order: tuple[int, ...]
    levels: Mapping[int, list[list[TransitionTable]]]
    paths: tuple[tuple[int, ...], ...]
    next: tuple[int, ...]
    nodes_at: Mapping[int, tuple[int, ...]]
    n_transitions: int


def cascade(tables: NetTables, limit: int) -> Cascade | None:
    """The :class:`Cascade` of ``tables``; ``None`` when it is not an acyclic state machine
    or has more than ``limit`` fired sequences."""
    if not acyclic_state_machine(tables):
        return None
    by_place: dict[int, list[TransitionTable]] = {}
    for level in tables.levels():
        for t in level:
            by_place.setdefault(t.inputs[0][0], []).append(t)
    start, k1, gone = tables.initial.index(1), len(tables.transitions), len(tables.initial)
    nodes: list[tuple[int, tuple[int, ...]]] = [(start, ())]
    nxt = [0] * k1
    for i, (place, fired) in enumerate(nodes):  # breadth first: grows while it runs
        for t in by_place.get(place, ()):
            nxt[i * k1 + t.k] = len(nodes)
            nodes.append((t.outputs[0][0] if t.outputs else gone, fired + (t.k,)))
            nxt += [0] * k1
            if len(nodes) > limit:
                return None
    at: dict[int, list[int]] = {}
    for i, (p, _) in enumerate(nodes):
        at.setdefault(p, []).append(i)
    order = [p for p in _topological(tables.transitions) if p in by_place and p in at]
    return Cascade(start, tuple(order), {p: tables.levels(by_place[p]) for p in order},
                   tuple(f for _, f in nodes), tuple(nxt), {p: tuple(v) for p, v in at.items()},
                   k1)


def outcome_table(labels: Sequence[str | None]) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """The distinct outcome labels of the places (in place order) and, per place, its
    label's index or -1."""
    outcomes = tuple(dict.fromkeys(x for x in labels if x is not None))
    return outcomes, tuple(outcomes.index(x) if x is not None else -1 for x in labels)


# --------------------------------------------------------------------------- generated Python


class PythonPrinter(Printer):
    """Guard trees as Python over our own local names (the table's ``python`` column); an op
    without one calls its ``python`` function (``_f0, ...``), so every guard prints."""

    backend = "python"

    def __init__(self, params: Sequence[float] | None) -> None:
        super().__init__(params=params)
        self.calls: list[Callable[..., Any]] = []

    def unknown(self, op: Op, texts: list[str]) -> str:
        self.calls.append(op.python)
        return f"_f{len(self.calls) - 1}({', '.join(texts)})"


def _unpack(names: str, count: int, value: str) -> list[str]:
    targets = ", ".join(f"{names}{i}" for i in range(count)) + ("," if count == 1 else "")
    return [f"    {targets} = {value}"] if count else []


def generate_source(tables: NetTables, params: Sequence[float] | None
                    ) -> tuple[str, list[float], list[Callable[..., Any]]]:
    """The source of ``run(x[, p])``, the non-finite constants it names ``k0, ...`` and the
    functions it calls as ``_f0, ...``; ``params`` given, they are baked in as literals."""
    em = PythonPrinter(params)
    cache = not acyclic_state_machine(tables)  # else no guard is looked at twice
    guard: dict[int, str] = {}
    for t in sorted(tables.transitions, key=lambda t: t.k):
        text = em.guard(t)
        if cache and t.guard is not None:
            text = f"(g{t.k} if g{t.k} is not None else (g{t.k} := bool({text})))"
        guard[t.k] = text
    head = "x" if params is not None else "x, p"
    consts = "".join(f", k{i}=_k[{i}]" for i in range(len(em.consts)))
    consts += "".join(f", _f{i}=_fs[{i}]" for i in range(len(em.calls)))
    body = ["try:", *_unpack("v", tables.n_inputs, "x")]
    if params is None:
        body += _unpack("p", tables.n_params, "p")
    body += [f"    m{i} = {int(n)}" for i, n in enumerate(tables.initial)]
    if cache:
        body += [f"    g{t.k} = None" for t in tables.transitions if t.guard is not None]
    body += ["    fl = []", "    n = 0", "    while True:"]
    first = tables.choice == "first"
    for level in tables.levels():
        body.append("        k = -1")
        for g, (mark, group) in enumerate(_groups(level)):
            body.append(f"        if {'k < 0 and ' if first and g else ''}{mark}:")
            for pos, t in enumerate(group):
                if first:
                    body.append(f"            if {'k < 0 and ' if g or pos else ''}{guard[t.k]}:")
                else:  # a second one enabled: the interpreter decides (error or random)
                    body.append(f"            if {guard[t.k]}:")
                    if g or pos:
                        body += ["                if k >= 0:", "                    raise _U"]
                body.append(f"                k = {int(t.k)}")
        body += ["        if k >= 0:", f"            if n == {int(tables.max_steps)}:",
                 "                raise _U", "            n += 1", "            fl.append(k)"]
        _dispatch(sorted(level, key=lambda t: t.k), "            ", body)
        body.append("            continue")
    marking = "".join(f"m{i}, " for i in range(len(tables.initial)))
    body += ["        break", f"    key = ({marking}*fl,)", "except Exception:",
             f"    return _slow({head})", "r = _memo.get(key)", "if r is None:",
             f"    return _make(key, {head})", "return r"]
    lines = [f"def run({head}, _slow=_slow, _make=_make, _memo=_memo, _U=_U{consts}):"]
    return "\n".join(lines + ["    " + b for b in body]) + "\n", em.consts, em.calls


def _dispatch(ts: list[TransitionTable], ind: str, body: list[str]) -> None:
    """Fire transition ``k`` among ``ts`` (sorted by k): a balanced ``if`` tree, so the
    code grows linearly with the level and a firing costs log2(len(ts)) tests."""
    if len(ts) == 1:
        t = ts[0]
        body += [f"{ind}m{int(i)} -= {int(w)}" for i, w in t.inputs]
        body += [f"{ind}m{int(i)} += {int(w)}" for i, w in t.outputs]
        if not t.inputs and not t.outputs:
            body.append(f"{ind}pass")
        return
    mid = len(ts) // 2
    body.append(f"{ind}if k < {int(ts[mid].k)}:")
    _dispatch(ts[:mid], ind + "    ", body)
    body.append(f"{ind}else:")
    _dispatch(ts[mid:], ind + "    ", body)


def _groups(level: list[TransitionTable]) -> list[tuple[str, list[TransitionTable]]]:
    """Consecutive transitions of one level with the same token tests, under one ``if``."""
    def mark(t: TransitionTable) -> str:
        return " and ".join(f"m{int(i)} {op} {int(b)}" for i, op, b in t.tests) or "True"

    return [(m, list(ts)) for m, ts in groupby(level, key=mark)]


class _Unusual(Exception):
    """Raised inside generated code to hand the run to the interpreter."""


def build_run(machine: "Machine", params: tuple[float, ...] | None,
              shape: Callable[[Any], Any]) -> Callable[..., Any]:
    """``machine``'s generated run (``params`` baked in, or taken as ``p``), whose results
    are ``shape(RunResult)``; the interpreter when the source is too large to compile.

    ``_slow(x[, p])`` runs the interpreter; ``_make(key, x[, p])`` builds (and memoises) the
    result for ``key``, the final marking followed by the fired indices.
    """
    memo: dict = {}
    places = len(machine.places)

    def slow(x: Sequence[Any], p: Sequence[float] = params) -> Any:  # type: ignore[assignment]
        return shape(machine.interpret(machine.values_of(x), dict(zip(machine.params, p))))

    def make(key: tuple[int, ...], x: Sequence[Any],
             p: Sequence[float] = params) -> Any:  # type: ignore[assignment]
        try:
            r = shape(machine.result_of(key[:places], key[places:]))
        except Exception:
            return slow(x, p)
        if len(memo) < _MEMO_LIMIT:
            memo[key] = r
        return r

    source, consts, calls = generate_source(machine.codegen_tables(), params)
    if len(source) > MAX_SOURCE:
        return slow
    try:
        code = compile(source, "<petri generated run>", "exec")
    except (SyntaxError, RecursionError, MemoryError):  # nested past the parser's limits
        return slow
    namespace: dict[str, Any] = {"__builtins__": {"max": max, "min": min, "abs": abs,
                                                  "bool": bool, "Exception": Exception}}
    namespace.update(_slow=slow, _make=make, _memo=memo, _U=_Unusual, _k=tuple(consts),
                     _fs=tuple(calls))
    exec(code, namespace)  # noqa: S102 - source generated from the checked guard tree only
    return namespace["run"]


class BoundMachine:
    """A machine with its params fixed: :attr:`run_vector` is one generated function.

    ``run_vector(x)`` takes the input values in ``machine.inputs`` order and returns
    ``(outcome, fired, stage)``; ``params`` holds the bound values by name.
    """

    def __init__(self, machine: "Machine", params: Mapping[str, float]) -> None:
        self.machine = machine
        self.params: Mapping[str, float] = dict(params)
        self.run_vector: Callable[[Sequence[float]], tuple[str, tuple[str, ...], str | None]] = \
            build_run(machine, tuple(self.params.values()),
                      lambda r: (r.outcome, r.fired, r.stage))

    def __repr__(self) -> str:
        return f"<BoundMachine {self.machine.net.name} {dict(self.params)!r}>"
