"""Binders: how a caller resolves keyed reads such as ``m(Sp&Pa)`` to input keys.

``petri`` knows nothing of what a keyed read means; the application registers a binder under
the entry-point group ``petri.binders`` (``dsmt = cli.pipeline.binder:MassBinder``), so the net-test
runner and the pytest plugin can find it by name.
"""
from __future__ import annotations

from collections.abc import Callable, Collection
from functools import partial
from importlib.metadata import EntryPoint, entry_points
from typing import Protocol, runtime_checkable

from petri.errors import BinderNotFound

__all__ = ["Binder", "GROUP", "registered", "get"]

GROUP = "petri.binders"
"""The entry-point group binders are registered under."""


@runtime_checkable
class Binder(Protocol):
    """Resolves the keyed reads of its ``functions`` (``{"m"}``): ``key(func, arg)`` is the
    canonical input key (``"m(Sp&Pa)"``) or a ``ValueError`` saying why ``arg`` is not valid.
    Optional ``check_inputs(values) -> str | None`` judges a net test case's inputs as a whole
    (the message is that case's error)."""

    functions: Collection[str]

    def key(self, func: str, arg: str) -> str:  # pragma: no cover - protocol
        ...


def _build(ep: EntryPoint) -> Binder:
    """The binder an entry point names, imported only now."""
    return ep.load()()


def registered() -> dict[str, Callable[[], Binder]]:
    """The registered binders: name -> factory (calling it imports and builds the binder).

    Examples
    --------
    >>> isinstance(registered(), dict)
    True
    """
    return {ep.name: partial(_build, ep) for ep in entry_points(group=GROUP)}


def get(name: str) -> Binder:
    """Build the binder registered as ``name``; BinderNotFound lists the registered ones.

    Examples
    --------
    >>> get("no-such-binder")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    petri.errors.BinderNotFound: no binder named 'no-such-binder' in entry-point group ...
    """
    found = registered()
    if name not in found:
        valid = ", ".join(sorted(found)) or "none"
        raise BinderNotFound(
            f"no binder named {name!r} in entry-point group {GROUP!r}; registered: {valid}"
        )
    return found[name]()
