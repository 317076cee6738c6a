"""Combination rules of DSmT and their models (SPEC section 4; paper equations 4 and 9-21).

``combine(masses, rule, model, empty)`` fuses k >= 1 sources:

============  ==============================  ==============================================
rule          sources live on                 result lives on
============  ==============================  ==============================================
``classic``   the free model (no constraint)  the free model (DSmC, associative)
``paper``     the free model, n = 3           free, each θi ∪ (θj ∩ θk) coarsened to θi
``hybrid``    ``model`` (default free)        ``model`` + ``empty`` (DSmH)
``dempster``  ``model`` (default shafer)      ``model`` + ``empty``; exclusive models only
``pcr5``      ``model`` (default shafer)      ``model`` + ``empty`` (k-source PCR5)
``pcr6``      ``model`` (default shafer)      ``model`` + ``empty`` (k-source PCR6)
============  ==============================  ==============================================

``classic``, ``paper`` and ``dempster`` fold the sources pairwise (the cost grows linearly with
k). ``pcr5``/``pcr6`` visit every tuple of focal elements (the product of the sources' focal
counts) and ``hybrid`` folds a state per (intersection, union, hypotheses) triple; both refuse,
with a :class:`~dsmt.errors.ParameterError`, work above :data:`MAX_COMBINATIONS`.
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence

from dsmt.errors import ConflictError, ModelError, ParameterError, excerpt, require, require_elements
from dsmt.frame import Element, ElementLike, Frame
from dsmt.mass import Mass
from dsmt.model import Model

__all__ = [
    "RULES",
    "MAX_COMBINATIONS",
    "combine",
    "coarsen",
    "models_for",
    "target_elements",
    "product_table",
]

#: Rule names accepted by :func:`combine`.
RULES = ("classic", "paper", "hybrid", "dempster", "pcr5", "pcr6")

_DEFAULT_MODEL = {"classic": "free", "paper": "free", "hybrid": "free",
                  "dempster": "shafer", "pcr5": "shafer", "pcr6": "shafer"}

ModelLike = Model | str | None

#: Bound on the focal-element tuples ``pcr5``/``pcr6`` enumerate (the product of the sources'
#: focal counts) and on the work of one ``hybrid`` step (states times focal elements): about
#: 4 s of pure Python. Above it :func:`combine` raises a ParameterError instead of running.
MAX_COMBINATIONS = 1_000_000


def _too_many(rule: str, sources: int, work: int, what: str) -> ParameterError:
    return ParameterError(
        f"rule {excerpt(rule)} with {sources} sources needs {work:,} {what}, above the limit of "
        f"{MAX_COMBINATIONS:,} (dsmt.rules.MAX_COMBINATIONS); fuse fewer sources (or sources "
        "with fewer focal elements), or use 'classic' or 'paper', which fold pairwise")


def _check_pairwise(rule: str, step: int, a: dict, b: dict) -> None:
    """Refuse, before allocating, a pairwise step of ``len(a) * len(b)`` products above
    :data:`MAX_COMBINATIONS` (large frames: n = 12 sources multiply their focal elements)."""
    work = len(a) * len(b)
    if work > MAX_COMBINATIONS:
        raise ParameterError(
            f"rule {excerpt(rule)}: fusing source {step + 1} needs {work:,} products "
            f"({len(a):,} focal elements so far times {len(b):,}), above the limit of "
            f"{MAX_COMBINATIONS:,} (dsmt.rules.MAX_COMBINATIONS); fuse fewer sources, sources "
            "with fewer focal elements, or a smaller frame")


def _rule(rule: str) -> str:
    if rule not in RULES:
        raise ParameterError(f"unknown rule {excerpt(rule)}; valid rules: {', '.join(RULES)}")
    return rule


def models_for(frame: Frame, rule: str, model: ModelLike = None,
               empty: Iterable[ElementLike] = ()) -> tuple[Model, Model]:
    """The (source, target) models of ``rule`` (SPEC section 4), or a :class:`ModelError`.

    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> [str(m) for m in models_for(f, "hybrid", "free", ["Sp&Pa"])]
    ['free', 'free+{Sp&Pa}']
    >>> [str(m) for m in models_for(f, "pcr5")]
    ['shafer', 'shafer']
    """
    _rule(rule)
    if model is None:
        model = _DEFAULT_MODEL[rule]
    if isinstance(model, str):
        model = Model.named(frame, model)
    if not isinstance(model, Model):
        raise ModelError(f"expected a Model or a model name (free, shafer); got {excerpt(model)}")
    if model.frame != frame:
        raise ModelError(f"model {model} belongs to frame {model.frame}, not {frame}")
    if isinstance(empty, (str, Element)):
        empty = (empty,)
    if empty is None:
        empty = ()
    if not isinstance(empty, Iterable):
        raise ModelError(f"empty must be element expressions (a list of str or Element); got "
                         f"a {type(empty).__name__}")
    empty = tuple(empty)
    if rule in ("classic", "paper"):
        if not model.is_free or empty:
            target = model.with_empty(empty)
            raise ModelError(
                f"rule {excerpt(rule)} supports only the free model without constraints; got {target}; "
                "use 'hybrid' (any model), 'dempster' (shafer + constraints), 'pcr5' or 'pcr6' "
                "for models with constraints")
        if rule == "paper" and frame.n != 3:
            raise ModelError(
                f"rule 'paper' is defined for frames of 3 hypotheses (paper equations 9-21); "
                f"frame {frame} has {frame.n}; use 'classic' for other frames")
        return model, model
    target = model.with_empty(empty)
    if rule == "dempster" and not model.is_exclusive:
        raise ModelError(
            f"rule 'dempster' supports Shafer's model with optional constraints; got {model}; "
            "use --model shafer, or 'hybrid', 'pcr5', 'pcr6' on other models")
    return model, target


def target_elements(frame: Frame, rule: str = "paper", model: ModelLike = None,
                    empty: Iterable[ElementLike] = ()) -> tuple[Element, ...]:
    """Every non-empty element the result of ``rule`` can put mass on, in canonical order.

    18 for ``classic``/``hybrid`` on the free model of 3 hypotheses, 15 for ``paper``,
    7 for rules on Shafer's model (SPEC section 7, the ``fused`` output).

    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> [len(target_elements(f, r)) for r in ("classic", "paper", "dempster")]
    [18, 15, 7]
    """
    _, target = models_for(frame, rule, model, empty)
    elements = target.elements()
    if rule == "paper":
        table = _coarsening(frame)
        elements = tuple(e for e in elements if e.mask not in table)
    return elements


def _coarsening(frame: Frame) -> dict[int, int]:
    """The paper's coarsening (SPEC section 4): θi ∪ (θj ∩ θk) -> θi, as a mask map."""
    out = {}
    a = [frame.atom_mask(h) for h in range(3)]
    for i, j, k in ((0, 1, 2), (1, 0, 2), (2, 0, 1)):
        out[a[i] | (a[j] & a[k])] = a[i]
    return out


