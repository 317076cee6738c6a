"""The state space of a net for given inputs: reachability graph, coverability, properties.

For fixed input values and params every guard is a constant, so the net is a plain P/T net
with priorities: in a marking, the token-enabled transitions whose guard holds and whose
priority number is the lowest among them fire, each giving one edge (every choice is
explored, whatever the net's ``choice:`` says). :func:`statespace` explores that graph
breadth first with the compiled kernel of :mod:`petri.statespace_jit` (packed markings, an
open-addressing hash table, the BFS order as the queue) and, where boundedness is not known
from the P-invariants, Karp-Miller acceleration (ω markings) so that an unbounded net ends
with its unbounded places named instead of running forever.

Reported (:class:`StateSpace`): states, edges (one per state and fired transition; a firing
back to the same marking counts), deadlocks, dead transitions, per-place bounds, safeness,
reversibility, and the graph itself as networkx, DOT, JSON or GraphML.

Examples
--------
>>> from petri.loader import load
>>> net = load('''
... net: mutex
... places: {idle1: {tokens: 1}, idle2: {tokens: 1}, crit1: {}, crit2: {}, lock: {tokens: 1}}
... transitions:
...   - {id: enter1, in: [idle1, lock], out: [crit1]}
...   - {id: leave1, in: [crit1], out: [idle1, lock]}
...   - {id: enter2, in: [idle2, lock], out: [crit2]}
...   - {id: leave2, in: [crit2], out: [idle2, lock]}
... ''')
>>> space = statespace(net)
>>> space.states, space.edges, space.deadlocks, space.safe, space.reversible
(3, 4, 0, True, True)
>>> space.bounds["mutex/crit1"]
1
"""
from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from petri._common import as_flat
from petri.errors import InputError, PetriError
from petri.model import FlatNet, Net

__all__ = ["StateSpace", "StateSpaceError", "DEFAULT_MAX_STATES", "statespace", "tables",
           "Tables", "guard_mask", "MAYBE"]

class _Numpy:
    """numpy, imported on first use: ``petri`` binds :func:`statespace` when it is imported
    (the module and the function share a name), and ``import petri`` stays cheap."""

    def __getattr__(self, name: str) -> Any:
        import numpy

        return getattr(numpy, name)


np: Any = _Numpy()

DEFAULT_MAX_STATES = 10_000_000
"""Default bound on the states one exploration stores."""

MAYBE = 2
"""A guard mask entry meaning "may be true or false" (the control skeleton of ``check``)."""

_DEFAULT_BITS = 8
_MAX_BITS = 62


class StateSpaceError(PetriError, ValueError):
    """A state space that cannot be computed (a net the explorer cannot represent)."""


# --------------------------------------------------------------------------- the net as tables


@dataclass(frozen=True)
class Tables:
    """A flat net as the explorer reads it: the firing rule as one ``int64`` array (see
    :func:`rule_array`), priorities, the priority scan order, the initial marking, and per
    place whether it has an upper test (capacity or inhibitor) and the lowest priority
    number of a transition that consumes from it."""

    places: tuple[str, ...]
    transitions: tuple[str, ...]
    initial: np.ndarray
    rule: np.ndarray
    effects: tuple[dict[int, int], ...]
    prio: np.ndarray
    order: np.ndarray
    capped: np.ndarray
    consumer_prio: np.ndarray


