"""The net model: immutable value objects for places, transitions, sub-nets and whole nets.

The loader builds a hierarchical :class:`Net` per YAML file; :func:`petri.flatten.flatten`
turns it into the :class:`FlatNet` every tool works on. A data place reads a value the caller
binds (a keyed read such as ``m(Sp&Pa)`` means something only to the caller's binder).
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from petri.guards import Guard

__all__ = ["Location", "ParamRange", "Place", "DataPlace", "Transition", "Substitution", "Net",
           "FlatTransition", "FlatNet", "Marking", "frozen_map"]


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
    """A read-only place holding a value the caller binds: ``read`` as written (``m(Sp&Pa)``,
    ``None``: bound by its name), ``key`` the input name the value comes under, ``low`` and
    ``high`` its declared range (``None`` when open; ``check`` samples [0, 1] then).
    """

    name: str
    read: str | None
    key: str
    loc: Location | None = field(default=None, compare=False, repr=False)
    low: float | None = None
    high: float | None = None


@dataclass(frozen=True)
class Transition:
    """A transition: weighted arcs, an optional guard, a ``priority`` (lower fires first),
    a ``stage`` label, and inhibitor arcs (``inhibit``: place -> n, enabled only while the place
    holds fewer than n tokens)."""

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
    """A substitution transition (CPN Tools' sense) standing for the sub-net ``net``;
    ``bind`` maps each of its ports to the enclosing net's place it is fused with."""

    id: str
    net: "Net"
    bind: Mapping[str, str]
    doc: str = ""
    loc: Location | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class ParamRange:
    """The valid values of a param, ``low <= value <= high`` (``-inf``/``inf`` when open).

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
    """The ranges of the params written ``{default, min, max, doc}``, by name."""
    choice: str = "error"
    """Several enabled at the lowest priority: ``error``, ``first`` or ``random``."""


@dataclass(frozen=True)
class FlatTransition:
    """A transition of the flat net: ``path`` as in traces (``decision/sub_p2/SpPa_to_Sp``),
    flat place names, and ``names`` mapping each guard name to a flat data place or param."""

    path: str
    inputs: Mapping[str, int]
    outputs: Mapping[str, int]
    guard: "Guard | None"
    priority: int = 0
    stage: str | None = None
    names: Mapping[str, str] = field(default_factory=frozen_map)  # -> flat data place/param
    loc: Location | None = field(default=None, compare=False, repr=False)
    inhibit: Mapping[str, int] = field(default_factory=frozen_map)
    """Flat place -> n: enabled only while the place holds fewer than n tokens."""


@dataclass(frozen=True)
class FlatNet:
    """A net with every substitution replaced by its sub-net: places qualified by the
    substitution path (``sub_p2/enter``) except fused ports; params in one namespace."""

    name: str
    places: Mapping[str, Place]
    transitions: tuple[FlatTransition, ...]
    params: Mapping[str, float]
    data: Mapping[str, DataPlace]
    source: str | None = field(default=None, compare=False)
    param_ranges: Mapping[str, ParamRange] = field(default_factory=frozen_map)
    """Per param, the intersection of the ranges the nets of the hierarchy declare."""
    choice: str = "error"
    """The root net's ``choice:``."""

    @property
    def outcome_places(self) -> tuple[str, ...]:
        """Names of the places that carry an outcome label."""
        return tuple(n for n, p in self.places.items() if p.outcome is not None)

    @property
    def initial_marking(self) -> "Marking":
        """The marking of the places' ``tokens``."""
        return Marking({n: p.tokens for n, p in self.places.items()})


class Marking(Mapping[str, int]):
    """An immutable, canonical marking: place name -> token count, zero counts dropped (so
    markings with the same non-zero counts are equal and hash alike).

    >>> Marking({"a": 1, "b": 0}) == Marking({"a": 1})
    True
    >>> dict(Marking({"a": 2}))
    {'a': 2}
    """

    __slots__ = ("_items", "_hash")

    def __init__(self, counts: Mapping[str, int] | None = None) -> None:
        items = {k: int(v) for k, v in (counts or {}).items() if v}
        self._items = dict(sorted(items.items()))
        bad = next((k for k, v in self._items.items() if v < 0), None)
        if bad is not None:
            raise ValueError(f"negative token count {self._items[bad]} on place {bad!r}")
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
