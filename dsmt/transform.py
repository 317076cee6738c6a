"""Belief, plausibility and the probabilistic transformations BetP and DSmP_ε.

All four work on the model the mass lives on: inclusion, intersection and the DSm
cardinality C_M count only the Venn regions that model keeps (Dezert & Smarandache,
"An introduction to DSmT", sections 4-5).
"""
from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Real

from dsmt.errors import ModelError, ParameterError, excerpt, require, require_elements
from dsmt.frame import Element, ElementLike
from dsmt.mass import Mass
from dsmt.model import Model

__all__ = ["bel", "pl", "betp", "dsmp"]


def bel(mass: Mass, element: ElementLike) -> float:
    """Bel(A) = Σ_{X ⊆ A, X ≠ ∅} m(X).

    >>> from dsmt.frame import Frame
    >>> f = Frame(("A", "B"))
    >>> m = Mass(f, {"A": 0.3, "B": 0.1, "A|B": 0.6}, Model.shafer(f))
    >>> bel(m, "A"), round(pl(m, "A"), 12)
    (0.3, 0.9)
    """
    require(mass, Mass, "bel's mass")
    a = mass.model.canon(element).mask
    return math.fsum(v for x, v in mass.by_mask().items() if x & ~a == 0)


def pl(mass: Mass, element: ElementLike) -> float:
    """Pl(A) = Σ_{X ∩ A ≠ ∅} m(X), on the mass's model."""
    require(mass, Mass, "pl's mass")
    model = mass.model
    a = model.canon(element).mask
    return math.fsum(v for x, v in mass.by_mask().items() if model.canon_mask(x & a))


def _model(mass: Mass, model: Model | None) -> Model:
    require(mass, Mass, "the mass")
    if model is None:
        return mass.model
    if model != mass.model:
        raise ModelError(f"the mass lives on the {mass.model} model, not on {model}")
    return model


def _as_float(value: Real) -> float:
    try:
        return float(value)
    except OverflowError:   # an integer beyond any float
        return math.inf


def _card(model: Model, mask: int) -> int:
    return (mask & model.retained_mask).bit_count()


def _targets(mass: Mass, model: Model, elements: Iterable[ElementLike] | None) -> list[Element]:
    if elements is None:
        atoms = [model.canon(a) for a in mass.frame.atoms]
        return [a for a in atoms if not a.is_empty]
    return [model.canon(e) for e in require_elements(elements, "elements")]


def betp(mass: Mass, model: Model | None = None,
         elements: Iterable[ElementLike] | None = None) -> dict[Element, float]:
    """The generalized pignistic transformation BetP(A) = Σ_X C_M(X∩A)/C_M(X) m(X).

    Returns BetP of each of ``elements`` (default: the singletons the model keeps).

    >>> from dsmt.frame import Frame
    >>> f = Frame(("A", "B"))
    >>> m = Mass(f, {"A": 0.3, "A|B": 0.7}, Model.shafer(f))
    >>> {str(e): round(p, 6) for e, p in betp(m).items()}
    {'A': 0.65, 'B': 0.35}
    """
    model = _model(mass, model)
    out = {}
    for a in _targets(mass, model, elements):
        out[a] = math.fsum(
            v * _card(model, x & a.mask) / _card(model, x) for x, v in mass.by_mask().items())
    return out


def dsmp(mass: Mass, model: Model | None = None, epsilon: float = 0.001,
         elements: Iterable[ElementLike] | None = None) -> dict[Element, float]:
    """DSmP_ε(A) = Σ_Y m(Y) [Σ_{Z⊆A∩Y, C(Z)=1} m(Z) + ε C(A∩Y)] / [Σ_{Z⊆Y, C(Z)=1} m(Z) + ε C(Y)].

    Dezert & Smarandache, "A new probabilistic transformation of belief mass assignment"
    (Fusion 2008) and "An introduction to DSmT" section 5.2.  C is the DSm cardinality on
    the mass's model; with ε = 0 an element Y whose denominator vanishes is an error.

    >>> from dsmt.frame import Frame
    >>> f = Frame(("A", "B"))
    >>> m = Mass(f, {"A": 0.3, "B": 0.1, "A|B": 0.6}, Model.shafer(f))
    >>> {str(e): round(p, 6) for e, p in dsmp(m, epsilon=0).items()}
    {'A': 0.75, 'B': 0.25}
    """
    if isinstance(epsilon, bool) or not isinstance(epsilon, Real) or not (
            math.isfinite(_as_float(epsilon)) and epsilon >= 0):
        raise ParameterError(f"DSmP epsilon must be a finite number >= 0; got {excerpt(epsilon)}")
    model = _model(mass, model)
    values = mass.by_mask()
    unit = {x: v for x, v in values.items() if _card(model, x) == 1}

    def singles(within: int) -> float:
        return math.fsum(v for z, v in unit.items() if z & ~within == 0)

    denominators = {}
    for y in values:
        d = singles(y) + epsilon * _card(model, y)
        if d <= 0.0:
            raise ParameterError(
                f"DSmP with epsilon = {epsilon} is undefined: element {mass.frame.spell(y)} "
                "contains no element of cardinality 1 with mass; use epsilon > 0")
        denominators[y] = d
    out = {}
    for a in _targets(mass, model, elements):
        total = []
        for y, v in values.items():
            inter = model.canon_mask(a.mask & y)
            num = singles(inter) + epsilon * _card(model, inter)
            total.append(v * num / denominators[y])
        out[a] = math.fsum(total)
    return out
