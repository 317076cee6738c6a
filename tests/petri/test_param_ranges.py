"""Param ranges (docs/net-format.md, params): a param may be written
``name: {default: 0.25, min: 0, max: 1, doc: "..."}``; the range is data in the YAML.

A default outside its own range is a load error at file:line:col; an override outside the
range is an InputError naming the param, the value and the range, on every run path;
``Machine.params`` stays name -> default and ``Machine.param_ranges`` gives the ranges.
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import nets
import petri
from petri.errors import InputError, LoadError

NET = """\
net: ranged
params:
  t: {default: 0.5, min: 0, max: 1, doc: threshold on x}
  plain: 2
reads: {x: null}
places: {start: {tokens: 1}, hi: {outcome: hi}, lo: {outcome: lo}}
transitions:
  - {id: up, in: [start], out: [hi], guard: x > t}
  - {id: down, in: [start], out: [lo], priority: 1, guard: plain > 0}
"""


def load(tmp_path, text: str, name: str = "net.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return petri.load(path)


def load_error(tmp_path, text: str) -> LoadError:
    with pytest.raises(LoadError) as exc:
        load(tmp_path, text)
    return exc.value


def test_a_param_may_declare_its_default_range_and_doc_beside_the_plain_form(tmp_path):
    machine = petri.compile(load(tmp_path, NET))
    assert dict(machine.params) == {"t": 0.5, "plain": 2.0}        # name -> default, as before
    assert set(machine.param_ranges) == {"t"}
    rng = machine.param_ranges["t"]
    assert (rng.low, rng.high, rng.doc, str(rng)) == (0.0, 1.0, "threshold on x", "[0, 1]")
    assert machine.run({"x": 0.7}).outcome == "hi"
    assert machine.run({"x": 0.7}, params={"t": 1}).outcome == "lo"     # the bound is valid


def test_an_open_side_is_unbounded():
    machine = petri.compile(petri.load(NET.replace("min: 0, max: 1, ", "min: 0, ")))
    assert machine.param_ranges["t"].high == math.inf
    assert machine.run({"x": 0.7}, params={"t": 50}).outcome == "lo"


@pytest.mark.parametrize("value", [-1, 1.5, math.nan])
def test_an_override_outside_the_range_is_an_input_error_on_every_run_path(tmp_path, value):
    machine = petri.compile(load(tmp_path, NET))
    runs = [
        lambda: machine.run({"x": 0.7}, params={"t": value}),
        lambda: machine.run({"x": 0.7}, params={"t": value}, trace=True),
        lambda: machine.interpret({"x": 0.7}, params={"t": value}),
        lambda: machine.bind({"t": value}),
        lambda: machine.run_vector([0.7], params={"t": value}),
        lambda: petri.BatchMachine(machine, {"t": value}).run(np.array([[0.7]])),
    ]
    for run in runs:
        with pytest.raises(InputError) as exc:
            run()
        assert str(exc.value) == (f"param 't' = {value:.15g} is outside its range [0, 1] "
                                  "for net 'ranged'")


@pytest.mark.parametrize("params, line, column, words", [
    ("{default: 2, min: 0, max: 1}", 3, 16, "param 't': default 2 is outside its range [0, 1]"),
    ("{default: 0, min: 1, max: 0}", 3, 32, "param 't': max 0 is below min 1"),
    ("{default: 0, max: .inf}", 3, 24, "param 't': max must be a finite number"),
    ("{default: 1" + "0" * 400 + "}", 3, 16, "an integer of about 401 digits, too large"),
    ("{min: 0, max: 1}", 3, 6, "missing key 'default' in param 't'"),
    ("{default: 0, low: 0}", 3, 19, "unknown key 'low' in param 't'; expected one of: "
                                    "default, doc, max, min"),
    ("{default: x}", 3, 16, "'default' of param 't' must be a number"),
    ("'x'", 3, 6, "param 't' must be a number or a mapping"),
])
def test_a_bad_param_declaration_is_a_load_error_at_its_place(tmp_path, params, line, column, words):
    text = "net: bad\nparams:\n  t: " + params + "\n" + \
        "places: {s: {tokens: 1}, e: {outcome: e}}\ntransitions: [{id: go, in: [s], out: [e]}]\n"
    err = load_error(tmp_path, text)
    assert (err.line, err.column) == (line, column), str(err)
    assert words in str(err)


SUB = """\
net: inner
ports: {in: [enter], out: [done]}
params:
  t: {default: 0.5, min: 0, max: 1}
reads: {x: null}
places: {enter: {}, done: {}}
transitions: [{id: go, in: [enter], out: [done], guard: x >= t}]
"""

OUTER = """\
net: outer
params: {t: OUTER_T}
places: {start: {tokens: 1}, end: {outcome: end}}
transitions:
  - {id: inner, subnet: inner, bind: {enter: start, done: end}}
"""


def test_a_sub_nets_range_applies_to_the_outer_default_and_overrides(tmp_path):
    (tmp_path / "inner.yaml").write_text(SUB, encoding="utf-8")
    machine = petri.compile(load(tmp_path, OUTER.replace("OUTER_T", "0.25"), "outer.yaml"))
    assert machine.params["t"] == 0.25 and str(machine.param_ranges["t"]) == "[0, 1]"
    with pytest.raises(InputError, match=r"'t' = 3 is outside its range \[0, 1\]"):
        machine.run({"x": 0.5}, params={"t": 3})


def test_an_outer_default_outside_a_sub_nets_range_is_a_load_error_at_that_range(tmp_path):
    # checked where the nets meet: when the hierarchy is flattened (compile, check, render)
    (tmp_path / "inner.yaml").write_text(SUB, encoding="utf-8")
    net = load(tmp_path, OUTER.replace("OUTER_T", "5"))
    with pytest.raises(LoadError) as exc:
        petri.compile(net)
    err = exc.value
    assert err.file.endswith("inner.yaml") and (err.line, err.column) == (4, 3)
    assert "the default 5 of net 'outer' is outside the range [0, 1] declared here" in str(err)


def test_ranges_declared_by_several_nets_intersect(tmp_path):
    (tmp_path / "inner.yaml").write_text(SUB, encoding="utf-8")
    outer = OUTER.replace("OUTER_T", "{default: 0.25, min: -1, max: 0.5}")
    machine = petri.compile(load(tmp_path, outer, "outer.yaml"))
    assert str(machine.param_ranges["t"]) == "[0, 0.5]"


def test_the_shipped_nets_declare_the_ranges_of_their_params():
    machine = petri.compile(petri.load(nets.path("decision")))
    assert dict(machine.params) == {"hold": 0.25, "t_A": 0.3, "t_B": 0.3, "t_C": 0.3,
                                    "eps": 1e-12}
    got = {k: (r.low, r.high) for k, r in machine.param_ranges.items()}
    assert got == {"hold": (0, 1), "t_A": (0, 1), "t_B": (0, 1), "t_C": (0, 1), "eps": (0, 0.01)}
    for sub in ("sub_p1", "sub_p2", "sub_p3"):                 # the sub-nets agree with the root
        own = petri.compile(petri.load(nets.path(sub)))
        for name, rng in own.param_ranges.items():
            assert (rng.low, rng.high) == got[name] and own.params[name] == machine.params[name]
