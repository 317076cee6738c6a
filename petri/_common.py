"""Small helpers shared by the tools built on the flat net (analysis, render, pnml, testing)."""
from __future__ import annotations

from petri.model import FlatNet, FlatTransition, Net

__all__ = ["as_flat", "guard_text", "tool_version", "local_name"]


def as_flat(net_or_flat: Net | FlatNet) -> FlatNet:
    """``net_or_flat`` as a :class:`~petri.model.FlatNet` (a hierarchical net is flattened)."""
    if isinstance(net_or_flat, FlatNet):
        return net_or_flat
    if isinstance(net_or_flat, Net):
        from petri.flatten import flatten

        return flatten(net_or_flat)
    raise TypeError(f"expected a petri Net or FlatNet, got {type(net_or_flat).__name__}")


def guard_text(transition: FlatTransition) -> str | None:
    """The guard of ``transition`` as written in the YAML (on one line), or ``None``."""
    guard = transition.guard
    return None if guard is None else " ".join(guard.text.split())


def local_name(flat: FlatNet, path: str) -> str:
    """A path without the root net's name (``decision/sub_p2/x`` -> ``sub_p2/x``)."""
    prefix = flat.name + "/"
    return path[len(prefix):] if path.startswith(prefix) else path


def tool_version() -> str:
    """The installed dsmt-grasp version (``0+unknown`` from a bare source tree)."""
    try:
        from importlib.metadata import version

        return version("dsmt-grasp")
    except Exception:  # pragma: no cover - not installed
        return "0+unknown"
