"""The state space of a net for given inputs: reachability graph, coverability, properties.

For fixed inputs and params every guard is a constant, so the net is a P/T net with
priorities: in a marking the enabled transitions of the lowest priority number fire, each
giving one edge (every choice is explored, whatever ``choice:`` says). :func:`statespace`
explores it breadth first with the kernel of :mod:`petri.statespace_jit` and, where the
P-invariants and capacities leave a bound unknown, Karp-Miller acceleration (ω markings), so
an unbounded net ends with its unbounded places named (SPEC section 9).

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

__all__ = ["StateSpace", "StateSpaceError", "DEFAULT_MAX_STATES", "MAYBE", "rule",
           "guard_mask", "statespace"]


class _Numpy:
    """numpy on first use: ``import petri`` binds :func:`statespace` and stays cheap."""

    def __getattr__(self, name: str) -> Any:
        import numpy

        return getattr(numpy, name)


np: Any = _Numpy()

DEFAULT_MAX_STATES = 10_000_000
"""Default bound on the states one exploration stores."""

MAYBE = 2
"""A guard mask entry meaning "may be true or false" (the control skeleton of ``check``)."""

_OMEGA = 1 << 62  # petri.statespace_jit.OMEGA, without importing numba
_MAX_BITS = 62
_RANGES = {">=": lambda b: (b, _OMEGA), "<": lambda b: (0, b - 1), "<=": lambda b: (0, b)}
"""Each token test of :data:`petri.semantics.TOKEN_TESTS` as the range ``(low, high)`` it allows."""


class StateSpaceError(PetriError, ValueError):
    """A state space that cannot be computed (a net the explorer cannot represent)."""


def rule(flat: FlatNet) -> tuple[Any, ...]:
    """The firing rule (:func:`petri.semantics.conditions` and :func:`~petri.semantics.effect`)
    as the explorer's arrays ``cond, cstart, eff, estart, prio, order, grow_ok, consumer_prio``:
    transition ``k``'s token conditions ``cond[cstart[k]:cstart[k + 1]]`` (``place, low,
    high``), its effect likewise (``place, change``); ``order`` by (priority, file order); per
    place ``grow_ok`` (no upper test) and the lowest priority number of a consumer.

    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> cond, _, eff, _, _, _, grow_ok, _ = rule(FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...     (FlatTransition("n/t", {"a": 1}, {"b": 2}, None, inhibit={"b": 3}),), {}, {}))
    >>> cond.tolist(), eff.tolist(), grow_ok.tolist()
    ([[0, 1, 4611686018427387904], [1, 0, 2]], [[0, -1], [1, 2]], [True, False])
    """
    from petri.semantics import capacities, conditions, effect

    index = {p: i for i, p in enumerate(flat.places)}
    caps = capacities(flat)
    cond, eff, cstart, estart = [], [], [0], [0]
    grow_ok = np.array([p not in caps for p in flat.places], np.bool_)
    consumer = np.full(len(index), _OMEGA, np.int64)
    for t in flat.transitions:
        for p, test, bound in conditions(t, caps):
            if test not in _RANGES:
                raise StateSpaceError(f"transition {t.path!r}: token test {test!r} is not one "
                                      f"the explorer knows ({', '.join(_RANGES)})")
            cond.append((index[p], *_RANGES[test](int(bound))))
            grow_ok[index[p]] &= test == ">="
        eff += [(index[p], d) for p, d in effect(t).items()]
        cstart.append(len(cond))
        estart.append(len(eff))
        for p in t.inputs:
            consumer[index[p]] = min(consumer[index[p]], t.priority)
    ts = flat.transitions
    return (np.array(cond, np.int64).reshape(-1, 3), np.array(cstart, np.int64),
            np.array(eff, np.int64).reshape(-1, 2), np.array(estart, np.int64),
            np.array([t.priority for t in ts], np.int64),
            np.array(sorted(range(len(ts)), key=lambda k: (ts[k].priority, k)), np.int64),
            grow_ok, consumer)


def guard_mask(net_or_flat: Net | FlatNet, values: Mapping[str, Any] | None = None,
               params: Mapping[str, Any] | None = None, *, binder: Any = None) -> np.ndarray:
    """Each transition's guard (:meth:`petri.engine.Machine.guard_values`; inputs left out 0)."""
    from petri.engine import compile as compile_machine

    machine = compile_machine(as_flat(net_or_flat), binder=binder)
    given = dict(values or {})
    unknown = [k for k in given if k not in machine.inputs]
    if unknown:
        raise InputError(f"unknown input {unknown[0]!r} for net {machine.net.name!r}; "
                         f"expected one of: {', '.join(machine.inputs) or 'none (it reads no input)'}")
    env = {k: given.get(k, 0.0) for k in machine.inputs}
    return np.array(machine.guard_values(env, params), np.int8)


