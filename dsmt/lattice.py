"""The hyper-power set D^Θ of the free DSm model, enumerated for n <= 5 (SPEC section 1).

D^Θ is closed under ∪ and ∩ and its elements are the monotone Boolean functions of the n
hypotheses that are false on "no hypothesis" (the up-sets of Venn regions).  A monotone
function of n variables is a pair (f0, f1) of monotone functions of n - 1 variables with
f0 <= f1 (the cofactors at x_n = 0 and 1), which enumerates them directly instead of
closing under ∪/∩ pairwise: 2, 5, 19, 167, 7580 elements for n = 1..5 (∅ included).
"""
from __future__ import annotations

from functools import lru_cache

from dsmt.errors import ModelError, require
from dsmt.frame import Element, Frame

__all__ = ["hyperpower", "hyperpower_masks", "monotone_functions", "MAX_HYPERPOWER_N"]

#: D^Θ is listed for frames up to this size (n = 6 has 7 828 353 elements).
MAX_HYPERPOWER_N = 5


@lru_cache(maxsize=None)
def monotone_functions(n: int) -> tuple[int, ...]:
    """Truth tables of all monotone Boolean functions of ``n`` variables.

    A truth table is an int whose bit ``p`` is f at the point ``p`` (bit h of p = x_h).

    >>> len(monotone_functions(3))   # Dedekind number M(3)
    20
    """
    if n == 0:
        return (0b0, 0b1)
    half = 1 << (n - 1)
    lower = monotone_functions(n - 1)
    return tuple(f0 | (f1 << half) for f1 in lower for f0 in lower if f0 & ~f1 == 0)


@lru_cache(maxsize=None)
def hyperpower_masks(n: int) -> tuple[int, ...]:
    """Region masks of D^Θ for ``n`` hypotheses (unordered): functions with f(∅) = 0."""
    if not 1 <= n <= MAX_HYPERPOWER_N:
        raise ModelError(
            f"the hyper-power set is listed for 1 <= n <= {MAX_HYPERPOWER_N} hypotheses; "
            f"got n = {n}")
    return tuple(f >> 1 for f in monotone_functions(n) if not f & 1)


@lru_cache(maxsize=64)
def hyperpower(frame: Frame) -> tuple[Element, ...]:
    """All elements of D^Θ for ``frame``, ∅ first, then in canonical order.

    Examples
    --------
    >>> [len(hyperpower(Frame(tuple("ABCDE"[:n])))) for n in range(1, 6)]
    [2, 5, 19, 167, 7580]
    >>> [str(e) for e in hyperpower(Frame(("A", "B")))]
    ['∅', 'A', 'B', 'A|B', 'A&B']
    """
    require(frame, Frame, "hyperpower's frame", ModelError)
    masks = sorted(hyperpower_masks(frame.n), key=frame.sort_key)
    return tuple(frame.from_mask(m) for m in masks)
