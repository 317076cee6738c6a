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
from functools import lru_cache
from itertools import combinations
import numpy as np

from petri.sampling import UniformSampler

from cli.pipeline.binder import FRAME_HYPOTHESES, mass_key

__all__ = ["ELEMENTS", "GROUPS", "edge_cases", "realistic", "dirichlet", "FusedMassSampler"]


def _hyperpower() -> tuple[str, ...]:
    from dsmt.frame import Frame

    return tuple(str(e) for e in Frame(FRAME_HYPOTHESES).hyperpower()[1:])


#: The non-empty elements of D^Θ for Θ = {Sp, Pa, Cy}, canonical spelling.
ELEMENTS: tuple[str, ...] = _hyperpower()
THETA = "|".join(FRAME_HYPOTHESES)
#: SPEC section 5's groups, in the order its argmax reads them.
GROUPS: Mapping[str, tuple[str, ...]] = {
    "A": ("Sp&Pa|Sp&Cy", "Sp&Pa|Pa&Cy", "Sp&Cy|Pa&Cy"),
    "B": ("Sp&Pa", "Sp&Cy", "Pa&Cy"),
    "C": ("Sp|Pa", "Sp|Cy", "Pa|Cy"),
    "D": FRAME_HYPOTHESES,
}
_THRESHOLD = {"A": "t_A", "B": "t_B", "C": "t_C"}


@lru_cache(maxsize=1)
def net_defaults() -> Mapping[str, float]:
    """The params of the shipped decision net (``nets/decision.yaml``) with their defaults."""
    import petri

    from cli.netref import load_net

    return dict(petri.compile(load_net("decision")).params)


def _mass(values: Mapping[str, float]) -> dict[str, float]:
    """A full sample: every element of D^Θ keyed m(...), zeros included."""
    out = {mass_key(e): 0.0 for e in ELEMENTS}
    for e, v in values.items():
        out[mass_key(e)] += float(v)
    return out


def _rest(values: dict[str, float], onto: str = THETA) -> dict[str, float]:
    """Put what is left of 1 on ``onto`` (Θ by default)."""
    left = 1.0 - sum(values.values())
    if left > 0:
        values[onto] = values.get(onto, 0.0) + left
    return values


def edge_cases(params: Mapping[str, float] | None = None) -> list[dict[str, float]]:
    """Hand-picked inputs on the net's boundaries (see the module docstring)."""
    p = {**net_defaults(), **(params or {})}
    hold, eps = p["hold"], p["eps"]
    cases: list[dict[str, float]] = [
        _mass({}),                                   # all zeros (no mass anywhere)
        _mass({THETA: 1.0}),                         # the vacuous mass: total ignorance
        _mass({e: 1 / 3 for e in GROUPS["B"]}),      # contradictions only, a three-way tie
        _mass({e: 1 / 3 for e in GROUPS["A"]}),      # partial contradictions only, tied
        _mass({"Sp&Pa&Cy": 1.0}),                    # total contradiction
        _mass({e: 1 / len(ELEMENTS) for e in ELEMENTS}),   # everything tied
    ]
    for group, elems in GROUPS.items():
        for a, b in combinations(elems, 2):
            cases.append(_mass({a: 0.5, b: 0.5}))                     # exact tie of two
            cases.append(_mass({a: 0.4, b: 0.4 + eps / 2, THETA: 0.2 - eps / 2}))  # tie within eps
        for e in elems:
            cases.append(_mass({e: 1.0}))
    for a, b in combinations(GROUPS["B"], 2):                         # contradictions only
        cases.append(_mass({a: 0.7, b: 0.3}))
    for delta in (-eps * 2, 0.0, eps / 2, eps * 2):                   # the gate's threshold
        cases.append(_mass(_rest({"Sp": 1.0 - hold - delta}, onto=THETA)))
        cases.append(_mass({THETA: hold + delta, "Pa": 1.0 - hold - delta}))
    for group, name in _THRESHOLD.items():                            # each stage's threshold
        t = p[name]
        for delta in (-eps * 2, 0.0, eps * 2):
            for e in GROUPS[group]:
                theta = min(0.1, hold / 2)                            # below the gate
                cases.append(_mass({e: t + delta, THETA: theta, "Pa": 1 - t - delta - theta}))
    for e in GROUPS["B"] + GROUPS["C"]:                                # inner comparisons:
        a, b = e.replace("|", "&").split("&")                          # each side, and a tie
        cases.append(_mass({e: 0.5, a: 0.3, b: 0.2}))
        cases.append(_mass({e: 0.5, a: 0.2, b: 0.3}))
        cases.append(_mass({e: 0.4, a: 0.3, b: 0.3}))
    return cases


def realistic(rng: np.random.Generator, count: int,
              neutro: Mapping[str, float] | None = None) -> list[dict[str, float]]:
    """``count`` fused masses from random truths of two observers through the pipeline's
    neutrosophication and ``paper`` fusion (``neutro``: ``c_total``, ``c_pair``)."""
    from cli.pipeline import Pipeline

    if count <= 0:
        return []
    truths = rng.random((count, 2, len(FRAME_HYPOTHESES)))
    special = rng.random(count) < 0.2                                 # ties, 0 and 1
    truths[special] = rng.choice([0.0, 0.25, 0.5, 0.75, 1.0], size=truths[special].shape)
    pipeline = Pipeline(rule="paper", params=dict(neutro or {}) or None)
    fused = np.asarray(pipeline.run_frames(truths).fused, dtype=np.float64)
    names = list(pipeline.fused_elements)
    return [_mass(dict(zip(names, row))) for row in fused]


def dirichlet(rng: np.random.Generator, count: int, alpha: float = 0.3) -> list[dict[str, float]]:
    """``count`` random masses on D^Θ: Dirichlet(``alpha``) over its non-empty elements."""
    draws = rng.dirichlet(np.full(len(ELEMENTS), alpha), size=max(0, count))
    return [_mass(dict(zip(ELEMENTS, row))) for row in draws]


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
                 alpha: float = 0.3, ranges: Mapping[str, tuple[float, float]] | None = None) -> None:
        params = dict(params or {})
        self.neutro = {k: params.pop(k) for k in ("c_total", "c_pair") if k in params}
        self.net_params = params
        self.realistic_share = realistic_share
        self.alpha = alpha
        masses = {mass_key(e) for e in ELEMENTS}
        keys = list(keys)
        other = [k for k in dict.fromkeys(keys) if k not in masses]
        #: Whether the net reads any mass of the frame (else this sampler adds nothing).
        self.reads_masses = any(k in masses for k in keys)
        self.other: UniformSampler | None = UniformSampler(other, ranges=ranges) if other else None
        self._buffer: list[dict[str, float]] = []

    @property
    def edge_cases(self) -> list[dict[str, float]]:
        cases = edge_cases(self.net_params)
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
            return dirichlet(rng, 1, self.alpha)[0]
        if not self._buffer:
            self._buffer = realistic(rng, self.BATCH, self.neutro)[::-1]
        return dict(self._buffer.pop())
