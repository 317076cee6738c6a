"""The application's input sampler for ``dsmt-grasp check`` (SPEC section 6): fused masses
as the decision net meets them, keyed ``m(<canonical element>)``.

A sample set is, in order:

1. edge cases: all zeros, the vacuous mass, exact ties inside each group of SPEC section 5
   (A partial contradictions, B contradictions, C uncertainties, D certainties), masses on
   contradictions only, and values exactly at the thresholds ``hold``, ``t_A``, ``t_B``,
   ``t_C`` (and one ``eps`` either side);
2. realistic masses: random observer truths in [0, 1]^3 for two observers (sometimes with
   equal values, 0 or 1) through the neutrosophication and the ``paper`` fusion;
3. random masses on the hyper-power set (a sparse Dirichlet over its 18 non-empty elements).

Input keys that are not masses (a net's own data places, e.g. ``reads: {x: null}``) are drawn
with ``petri``'s generic sampler (:class:`petri.sampling.UniformSampler`: uniform on [0, 1],
edge cases all 0, all 1 and all 0.5, taken in turn by the mass edge cases).

Seeded: the same random generator state gives the same samples.

>>> sampler = FusedMassSampler()
>>> zeros, vacuous = sampler.edge_cases[:2]
>>> zeros["m(Sp|Pa|Cy)"], vacuous["m(Sp|Pa|Cy)"]
(0.0, 1.0)
>>> round(sum(sampler(np.random.default_rng(1)).values()), 9)
1.0
"""
from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any
from functools import lru_cache
from itertools import combinations
import numpy as np

from petri.sampling import UniformSampler

from cli.pipeline.binder import mass_key
from cli.pipeline.cascade import cascade
from cli.pipeline.frame import FrameSpec, load

__all__ = ["ELEMENTS", "GROUPS", "edge_cases", "realistic", "dirichlet", "FusedMassSampler",
           "Layout", "layout"]


class Layout:
    """What the sampler needs of a frame: D^Θ's non-empty elements, Θ, and SPEC section 10's
    groups A, B, C, D (from :func:`cli.pipeline.cascade.cascade`) with each B and C element's
    pair."""

    def __init__(self, spec: FrameSpec) -> None:
        c = cascade(spec)
        self.spec = spec
        self.elements: tuple[str, ...] = tuple(str(e) for e in spec.frame.hyperpower()[1:])
        self.theta = spec.theta
        self.groups: Mapping[str, tuple[str, ...]] = {
            name: tuple(m.element for m in members) for name, members in c.groups.items()}
        self.pairs = {m.element: m.pair for m in c.B + c.C}
        self.bottom = str(spec.frame.parse("&".join(spec.ids)))


@lru_cache(maxsize=8)
def _layout(spec: FrameSpec) -> Layout:
    return Layout(spec)


def layout(spec: FrameSpec | None = None) -> Layout:
    """The :class:`Layout` of ``spec`` (default the shipped frame)."""
    return _layout(spec or load())


#: The non-empty elements of D^Θ for the shipped frame Θ = {Sp, Pa, Cy}, canonical spelling.
ELEMENTS: tuple[str, ...] = layout().elements
THETA = layout().theta
#: SPEC section 5's groups for the shipped frame, in the order its argmax reads them.
GROUPS: Mapping[str, tuple[str, ...]] = layout().groups
_THRESHOLD = {"A": "t_A", "B": "t_B", "C": "t_C"}


@lru_cache(maxsize=1)
def net_defaults() -> Mapping[str, float]:
    """The params of the shipped decision net (``nets/decision.yaml``) with their defaults."""
    import petri

    from cli.netref import load_net

    return dict(petri.compile(load_net("decision")).params)


def _mass(values: Mapping[str, float], lay: Layout | None = None) -> dict[str, float]:
    """A full sample: every element of D^Θ keyed m(...), zeros included."""
    out = {mass_key(e): 0.0 for e in (lay or layout()).elements}
    for e, v in values.items():
        out[mass_key(e)] += float(v)
    return out


def _rest(values: dict[str, float], onto: str) -> dict[str, float]:
    """Put what is left of 1 on ``onto``."""
    left = 1.0 - sum(values.values())
    if left > 0:
        values[onto] = values.get(onto, 0.0) + left
    return values


