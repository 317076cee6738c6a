"""``check``: static and sampled analysis of a net (findings fail it, warnings do not).

Four looks at one flat net: its **structure** (a bipartite networkx graph: places no token
reaches, transitions without input, data places no guard reads); the **control skeleton**
(guards abstracted, except that a guard-free transition certainly fires before those of a
higher priority number): boundedness (Karp-Miller), dead transitions, dead ends, structural
conflicts; **P-invariants** (:mod:`petri.invariants`); and **sampling** the data space
(:mod:`petri.sampling`): every sample ends in one outcome, every transition is enabled by one.
"""
from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import networkx as nx

from petri._common import as_flat, local_name
from petri.engine import compile as compile_machine
from petri.errors import PetriError
from petri.invariants import InvariantLimit, invariant_text, p_invariants
from petri.model import FlatNet, FlatTransition, Marking, Net
from petri.sampling import Sampler, SamplingResult, conflict_pair, sample_net, short_inputs
from petri.statespace import MAYBE, StateSpace, statespace

__all__ = ["Finding", "Report", "Skeleton", "MAX_MARKINGS", "check", "check_path", "net_graph",
           "structure", "skeleton", "structural_conflicts"]

MAX_MARKINGS = 1_000_000
"""Default bound on the markings the skeleton exploration visits."""


@dataclass(frozen=True)
class Finding:
    """One result of ``check``: ``kind`` (a short tag), ``message``, and ``where`` (a name)."""

    kind: str
    message: str
    where: str | None = None

    def __str__(self) -> str:
        return f"{self.kind}: {self.message}"

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind, "message": self.message, "where": self.where}


@dataclass
class Report:
    """What ``check`` found about one net: ``findings`` (fail), ``warnings``, ``stats``
    (counts, bounds, ``sampling_stopped``), the P-invariant basis, ``load_error``."""

    net: str
    findings: list[Finding] = field(default_factory=list)
    warnings: list[Finding] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)
    invariants: list[dict[str, int]] = field(default_factory=list)
    load_error: str | None = None

    @property
    def ok(self) -> bool:
        """True when the net loaded and nothing was found."""
        return self.load_error is None and not self.findings

    @property
    def exit_status(self) -> int:
        """0: no findings; 1: findings; 2: the net does not load."""
        return 2 if self.load_error is not None else 1 if self.findings else 0

    def to_json(self) -> dict[str, Any]:
        """The report as JSON-ready data."""
        return {"net": self.net, "ok": self.ok, "exit_status": self.exit_status,
                "load_error": self.load_error,
                "findings": [f.to_json() for f in self.findings],
                "warnings": [w.to_json() for w in self.warnings],
                "invariants": self.invariants, "stats": self.stats}

    def lines(self) -> list[str]:
        """A human-readable report, one line per finding or warning, then a summary line."""
        if self.load_error is not None:
            return [f"{self.net}: does not load: {self.load_error}"]
        out = [f"finding {f}" for f in self.findings] + [f"warning {w}" for w in self.warnings]
        out += ["invariant " + invariant_text(inv, self.stats.get("initial"))
                for inv in self.invariants]
        s = self.stats
        if s.get("sampling_stopped"):
            out.append(f"note {s['sampling_stopped']}")
        return out + [
            f"{self.net}: {len(self.findings)} finding(s), {len(self.warnings)} warning(s); "
            f"{s.get('places', 0)} places, {s.get('transitions', 0)} transitions, "
            f"{s.get('markings', 0)} markings, {s.get('samples', 0)} samples"]

    def format(self) -> str:
        return "\n".join(self.lines())

    def dumps(self) -> str:
        return json.dumps(self.to_json(), indent=2)


# --------------------------------------------------------------------------- structure


