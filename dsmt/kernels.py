"""Fast kernels of the pipeline for a frame of any n: neutrosophication and ``paper``/``classic`` fusion.

The same formulas as :mod:`dsmt.neutro` and :mod:`dsmt.rules` (SPEC sections 3-4, 10),
generated for the frame's n and written for speed: one generated body serves Python floats
(the single-frame path, about a microsecond) and numba; :func:`neutro_columns` is the same
operations over numpy columns (the batch path, no ``(F, O, K)`` temporaries). Fusion is straight-line
code generated once from :func:`dsmt.rules.product_table`: each output mass is
``Σ_i a_i · (Σ_j b_j)`` over the product slots landing on it, the inner sums shared. Only
numbers and our own names (``a0, b3, s1, ...``) enter the generated source. The scalar
neutrosophication (:func:`neutro_for`) is built from the same source as numba's.

>>> [round(x, 4) for x in neutro3(0.4984, 0.4952, 0.4968)]   # Table 4, 6.28 s, observer 1
[0.0001, 0.0, 0.0, 0.0085, 0.0085, 0.0085, 0.9744]
>>> from dsmt.frame import Frame
>>> k = kernels("paper")
>>> a = neutro3(0.9, 0.1, 0.2)
>>> fused = k.fuse(a, neutro3(0.8, 0.2, 0.1))
>>> round(fused[k.out_elements.index("Sp")], 4)
0.4444
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
import itertools
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from dsmt.errors import ParameterError
from dsmt.frame import Frame
from dsmt.neutro import C_PAIR, C_TOTAL, obs_elements
from dsmt.rules import product_table, target_elements

__all__ = ["neutro3", "neutro_for", "neutro_source", "neutro_columns", "Kernels", "kernels",
           "KERNEL_RULES", "FRAME3", "numba_source", "NUMBA_DECORATOR", "NUMBA_STRAIGHT_MAX_N",
           "exact_reciprocal"]

#: The frame of the paper (the default of :func:`kernels`).
FRAME3 = Frame(("Sp", "Pa", "Cy"))
#: The rules with generated kernels (``paper`` for n = 3 only, SPEC section 10).
KERNEL_RULES = ("paper", "classic")




def neutro_columns(columns: Sequence[np.ndarray], c_total: float = C_TOTAL,
                   c_pair: float = C_PAIR) -> list[np.ndarray]:
    """The neutrosophication over columns of truths, one column per hypothesis: the same
    operations as :func:`neutro_for`'s functions elementwise, in place where it can.

    >>> cols = neutro_columns([np.array([0.4984]), np.array([0.4952]), np.array([0.4968])])
    >>> [round(float(c[0]), 4) for c in cols]
    [0.0001, 0.0, 0.0, 0.0085, 0.0085, 0.0085, 0.9744]
    """
    t = list(columns)
    n = len(t)
    hi = np.maximum(t[0], t[1])
    lo = np.minimum(t[0], t[1])
    for c in t[2:]:
        np.maximum(hi, c, out=hi)
        np.minimum(lo, c, out=lo)
    theta = np.subtract(hi, lo, out=hi)
    theta /= c_total
    np.subtract(1.0, theta, out=theta)
    np.maximum(theta, 0.0, out=theta)
    slot = np.subtract(1.0, theta, out=lo)
    pairs = list(itertools.combinations(range(n), 2))
    slot /= len(pairs)
    s: list[Any] = [None] * n
    unions = []
    for a, b in pairs:
        ta, tb = t[a], t[b]
        f = np.subtract(ta, tb)
        np.abs(f, out=f)
        f /= c_pair
        np.minimum(f, 1.0, out=f)
        u = np.subtract(1.0, f)
        u *= slot
        unions.append(u)
        gain = np.multiply(slot, f, out=f)
        to_b = gain * (tb > ta)  # exact: gain or 0
        gain -= to_b             # exact: 0 or gain
        for h, g in ((b, to_b), (a, gain)):
            if s[h] is None:
                s[h] = g
            else:
                s[h] += g
    if n == 2:  # the one pair's union is Θ (obs_elements lists it once)
        return s + [unions[0] + theta]
    return s + unions + [theta]


@dataclass(frozen=True)
class Kernels:
    """The generated fusion functions of one rule on a frame of ``n`` hypotheses.

    ``fuse(a, b)`` fuses two observer masses (over :attr:`obs_elements`) into :attr:`out_elements`;
    ``fold(s, b)`` fuses a fused state with one more observer mass (``paper`` folds "classic,
    then coarsen" left to right); ``lift(a)`` is one source alone on the output elements.
    All work on floats and on numpy columns alike.
    """

    rule: str
    n: int
    obs_elements: tuple[str, ...]
    out_elements: tuple[str, ...]
    fuse: Callable[[Sequence[Any], Sequence[Any]], tuple[Any, ...]]
    fold: Callable[[Sequence[Any], Sequence[Any]], tuple[Any, ...]]
    lift: Callable[[Sequence[Any]], tuple[Any, ...]]
    source: str
    #: ``supports[k - 1]``: the indices of :attr:`out_elements` that the fusion of ``k``
    #: observers can make non-zero (:func:`supports`); the last serves every larger ``k``.
    supports: tuple[tuple[int, ...], ...] = ()

    def support(self, count: int) -> tuple[int, ...]:
        """The output indices ``count`` fused observers can make non-zero: every other
        output of :attr:`fuse`, :attr:`fold` and :attr:`lift` is exactly ``+0.0`` for
        non-negative finite masses (a valid truth's, SPEC section 3).

        >>> k = kernels("classic", ("A", "B", "C", "D"))
        >>> [len(k.support(c)) for c in (1, 2, 3, 9)], len(k.out_elements)
        ([11, 44, 86, 113], 166)
        """
        return self.supports[min(max(count, 1), len(self.supports)) - 1]


def _slot_groups(table: Sequence[Sequence[int]], n_left: int, n_right: int, n_out: int
                 ) -> tuple[list[tuple[int, ...]], list[list[tuple[int, int, int]]]]:
    """The sums of products of ``out[e] = Σ_i a_i · Σ_{j: table[i][j] = e} b_j``, once for both
    generated forms (straight-line and table-driven): the shared inner sums (tuples of ``j``
    of more than one slot, first-seen order) and per output ``e`` its terms ``(i, kind, k)``
    in ``i`` order: ``kind`` 0 is ``a_i · b_k``, 1 is ``a_i · sums[k]``."""
    sums: dict[tuple[int, ...], int] = {}
    terms: list[list[tuple[int, int, int]]] = [[] for _ in range(n_out)]
    for i in range(n_left):
        groups: dict[int, list[int]] = {}
        for j in range(n_right):
            groups.setdefault(int(table[i][j]), []).append(j)
        for e, js in groups.items():
            key = tuple(js)
            if len(js) == 1:
                terms[e].append((i, 0, js[0]))
            else:
                terms[e].append((i, 1, sums.setdefault(key, len(sums))))
    return list(sums), terms


def supports(first: Sequence[Sequence[int]], later: Sequence[Sequence[int]],
             alone: Sequence[int]) -> tuple[tuple[int, ...], ...]:
    """The output indices that 1, 2, 3, ... fused observers can make non-zero, from the
    product tables of ``lift`` (``alone``), ``fuse`` (``first``) and ``fold`` (``later``):
    where a product of possibly non-zero masses lands, up to the fixed point (listed last).
    Every other output of the generated kernels has no term, or only terms ``a_i · x`` with
    ``a_i`` an exact zero: it is ``+0.0``. With Θ among the observer elements each support
    holds the one before (a mass times m(Θ) stays where it is).

    >>> from dsmt.frame import Frame
    >>> [len(s) for s in kernels("classic").supports]   # n = 3: 7, 16, then all 18
    [7, 16, 18]
    """
    levels = [tuple(sorted({int(e) for e in alone}))]
    levels.append(tuple(sorted({int(e) for row in first for e in row})))
    while True:
        nxt = tuple(sorted({int(e) for i in levels[-1] for e in later[i]}))
        if nxt == levels[-1]:
            return tuple(levels)
        levels.append(nxt)


def _sum_of_products(name: str, table: Sequence[Sequence[int]], n_left: int, n_right: int,
                     n_out: int) -> str:
    """Straight-line source of ``name(a, b)``: out[e] = Σ_i a_i · Σ_{j: table[i][j] = e} b_j.

    Each output is accumulated in statements (``oE = a0 * s0``, ``oE += a2 * b1``), left to
    right in ``i``: the same additions in the same order as one long sum, without the deep
    expression trees that a large frame's long sums would make (numba recurses on them)."""
    lines = [f"def {name}(a, b):",
             f"    {', '.join(f'a{i}' for i in range(n_left))}, = a",
             f"    {', '.join(f'b{j}' for j in range(n_right))}, = b"]
    sums, terms = _slot_groups(table, n_left, n_right, n_out)
    lines += [f"    s{g} = {' + '.join(f'b{j}' for j in js)}" for g, js in enumerate(sums)]
    for e, t in enumerate(terms):
        if not t:
            lines.append(f"    o{e} = 0.0 * a0")
            continue
        x = [f"a{i} * {'bs'[kind]}{k}" for i, kind, k in t]
        lines.append(f"    o{e} = {x[0]}")
        lines += [f"    o{e} += {y}" for y in x[1:]]
    lines.append("    return (" + ", ".join(f"o{e}" for e in range(n_out)) + ",)")
    return "\n".join(lines) + "\n"


def _int_array(values: Sequence[int]) -> str:
    return f"np.array([{', '.join(str(int(v)) for v in values)}], dtype=np.int64)"


def _table_source(name: str, table: Sequence[Sequence[int]], n_left: int, n_right: int,
                  n_out: int) -> str:
    """Table-driven numba source of the same ``name(a, b)`` as :func:`_sum_of_products` for
    large frames (its straight-line form for n = 4 takes numba minutes to compile): the
    product table as index arrays, a loop over the left masses that are not zero and, for
    each, over its ``(e, slot)`` pairs: ``out[e] += a_i * v[slot]`` where ``v`` is ``b``
    followed by the shared inner sums. Each ``out[e]`` gets the same terms in the same order
    as the straight-line form; a skipped ``a_i = 0`` term is ``+0.0``, so for finite
    non-negative masses (every valid truth's) the results are the same to the last bit.
    Takes and returns tuples, as the straight-line form (the fast paths keep each frame's
    masses in registers; only this loop reads ``a`` by a computed index)."""
    sums, terms = _slot_groups(table, n_left, n_right, n_out)
    rows: list[list[tuple[int, int]]] = [[] for _ in range(n_left)]
    for e, t in enumerate(terms):
        for i, kind, k in t:
            rows[i].append((e, k if kind == 0 else n_right + k))
    sum_ptr = [0]
    for js in sums:
        sum_ptr.append(sum_ptr[-1] + len(js))
    row_ptr = [0]
    for r in rows:
        row_ptr.append(row_ptr[-1] + len(r))
    p = f"_{name.upper()}_"
    return (f"{p}SUM_PTR = {_int_array(sum_ptr)}\n"
            f"{p}SUM_J = {_int_array([j for js in sums for j in js])}\n"
            f"{p}ROW_PTR = {_int_array(row_ptr)}\n"
            f"{p}OUT = {_int_array([e for r in rows for e, _ in r])}\n"
            f"{p}SLOT = {_int_array([v for r in rows for _, v in r])}\n"
            f"def {name}(a, b):\n"
            f"    v = np.empty({n_right + len(sums)})\n"
            f"    for j in range({n_right}):\n"
            f"        v[j] = b[j]\n"
            f"    for g in range({len(sums)}):\n"
            f"        lo = {p}SUM_PTR[g]\n"
            f"        x = b[{p}SUM_J[lo]]\n"
            f"        for q in range(lo + 1, {p}SUM_PTR[g + 1]):\n"
            f"            x += b[{p}SUM_J[q]]\n"
            f"        v[{n_right} + g] = x\n"
            f"    out = np.zeros({n_out})\n"
            f"    for i in range({n_left}):\n"
            f"        ai = a[i]\n"
            f"        if ai != 0.0:\n"
            f"            for q in range({p}ROW_PTR[i], {p}ROW_PTR[i + 1]):\n"
            f"                out[{p}OUT[q]] += ai * v[{p}SLOT[q]]\n"
            f"    return ({''.join(f'out[{e}], ' for e in range(n_out))})\n")


def _lift_source(index: Sequence[int], n_left: int, n_out: int) -> str:
    where: dict[int, list[int]] = {}
    for i, e in enumerate(index):
        where.setdefault(int(e), []).append(i)
    outs = [" + ".join(f"a{i}" for i in where[e]) if e in where else "0.0 * a0"
            for e in range(n_out)]
    return (f"def lift(a):\n    {', '.join(f'a{i}' for i in range(n_left))}, = a\n"
            f"    return ({', '.join(outs)},)\n")


def _frame_of(frame: Frame | Sequence[str] | None) -> Frame:
    if frame is None:
        return FRAME3
    if isinstance(frame, Frame):
        return frame
    if isinstance(frame, (str, bytes)) or not isinstance(frame, Sequence):
        raise ParameterError(f"kernels: expected a Frame or a sequence of hypothesis ids; "
                             f"got {frame!r}")
    return Frame(tuple(frame))


def kernels(rule: str = "paper", frame: Frame | Sequence[str] | None = None) -> Kernels:
    """The :class:`Kernels` of ``rule`` (``paper`` or ``classic``) for ``frame`` (default the
    paper's Sp, Pa, Cy; any n >= 2 for ``classic``, n = 3 for ``paper``), generated once."""
    f = _frame_of(frame)
    if rule not in KERNEL_RULES:
        raise ParameterError(f"kernels: rule {rule!r} has no generated kernels; "
                             f"expected one of {', '.join(KERNEL_RULES)}")
    if f.n < 2:
        raise ParameterError(f"kernels: a frame of at least 2 hypotheses; got {f.n}")
    if rule == "paper" and f.n != 3:
        raise ParameterError(f"rule paper is defined for frames of 3 hypotheses; this frame has "
                             f"{f.n} ({', '.join(f.names)}): use classic")
    return _kernels(rule, f.names)


@lru_cache(maxsize=16)
def _tables(rule: str, names: tuple[str, ...]) -> tuple[tuple[str, ...], tuple[str, ...], Any,
                                                         Any, list[int]]:
    """The observer and output elements, the product tables of ``fuse`` and ``fold`` and the
    output index of each observer element alone (``lift``): what every kernel form reads."""
    frame = Frame(names)
    obs = obs_elements(frame)
    out = target_elements(frame, rule)
    first = product_table(frame, obs, rule, right=obs, out=out)
    later = product_table(frame, out, rule, right=obs, out=out)
    alone = [int(row[-1]) for row in product_table(frame, obs, rule, right=[frame.theta], out=out)]
    return tuple(map(str, obs)), tuple(map(str, out)), first, later, alone


@lru_cache(maxsize=16)
def _kernels(rule: str, names: tuple[str, ...]) -> Kernels:
    obs, out, first, later, alone = _tables(rule, names)
    source = (_sum_of_products("fuse", first, len(obs), len(obs), len(out))
              + _sum_of_products("fold", later, len(out), len(obs), len(out))
              + _lift_source(alone, len(obs), len(out)))
    namespace: dict[str, Any] = {"__builtins__": {}}
    exec(compile(source, f"<dsmt generated {rule} kernels n={len(names)}>", "exec"),  # noqa: S102
         namespace)
    return Kernels(rule, len(names), obs, out, namespace["fuse"], namespace["fold"],
                   namespace["lift"], source, supports(first, later, alone))


#: The decorator :func:`numba_source` puts on each function.
NUMBA_DECORATOR = "@njit(cache=True, error_model='numpy', nogil=True)"

#: One pair's block of the neutrosophication (SPEC section 3): ``@OP@`` is ``/`` (divide by
#: ``c_pair``) or ``*`` (multiply by its reciprocal: when ``c_total`` and ``c_pair`` are powers
#: of two, the defaults 0.125 and 0.5, the reciprocals are exact and ``x * (1/c)`` is the same
#: correctly rounded number as ``x / c``, without the slow divisions).
_PAIR = """\
    f = abs(t@A@ - t@B@) @OP@ c_pair
    if f > 1.0:
        f = 1.0
    u@A@_@B@ = slot * (1.0 - f)
    if t@B@ > t@A@:
        s@B@ += slot * f
    else:
        s@A@ += slot * f
"""


def neutro_source(n: int, name: str = "neutro", op: str = "/", defaults: bool = False) -> str:
    """Straight-line source of SPEC section 3 for ``n`` truths: ``name(t0, ..., c_total,
    c_pair)`` returns the masses over :func:`dsmt.neutro.obs_elements` (singletons, pair unions
    in ``itertools.combinations`` order, Θ), the additions in :func:`dsmt.neutro.neutrosophy`'s
    order, so the values are equal. ``op`` ``*`` takes the reciprocals of ``c_total`` and
    ``c_pair`` (see :func:`exact_reciprocal`).

    >>> print(neutro_source(2).splitlines()[0])
    def neutro(t0, t1, c_total, c_pair):
    """
    if not isinstance(n, int) or n < 2:
        raise ParameterError(f"the kernels need a frame of at least 2 hypotheses; got {n!r}")
    ts = [f"t{i}" for i in range(n)]
    pairs = list(itertools.combinations(range(n), 2))
    tail = f"c_total={C_TOTAL!r}, c_pair={C_PAIR!r}" if defaults else "c_total, c_pair"
    lines = [f"def {name}({', '.join(ts)}, {tail}):",
             "    hi = t0 if t0 > t1 else t1",
             *(f"    hi = t{i} if t{i} > hi else hi" for i in range(2, n)),
             "    lo = t0 if t0 < t1 else t1",
             *(f"    lo = t{i} if t{i} < lo else lo" for i in range(2, n)),
             f"    theta = 1.0 - (hi - lo) {op} c_total",
             "    if theta < 0.0:",
             "        theta = 0.0",
             f"    slot = (1.0 - theta) / {len(pairs)}",
             *(f"    s{i} = 0.0" for i in range(n))]
    body = "\n".join(lines) + "\n" + "".join(
        _PAIR.replace("@A@", str(a)).replace("@B@", str(b)).replace("@OP@", op) for a, b in pairs)
    if n == 2:  # the one pair's union is Θ (obs_elements lists it once)
        outs = ["s0", "s1", "u0_1 + theta"]
    else:
        outs = [f"s{i}" for i in range(n)] + [f"u{a}_{b}" for a, b in pairs] + ["0.0 + theta"]
    return body + f"    return {', '.join(outs)}\n"


@lru_cache(maxsize=16)
def neutro_for(n: int) -> Callable[..., tuple[float, ...]]:
    """The pure-Python neutrosophication of ``n`` truths, ``f(t0, ..., c_total=0.125,
    c_pair=0.5)``, from the same source as numba's (:func:`neutro_source`)."""
    namespace: dict[str, Any] = {"__builtins__": {"abs": abs}}
    exec(compile(neutro_source(n, defaults=True), f"<dsmt generated neutro n={n}>", "exec"),  # noqa: S102
         namespace)
    fn = namespace["neutro"]
    fn.__module__ = __name__
    fn.__qualname__ = fn.__name__ = f"neutro{n}"
    fn.__doc__ = (f"SPEC section 3 for {n} truths, as the masses over "
                  ":func:`dsmt.neutro.obs_elements` (generated by :func:`neutro_for`).")
    return fn


#: The neutrosophication of three truths (the paper's frame):
#: ``neutro3(t0, t1, t2, c_total=0.125, c_pair=0.5)``.
neutro3 = neutro_for(3)


#: The largest n whose numba ``fold`` is straight-line code (:func:`_sum_of_products`, the
#: fastest form); larger frames get the table-driven loop (:func:`_table_source`), which
#: numba compiles in seconds where the straight-line n = 4 form takes minutes (``fuse`` and
#: ``lift``, one product table of observer masses, stay straight-line for every n).
NUMBA_STRAIGHT_MAX_N = 3


def numba_source(rule: str = "paper", frame: Frame | Sequence[str] | None = None,
                 decorator: str = NUMBA_DECORATOR, inline: Sequence[str] = ()) -> str:
    """numba-compilable source of ``neutro(t0, ..., c_total, c_pair)``, ``neutror(t0, ...,
    1 / c_total, 1 / c_pair)`` (only for powers of two, see :func:`exact_reciprocal`) and the
    ``fuse(a, b)``, ``fold(s, b)``, ``lift(a)`` of :func:`kernels` for the frame (default the
    paper's), each under ``decorator``. The caller provides ``njit`` and ``np``. Up to
    :data:`NUMBA_STRAIGHT_MAX_N` the fusion is the straight-line source of
    :attr:`Kernels.source`; above it ``fold`` is table-driven (:func:`_table_source`), with
    equal values. All three take and return tuples (a frame's masses stay in registers).
    The functions named in ``inline`` also get ``inline='always'`` (numba then compiles them
    into each caller: the caller's stores of a few of ``fuse``'s outputs cost no tuple of all).

    >>> "np.array" in numba_source("classic", ("A", "B", "C", "D"))
    True
    """
    k = kernels(rule, frame)
    fusion = k.source
    if k.n > NUMBA_STRAIGHT_MAX_N:
        obs, out, first, later, alone = _tables(rule, _frame_of(frame).names)
        fusion = (_sum_of_products("fuse", first, len(obs), len(obs), len(out))
                  + _table_source("fold", later, len(out), len(obs), len(out))
                  + _lift_source(alone, len(obs), len(out)))
    text = (neutro_source(k.n, "neutro", "/") + neutro_source(k.n, "neutror", "*") + fusion)
    inlined = decorator[:-1] + ", inline='always')" if "inline=" not in decorator else decorator
    return "".join(f"{inlined if line[4:line.index('(')] in inline else decorator}\n{line}"
                   if line.startswith("def ") else line
                   for line in text.splitlines(keepends=True))


def exact_reciprocal(c: float) -> float | None:
    """``1 / c`` when it is exact (``c`` a positive power of two), else None."""
    import math

    if not (math.isfinite(c) and c > 0.0) or math.frexp(c)[0] != 0.5:
        return None
    r = 1.0 / c
    return r if math.isfinite(r) and r * c == 1.0 else None
