"""The exception tree of :mod:`petri`.

Every error the engine raises derives from :class:`PetriError` and also from the builtin
that fits, so callers may catch either. Load errors carry where they happened
(``file:line:col``); run errors name the transitions or places involved.
"""
from __future__ import annotations

from petri.model import Location

__all__ = [
    "PetriError",
    "LoadError",
    "GuardError",
    "RunError",
    "InputError",
    "BinderNotFound",
    "BackendError",
    "ConflictError",
    "StepBoundError",
]


class PetriError(Exception):
    """Base class of every error raised by :mod:`petri`."""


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

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        super().__init__(self._render())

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

    def _render(self) -> str:
        where = self.file or ""
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        return f"{where}: {self.message}" if where else self.message

    def __reduce__(self):  # keep keyword arguments through pickling
        return (_rebuild, (type(self), self.message, self.file, self.line, self.column))


def _rebuild(cls, message, file, line, column):
    return cls(message, file=file, line=line, column=column)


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
    """Several transitions enabled at the lowest priority of a net with ``choice: error``.

    ``transitions`` holds their paths (at least two), ``marking`` the marking they were
    enabled at (a :class:`~petri.model.Marking`).
    """

    def __init__(self, message: str, *, transitions: tuple[str, ...] = (), marking=None) -> None:
        super().__init__(message)
        self.transitions = tuple(transitions)
        self.marking = marking

    def __reduce__(self):
        return (_rebuild_fields, (type(self), str(self), {"transitions": self.transitions,
                                                          "marking": self.marking}))


class StepBoundError(RunError):
    """A run of a net with outcome places that was still going after ``steps`` firings;
    ``cycle`` holds the transition paths it repeats."""

    def __init__(self, message: str, *, steps: int = 0, cycle: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.steps = steps
        self.cycle = tuple(cycle)

    def __reduce__(self):
        return (_rebuild_fields, (type(self), str(self), {"steps": self.steps, "cycle": self.cycle}))


def _rebuild_fields(cls, message, fields):
    return cls(message, **fields)
