"""The guard function ``argmax(eps, x0, x1, ...)`` (issue 10, item 2; SPEC section 5's argmax):
one entry of the operator table, the same answer on every backend."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import petri
from petri import guards
from tests.petri.backends import HAVE_NUMBA, compiled, numba_rows, numpy_rows, reference

NET = """\
net: am
params: {eps: 1.0e-12}
reads: {a: null, b: null, c: null}
places: {s: {tokens: 1}, A: {outcome: A}, B: {outcome: B}, C: {outcome: C}, N: {outcome: none}}
transitions:
  - {id: tA, in: [s], out: [A], guard: "argmax(eps, a, b, c) == 0"}
  - {id: tB, in: [s], out: [B], guard: "argmax(eps, a, b, c) == 1"}
  - {id: tC, in: [s], out: [C], guard: "argmax(eps, a, b, c) == 2"}
  - {id: tN, in: [s], out: [N], guard: "argmax(eps, a, b, c) > 2"}
"""
ROWS = [(0.1, 0.5, 0.5), (0.4, 0.0, 0.4000000000005), (0.3, 0.2, 0.1), (0.0, 0.0, 0.2),
        (0.0, 0.0, 0.0), (0.4, 0.400000001, 0.0), (math.nan, 0.2, 0.1), (0.2, 0.1, math.nan)]


def _machine(tmp_path):
    path = tmp_path / "am.yaml"
    path.write_text(NET)
    return petri.compile(petri.load(path))


def _load():
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        return _machine(Path(tmp))


MACHINE = _load()


def test_argmax_is_the_first_within_eps_of_the_maximum():
    am = guards.FUNCTIONS["argmax"].python
    assert am(1e-12, 0.2, 0.5, 0.5) == 1.0                       # an exact tie: the first
    assert am(1e-12, 0.4, 0.0, 0.4000000000005) == 0.0           # a tie within eps
    assert am(1e-12, 0.4, 0.400000001) == 1.0                    # beyond eps: no tie
    assert am(0.0, 0.3) == 0.0
    assert am(1e-12, 0.2, 0.3, 0.1) == 1.0


def test_argmax_answers_alike_on_every_backend(tmp_path):
    m = _machine(tmp_path)
    want = reference(m, ROWS)
    assert [w[0] for w in want][:6] == ["B", "A", "A", "C", "A", "B"]   # NaN rows: alike too
    assert compiled(m, ROWS) == want
    assert numpy_rows(m, ROWS) == want
    if HAVE_NUMBA:
        assert numba_rows(m, ROWS) == want


@settings(max_examples=60, deadline=None)
@given(rows=st.lists(st.tuples(*[st.sampled_from([0.0, 0.25, 0.5, 0.5 + 5e-13, 1.0])
                                  | st.floats(0, 1)] * 3), min_size=1, max_size=20))
def test_argmax_equals_the_long_max_minus_eps_spelling(rows):
    """The argmax guard means what the nets spelled before (`x >= max(...) - eps`)."""
    m = MACHINE
    eps = 1e-12
    for a, b, c in rows:
        top = max(a, b, c) - eps
        want = "A" if a >= top else "B" if b >= top else "C"
        assert reference(m, [(a, b, c)])[0][0] == want
    arr = [list(r) for r in rows]
    assert numpy_rows(m, arr) == reference(m, arr)


def test_argmax_is_reserved_and_checked():
    assert "argmax" in guards.RESERVED
    with pytest.raises(petri.GuardError, match="argmax"):
        guards.compile_guard("argmax(x) > 1", names={"x"})
    assert np.isclose(guards.FUNCTIONS["argmax"].python(0.0, 1.0, 2.0), 1.0)


def test_numba_calls_one_helper_per_arity_computed_once_per_place():
    """numba spells argmax as a call of a generated helper (its body from the table's max,
    - and <, written once per arity), and a place's guards share one call: the inline
    spelling repeated the max chain per argument (minutes of numba compile for n = 4)."""
    from petri import jit

    src = jit.net_source(MACHINE).source
    assert src.count("def net_argmax3(e, x0, x1, x2):") == 1
    assert "f = (net_mx(net_mx(x0, x1), x2) - e)" in src
    body = src[src.index("def net(v, p):"):]
    assert body.count("net_argmax3(") == 1 and body.count("net_mx(") == 0


def test_argmax_with_a_division_stays_in_its_guard(tmp_path):
    """A call whose arguments divide is not shared: the division-by-zero check of its guard
    stays where it was, and every backend still answers alike (a zero divisor included)."""
    from petri import jit

    path = tmp_path / "am.yaml"
    path.write_text(NET.replace("argmax(eps, a, b, c)", "argmax(eps, a / c, b, c)"))
    m = petri.compile(petri.load(path))
    body = jit.net_source(m).source.split("def net(v, p):")[1]
    assert body.count("net_argmax3(") == 4 and "a0 =" not in body
    rows = [r for r in ROWS if r[2] == r[2]] + [(0.3, 0.2, 0.0)]
    want = reference(m, rows)
    assert numpy_rows(m, rows) == want
    if HAVE_NUMBA:
        assert numba_rows(m, rows) == want