def net_graph(flat: FlatNet) -> nx.DiGraph:
    """The net as a bipartite DiGraph: nodes ``("p", place)``, ``("t", path)``, ``("d", data)``,
    arcs with their ``weight``, read arcs (data place -> a guard reading it) ``read=True``.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...                (FlatTransition("n/t", {"a": 1}, {"b": 2}, None),), {}, {})
    >>> sorted(net_graph(flat).edges(data="weight"))
    [(('p', 'a'), ('t', 'n/t'), 1), (('t', 'n/t'), ('p', 'b'), 2)]
    """
    g = nx.DiGraph(name=flat.name)
    for name, place in flat.places.items():
        g.add_node(("p", name), bipartite=0, tokens=place.tokens, outcome=place.outcome)
    for name in flat.data:
        g.add_node(("d", name), bipartite=0, data=True)
    for t in flat.transitions:
        g.add_node(("t", t.path), bipartite=1, priority=t.priority)
        for p, w in t.inputs.items():
            g.add_edge(("p", p), ("t", t.path), weight=w)
        for p, w in t.outputs.items():
            g.add_edge(("t", t.path), ("p", p), weight=w)
        for d in set(t.names.values()) & set(flat.data):
            g.add_edge(("d", d), ("t", t.path), weight=0, read=True)
    return g


def structure(flat: FlatNet) -> tuple[list[Finding], list[Finding]]:
    """Structural findings and warnings of ``flat`` (no firing involved)."""
    g = net_graph(flat)
    control = g.subgraph(n for n in g if n[0] != "d")
    marked = [("p", n) for n, p in flat.places.items() if p.tokens]
    reached = set(marked).union(*(nx.descendants(control, node) for node in marked))
    findings = [] if marked else [Finding(
        "no-initial-marking",
        "no place holds a token initially: nothing can fire (expected tokens on a start place)")]
    findings += [Finding("unreachable-place", f"place {name!r} is not reachable from the "
                         "initially marked places by any path of arcs", name)
                 for name in flat.places if marked and ("p", name) not in reached]
    findings += [Finding("source-transition", f"transition {t.path!r} has no input place: it "
                         "is always enabled and makes the net unbounded", t.path)
                 for t in flat.transitions if not t.inputs]
    read = {d for t in flat.transitions for d in t.names.values()}
    warnings = [Finding("unread-data", f"data place {name!r} is read by no guard", name)
                for name in flat.data if name not in read]
    return findings, warnings


def structural_conflicts(flat: FlatNet) -> list[tuple[FlatTransition, FlatTransition, str]]:
    """Pairs of transitions of equal priority that share an input place (with that place).

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> ts = (FlatTransition("n/a", {"p": 1}, {}, None), FlatTransition("n/b", {"p": 1}, {}, None),
    ...       FlatTransition("n/c", {"p": 1}, {}, None, priority=1))
    >>> [(a.path, b.path, p) for a, b, p in structural_conflicts(FlatNet("n", {}, ts, {}, {}))]
    [('n/a', 'n/b', 'p')]
    """
    ts = flat.transitions
    consumers: dict[tuple[str, int], list[int]] = {}
    for k, t in enumerate(ts):
        for p in t.inputs:
            consumers.setdefault((p, t.priority), []).append(k)
    return [(a, ts[j], next(p for p in a.inputs if p in ts[j].inputs))
            for k, a in enumerate(ts)  # only transitions that share a place are compared
            for j in sorted({j for p in a.inputs for j in consumers[(p, a.priority)] if j > k})]


# --------------------------------------------------------------------------- skeleton


@dataclass
class Skeleton:
    """The reachability graph of the control skeleton (:func:`skeleton`): ``space`` the explored
    :class:`~petri.statespace.StateSpace`, ``unbounded`` the places with ω, else ``None``."""

    space: StateSpace
    flat: FlatNet
    complete: bool
    unbounded: tuple[str, ...] | None = None

    @property
    def initial(self) -> Marking:
        return self.flat.initial_marking

    @property
    def graph(self) -> nx.MultiDiGraph:
        """:meth:`StateSpace.graph` with :class:`~petri.model.Marking` nodes."""
        return nx.relabel_nodes(self.space.graph(), dict(enumerate(self._markings())))

    def fired(self) -> set[str]:
        return set(self.space.transitions) - set(self.space.dead_transitions)

    def terminal(self) -> list[Marking]:
        """The dead markings (nothing may fire)."""
        return self._markings(self.space.dead_states())

    def _markings(self, states: Any = None) -> list[Marking]:
        rows = self.space.markings()
        return [Marking({p: int(v) for p, v in zip(self.flat.places, rows[s]) if v > 0})
                for s in (range(len(rows)) if states is None else states)]

    def bounds(self) -> dict[str, int]:
        return {p: b for p, b in zip(self.flat.places, self.space.bounds.values()) if b}


