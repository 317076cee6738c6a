"""Incidence matrix, and the minimal semi-positive P- and T-invariants of a flat net.

A P-invariant is a weighting ``y >= 0`` of the places with ``y · C = 0`` (``C[p, t] = out(t,
p) - in(t, p)``): the weighted token sum ``y · M`` is the same in every reachable marking (for
a mutex ``crit1 + crit2 + lock = 1``). A T-invariant is ``x >= 0`` with ``C · x = 0``: firing
each transition ``x[t]`` times leads back to the same marking. Read and inhibitor arcs move no
tokens, so they are not in ``C``. Computed by the Farkas algorithm (Martinez and Silva 1982)
on integer rows, keeping only minimal supports; the work is bounded (:data:`MAX_ROWS`,
:data:`MAX_CELLS`), beyond which :class:`InvariantLimit` is a one-line refusal.
"""
from __future__ import annotations

from collections.abc import Mapping
import numpy as np

from petri.errors import PetriError
from petri._common import as_flat
from petri.model import FlatNet, Net
from petri.semantics import effect

__all__ = ["incidence_matrix", "farkas", "p_invariants", "t_invariants", "invariant_text",
           "InvariantLimit", "MAX_ROWS", "MAX_CELLS"]

MAX_ROWS = 20_000
"""Most intermediate rows the Farkas algorithm keeps before it refuses."""
MAX_CELLS = 250_000
"""Largest incidence matrix (e.g. 500 places x 500 transitions) whose invariants are computed
(the elimination works on dense rows; a chain of 1,500 transitions took two minutes)."""


class InvariantLimit(PetriError, ValueError):
    """The invariants would take more work than :data:`MAX_ROWS` or :data:`MAX_CELLS` allow."""


def incidence_matrix(flat: FlatNet | Net) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray]:
    """The incidence matrix of ``flat``: ``(places, transitions, C)``, rows and columns in
    file order, entries tokens produced minus tokens consumed.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...                (FlatTransition("n/t", {"a": 1}, {"b": 2}, None),), {}, {})
    >>> places, transitions, c = incidence_matrix(flat)
    >>> places, transitions, c.tolist()
    (('a', 'b'), ('n/t',), [[-1], [2]])
    """
    flat = as_flat(flat)
    places = tuple(flat.places)
    transitions = tuple(t.path for t in flat.transitions)
    row = {p: i for i, p in enumerate(places)}
    matrix = np.zeros((len(places), len(transitions)), dtype=np.int64)
    for j, t in enumerate(flat.transitions):  # the change a firing makes (the one definition)
        for p, d in effect(t).items():
            matrix[row[p], j] = d
    return places, transitions, matrix


