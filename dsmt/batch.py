"""Numpy versions of neutrosophication and of the ``paper``/``classic`` rules (SPEC section 4).

Arrays hold many frames at once: truths ``(F, O, n)`` -> observer masses ``(F, O, K)`` over
:func:`batch_obs_elements` -> fused masses ``(F, E)`` over :func:`batch_elements`.  The
rules run as sums of products through a :func:`dsmt.rules.product_table` computed once per
frame.  An observer row containing NaN is missing and counts as the vacuous mass.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from dsmt.errors import ParameterError
from dsmt.frame import Element, Frame
from dsmt.neutro import C_PAIR, C_TOTAL, _pairs, check_params, obs_elements, truth_rows
from dsmt.rules import product_table, target_elements

__all__ = [
    "DEFAULT_FRAME",
    "OBS_ELEMENTS",
    "batch_obs_elements",
    "batch_elements",
    "neutrosophy_batch",
    "combine_batch",
]

#: The frame of the paper: sphere, parallelepiped, cylinder (SPEC section 1).
DEFAULT_FRAME = Frame(("Sp", "Pa", "Cy"))
#: Observer element order of the default frame (paper equation 8).
OBS_ELEMENTS: tuple[str, ...] = tuple(str(e) for e in obs_elements(DEFAULT_FRAME))

_CHUNK = 8192


def batch_obs_elements(frame: Frame = DEFAULT_FRAME) -> tuple[Element, ...]:
    """The order of the last axis of :func:`neutrosophy_batch`'s result."""
    return obs_elements(frame)


def batch_elements(rule: str = "paper", frame: Frame = DEFAULT_FRAME) -> tuple[Element, ...]:
    """The order of the last axis of :func:`combine_batch`'s result.

    >>> [str(e) for e in batch_elements("paper")][:8]
    ['Sp', 'Pa', 'Cy', 'Sp|Pa', 'Sp|Cy', 'Pa|Cy', 'Sp|Pa|Cy', 'Sp&Pa']
    """
    return target_elements(frame, rule)


def _slots(n: int) -> tuple[list[int], list[int], int]:
    """Indices into the K observer elements: of each atom, of each pair's union, of Θ."""
    frame = Frame(tuple(f"h{i}" for i in range(n)))
    order = {e.mask: i for i, e in enumerate(obs_elements(frame))}
    atoms = [order[frame.atom_mask(h)] for h in range(n)]
    unions = [order[frame.atom_mask(a) | frame.atom_mask(b)] for a, b in _pairs(n)]
    return atoms, unions, order[frame.full_mask]


def _float_array(value: object, name: str) -> np.ndarray:
    """``value`` as a float array, or a :class:`ParameterError` naming ``name``."""
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ParameterError(f"{name} must be an array of numbers; got {type(value).__name__} "
                             f"({exc})") from None


def neutrosophy_batch(truths: np.ndarray, c_total: float = C_TOTAL,
                      c_pair: float = C_PAIR) -> np.ndarray:
    """SPEC section 3 over an array of truths ``(F, O, n)`` -> masses ``(F, O, K)``.

    Equal to :func:`dsmt.neutro.neutrosophy` frame by frame; a row all NaN is a missing
    observer (vacuous), any other value outside [0, 1] an error (:func:`dsmt.neutro.truth_rows`).

    Examples
    --------
    >>> m = neutrosophy_batch(np.array([[[0.4984, 0.4952, 0.4968], [np.nan] * 3]]))
    >>> m.shape, np.round(m[0, 0], 4).tolist(), m[0, 1].tolist()
    ((1, 2, 7), [0.0001, 0.0, 0.0, 0.0085, 0.0085, 0.0085, 0.9744], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    """
    c_total, c_pair = check_params(c_total, c_pair)
    t = _float_array(truths, "truths")
    if t.ndim != 3 or t.shape[2] < 1:
        raise ParameterError(
            f"truths must be an array of shape (frames, observers, hypotheses); got {t.shape}")
    missing = truth_rows(t)
    n = t.shape[2]
    t = np.where(missing[..., None], 0.5, t)
    atoms, unions, theta = _slots(n)
    k = len(obs_elements(Frame(tuple(f"h{i}" for i in range(n)))))
    out = np.zeros(t.shape[:2] + (k,))
    pairs = _pairs(n)
    spread = t.max(axis=2) - t.min(axis=2)
    m_theta = np.maximum(0.0, 1.0 - spread / c_total)
    if pairs:
        slot = (1.0 - m_theta) / len(pairs)
        for (a, b), u in zip(pairs, unions):
            ta, tb = t[..., a], t[..., b]
            f = np.minimum(1.0, np.abs(ta - tb) / c_pair)
            out[..., u] += slot * (1.0 - f)
            gain = slot * f
            b_larger = tb > ta
            out[..., atoms[b]] += np.where(b_larger, gain, 0.0)
            out[..., atoms[a]] += np.where(b_larger, 0.0, gain)
    out[..., theta] += m_theta
    out[missing] = 0.0
    out[..., theta][missing] = 1.0
    return out


