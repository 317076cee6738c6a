"""Compile a flat net into one generated Python function (the fast single-run path).

The source is emitted only from the validated guard tree's node types and from numbers and
identifiers of our own (``v0, v1, ...`` for input values, ``p0, ...`` for params, ``m0, ...``
for the marking, ``t0, ...`` for temporaries); user text (names, paths, labels) never
enters the source: it stays in tables the function receives as default arguments. The
source is then ``exec``-ed in an empty namespace.

The generated function fires by priority exactly like :class:`petri.engine.Machine`: the
marking lives in local ints, each guard is a generated expression evaluated lazily (at most
once per run), and the lowest enabled priority fires. Anything unusual (a conflict at equal
priority, the step bound, an exception in a guard, a bad input) hands the run to the
reference interpreter, so results and error messages are the interpreter's.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from petri.guards import Name, Node, Op, Printer
from petri.semantics import TOKEN_TESTS

__all__ = [
    "NetTables", "TransitionTable", "generate_source", "build_function", "acyclic_state_machine",
    "token_trie", "outcome_table", "MAX_SOURCE",
]

_TEST = {op: op for op in TOKEN_TESTS}  # the token tests are spelled alike in Python
MAX_SOURCE = 2_000_000
"""Nets whose generated source would be larger run on the interpreter only."""

@dataclass(frozen=True)
class TransitionTable:
    """One transition as the generator sees it: indices, priority and its guard tree.

    ``leaf`` maps each operand text of the guard to ``("v", i)`` (input value ``i``) or
    ``("p", j)`` (param ``j``).
    """

    k: int
    priority: int
    inputs: tuple[tuple[int, int], ...]
    outputs: tuple[tuple[int, int], ...]
    guard: Node | None
    leaf: dict[str, tuple[str, int]]
    tests: tuple[tuple[int, str, int], ...] = ()
    """The token conditions ``(place, test, bound)`` of :func:`petri.semantics.conditions`."""


@dataclass(frozen=True)
class NetTables:
    """What the generator needs of a compiled net."""

    initial: tuple[int, ...]
    transitions: tuple[TransitionTable, ...]
    n_inputs: int
    n_params: int
    max_steps: int
    choice: str = "error"


class PythonPrinter(Printer):
    """Guard trees as Python expressions over our own local names (the operator table's
    ``python`` column); an op without one calls its ``python`` function (``_f0, ...``)."""

    backend = "python"

    def __init__(self, params: Sequence[float] | None) -> None:
        super().__init__(self._leaf)
        self.params = params
        self.consts: list[float] = []
        self.calls: list[Callable[..., Any]] = []
        self.table: dict[str, tuple[str, int]] = {}

    def number(self, value: float) -> str:
        value = float(value)
        if math.isfinite(value):
            return repr(value)
        self.consts.append(value)
        return f"k{len(self.consts) - 1}"

    def _leaf(self, node: Node) -> str:
        kind, i = self.table[node.id if isinstance(node, Name) else node.text]  # type: ignore[union-attr]
        if kind == "v":
            return f"v{int(i)}"
        return self.number(self.params[i]) if self.params is not None else f"p{int(i)}"

    def guard(self, tree: Node, leaf: dict[str, tuple[str, int]]) -> str:
        self.table = leaf
        return self.expr(tree)

    def compare(self, texts: list[str], ops: Sequence[str]) -> str:
        if len(ops) == 1:
            return super().compare(texts, ops)
        return "(" + " ".join(x for pair in zip(texts, ops) for x in pair) + f" {texts[-1]})"

    def unknown(self, op: Op, texts: list[str]) -> str:
        self.calls.append(op.python)
        return f"_f{len(self.calls) - 1}({', '.join(texts)})"


def acyclic_state_machine(tables: NetTables) -> bool:
    """One token that visits each place at most once: then a guard is never re-examined."""
    if sum(tables.initial) != 1:
        return False
    succ: dict[int, set[int]] = {}
    for t in tables.transitions:
        if len(t.inputs) != 1 or t.inputs[0][1] != 1 or len(t.outputs) > 1:
            return False
        if t.tests and t.tests != ((t.inputs[0][0], ">=", 1),):  # inhibitors, capacities
            return False
        if t.outputs and t.outputs[0][1] != 1:
            return False
        if t.outputs:
            succ.setdefault(t.inputs[0][0], set()).add(t.outputs[0][0])
    return not _depth_first(list(succ), succ)[1]


def _depth_first(starts: Sequence[int], succ: dict[int, Any]) -> tuple[list[int], bool]:
    """The nodes reachable from ``starts`` in post-order, and whether a cycle was met; with
    an explicit stack, so a chain of any length fits (no recursion limit)."""
    state: dict[int, int] = {}
    order: list[int] = []
    cycle = False
    for s in starts:
        if s in state:
            continue
        state[s] = 1
        stack = [(s, iter(succ.get(s, ())))]
        while stack:
            p, it = stack[-1]
            q = next(it, None)
            if q is None:
                stack.pop()
                state[p] = 2
                order.append(p)
            elif state.get(q) == 1:
                cycle = True
            elif q not in state:
                state[q] = 1
                stack.append((q, iter(succ.get(q, ()))))
    return order, cycle


def token_trie(tables: NetTables, limit: int) -> tuple[list[tuple[int, tuple[int, ...]]],
                                                       dict[tuple[int, int], int]] | None:
    """The trie of fired sequences of an :func:`acyclic_state_machine` (None past ``limit``).

    Nodes are ``(place, fired transition indices)`` in breadth-first order from the start
    (node 0); ``place`` is ``len(tables.initial)`` once a transition without output consumed
    the token. ``nxt[(node, k)]`` is the node after transition ``k`` fires at ``node``.
    """
    n_places = len(tables.initial)
    by_place = transitions_by_place(tables)
    nodes: list[tuple[int, tuple[int, ...]]] = [(tables.initial.index(1), ())]
    nxt: dict[tuple[int, int], int] = {}
    i = 0
    while i < len(nodes):
        place, fired = nodes[i]
        for t in by_place.get(place, ()):
            nxt[(i, t.k)] = len(nodes)
            nodes.append((t.outputs[0][0] if t.outputs else n_places, fired + (t.k,)))
            if len(nodes) > limit:
                return None
        i += 1
    return nodes, nxt


def transitions_by_place(tables: NetTables) -> dict[int, list[TransitionTable]]:
    """Input place -> its transitions in firing order (priority, then index); one-input nets."""
    by_place: dict[int, list[TransitionTable]] = {}
    for t in sorted(tables.transitions, key=lambda t: (t.priority, t.k)):
        by_place.setdefault(t.inputs[0][0], []).append(t)
    return by_place


def place_order(tables: NetTables) -> list[int]:
    """The places reachable from the start of an acyclic state machine, topologically."""
    by_place = transitions_by_place(tables)
    succ = {p: [t.outputs[0][0] for t in ts if t.outputs] for p, ts in by_place.items()}
    order, _ = _depth_first([tables.initial.index(1)], succ)
    order.reverse()
    return order


def outcome_table(labels: Sequence[str | None]) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """The distinct outcome labels of the places (in place order) and, per place, its
    label's index or -1."""
    outcomes = tuple(dict.fromkeys(x for x in labels if x is not None))
    return outcomes, tuple(outcomes.index(x) if x is not None else -1 for x in labels)


