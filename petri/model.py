"""The net model: immutable value objects for places, transitions, sub-nets and whole nets.

A :class:`Net` is what the loader builds from one YAML file (hierarchical: substitution
transitions hold their sub-nets). :func:`petri.flatten.flatten` turns it into a
:class:`FlatNet`, the one form the interpreter, the batch evaluator, the analysis, the
renderer and the PNML exporter work on. Nothing here knows about DSmT: a data place reads a
named value that the caller binds (the key may be a keyed read such as ``m(Sp&Pa)``, which
only the caller's binder understands).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from petri.guards import Guard

__all__ = [
    "Location",
    "ParamRange",
    "Place",
    "DataPlace",
    "Transition",
    "Substitution",
    "Net",
    "FlatTransition",
    "FlatNet",
    "Marking",
    "frozen_map",
]


def frozen_map(items: Mapping[str, Any] | None = None) -> Mapping[str, Any]:
    """A read-only mapping (insertion order kept)."""
    return MappingProxyType(dict(items or {}))


@dataclass(frozen=True)
class Location:
    """Where something was written: ``file:line:col`` (1-based)."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class Place:
    """A control place: initial ``tokens``, for an end state an ``outcome`` label, and an
    optional ``capacity`` (a firing that would leave more tokens is not enabled)."""

    name: str
    tokens: int = 0
    outcome: str | None = None
    doc: str = ""
    loc: Location | None = field(default=None, compare=False, repr=False)
    capacity: int | None = None


@dataclass(frozen=True)
class DataPlace:
    """A read-only place holding a value the caller binds.

    ``read`` is the text written in the YAML (``m(Sp&Pa)``), or ``None`` when the place is
    bound by its own name; ``key`` is the input name the caller supplies a value under (the
    binder's canonical spelling of ``read``, or the place's name). ``low``/``high`` are the
    declared range of its values (``reads: {temp: {read: null, min: 10, max: 35}}``), or
    ``None`` when not declared (the sampler of ``check`` then uses [0, 1]).
    """

    name: str
    read: str | None
    key: str
    loc: Location | None = field(default=None, compare=False, repr=False)
    low: float | None = None
    high: float | None = None


@dataclass(frozen=True)
class Transition:
    """A transition: weighted input and output arcs, an optional guard, a priority.

    Lower ``priority`` fires first when several are enabled (default 0). ``stage`` labels a
    deciding transition (the application reports the stage of the last labelled one fired).
    ``inhibit`` maps a place to ``n``: the transition is enabled only while the place holds
    fewer than ``n`` tokens (``inhibit: [p]`` means n = 1: ``p`` empty).
    """

    id: str
    inputs: Mapping[str, int]
    outputs: Mapping[str, int]
    guard: "Guard | None" = None
    priority: int = 0
    stage: str | None = None
    doc: str = ""
    loc: Location | None = field(default=None, compare=False, repr=False)
    inhibit: Mapping[str, int] = field(default_factory=frozen_map)


@dataclass(frozen=True)
class Substitution:
    """A substitution transition (CPN Tools' sense): it stands for the sub-net ``net``.

    ``bind`` maps each port place of the sub-net to a place of the enclosing net; the two
    are fused when the net is flattened.
    """

    id: str
    net: "Net"
    bind: Mapping[str, str]
    doc: str = ""
    loc: Location | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class ParamRange:
    """The valid values of a param: ``low <= value <= high`` (``-inf``/``inf`` when open).

    Declared in a net's YAML as ``name: {default: .., min: .., max: .., doc: ..}``.

    >>> r = ParamRange(0.0, 0.01)
    >>> 0.005 in r, -1.0 in r, str(r)
    (True, False, '[0, 0.01]')
    """

    low: float = -math.inf
    high: float = math.inf
    doc: str = ""
    loc: Location | None = field(default=None, compare=False, repr=False)

    def __contains__(self, value: float) -> bool:
        return self.low <= value <= self.high

    def __str__(self) -> str:
        return f"[{format_number(self.low)}, {format_number(self.high)}]"


