"""One semantics (SPEC section 9): random nets and random inputs, every backend against the
interpreter. Each net uses the guard language at random (every operator and function of the
table, comparison chains, division, literals), priorities, arc weights and inhibitor arcs;
every backend must give the interpreter's outcome and fired path, or its error, or refuse
the net when compiling (numpy/numba with petri.BackendError)."""
from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import petri
from petri import guards
from backends import HAVE_NUMBA, compiled, numba_rows, numpy_rows, reference

INPUTS = ("x", "y", "z")
NUMBERS = ("0", "0.5", "1", "2", "0.25", "3", "1e-12")
VALUES = st.one_of(st.sampled_from([0.0, 0.5, 1.0, -1.0, 0.25, 2.0, 1e-12, -0.0, float("nan")]),
                   st.floats(-3, 3, allow_nan=False))


def _num(depth: int) -> st.SearchStrategy[str]:
    leaf = st.sampled_from(INPUTS + ("p",) + NUMBERS)
    if depth <= 0:
        return leaf
    sub = _num(depth - 1)
    fns = sorted(guards.FUNCTIONS)
    return st.one_of(
        leaf,
        st.builds(lambda a: f"-{a}", sub),
        st.builds(lambda a, op, b: f"({a} {op} {b})", sub, st.sampled_from("+-*/"), sub),
        st.sampled_from(fns).flatmap(lambda f: st.lists(
            sub, min_size=guards.FUNCTIONS[f].arity[0],
            max_size=guards.FUNCTIONS[f].arity[1] or 3).map(lambda xs: f"{f}({', '.join(xs)})")),
    )


def _cond(depth: int) -> st.SearchStrategy[str]:
    cmp = st.sampled_from(["<", "<=", ">", ">=", "==", "!="])
    compare = st.builds(lambda a, o1, b, more: f"{a} {o1} {b}" + "".join(f" {o} {c}" for o, c in more),
                        _num(2), cmp, _num(2), st.lists(st.tuples(cmp, _num(1)), max_size=1))
    base = st.one_of(compare, st.sampled_from(["true", "false"]))
    if depth <= 0:
        return base
    sub = _cond(depth - 1)
    return st.one_of(
        base,
        st.builds(lambda a, op, b: f"({a}) {op} ({b})", sub, st.sampled_from(["and", "or"]), sub),
        st.builds(lambda a: f"not ({a})", sub),
    )


GUARD = st.one_of(st.none(), _cond(0), _cond(2))


@st.composite
def cascades(draw):
    """One token walking down a tree of places to outcome places: the shape numba and
    numpy's token plan compile (and the decision net has)."""
    n = draw(st.integers(1, 4))
    lines = []
    for i in range(n):
        for j in range(draw(st.integers(1, 3))):
            target = draw(st.sampled_from([f"q{k}" for k in range(i + 1, n)] + ["A", "B", "C"]))
            lines.append(_transition(f"t{i}_{j}", {f"q{i}": 1}, {target: 1}, draw(GUARD),
                                     draw(st.integers(0, 2)), {}))
    places = {f"q{i}": "{tokens: 1}" if i == 0 else "{}" for i in range(n)}
    return _net(places, lines, draw(st.sampled_from(["first", "first", "error"])))


@st.composite
def pt_nets(draw):
    """Any P/T net: several tokens, weights, inhibitor arcs, capacities, cycles (the step
    bound)."""
    places = [f"s{i}" for i in range(draw(st.integers(2, 4)))]
    tokens = {p: draw(st.integers(0, 2)) for p in places}
    lines = []
    for k in range(draw(st.integers(1, 5))):
        ins = draw(st.dictionaries(st.sampled_from(places), st.integers(1, 2), min_size=1, max_size=2))
        outs = draw(st.dictionaries(st.sampled_from(places + ["A", "B"]), st.integers(1, 2), max_size=2))
        inhibit = draw(st.dictionaries(st.sampled_from(places), st.integers(1, 2), max_size=1))
        lines.append(_transition(f"u{k}", ins, outs, draw(GUARD), draw(st.integers(0, 2)), inhibit))
    caps = {p: draw(st.one_of(st.none(), st.integers(n, n + 2))) for p, n in tokens.items()}
    spec = {p: "{" + ", ".join([f"tokens: {n}"] + ([f"capacity: {caps[p]}"] if caps[p] is not None
                                                  else [])) + "}" for p, n in tokens.items()}
    return _net(spec, lines, draw(st.sampled_from(["error", "first", "random"])))


