"""Generalized basic belief assignments: sparse, validated, immutable (SPEC sections 2, 7).

A :class:`Mass` maps elements of a model to masses that are finite, non-negative and sum to
1 (within 1e-9 inside the library; user input goes through :meth:`Mass.from_user` with a
looser tolerance, 1e-6 by default, and is renormalised).  Elements are stored by their
representative on the model, so equivalent spellings are the same key.
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from numbers import Real
from types import MappingProxyType

from dsmt.errors import DsmtError, InvalidMassError, ParameterError, excerpt, require
from dsmt.frame import Element, ElementLike, Frame
from dsmt.model import Model

__all__ = ["Mass", "discount", "LIBRARY_TOLERANCE", "USER_TOLERANCE"]

#: Masses built inside the library must sum to 1 within this (SPEC section 7).
LIBRARY_TOLERANCE = 1e-9
#: Default tolerance for masses a user types (SPEC section 7, ``--tolerance``).
USER_TOLERANCE = 1e-6


class Mass:
    """An immutable mass function on the elements of a model (default: the free model).

    Parameters
    ----------
    frame : Frame
    values : mapping of Element or expression text to float
        Zero masses are dropped; equivalent keys must not repeat.
    model : Model, optional
        The model the masses live on; default the free model of ``frame``.

    Examples
    --------
    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> m = Mass(f, {"Sp": 0.2, "Pa|Sp": 0.8})
    >>> m["Sp|Pa"], m["Cy"]
    (0.8, 0.0)
    >>> m.to_dict()
    {'Sp': 0.2, 'Sp|Pa': 0.8}
    >>> Mass(f, {"Sp": 0.5})
    Traceback (most recent call last):
    ...
    dsmt.errors.InvalidMassError: masses sum to 0.5, expected 1 within 1e-09
    """

    __slots__ = ("_frame", "_model", "_values", "_hash")

    def __init__(self, frame: Frame, values: Mapping[ElementLike, float],
                 model: Model | None = None) -> None:
        self._init(frame, values, model, LIBRARY_TOLERANCE, renormalise=False)

    def _init(self, frame: Frame, values: Mapping, model: Model | None,
              tolerance: float, renormalise: bool) -> None:
        if not isinstance(frame, Frame):
            raise InvalidMassError(f"expected a Frame; got {type(frame).__name__}")
        model = Model.free(frame) if model is None else model
        if model.frame != frame:
            raise InvalidMassError(f"model {model} belongs to frame {model.frame}, not {frame}")
        if not isinstance(values, Mapping):
            raise InvalidMassError(
                f"masses must be a mapping of element to number; got {type(values).__name__}")
        out: dict[int, float] = {}
        seen: dict[int, str] = {}
        for key, value in values.items():
            label = key if isinstance(key, str) else str(key)
            try:
                e = model.canon(key)
            except DsmtError as exc:
                raise InvalidMassError(f"mass key {excerpt(label)}: {exc}") from None
            v = _check_value(label, value)
            if e.mask in seen:
                raise InvalidMassError(
                    f"mass keys {excerpt(seen[e.mask])} and {excerpt(label)} name the same element {e}; "
                    "give each element once")
            seen[e.mask] = label
            if v == 0.0:
                continue
            if e.is_empty:
                raise InvalidMassError(
                    f"element {excerpt(label)} is empty on the {model} model, so it cannot carry mass "
                    f"{v}; expected 0")
            out[e.mask] = v
        total = math.fsum(out.values())
        if not abs(total - 1.0) <= tolerance:
            raise InvalidMassError(f"masses sum to {total:.12g}, expected 1 within {tolerance:g}")
        if renormalise and total != 1.0:
            out = {k: v / total for k, v in out.items()}
        self._frame = frame
        self._model = model
        self._values = out
        self._hash: int | None = None

    @classmethod
    def from_user(cls, frame: Frame, values: Mapping[ElementLike, float],
                  tolerance: float = USER_TOLERANCE, model: Model | None = None) -> "Mass":
        """Masses a user typed: validated with ``tolerance`` and renormalised to sum 1.

        >>> f = Frame(("Sp", "Pa", "Cy"))
        >>> Mass.from_user(f, {"Sp": 0.3333, "Pa": 0.3333, "Cy": 0.3334})["Cy"]
        0.3334
        >>> Mass.from_user(f, {"Sp": 0.4, "Pa": 0.4}, tolerance=0.5)["Sp"]
        0.5
        """
        if not isinstance(tolerance, Real) or not 0 <= tolerance < 1:
            raise ParameterError(f"mass tolerance must be a number in [0, 1); got {excerpt(tolerance)}")
        obj = object.__new__(cls)
        obj._init(frame, values, model, float(tolerance), renormalise=True)
        return obj

    @classmethod
    def from_masks(cls, frame: Frame, values: Mapping[int, float],
                   model: Model | None = None) -> "Mass":
        """Build from Venn-region masks (summing masks equal on ``model``), as rules do."""
        model = Model.free(frame) if model is None else model
        merged: dict[Element, float] = {}
        for mask, value in values.items():
            e = Element._make(frame, model.canon_mask(mask))
            merged[e] = merged.get(e, 0.0) + value
        return cls(frame, merged, model)

    @classmethod
    def vacuous(cls, frame: Frame, model: Model | None = None) -> "Mass":
        """The vacuous mass: everything on the total ignorance Θ.

        >>> Mass.vacuous(Frame(("A", "B"))).to_dict()
        {'A|B': 1.0}
        """
        return cls(frame, {frame.theta: 1.0}, model)

    # -- reading ----------------------------------------------------------------------------
    @property
    def frame(self) -> Frame:
        """The frame of the masses."""
        return self._frame

    @property
    def model(self) -> Model:
        """The model the focal elements live on."""
        return self._model

    def by_mask(self) -> Mapping[int, float]:
        """The focal masses keyed by the model's representative Venn-region masks (read-only)."""
        return MappingProxyType(self._values)

    def __getitem__(self, element: ElementLike) -> float:
        return self._values.get(self._model.canon(element).mask, 0.0)

    def focal(self) -> tuple[Element, ...]:
        """The focal elements (positive mass), in canonical order."""
        f = self._frame
        return tuple(Element._make(f, m) for m in sorted(self._values, key=f.sort_key))

    def items(self) -> tuple[tuple[Element, float], ...]:
        """``(element, mass)`` for the focal elements, in canonical order."""
        return tuple((e, self._values[e.mask]) for e in self.focal())

    def __len__(self) -> int:
        return len(self._values)

    def to_dict(self, elements: Iterable[ElementLike] | None = None) -> dict[str, float]:
        """``{canonical text: mass}``: the focal elements, or every one of ``elements``.

        >>> f = Frame(("A", "B"))
        >>> Mass(f, {"A": 1.0}).to_dict(elements=["A", "B", "A|B"])
        {'A': 1.0, 'B': 0.0, 'A|B': 0.0}
        """
        if elements is None:
            return {str(e): v for e, v in self.items()}
        out: dict[str, float] = {}
        for item in elements:
            e = self._model.canon(item)
            out[str(e)] = self._values.get(e.mask, 0.0)
        return out

    def total(self) -> float:
        """The sum of the masses (1 up to rounding)."""
        return math.fsum(self._values.values())

    def isclose(self, other: "Mass", tol: float = 1e-9) -> bool:
        """Whether both masses agree element by element within ``tol``."""
        if self._frame != other._frame or self._model != other._model:
            return False
        keys = set(self._values) | set(other._values)
        return all(abs(self._values.get(k, 0.0) - other._values.get(k, 0.0)) <= tol for k in keys)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mass):
            return NotImplemented
        return (self._frame == other._frame and self._model == other._model
                and self._values == other._values)

    def __hash__(self) -> int:
        if self._hash is None:
            self._hash = hash((self._frame, self._model, frozenset(self._values.items())))
        return self._hash

    def __repr__(self) -> str:
        body = ", ".join(f"{k!r}: {v:.6g}" for k, v in self.to_dict().items())
        return f"Mass({{{body}}}, model={self._model})"


