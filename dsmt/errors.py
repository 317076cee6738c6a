"""The exception tree of :mod:`dsmt`: one base class, each leaf also a ``ValueError``."""
from __future__ import annotations

__all__ = [
    "ConflictError",
    "DsmtError",
    "ExpressionError",
    "InvalidMassError",
    "ModelError",
    "ParameterError",
    "excerpt",
    "require",
    "require_elements",
]

#: The most characters of an input that a message quotes (SPEC section 7: one short line).
EXCERPT_CHARS = 40


def excerpt(value: object, limit: int = EXCERPT_CHARS) -> str:
    """``repr`` of ``value`` cut to a short excerpt, for messages that quote an input.

    Long text keeps its start and says how long it was; characters that cannot be printed
    (a lone surrogate) come escaped; an integer too long to spell is described.

    >>> excerpt("Sp|Pa")
    "'Sp|Pa'"
    >>> excerpt("(" * 5000)
    "'((((((((((((((((((((((((((((((((((((((((...' (5000 characters)"
    >>> excerpt(10 ** 400)
    'an integer of 401 digits'
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        digits = len(str(abs(value))) if value.bit_length() < 13000 else int(value.bit_length() * 0.30103) + 1
        return f"an integer of {digits} digits"
    try:
        text = value if isinstance(value, str) else repr(value)
    except Exception:  # a hostile __repr__: name the type instead
        return f"<{type(value).__name__}>"
    if len(text) <= limit:
        return repr(text) if isinstance(value, str) else text
    cut = repr(text[:limit])[:-1] + "..." + repr(text[:limit])[-1] if isinstance(value, str) else text[:limit] + "..."
    return f"{cut} ({len(text)} characters)"


class DsmtError(Exception):
    """Base class of every error the belief library raises on purpose."""


class ExpressionError(DsmtError, ValueError):
    """An element expression that does not parse or names an unknown hypothesis."""


class InvalidMassError(DsmtError, ValueError):
    """A mass assignment that is not finite, not non-negative, or does not sum to 1."""


class ModelError(DsmtError, ValueError):
    """A rule used on a model it does not support, or an invalid model or constraint."""


class ParameterError(DsmtError, ValueError):
    """A bad parameter: unknown rule name, truth outside [0, 1], reliability outside [0, 1], ..."""


class ConflictError(DsmtError, ValueError):
    """Total conflict: Dempster's rule has nothing left to normalise."""



def require(value: object, kind: type | tuple[type, ...], what: str,
            error: type[DsmtError] = None) -> None:  # type: ignore[assignment]
    """Raise ``error`` (default :class:`ParameterError`) unless ``value`` is a ``kind``:
    the public functions check their arguments with it, so a wrong type is the package's
    error naming the argument, never an ``AttributeError`` from deep inside.

    >>> require(None, int, "the count")
    Traceback (most recent call last):
    ...
    dsmt.errors.ParameterError: the count: expected int, got None
    """
    if not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in (kind if isinstance(kind, tuple) else (kind,)))
        got = "None" if value is None else f"a {type(value).__name__} {excerpt(value)}"
        raise (error or ParameterError)(f"{what}: expected {names}, got {got}")


def require_elements(value: object, what: str, error: type[DsmtError] = None) -> tuple:  # type: ignore[assignment]
    """``value`` as a tuple of element-likes (a list of expressions or Elements, not one
    string); raise ``error`` (default :class:`ExpressionError`) for anything else."""
    from collections.abc import Iterable

    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        got = "None" if value is None else f"a {type(value).__name__} {excerpt(value)}"
        raise (error or ExpressionError)(f"{what}: expected a list of element expressions or "
                                         f"Elements, got {got}")
    return tuple(value)