def coarsen(mass: Mass) -> Mass:
    """The paper's coarsening of a free-model mass of 3 hypotheses: θi ∪ (θj ∩ θk) -> θi.

    The paper's equation (9) books m1(Sp|Pa)·m2(Sp|Cy), whose intersection is Sp|Pa&Cy, to
    m(Sp); this is that booking applied to a mass.

    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> coarsen(Mass(f, {"Sp|Pa&Cy": 0.25, "Pa": 0.75})).to_dict()
    {'Sp': 0.25, 'Pa': 0.75}
    """
    require(mass, Mass, "coarsen's mass")
    if mass.frame.n != 3 or not mass.model.is_free:
        raise ModelError(
            f"the paper's coarsening needs a mass on the free model of 3 hypotheses; got "
            f"{mass.frame.n} hypotheses on the {mass.model} model")
    return Mass.from_masks(mass.frame, _coarsen(mass.frame, dict(mass.by_mask())))


def _coarsen(frame: Frame, values: dict[int, float]) -> dict[int, float]:
    table = _coarsening(frame)
    out: dict[int, float] = {}
    for m, v in values.items():
        m = table.get(m, m)
        out[m] = out.get(m, 0.0) + v
    return out


def product_table(frame: Frame, in_elements: Sequence[ElementLike], rule: str = "paper", *,
                  right: Sequence[ElementLike] | None = None,
                  out: Sequence[ElementLike] | None = None) -> tuple[tuple[int, ...], ...]:
    """Where each product m1(in_elements[i])·m2(right[j]) lands: ``table[i][j]`` indexes ``out``.

    Computed once per frame, it turns two-source ``classic``/``paper`` fusion into a sum of
    products (the single-frame fast path and :mod:`dsmt.batch` use it).  ``right`` defaults
    to ``in_elements``, ``out`` to :func:`target_elements` of the rule.

    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> out = target_elements(f, "paper")
    >>> table = product_table(f, ["Sp|Pa"], "paper", right=["Sp|Cy"])
    >>> str(out[table[0][0]])
    'Sp'
    """
    if rule not in ("classic", "paper"):
        raise ModelError(
            f"product tables exist for rules 'classic' and 'paper'; got {excerpt(rule)}")
    models_for(frame, rule)
    left = require_elements(in_elements, "product_table's in_elements")
    right = left if right is None else require_elements(right, "product_table's right")
    if out is not None:
        out = require_elements(out, "product_table's out")
    out_elements = target_elements(frame, rule) if out is None else tuple(
        frame.element(e) for e in out)
    index = {e.mask: i for i, e in enumerate(out_elements)}
    coarse = _coarsening(frame) if rule == "paper" else {}
    lm = [frame.element(e).mask for e in left]
    rm = [frame.element(e).mask for e in right]
    rows = []
    for a in lm:
        row = []
        for b in rm:
            c = a & b
            c = coarse.get(c, c)
            if c not in index:
                raise ModelError(
                    f"product of {frame.spell(a)} and {frame.spell(b)} lands on "
                    f"{frame.spell(c)}, which is not among the output elements")
            row.append(index[c])
        rows.append(tuple(row))
    return tuple(rows)


