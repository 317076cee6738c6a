"""The generated single-run path equals the reference interpreter (issue 5, item 1)."""
from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import petri
from fast_nets import EDGES, MACHINES
from petri.codegen import generate_source

VALUE = st.one_of(st.sampled_from(EDGES), st.floats(0.0, 1.0), st.floats(-2.0, 2.0))


def _outcome(fn):
    try:
        return fn()
    except petri.PetriError as exc:
        return type(exc), str(exc)


@pytest.mark.parametrize("name", sorted(MACHINES))
@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_the_generated_run_equals_the_interpreter(name, data):
    machine = MACHINES[name]
    values = {k: data.draw(VALUE, label=k) for k in machine.inputs}
    params = {k: data.draw(st.one_of(st.just(v), VALUE), label=k)
              for k, v in machine.params.items()}
    want = _outcome(lambda: machine.interpret(values, params))
    assert _outcome(lambda: machine.run(values, params)) == want
    x = [values[k] for k in machine.inputs]
    got = _outcome(lambda: machine.run_vector(x, params))
    if isinstance(want, petri.RunResult):
        assert got == (want.outcome, want.fired, want.stage)
    else:
        assert got == want


def test_conflicts_step_bounds_and_bad_input_raise_the_interpreters_errors():
    loop = MACHINES["core_loop.yaml"]
    with pytest.raises(petri.RunError, match="did not stop within") as fast:
        loop.run({})
    with pytest.raises(petri.RunError) as slow:
        loop.interpret({})
    assert str(fast.value) == str(slow.value)
    decision = MACHINES["decision.yaml"]
    with pytest.raises(petri.InputError, match="missing input value 'm\\(Sp\\)'"):
        decision.run({"m(Sp|Pa|Cy)": 0.1})
    with pytest.raises(petri.InputError, match="unknown param 'nope'"):
        decision.run_vector([0.0] * len(decision.inputs), {"nope": 1})
    with pytest.raises(petri.InputError, match="must be a number"):
        decision.run({k: "0.5" for k in decision.inputs})
    with pytest.raises(petri.InputError, match="expected 13 input values"):
        decision.bind().run_vector([0.1])


def test_a_bound_machine_bakes_its_params_and_is_cached():
    m = MACHINES["decision.yaml"]
    assert m.bind({"hold": 0.5}) is m.bind({"hold": 0.5})
    x = [0.3] + [0.0] * (len(m.inputs) - 1)
    assert m.bind({"hold": 0.5}).run_vector(x)[0] != "hold"
    assert m.bind().run_vector(x)[0] == "hold"


def test_generated_source_holds_no_user_text():
    m = MACHINES["decision.yaml"]
    source, _, _ = generate_source(m.codegen_tables(), None)
    for word in ("Sp", "Pa", "Cy", "theta", "hold", "decision", "gate", "m("):
        assert word not in source
