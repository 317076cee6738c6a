"""Firing traces: what a run did, step by step, as immutable data that round-trips JSON."""
from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from petri.model import Marking, frozen_map

__all__ = ["Step", "Trace"]


def _plain(value: Any) -> Any:
    """``value`` as JSON-ready data (markings and read-only maps as dicts, steps as objects)."""
    if isinstance(value, Mapping):
        return dict(value)
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value.to_dict() if isinstance(value, Step) else value


def _as(convert: Callable[[Any], Any], **kw: Any) -> Any:
    """A field that ``convert`` normalises on construction (data read from JSON, say)."""
    return field(metadata={"as": convert}, **kw)


def _numbers(kind: type) -> Any:
    """A field of name -> ``kind``, read-only (so left out of the hash)."""
    return _as(lambda m: frozen_map({str(k): kind(v) for k, v in m.items()}),
               default_factory=frozen_map, hash=False)


def _marking(m: Mapping[str, int]) -> Marking:
    return m if isinstance(m, Marking) else Marking(m)


class _Record:
    """Normalised fields, JSON data and construction from it, by the dataclass fields."""

    def __post_init__(self) -> None:
        for f in self.__dataclass_fields__.values():  # type: ignore[attr-defined]
            if f.metadata:
                object.__setattr__(self, f.name, f.metadata["as"](getattr(self, f.name)))

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]):
        """The record of :meth:`to_dict`'s data (absent keys take their defaults)."""
        return cls(**{f.name: d[f.name] for f in fields(cls) if f.name in d})


@dataclass(frozen=True)
class Step(_Record):
    """One firing.

    ``operands`` holds the guard's operand values keyed by the operand text as written
    (``{"b_SpPa": 0.41, "t_B": 0.3, "m(Sp|Cy)": 0.1}``); ``consumed``/``produced`` are the
    tokens moved per place; ``marking`` is the marking after the firing.
    """

    index: int = _as(int)
    transition: str = _as(str)
    stage: str | None = None
    guard: str | None = None
    operands: Mapping[str, float] = _numbers(float)
    consumed: Mapping[str, int] = _numbers(int)
    produced: Mapping[str, int] = _numbers(int)
    marking: Marking = _as(_marking, default_factory=Marking)


def _steps(steps: Any) -> tuple[Step, ...]:
    return tuple(s if isinstance(s, Step) else Step.from_dict(s) for s in steps)


@dataclass(frozen=True)
class Trace(_Record):
    """A whole run: the net, its inputs and params, the steps, the outcome.

    Examples
    --------
    >>> t = Trace("n", (Step(1, "n/go", consumed={"a": 1}, produced={"b": 1}, marking={"b": 1}),),
    ...           outcome="b", outcome_place="b", initial=Marking({"a": 1}))
    >>> Trace.from_json(t.to_json()) == t
    True
    >>> t.fired
    ('n/go',)
    """

    net: str = _as(str)
    steps: tuple[Step, ...] = _as(_steps, default=())
    outcome: str | None = None
    outcome_place: str | None = None
    inputs: Mapping[str, float] = _numbers(float)
    params: Mapping[str, float] = _numbers(float)
    initial: Marking = _as(_marking, default_factory=Marking)

    @property
    def fired(self) -> tuple[str, ...]:
        """The fired transition paths in order."""
        return tuple(s.transition for s in self.steps)

    @property
    def marking(self) -> Marking:
        """The final marking."""
        return self.steps[-1].marking if self.steps else self.initial

    def to_json(self, indent: int | None = None) -> str:
        """The trace as JSON text."""
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    def from_json(cls, data: str | bytes | Mapping[str, Any]) -> "Trace":
        """Load a trace from JSON text (or already-parsed data)."""
        try:
            return cls.from_dict(data if isinstance(data, Mapping) else json.loads(data))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise ValueError(f"not a petri trace: {exc!s}; expected the JSON of Trace.to_json()") \
                from None
