"""DSm models: the free model, Shafer's model and hybrid models (SPEC sections 1 and 4).

A model keeps a set of Venn regions; integrity constraints ("this element is empty") delete
the regions of that element.  Shafer's model keeps only the n single-hypothesis regions.  On a
model, two elements are the same when they cover the same retained regions, and each element
is represented by the up-closure of its retained regions, so its spelling is the DNF of its
minimal retained regions (``Sp&(Pa|Cy)`` reads ``Sp&Cy`` once ``Sp&Pa`` is declared empty).
"""
from __future__ import annotations

from collections.abc import Iterable

from dsmt.errors import ModelError, excerpt
from dsmt.frame import Element, ElementLike, Frame

__all__ = ["Model"]


class Model:
    """An immutable DSm model of a frame: the Venn regions it keeps.

    Examples
    --------
    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> free, shafer = Model.free(f), Model.shafer(f)
    >>> len(free.elements()), len(shafer.elements())
    (18, 7)
    >>> shafer.is_empty(f.parse("Sp&Pa"))
    True
    >>> hybrid = free.with_empty(["Sp&Pa"])
    >>> str(hybrid.canon(f.parse("Sp&(Pa|Cy)"))), str(hybrid)
    ('Sp&Cy', 'free+{Sp&Pa}')
    """

    __slots__ = ("_frame", "_base", "_empty", "_retained", "_listed")

    def __init__(self, frame: Frame, base: str = "free", empty: Iterable[ElementLike] = ()) -> None:
        if not isinstance(frame, Frame):
            raise ModelError(f"expected a Frame; got {type(frame).__name__}")
        if base not in ("free", "shafer"):
            raise ModelError(f"unknown model {excerpt(base)}; valid models: free, shafer")
        if isinstance(empty, (str, Element)):
            empty = (empty,)
        if base == "free":
            retained = frame.full_mask
        else:
            retained = sum(1 << ((1 << h) - 1) for h in range(frame.n))
        declared = []
        for item in empty:
            e = frame.element(item)
            if e.is_empty:
                continue
            retained &= ~e.mask
            declared.append(e)
        if retained == 0:
            raise ModelError(
                f"the constraints {', '.join(map(str, declared))} on the {base} model of frame "
                f"{frame} leave no Venn region: the total ignorance would be empty")
        self._frame = frame
        self._base = base
        uniq = {e.mask: e for e in declared}
        self._empty = tuple(sorted(uniq.values(), key=lambda e: frame.sort_key(e.mask)))
        self._retained = retained
        self._listed: tuple[Element, ...] | None = None

    @classmethod
    def free(cls, frame: Frame) -> "Model":
        """The free DSm model: no constraint, every element of D^Θ distinct."""
        return cls(frame, "free")

    @classmethod
    def shafer(cls, frame: Frame) -> "Model":
        """Shafer's model: the hypotheses exhaustive and mutually exclusive."""
        return cls(frame, "shafer")

    @classmethod
    def named(cls, frame: Frame, name: str, empty: Iterable[ElementLike] = ()) -> "Model":
        """The model called ``name`` (``free`` or ``shafer``) plus the ``empty`` constraints."""
        return cls(frame, name, empty)

    def with_empty(self, empty: Iterable[ElementLike]) -> "Model":
        """This model with more elements declared empty (integrity constraints)."""
        if isinstance(empty, (str, Element)):
            empty = (empty,)
        return Model(self._frame, self._base, tuple(self._empty) + tuple(empty))

    # -- identity ---------------------------------------------------------------------------
    @property
    def frame(self) -> Frame:
        """The frame the model is built on."""
        return self._frame

    @property
    def base(self) -> str:
        """``free`` or ``shafer``: the model the constraints were added to."""
        return self._base

    @property
    def constraints(self) -> tuple[Element, ...]:
        """The elements declared empty on top of the base model."""
        return self._empty

    @property
    def retained_mask(self) -> int:
        """The Venn regions this model keeps."""
        return self._retained

    @property
    def is_free(self) -> bool:
        """Whether the model keeps every region (no constraint at all)."""
        return self._retained == self._frame.full_mask

    @property
    def is_shafer(self) -> bool:
        """Whether the model is exactly Shafer's (no extra constraint)."""
        return self._retained == _shafer_mask(self._frame)

    @property
    def is_exclusive(self) -> bool:
        """Whether the hypotheses are exclusive: Shafer's model, possibly with constraints."""
        return self._retained & ~_shafer_mask(self._frame) == 0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Model):
            return NotImplemented
        return self._frame == other._frame and self._retained == other._retained

    def __hash__(self) -> int:
        return hash(("Model", self._frame, self._retained))

    def __str__(self) -> str:
        if not self._empty:
            return self._base
        return f"{self._base}+{{{', '.join(map(str, self._empty))}}}"

    def __repr__(self) -> str:
        return f"<Model {self} of frame {self._frame}>"

    # -- elements on the model --------------------------------------------------------------
    def canon_mask(self, mask: int) -> int:
        """The representative mask on this model: up-closure of the retained regions."""
        kept = mask & self._retained
        if kept == mask:
            return mask
        return self._frame.up_closure(kept)

    def canon(self, element: ElementLike) -> Element:
        """The representative of ``element`` on this model (∅ when the model deletes it)."""
        e = self._frame.element(element)
        return Element._make(self._frame, self.canon_mask(e.mask))

    def parse(self, text: str) -> Element:
        """Parse an expression and return its representative on this model."""
        return self.canon(self._frame.parse(text))

    def is_empty(self, element: ElementLike) -> bool:
        """Whether the model makes ``element`` empty."""
        return self._frame.element(element).mask & self._retained == 0

    def cardinality(self, element: ElementLike) -> int:
        """The DSm cardinality on this model: the number of retained regions covered."""
        return (self._frame.element(element).mask & self._retained).bit_count()

    def elements(self) -> tuple[Element, ...]:
        """The non-empty elements the model distinguishes, in canonical order.

        18 for the free model of 3 hypotheses, ``2**n - 1`` for Shafer's model (any n);
        other models are listed for n <= 5.
        """
        if self._listed is None:
            self._listed = self._list_elements()
        return self._listed

    def _list_elements(self) -> tuple[Element, ...]:
        f = self._frame
        if self.is_exclusive:
            masks = set()
            for subset in range(1, 1 << f.n):
                m = 0
                for h in range(f.n):
                    if subset >> h & 1:
                        m |= f.atom_mask(h)
                m = self.canon_mask(m)
                if m:
                    masks.add(m)
        else:
            from dsmt.lattice import hyperpower_masks

            masks = {self.canon_mask(m) for m in hyperpower_masks(f.n)} - {0}
        return tuple(Element._make(f, m) for m in sorted(masks, key=f.sort_key))


def _shafer_mask(frame: Frame) -> int:
    return sum(1 << ((1 << h) - 1) for h in range(frame.n))