@lru_cache(maxsize=32)
def _one_hot(frame: Frame, rule: str, left: str) -> tuple[np.ndarray, int]:
    """(L*K, E) matrix sending each product slot to its output element."""
    obs = obs_elements(frame)
    out = target_elements(frame, rule)
    left_elements = obs if left == "obs" else out
    table = np.array(product_table(frame, left_elements, rule, right=obs, out=out),
                     dtype=np.intp)
    hot = np.zeros((table.size, len(out)))
    hot[np.arange(table.size), table.ravel()] = 1.0
    return hot, len(out)


def combine_batch(masses: np.ndarray, rule: str = "paper",
                  frame: Frame = DEFAULT_FRAME) -> np.ndarray:
    """Fuse observer masses ``(F, O, K)`` with ``paper`` or ``classic`` -> ``(F, E)``.

    The last axis follows :func:`batch_elements`; ``paper`` folds "classic, then coarsen"
    over the observers left to right (SPEC section 4).  Equal to :func:`dsmt.rules.combine`.

    Examples
    --------
    >>> m = neutrosophy_batch(np.array([[[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]]))
    >>> fused = combine_batch(m, "paper")
    >>> fused.shape, round(float(fused.sum()), 12)
    ((1, 15), 1.0)
    """
    if rule not in ("paper", "classic"):
        raise ParameterError(f"combine_batch supports rules 'paper' and 'classic'; got {rule!r}")
    obs = obs_elements(frame)
    m = _float_array(masses, "masses")
    if m.ndim != 3 or m.shape[2] != len(obs) or m.shape[1] < 1:
        raise ParameterError(
            f"masses must have shape (frames, observers >= 1, {len(obs)}) over "
            f"{', '.join(map(str, obs))}; got {m.shape}")
    missing = np.isnan(m).any(axis=2)
    if missing.any():
        m = m.copy()
        m[missing] = 0.0
        m[..., len(obs) - 1][missing] = 1.0
    first, size = _one_hot(frame, rule, "obs")
    later, _ = _one_hot(frame, rule, "out")
    out_elements = target_elements(frame, rule)
    index = {e.mask: i for i, e in enumerate(out_elements)}
    frames = m.shape[0]
    result = np.empty((frames, size))
    for start in range(0, frames, _CHUNK):
        chunk = m[start:start + _CHUNK]
        if chunk.shape[1] == 1:
            state = np.zeros((chunk.shape[0], size))
            for j, e in enumerate(obs):
                state[:, index[e.mask]] = chunk[:, 0, j]
        else:
            prod = chunk[:, 0, :, None] * chunk[:, 1, None, :]
            state = prod.reshape(len(chunk), -1) @ first
            for o in range(2, chunk.shape[1]):
                prod = state[:, :, None] * chunk[:, o, None, :]
                state = prod.reshape(len(chunk), -1) @ later
        result[start:start + _CHUNK] = state
    return result
