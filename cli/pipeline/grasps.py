"""The grasp table (``nets/grasps.yaml``): shape id -> shape name, grasp type and family.

The mapping is data, not code (SPEC section 5; the paper's Section 2 grasp taxonomy).

>>> table = load()
>>> table["Cy"].name, table["Cy"].grasp, table["Cy"].family
('cylinder', 'cylindrical', 'power')
>>> sorted(table)
['Cy', 'Pa', 'Sp']
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

import yaml

import nets

__all__ = ["Grasp", "load", "DEFAULT_PATH"]

#: The shipped grasp table.
DEFAULT_PATH: Path = nets.table("grasps")

_KEYS = {"name", "grasp", "family"}


@dataclass(frozen=True)
class Grasp:
    """One row of the grasp table: the shape's name and the grasp the hand prepares."""

    shape: str
    name: str
    grasp: str
    family: str

    def to_json(self) -> dict[str, str]:
        """The ``grasp`` object of a JSON result (SPEC section 7)."""
        return {"type": self.grasp, "family": self.family}


def load(path: str | Path | None = None) -> Mapping[str, Grasp]:
    """Read a grasp table (default: the shipped one); a read-only mapping shape id -> Grasp.

    Raises ``ValueError`` naming the file and the row when the table is malformed.
    """
    source = Path(path) if path is not None else DEFAULT_PATH
    with open(source, encoding="utf-8") as handle:
        data = yaml.safe_load(handle)
    shapes = data.get("shapes") if isinstance(data, dict) else None
    if not isinstance(shapes, dict) or not shapes:
        raise ValueError(f"{source}: expected a mapping 'shapes: {{ID: {{name, grasp, family}}}}'")
    table: dict[str, Grasp] = {}
    for shape, row in shapes.items():
        if not isinstance(row, dict) or set(row) != _KEYS or not all(isinstance(v, str) for v in row.values()):
            raise ValueError(f"{source}: shape {shape!r}: expected exactly the text keys name, grasp, family")
        table[str(shape)] = Grasp(str(shape), row["name"], row["grasp"], row["family"])
    return MappingProxyType(table)