def format_number(value: float) -> str:
    """A param value as written in messages: ``0.01``, ``-1``, ``1e-12``, ``inf``."""
    return format(float(value), ".15g")


@dataclass(frozen=True)
class Net:
    """One YAML net, with its sub-nets resolved (hierarchical form)."""

    name: str
    places: Mapping[str, Place]
    transitions: tuple[Transition, ...]
    params: Mapping[str, float] = field(default_factory=frozen_map)
    data: Mapping[str, DataPlace] = field(default_factory=frozen_map)
    substitutions: tuple[Substitution, ...] = ()
    ports_in: tuple[str, ...] = ()
    ports_out: tuple[str, ...] = ()
    doc: str = ""
    source: str | None = field(default=None, compare=False)
    param_ranges: Mapping[str, ParamRange] = field(default_factory=frozen_map)
    """The params written in the long form ``{default, min, max, doc}``, by name."""
    choice: str = "error"
    """What several enabled transitions of the lowest priority do: ``error``, ``first`` (file
    order) or ``random`` (uniform, seeded); see :data:`petri.semantics.CHOICES`."""


@dataclass(frozen=True)
class FlatTransition:
    """A transition of the flattened net.

    ``path`` is the net path used in traces (``decision/sub_p2/SpPa_to_Sp``); input and
    output places are flat place names; the guard's names are resolved to flat data-place
    names and params.
    """

    path: str
    inputs: Mapping[str, int]
    outputs: Mapping[str, int]
    guard: "Guard | None"
    priority: int = 0
    stage: str | None = None
    names: Mapping[str, str] = field(default_factory=frozen_map)  # guard name -> flat data/param name
    loc: Location | None = field(default=None, compare=False, repr=False)
    inhibit: Mapping[str, int] = field(default_factory=frozen_map)
    """Flat place -> n: enabled only while the place holds fewer than n tokens."""


@dataclass(frozen=True)
class FlatNet:
    """A net with every substitution transition replaced by its sub-net's contents.

    Place names of sub-nets are qualified by the substitution path (``sub_p2/enter``), except
    port places, which are fused into the enclosing net's places. Params form one namespace.
    """

    name: str
    places: Mapping[str, Place]
    transitions: tuple[FlatTransition, ...]
    params: Mapping[str, float]
    data: Mapping[str, DataPlace]
    source: str | None = field(default=None, compare=False)
    param_ranges: Mapping[str, ParamRange] = field(default_factory=frozen_map)
    """Each param some net of the hierarchy writes in the long form: the intersection of
    the ranges they declare."""
    choice: str = "error"
    """The root net's ``choice:`` (``error``, ``first`` or ``random``)."""

    @property
    def outcome_places(self) -> tuple[str, ...]:
        """Names of the places that carry an outcome label."""
        return tuple(n for n, p in self.places.items() if p.outcome is not None)

    @property
    def initial_marking(self) -> "Marking":
        return Marking({n: p.tokens for n, p in self.places.items()})


class Marking(Mapping[str, int]):
    """An immutable, canonical marking: place name -> token count, zero counts dropped.

    Two markings with the same non-zero counts are equal and hash alike.

    >>> Marking({"a": 1, "b": 0}) == Marking({"a": 1})
    True
    >>> dict(Marking({"a": 2}))
    {'a': 2}
    """

    __slots__ = ("_items", "_hash")

    def __init__(self, counts: Mapping[str, int] | None = None) -> None:
        items = {k: int(v) for k, v in (counts or {}).items() if v}
        for k, v in items.items():
            if v < 0:
                raise ValueError(f"negative token count {v} on place {k!r}")
        self._items = dict(sorted(items.items()))
        self._hash = hash(tuple(self._items.items()))

    def __getitem__(self, key: str) -> int:
        return self._items.get(key, 0) if isinstance(key, str) else self._items[key]

    def __contains__(self, key: object) -> bool:
        return key in self._items

    def __iter__(self):
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Marking):
            return self._items == other._items
        return NotImplemented

    def __repr__(self) -> str:
        return f"Marking({self._items!r})"

    def to_dict(self) -> dict[str, int]:
        return dict(self._items)
