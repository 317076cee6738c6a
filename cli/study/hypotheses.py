"""The one place where the front end's shape kinds meet the frame's hypothesis ids.

The fitting names shapes ``sphere``, ``box``, ``cylinder``; the frame Θ = {Sp, Pa, Cy}
(SPEC section 1) calls them sphere, parallelepiped, cylinder. A frame file that names other
shapes would replace :data:`HYPOTHESIS_OF` here, and nothing else.

>>> truths({"sphere": 0.9, "box": 0.2, "cylinder": 0.4})
(0.9, 0.2, 0.4)
>>> truths(None) is None
True
>>> label("parallelepiped"), label("Cy"), label("box")
('Pa', 'Cy', 'Pa')
"""
from __future__ import annotations

from collections.abc import Mapping

__all__ = ["HYPOTHESES", "HYPOTHESIS_OF", "KIND_OF", "truths", "label"]

#: Shape kind of the fitting -> hypothesis id of the frame.
HYPOTHESIS_OF: Mapping[str, str] = {"sphere": "Sp", "box": "Pa", "cylinder": "Cy"}
#: Hypothesis id -> shape kind.
KIND_OF: Mapping[str, str] = {h: k for k, h in HYPOTHESIS_OF.items()}
#: The frame's hypotheses, in order (the order of truths and of ``--obs``).
HYPOTHESES: tuple[str, ...] = ("Sp", "Pa", "Cy")
_NAMES = {"sphere": "Sp", "parallelepiped": "Pa", "cylinder": "Cy"}


def truths(scores: Mapping[str, float] | None) -> tuple[float, ...] | None:
    """A sensor's scores by shape kind -> its truths in hypothesis order (``None``: missing)."""
    if scores is None:
        return None
    by_id = {HYPOTHESIS_OF[k]: float(v) for k, v in scores.items()}
    return tuple(min(1.0, max(0.0, by_id[h])) for h in HYPOTHESES)


def label(text: str) -> str:
    """A label (hypothesis id, frame shape name, or fitting kind) -> hypothesis id;
    ``ValueError`` listing the valid spellings otherwise."""
    key = str(text).strip()
    if key in HYPOTHESES:
        return key
    lowered = key.lower()
    if lowered in _NAMES:
        return _NAMES[lowered]
    if lowered in HYPOTHESIS_OF:
        return HYPOTHESIS_OF[lowered]
    raise ValueError(f"unknown shape {text!r}; expected one of {', '.join(HYPOTHESES)} "
                     f"(or {', '.join(_NAMES)}, box)")
