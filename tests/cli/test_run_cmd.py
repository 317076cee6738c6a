"""``dsmt-grasp run`` (SPEC section 9): one run of any net, or one per input row, with the
same bytes on every backend."""
from __future__ import annotations

import json

import pytest

from cli.main import main

MUTEX = """net: mutex
places: {idle1: {tokens: 1}, idle2: {tokens: 1}, crit1: {}, crit2: {}, lock: {tokens: 1}}
transitions:
  - {id: enter1, in: [idle1, lock], out: [crit1]}
  - {id: enter2, in: [idle2, lock], out: [crit2]}
  - {id: leave1, in: [crit1], out: [idle1, lock]}
  - {id: leave2, in: [crit2], out: [idle2, lock]}
"""
GATE = """net: gate
reads: {x: {read: null, min: 0, max: 10}}
places: {start: {tokens: 1}, open: {outcome: open}, shut: {outcome: shut}}
transitions:
  - {id: o, in: [start], out: [open], guard: x >= 5}
  - {id: s, in: [start], out: [shut], guard: x < 5}
"""


@pytest.fixture
def nets(tmp_path):
    (tmp_path / "mutex.yaml").write_text(MUTEX)
    (tmp_path / "gate.yaml").write_text(GATE)
    return tmp_path


def test_one_run_prints_the_keys_of_spec_section_9(nets, capsys):
    assert main(["run", str(nets / "mutex.yaml"), "--choice", "first", "--steps", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out == {"end": "steps", "outcome": None,
                   "fired": ["mutex/enter1", "mutex/leave1", "mutex/enter1"],
                   "marking": {"crit1": 1, "idle2": 1}, "steps": 3}


def test_random_choice_is_reproducible_from_the_seed(nets, capsys):
    runs = []
    for _ in range(2):
        assert main(["run", str(nets / "mutex.yaml"), "--choice", "random", "--seed", "5",
                     "--steps", "8", "--json"]) == 0
        runs.append(capsys.readouterr().out)
    assert runs[0] == runs[1]


def test_a_conflict_is_one_line_and_exit_2(nets, capsys):
    assert main(["run", str(nets / "mutex.yaml")]) == 2
    err = capsys.readouterr().err
    assert "both enabled at priority 0" in err and len(err.strip().splitlines()) == 1


def test_values_by_name_and_an_outcome(nets, capsys):
    assert main(["run", str(nets / "gate.yaml"), "--value", "x=7", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["end"] == "outcome" and out["outcome"] == "open" and out["marking"] == {"open": 1}
    assert main(["run", str(nets / "gate.yaml"), "--value", "y=7"]) == 2
    assert "unknown data place 'y'" in capsys.readouterr().err


@pytest.mark.parametrize("fmt", ["csv", "jsonl"])
def test_every_backend_writes_the_same_bytes(nets, capsys, fmt):
    if fmt == "csv":
        (nets / "rows.csv").write_text("x\n1\n9\nnope\n\n5\n")
    else:
        (nets / "rows.jsonl").write_text('{"x": 1}\n{"x": 9}\n{"x": "nope"}\n\n{"x": 5}\n')
    outputs = {}
    for backend in ("interpreter", "compiled", "numpy", "numba", "auto"):
        target = nets / f"out-{backend}.jsonl"
        assert main(["run", str(nets / "gate.yaml"), "--input", str(nets / f"rows.{fmt}"),
                     "--backend", backend, "--output", str(target)]) == 1
        outputs[backend] = target.read_bytes()
    assert len(set(outputs.values())) == 1
    lines = [json.loads(x) for x in outputs["auto"].decode().splitlines()]
    first = 2 if fmt == "csv" else 1
    assert [x["line"] for x in lines] == list(range(first, first + 5))
    assert [x.get("outcome") for x in lines] == ["shut", "open", None, None, "open"]
    assert "error" in lines[2] and "error" in lines[3]


def test_a_backend_that_cannot_express_the_net_refuses_in_one_line(nets, capsys):
    (nets / "rows.jsonl").write_text("{}\n")
    assert main(["run", str(nets / "mutex.yaml"), "--input", str(nets / "rows.jsonl"),
                 "--backend", "numpy", "--choice", "first", "--steps", "2"]) == 2
    assert "numpy backend" in capsys.readouterr().err
    assert main(["run", str(nets / "mutex.yaml"), "--input", str(nets / "rows.jsonl"),
                 "--choice", "first", "--steps", "2"]) == 0
    assert json.loads(capsys.readouterr().out)["end"] == "steps"


def test_the_output_may_not_be_the_input(nets, capsys):
    (nets / "rows.jsonl").write_text('{"x": 1}\n')
    rows = str(nets / "rows.jsonl")
    assert main(["run", str(nets / "gate.yaml"), "--input", rows, "--output", rows]) == 2
    assert (nets / "rows.jsonl").read_text() == '{"x": 1}\n'
