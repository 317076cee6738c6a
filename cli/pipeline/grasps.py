"""A grasp row: shape id -> shape name, grasp type and family (SPEC section 5).

The rows are data, not code: each hypothesis of the frame file (``nets/frame.yaml``,
:mod:`cli.pipeline.frame`) carries its grasp, and a task of the paper's Table 1 may override
some of them.

>>> Grasp("Cy", "cylinder", "cylindrical", "power").to_json()
{'type': 'cylindrical', 'family': 'power'}
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Grasp", "load"]


@dataclass(frozen=True)
class Grasp:
    """One row: the shape's name and the grasp the hand prepares."""

    shape: str
    name: str
    grasp: str
    family: str

    def to_json(self) -> dict[str, str]:
        """The ``grasp`` object of a JSON result (SPEC section 7)."""
        return {"type": self.grasp, "family": self.family}


def load(path=None, task: str | None = None):
    """The grasp rows (id -> :class:`Grasp`) of a frame file (default the shipped one).

    >>> table = load()
    >>> table["Cy"].name, table["Cy"].grasp, table["Cy"].family
    ('cylinder', 'cylindrical', 'power')
    """
    from cli.pipeline.frame import load as load_frame

    return load_frame(path).grasps(task)
