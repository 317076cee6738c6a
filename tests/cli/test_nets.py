"""The shipped nets (SPEC section 5): they load, partition the inputs exactly, and their YAML
net tests fire every transition."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings, strategies as st

import nets
import petri
from cli.pipeline.binder import MassBinder

NETS = ("decision", "sub_p1", "sub_p2", "sub_p3")
STAGES = {"decision": {"gate", "D"}, "sub_p1": {"sub_p1"}, "sub_p2": {"sub_p2"}, "sub_p3": {"sub_p3"}}


@pytest.fixture(scope="module")
def machines() -> dict[str, "petri.Machine"]:
    binder = MassBinder()
    return {name: petri.compile(petri.load(nets.path(name), binder=binder), binder=binder) for name in NETS}


@pytest.mark.parametrize("name", NETS)
def test_shipped_net_loads_with_its_params_and_stage_labels(name: str) -> None:
    net = petri.load(nets.path(name), binder=MassBinder())
    assert net.name == name and net.doc and "Figure" in net.doc
    assert {t.stage for t in net.transitions if t.stage} == STAGES[name]
    assert all(t.doc for t in net.transitions) and all(s.doc for s in net.substitutions)
    assert net.params["eps"] == 1e-12


def test_decision_declares_the_whole_param_namespace(machines) -> None:
    assert dict(machines["decision"].params) == {"hold": 0.25, "t_A": 0.3, "t_B": 0.3, "t_C": 0.3, "eps": 1e-12}


def test_decision_outcomes_and_substitutions_take_the_subnets_names() -> None:
    net = petri.load(nets.path("decision"), binder=MassBinder())
    assert {p.outcome for p in net.places.values() if p.outcome} == {"hold", "Sp", "Pa", "Cy"}
    assert [s.id for s in net.substitutions] == [s.net.name for s in net.substitutions] == ["sub_p1", "sub_p2", "sub_p3"]


def test_grasp_table_is_data() -> None:
    from cli.pipeline.grasps import load

    table = load()
    assert {k: (g.name, g.grasp, g.family) for k, g in table.items()} == {
        "Sp": ("sphere", "spherical", "power"),
        "Pa": ("parallelepiped", "prismatic", "precision"),
        "Cy": ("cylinder", "cylindrical", "power"),
    }


def _net_tests() -> list[Path]:
    return sorted((nets.DIRECTORY / "tests").glob("test_*.yaml"))


def test_there_is_a_net_test_per_shipped_net() -> None:
    assert {p.stem.removeprefix("test_") for p in _net_tests()} == set(NETS)


@pytest.mark.parametrize("name", NETS)
def test_net_tests_fire_every_transition(machines, name: str) -> None:
    """Runs each case's inputs on the machine; together the cases fire every transition."""
    binder = MassBinder()
    net = petri.load(nets.path(name), binder=binder)
    doc = yaml.safe_load((nets.DIRECTORY / "tests" / f"test_{name}.yaml").read_text())
    machine = machines[name]
    by_place = {d.name: d.key for d in net.data.values()}
    fired: set[str] = set()
    for case in doc["cases"]:
        values = {key: 0.0 for key in machine.inputs}
        for k, v in case["inputs"].items():
            values[by_place.get(k) or binder.key("m", k[2:-1])] = v
        result = machine.run(values, params=case.get("params"))
        assert result.outcome == case["outcome"], case["name"]
        assert list(result.fired) == case["fired"], case["name"]
        fired |= set(result.fired)
    assert fired == {t.path for t in petri.flatten(net).transitions}


# Values from a small set make exact ties and ties within eps common.
close = st.sampled_from([0.0, 0.1, 0.25, 0.3, 0.3 - 5e-13, 0.3 + 5e-13, 0.3 + 2e-12, 0.4, 0.4 + 5e-13, 0.6])


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_every_input_ends_in_exactly_one_outcome(machines, data) -> None:
    """The argmax cases partition the inputs exactly, also at ties: no run error, one outcome."""
    for name, machine in machines.items():
        values = {key: data.draw(close, label=key) for key in machine.inputs}
        outcome = machine.run(values).outcome
        assert outcome in ({"hold", "Sp", "Pa", "Cy"} if name == "decision" else {"Sp", "Pa", "Cy", "pass"})