def _transition(tid, ins, outs, guard, priority, inhibit) -> str:
    parts = [f"id: {tid}", f"in: {_arcs(ins)}", f"out: {_arcs(outs)}", f"priority: {priority}"]
    if inhibit:
        parts.append(f"inhibit: {_arcs(inhibit)}")
    if guard is not None:
        parts.append(f"guard: {guard!r}".replace("'", '"'))
    return "  - {" + ", ".join(parts) + "}"


def _arcs(arcs) -> str:
    return "{" + ", ".join(f"{p}: {w}" for p, w in arcs.items()) + "}"


def _net(places, lines, choice) -> str:
    places = {**places, "A": "{outcome: a}", "B": "{outcome: b}", "C": "{outcome: c}"}
    body = ", ".join(f"{p}: {s}" for p, s in places.items())
    return (f"net: r\nchoice: {choice}\nparams: {{p: 0.5}}\n"
            f"reads: {{x: null, y: null, z: null}}\nplaces: {{{body}}}\ntransitions:\n"
            + "\n".join(lines) + "\n")


ROWS = st.lists(st.tuples(VALUES, VALUES, VALUES), min_size=1, max_size=4)


def _compare(text: str, rows) -> petri.Machine:
    machine = petri.compile(petri.load(text), max_steps=12)
    rows = [list(r) for r in rows]
    want = reference(machine, rows)
    assert compiled(machine, rows) == want
    got = numpy_rows(machine, rows)
    assert got == "refused" or got == want
    return machine


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=st.one_of(cascades(), pt_nets()), rows=ROWS)
def test_interpreter_generated_python_and_numpy_agree_on_random_nets(text, rows):
    _compare(text, rows)


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba is not installed")
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=cascades(), rows=st.lists(st.tuples(VALUES, VALUES, VALUES), min_size=4, max_size=12))
def test_numba_agrees_with_the_interpreter_on_random_cascades(text, rows):
    machine = _compare(text, rows)
    rows = [list(r) for r in rows]
    got = numba_rows(machine, rows)
    assert got is None or got == "refused" or got == reference(machine, rows)


def _op_guard(name: str) -> str:
    """A guard that uses the table entry ``name`` on the inputs x, y, z."""
    if name in guards.FUNCTIONS:
        least, most = guards.FUNCTIONS[name].arity
        args = ", ".join(["x", "y", "z"][:max(least, min(most or 3, 3))])
        return f"{name}({args}) > p"
    if name in ("+", "-", "*", "/"):
        return f"(x {name} y) > z"
    return {"neg": "-x > z", "pos": "+x > z", "and": "x > y and y > z", "or": "x > y or y > z",
            "not": "not x > y"}.get(name, f"x {name} y")


@pytest.mark.parametrize("name", [*guards.OPERATORS, *guards.FUNCTIONS])
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rows=st.lists(st.tuples(VALUES, VALUES, VALUES), min_size=8, max_size=16))
def test_every_op_of_the_table_is_said_alike_by_every_backend(name, rows):
    text = _net({"q0": "{tokens: 1}"}, [
        _transition("t", {"q0": 1}, {"A": 1}, _op_guard(name), 0, {}),
        _transition("u", {"q0": 1}, {"B": 1}, None, 1, {})], "error")
    machine = _compare(text, rows)
    rows = [list(r) for r in rows]
    got = numba_rows(machine, rows)
    assert got is None or got == reference(machine, rows)
