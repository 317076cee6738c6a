"""Parsing of flag values shared by the commands: bounded numbers and observer truths.

Each parser raises ``ValueError`` with a message that says what was expected;
:func:`flag_type` turns one into an ``argparse`` type, so bad flags end as one line with exit
status 2 (SPEC section 7).

>>> parse_number("0.5", low=0, high=1)
0.5
>>> parse_truths("0.9, 0.1,0.2", ("Sp", "Pa", "Cy"))
(0.9, 0.1, 0.2)
>>> parse_truths("null", ("Sp", "Pa", "Cy")) is None
True
>>> parse_number("0", integer=True, low=1)
Traceback (most recent call last):
ValueError: expected a whole number >= 1, got '0'
"""
from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from typing import Any

from cli.errors import excerpt

__all__ = ["MISSING", "parse_number", "parse_truths", "flag_type", "number_flag"]

#: The largest whole number a flag takes (a 64-bit count; beyond it nothing can be counted).
_LARGEST_INT = 2 ** 63 - 1

MISSING = frozenset({"null", "none", "-"})
"""Spellings of a missing observer."""


_WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five"}


def _bounds(low: float | None, high: float | None, low_open: bool, high_open: bool) -> str:
    if low is not None and high is not None:
        return f"in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    if low is not None:
        return f"{'>' if low_open else '>='} {low:g}"
    if high is not None:
        return f"{'<' if high_open else '<='} {high:g}"
    return ""


def parse_number(text: str, *, low: float | None = None, high: float | None = None,
                 low_open: bool = False, high_open: bool = False, integer: bool = False,
                 what: str | None = None) -> Any:
    """``text`` as a finite number (an ``int`` with ``integer``) within the given bounds."""
    noun = what or ("a whole number" if integer else "a number")
    expected = f"expected {noun} {_bounds(low, high, low_open, high_open)}".rstrip()
    got = excerpt(text)
    try:
        value: Any = int(text) if integer else float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{expected}, got {got}") from None
    if integer and abs(value) > _LARGEST_INT:
        raise ValueError(f"{expected}, got {got}: too large (at most {_LARGEST_INT})")
    if not integer and not math.isfinite(value):
        raise ValueError(f"{expected}, got {got}")
    if low is not None and (value < low or (low_open and value == low)):
        raise ValueError(f"{expected}, got {got}")
    if high is not None and (value > high or (high_open and value == high)):
        raise ValueError(f"{expected}, got {got}")
    return value


def parse_truths(text: str, names: Sequence[str]) -> tuple[float, ...] | None:
    """``"SP,PA,CY"`` -> one truth in [0, 1] per hypothesis of ``names``; ``null``/``-`` ->
    ``None`` (a missing observer, SPEC section 2)."""
    if text.strip().lower() in MISSING:
        return None
    parts = text.split(",")
    if len(parts) != len(names):
        count = _WORDS.get(len(names), str(len(names)))
        raise ValueError(f"{excerpt(text)}: expected {count} truths ({','.join(names)}), e.g. "
                         f"{','.join(['0.5'] * len(names))}, or null; got {len(parts)}")
    values = []
    for name, part in zip(names, parts):
        try:
            value = float(part)
        except ValueError:
            raise ValueError(f"{excerpt(text)}: {name} ({excerpt(part.strip())}) is not a number") from None
        if not (math.isfinite(value) and 0.0 <= value <= 1.0):
            raise ValueError(f"{excerpt(text)}: {name} is {value!r}; expected a number in [0, 1]")
        values.append(value)
    return tuple(values)


def flag_type(parse: Callable[[str], Any], name: str | None = None) -> Callable[[str], Any]:
    """An ``argparse`` type from a parser that raises ``ValueError``; the message names the value."""
    def convert(text: str) -> Any:
        try:
            return parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    convert.__name__ = name or getattr(parse, "__name__", "value")
    return convert


def number_flag(**bounds: Any) -> Callable[[str], Any]:
    """An ``argparse`` type for a bounded number (the keywords of :func:`parse_number`)."""
    def parse(text: str) -> Any:
        return parse_number(text, **bounds)
    return flag_type(parse, "number")