def discount(mass: Mass, alpha: float) -> Mass:
    """Shafer discounting by a reliability ``alpha`` in [0, 1] (SPEC section 2).

    Every mass is multiplied by ``alpha`` and ``1 - alpha`` is added to the total ignorance.

    >>> f = Frame(("A", "B"))
    >>> discount(Mass(f, {"A": 1.0}), 0.75).to_dict()
    {'A': 0.75, 'A|B': 0.25}
    """
    require(mass, Mass, "discount's mass")
    if isinstance(alpha, bool) or not isinstance(alpha, Real) or not 0.0 <= alpha <= 1.0:
        raise ParameterError(f"reliability alpha must be a number in [0, 1]; got {excerpt(alpha)}")
    alpha = float(alpha)
    theta = mass.model.canon_mask(mass.frame.full_mask)
    out = {m: v * alpha for m, v in mass.by_mask().items()}
    out[theta] = out.get(theta, 0.0) + (1.0 - alpha)
    return Mass.from_masks(mass.frame, out, mass.model)


def _check_value(label: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        raise InvalidMassError(
            f"mass of {excerpt(label)} is {excerpt(value)}; expected a number in [0, 1]")
    try:
        v = float(value)
    except OverflowError:
        raise InvalidMassError(f"mass of {excerpt(label)} is {excerpt(value)}, too large for a "
                               "float; expected a number in [0, 1]") from None
    if not math.isfinite(v) or v < 0.0:
        raise InvalidMassError(f"mass of {excerpt(label)} is {v!r}; expected a finite number >= 0")
    return v