def _structural_bounds(flat: FlatNet) -> dict[str, int]:
    """The capacities, and the bounds P-invariants prove (``y·M0 // y_p`` on their supports)."""
    from petri.invariants import InvariantLimit, p_invariants
    from petri.semantics import capacities

    m0 = {p: place.tokens for p, place in flat.places.items()}
    out = capacities(flat)
    try:
        invariants = p_invariants(flat)
    except InvariantLimit:  # too large: a net no transition of which adds tokens keeps them
        if all(sum(t.outputs.values()) <= sum(t.inputs.values()) for t in flat.transitions):
            return {p: min(out.get(p, sum(m0.values())), sum(m0.values())) for p in m0}
        return out
    for y in invariants:
        total = sum(w * m0[p] for p, w in y.items())
        for p, w in y.items():
            out[p] = min(out.get(p, total // w), total // w)
    return out


def _layout(bits: Sequence[int]) -> tuple[Any, Any, Any, int]:
    """Fields of ``bits[p]`` bits packed into 64-bit words (no field straddles two)."""
    word, shift = np.zeros(len(bits), np.int64), np.zeros(len(bits), np.int64)
    w, used = 0, 0
    for p, b in enumerate(bits):
        if used + b > 64:
            w, used = w + 1, 0
        word[p], shift[p] = w, used
        used += b
    return word, shift, np.array([(1 << b) - 1 for b in bits], np.uint64), w + 1


def _decode(words: Any, layout: tuple[Any, ...], p: Any = slice(None)) -> Any:
    """Packed markings back as token counts (ω as -1), of the places ``p``."""
    word, shift, fmask, _ = layout
    fields = (words[:, word[p]] >> shift[p].astype(np.uint64)) & fmask[p]
    return np.where(fields == fmask[p], -1, fields.astype(np.int64))


@dataclass
class StateSpace:
    """The explored state space (:func:`statespace`); counts are lower bounds unless
    ``complete``. An unbounded net has ``bounded`` false, its ω places in ``unbounded_places``
    and ``states``/``edges`` ``None``. Names are paths (``net/place``); ``conflict`` is the
    marking (:attr:`places` order) of the first state where several transitions may fire."""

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
    conflict: Any = None
    _graph: Any = field(default=None, repr=False)  # (states, layout, row, dst, via)

    def to_json(self) -> dict[str, Any]:
        """The keys of SPEC section 9 (``unbounded_places`` only for an unbounded net)."""
        out = {"states": self.states, "edges": self.edges, "deadlocks": self.deadlocks,
               "dead_transitions": list(self.dead_transitions), "bounded": self.bounded,
               "bounds": self.bounds, "safe": self.safe, "reversible": self.reversible,
               "complete": self.complete}
        if self.bounded is False:
            out["unbounded_places"] = list(self.unbounded_places)
        return out

    # -- the graph (keep_graph=True) -------------------------------------------

    def _kept(self) -> tuple[Any, ...]:
        if self._graph is None:
            raise StateSpaceError("the graph was not kept: call statespace(..., keep_graph=True)")
        return self._graph

    def markings(self) -> Any:
        """Every state's marking, a row per state in BFS order (columns :attr:`places`, ω -1)."""
        words, layout, *_ = self._kept()
        return _decode(words, layout)

    def edge_list(self) -> tuple[Any, Any, Any]:
        """``(source, target, transition index)`` arrays, one entry per edge."""
        _, _, row, dst, via = self._kept()
        src = np.repeat(np.arange(len(row) - 1), np.diff(row))
        return src, dst[:len(src)], via[:len(src)]

    def dead_states(self) -> Any:
        """The numbers of the states with no successor (the deadlocks), in BFS order."""
        return np.flatnonzero(np.diff(self._kept()[2]) == 0)

    def graph(self):
        """The graph as a networkx ``MultiDiGraph``: state numbers (0 the initial marking) with
        a ``marking`` label, edges with their ``transition``."""
        import networkx as nx

        g = nx.MultiDiGraph(name=self.net)
        g.add_nodes_from((s, {"marking": _label(self.places, row)})
                         for s, row in enumerate(self.markings()))
        g.add_edges_from((int(a), int(b), {"transition": self.transitions[t]})
                         for a, b, t in zip(*self.edge_list()))
        return g

    def to_dot(self) -> str:
        """The graph in Graphviz DOT (nodes labelled with their non-zero markings)."""
        lines = [f"digraph {json.dumps(self.net)} {{", "  node [shape=box, fontsize=10];"]
        lines += [f"  s{s} [label={json.dumps(_label(self.places, row) or '(empty)')}"
                  f"{', style=bold' if s == 0 else ''}];" for s, row in enumerate(self.markings())]
        lines += [f"  s{a} -> s{b} [label={json.dumps(self.transitions[t])}];"
                  for a, b, t in zip(*self.edge_list())]
        return "\n".join([*lines, "}"]) + "\n"

    def graph_json(self) -> dict[str, Any]:
        """:meth:`to_json` with ``places``, ``markings`` and ``graph_edges`` (source, target,
        transition)."""
        return {**self.to_json(), "places": list(self.places),
                "markings": [{p: (None if v < 0 else int(v)) for p, v in zip(self.places, row) if v}
                             for row in self.markings()],
                "graph_edges": [[int(a), int(b), self.transitions[t]]
                                for a, b, t in zip(*self.edge_list())]}

    def write_graph(self, path: str | os.PathLike[str]) -> str:
        """The graph's text in the format of ``path``'s suffix (``.dot``, ``.json``, ``.graphml``)."""
        suffix = os.path.splitext(str(path))[1].lower()
        if suffix in (".dot", ".gv"):
            return self.to_dot()
        if suffix == ".json":
            return json.dumps(self.graph_json()) + "\n"
        if suffix == ".graphml":
            import networkx as nx

            return "\n".join(nx.generate_graphml(self.graph())) + "\n"
        raise StateSpaceError(f"graph file {path}: unknown format {suffix or '(no suffix)'!r}; "
                              "expected .dot, .json or .graphml")


def _label(places: Sequence[str], row: Sequence[int]) -> str:
    return " ".join(f"{p.rsplit('/', 1)[-1]}={'ω' if v < 0 else int(v)}"
                    if v != 1 else p.rsplit('/', 1)[-1] for p, v in zip(places, row) if v)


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
    """Explore the reachability (for an unbounded net, coverability) graph of a net.

    ``values`` (absent inputs count 0) and ``params`` fix every guard (:func:`guard_mask`), or
    ``mask`` gives each: 1, 0 or :data:`MAYBE` (may fire, pre-empting no higher priority
    number). The search stops after ``max_states`` states; ``keep_graph`` keeps the graph for
    :meth:`StateSpace.graph` and the exports; ``compiled=False`` runs the kernel as Python.
    """
    from petri import statespace_jit as jit

    flat = as_flat(net_or_flat)
    if not isinstance(max_states, int) or isinstance(max_states, bool) or not 1 <= max_states < 2**31:
        raise StateSpaceError(f"max_states must be a whole number from 1 to 2**31 - 1, got "
                              f"{max_states!r}")
    places, tables = tuple(flat.places), rule(flat)
    guard = (np.asarray(mask, np.int8) if mask is not None
             else guard_mask(flat, values, params, binder=binder))
    if guard.shape != (len(flat.transitions),):
        raise StateSpaceError(f"mask: expected {len(flat.transitions)} entries, got {guard.shape}")
    kernel = jit if compiled else jit.plain()
    m0 = np.array([flat.places[p].tokens for p in places], np.int64)
    known = _structural_bounds(flat)
    bits = [max(8 if p not in known else (known[p] + 1).bit_length(), (int(t) + 1).bit_length())
            for p, t in zip(places, m0)]
    accelerate = len(known) < len(places)
    while True:
        layout = _layout(bits)
        with np.errstate(over="ignore"), jit.without_scipy():  # plain: uint64 wraps on purpose
            status, bad, words, row, dst, via = kernel.explore(
                m0, *layout, guard, accelerate, max_states, *tables)
        if status != jit.OVERFLOW:
            break
        if bits[bad] >= _MAX_BITS:
            raise StateSpaceError(f"place {flat.name + '/' + places[bad]!r} holds more than "
                                  f"2**{_MAX_BITS - 1} tokens: the explorer cannot count them")
        bits[bad] = min(_MAX_BITS, bits[bad] * 2)
    complete, paths = status == jit.COMPLETE, tuple(f"{flat.name}/{p}" for p in places)
    columns = (_decode(words, layout, p) for p in range(len(places)))  # one at a time: memory
    bounds = [None if (c < 0).any() else int(c.max(initial=0)) for c in columns]
    omega = [p for p, b in zip(paths, bounds) if b is None]
    fired = np.bincount(via, minlength=len(flat.transitions)) > 0
    out_degree = np.diff(row)
    first_conflict = np.flatnonzero(out_degree > 1)[:1]
    bounded = not omega if (complete or omega) else (None if accelerate else True)
    return StateSpace(
        net=flat.name, places=paths, transitions=tuple(t.path for t in flat.transitions),
        states=None if omega else len(words), edges=None if omega else len(dst),
        deadlocks=int(np.count_nonzero(out_degree == 0)),
        dead_transitions=tuple(t.path for t, f in zip(flat.transitions, fired) if not f),
        bounded=bounded, unbounded_places=tuple(omega), bounds=dict(zip(paths, bounds)),
        safe=None if bounded is None else bool(bounded and all(b <= 1 for b in bounds)),
        reversible=bool(kernel.reaches_start(row, dst, len(words))) if complete and not omega
        else None,
        complete=complete,
        conflict=_decode(words[first_conflict], layout)[0] if len(first_conflict) else None,
        _graph=(words, layout, row, dst, via) if keep_graph else None)
