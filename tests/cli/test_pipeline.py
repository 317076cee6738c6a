"""The pipeline API (SPEC sections 2-5, 7): observers -> masses -> fused -> net -> decision."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cli.pipeline import Decision, Pipeline, PipelineError

# The paper's Table 4: observer truths as printed, and the masses printed for them, with the
# slips SPEC section 3 names swapped back (obs 2 at 9.42 s: m(Pa) <-> m(Cy); fused at 6.28 s:
# m(Sp) <-> m(Pa)). Element order: Sp, Pa, Cy, Sp|Pa, Sp|Cy, Pa|Cy, Sp|Pa|Cy.
TABLE4 = {
    3.14: {
        "truths": [(0.5008, 0.5024, 0.4984), (0.4968, 0.4952, 0.504)],
        "observers": [(0.0001, 0.0001, 0, 0.0106, 0.0106, 0.0106, 0.9680),
                      (0.0001, 0, 0.0008, 0.0234, 0.0231, 0.0231, 0.9296)],
        "fused": (0.0006, 0.0006, 0.0012, 0.0328, 0.0325, 0.0324, 0.8999),
        "partial": (0, 0, 0),
    },
    6.28: {
        "truths": [(0.4984, 0.4952, 0.4968), (0.4936, 0.4904, 0.492)],
        "observers": [(0.0001, 0, 0, 0.0085, 0.0085, 0.0085, 0.9744),
                      (0.0001, 0, 0, 0.0085, 0.0085, 0.0085, 0.9744)],
        "fused": (0.0003, 0.0001, 0.0002, 0.0166, 0.0166, 0.0166, 0.9495),
        "partial": (0, 0, 0),
    },
    9.42: {
        "truths": [(0.5024, 0.5072, 0.4952), (0.4904, 0.4857, 0.5119)],
        "observers": [(0.0005, 0.0011, 0, 0.0317, 0.0315, 0.0312, 0.9040),
                      (0.0007, 0, 0.0067, 0.0692, 0.0669, 0.0662, 0.7904)],
        "fused": (0.0054, 0.0053, 0.0106, 0.0898, 0.0875, 0.0866, 0.7145),
        "partial": (0.0001, 0.0001, 0.0002),
    },
}
PARTIAL = ("Sp&Pa|Sp&Cy", "Sp&Pa|Pa&Cy", "Sp&Cy|Pa&Cy")
truth = st.floats(0.0, 1.0, allow_nan=False)
observer = st.one_of(st.none(), st.tuples(truth, truth, truth))


@pytest.fixture(scope="module")
def pipeline() -> Pipeline:
    return Pipeline()


@pytest.mark.parametrize("t", sorted(TABLE4))
def test_table4_masses_and_hold(pipeline: Pipeline, t: float) -> None:
    row = TABLE4[t]
    d = pipeline.decide(row["truths"])
    for got, expected in zip(d.observers, row["observers"]):
        assert list(got) == list(pipeline.observer_elements)
        assert [got[e] for e in pipeline.observer_elements] == pytest.approx(expected, abs=5e-4)
    assert [d.fused[e] for e in pipeline.observer_elements] == pytest.approx(row["fused"], abs=5e-4)
    assert [d.fused[e] for e in PARTIAL] == pytest.approx(row["partial"], abs=5e-4)
    assert (d.outcome, d.decision, d.step, d.fired) == ("hold", None, "gate", ("decision/gate_hold",))


def test_hold_keeps_the_previous_decision(pipeline: Pipeline) -> None:
    d = pipeline.decide(TABLE4[3.14]["truths"], previous="Cy")
    assert (d.outcome, d.decision, d.shape) == ("hold", "Cy", "cylinder")
    assert d.grasp == {"type": "cylindrical", "family": "power"}


def test_a_shape_outcome_replaces_the_previous_decision(pipeline: Pipeline) -> None:
    d = pipeline.decide([(0.9, 0.1, 0.2), (0.8, 0.2, 0.1)], previous="Cy")
    assert (d.outcome, d.decision, d.shape, d.step) == ("Sp", "Sp", "sphere", "sub_p1")
    assert d.fired == ("decision/gate_pass", "decision/sub_p1/A_Sp")


def test_json_has_the_spec_keys(pipeline: Pipeline) -> None:
    out = pipeline.decide([(0.2, 0.9, 0.1), None]).to_json()
    assert list(out) == ["outcome", "decision", "shape", "grasp", "step", "fired", "observers", "fused"]
    assert out["observers"][1] is None
    assert len(out["observers"][0]) == 7 and len(out["fused"]) == 15
    assert out["grasp"] == {"type": "prismatic", "family": "precision"}


@pytest.mark.parametrize("rule, count", [("paper", 15), ("classic", 18), ("hybrid", 18), ("dempster", 7), ("pcr5", 7)])
def test_fused_lists_every_element_of_the_rules_target_model(rule: str, count: int) -> None:
    p = Pipeline(rule=rule)
    d = p.decide([(0.9, 0.1, 0.2), (0.3, 0.7, 0.2)])
    assert tuple(d.fused) == p.fused_elements and len(p.fused_elements) == count
    assert math.fsum(d.fused.values()) == pytest.approx(1.0, abs=1e-9)


def test_a_missing_observer_is_fused_from_the_others(pipeline: Pipeline) -> None:
    alone = pipeline.decide([(0.2, 0.3, 0.9)])
    with_gap = pipeline.decide([None, (0.2, 0.3, 0.9)])
    assert with_gap.fused == alone.fused and with_gap.outcome == alone.outcome
    assert with_gap.observers[0] is None


def test_no_observer_at_all_is_vacuous_and_the_gate_holds(pipeline: Pipeline) -> None:
    d = pipeline.decide([None, None], previous="Pa")
    assert d.fused["Sp|Pa|Cy"] == 1.0 and (d.outcome, d.decision) == ("hold", "Pa")


def test_reliability_zero_makes_an_observer_vacuous() -> None:
    p = Pipeline(reliability=(1.0, 0.0))
    d = p.decide([(0.2, 0.3, 0.9), (0.9, 0.1, 0.1)])
    assert d.observers[1]["Sp|Pa|Cy"] == 1.0
    assert d.fused == pytest.approx(Pipeline().decide([(0.2, 0.3, 0.9), None]).fused)


def test_reliability_discounts_each_mass() -> None:
    full = Pipeline().decide([(0.2, 0.3, 0.9)]).observers[0]
    half = Pipeline(reliability=[0.5]).decide([(0.2, 0.3, 0.9)]).observers[0]
    for element, value in full.items():
        expected = value * 0.5 + (0.5 if element == "Sp|Pa|Cy" else 0.0)
        assert half[element] == pytest.approx(expected)


def test_decide_masses_counts_absent_elements_zero(pipeline: Pipeline) -> None:
    d = pipeline.decide_masses({"Pa": 0.6, "Cy|Pa": 0.4})
    assert (d.outcome, d.step) == ("Pa", "sub_p3")  # Pa|Cy = 0.4 > t_C, m(Pa) > m(Cy)
    assert d.fused["Pa|Cy"] == 0.4 and d.fused["Sp"] == 0.0 and d.observers == ()


def test_decide_masses_checks_the_sum_within_the_tolerance(pipeline: Pipeline) -> None:
    with pytest.raises(ValueError, match="sum"):
        pipeline.decide_masses({"Sp": 0.5})
    assert pipeline.decide_masses({"Sp": 0.5, "Pa": 0.4999}, tolerance=1e-3).outcome == "Sp"


def test_params_override_the_net(pipeline: Pipeline) -> None:
    opened = Pipeline(params={"hold": 0.95})
    d = opened.decide(TABLE4[3.14]["truths"])
    assert (d.outcome, d.step) == ("Cy", "D")  # the paper's "Cylinder" for 3.14 s
    assert opened.params["hold"] == 0.95 and pipeline.params["hold"] == 0.25


def test_params_include_the_neutrosophication() -> None:
    d = Pipeline(params={"c_total": 1.0}).decide([(0.9, 0.1, 0.2)])
    assert d.observers[0]["Sp|Pa|Cy"] == pytest.approx(1 - 0.8)


@pytest.mark.parametrize("params, message", [
    ({"hodl": 0.3}, "unknown param 'hodl'; valid params: c_pair, c_total, eps, hold, t_A, t_B, t_C"),
    ({"hold": float("nan")}, "expected a finite number"),
    ({"hold": "high"}, "expected a number, got the text"),
])
def test_bad_params_are_refused(params: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        Pipeline(params=params)


@pytest.mark.parametrize("observers, message", [
    ([], "no observer"),
    ([(0.5, 0.5)], "gives 2 truths"),
    ([(0.5, 1.5, 0.2)], "truth of Pa is 1.5"),
    ([(0.5, float("nan"), 0.2)], "truth of Pa"),
    ([{"Sp": 0.1, "Pa": 0.2}], "expected the keys Sp, Pa, Cy"),
    ([(0.5, True, 0.2)], "truth of Pa"),
    ("0.5,0.5,0.5", "one entry per observer"),
])
def test_bad_observers_are_refused(pipeline: Pipeline, observers, message: str) -> None:
    with pytest.raises(PipelineError, match=message):
        pipeline.decide(observers)


def test_reliabilities_must_match_the_observers() -> None:
    with pytest.raises(PipelineError, match="2 observers but 1 reliabilities"):
        Pipeline(reliability=[0.9]).decide([(0.1, 0.2, 0.3), (0.1, 0.2, 0.3)])
    with pytest.raises(PipelineError, match=r"in \[0, 1\]"):
        Pipeline(reliability=[1.2])


def test_previous_must_be_a_shape(pipeline: Pipeline) -> None:
    with pytest.raises(PipelineError, match="not a shape"):
        pipeline.decide([(0.1, 0.2, 0.3)], previous="hold")


def test_a_net_of_another_frame_is_refused(tmp_path) -> None:
    net = tmp_path / "other.yaml"
    net.write_text("net: other\nreads: {x: m(Ball)}\nplaces: {start: {tokens: 1}, done: {outcome: Sp}}\n"
                   "transitions:\n  - {id: go, in: [start], out: [done], guard: x >= 0}\n")
    with pytest.raises(ValueError, match="Ball"):
        Pipeline(net=str(net))


def test_a_net_reading_other_values_than_masses_is_refused(tmp_path) -> None:
    net = tmp_path / "speed.yaml"
    net.write_text("net: speed\nreads: {speed: null}\nplaces: {start: {tokens: 1}, done: {outcome: Sp}}\n"
                   "transitions:\n  - {id: go, in: [start], out: [done], guard: speed >= 0}\n")
    with pytest.raises(PipelineError, match="not a mass"):
        Pipeline(net=str(net))


def test_a_net_with_an_outcome_that_is_no_shape_nor_hold_is_refused(tmp_path) -> None:
    net = tmp_path / "foo.yaml"
    net.write_text("net: x\nreads: {a: m(Sp)}\nplaces: {s: {tokens: 1}, b: {outcome: foo}}\n"
                   "transitions:\n  - {id: t1, in: [s], out: [b]}\n")
    with pytest.raises(PipelineError) as caught:
        Pipeline(net=str(net))
    message = str(caught.value)
    assert "'foo'" in message and "foo.yaml" in message and "Sp, Pa, Cy, hold" in message
    with pytest.raises(PipelineError, match="'pass'"):   # a sub-net alone ends in 'pass'
        Pipeline(net="sub_p1")


@pytest.mark.parametrize("name", ["decision", "sub_p1", "sub_p2", "sub_p3"])
def test_a_shipped_net_the_pipeline_runs_labels_every_outcome_with_a_stage(name: str) -> None:
    # step is the stage of the last labelled transition fired: never None for these nets
    try:
        pipeline = Pipeline(net=name)
    except PipelineError as exc:
        assert "'pass'" in str(exc)
        return
    flat = pipeline.machine.net
    ends = [t for t in flat.transitions if set(t.outputs) & set(flat.outcome_places)]
    assert ends and all(t.stage is not None for t in ends)
    frames = np.random.default_rng(0).random((2000, 2, 3))
    assert None not in set(pipeline.run_frames(frames).step)


def test_unknown_rule_lists_the_rules() -> None:
    with pytest.raises(PipelineError, match="valid rules: classic, paper"):
        Pipeline(rule="yager")


def test_trace_on_request(pipeline: Pipeline) -> None:
    assert pipeline.decide([(0.1, 0.2, 0.9)]).trace is None
    traced = pipeline.decide([(0.1, 0.2, 0.9)], trace=True)
    data = traced.trace.to_dict()
    assert data["outcome"] == traced.outcome == "Cy" and len(data["steps"]) == len(traced.fired)


def test_run_frames_equals_pushing_each_frame(pipeline: Pipeline) -> None:
    rng = np.random.default_rng(7)
    truths = rng.random((40, 2, 3))
    truths[5, 1] = np.nan
    truths[6] = np.nan
    results = pipeline.run_frames(truths, dwell=2)
    seq = pipeline.sequence(dwell=2)
    for i in range(len(truths)):
        rows = [None if np.isnan(r).all() else tuple(r) for r in truths[i]]
        d = seq.push(rows)
        assert (results.outcome[i], results.decision[i], results.step[i], results.fired[i]) == (
            d.outcome, d.decision, d.step, d.fired)
        assert results.fused[i] == pytest.approx([d.fused[e] for e in pipeline.fused_elements])
    assert np.isnan(results.observers[5, 1]).all() and results.observers.shape == (40, 2, 7)
    assert results.outcome[6] == "hold"


@settings(max_examples=60, deadline=None)
@given(st.lists(observer, min_size=1, max_size=4), st.sampled_from([None, "Sp", "Pa", "Cy"]))
def test_every_input_gets_one_outcome_and_the_decision_follows_it(observers, previous) -> None:
    p = _shared()
    d = p.decide(observers, previous=previous)
    assert isinstance(d, Decision) and d.outcome in ("Sp", "Pa", "Cy", "hold")
    assert d.decision == (d.outcome if d.outcome != "hold" else previous)
    assert math.fsum(d.fused.values()) == pytest.approx(1.0, abs=1e-9)
    assert all(v >= 0 for v in d.fused.values())


_PIPELINE: list[Pipeline] = []


def _shared() -> Pipeline:
    if not _PIPELINE:
        _PIPELINE.append(Pipeline())
    return _PIPELINE[0]


def test_the_api_page_examples_run() -> None:
    import doctest
    from pathlib import Path

    page = Path(__file__).resolve().parents[2] / "docs" / "api.md"
    failures, tried = doctest.testfile(str(page), module_relative=False)
    assert tried > 10 and failures == 0


@pytest.mark.parametrize("rule", ["paper", "pcr5"])
def test_a_param_outside_the_range_the_net_declares_is_refused_when_the_pipeline_is_built(rule):
    with pytest.raises(PipelineError, match=r"'hold' = 3 is outside its range \[0, 1\]"):
        Pipeline(rule=rule, params={"hold": 3})