def skeleton(flat: FlatNet, *, max_markings: int = MAX_MARKINGS) -> Skeleton:
    """Explore the control skeleton (guards abstracted: any transition with enough tokens may
    fire, but a guard-free one pre-empts higher priority numbers; :data:`MAYBE` guards), up
    to ``max_markings`` markings.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> loop = FlatNet("n", {"a": Place("a", 1)},
    ...                (FlatTransition("n/grow", {"a": 1}, {"a": 2}, None),), {}, {})
    >>> sk = skeleton(loop)
    >>> sk.unbounded, sk.complete
    (('a',), True)
    """
    mask = [1 if t.guard is None else MAYBE for t in flat.transitions]
    space = statespace(flat, mask=mask, max_states=max_markings, keep_graph=True)
    grown = tuple(local_name(flat, p) for p in space.unbounded_places) or None
    return Skeleton(space, flat, space.complete, grown)


def _skeleton_findings(flat: FlatNet, sk: Skeleton, max_markings: int) -> tuple[list[Finding], list[Finding]]:
    """Findings and warnings of the skeleton (for a net without outcome places a dead marking
    is a normal end, and growth without bound a warning)."""
    out: list[Finding] = []
    outcomes = set(flat.outcome_places)
    if sk.unbounded is not None or not sk.complete:
        item = (Finding("unbounded", f"the skeleton is unbounded: place(s) "
                        f"{', '.join(sk.unbounded)} grow without bound (a Karp-Miller ω marking)",
                        sk.unbounded[0]) if sk.unbounded is not None else
                Finding("state-space", f"the skeleton has more than {max_markings} reachable "
                        "markings: exploration stopped, boundedness and dead ends not decided"))
        return ([item], []) if outcomes else ([], [item])
    if outcomes:
        for m in sk.terminal():
            marked = [p for p in m if p in outcomes]
            if not marked:
                out.append(Finding("dead-end",
                                   f"the skeleton can stop in {m.to_dict() or '{}'} with no token "
                                   "on an outcome place (expected every run to end in an outcome)",
                                   next(iter(m), None)))
            elif len(marked) > 1:
                out.append(Finding("several-outcomes",
                                   f"the skeleton can end with tokens on several outcome places: "
                                   f"{', '.join(marked)}", marked[0]))
    fired = sk.fired()
    out += [Finding("dead-transition", f"transition {t.path!r} can never fire, even with every "
                    "guard true (not enough tokens, or a guard-free transition of lower priority "
                    "number always fires first)", t.path)
            for t in flat.transitions if t.path not in fired]
    return out, []


# --------------------------------------------------------------------------- check


