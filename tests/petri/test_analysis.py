"""``check``: structure, control skeleton, P-invariants, sampling; exit statuses."""
from __future__ import annotations

import json

import numpy as np

from ext_nets import fixture, flat
from petri.analysis import check, check_path, net_graph, skeleton, structural_conflicts
from petri.invariants import farkas, incidence_matrix, p_invariants
from petri.loader import load
from petri.model import FlatNet, FlatTransition, Marking, Place
from petri.sampling import UniformSampler, sample_net


def kinds(report):
    return [f.kind for f in report.findings]


# ---------------------------------------------------------------- a sound net


def test_a_sound_cascade_has_no_findings_and_exit_status_0():
    report = check(load(fixture("cascade")), samples=200)
    assert report.findings == []
    assert report.ok and report.exit_status == 0
    assert report.stats["samples"] == 203  # 200 random + all-0, all-1, all-equal
    assert report.stats["bounds"] == {"start": 1, "next": 1, "held": 1, "A": 1, "B": 1}


def test_the_report_serialises_to_json():
    data = json.loads(json.dumps(check(flat("cascade"), samples=10).to_json()))
    assert data["ok"] is True and data["exit_status"] == 0
    assert data["invariants"] == [{"start": 1, "next": 1, "held": 1, "A": 1, "B": 1}]


def test_sampling_is_seeded():
    a = sample_net(flat("cascade"), samples=50, seed=3)
    b = sample_net(flat("cascade"), samples=50, seed=3)
    assert a.enabled == b.enabled


# ---------------------------------------------------------------- structure


def test_the_net_graph_is_bipartite_with_read_arcs_from_data_places():
    g = net_graph(flat("cascade"))
    assert g.has_edge(("p", "start"), ("t", "ext_cascade/gate"))
    assert g.edges[("d", "pick/x"), ("t", "ext_cascade/pick/to_A")]["read"] is True
    assert all({u[0], v[0]} in ({"p", "t"}, {"d", "t"}) for u, v in g.edges)


def test_a_place_no_token_can_reach_and_a_transition_without_input_are_findings():
    net = FlatNet("n", {"s": Place("s", 1), "orphan": Place("orphan"), "out": Place("out", outcome="o")},
                  (FlatTransition("n/go", {"s": 1}, {"out": 1}, None),
                   FlatTransition("n/spring", {}, {"orphan": 1}, None)), {}, {})
    report = check(net, samples=0)
    assert "source-transition" in kinds(report)
    assert report.exit_status == 1


def test_unreachable_place_is_named():
    report = check(flat("grow"), samples=0)
    assert any(f.kind == "unreachable-place" and f.where == "done" for f in report.findings)


# ---------------------------------------------------------------- skeleton


def test_unbounded_growth_is_found_as_an_omega_place():
    sk = skeleton(flat("grow"))
    assert sk.unbounded == ("count",)
    assert "unbounded" in kinds(check(flat("grow"), samples=0))


def test_exceeding_the_marking_bound_is_reported():
    # a 1-safe ring of 12 places visited by 12 tokens' worth of states: bound it at 5
    places = {f"p{i}": Place(f"p{i}", 1 if i == 0 else 0) for i in range(12)}
    ring = tuple(FlatTransition(f"n/t{i}", {f"p{i}": 1}, {f"p{(i + 1) % 12}": 1}, None)
                 for i in range(12))
    report = check(FlatNet("n", places, ring, {}, {}), samples=0, max_markings=5)
    # no outcome places: an unfinished search is worth a warning, not a failure
    assert "state-space" in [w.kind for w in report.warnings] and report.ok


def test_a_skeleton_dead_end_that_is_not_an_outcome_is_a_finding():
    report = check(flat("gaps"), samples=0)
    dead = [f for f in report.findings if f.kind == "dead-end"]
    assert len(dead) == 1 and "'stuck': 1" in dead[0].message


def test_a_transition_that_can_never_have_its_tokens_is_dead():
    net = FlatNet("n", {"s": Place("s", 1), "a": Place("a", outcome="a"), "never": Place("never")},
                  (FlatTransition("n/go", {"s": 1}, {"a": 1}, None),
                   FlatTransition("n/stuck", {"never": 1}, {"a": 1}, None)), {}, {})
    report = check(net, samples=0)
    assert [f.where for f in report.findings if f.kind == "dead-transition"] == ["n/stuck"]


def test_a_guard_free_transition_pre_empts_lower_priorities_in_the_skeleton():
    net = FlatNet("n", {"s": Place("s", 1), "a": Place("a", outcome="a"), "b": Place("b", outcome="b")},
                  (FlatTransition("n/always", {"s": 1}, {"a": 1}, None),
                   FlatTransition("n/shadowed", {"s": 1}, {"b": 1}, None, priority=1)), {}, {})
    assert skeleton(net).fired() == {"n/always"}


# ---------------------------------------------------------------- conflicts


def test_equal_priority_transitions_sharing_an_input_are_structural_conflicts():
    pairs = [(a.path, b.path, p) for a, b, p in structural_conflicts(flat("exclusive"))]
    assert pairs == [("ext_exclusive/high", "ext_exclusive/low", "start")]
    assert structural_conflicts(flat("cascade")) == []


def test_a_structural_conflict_sampling_never_sees_is_a_warning():
    report = check(flat("exclusive"), samples=200)
    assert report.findings == []
    assert [w.kind for w in report.warnings] == ["structural-conflict"]
    assert report.warnings[0].message == (
        "2 transitions share input place 'start' at equal priority 0 (no sample enabled two of "
        "them at once; their guards must exclude each other): ext_exclusive/high, ext_exclusive/low")


