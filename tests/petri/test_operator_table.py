"""The guard language is one table (SPEC 9): adding a function is one entry, and every
backend either says it exactly as the interpreter means it or refuses when compiling."""
from __future__ import annotations

import math

import pytest

import petri
from petri import guards
from backends import HAVE_NUMBA, compiled, numba_rows, numpy_rows, reference

NET = """
net: root
reads: {x: null}
places: {start: {tokens: 1}, hi: {outcome: hi}, lo: {outcome: lo}}
transitions:
  - {id: up, in: [start], out: [hi], guard: "FN(x) > 0.5"}
  - {id: down, in: [start], out: [lo], guard: "FN(x) <= 0.5"}
"""
ROWS = [[0.0], [0.25], [0.2], [0.36], [1.0], [4.0], [-1.0], [-0.25]]


@pytest.fixture
def add_function(monkeypatch):
    def add(op: guards.Op) -> None:
        monkeypatch.setitem(guards.FUNCTIONS, op.name, op)
    return add


def _machine(name):
    return petri.compile(petri.load(NET.replace("FN", name)))


def test_a_function_with_only_its_meaning_runs_on_the_interpreter_and_generated_python(add_function):
    add_function(guards.Op("sqrt", (1, 1), math.sqrt))
    m = _machine("sqrt")
    want = reference(m, ROWS)
    assert want[0] == ("lo", ("root/down",)) and want[4] == ("hi", ("root/up",))
    assert want[6][0] == "RunError" and "math domain error" in want[6][1]
    assert compiled(m, ROWS) == want
    assert numpy_rows(m, ROWS) == "refused"
    if HAVE_NUMBA:
        assert numba_rows(m, ROWS) == "refused"
    with pytest.raises(petri.BackendError, match="numpy backend cannot express 'sqrt'"):
        petri.BatchMachine(m)


def test_a_function_spelled_for_every_backend_agrees_everywhere(add_function):
    add_function(guards.Op("half", (1, 1), lambda a: a / 2.0,
                           {b: "({0} / 2.0)" for b in guards.BACKENDS}))
    m = _machine("half")
    want = reference(m, ROWS)
    assert [w[0] for w in want] == ["lo", "lo", "lo", "lo", "lo", "hi", "lo", "lo"]
    assert compiled(m, ROWS) == want
    assert numpy_rows(m, ROWS) == want
    if HAVE_NUMBA:
        assert numba_rows(m, ROWS) == want


def test_the_new_function_is_reserved_and_checked_like_the_built_in_ones(add_function):
    add_function(guards.Op("sqrt", (1, 1), math.sqrt))
    assert "sqrt" in guards.RESERVED
    with pytest.raises(petri.GuardError, match=r"sqrt\(\) takes exactly 1 argument"):
        guards.compile_guard("sqrt(x, x) > 1", names={"x"})
    with pytest.raises(petri.GuardError, match="needs a number"):
        guards.compile_guard("sqrt(x > 1) > 1", names={"x"})


def test_every_op_declares_its_arity_meaning_and_spellings():
    for op in (*guards.OPERATORS.values(), *guards.FUNCTIONS.values()):
        assert callable(op.python) and op.arity[0] >= 1
        assert set(op.spell) <= set(guards.BACKENDS)
        assert op.args in ("num", "bool") and op.result in ("num", "bool")