def check(
    net_or_flat: Net | FlatNet,
    *,
    sampler: Sampler | None = None,
    samples: int = 1000,
    seed: int = 0,
    params: Mapping[str, float] | None = None,
    max_markings: int = MAX_MARKINGS,
    binder: Any = None,
) -> Report:
    """Analyse a net: structure, control skeleton, P-invariants, and sampled runs.

    Parameters
    ----------
    net_or_flat
        The net (hierarchical, as loaded) or its flat form.
    sampler
        ``sampler(rng) -> {input key: value}``; default: uniform over each data place's
        declared range ([0, 1] where none). Its ``edge_cases`` (value mappings), if any, run
        first (the default's: all low, all high, all mid).
    samples
        How many random samples to run (0: no sampling).
    seed
        Seed of the random generator handed to ``sampler``.
    params
        Param overrides for the sampled runs.
    max_markings
        Bound on the skeleton exploration.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b", outcome="done")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 1}, None),), {}, {})
    >>> report = check(flat, samples=0)
    >>> report.ok, report.exit_status, report.invariants
    (True, 0, [{'a': 1, 'b': 1}])
    """
    flat = as_flat(net_or_flat)
    findings, warnings = structure(flat)
    generic = not flat.outcome_places
    if generic:  # any P/T net: a source transition is a design choice, not a fault
        warnings += [f for f in findings if f.kind == "source-transition"]
        findings = [f for f in findings if f.kind != "source-transition"]
    sk = skeleton(flat, max_markings=max_markings)
    sk_findings, sk_warnings = _skeleton_findings(flat, sk, max_markings)
    report = Report(flat.name, findings + sk_findings, warnings + sk_warnings)
    try:
        report.invariants = p_invariants(flat)
    except InvariantLimit as exc:
        report.warnings.append(Finding("invariants", str(exc)))
    report.stats.update(
        places=len(flat.places), transitions=len(flat.transitions), data_places=len(flat.data),
        markings=sk.space.states if sk.space.states is not None else len(sk.space.markings()),
        skeleton_complete=sk.complete,
        bounds=sk.bounds() if sk.complete and sk.unbounded is None else None,
        samples=0, sampling_stopped=None,
        initial={p: pl.tokens for p, pl in flat.places.items() if pl.tokens})

    choice = flat.choice
    conflicts = structural_conflicts(flat) if choice == "error" else []
    sampled: SamplingResult | None = None
    exact = generic and all(t.guard is None for t in flat.transitions)
    if exact and sk.complete:  # no guards: the skeleton is the state space, nothing to sample
        sampled = SamplingResult(count=1, enabled=dict.fromkeys(sk.fired(), 1))
        if sk.space.conflict is not None and choice == "error":
            pair = conflict_pair(compile_machine(flat, binder=binder), sk.space.conflict)
            sampled.conflicts[frozenset(pair)] = {}
    elif samples > 0 or sampler is not None:
        sampled = sample_net(net_or_flat, sampler=sampler, samples=samples, seed=seed,
                             params=params, binder=binder)
        report.stats["samples"] = sampled.count
        report.stats["sampling_stopped"] = sampled.stopped
        report.findings += sampled.findings
        never = [t.path for t in flat.transitions
                 if t.path not in sampled.enabled and t.path in sk.fired()]
        if never and sampled.count and sampled.stopped is None:
            report.findings.append(Finding(
                "never-enabled",
                f"{len(never)} transition(s) enabled by none of {sampled.count} samples: "
                + ", ".join(never), never[0]))
    reported: set[frozenset[str]] = set(sampled.conflicts) if sampled is not None else set()
    order = {t.path: k for k, t in enumerate(flat.transitions)}
    for pair, values in sampled.conflicts.items() if sampled is not None else ():
        a, b = sorted(pair, key=order.__getitem__)
        where = f"a sample (inputs {short_inputs(values)})" if values else "a reachable marking"
        report.findings.append(Finding(
            "conflict",
            f"transitions {a!r} and {b!r} are both enabled at the lowest priority in "
            f"{where}; expected one (give them different priorities or exclusive guards, "
            "or set choice: first or random)", a))
    unseen: dict[tuple[str, int], list[str]] = {}
    for a, b, place in conflicts:
        pair = frozenset((a.path, b.path))
        if pair in reported:
            continue
        if sampled is not None and pair in sampled.together:
            reported.add(pair)
            report.findings.append(Finding(
                "conflict",
                f"transitions {a.path!r} and {b.path!r} share input place {place!r} at equal "
                f"priority {a.priority}; a sample enabled both at once "
                f"(inputs {short_inputs(sampled.together[pair])})", a.path))
        else:
            group = unseen.setdefault((place, a.priority), [])
            group += [p for p in (a.path, b.path) if p not in group]
    for (place, priority), paths in unseen.items():
        note = "no sample enabled two of them at once" if sampled is not None else "not sampled"
        report.warnings.append(Finding(
            "structural-conflict",
            f"{len(paths)} transitions share input place {place!r} at equal priority {priority} "
            f"({note}; their guards must exclude each other): {', '.join(paths)}", place))
    return report


def check_path(path: str | os.PathLike[str], *, binder: Any = None, **options: Any) -> Report:
    """Load the net at ``path`` and :func:`check` it; a net that does not load gives exit status 2."""
    from petri.loader import load

    try:
        net = load(path, binder=binder)
    except PetriError as exc:
        return Report(str(path), load_error=str(exc))
    return check(net, binder=binder, **options)