def generate_source(tables: NetTables, params: Sequence[float] | None
                    ) -> tuple[str, list[float], list[Callable[..., Any]]]:
    """The source of ``run(x[, p])``, the non-finite constants it names ``k0, k1, ...`` and
    the functions it calls as ``_f0, _f1, ...`` (ops without a Python spelling).

    With ``params`` given, their values are baked in as number literals (a bound function
    taking ``x`` only); otherwise the function takes the param values as ``p``.
    """
    em = PythonPrinter(params)
    cache = not acyclic_state_machine(tables)
    ts = sorted(tables.transitions, key=lambda t: (t.priority, t.k))
    guard: dict[int, str] = {}
    for t in ts:
        if t.guard is None:
            guard[t.k] = "True"
            continue
        text = em.guard(t.guard, t.leaf)
        guard[t.k] = f"(g{t.k} if g{t.k} is not None else (g{t.k} := bool({text})))" if cache else text

    def marked(t: TransitionTable) -> str:  # petri.semantics.conditions, printed
        return " and ".join(f"m{int(i)} {_TEST[op]} {int(b)}" for i, op, b in t.tests) or "True"

    slow = "_slow(x)" if params is not None else "_slow(x, p)"
    head = "x" if params is not None else "x, p"
    consts = "".join(f", k{i}=_k[{i}]" for i in range(len(em.consts)))
    consts += "".join(f", _f{i}=_fs[{i}]" for i in range(len(em.calls)))
    lines = [f"def run({head}, _slow=_slow, _make=_make, _memo=_memo, _U=_U{consts}):"]
    body = ["try:"]
    ins = ", ".join(f"v{i}" for i in range(tables.n_inputs))
    if tables.n_inputs:
        body.append(f"    {ins}{',' if tables.n_inputs == 1 else ''} = x")
    if params is None and tables.n_params:
        ps = ", ".join(f"p{i}" for i in range(tables.n_params))
        body.append(f"    {ps}{',' if tables.n_params == 1 else ''} = p")
    for i, n in enumerate(tables.initial):
        body.append(f"    m{i} = {int(n)}")
    if cache:
        for t in ts:
            if t.guard is not None:
                body.append(f"    g{t.k} = None")
    body += ["    fl = []", "    n = 0", "    while True:"]
    levels: dict[int, list[TransitionTable]] = {}
    for t in ts:
        levels.setdefault(t.priority, []).append(t)
    first = tables.choice == "first"
    for level in levels.values():
        body.append("        k = -1")
        for g, (mark, group) in enumerate(_groups(level, marked)):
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
    body.append("        break")
    marking = ", ".join(f"m{i}" for i in range(len(tables.initial)))
    body.append(f"    key = ({marking}{',' if marking else ''} *fl)")
    body.append("except Exception:")
    body.append(f"    return {slow}")
    body.append("r = _memo.get(key)")
    body.append("if r is None:")
    body.append(f"    return _make(key, {head})")
    body.append("return r")
    lines += ["    " + b for b in body]
    return "\n".join(lines) + "\n", em.consts, em.calls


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


