"""PNML import (SPEC section 9): other tools' dialects, what cannot be represented, round trips.

The fixtures under fixtures/pnml/ are small files written for these tests in the dialects of
the Model Checking Contest (namespace, nested pages, a reference place), pm4py (no namespace,
``pnmlcoremodel``, ProM tool blocks, final markings), SNAKES (black-token multisets) and
TAPAAL (an inhibitor arc, ``type="P/T net"``).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cli.main import main
from petri.engine import compile as compile_machine
from petri.errors import LoadError
from petri.flatten import flatten
from petri.loader import load
from petri.pnml import from_pnml, read_pnml, to_pnml
from petri.statespace import statespace

HERE = Path(__file__).resolve().parent
PNML = HERE / "fixtures" / "pnml"
ROOT = HERE.parents[1]
EXAMPLES = ROOT / "docs" / "examples" / "nets"


def test_a_model_checking_contest_file_with_nested_pages_and_a_reference_place():
    net = read_pnml(PNML / "mcc_mutex.pnml")
    assert net.name == "Mutex_PT_2"
    assert set(net.places) == {"idle1", "idle2", "lock", "crit1", "crit2"}
    enter1 = next(t for t in net.transitions if t.path == "Mutex_PT_2/enter1")
    assert dict(enter1.inputs) == {"idle1": 1, "lock": 1}
    space = statespace(net)
    assert (space.states, space.edges, space.safe) == (3, 4, True)


def test_a_pm4py_file_without_namespace_and_with_weights():
    net = read_pnml(PNML / "pm4py_sequence.pnml")
    assert dict(net.initial_marking) == {"source": 1}
    a = next(t for t in net.transitions if t.path == "net1/a")
    assert dict(a.outputs) == {"p_3": 2}
    assert statespace(net).states == 3


def test_a_snakes_file_with_black_token_multisets():
    net = read_pnml(PNML / "snakes_buffer.pnml")
    assert dict(net.initial_marking) == {"ready": 2}
    assert statespace(net).bounds == {"buffer/ready": 2, "buffer/done": 2}


def test_a_tapaal_file_with_an_inhibitor_arc_and_dashed_ids():
    net = read_pnml(PNML / "tapaal_inhibitor.pnml")
    assert set(net.places) == {"P_0", "P_1", "P_2"}
    t0 = net.transitions[0]
    assert dict(t0.inhibit) == {"P_1": 3} and t0.path == "TAPN_1/T_0"
    space = statespace(net)
    assert space.bounds["TAPN_1/P_1"] == 3 and space.deadlocks == 1


@pytest.mark.parametrize("name, words", [
    ("colored.pnml", "symmetricnet"),
    ("transport.pnml", "a transport arc cannot be represented"),
    ("symbolic.pnml", r"'x\+1' is not a whole number"),
])
def test_what_a_p_t_net_cannot_say_is_a_one_line_error(name, words):
    with pytest.raises(LoadError, match=words) as info:
        read_pnml(PNML / name)
    assert "\n" not in str(info.value) and str(info.value).startswith(str(PNML / name))


@pytest.mark.parametrize("label, words", [
    ('<param name="t" value="abc"/>', "<param name='t'>: value='abc' is not a number"),
    ('<param name="t" value="0.5" min="low" max="1"/>', "min='low' is not a number"),
    ('<data name="x" key="x" low="1" high="[2]"/>', "high='[2]' is not a number"),
    # what the YAML loader refuses (a param or a range must be finite, min <= max), in its words
    ('<param name="t" value="inf"/>', "<param name='t'>: value must be a finite number, got inf"),
    ('<data name="x" key="x" low="0" high="nan"/>', "<data name='x'>: high must be a finite number, got nan"),
    ('<data name="x" key="x" low="2" high="1"/>', "<data name='x'>: high 1 is below low 2; expected low <= high"),
    ('<param name="t" value="0.5" min="1" max="0"/>', "<param name='t'>: max 0 is below min 1; expected min <= max"),
])
def test_a_malformed_number_in_our_toolspecific_block_is_a_one_line_error(label, words):
    head, tail = to_pnml(load(EXAMPLES / "mutex.yaml")).split("<toolspecific", 1)
    attrs, rest = tail.split(">", 1)  # the net's own block, which holds its choice
    assert not attrs.endswith("/")
    broken = f"{head}<toolspecific{attrs}>{label}{rest}"
    with pytest.raises(LoadError, match=words.replace("[", r"\[").replace("]", r"\]")) as err:
        from_pnml(broken, filename="bad.pnml")
    assert str(err.value).startswith("bad.pnml: ") and "\n" not in str(err.value)


def test_a_file_that_is_not_xml_or_not_pnml_is_one_line(tmp_path):
    bad = tmp_path / "x.pnml"
    bad.write_text("<pnml><net id='n'>" + "<place id='p'/>" * 2000 + "\n<oops")
    with pytest.raises(LoadError, match=r"x.pnml:2:\d+: not XML") as info:
        read_pnml(bad)
    assert len(str(info.value)) < 200
    with pytest.raises(LoadError, match="not a PNML document"):
        from_pnml("<html/>")
    with pytest.raises(LoadError, match="entity"):
        from_pnml('<!DOCTYPE x [<!ENTITY a "aaaa">]><pnml/>')


def test_every_command_that_takes_net_takes_a_pnml_file(capsys, tmp_path):
    mutex = str(PNML / "mcc_mutex.pnml")
    assert main(["statespace", mutex, "--json"]) == 0
    assert '"states": 3' in capsys.readouterr().out
    assert main(["check", mutex, "--samples", "5"]) == 0
    capsys.readouterr()
    assert main(["export", mutex, "--pnml", str(tmp_path / "again.pnml")]) == 0
    assert main(["render", mutex, "-o", str(tmp_path / "m.dot")]) == 0
    capsys.readouterr()
    bad = tmp_path / "bad.pnml"
    bad.write_text("<pnml>\n" + "x" * 5000)
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and len(err) < 300


# ---------------------------------------------------------------- round trips


def shape(flat):
    """Everything a flat net says, as plain data (guards by their text)."""
    return {
        "name": flat.name,
        "choice": flat.choice,
        "places": {n: (p.tokens, p.outcome, p.capacity) for n, p in flat.places.items()},
        "transitions": [(t.path, dict(t.inputs), dict(t.outputs), dict(t.inhibit), t.priority,
                         t.stage, None if t.guard is None else " ".join(t.guard.text.split()),
                         dict(t.names)) for t in flat.transitions],
        "params": dict(flat.params),
        "ranges": {k: (r.low, r.high) for k, r in flat.param_ranges.items()},
        "data": {n: (d.read, d.key, d.low, d.high) for n, d in flat.data.items()},
    }


CAPPED = """
net: capped
choice: random
params: {limit: {default: 2, min: 0, max: 9}}
reads: {level: {read: null, min: 0, max: 5}}
places: {ready: {tokens: 1}, buffer: {capacity: 3}, alarm: {}, done: {outcome: done}}
transitions:
  - {id: produce, in: [ready], out: [ready, buffer], guard: level < limit, stage: fill}
  - {id: ring, in: [ready], out: [alarm], inhibit: {buffer: 2}, priority: 1}
  - {id: stop, in: [ready], out: [done], priority: 2}
"""


@pytest.mark.parametrize("source", ["mutex", "thermostat", "philosophers", "producer_consumer",
                                    "capped", "decision"])
def test_a_yaml_net_is_the_same_after_pnml_out_and_in(source):
    from cli.pipeline.binder import MassBinder

    if source == "capped":
        net = load(CAPPED)
    elif source == "decision":
        net = load(ROOT / "nets" / "decision.yaml", binder=MassBinder())
    else:
        net = load(EXAMPLES / f"{source}.yaml")
    original = flatten(net)
    back = from_pnml(to_pnml(net), binder=MassBinder())
    assert shape(back) == shape(original)


def test_the_decision_net_decides_the_same_after_a_round_trip():
    from cli.pipeline.binder import MassBinder

    net = load(ROOT / "nets" / "decision.yaml", binder=MassBinder())
    a = compile_machine(net, binder=MassBinder())
    b = compile_machine(from_pnml(to_pnml(net), binder=MassBinder()), binder=MassBinder())
    rng = np.random.default_rng(1)
    for _ in range(200):
        values = {k: float(v) for k, v in zip(a.inputs, rng.dirichlet(np.ones(len(a.inputs))))}
        assert a.run(values).fired == b.run(values).fired
