"""``check`` on nets that are not decision cascades, and its costs (issues 9, 13, 14).

No false findings on generic nets: a thermostat's ``temp > 24`` is sampled over the declared
range, a dead marking of a net without outcome places is a normal end, transitions on a
reported cycle did fire. Costs stay linear: a 300-transition chain and a place with 10,000
tokens are checked in one go (figures in the report, not asserted: no timing in tests).
"""
from __future__ import annotations

from pathlib import Path

from petri.analysis import check
from petri.invariants import InvariantLimit, farkas, p_invariants, t_invariants
from petri.loader import load
from petri.model import FlatNet, FlatTransition, Place

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nets"


def kinds(report):
    return [f.kind for f in report.findings]


def test_the_thermostat_is_sampled_over_its_declared_range_and_has_no_findings():
    report = check(load(EXAMPLES / "thermostat.yaml"), samples=200)
    assert report.findings == [], report.format()


def test_every_worked_example_passes_check():
    for name in ("mutex", "traffic_light", "philosophers", "producer_consumer", "kanban"):
        report = check(load(EXAMPLES / f"{name}.yaml"), samples=50)
        assert report.ok, report.format()


def test_a_conflict_of_a_generic_net_with_choice_error_is_one_finding():
    report = check(load("""
net: race
places: {a: {tokens: 1}, b: {}, c: {}}
transitions:
  - {id: left, in: [a], out: [b]}
  - {id: right, in: [a], out: [c]}
"""), samples=10)
    assert kinds(report) == ["conflict"]
    assert "'race/left' and 'race/right'" in report.findings[0].message


def test_transitions_on_a_reported_cycle_are_not_never_enabled():
    report = check(load("""
net: spin
places: {a: {tokens: 1}, b: {}, done: {outcome: done}}
transitions:
  - {id: there, in: [a], out: [b]}
  - {id: back, in: [b], out: [a]}
"""), samples=10)
    assert "sample-step-bound" in kinds(report)
    assert "never-enabled" not in kinds(report), report.format()


def chain(n: int, tokens: int = 1) -> FlatNet:
    places = {f"p{i}": Place(f"p{i}", tokens if i == 0 else 0) for i in range(n)}
    places[f"p{n}"] = Place(f"p{n}", outcome="done")
    ts = tuple(FlatTransition(f"c/t{i}", {f"p{i}": 1}, {f"p{i + 1}": 1}, None) for i in range(n))
    return FlatNet("c", places, ts, {}, {})


def test_a_300_transition_chain_is_checked_with_one_invariant_over_every_place():
    report = check(chain(300), samples=10)
    assert report.ok, report.format()
    assert report.invariants == [{f"p{i}": 1 for i in range(301)}]


def test_a_place_with_10000_tokens_is_checked():
    net = FlatNet("big", {"start": Place("start", 10_000), "done": Place("done", outcome="done")},
                  (FlatTransition("big/go", {"start": 1}, {"done": 1}, None),), {}, {})
    report = check(net, samples=10)
    assert report.ok, report.format()
    assert report.stats["markings"] == 10_001 and report.stats["bounds"]["done"] == 10_000


def test_p_invariants_are_minimal_and_semi_positive():
    mutex = load(EXAMPLES / "mutex.yaml")
    invariants = p_invariants(mutex)
    assert invariants == [{"idle1": 1, "crit1": 1}, {"crit1": 1, "crit2": 1, "lock": 1},
                          {"idle2": 1, "crit2": 1}]
    assert all(w > 0 for y in invariants for w in y.values())
    assert t_invariants(mutex) == [{"mutex/enter1": 1, "mutex/leave1": 1},
                                   {"mutex/enter2": 1, "mutex/leave2": 1}]


def test_too_many_invariants_is_a_one_line_refusal_naming_the_limit():
    import numpy as np
    import pytest

    # 12 independent pairs of places: 2**12 minimal invariants would be needed
    blocks = [np.array([[1], [1], [-1], [-1]]) for _ in range(6)]
    c = np.zeros((24, 6), np.int64)
    for k, b in enumerate(blocks):
        c[4 * k:4 * k + 4, k:k + 1] = b
    assert len(farkas(c)) == 24  # four per block: each positive row with each negative one
    with pytest.raises(InvariantLimit, match="more than 10 intermediate rows"):
        farkas(c, max_rows=10)