def edge_cases(params: Mapping[str, float] | None = None,
               spec: FrameSpec | None = None) -> list[dict[str, float]]:
    """Hand-picked inputs on the net's boundaries (see the module docstring), for the frame
    ``spec`` (default the shipped one)."""
    lay = layout(spec)
    groups, theta_e, ids = lay.groups, lay.theta, lay.spec.ids
    p = {**net_defaults(), **(params or {})}
    hold, eps = p["hold"], p["eps"]

    def mass(values: Mapping[str, float]) -> dict[str, float]:
        return _mass(values, lay)

    cases: list[dict[str, float]] = [
        mass({}),                                    # all zeros (no mass anywhere)
        mass({theta_e: 1.0}),                        # the vacuous mass: total ignorance
        mass({lay.bottom: 1.0}),                     # total contradiction
        mass({e: 1 / len(lay.elements) for e in lay.elements}),   # everything tied
    ]
    for name in ("B", "A"):                          # a group only, all tied
        if groups[name]:
            cases.append(mass({e: 1 / len(groups[name]) for e in groups[name]}))
    for group, elems in groups.items():
        for a, b in combinations(elems, 2):
            cases.append(mass({a: 0.5, b: 0.5}))                      # exact tie of two
            cases.append(mass({a: 0.4, b: 0.4 + eps / 2, theta_e: 0.2 - eps / 2}))  # within eps
        for e in elems:
            cases.append(mass({e: 1.0}))
    for a, b in combinations(groups["B"], 2):                         # contradictions only
        cases.append(mass({a: 0.7, b: 0.3}))
    first, filler = ids[0], ids[1]
    for delta in (-eps * 2, 0.0, eps / 2, eps * 2):                   # the gate's threshold
        cases.append(mass(_rest({first: 1.0 - hold - delta}, onto=theta_e)))
        cases.append(mass({theta_e: hold + delta, filler: 1.0 - hold - delta}))
    for group, name in _THRESHOLD.items():                            # each stage's threshold
        t = p[name]
        for delta in (-eps * 2, 0.0, eps * 2):
            for e in groups[group]:
                theta = min(0.1, hold / 2)                            # below the gate
                rest = {e: t + delta, theta_e: theta}
                rest[filler] = rest.get(filler, 0.0) + 1 - t - delta - theta
                cases.append(mass(rest))
    for e in groups["B"] + groups["C"]:                                # inner comparisons:
        a, b = lay.pairs[e]                                            # each side, and a tie
        cases.append(mass({e: 0.5, a: 0.3, b: 0.2}))
        cases.append(mass({e: 0.5, a: 0.2, b: 0.3}))
        cases.append(mass({e: 0.4, a: 0.3, b: 0.3}))
    return cases


def realistic(rng: np.random.Generator, count: int,
              neutro: Mapping[str, float] | None = None,
              spec: FrameSpec | None = None) -> list[dict[str, float]]:
    """``count`` fused masses from random truths of two observers through the pipeline's
    neutrosophication and fusion (``paper`` for three hypotheses, else ``classic``;
    ``neutro``: ``c_total``, ``c_pair``)."""
    from dsmt.kernels import kernels, neutro_columns

    if count <= 0:
        return []
    lay = layout(spec)
    truths = rng.random((count, 2, lay.spec.n))
    special = rng.random(count) < 0.2                                 # ties, 0 and 1
    truths[special] = rng.choice([0.0, 0.25, 0.5, 0.75, 1.0], size=truths[special].shape)
    c = {"c_total": 0.125, "c_pair": 0.5, **(neutro or {})}
    k = kernels("paper" if lay.spec.n == 3 else "classic", lay.spec.frame)
    m1, m2 = (neutro_columns(list(truths[:, o].T), c["c_total"], c["c_pair"]) for o in (0, 1))
    fused = np.array(k.fuse(m1, m2)).T
    return [_mass(dict(zip(k.out_elements, row)), lay) for row in fused]


def dirichlet(rng: np.random.Generator, count: int, alpha: float = 0.3,
              spec: FrameSpec | None = None) -> list[dict[str, float]]:
    """``count`` random masses on D^Θ: Dirichlet(``alpha``) over its non-empty elements."""
    lay = layout(spec)
    draws = rng.dirichlet(np.full(len(lay.elements), alpha), size=max(0, count))
    return [_mass(dict(zip(lay.elements, row)), lay) for row in draws]


class FusedMassSampler:
    """The sampler ``petri.analysis.check`` takes: ``sampler(rng)`` draws one sample (a
    realistic fused mass with probability ``realistic_share``, else a Dirichlet one) and
    ``edge_cases`` lists the hand-picked inputs run first.

    ``params`` are the run's param overrides: net params move the threshold edge cases,
    ``c_total`` and ``c_pair`` the neutrosophication of the realistic samples. ``keys`` are
    the net's input keys (``Machine.inputs``): those that are not masses ``m(...)`` of the
    frame are drawn by a :class:`petri.sampling.UniformSampler` over ``ranges`` (the data
    places' declared ranges, :func:`petri.sampling.input_ranges`; [0, 1] where none).
    """

    BATCH = 256

    def __init__(self, params: Mapping[str, float] | None = None, *,
                 keys: Iterable[str] = (), realistic_share: float = 0.5,
                 alpha: float = 0.3, ranges: Mapping[str, tuple[float, float]] | None = None,
                 spec: FrameSpec | None = None) -> None:
        self.spec = spec or load()
        params = dict(params or {})
        self.neutro = {k: params.pop(k) for k in ("c_total", "c_pair") if k in params}
        self.net_params = params
        self.realistic_share = realistic_share
        self.alpha = alpha
        masses = {mass_key(e) for e in layout(self.spec).elements}
        keys = list(keys)
        other = [k for k in dict.fromkeys(keys) if k not in masses]
        #: Whether the net reads any mass of the frame (else this sampler adds nothing).
        self.reads_masses = any(k in masses for k in keys)
        self.other: UniformSampler | None = UniformSampler(other, ranges=ranges) if other else None
        self._buffer: list[dict[str, float]] = []

    @property
    def edge_cases(self) -> list[dict[str, float]]:
        cases = edge_cases(self.net_params, self.spec)
        if self.other is None:
            return cases
        extra = self.other.edge_cases
        return [{**case, **extra[i % len(extra)]} for i, case in enumerate(cases)]

    def __call__(self, rng: np.random.Generator) -> dict[str, float]:
        sample = self._mass(rng)
        if self.other is not None:
            sample.update(self.other(rng))
        return sample

    def _mass(self, rng: np.random.Generator) -> dict[str, float]:
        if rng.random() >= self.realistic_share:
            return dirichlet(rng, 1, self.alpha, self.spec)[0]
        if not self._buffer:
            self._buffer = realistic(rng, self.BATCH, self.neutro, self.spec)[::-1]
        return dict(self._buffer.pop())
