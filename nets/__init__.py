"""The shipped decision nets: locates their YAML files (no logic lives here).

>>> path("decision").name
'decision.yaml'
>>> "sub_p2" in names()
True
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["DIRECTORY", "DATA_TABLES", "path", "names", "test_files", "table"]

DIRECTORY: Path = Path(__file__).resolve().parent
DATA_TABLES = frozenset({"frame"})
"""YAML files here that are tables, not nets (``frame.yaml``: the frame, its shapes, grasps and tasks)."""


def table(name: str) -> Path:
    """The YAML file of the shipped data table ``name`` (``"frame"``)."""
    if name not in DATA_TABLES:
        raise KeyError(f"no shipped table {name!r}; shipped tables: {', '.join(sorted(DATA_TABLES))}")
    return DIRECTORY / f"{name}.yaml"


def names() -> list[str]:
    """Names of the shipped nets (file stems of ``nets/*.yaml``)."""
    return sorted(p.stem for p in DIRECTORY.glob("*.yaml") if p.stem not in DATA_TABLES)


def path(name: str) -> Path:
    """The YAML file of the shipped net ``name`` (``"decision"``, ``"sub_p1"``, ...).

    Raises ``KeyError`` listing the shipped nets when there is none of that name.
    """
    candidate = DIRECTORY / f"{name}.yaml"
    if name in DATA_TABLES or not candidate.is_file():
        raise KeyError(f"no shipped net {name!r}; shipped nets: {', '.join(names())}")
    return candidate


def test_files() -> list[Path]:
    """The shipped YAML net tests (``nets/tests/test_*.yaml``)."""
    return sorted((DIRECTORY / "tests").glob("test_*.yaml"))