def _groups(level: list[TransitionTable], marked: Callable[[TransitionTable], str]
            ) -> list[tuple[str, list[TransitionTable]]]:
    """Consecutive transitions of one priority level with the same input arcs, together."""
    out: list[tuple[str, list[TransitionTable]]] = []
    for t in level:
        mark = marked(t)
        if out and out[-1][0] == mark:
            out[-1][1].append(t)
        else:
            out.append((mark, [t]))
    return out


class _Unusual(Exception):
    """Raised inside generated code to hand the run to the interpreter."""


def build_function(tables: NetTables, params: Sequence[float] | None,
                   slow: Callable[..., Any], make: Callable[..., Any],
                   memo: dict) -> Callable[..., Any] | None:
    """Generate, compile and return ``run``; ``None`` when the source would be too large.

    ``slow(x[, p])`` runs the reference interpreter; ``make(key, x[, p])`` builds (and
    memoises in ``memo``) the result for a final marking plus fired indices ``key``.
    """
    source, consts, calls = generate_source(tables, params)
    if len(source) > MAX_SOURCE:
        return None
    try:
        code = compile(source, "<petri generated run>", "exec")
    except (SyntaxError, RecursionError, MemoryError):  # nested past the parser's limits
        return None
    namespace: dict[str, Any] = {"__builtins__": {"max": max, "min": min, "abs": abs,
                                                  "bool": bool, "Exception": Exception}}
    namespace.update(_slow=slow, _make=make, _memo=memo, _U=_Unusual, _k=tuple(consts), _fs=tuple(calls))
    exec(code, namespace)  # noqa: S102 - source generated from the checked guard tree only
    return namespace["run"]
