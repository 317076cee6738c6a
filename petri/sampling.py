"""Sampling the data space of a net: which transitions some input enables, what goes wrong.

Samples ``{input key: value}`` are drawn over each data place's declared range ([0, 1] where
none). A net with outcome places is *run* on each sample: a :class:`~petri.errors.RunError` is
a counterexample, and the transitions enabled at each marking passed (a step bound's cycle
too) are counted; sampling stops at the first step bound (each further run would cost the
whole bound to repeat it). A net without outcome places (a run may cycle for ever, a dead end
is normal) is explored: one bounded state space (:func:`petri.statespace.statespace`) per
distinct set of guard values says which transitions can fire and where two conflict.
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import chain, combinations
from typing import Any

import numpy as np

from petri._common import as_flat
from petri.engine import compile as compile_machine
from petri.errors import ConflictError, RunError, StepBoundError
from petri.model import FlatNet, Net
from petri.semantics import capacities, is_enabled

__all__ = ["Sampler", "UniformSampler", "SamplingResult", "sample_net", "input_ranges",
           "short_inputs", "conflict_pair", "EXPLORE_STATES"]

Sampler = Callable[[np.random.Generator], Mapping[str, float]]
"""``sampler(rng) -> {input key: value}``; keys it leaves out count 0."""

EXPLORE_STATES = 100_000
"""States explored per distinct guard mask of a net without outcome places."""


def input_ranges(flat: FlatNet) -> dict[str, tuple[float, float]]:
    """Each input key's sampling range: its data place's ``[min, max]``, [0, 1] where it declares
    neither, one unit from the bound it declares alone (the tightest of data places sharing it).

    >>> from petri.model import DataPlace, FlatNet
    >>> input_ranges(FlatNet("n", {}, (), {}, {"t": DataPlace("t", None, "t", low=10, high=35),
    ...                                        "x": DataPlace("x", None, "x", low=5)}))
    {'t': (10.0, 35.0), 'x': (5.0, 6.0)}
    """
    out: dict[str, tuple[float, float]] = {}
    for d in flat.data.values():
        low, high = d.low, d.high
        if low is None:
            low = 0.0 if high is None else min(0.0, high - 1.0)
        span = (float(low), float(low + 1.0 if high is None else high))
        if d.key in out:
            span = (max(out[d.key][0], span[0]), min(out[d.key][1], span[1]))
        out[d.key] = span
    return out


class UniformSampler:
    """Uniform values per input key on its range ([0, 1] where ``ranges`` gives none); edge
    cases all-low, all-high, all-mid.

    Examples
    --------
    >>> s = UniformSampler(["a", "b"])
    >>> [dict(e) for e in s.edge_cases]
    [{'a': 0.0, 'b': 0.0}, {'a': 1.0, 'b': 1.0}, {'a': 0.5, 'b': 0.5}]
    >>> t = UniformSampler(["t"], ranges={"t": (10, 35)})
    >>> [e["t"] for e in t.edge_cases], 10 <= t(np.random.default_rng(0))["t"] <= 35
    ([10.0, 35.0, 22.5], True)
    """

    def __init__(self, keys: Iterable[str], *,
                 ranges: Mapping[str, tuple[float, float]] | None = None) -> None:
        self.keys = tuple(keys)
        self.ranges = {k: tuple(map(float, (ranges or {}).get(k, (0.0, 1.0)))) for k in self.keys}

    @property
    def edge_cases(self) -> list[dict[str, float]]:
        pick = (lambda r: r[0], lambda r: r[1], lambda r: (r[0] + r[1]) / 2)
        return [{k: f(self.ranges[k]) for k in self.keys} for f in pick]

    def __call__(self, rng: np.random.Generator) -> dict[str, float]:
        lows, highs = np.array([self.ranges[k] for k in self.keys]).reshape(-1, 2).T
        return {k: float(v) for k, v in zip(self.keys, rng.uniform(lows, highs))}


@dataclass
class SamplingResult:
    """What the samples showed: ``enabled`` counts per transition path; ``together`` and
    ``conflicts`` map a pair of paths to the first input that enabled both at one marking, or
    hit their conflict; ``findings`` the first counterexample of each other kind; ``stopped``
    why sampling ended early (``None``: every sample ran)."""

    count: int = 0
    failures: int = 0
    enabled: Counter[str] = field(default_factory=Counter)
    together: dict[frozenset[str], dict[str, float]] = field(default_factory=dict)
    conflicts: dict[frozenset[str], dict[str, float]] = field(default_factory=dict)
    findings: list[Any] = field(default_factory=list)
    stopped: str | None = None


def conflict_pair(machine: Any, counts: Sequence[int], values: Mapping[str, float] | None = None,
                  params: Mapping[str, float] | None = None) -> list[str]:
    """The first two transitions that may fire at the marking ``counts`` (token counts in
    place order) by the engine's rule (:meth:`petri.engine.Machine.enabled`): the conflict a
    state space found there (none when a guard fails to evaluate)."""
    marking = dict(zip(machine.net.places, map(int, counts)))
    try:
        return list(machine.enabled(marking, {**dict.fromkeys(machine.inputs, 0.0), **(values or {})},
                                    params))[:2]
    except RunError:
        return []


_KINDS = {"no outcome": "no-outcome", "several outcome": "several-outcomes",
          "division by zero": "guard-arithmetic", "overflow": "guard-arithmetic"}
"""The finding kind of a failed run by a word of its message (conflicts and step bounds are
told by their class)."""


def _kind(exc: Exception) -> str:
    if isinstance(exc, (ConflictError, StepBoundError)):
        return "conflict" if isinstance(exc, ConflictError) else "step-bound"
    return next((kind for word, kind in _KINDS.items() if word in str(exc).lower()), "run-error")


def short_inputs(values: Mapping[str, float], limit: int = 8) -> str:
    """The non-zero inputs of a sample, rounded, at most ``limit`` of them (for a message).

    >>> short_inputs({"a": 0.0, "b": 0.1234567, "c": 2.0})
    '{b: 0.123457, c: 2}'
    >>> short_inputs({f"x{i}": 1.0 for i in range(10)}, limit=2)
    '{x0: 1, x1: 1, ... 8 more}'
    >>> short_inputs({"a": 0.0})
    '{} (every input 0)'
    """
    shown = [(k, v) for k, v in values.items() if v]
    if not shown:
        return "{} (every input 0)"
    text = ", ".join(f"{k}: {round(v, 6):g}" for k, v in shown[:limit])
    more = f", ... {len(shown) - limit} more" if len(shown) > limit else ""
    return "{" + text + more + "}"


def sample_net(
    net_or_flat: Net | FlatNet,
    *,
    sampler: Sampler | None = None,
    samples: int = 1000,
    seed: int = 0,
    params: Mapping[str, float] | None = None,
    binder: Any = None,
) -> SamplingResult:
    """Run (or, without outcome places, explore) ``samples`` random inputs after the
    sampler's edge cases.

    Examples
    --------
    >>> from petri.loader import load
    >>> net = load('''
    ... net: tiny
    ... reads: {x: null}
    ... places: {s: {tokens: 1}, hi: {outcome: hi}, lo: {outcome: lo}}
    ... transitions:
    ...   - {id: up, in: [s], out: [hi], guard: x > 0.5}
    ...   - {id: down, in: [s], out: [lo], priority: 1}
    ... ''')
    >>> result = sample_net(net, samples=20)
    >>> result.count, result.failures, sorted(result.enabled)
    (23, 0, ['tiny/down', 'tiny/up'])
    """
    machine = compile_machine(as_flat(net_or_flat), binder=binder)
    flat: FlatNet = machine.net
    keys = tuple(machine.inputs)
    sampler = sampler if sampler is not None else UniformSampler(keys, ranges=input_ranges(flat))
    rng = np.random.default_rng(seed)
    edge = list(getattr(sampler, "edge_cases", ()))
    drawn = chain(edge, (sampler(rng) for _ in range(samples))) if keys else ({},)  # lazily
    inputs = ({k: float(d.get(k, 0.0)) for k in keys} for d in drawn)
    if not flat.outcome_places:
        return _explore_samples(machine, inputs, params)
    return _run_samples(machine, inputs, params, seed, len(edge) + samples if keys else 1)


def _run_samples(machine, samples, params, seed, total) -> SamplingResult:
    """Samples of a net with outcome places: each run, and the transitions enabled at every
    marking it passed (:func:`petri.semantics.is_enabled`, every priority) under its guards."""
    from petri.analysis import Finding

    capacity = capacities(machine.net)
    out = SamplingResult()
    seen_kinds: set[str] = set()
    for values in samples:
        out.count += 1
        try:
            trace = machine.run(values, params=params or None, trace=True).trace
            markings = (trace.initial, *(s.marking for s in trace.steps))
        except RunError as exc:
            out.failures += 1
            kind = _kind(exc)
            markings = (machine.net.initial_marking,)
            named = tuple(getattr(exc, "transitions", ()))[:2]
            if kind == "conflict" and len(named) == 2:
                out.conflicts.setdefault(frozenset(named), values)
                out.enabled.update(named)
            elif kind != "conflict" and kind not in seen_kinds:
                seen_kinds.add(kind)
                message = str(exc) if len(str(exc)) <= 400 else str(exc)[:400] + " ..."
                out.findings.append(Finding(
                    f"sample-{kind}", f"sample {out.count} (seed {seed}) fails: {message}; "
                    f"inputs {short_inputs(values)}"))
            out.enabled.update(getattr(exc, "cycle", ()) or ())
            if kind == "step-bound" and out.count < total:
                out.stopped = (f"sampling stopped at sample {out.count} of {total}: its run hit "
                               "the step bound, and further samples would only repeat that "
                               "finding at the same cost (no never-enabled finding is drawn "
                               "from so few samples)")
        mask = machine.guard_values(values, params, failed=False)
        for m in markings:
            now = [t.path for t, g in zip(machine.net.transitions, mask)
                   if g and is_enabled(t, m, capacity)]
            out.enabled.update(now)
            for a, b in combinations(now, 2):
                out.together.setdefault(frozenset((a, b)), values)
        if out.stopped is not None:
            break
    return out


def _explore_samples(machine, samples, params) -> SamplingResult:
    """Samples of a net without outcome places: one bounded state space per guard mask."""
    from petri.statespace import statespace

    out = SamplingResult()
    fired_by_mask: dict[tuple[int, ...], tuple[str, ...]] = {}
    for values in samples:
        out.count += 1
        mask = machine.guard_values(values, params, failed=False)
        if mask not in fired_by_mask:
            space = statespace(machine.net, mask=mask, max_states=EXPLORE_STATES)
            fired_by_mask[mask] = tuple(t for t in space.transitions
                                        if t not in space.dead_transitions)
            if not space.complete and out.stopped is None:
                out.stopped = (f"the state space of sample {out.count} has more than "
                               f"{EXPLORE_STATES:,} states: transitions it did not reach are "
                               "not reported as never enabled")
            if space.conflict is not None and machine.choice == "error":
                pair = conflict_pair(machine, space.conflict, values, params)
                if len(pair) == 2:
                    out.conflicts.setdefault(frozenset(pair), values)
                    out.failures += 1
        out.enabled.update(fired_by_mask[mask])
    return out