def rule_array(flat: FlatNet) -> tuple[np.ndarray, tuple[dict[int, int], ...], np.ndarray]:
    """The firing rule of ``flat`` (:func:`petri.semantics.conditions` and
    :func:`~petri.semantics.effect`, the one definition) as one ``int64`` array, which keeps
    the compiled explorer's calls cheap: ``[T, P, conditions at, effects at]``, then per
    transition the start and end of its conditions and of its effects, then the conditions
    as ``(place, test number, bound)`` triples (:data:`~petri.statespace_jit.TESTS`), then the
    effects as ``(place, change)`` pairs. Also the effects by place index, and per place
    whether some condition bounds it from above.

    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> rule, effects, capped = rule_array(FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...     (FlatTransition("n/t", {"a": 1}, {"b": 2}, None, inhibit={"b": 3}),), {}, {}))
    >>> rule.tolist(), effects, capped.tolist()
    ([1, 2, 8, 14, 0, 2, 0, 2, 0, 0, 1, 1, 1, 3, 0, -1, 1, 2], ({0: -1, 1: 2},), [False, True])
    """
    from petri.semantics import TOKEN_TESTS, capacities, conditions, effect
    from petri.statespace_jit import TESTS

    places = tuple(flat.places)
    index = {p: i for i, p in enumerate(places)}
    caps = capacities(flat)
    segments: list[int] = []
    conds: list[int] = []
    effs: list[int] = []
    effects = []
    capped = np.zeros(len(places), np.bool_)
    for t in flat.transitions:
        segments.append(len(conds) // 3)
        for p, test, bound in conditions(t, caps):
            if test not in TESTS or test not in TOKEN_TESTS:
                raise StateSpaceError(f"transition {t.path!r}: token test {test!r} is not one "
                                      f"the explorer knows ({', '.join(TESTS)})")
            conds += [index[p], TESTS.index(test), int(bound)]
            if test != ">=":
                capped[index[p]] = True
        segments.append(len(conds) // 3)
        segments.append(len(effs) // 2)
        change = {index[p]: int(d) for p, d in effect(t).items()}
        for p, d in change.items():
            effs += [p, d]
        effects.append(change)
        segments.append(len(effs) // 2)
    for p in caps:
        capped[index[p]] = True
    cond_at = 4 + len(segments)
    eff_at = cond_at + len(conds)
    rule = np.array([len(flat.transitions), len(places), cond_at, eff_at, *segments, *conds, *effs],
                    np.int64)
    return rule, tuple(effects), capped


def tables(flat: FlatNet) -> Tables:
    """The explorer's tables of ``flat`` (places and transitions in file order).

    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> t = tables(FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...                    (FlatTransition("n/t", {"a": 1}, {"b": 2}, None),), {}, {}))
    >>> t.places, t.initial.tolist(), t.effects
    (('a', 'b'), [1, 0], ({0: -1, 1: 2},))
    """
    places = tuple(flat.places)
    index = {p: i for i, p in enumerate(places)}
    ts = flat.transitions
    rule, effects, capped = rule_array(flat)
    prio = np.array([t.priority for t in ts], np.int64)
    order = np.array(sorted(range(len(ts)), key=lambda k: (ts[k].priority, k)), np.int64)
    initial = np.array([flat.places[p].tokens for p in places], np.int64)
    consumer = np.full(len(places), np.iinfo(np.int64).max, np.int64)
    for k, t in enumerate(ts):
        for p in t.inputs:
            consumer[index[p]] = min(consumer[index[p]], t.priority)
    return Tables(places, tuple(t.path for t in ts), initial, rule, effects, prio, order,
                  capped, consumer)


def guard_mask(net_or_flat: Net | FlatNet, values: Mapping[str, Any] | None = None,
               params: Mapping[str, Any] | None = None, *, binder: Any = None) -> np.ndarray:
    """Each transition's guard for these inputs (1 true, 0 false), evaluated by the engine.

    Guards read only data places and params, which no firing changes, so for given inputs
    a guard is a constant; the explorer gets this mask instead of any guard code. An input
    the net reads and ``values`` leaves out counts 0. A guard that fails (division by zero)
    is an :class:`~petri.errors.RunError`, as in a run.
    """
    from petri.engine import compile as compile_machine

    machine = compile_machine(as_flat(net_or_flat), binder=binder)
    given = dict(values or {})
    unknown = [k for k in given if k not in machine.inputs]
    if unknown:
        raise InputError(f"unknown input {unknown[0]!r} for net {machine.net.name!r}; "
                         f"expected one of: {', '.join(machine.inputs) or 'none (it reads no input)'}")
    env = machine._env({k: given.get(k, 0.0) for k in machine.inputs}, params)
    return np.array([1 if machine._guard(t, env) else 0 for t in machine._transitions], np.int8)


# --------------------------------------------------------------------------- packing


def _structural_bounds(flat: FlatNet, places: Sequence[str]) -> dict[str, int]:
    """Bounds that the P-invariants prove: ``y·M0 / y_p`` for a place in an invariant's support."""
    from petri.invariants import InvariantLimit, p_invariants

    m0 = {p: flat.places[p].tokens for p in places}
    try:
        invariants = p_invariants(flat)
    except InvariantLimit:
        # Too large for the invariants: a net none of whose transitions adds tokens (every
        # output weight sum at most the input weight sum) keeps every place within the
        # initial token count, a bound found in one pass over the arcs.
        if all(sum(t.outputs.values()) <= sum(t.inputs.values()) for t in flat.transitions):
            total = sum(m0.values())
            return {p: total for p in places}
        return {}
    out: dict[str, int] = {}
    for y in invariants:
        total = sum(w * m0[p] for p, w in y.items())
        for p, w in y.items():
            out[p] = min(out.get(p, total // w), total // w)
    return out


def _layout(bits: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Fields of ``bits[p]`` bits packed into 64-bit words (no field straddles two)."""
    word = np.zeros(len(bits), np.int64)
    shift = np.zeros(len(bits), np.int64)
    w, used = 0, 0
    for p, b in enumerate(bits):
        if used + b > 64:
            w, used = w + 1, 0
        word[p], shift[p] = w, used
        used += b
    fmask = np.array([(1 << b) - 1 for b in bits], np.uint64)
    return word, shift, fmask, w + 1


# --------------------------------------------------------------------------- the result


@dataclass
class StateSpace:
    """The explored state space of a net for given inputs (see :func:`statespace`).

    Counts are exact when ``complete``; otherwise (``max_states`` cut the search) they are
    lower bounds. For an unbounded net ``bounded`` is false, ``unbounded_places`` names the
    places that grow without bound (ω in the coverability graph), and ``states``/``edges``
    are ``None``. Place and transition names are paths as in traces (``net/place``).
    """

    net: str
    places: tuple[str, ...]
    transitions: tuple[str, ...]
    states: int | None
    edges: int | None
    deadlocks: int
    dead_transitions: tuple[str, ...]
    bounded: bool | None
    unbounded_places: tuple[str, ...]
    bounds: dict[str, int | None]
    safe: bool | None
    reversible: bool | None
    complete: bool
    explorer: str = "compiled"
    conflict: Any = None
    """The marking (token counts in :attr:`places` order) of the first state found where
    several transitions of the lowest priority number may fire, else ``None``."""
    _packed: Any = field(default=None, repr=False)
    _row: Any = field(default=None, repr=False)
    _dst: Any = field(default=None, repr=False)
    _via: Any = field(default=None, repr=False)

    def to_json(self) -> dict[str, Any]:
        """The keys of SPEC section 9 (``unbounded_places`` only for an unbounded net)."""
        out: dict[str, Any] = {
            "states": self.states, "edges": self.edges, "deadlocks": self.deadlocks,
            "dead_transitions": list(self.dead_transitions), "bounded": self.bounded,
            "bounds": self.bounds, "safe": self.safe, "reversible": self.reversible,
            "complete": self.complete,
        }
        if self.bounded is False:
            out["unbounded_places"] = list(self.unbounded_places)
        return out

    def lines(self) -> list[str]:
        """A short human-readable summary."""
        lower = "" if self.complete else " (at least: --max-states cut the search)"
        if self.bounded is False:
            head = f"{self.net}: unbounded: {', '.join(self.unbounded_places)} grow without bound"
        else:
            head = f"{self.net}: {self.states:,} states, {self.edges:,} edges{lower}"
        prefix = len(self.net) + 1
        out = [head, f"deadlocks: {self.deadlocks:,}",
               "dead transitions: " + (", ".join(t[prefix:] for t in self.dead_transitions)
                                       or "none")]
        if self.bounded is not False:
            out.append(f"bounded: {_word(self.bounded)}, safe: {_word(self.safe)}, "
                       f"reversible: {_word(self.reversible)}")
        prefix = len(self.net) + 1
        out.append("bounds: " + ", ".join(f"{p[prefix:]} {'ω' if b is None else b}"
                                           for p, b in self.bounds.items()))
        return out

    # -- the graph -----------------------------------------------------------

    def markings(self) -> np.ndarray:
        """Every state's marking, one row per state in BFS order (columns: :attr:`places`);
        ω is ``-1``. Raises :class:`StateSpaceError` when the graph was not kept."""
        if self._packed is None:
            raise StateSpaceError("the graph was not kept: call statespace(..., keep_graph=True)")
        return _decode(*self._packed)

    def edge_list(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(source, target, transition index)`` arrays, one entry per edge."""
        if self._row is None:
            raise StateSpaceError("the graph was not kept: call statespace(..., keep_graph=True)")
        src = np.repeat(np.arange(len(self._row) - 1), np.diff(self._row))
        n = len(src)
        return src, self._dst[:n], self._via[:n]

    def dead_states(self) -> np.ndarray:
        """The numbers of the states with no successor (the deadlocks), in BFS order."""
        if self._row is None:
            raise StateSpaceError("the graph was not kept: call statespace(..., keep_graph=True)")
        dead = np.flatnonzero(np.diff(self._row) == 0)
        return dead[dead < len(self._packed[0])]

    def marking(self, state: int) -> dict[str, int | float]:
        """The marking of ``state`` as ``{place path: tokens}`` (non-zero only; ω as inf)."""
        row = self.markings()[state]
        return {p: (float("inf") if v < 0 else int(v)) for p, v in zip(self.places, row) if v}

    def graph(self):
        """The reachability graph as a networkx ``MultiDiGraph``: nodes are state numbers
        (0 the initial marking) with a ``marking`` attribute, edges carry ``transition``."""
        import networkx as nx

        g = nx.MultiDiGraph(name=self.net)
        marks = self.markings()
        for s, row in enumerate(marks):
            g.add_node(s, marking=_label(self.places, row))
        src, dst, via = self.edge_list()
        g.add_edges_from((int(a), int(b), {"transition": self.transitions[int(t)]})
                         for a, b, t in zip(src, dst, via))
        return g

    def to_dot(self) -> str:
        """The graph in Graphviz DOT (nodes labelled with their non-zero markings)."""
        lines = [f"digraph {json.dumps(self.net)} {{", "  node [shape=box, fontsize=10];"]
        for s, row in enumerate(self.markings()):
            style = ", style=bold" if s == 0 else ""
            lines.append(f"  s{s} [label={json.dumps(_label(self.places, row) or '(empty)')}{style}];")
        src, dst, via = self.edge_list()
        for a, b, t in zip(src, dst, via):
            lines.append(f"  s{a} -> s{b} [label={json.dumps(self.transitions[int(t)])}];")
        lines.append("}")
        return "\n".join(lines) + "\n"

    def graph_json(self) -> dict[str, Any]:
        """The graph as JSON data: ``states`` (markings), ``edges`` (source, target, transition)."""
        marks = self.markings()
        src, dst, via = self.edge_list()
        return {
            **self.to_json(),
            "places": list(self.places),
            "markings": [{p: (None if v < 0 else int(v)) for p, v in zip(self.places, row) if v}
                         for row in marks],
            "graph_edges": [[int(a), int(b), self.transitions[int(t)]]
                            for a, b, t in zip(src, dst, via)],
        }

    def write_graph(self, path: str | os.PathLike[str]) -> str:
        """The graph's text in the format named by ``path``'s suffix (``.dot``, ``.json``,
        ``.graphml``)."""
        suffix = os.path.splitext(str(path))[1].lower()
        if suffix in (".dot", ".gv"):
            return self.to_dot()
        if suffix == ".json":
            return json.dumps(self.graph_json()) + "\n"
        if suffix == ".graphml":
            import io

            import networkx as nx

            buffer = io.BytesIO()
            nx.write_graphml(self.graph(), buffer)
            return buffer.getvalue().decode("utf-8")
        raise StateSpaceError(f"graph file {path}: unknown format {suffix or '(no suffix)'!r}; "
                              "expected .dot, .json or .graphml")


def _word(value: bool | None) -> str:
    return "unknown" if value is None else ("yes" if value else "no")


def _label(places: Sequence[str], row: Sequence[int]) -> str:
    return " ".join(f"{p.rsplit('/', 1)[-1]}={'ω' if v < 0 else int(v)}"
                    if v != 1 else p.rsplit('/', 1)[-1] for p, v in zip(places, row) if v)


# --------------------------------------------------------------------------- exploring


def statespace(
    net_or_flat: Net | FlatNet,
    values: Mapping[str, Any] | None = None,
    params: Mapping[str, Any] | None = None,
    *,
    max_states: int = DEFAULT_MAX_STATES,
    keep_graph: bool = False,
    binder: Any = None,
    mask: Sequence[int] | None = None,
    compiled: bool = True,
) -> StateSpace:
    """Explore the reachability (or, for an unbounded net, coverability) graph of a net.

    Parameters
    ----------
    net_or_flat
        The net (hierarchical or flat).
    values, params
        Input values by key (absent inputs count 0) and param overrides; together they fix
        every guard (:func:`guard_mask`).
    max_states
        Stop after this many states (``complete`` is then false and counts are lower bounds).
    keep_graph
        Keep the markings and edges for :meth:`StateSpace.graph` and the exports.
    mask
        Instead of inputs: one entry per transition, 1 (guard true), 0 (false) or
        :data:`MAYBE` (may fire, but never pre-empts a higher priority number).
    compiled
        Use the numba kernel (default); ``False`` runs the same kernel as plain Python.
    """
    flat = as_flat(net_or_flat)
    if not isinstance(max_states, int) or isinstance(max_states, bool) or not 1 <= max_states < 2**31:
        raise StateSpaceError(f"max_states must be a whole number from 1 to 2**31 - 1, got "
                              f"{max_states!r}")
    t = tables(flat)
    guard = (np.asarray(mask, np.int8) if mask is not None
             else guard_mask(flat, values, params, binder=binder))
    if guard.shape != (len(t.transitions),):
        raise StateSpaceError(f"mask: expected {len(t.transitions)} entries, got {guard.shape}")
    kernel = None
    if compiled:
        try:
            from petri import statespace_jit as kernel
        except ImportError:  # pragma: no cover - numba missing: the same kernel as Python
            compiled = False
    if not compiled:
        from petri.statespace_jit import plain

        kernel = plain()

    known = _structural_bounds(flat, t.places)
    caps = {i: flat.places[p].capacity for i, p in enumerate(t.places)
            if flat.places[p].capacity is not None}
    bits = []
    for i, p in enumerate(t.places):
        bound = known.get(p)
        if i in caps:
            bound = caps[i] if bound is None else min(bound, caps[i])
        need = _DEFAULT_BITS if bound is None else max(1, (bound + 1).bit_length())
        bits.append(max(need, (int(t.initial[i]) + 1).bit_length()))
    unknown = [p for i, p in enumerate(t.places) if p not in known and i not in caps]
    grow_ok = ~t.capped
    while True:
        word, shift, fmask, nwords = _layout(bits)
        with np.errstate(over="ignore"):  # plain Python: uint64 arithmetic wraps on purpose
            result = kernel.explore_kernel(
                t.initial, word, shift, fmask, nwords, t.rule, t.prio, t.order, guard, grow_ok,
                t.consumer_prio, bool(unknown), max_states, _packed_effects(t, word, shift, nwords))
        status, bad, words, row, dst, via, bounds, fired, deadlocks, done, conflict = result
        if status != 2:
            break
        if bits[bad] >= _MAX_BITS:
            raise StateSpaceError(f"place {_path(flat, t.places[bad])!r} holds more than "
                                  f"2**{_MAX_BITS - 1} tokens: the explorer cannot count them")
        bits[bad] = min(_MAX_BITS, bits[bad] * 2)
    space = _result(flat, t, kernel, status, words, row, dst, via, bounds, fired, deadlocks,
                    (word, shift, fmask), keep_graph, compiled, bool(unknown))
    if conflict >= 0:
        layout = (word, shift, fmask)
        space.conflict = _decode(words[conflict:conflict + 1], *layout)[0]
    return space


def _decode(words: np.ndarray, word: np.ndarray, shift: np.ndarray, fmask: np.ndarray) -> np.ndarray:
    """Packed markings back as rows of token counts (ω as -1)."""
    fields = (words[:, word] >> shift.astype(np.uint64)) & fmask
    out = fields.astype(np.int64)
    out[fields == fmask] = -1
    return out


def _packed_effects(t: Tables, word: np.ndarray, shift: np.ndarray, nwords: int) -> np.ndarray:
    """Each transition's effect as words to add to a packed marking (two's complement: a
    field never borrows, since an enabled firing keeps every count within its field)."""
    dword = np.zeros((len(t.effects), nwords), np.uint64)
    for k, change in enumerate(t.effects):
        acc = [0] * nwords
        for p, d in change.items():
            acc[word[p]] += d << int(shift[p])
        dword[k] = [v % (1 << 64) for v in acc]
    return dword


def _path(flat: FlatNet, place: str) -> str:
    return f"{flat.name}/{place}"


def _result(flat, t, kernel, status, words, row, dst, via, bounds, fired, deadlocks, layout,
            keep_graph, compiled, unknown_bounds) -> StateSpace:
    from petri.statespace_jit import OMEGA

    complete = status == 0
    places = tuple(_path(flat, p) for p in t.places)
    omega = [i for i, b in enumerate(bounds) if b == OMEGA]
    bounded: bool | None = not omega if (complete or omega) else (
        None if unknown_bounds else True)
    count = int(len(words))
    n_edges = int(len(dst))
    reversible = None
    if complete and not omega:
        reversible = bool(kernel.reverse_kernel(row, dst, count))
    bound_map = {p: (None if b == OMEGA else int(b)) for p, b in zip(places, bounds)}
    safe = None if bounded is None else (bounded and all(b <= 1 for b in bounds))
    if complete and not omega:
        safe = all(int(b) <= 1 for b in bounds)
    return StateSpace(
        net=flat.name,
        places=places,
        transitions=t.transitions,
        states=None if omega else count,
        edges=None if omega else n_edges,
        deadlocks=int(deadlocks),
        dead_transitions=tuple(p for p, f in zip(t.transitions, fired) if not f),
        bounded=bounded,
        unbounded_places=tuple(places[i] for i in omega),
        bounds=bound_map,
        safe=safe if bounded is not False else False,
        reversible=reversible,
        complete=complete,
        explorer="compiled" if compiled else "python",
        _packed=(words, *layout) if keep_graph else None,
        _row=row if keep_graph else None,
        _dst=dst if keep_graph else None,
        _via=via if keep_graph else None,
    )
