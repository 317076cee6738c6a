"""The one place where the front end's shape models meet the frame's hypothesis ids.

The fitting scores the shape models ``sphere``, ``box`` and ``cylinder``
(:data:`cli.sensing.shapes.KINDS`); a frame file (SPEC section 10) names its hypotheses.
Each hypothesis is matched to a model by its name (or its id): ``sphere``, ``box`` or
``parallelepiped`` (or ``cuboid``), ``cylinder``. A frame with a hypothesis no model fits
(a cone, say) cannot be sensed: :func:`of_frame` refuses it with one line naming the id and
the frame's file. The shipped frame Θ = {Sp, Pa, Cy} is :data:`SHIPPED`.

>>> SHIPPED.truths({"sphere": 0.9, "box": 0.2, "cylinder": 0.4})
(0.9, 0.2, 0.4)
>>> SHIPPED.truths(None) is None
True
>>> SHIPPED.label("parallelepiped"), SHIPPED.label("Cy"), SHIPPED.label("box")
('Pa', 'Cy', 'Pa')
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cli.errors import CliError

__all__ = ["Hypotheses", "HypothesesError", "MODEL_NAMES", "of_frame", "for_frame", "SHIPPED",
           "HYPOTHESES"]

#: The names (lower case) of a hypothesis that each shape model of the fitting serves.
MODEL_NAMES: Mapping[str, tuple[str, ...]] = {
    "sphere": ("sphere",), "box": ("box", "parallelepiped", "cuboid"), "cylinder": ("cylinder",)}
_MODEL_OF = {name: kind for kind, names in MODEL_NAMES.items() for name in names}


class HypothesesError(CliError, ValueError):
    """A frame the sensing front end cannot serve (exit status 2): the message names the
    hypothesis and the frame's file."""


@dataclass(frozen=True)
class Hypotheses:
    """The frame's hypotheses as the front end sees them: ``ids`` and ``names`` in frame
    order, ``kinds`` the shape model of each, ``where`` the frame's file (for messages)."""

    ids: tuple[str, ...]
    names: tuple[str, ...]
    kinds: tuple[str, ...]
    where: str

    def truths(self, scores: Mapping[str, float] | None) -> tuple[float, ...] | None:
        """A sensor's scores by shape model -> its truths in frame order, each clipped to
        [0, 1] (``None``: the sensor saw nothing, a missing observer)."""
        if scores is None:
            return None
        return tuple(min(1.0, max(0.0, float(scores[k]))) for k in self.kinds)

    def id_of(self, kind: str) -> str | None:
        """The hypothesis the shape model ``kind`` stands for, or None (not in the frame)."""
        return self.ids[self.kinds.index(kind)] if kind in self.kinds else None

    def label(self, text: str) -> str:
        """A label (hypothesis id, its name, or a shape model) -> hypothesis id;
        ``ValueError`` listing the valid spellings otherwise."""
        key = str(text).strip()
        if key in self.ids:
            return key
        lowered = key.lower()
        for h, name, kind in zip(self.ids, self.names, self.kinds):
            if lowered in (name.lower(), kind):
                return h
        if lowered in _MODEL_OF and _MODEL_OF[lowered] in self.kinds:
            return self.ids[self.kinds.index(_MODEL_OF[lowered])]
        raise ValueError(f"unknown shape {text!r}; expected one of {', '.join(self.ids)} "
                         f"(or {', '.join(self.names)})")


def of_frame(spec: Any, sensing: bool = True) -> Hypotheses:
    """The :class:`Hypotheses` of a :class:`cli.pipeline.frame.FrameSpec`;
    :class:`HypothesesError` for a hypothesis no shape model fits, or two on one model.
    ``sensing=False`` (labels only, as ``calibrate`` reads them): such a hypothesis gets the
    kind ``None`` instead."""
    where = str(spec.path) if getattr(spec, "path", None) is not None else spec.label
    kinds: list[Any] = []
    for h, name in zip(spec.ids, spec.names):
        kind = _MODEL_OF.get(name.lower()) or _MODEL_OF.get(h.lower())
        if not sensing and (kind is None or kind in kinds):
            kinds.append(None)
            continue
        if kind is None:
            raise HypothesesError(
                f"{where}: hypotheses: {h} ({name}): the sensing front end has no shape model "
                f"for it; expected a hypothesis named sphere, box (or parallelepiped) or cylinder")
        if kind in kinds:
            other = spec.ids[kinds.index(kind)]
            raise HypothesesError(f"{where}: hypotheses: {other} and {h} are both the {kind} "
                                  "model of the sensing front end; name each shape once")
        kinds.append(kind)
    return Hypotheses(tuple(spec.ids), tuple(spec.names), tuple(kinds), where)


def for_frame(frame: str | Path | None = None) -> Hypotheses:
    """The :class:`Hypotheses` of the frame file ``frame`` (default the shipped one)."""
    from cli.pipeline import frame as frame_file

    return of_frame(frame_file.load(frame))


#: The shipped frame's hypotheses (Sp sphere, Pa box, Cy cylinder).
SHIPPED = for_frame()
#: The shipped frame's hypothesis ids, in order.
HYPOTHESES: tuple[str, ...] = SHIPPED.ids