# ----------------------------------------------------------------------------------------
def combine(masses: Sequence[Mass], rule: str = "paper", model: ModelLike = None,
            empty: Iterable[ElementLike] = ()) -> Mass:
    """Fuse ``masses`` (k >= 1 sources) with ``rule`` on the models of SPEC section 4.

    Parameters
    ----------
    masses : sequence of Mass
        The sources, all of the same frame.
    rule : {'paper', 'classic', 'hybrid', 'dempster', 'pcr5', 'pcr6'}
    model : Model or 'free' or 'shafer', optional
        The model the sources live on; default ``shafer`` for dempster/pcr5/pcr6 and
        ``free`` otherwise.
    empty : iterable of element expressions
        Extra integrity constraints: the target model is ``model`` plus these.

    Returns
    -------
    Mass
        On the rule's target model; list all its elements with :func:`target_elements`.

    Examples
    --------
    Zadeh's example on Shafer's model (Dezert & Smarandache, "An introduction to DSmT"):

    >>> f = Frame(("A", "B", "C"))
    >>> m1, m2 = Mass(f, {"A": 0.9, "C": 0.1}), Mass(f, {"B": 0.9, "C": 0.1})
    >>> combine([m1, m2], "dempster").to_dict()
    {'C': 1.0}
    >>> {k: round(v, 3) for k, v in combine([m1, m2], "pcr5").to_dict().items()}
    {'A': 0.486, 'B': 0.486, 'C': 0.028}
    >>> {k: round(v, 2) for k, v in combine([m1, m2], "classic").to_dict().items()}
    {'C': 0.01, 'A&B': 0.81, 'A&C': 0.09, 'B&C': 0.09}
    """
    _rule(rule)
    if isinstance(masses, Mass):
        masses = (masses,)
    if isinstance(masses, (str, bytes)) or not isinstance(masses, Iterable):
        raise ParameterError(f"combine takes a sequence of Mass sources; got "
                             f"{'None' if masses is None else type(masses).__name__}")
    masses = tuple(masses)
    if not masses:
        raise ParameterError("combine needs at least one mass; got none")
    for i, m in enumerate(masses, 1):
        if not isinstance(m, Mass):
            raise ParameterError(f"source {i} is a {type(m).__name__}, expected a Mass")
    frame = masses[0].frame
    for i, m in enumerate(masses, 1):
        if m.frame != frame:
            raise ParameterError(
                f"source {i} is on frame {m.frame}, but source 1 is on frame {frame}")
    source, target = models_for(frame, rule, model, empty)
    sources = [_on_source(frame, m, source, i) for i, m in enumerate(masses, 1)]
    if rule == "classic":
        values = _fold_conjunctive(sources, target, rule)
    elif rule == "paper":
        # classic then coarsen, folded left to right; one source is only coarsened
        values = sources[0]
        for step, s in enumerate(sources[1:], 1):
            _check_pairwise(rule, step, values, s)
            values = _conjunctive(values, s, target)
            values = _coarsen(frame, values)
        if len(sources) == 1:
            values = _coarsen(frame, values)
    elif rule == "hybrid":
        values = _dsmh(frame, sources, target)
    elif rule == "dempster":
        values = _fold_conjunctive(sources, target, rule)
        conflict = values.pop(0, 0.0)
        kept = math.fsum(values.values())
        if kept <= 0.0:
            raise ConflictError(
                f"total conflict (K = {conflict:.12g}): Dempster's rule is undefined for these "
                f"sources on the {target} model; use 'pcr5', 'pcr6' or 'hybrid'")
        values = {k: v / kept for k, v in values.items()}
    else:
        values = _pcr(frame, sources, target, five=(rule == "pcr5"))
    return Mass.from_masks(frame, values, target)