def test_a_structural_conflict_a_sample_makes_real_is_a_finding_with_the_inputs():
    report = check(flat("conflict"), samples=200)
    conflicts = [f for f in report.findings if "conflict" in f.kind]
    assert len(conflicts) == 1, conflicts  # one overlap, reported once (issue 13)
    # the all-equal edge case is the first counterexample
    assert "(inputs {x: 0.5})" in conflicts[0].message


# ---------------------------------------------------------------- sampling


def test_an_input_that_reaches_no_outcome_is_reported_with_its_values():
    report = check(flat("gaps"), samples=100)
    no_outcome = [f for f in report.findings if f.kind == "sample-no-outcome"]
    assert len(no_outcome) == 1  # only the first counterexample
    assert "sample 1 " in no_outcome[0].message
    # inputs that are 0 are not listed (issue 13)
    assert no_outcome[0].message.endswith("inputs {} (every input 0)")


def test_a_transition_no_sample_enabled_is_named_with_the_sample_count():
    report = check(flat("gaps"), samples=100)
    never = next(f for f in report.findings if f.kind == "never-enabled")
    assert never.message == "1 transition(s) enabled by none of 103 samples: ext_gaps/never"


def test_a_run_that_does_not_stop_is_a_sampling_finding():
    report = check(flat("grow"), samples=1)
    assert "sample-step-bound" in kinds(report)


CYCLE = """
net: cyc
places: {a: {tokens: 1}, b: {outcome: b}}
transitions:
  - {id: t, in: [a], out: [a]}
"""


def test_a_net_that_reads_no_input_runs_one_sample():
    report = check(load(CYCLE), samples=1000)
    assert report.stats["samples"] == 1 and report.stats["sampling_stopped"] is None
    assert kinds(report).count("sample-step-bound") == 1 and report.exit_status == 1


def test_sampling_stops_at_the_first_run_that_hits_the_step_bound_and_says_so():
    net = load(CYCLE.replace("places:", "reads: {x: null}\nplaces:").replace(
        "out: [a]}", "out: [a], guard: x >= 0}\n  - {id: u, in: [a], out: [b], guard: x < 0}"))
    report = check(net, samples=1000)
    assert report.stats["samples"] == 1
    assert report.stats["sampling_stopped"].startswith(
        "sampling stopped at sample 1 of 1003: its run hit the step bound")
    assert kinds(report) == ["sample-step-bound"]      # no never-enabled from one sample
    assert f"note {report.stats['sampling_stopped']}" in report.lines()


def test_the_caller_supplies_the_sampler_and_its_edge_cases():
    class High:
        edge_cases = [{"x": 3.0}]

        def __call__(self, rng):
            return {"x": float(rng.uniform(0.7, 1.0))}

    report = check(flat("gaps"), sampler=High(), samples=20)
    assert report.stats["samples"] == 21
    assert "never-enabled" not in kinds(report)
    assert "sample-no-outcome" not in kinds(report)


def test_params_override_the_defaults_in_sampled_runs():
    # with hold above 1 the gate never opens: 'gate' is enabled by no sample
    report = check(flat("cascade"), samples=50, params={"hold": 2.0})
    never = next(f for f in report.findings if f.kind == "never-enabled")
    assert never.where == "ext_cascade/gate"


def test_the_default_sampler_draws_uniformly_on_the_unit_interval():
    draws = [UniformSampler(["a"])(np.random.default_rng(0))["a"] for _ in range(3)]
    assert all(0.0 <= d <= 1.0 for d in draws)


# ---------------------------------------------------------------- exit statuses


def test_a_net_that_does_not_load_has_exit_status_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("net: bad\nplaces: {a: {}}\ntransitions: [{id: t, in: [nowhere], out: [a]}]\n")
    report = check_path(bad)
    assert report.exit_status == 2 and not report.ok
    assert "nowhere" in report.load_error


def test_check_path_checks_a_net_that_loads():
    assert check_path(fixture("cascade"), samples=50).exit_status == 0
    assert check_path(fixture("gaps"), samples=5).exit_status == 1


# ---------------------------------------------------------------- P-invariants


def test_the_incidence_matrix_is_produced_minus_consumed():
    places, transitions, c = incidence_matrix(flat("grow"))
    assert places == ("clock", "count", "done") and transitions == ("ext_grow/tick",)
    assert c.tolist() == [[0], [1], [0]]


def test_p_invariants_are_minimal_semi_positive_solutions():
    net = flat("cascade")
    places, _, c = incidence_matrix(net)
    for y in farkas(c):
        vector = np.array([y.get(i, 0) for i in range(len(places))])
        assert not (vector @ c).any() and (vector >= 0).all()
    assert p_invariants(net) == [{"start": 1, "next": 1, "held": 1, "A": 1, "B": 1}]


def test_invariant_weights_are_exact_integers():
    # t consumes 2 from a, produces 3 on b: 3*a + 2*b is invariant
    net = FlatNet("n", {"a": Place("a", 2), "b": Place("b")},
                  (FlatTransition("n/t", {"a": 2}, {"b": 3}, None),), {}, {})
    assert p_invariants(net) == [{"a": 3, "b": 2}]


def test_a_weighted_token_sum_is_the_same_in_every_reachable_marking():
    net = flat("cascade")
    sk = skeleton(net)
    for inv in p_invariants(net):
        sums = {sum(w * m[p] for p, w in inv.items()) for m in sk.graph}
        assert len(sums) == 1
