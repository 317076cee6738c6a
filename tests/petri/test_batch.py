"""The batch path equals the single-run path row by row (issue 5, item 2)."""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import petri
from petri.batch import BatchMachine
from fast_nets import EDGES, MACHINES

EXAMPLES = Path(__file__).parents[2] / "docs" / "examples" / "nets"
CELL = st.one_of(st.sampled_from(EDGES), st.floats(0.0, 1.0), st.floats(-2.0, 2.0))


def _single(machine, params, row):
    try:
        return machine.run_vector([float(v) for v in row], params)
    except petri.RunError as exc:
        return type(exc), str(exc)


def _allowed(machine, name, values):
    """The values inside the param's declared range (the default always is)."""
    rng = machine.param_ranges.get(name)
    return [v for v in values if rng is None or v in rng]


@functools.lru_cache(maxsize=None)
def _batch(name, params):
    return BatchMachine(MACHINES[name], dict(params), chunk=7, threads=2)


@pytest.mark.parametrize("name", sorted(MACHINES))
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_batch_rows_equal_the_single_run(name, data):
    machine = MACHINES[name]
    rows = data.draw(hnp.arrays(float, (data.draw(st.integers(1, 40)), len(machine.inputs)),
                                elements=CELL))
    params = {k: data.draw(st.sampled_from(_allowed(machine, k, [v, 0.3, 0.0])), label=k)
              for k, v in machine.params.items()}
    singles = [_single(machine, params, row) for row in rows]
    batch = _batch(name, tuple(params.items()))
    errors = [(i, s) for i, s in enumerate(singles) if not isinstance(s[0], str)]
    if errors:
        i, (kind, message) = errors[0]
        with pytest.raises(kind) as exc:
            batch.run(rows)
        assert str(exc.value) == f"row {i}: {message}"
        return
    result = batch.run(rows)
    assert [result.row(i) for i in range(len(rows))] == singles


def test_edge_cases_of_the_decision_net_ties_zeros_and_thresholds():
    machine = MACHINES["decision.yaml"]
    rng = np.random.default_rng(5)
    rows = rng.choice(np.array(EDGES + [0.1, 0.2]), size=(3000, len(machine.inputs)))
    rows[:100] = 0.0
    rows[100:200, 1:4] = 0.3  # equal certainties
    result = BatchMachine(machine, chunk=512).run(rows)
    for i, row in enumerate(rows):
        assert result.row(i) == machine.run_vector(list(row))


def test_the_path_table_and_stage_table_describe_the_rows():
    machine = MACHINES["decision.yaml"]
    rows = np.zeros((2, len(machine.inputs)))
    rows[0, 0] = 1.0  # total ignorance: the gate holds
    rows[1, 1] = 1.0  # all on Sp
    r = BatchMachine(machine).run(rows)
    assert r.outcome_labels[r.outcome[0]] == "hold" and r.stage_labels[r.stage[0]] == "gate"
    assert r.path_labels[r.path[1]][-1] == "decision/D_Sp" and r.stage_labels[r.stage[1]] == "D"
    with pytest.raises(petri.InputError, match="shape"):
        BatchMachine(machine).run(np.zeros((2, 3)))


@pytest.mark.parametrize("name", ["decision.yaml", "core_loop.yaml", "ext_conflict.yaml"])
def test_many_runs_are_one_runs_value_equal_on_every_backend(name):
    machine = MACHINES[name]
    rows = np.random.default_rng(3).choice(np.array(EDGES), size=(30, len(machine.inputs)))
    want = [(r.outcome, r.fired, r.end) if isinstance(r, petri.RunResult) else str(r)
            for r in (_run(machine, row) for row in rows)]
    backends = ["interpreter", "compiled", "numpy"] + (["numba"] if name == "decision.yaml" else [])
    for backend in backends:
        runs = petri.run_many(machine, rows, backend=backend)
        assert isinstance(runs, petri.Runs) and runs.backend == backend and len(runs) == len(rows)
        got = [(r.outcome, r.fired, r.end) if isinstance(r, petri.RunResult) else str(r)
               for r in runs]
        assert got == want, backend
        assert runs.outcomes == tuple(w[0] if isinstance(w, tuple) else None for w in want)
        assert runs.paths == tuple(w[1] if isinstance(w, tuple) else None for w in want)
        assert sorted(runs.errors) == [i for i, w in enumerate(want) if isinstance(w, str)]


def _run(machine, row):
    try:
        return machine.interpret(dict(zip(machine.inputs, row.tolist())))
    except petri.RunError as exc:
        return exc


def test_one_runs_type_holds_columns_for_every_backend_and_keeps_the_old_name():
    machine = MACHINES["ext_conflict.yaml"]
    rows = np.array([[0.1], [0.9], [0.5]])  # the last is a conflict
    assert petri.BatchResult is petri.Runs
    columns = BatchMachine(machine).run(rows, errors={})
    assert isinstance(columns, petri.Runs) and columns.backend == "numpy"
    for runs in [columns] + [petri.run_many(machine, rows, backend=b)
                             for b in ("interpreter", "compiled", "numpy")]:
        assert [runs.row(i) for i in range(3)] == [
            ("lo", ("ext_conflict/low",), None), ("hi", ("ext_conflict/high",), None),
            (None, (), None)]
        assert list(runs.outcome) == [runs.outcome_labels.index("lo"),
                                      runs.outcome_labels.index("hi"), -1]
        assert runs[-1] is runs.errors[2] and isinstance(runs[2], petri.ConflictError)
        assert runs[0:2] == (runs[0], runs[1]) and runs.result(1).outcome == "hi"
        with pytest.raises(petri.ConflictError):
            runs.result(2)
        with pytest.raises(IndexError):
            runs[3]


def test_the_columns_of_a_net_without_outcome_places_keep_each_runs_end():
    machine = petri.compile(petri.load(EXAMPLES / "thermostat.yaml"), max_steps=2)
    runs = petri.run_many(machine, [[15.0], [21.0]])
    assert [r.end for r in runs] == ["steps", "dead"] and runs.backend == "compiled"
    assert runs.outcomes == (None, None) and list(runs.outcome) == [-1, -1]
    assert runs.row(0)[1] == ("thermostat/heat", "thermostat/heat_done") and runs.errors == {}
