"""``dsmt-grasp check NET`` (SPEC sections 6-7, issue 4 acceptance): findings and exit status."""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

import nets
from cli.main import main
from cli.pipeline.sampler import ELEMENTS, GROUPS, FusedMassSampler

D_PA_GUARD = "guard: argmax(eps, d_Sp, d_Pa, d_Cy) == 1"
GATE_PASS_GUARD = "guard: theta < hold - eps"


@pytest.fixture
def net_copy(tmp_path):
    """The shipped nets copied to a folder, so one guard can be edited."""
    for name in ("decision", "sub_p1", "sub_p2", "sub_p3"):
        shutil.copy(nets.path(name), tmp_path / f"{name}.yaml")

    def edit(old: str, new: str):
        path = tmp_path / "decision.yaml"
        text = path.read_text(encoding="utf-8")
        assert old in text, "the shipped decision net changed; update this test's guard text"
        path.write_text(text.replace(old, new), encoding="utf-8")
        return str(path)
    return edit


@pytest.mark.parametrize("net", ["decision", "sub_p1", "sub_p2", "sub_p3"])
def test_every_shipped_net_passes_the_check(net, capsys):
    assert main(["check", net, "--samples", "500"]) == 0
    assert "0 finding(s)" in capsys.readouterr().out


def test_an_unsatisfiable_guard_fails_and_names_the_transition_no_sample_enabled(net_copy, capsys):
    path = net_copy(D_PA_GUARD, "guard: 0 > 1 and (" + D_PA_GUARD[len("guard: "):] + ")")
    assert main(["check", path, "--samples", "300"]) == 1
    out = capsys.readouterr().out
    assert "never-enabled" in out and "decision/D_Pa" in out


def test_inputs_left_without_an_outcome_fail_and_one_such_input_is_printed(net_copy, capsys):
    # the gate passes only below hold/2: masses on Θ in [hold/2, hold) reach no outcome
    path = net_copy(GATE_PASS_GUARD, "guard: theta < hold / 2 - eps")
    assert main(["check", path, "--samples", "300"]) == 1
    out = capsys.readouterr().out
    assert "sample-no-outcome" in out
    assert "m(Sp|Pa|Cy)" in out                      # the counterexample's inputs are shown


def test_a_cycle_in_a_net_without_inputs_is_found_in_one_sample(tmp_path, capsys):
    path = tmp_path / "cyc.yaml"
    path.write_text("net: x\nplaces: {a: {tokens: 1}, b: {outcome: b}}\n"
                    "transitions:\n  - {id: t, in: [a], out: [a]}\n", encoding="utf-8")
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert "finding sample-step-bound: sample 1 (seed 0) fails" in out and "x/t" in out
    assert out.rstrip().endswith("1 samples")


def test_json_gives_the_report_keys_and_the_exit_status(capsys):
    assert main(["check", "sub_p1", "--samples", "50", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {"net", "ok", "exit_status", "findings", "warnings", "stats"} <= set(report)
    assert report["ok"] is True and report["exit_status"] == 0
    assert report["stats"]["samples"] == 50 + len(FusedMassSampler().edge_cases)


def test_the_same_seed_gives_the_same_report(capsys):
    main(["check", "decision", "--samples", "200", "--seed", "3", "--json"])
    first = capsys.readouterr().out
    main(["check", "decision", "--samples", "200", "--seed", "3", "--json"])
    assert capsys.readouterr().out == first


def test_an_unknown_param_is_a_usage_error_listing_the_valid_ones(capsys):
    assert main(["check", "decision", "--param", "nope=1"]) == 2
    err = capsys.readouterr().err
    assert "nope" in err and "hold" in err and "c_total" in err


def test_a_net_that_does_not_load_is_status_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("net: bad\nplaces: {a: {}}\ntransitions:\n  - {id: t, in: [nowhere], out: [a]}\n")
    assert main(["check", str(bad)]) == 2
    assert "bad.yaml" in capsys.readouterr().err


def test_a_deep_path_in_a_message_is_kept_whole_with_its_line_and_column(tmp_path, capsys):
    folder = tmp_path / ("deep_folder_" * 8) / "nets"
    folder.mkdir(parents=True)
    bad = folder / "bad.yaml"
    bad.write_text("net: bad\nplaces: {a: {}}\ntransitions:\n  - {id: t, in: [nowhere], out: [a]}\n")
    assert len(str(bad)) > 100
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4:" in err and "characters)" not in err


class TestSampler:
    """The application sampler: realistic fused masses, Dirichlet masses and edge cases."""

    def test_every_random_sample_is_a_mass_on_the_hyper_power_set(self):
        sampler, rng = FusedMassSampler(), np.random.default_rng(0)
        for _ in range(300):
            sample = sampler(rng)
            assert set(sample) == {f"m({e})" for e in ELEMENTS}
            assert min(sample.values()) >= 0 and sum(sample.values()) == pytest.approx(1)

    def test_the_same_seed_gives_the_same_samples(self):
        def draw():
            sampler, rng = FusedMassSampler(), np.random.default_rng(5)
            return [sampler(rng) for _ in range(50)]
        assert draw() == draw()

    def test_edge_cases_include_zeros_the_vacuous_mass_ties_and_contradictions_only(self):
        cases = FusedMassSampler().edge_cases
        theta = "m(Sp|Pa|Cy)"
        assert any(all(v == 0 for v in c.values()) for c in cases)
        assert any(c[theta] == 1.0 for c in cases)
        contradictions = {f"m({e})" for e in GROUPS["B"]}
        assert any(sum(c[k] for k in contradictions) == pytest.approx(1) for c in cases)
        assert any(c["m(Sp&Pa)"] == c["m(Sp&Cy)"] == 0.5 for c in cases)

    def test_edge_cases_sit_exactly_at_the_thresholds_given(self):
        cases = FusedMassSampler({"hold": 0.2, "t_B": 0.35}).edge_cases
        assert any(c["m(Sp|Pa|Cy)"] == 0.2 for c in cases)
        assert any(c["m(Pa&Cy)"] == 0.35 for c in cases)


GAP_NET = """\
net: gap
reads: {x: null}
places: {s: {tokens: 1}, hi: {outcome: hi}, lo: {outcome: lo}}
transitions:
  - {id: up, in: [s], out: [hi], guard: x > 0.5}
  - {id: down, in: [s], out: [lo], guard: x < 0.4}
"""


def test_data_places_that_are_not_masses_are_sampled_too(tmp_path, capsys):
    # no outcome for x in [0.4, 0.5]: the check must sample x, not leave it at 0
    path = tmp_path / "gap.yaml"
    path.write_text(GAP_NET, encoding="utf-8")
    assert main(["check", str(path), "--samples", "200"]) == 1
    out = capsys.readouterr().out
    assert "sample-no-outcome" in out
    assert "inputs {x: " in out                      # the counterexample's input is shown
    assert "never-enabled" not in out                 # both guards were met by some sample


def test_the_app_sampler_draws_every_input_key():
    sampler = FusedMassSampler(keys=["m(Sp)", "x", "y"])
    rng = np.random.default_rng(0)
    draws = [sampler(rng) for _ in range(50)]
    assert all({"m(Sp)", "x", "y"} <= set(d) for d in draws)
    assert len({d["x"] for d in draws}) == 50 and all(0.0 <= d["x"] <= 1.0 for d in draws)
    assert {e["x"] for e in sampler.edge_cases} == {0.0, 1.0, 0.5}
