"""The binder that lets ``petri`` read fused masses: ``m(EXPR)`` -> a canonical input key.

``petri`` knows nothing of DSmT (SPEC section 6): a guard's keyed read such as
``m(Sp&(Pa|Cy))`` is handed to the binder registered under the entry-point group
``petri.binders`` (``dsmt = cli.pipeline.binder:MassBinder``), which names it by the element's
canonical spelling (SPEC section 1), so any equivalent spelling reads the same value.

>>> binder = MassBinder()
>>> binder.key("m", "Sp&(Pa|Cy)")
'm(Sp&Pa|Sp&Cy)'
>>> binder.key("m", "Cy | Pa") == binder.key("m", "Pa|Cy")
True
>>> binder.element("m(Sp&Pa|Sp&Cy)")
'Sp&Pa|Sp&Cy'
"""
from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import Any

from dsmt.frame import Frame

__all__ = ["MassBinder", "mass_key", "default_frame"]

# The frame file a binder built without hypotheses uses (None: the shipped one); set for one
# command by default_frame (``dsmt-grasp test --frame``).
_DEFAULT_FRAME: list = [None]


@contextlib.contextmanager
def default_frame(path: Any) -> Iterator[None]:
    """Within the block, binders built without hypotheses (as ``petri``'s net tests build the
    registered one) use the frame file ``path``; a net's own ``frame.yaml`` still wins."""
    before = _DEFAULT_FRAME[0]
    _DEFAULT_FRAME[0] = path
    try:
        yield
    finally:
        _DEFAULT_FRAME[0] = before


def mass_key(element: str) -> str:
    """The input key of the mass of ``element`` (already canonical): ``m(<element>)``."""
    return f"m({element})"


class MassBinder:
    """Resolves ``m(EXPR)`` reads over a frame (default the shipped frame file's, Sp, Pa, Cy)
    to ``m(<canonical>)``.

    Raises ``ValueError`` naming the expression and the frame's hypotheses when ``EXPR`` is
    not an element of the frame: that is how a net made for another frame is refused.
    :meth:`for_net` gives the binder of the ``frame.yaml`` beside a net file, when there is
    one (how a net test finds its frame, SPEC section 10).
    """

    functions: frozenset[str] = frozenset({"m"})

    def __init__(self, hypotheses: Sequence[str] | Frame | None = None) -> None:
        if hypotheses is None:
            from cli.pipeline.frame import load

            hypotheses = load(_DEFAULT_FRAME[0]).ids
        self.frame: Frame = hypotheses if isinstance(hypotheses, Frame) else Frame(tuple(hypotheses))

    def key(self, func: str, arg: str) -> str:
        """The canonical input key of the read ``func(arg)``."""
        if func not in self.functions:
            raise ValueError(f"unknown read {func}(...); this binder reads: m(EXPR)")
        try:
            element = self.frame.parse(arg)
        except ValueError as exc:
            names = ", ".join(self.frame_names)
            raise ValueError(f"m({arg}) is not a mass on the frame {{{names}}}: {exc}") from None
        return mass_key(str(element))

    def element(self, key: str) -> str:
        """The canonical element of an input key made by :meth:`key` (``m(X)`` -> ``X``)."""
        if not (key.startswith("m(") and key.endswith(")")):
            raise ValueError(f"{key!r} is not a mass read m(EXPR)")
        return key[2:-1]

    def for_net(self, path: str) -> "MassBinder":
        """The binder of the frame file beside the net file ``path`` (``frame.yaml``, as
        ``new-net`` writes it), else this one."""
        from cli.pipeline.frame import frame_next_to, load

        beside = frame_next_to(path)
        return self if beside is None else MassBinder(load(beside).frame)
    #: How far above 1 the masses of one net-test case may sum: cases copied from printed
    #: four-digit tables (the paper's Table 4) round each of up to 18 masses by 5e-5.
    SUM_TOLERANCE = 1e-3

    def check_inputs(self, values: dict[str, float]) -> str | None:
        """A problem with a case's masses as a whole, or None (the optional ``check_inputs``
        of the binder protocol, asked by net tests): each mass in [0, 1], and together at
        most 1 (absent elements count 0, so less is fine: the rest is unassigned).

        >>> MassBinder().check_inputs({"m(Sp)": 0.7, "m(Pa)": 0.6})
        'the masses m(...) sum to 1.3, above 1: one mass assignment sums to at most 1 (absent elements count 0)'
        """
        masses = {k: v for k, v in values.items() if k.startswith("m(") and k.endswith(")")}
        for key, value in masses.items():
            if not 0.0 <= value <= 1.0:
                return f"{key} is {value:g}; a mass is a number in [0, 1]"
        total = sum(masses.values())
        if total > 1.0 + self.SUM_TOLERANCE:
            return (f"the masses m(...) sum to {total:.6g}, above 1: one mass assignment sums to "
                    "at most 1 (absent elements count 0)")
        return None

    @property
    def frame_names(self) -> tuple[str, ...]:
        """The hypotheses of the frame, in frame order."""
        return tuple(self.frame.names)

    def __repr__(self) -> str:
        return f"MassBinder({list(self.frame_names)!r})"
