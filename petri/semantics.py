"""The firing rule of place/transition nets, written once (SPEC section 9).

A transition may fire when every token condition of :func:`conditions` holds and its guard
is true; of those, only the lowest priority number fires, the net's ``choice`` deciding
among several (:func:`choose`); firing moves the tokens of :func:`effect`; a run ends at a
dead marking or the step bound (the ends of :class:`petri.engine.RunResult`). The interpreter
(:mod:`petri.engine`) executes these; the generated code prints the same conditions
(:data:`TOKEN_TESTS` is spelled alike in every backend) and hands what it does not decide
(a choice among several, the step bound) to the interpreter.

>>> from petri.model import FlatTransition, Marking
>>> t = FlatTransition("n/t", {"a": 1}, {"b": 2}, None, inhibit={"c": 1})
>>> conditions(t, {"b": 3})
(('a', '>=', 1), ('c', '<', 1), ('b', '<=', 1))
>>> is_enabled(t, Marking({"a": 1})), fire(t, Marking({"a": 1}))
(True, Marking({'b': 2}))
>>> is_enabled(t, Marking({"a": 1, "c": 1}))
False
"""
from __future__ import annotations

import operator
import random
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from typing import TypeVar

from petri.model import FlatNet, FlatTransition, Marking

__all__ = ["CHOICES", "TOKEN_TESTS", "conditions", "effect", "capacities", "is_enabled", "fire",
           "choose"]

CHOICES = ("error", "first", "random")
"""A net's ``choice:`` among several enabled at the lowest priority: a
:class:`~petri.errors.ConflictError`, the first in file order, or one drawn from the seed."""

TOKEN_TESTS: Mapping[str, Callable[[int, int], bool]] = {
    ">=": operator.ge, "<": operator.lt, "<=": operator.le}
"""The tests of token conditions; each is spelled the same in Python, numpy and numba."""

T = TypeVar("T")


def conditions(t: FlatTransition, capacity: Mapping[str, int | None] | None = None
               ) -> tuple[tuple[str, str, int], ...]:
    """The token conditions of ``t`` as ``(place, test, bound)``, all of which must hold.

    Inputs: ``m[p] >= weight``; inhibitor arcs: ``m[p] < n``; a place with capacity ``k``
    that the firing adds ``g > 0`` tokens to: ``m[p] <= k - g``.
    """
    out = [(p, ">=", int(w)) for p, w in t.inputs.items()]
    out += [(p, "<", int(n)) for p, n in t.inhibit.items()]
    for p, cap in (capacity or {}).items():
        gain = t.outputs.get(p, 0) - t.inputs.get(p, 0)
        if cap is not None and gain > 0:
            out.append((p, "<=", int(cap) - gain))
    return tuple(out)


def effect(t: FlatTransition) -> dict[str, int]:
    """The change of each place's tokens when ``t`` fires (zero changes left out)."""
    delta = Counter({p: -int(w) for p, w in t.inputs.items()})
    delta.update({p: int(w) for p, w in t.outputs.items()})
    return {p: d for p, d in delta.items() if d}


def capacities(net: FlatNet) -> dict[str, int]:
    """The places of ``net`` that declare a capacity, with it."""
    return {n: p.capacity for n, p in net.places.items() if p.capacity is not None}


def is_enabled(t: FlatTransition, marking: Mapping[str, int],
               capacity: Mapping[str, int | None] | None = None) -> bool:
    """Whether every token condition of ``t`` holds at ``marking`` (guards aside)."""
    return all(TOKEN_TESTS[test](marking.get(p, 0), bound)
               for p, test, bound in conditions(t, capacity))


def fire(t: FlatTransition, marking: Mapping[str, int],
         capacity: Mapping[str, int | None] | None = None) -> Marking:
    """The marking after ``t`` fires at ``marking`` (which must enable it)."""
    if not is_enabled(t, marking, capacity):
        raise ValueError(f"{t.path!r} is not enabled at {dict(marking)!r}")
    counts = Counter(marking)
    counts.update(effect(t))
    return Marking(counts)


def choose(candidates: Sequence[T], choice: str, rng: random.Random | None) -> T | None:
    """The one of ``candidates`` (enabled, lowest priority, file order) that fires: the only
    one, the first (``first``), one drawn with ``rng.randrange`` (``random``, only among
    several), or ``None`` for a conflict (``error``)."""
    if len(candidates) == 1 or choice == "first":
        return candidates[0]
    if choice == "random":
        return candidates[(rng or random.Random(0)).randrange(len(candidates))]
    return None

