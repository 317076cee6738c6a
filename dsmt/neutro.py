"""Neutrosophication: observer truths -> generalized basic belief assignment (SPEC section 3).

Reconstructed from the paper's Table 4 (the paper's Figure 3 is missing).  For truths t_h:
``m(Θ) = max(0, 1 - spread / c_total)``; the rest, ``R = 1 - m(Θ)``, is split in equal slots
over the unordered pairs {A, B}; with ``f = min(1, |t_A - t_B| / c_pair)`` a slot gives
``1 - f`` of itself to A|B and ``f`` to the larger of A and B.
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from numbers import Real

import numpy as np

from dsmt.errors import ParameterError, excerpt, require
from dsmt.frame import Element, Frame
from dsmt.mass import Mass

__all__ = [
    "C_TOTAL",
    "C_PAIR",
    "neutrosophy",
    "observer_masses",
    "obs_elements",
    "vacuous",
    "check_params",
    "check_truths",
    "truth_rows",
    "discount_values",
    "is_truth",
]

#: Default spread at which the total ignorance m(Θ) reaches 0 (SPEC section 3).
C_TOTAL = 0.125
#: Default pairwise difference at which a pair's slot goes wholly to the larger one.
C_PAIR = 0.5


def obs_elements(frame: Frame) -> tuple[Element, ...]:
    """The elements an observer can put mass on: singletons, pairwise unions, Θ (paper eq. 8).

    Pairs in order (0,1), (0,2), ..., (1,2), ...; duplicates (for n <= 2) listed once.

    >>> [str(e) for e in obs_elements(Frame(("Sp", "Pa", "Cy")))]
    ['Sp', 'Pa', 'Cy', 'Sp|Pa', 'Sp|Cy', 'Pa|Cy', 'Sp|Pa|Cy']
    """
    require(frame, Frame, "frame")
    atoms = frame.atoms
    listed = list(atoms) + [atoms[i] | atoms[j] for i, j in _pairs(frame.n)] + [frame.theta]
    out: list[Element] = []
    for e in listed:
        if e not in out:
            out.append(e)
    return tuple(out)


def _pairs(n: int) -> list[tuple[int, int]]:
    return list(itertools.combinations(range(n), 2))


def check_params(c_total: float, c_pair: float) -> tuple[float, float]:
    """Validate the neutrosophication parameters: finite numbers > 0."""
    out = []
    for name, value in (("c_total", c_total), ("c_pair", c_pair)):
        try:
            number = float(value) if isinstance(value, Real) and not isinstance(value, bool) else None
        except OverflowError:  # an integer too large for a float
            number = None
        if number is None or not (math.isfinite(number) and number > 0):
            raise ParameterError(f"parameter {name} must be a finite number > 0; "
                                 f"got {excerpt(value)}")
        out.append(number)
    return out[0], out[1]


def is_truth(value: object) -> bool:
    """Whether ``value`` is a truth: a real number (not a bool) in [0, 1] (SPEC section 2).

    The one definition of a valid truth; the array form is :func:`truth_rows`, and the
    generated numba check tests ``0.0 <= t <= 1.0``, which NaN fails, as here.

    >>> is_truth(0.5), is_truth(float("nan")), is_truth(True), is_truth(1.5)
    (True, False, False, False)
    """
    return (not isinstance(value, bool) and isinstance(value, Real)
            and 0.0 <= value <= 1.0)  # type: ignore[operator]


def check_truths(frame: Frame, truths: object, where: str = "observer") -> tuple[float, ...]:
    """One observer's truths in frame order as floats, or :class:`ParameterError` naming
    ``where`` and the hypothesis (SPEC section 2)."""
    require(frame, Frame, "frame")
    if isinstance(truths, (str, bytes)):
        values = None
    else:
        try:
            values = list(truths)  # type: ignore[call-overload]
        except TypeError:
            values = None
    if values is None:
        raise ParameterError(f"{where}: expected {frame.n} truths ({', '.join(frame.names)}) "
                             f"or null; got {excerpt(truths)}")
    if len(values) != frame.n:
        raise ParameterError(f"{where}: gives {len(values)} truths; expected {frame.n} "
                             f"({', '.join(frame.names)})")
    for name, v in zip(frame.names, values):
        if not is_truth(v):
            raise ParameterError(f"{where}: truth of {name} is {excerpt(v)}; "
                                 "expected a number in [0, 1]")
    return tuple(float(v) for v in values)  # type: ignore[arg-type]



def truth_rows(truths: np.ndarray, first: int = 0) -> np.ndarray:
    """The missing-observer mask ``(F, O)`` of truths ``(F, O, n)``: a row all NaN is a
    missing observer; any other row must hold truths in [0, 1] (else :class:`ParameterError`
    naming the first bad frame and observer, both from 1; ``first`` is the index of the
    array's first frame in a longer input).

    >>> truth_rows(np.array([[[0.5, 0.5], [np.nan, np.nan]]])).tolist()
    [[False, True]]
    >>> truth_rows(np.array([[[0.5, np.nan]]]))
    Traceback (most recent call last):
    dsmt.errors.ParameterError: frame 1, observer 1: truths [0.5, nan]; expected numbers in [0, 1] (a row of NaN marks a missing observer)
    """
    t = np.asarray(truths)
    nan = np.isnan(t)
    missing = nan.all(axis=2)
    with np.errstate(invalid="ignore"):
        wrong = ~((t >= 0.0) & (t <= 1.0)).all(axis=2) & ~missing
    if wrong.any():
        f, o = divmod(int(np.argmax(wrong.reshape(-1))), t.shape[1])
        raise ParameterError(bad_truths_message(first + f, o, t[f, o]))
    return missing


def bad_truths_message(frame: int, observer: int, truths: object) -> str:
    """The error of bad truths at ``frame``, ``observer`` (both from 0)."""
    return (f"frame {frame + 1}, observer {observer + 1}: truths "
            f"{np.asarray(truths).tolist()!r}; expected numbers in [0, 1] "
            "(a row of NaN marks a missing observer)")


def discount_values(masses: Sequence, alpha: float) -> tuple:
    """Shafer discounting (SPEC section 2) of masses over :func:`obs_elements` (Θ last):
    each times ``alpha``, ``1 - alpha`` added to Θ. Works on floats and numpy columns alike;
    :func:`dsmt.mass.discount` is the same on a :class:`~dsmt.mass.Mass`.

    >>> discount_values((0.5, 0.0, 0.5), 0.5)
    (0.25, 0.0, 0.75)
    """
    *rest, theta = masses
    return (*(x * alpha for x in rest), theta * alpha + (1.0 - alpha))


def _check_truths(frame: Frame, truths: Sequence[float]) -> list[float]:
    return list(check_truths(frame, truths))


def _raw(frame: Frame, truths: list[float], c_total: float, c_pair: float) -> dict[int, float]:
    """The masks and masses of SPEC section 3, in the order the batch kernel adds them."""
    n = frame.n
    pairs = _pairs(n)
    spread = max(truths) - min(truths)
    m_theta = max(0.0, 1.0 - spread / c_total)
    out: dict[int, float] = {frame.full_mask: 0.0}
    for h in range(n):
        out[frame.atom_mask(h)] = 0.0
    if pairs:
        slot = (1.0 - m_theta) / len(pairs)
        for a, b in pairs:
            union = frame.atom_mask(a) | frame.atom_mask(b)
            f = min(1.0, abs(truths[a] - truths[b]) / c_pair)
            larger = b if truths[b] > truths[a] else a
            out[union] = out.get(union, 0.0) + slot * (1.0 - f)
            out[frame.atom_mask(larger)] += slot * f
    out[frame.full_mask] += m_theta
    return out


def neutrosophy(frame: Frame, truths: Sequence[float] | None, c_total: float = C_TOTAL,
                c_pair: float = C_PAIR) -> Mass:
    """The observer's generalized belief assignment from its truths (SPEC section 3).

    ``truths`` gives one template-matching value in [0, 1] per hypothesis, in frame order;
    ``None`` (a missing observer) gives the vacuous mass.

    Examples
    --------
    The paper's Table 4 at t = 6.28 s, observer 1:

    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> m = neutrosophy(f, (0.4984, 0.4952, 0.4968))
    >>> {k: round(v, 4) for k, v in m.to_dict(obs_elements(f)).items()}  # doctest: +NORMALIZE_WHITESPACE
    {'Sp': 0.0001, 'Pa': 0.0, 'Cy': 0.0, 'Sp|Pa': 0.0085, 'Sp|Cy': 0.0085, 'Pa|Cy': 0.0085,
     'Sp|Pa|Cy': 0.9744}
    """
    require(frame, Frame, "frame")
    if truths is None:
        return vacuous(frame)
    c_total, c_pair = check_params(c_total, c_pair)
    return Mass.from_masks(frame, _raw(frame, _check_truths(frame, truths), c_total, c_pair))


def observer_masses(frame: Frame, truths: Sequence[float] | None, c_total: float = C_TOTAL,
                    c_pair: float = C_PAIR) -> dict[str, float]:
    """The observer's masses on every element of :func:`obs_elements`, zeros included.

    >>> observer_masses(Frame(("A", "B")), None)
    {'A': 0.0, 'B': 0.0, 'A|B': 1.0}
    """
    require(frame, Frame, "frame")
    return neutrosophy(frame, truths, c_total, c_pair).to_dict(obs_elements(frame))


def vacuous(frame: Frame) -> Mass:
    """The vacuous mass (all on Θ): what a missing observer contributes (SPEC section 2)."""
    require(frame, Frame, "frame")
    return Mass.vacuous(frame)
