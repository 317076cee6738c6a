"""Flatten a hierarchical net: every substitution transition replaced by its sub-net.

Rules (docs/net-format.md): ports fuse with the places they are bound to, other places and
data places are qualified by the substitution path (``sub_p2/enter``); params form one
namespace (the outer default wins and must lie in every declared range); only the root's
outcome labels count, and the root runs standalone: a token on each ``in`` port, each
unlabelled ``out`` port an outcome named after itself.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from petri.errors import LoadError
from petri.model import (DataPlace, FlatNet, FlatTransition, Net, ParamRange, Place,
                          format_number, frozen_map)

__all__ = ["flatten", "flat_size", "MAX_FLAT_SIZE"]

MAX_FLAT_SIZE = 200_000
"""Most places plus transitions a flattened net may have (sub-nets used twice in each of 30
nested files would make 2**30)."""


def flat_size(net: Net, _memo: dict[int, int] | None = None) -> int:
    """The number of places and transitions of ``net`` once flattened, counted without
    flattening (each distinct sub-net once, times its uses).

    >>> from petri.loader import load
    >>> flat_size(load('''
    ... net: a
    ... places: {p: {}, q: {}}
    ... transitions: [{id: t, in: [p], out: [q]}]
    ... '''))
    3
    """
    memo = {} if _memo is None else _memo
    key = id(net)
    if key not in memo:
        own = len(net.places) + len(net.transitions)
        memo[key] = own + sum(flat_size(s.net, memo) - len(s.bind) for s in net.substitutions)
    return memo[key]


def flatten(net: Net) -> FlatNet:
    """The flat form of ``net``, the one the engine, analysis, rendering and export use.

    Examples
    --------
    >>> from petri.loader import load
    >>> net = load('''
    ... net: solo
    ... ports: {in: [enter], out: [done]}
    ... places: {enter: {}, done: {}}
    ... transitions: [{id: go, in: [enter], out: [done]}]
    ... ''')
    >>> flat = flatten(net)
    >>> flat.transitions[0].path, flat.outcome_places, dict(flat.initial_marking)
    ('solo/go', ('done',), {'enter': 1})
    """
    size = flat_size(net)
    if size > MAX_FLAT_SIZE:
        raise LoadError(f"net {net.name!r} flattens to {size} places and transitions, above the "
                        f"limit of {MAX_FLAT_SIZE} (petri.flatten.MAX_FLAT_SIZE); sub-nets used "
                        "several times multiply", file=net.source)
    builder = _Flattener()
    builder.collect_params(net)
    builder.expand(net, "", {}, net.name, root=True)
    clash = next((d for d in builder.data.values() if d.key in builder.params), None)
    if clash is not None:  # input keys and param names share the run's namespace
        raise LoadError.at(f"data place {clash.name!r} is bound by the key {clash.key!r}, which "
                           "is also a param name; expected distinct names", clash.loc)
    return FlatNet(net.name, frozen_map(builder.places), tuple(builder.transitions),
                   frozen_map(builder.params), frozen_map(builder.data), net.source,
                   frozen_map(builder.ranges), net.choice)


class _Flattener:
    def __init__(self) -> None:
        self.places: dict[str, Place] = {}
        self.transitions: list[FlatTransition] = []
        self.params: dict[str, float] = {}
        self.ranges: dict[str, ParamRange] = {}
        self.data: dict[str, DataPlace] = {}
        self._given_by: dict[str, str] = {}

    def collect_params(self, net: Net) -> None:
        """Outer nets first, so the outer default wins; siblings in order. Ranges intersect:
        the default that wins must lie in every range declared for the param."""
        for k, v in net.params.items():
            if k not in self.params:
                self.params[k] = v
                self._given_by[k] = net.name
            declared = net.param_ranges.get(k)
            if declared is None:
                continue
            if self.params[k] not in declared:
                raise LoadError.at(
                    f"param {k!r}: the default {format_number(self.params[k])} of net "
                    f"{self._given_by[k]!r} is outside the range {declared} declared here; "
                    "expected the nets to agree", declared.loc)
            old = self.ranges.get(k, declared)
            self.ranges[k] = ParamRange(max(old.low, declared.low), min(old.high, declared.high),
                                        old.doc or declared.doc, declared.loc)
        for sub in net.substitutions:
            self.collect_params(sub.net)

    def expand(self, net: Net, qual: str, fused: Mapping[str, str], path: str, root: bool) -> None:
        def q(name: str) -> str:
            return fused.get(name) or qual + name

        for name, p in net.places.items():
            if name in fused:
                continue
            tokens = p.tokens + int(root and name in net.ports_in)  # the standalone-run rule
            outcome = None if not root else name if p.outcome is None and name in net.ports_out \
                else p.outcome
            self.places[q(name)] = Place(q(name), tokens, outcome, p.doc, p.loc, p.capacity)
        for name, d in net.data.items():
            self.data[qual + name] = dataclasses.replace(d, name=qual + name)
        for t in net.transitions:
            names: dict[str, str] = {}
            if t.guard is not None:
                for n in t.guard.names():
                    names[n] = qual + n if n in net.data else n
                for kr in t.guard.keyed_reads():
                    owner = next(d for d in net.data.values() if d.key == kr.key)
                    names[kr.text] = qual + owner.name
            self.transitions.append(FlatTransition(
                f"{path}/{t.id}", _merge(t.inputs, q), _merge(t.outputs, q), t.guard, t.priority,
                t.stage, frozen_map(names), t.loc, _merge(t.inhibit, q, min)))
        for sub in net.substitutions:
            inner = {port: q(target) for port, target in sub.bind.items()}
            self.expand(sub.net, f"{qual}{sub.id}/", inner, f"{path}/{sub.id}", root=False)


def _merge(arcs: Mapping[str, int], q, join=lambda a, b: a + b) -> Mapping[str, int]:
    """Arcs to flat places: two places fused into one add their weights (inhibitor
    thresholds: the smaller one applies)."""
    out: dict[str, int] = {}
    for place, w in arcs.items():
        out[q(place)] = join(out[q(place)], w) if q(place) in out else w
    return frozen_map(out)
