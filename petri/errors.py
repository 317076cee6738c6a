"""The exception tree of :mod:`petri`.

Every error derives from :class:`PetriError` and from the builtin that fits, so callers may
catch either. Load errors carry ``file:line:col``; run errors name the transitions involved.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from petri.model import Location

__all__ = ["PetriError", "LoadError", "GuardError", "RunError", "InputError", "BinderNotFound",
           "BackendError", "ConflictError", "StepBoundError", "describe"]


def describe(value: Any) -> str:
    """A short excerpt of a value for a message, never a whole document (issue 14 item 5).

    >>> describe("x" * 50)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (50 characters)"
    >>> describe(10 ** 100), describe(None), describe(True), describe({"a": 1})
    ('an integer of about 101 digits', 'nothing (null)', 'true', 'a mapping')
    """
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, int) and value.bit_length() > 64:
        return f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
    if isinstance(value, (Mapping, list)):
        return "a mapping" if isinstance(value, Mapping) else "a list"
    if isinstance(value, str) and len(value) > 40:
        return f"{repr(str(value)[:40])[:-1]}...' ({len(value)} characters)"
    return repr(str(value) if isinstance(value, str) else value)


class PetriError(Exception):
    """Base class of every error raised by :mod:`petri`.

    ``message`` says what is wrong and what was expected; keyword fields given to
    ``__init__`` (those the class declares) become attributes, kept when pickled."""

    def __init__(self, message: str = "", **fields: Any) -> None:
        super().__init__(message)
        self.message = message
        unknown = [k for k in fields if not hasattr(type(self), k)]
        if unknown:
            raise TypeError(f"{type(self).__name__} has no field {unknown[0]!r}")
        vars(self).update(fields)


class LoadError(PetriError, ValueError):
    """A net (or net test) file that cannot be loaded.

    ``str(error)`` is one line: ``file:line:col: what is wrong; what was expected``.

    Examples
    --------
    >>> e = LoadError("unknown place 'x'", file="a.yaml", line=3, column=7)
    >>> str(e)
    "a.yaml:3:7: unknown place 'x'"
    >>> e.location
    Location(file='a.yaml', line=3, column=7)
    """

    file: str | None = None
    line: int | None = None
    column: int | None = None

    def __str__(self) -> str:
        where = self.file or ""
        if self.line is not None:
            where += f":{self.line}" + ("" if self.column is None else f":{self.column}")
        return f"{where}: {self.message}" if where else self.message

    @classmethod
    def at(cls, message: str, loc: Location | None) -> "LoadError":
        """Build the error at a :class:`~petri.model.Location` (or nowhere)."""
        if loc is None:
            return cls(message)
        return cls(message, file=loc.file, line=loc.line, column=loc.column)

    @property
    def location(self) -> Location | None:
        """Where the error is, or ``None`` when unknown."""
        if self.file is None or self.line is None:
            return None
        return Location(self.file, self.line, self.column or 1)


class GuardError(LoadError):
    """A guard that does not parse, names something undeclared, or has the wrong type."""


class RunError(PetriError, RuntimeError):
    """A run that cannot finish: equal-priority conflict, step bound, zero or several outcomes,
    division by zero in a guard."""


class InputError(RunError, ValueError):
    """Bad run input: a missing value, a non-numeric value, or an unknown param name."""


class BinderNotFound(PetriError, LookupError):
    """No binder is registered under the requested name."""


class BackendError(PetriError, LookupError):
    """A backend (numpy, numba) that cannot express a net: refused when compiling, so it
    never answers differently from the interpreter."""


class ConflictError(RunError):
    """Several transitions enabled at the lowest priority of a net with ``choice: error``:
    ``transitions`` their paths (at least two), ``marking`` the :class:`~petri.model.Marking`."""

    transitions: tuple[str, ...] = ()
    marking: Any = None


class StepBoundError(RunError):
    """A run of a net with outcome places still going after ``steps`` firings; ``cycle``
    holds the transition paths it repeats."""

    steps: int = 0
    cycle: tuple[str, ...] = ()
