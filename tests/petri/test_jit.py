"""The numba net function equals the numpy batch path and the single run (issue 5)."""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest
import yaml

import petri
from cli.pipeline.binder import MassBinder
from petri.batch import BatchMachine
from fast_nets import EDGES, MACHINES, ROOT

jit = pytest.importorskip("petri.jit")
pytest.importorskip("numba")

ACYCLIC = sorted(n for n, m in MACHINES.items() if jit.net_source(m) is not None)


@functools.lru_cache(maxsize=None)
def _jit(name):
    return jit.JitNet(MACHINES[name])


def _outcome(fn, *args):
    try:
        return fn(*args)
    except petri.RunError as exc:
        return type(exc), str(exc)


def test_only_acyclic_state_machines_are_compiled():
    assert "decision.yaml" in ACYCLIC and "core_loop.yaml" not in ACYCLIC
    with pytest.raises(petri.BackendError, match="BatchMachine"):
        jit.JitNet(MACHINES["core_loop.yaml"])


def test_the_source_holds_only_our_own_names():
    src = jit.net_source(MACHINES["decision.yaml"])
    for text in ("gate_hold", "theta", "hold", "m(Sp", "sub_p1", "eps"):
        assert text not in src.source.replace("def net", "")
    assert src.paths[0] == () and len(set(src.paths)) == len(src.paths)


@pytest.mark.parametrize("name", ACYCLIC)
def test_jit_rows_equal_the_numpy_batch_and_its_errors(name):
    machine = MACHINES[name]
    rng = np.random.default_rng(len(name))
    rows = rng.choice(np.array(EDGES + [0.1, -0.5, 2.0]), size=(400, len(machine.inputs)))
    rows[:50] = rng.random((50, len(machine.inputs)))
    for params in ({}, {k: 0.0 for k in machine.params}):
        params = {k: v for k, v in params.items() if k != "eps"}
        got = _outcome(_jit(name).run, rows, params)
        want = _outcome(lambda r: BatchMachine(machine, params).run(r), rows)
        if isinstance(want, tuple) and isinstance(want[0], type):
            assert got == want
        else:
            assert (got[0] == want.outcome).all() and (got[1] == want.path).all()


def test_a_conflict_at_equal_priority_is_the_interpreters_run_error():
    machine = MACHINES["ext_conflict.yaml"]
    rows = np.array([[0.1], [0.9], [0.5]])
    with pytest.raises(petri.RunError) as exc:
        _jit("ext_conflict.yaml").run(rows)
    with pytest.raises(petri.RunError) as ref:
        machine.interpret({machine.inputs[0]: 0.5})
    assert str(exc.value) == f"row 2: {ref.value}"
    outcome, path = _jit("ext_conflict.yaml").run(rows[:2])
    assert [_jit("ext_conflict.yaml").outcomes[o] for o in outcome] == [
        machine.run_vector([0.1])[0], machine.run_vector([0.9])[0]]


def test_a_division_by_zero_is_re_run_on_the_interpreter(tmp_path):
    path = tmp_path / "div.yaml"
    path.write_text(
        "net: div\nreads: {x: null, y: null}\n"
        "places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}\n"
        "transitions:\n"
        "  - {id: up, in: [start], out: [hi], guard: y != 0 and x / y > 1}\n"
        "  - {id: down, in: [start], out: [lo], priority: 1}\n"
        "  - {id: boom, in: [start], out: [lo], priority: 2, guard: \"x / y > max(x, y, 1)\"}\n")
    machine = petri.compile(petri.load(path))
    net = jit.JitNet(machine)
    outcome, fired = net.run(np.array([[2.0, 1.0], [0.5, 1.0], [1.0, 0.0]]))
    assert [net.outcomes[o] for o in outcome] == ["high", "low", "low"]
    bad = path.read_text().replace("y != 0 and x / y > 1", "x / y > 1")
    path.write_text(bad)
    machine = petri.compile(petri.load(path))
    with pytest.raises(petri.RunError, match="division by zero") as exc:
        jit.JitNet(machine).run(np.array([[2.0, 1.0], [1.0, 0.0]]))
    assert str(exc.value).startswith("row 1: ")


def _cases(test_file: Path):
    doc = yaml.safe_load(test_file.read_text())
    binder = MassBinder()
    for case in doc["cases"]:
        values = {}
        for key, v in (case.get("inputs") or {}).items():
            if "(" in key:
                func, arg = key.split("(", 1)
                key = binder.key(func, arg[:-1])
            values[key] = float(v)
        yield case, values


@pytest.mark.parametrize("name", ["decision", "sub_p1", "sub_p2", "sub_p3"])
def test_the_shipped_net_tests_inputs_decide_as_the_interpreter(name):
    machine = MACHINES[f"{name}.yaml"]
    net = _jit(f"{name}.yaml")
    cases = list(_cases(ROOT / "nets" / "tests" / f"test_{name}.yaml"))
    assert cases
    for case, values in cases:
        row = np.array([[values.get(k, 0.0) for k in machine.inputs]])
        params = case.get("params") or {}
        ref = machine.interpret(dict(zip(machine.inputs, row[0])), params)
        outcome, path = net.run(row, params)
        assert net.outcomes[outcome[0]] == ref.outcome
        assert tuple(machine.net.transitions[k].path for k in net.paths[path[0]]) == ref.fired