def farkas(matrix: np.ndarray, *, max_rows: int = MAX_ROWS) -> list[dict[int, int]]:
    """The minimal-support semi-positive solutions ``y >= 0`` of ``y @ matrix = 0``, each
    ``{row index: weight}`` with coprime weights, sorted by support. Columns are eliminated
    cheapest first by positive combinations of rows (``int64`` while the numbers stay small,
    Python integers beyond, so weights never overflow).

    Examples
    --------
    >>> farkas(np.array([[-1], [1]]))
    [{0: 1, 1: 1}]
    >>> farkas(np.array([[1, 0], [0, 1]]))
    []
    >>> farkas(np.array([[-1, 1], [1, -1], [-2, 2], [0, 0]]))
    [{0: 1, 1: 1}, {1: 2, 2: 1}, {3: 1}]
    """
    a = np.asarray(matrix)
    n = a.shape[0]
    if a.size > MAX_CELLS:
        raise InvariantLimit(f"invariants: the incidence matrix has {a.shape[0]} x "
                             f"{a.size // max(n, 1)} entries, above the limit of {MAX_CELLS:,} "
                             "(petri.invariants.MAX_CELLS); they are not computed for a net this large")
    rest = a.reshape(n, -1).astype(np.int64) if n else np.zeros((0, 0), np.int64)
    rest = rest[:, np.any(rest != 0, axis=0)]
    weights = np.eye(n, dtype=np.int64)
    supports = [1 << i for i in range(n)]
    while rest.shape[1]:
        sign = np.sign(rest)
        pos_n, neg_n = (sign > 0).sum(axis=0), (sign < 0).sum(axis=0)
        col = int(np.argmin(pos_n * neg_n - pos_n - neg_n))
        pos, neg = np.flatnonzero(sign[:, col] > 0), np.flatnonzero(sign[:, col] < 0)
        keep = np.flatnonzero(sign[:, col] == 0)
        if len(pos) * len(neg) > max_rows * 50:
            raise InvariantLimit(_limit_message(max_rows))
        pairs = []
        for i in pos:
            for j in neg:
                support = supports[i] | supports[j]
                if not any((s & ~support) == 0  # else it contains another row's: not minimal
                           for k, s in enumerate(supports) if k != i and k != j):
                    pairs.append((i, j))
        i_s, j_s = np.array(pairs, np.int64).reshape(-1, 2).T
        fi, fj = -rest[j_s, col][:, None], rest[i_s, col][:, None]
        new_rest = fi * rest[i_s] + fj * rest[j_s]
        new_w = fi * weights[i_s] + fj * weights[j_s]
        g = np.gcd.reduce(np.concatenate([new_rest, new_w], axis=1), axis=1)[:, None]
        g[g == 0] = 1
        rest = np.concatenate([rest[keep], new_rest // g])
        weights = np.concatenate([weights[keep], new_w // g])
        supports = [supports[k] for k in keep] + [supports[i] | supports[j] for i, j in pairs]
        order = [*range(len(keep)), *_minimal(supports[len(keep):], len(keep))]
        rest, weights = np.delete(rest[order], col, axis=1), weights[order]
        supports = [supports[k] for k in order]
        if len(supports) > max_rows:
            raise InvariantLimit(_limit_message(max_rows))
        if weights.dtype != object and weights.size and (
                np.abs(weights).max() > 1 << 30 or (rest.size and np.abs(rest).max() > 1 << 30)):
            rest, weights = rest.astype(object), weights.astype(object)
    out = [{int(i): int(weights[r, i]) for i in np.flatnonzero(weights[r])}
           for r in range(len(supports))]
    return sorted(out, key=sorted)


def _minimal(new: list[int], offset: int) -> list[int]:
    """``offset`` + the indices of the ``new`` supports that contain no other new one (one of
    each equal support), in order. A kept row contains no new one: it would contain a row the
    new one combines, and the rows were minimal."""
    fresh: list[int] = []
    for k in sorted(range(len(new)), key=lambda k: (new[k].bit_count(), k)):
        if not any((new[j] & ~new[k]) == 0 for j in fresh):
            fresh.append(k)
    return [offset + k for k in sorted(fresh)]


def _limit_message(max_rows: int) -> str:
    return (f"invariants: more than {max_rows} intermediate rows in the Farkas algorithm; "
            "the net has too many minimal invariants to list (raise max_rows to try harder)")


def p_invariants(flat: FlatNet | Net, *, max_rows: int = MAX_ROWS) -> list[dict[str, int]]:
    """The minimal semi-positive P-invariants of ``flat``, each ``{place: weight}``.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...                (FlatTransition("n/t", {"a": 1}, {"b": 1}, None),), {}, {})
    >>> p_invariants(flat)
    [{'a': 1, 'b': 1}]
    """
    places, _, matrix = incidence_matrix(flat)
    return [{places[i]: w for i, w in y.items()} for y in farkas(matrix, max_rows=max_rows)]


def t_invariants(flat: FlatNet | Net, *, max_rows: int = MAX_ROWS) -> list[dict[str, int]]:
    """The minimal semi-positive T-invariants of ``flat``, each ``{transition path: count}``.

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 1}, None),
    ...                 FlatTransition("n/back", {"b": 1}, {"a": 1}, None)), {}, {})
    >>> t_invariants(flat)
    [{'n/go': 1, 'n/back': 1}]
    """
    _, transitions, matrix = incidence_matrix(flat)
    return [{transitions[i]: w for i, w in y.items()} for y in farkas(matrix.T, max_rows=max_rows)]


def invariant_text(invariant: Mapping[str, int], marking: Mapping[str, int] | None = None) -> str:
    """A P-invariant as an equation with the token count it keeps in ``marking`` (place ->
    tokens): ``crit1 + crit2 + lock = 1``; without a marking the sum alone.

    >>> invariant_text({"crit1": 1, "crit2": 1, "lock": 1}, {"lock": 1})
    'crit1 + crit2 + lock = 1'
    >>> invariant_text({"a": 2, "b": 1})
    '2*a + b'
    """
    terms = " + ".join(p if w == 1 else f"{w}*{p}" for p, w in invariant.items())
    if marking is None:
        return terms
    total = sum(w * int(marking.get(p, 0)) for p, w in invariant.items())
    return f"{terms} = {total}"