def _on_source(frame: Frame, mass: Mass, source: Model, index: int) -> dict[int, float]:
    out: dict[int, float] = {}
    for m, v in mass.by_mask().items():
        c = source.canon_mask(m)
        if c == 0:
            raise ModelError(
                f"source {index} puts mass {v:.6g} on {frame.spell(m)}, which is empty on the "
                f"{source} model the sources live on")
        out[c] = out.get(c, 0.0) + v
    return out


def _conjunctive(a: dict[int, float], b: dict[int, float], target: Model) -> dict[int, float]:
    """Σ_{X∩Y=Z} a(X) b(Y) with Z's representative on ``target`` (0 = conflict)."""
    out: dict[int, float] = {}
    canon = target.canon_mask
    for x, vx in a.items():
        for y, vy in b.items():
            z = canon(x & y)
            out[z] = out.get(z, 0.0) + vx * vy
    return out


def _fold_conjunctive(sources: list[dict[int, float]], target: Model,
                      rule: str = "classic") -> dict[int, float]:
    values = {target.canon_mask(k): 0.0 for k in sources[0]}
    for k, v in sources[0].items():
        values[target.canon_mask(k)] += v
    for step, s in enumerate(sources[1:], 1):
        _check_pairwise(rule, step, values, s)
        values = _conjunctive(values, s, target)
    return values


def _atoms_of(frame: Frame, mask: int) -> int:
    """u(X): the union of the hypotheses that appear in X's DNF, as a region mask."""
    hyps = 0
    for r in frame.minimal_regions(mask):
        hyps |= r
    out = 0
    for h in range(frame.n):
        if hyps >> h & 1:
            out |= frame.atom_mask(h)
    return out


def _dsmh(frame: Frame, sources: list[dict[int, float]], target: Model) -> dict[int, float]:
    """DSmH for k sources: S1 (intersection), S3 (union), S2 (u(X) or total ignorance).

    Smarandache & Dezert, "Advances and Applications of DSmT", Vol. 1, chapter 4: a product
    goes to the intersection if it is non-empty on the target model, else to the union if
    that is non-empty, else to u(X1) ∪ ... ∪ u(Xk), else to the total ignorance.
    """
    states: dict[tuple[int, int, int], float] = {(frame.full_mask, 0, 0): 1.0}
    for s in sources:
        if len(states) * len(s) > MAX_COMBINATIONS:
            raise _too_many("hybrid", len(sources), len(states) * len(s),
                            "combinations in one step")
        nxt: dict[tuple[int, int, int], float] = {}
        for (i, u, a), p in states.items():
            for x, v in s.items():
                key = (i & x, u | x, a | _atoms_of(frame, x))
                nxt[key] = nxt.get(key, 0.0) + p * v
        states = nxt
    canon = target.canon_mask
    theta = canon(frame.full_mask)
    out: dict[int, float] = {}
    for (i, u, a), p in states.items():
        z = canon(i) or canon(u) or canon(a) or theta
        out[z] = out.get(z, 0.0) + p
    return out


def _pcr(frame: Frame, sources: list[dict[int, float]], target: Model,
         five: bool) -> dict[int, float]:
    """PCR5 / PCR6 for k sources on ``target``.

    Each product Π m_i(X_i) whose intersection is empty on the target model goes back to
    the elements involved: PCR5 proportionally to the product of the masses each distinct
    element got in the tuple (Smarandache & Dezert, Vol. 2, chapter 1, the general PCR5
    formula), PCR6 proportionally to their sum (Martin & Osswald, Vol. 2, chapter 2).
    Elements the target model deletes take no share; when every involved element is
    deleted, the product goes to the total ignorance.
    """
    focal = [list(s.items()) for s in sources]
    count = math.prod(len(f) for f in focal)
    if count > MAX_COMBINATIONS:
        raise _too_many("pcr5" if five else "pcr6", len(sources), count,
                        "combinations of focal elements")
    canon = target.canon_mask
    theta = canon(frame.full_mask)
    out: dict[int, float] = {}
    for combo in itertools.product(*focal):
        prod = 1.0
        inter = frame.full_mask
        for x, v in combo:
            prod *= v
            inter &= x
        z = canon(inter)
        if z:
            out[z] = out.get(z, 0.0) + prod
            continue
        weights: dict[int, float] = {}
        for x, v in combo:
            y = canon(x)
            if y == 0:
                continue
            if y in weights:
                weights[y] = weights[y] * v if five else weights[y] + v
            else:
                weights[y] = v
        total = math.fsum(weights.values())
        if not weights or total <= 0.0:
            out[theta] = out.get(theta, 0.0) + prod
            continue
        for y, w in weights.items():
            out[y] = out.get(y, 0.0) + prod * w / total
    return out
