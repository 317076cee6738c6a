"""Bad input everywhere a user's data enters (issue 6, item 1; SPEC section 7).

Every case runs one command through ``cli.main.main`` and checks the contract: anything that
stops the run is exit status 2 with one line on stderr naming the flag/file and the field;
a bad row inside a sequence is an error row (naming its line and field) and exit status 1;
never a traceback.
"""
from __future__ import annotations

import io
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from cli.main import main

GOOD_OBS = ["--obs", "0.9,0.1,0.2", "--obs", "0.8,0.2,0.1"]
CSV_HEAD = "t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy\n"
GOOD_ROW = "0,0.9,0.1,0.2,0.8,0.2,0.1\n"
GOOD_LINE = '{"t": 0, "observers": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}\n'
BAD_UTF8 = b"caf\xe9"
SUB_NET = (Path(__file__).parents[2] / "nets" / "sub_p1.yaml").read_text()


@dataclass
class Case:
    """One bad input: the command line (``{f}`` = a file made from ``files``), the stdin
    bytes, the exit status, and words the message must contain."""

    id: str
    argv: list[str]
    status: int
    words: tuple[str, ...]
    files: dict[str, bytes] = field(default_factory=dict)
    stdin: bytes = b""


def w(text: str) -> bytes:
    return text.encode("utf-8")


def bomb() -> bytes:
    lines = ['a0: &a0 "lol"'] + [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10)]
    return w("\n".join(lines) + "\nnet: *a9\n")


STOPS = [  # exit status 2: nothing done
    # fuse: flags, inline JSON and mass files
    Case("fuse-obs-nan", ["fuse", "--obs", "nan,0.1,0.2"], 2, ("--obs", "Sp", "[0, 1]")),
    Case("fuse-obs-inf", ["fuse", "--obs", "0.1,inf,0.2"], 2, ("--obs", "Pa", "[0, 1]")),
    Case("fuse-obs-above-1", ["fuse", "--obs", "0.1,0.2,1.5"], 2, ("--obs", "Cy", "[0, 1]")),
    Case("fuse-obs-negative", ["fuse", "--obs=-0.1,0.2,0.5"], 2, ("--obs", "Sp", "[0, 1]")),
    Case("fuse-obs-count", ["fuse", "--obs", "0.1,0.2"], 2, ("--obs", "expected three truths")),
    Case("fuse-obs-word", ["fuse", "--obs", "a,0.2,0.3"], 2, ("--obs", "not a number")),
    Case("fuse-mass-sum", ["fuse", "--mass", '{"Sp": 0.5}'], 2, ("--mass", "sum")),
    Case("fuse-mass-unknown", ["fuse", "--mass", '{"Xx": 1}'], 2, ("--mass", "Xx")),
    Case("fuse-mass-nan", ["fuse", "--mass", '{"Sp": NaN, "Pa": 1}'], 2, ("--mass", "Sp", "finite")),
    Case("fuse-mass-infinity", ["fuse", "--mass", '{"Sp": Infinity}'], 2, ("--mass", "Sp", "finite")),
    Case("fuse-mass-negative", ["fuse", "--mass", '{"Sp": 1.5, "Pa": -0.5}'], 2, ("--mass", "Pa")),
    Case("fuse-mass-text", ["fuse", "--mass", '{"Sp": "1"}'], 2, ("--mass", "Sp", "number")),
    Case("fuse-mass-twice", ["fuse", "--mass", '{"Sp": 0.5, "Sp": 0.5}'], 2, ("--mass", "twice")),
    Case("fuse-mass-bad-json", ["fuse", "--mass", '{"Sp": 1'], 2, ("--mass", "JSON")),
    Case("fuse-mass-empty-file", ["fuse", "--mass", "{f}"], 2, ("--mass", "m.json", "empty"),
         {"m.json": b""}),
    Case("fuse-mass-not-utf8", ["fuse", "--mass", "{f}"], 2, ("--mass", "m.json", "UTF-8"),
         {"m.json": b'{"Sp": 1, "' + BAD_UTF8 + b'": 0}'}),
    Case("fuse-mass-missing-file", ["fuse", "--mass", "nowhere.json"], 2, ("--mass", "nowhere.json")),
    Case("fuse-mass-list", ["fuse", "--mass", "[1, 2]"], 2, ("--mass", "mapping")),
    Case("fuse-mass-stdin-empty", ["fuse", "--mass", "-"], 2, ("--mass", "stdin")),
    Case("fuse-reliability", ["fuse", *GOOD_OBS, "--reliability", "1.5,1"], 2, ("--reliability", "[0, 1]")),
    Case("fuse-reliability-count", ["fuse", *GOOD_OBS, "--reliability", "0.5"], 2, ("--reliability",)),
    Case("fuse-param-nan", ["fuse", *GOOD_OBS, "--param", "c_total=nan"], 2, ("c_total", "finite")),
    Case("fuse-param-unknown", ["fuse", *GOOD_OBS, "--param", "bogus=1"], 2, ("bogus", "c_total")),
    Case("fuse-frame-empty", ["fuse", "--frame", "Sp,,Cy", "--obs", "0.1,0.2,0.3"], 2, ("--frame",)),
    Case("fuse-rule", ["fuse", *GOOD_OBS, "--rule", "magic"], 2, ("magic", "classic")),
    # params files (shared by every command)
    Case("params-not-utf8", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("--params", "p.yaml", "UTF-8"),
         {"p.yaml": b"hold: 0.3 # " + BAD_UTF8}),
    Case("params-empty-list", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("--params", "p.yaml", "mapping"),
         {"p.yaml": b"- 1\n- 2\n"}),
    Case("params-bad-yaml", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("--params", "p.yaml"),
         {"p.yaml": b"hold: [0.3\n"}),
    Case("params-text", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("p.yaml", "hold", "expected a number"),
         {"p.yaml": b"hold: high\n"}),
    Case("params-inf", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("p.yaml", "t_A", "finite"),
         {"p.yaml": b"t_A: .inf\n"}),
    Case("params-unknown", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("bogus", "hold"),
         {"p.yaml": b"bogus: 1\n"}),
    Case("params-tag", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("--params", "p.yaml"),
         {"p.yaml": b"hold: !!python/object/apply:os.system [true]\n"}),
    Case("params-bomb", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("--params", "p.yaml"),
         {"p.yaml": bomb()}),
    # decide: one frame
    Case("decide-obs-nan", ["decide", "--obs", "nan,0.1,0.2"], 2, ("--obs", "Sp", "[0, 1]")),
    Case("decide-obs-count", ["decide", "--obs", "0.1,0.2,0.3,0.4"], 2, ("--obs", "three")),
    Case("decide-param-inf", ["decide", *GOOD_OBS, "--param", "hold=inf"], 2, ("hold", "finite")),
    Case("decide-param-unknown", ["decide", *GOOD_OBS, "--param", "hodl=0.2"], 2, ("hodl", "hold")),
    Case("decide-param-syntax", ["decide", *GOOD_OBS, "--param", "hold"], 2, ("--param", "NAME=VALUE")),
    # params outside the range the net declares (nets/decision.yaml: eps in [0, 0.01], ...)
    Case("decide-param-range", ["decide", *GOOD_OBS, "--param", "eps=-1"], 2,
         ("'eps'", "-1", "[0, 0.01]")),
    Case("decide-param-range-pcr5", ["decide", *GOOD_OBS, "--rule", "pcr5", "--param", "t_A=2"], 2,
         ("'t_A'", "2", "[0, 1]")),
    Case("params-file-range", ["decide", *GOOD_OBS, "--params", "{f}"], 2, ("'hold'", "1.5", "[0, 1]"),
         {"p.yaml": b"hold: 1.5\n"}),
    Case("stream-param-range", ["stream", "--rule", "pcr6", "--param", "t_C=-0.1"], 2,
         ("'t_C'", "-0.1", "[0, 1]"), stdin=GOOD_LINE.encode()),
    Case("check-param-range", ["check", "decision", "--param", "eps=0.5"], 2, ("'eps'", "0.5", "[0, 0.01]")),
    Case("simulate-param-range", ["simulate", "--param", "hold=2", "--no-plots", "--out", "sim"], 2,
         ("'hold'", "[0, 1]")),
    Case("decide-dwell", ["decide", *GOOD_OBS, "--dwell", "0"], 2, ("--dwell", ">= 1")),
    Case("decide-previous", ["decide", *GOOD_OBS, "--previous", "Xx"], 2, ("previous", "Xx", "Sp")),
    Case("decide-tolerance", ["decide", *GOOD_OBS, "--tolerance", "nan"], 2, ("--tolerance",)),
    Case("decide-masses-sum", ["decide", "--masses", '{"Sp": 0.5}'], 2, ("--masses", "sum")),
    Case("decide-masses-nan", ["decide", "--masses", '{"Sp": NaN, "Pa": 1}'], 2, ("--masses", "Sp", "finite")),
    Case("decide-masses-unknown", ["decide", "--masses", '{"Sp": 0.5, "Pa": 0.5, "Xx": 0}'], 2,
         ("--masses", "Xx")),
    Case("decide-masses-outside", ["decide", "--masses", '{"Sp": 1.5, "Pa": -0.5}'], 2, ("--masses", "Pa")),
    Case("decide-masses-empty-file", ["decide", "--masses", "{f}"], 2, ("--masses", "m.json", "empty"),
         {"m.json": b"  \n"}),
    Case("decide-masses-yaml-bomb", ["decide", "--masses", "{f}"], 2, ("--masses", "m.yaml"),
         {"m.yaml": bomb()}),
    Case("decide-net-bad", ["decide", *GOOD_OBS, "--net", "{f}"], 2, ("n.yaml", "places"),
         {"n.yaml": b"net: x\n"}),
    Case("decide-net-missing", ["decide", *GOOD_OBS, "--net", "nowhere.yaml"], 2, ("nowhere.yaml",)),
    Case("decide-net-other-frame", ["decide", *GOOD_OBS, "--net", "{f}"], 2, ("n.yaml", "frame"),
         {"n.yaml": w(SUB_NET.replace("m(Sp&(Pa|Cy))", "m(Xx&(Pa|Cy))"))}),
    Case("decide-trace-type", ["decide", *GOOD_OBS, "--trace", "t.txt"], 2, ("--trace", ".txt")),
    Case("decide-modes", ["decide", *GOOD_OBS, "--masses", '{"Sp": 1}'], 2, ("exactly one",)),
    # decide --input: files that cannot be read at all
    Case("input-missing", ["decide", "--input", "nowhere.csv"], 2, ("--input", "nowhere.csv")),
    Case("input-empty-csv", ["decide", "--input", "{f}"], 2, ("f.csv", "empty"), {"f.csv": b""}),
    Case("input-empty-jsonl", ["decide", "--input", "{f}"], 2, ("f.jsonl", "empty"), {"f.jsonl": b""}),
    Case("input-csv-missing-column", ["decide", "--input", "{f}"], 2, ("f.csv", "obs1.Cy"),
         {"f.csv": w("t,obs1.Sp,obs1.Pa\n0,0.1,0.2\n")}),
    Case("input-csv-no-observer", ["decide", "--input", "{f}"], 2, ("f.csv", "observer"),
         {"f.csv": w("t,x,y\n0,1,2\n")}),
    Case("input-csv-header-not-utf8", ["decide", "--input", "{f}"], 2, ("f.csv", "UTF-8"),
         {"f.csv": b"t,obs1.Sp," + BAD_UTF8 + b"\n"}),
    Case("input-output-folder", ["decide", "--input", "{f}", "--output", "no/such/dir/out.jsonl"], 2,
         ("--output", "out.jsonl"), {"f.jsonl": w(GOOD_LINE)}),
    # nets given to check, render, export, test
    Case("check-bomb", ["check", "{f}"], 2, ("bomb.yaml", "too many YAML nodes"), {"bomb.yaml": bomb()}),
    Case("check-not-utf8", ["check", "{f}"], 2, ("n.yaml", "UTF-8"), {"n.yaml": b"net: " + BAD_UTF8 + b"\n"}),
    Case("check-empty", ["check", "{f}"], 2, ("n.yaml", "empty"), {"n.yaml": b""}),
    Case("check-samples", ["check", "decision", "--samples", "-1"], 2, ("--samples",)),
    Case("check-param-nan", ["check", "decision", "--param", "hold=nan"], 2, ("hold", "finite")),
    Case("check-unknown-net", ["check", "nosuchnet"], 2, ("nosuchnet", "decision")),
    Case("render-deep", ["render", "{f}", "-o", "x.dot"], 2, ("n.yaml", "nested too deeply"),
         {"n.yaml": b"net: " + b"[" * 200 + b"]" * 200 + b"\n"}),
    Case("render-extension", ["render", "decision", "-o", "x.gif"], 2, (".gif",)),
    Case("render-guard", ["render", "{f}", "-o", "x.dot"], 2, ("n.yaml", "'**'"),
         {"n.yaml": w(SUB_NET.replace(">= t_A - eps", "** 2 >= t_A"))}),
    Case("export-tag", ["export", "{f}", "--pnml", "x.pnml"], 2, ("n.yaml", "tag"),
         {"n.yaml": b"net: !!python/object/apply:os.system [true]\n"}),
    Case("export-escape", ["export", "{f}", "--pnml", "x.pnml"], 2, ("n.yaml", "leaves the root net's folder"),
         {"n.yaml": w("net: p\nplaces: {s: {tokens: 1}}\ntransitions:\n"
                      "  - {id: t, subnet: ../../etc/x.yaml, bind: {}}\n")}),
    Case("test-missing-path", ["test", "nowhere"], 2, ("nowhere",)),
    # simulate flags
    Case("simulate-dt-zero", ["simulate", "--dt", "0", "--no-plots", "--out", "sim"], 2, ("--dt",)),
    Case("simulate-t-end-nan", ["simulate", "--t-end", "nan", "--no-plots", "--out", "sim"], 2, ("t-end",)),
    Case("simulate-param", ["simulate", "--param", "c_pair=-inf", "--no-plots", "--out", "sim"], 2,
         ("c_pair", "finite")),
    Case("simulate-rule", ["simulate", "--rule", "magic", "--no-plots", "--out", "sim"], 2, ("magic",)),
    Case("simulate-dwell", ["simulate", "--dwell", "x", "--no-plots", "--out", "sim"], 2, ("--dwell",)),
]

ROWS = [  # exit status 1: the bad row is answered, the run goes on
    # (id, input file name, content, the bad row's line, words of its error)
    ("jsonl-nan-truth", "f.jsonl", w(GOOD_LINE + '{"t": 1, "observers": [[NaN, 0.1, 0.2]]}\n'), 2, ("finite",)),
    ("jsonl-truth-above-1", "f.jsonl", w(GOOD_LINE + '{"t": 1, "observers": [[1.5, 0.1, 0.2]]}\n'), 2,
     ("Sp", "[0, 1]")),
    ("jsonl-truth-count", "f.jsonl", w(GOOD_LINE + '{"t": 1, "observers": [[0.5, 0.1]]}\n'), 2, ("3",)),
    ("jsonl-unknown-hypothesis", "f.jsonl", w(GOOD_LINE + '{"observers": [{"Sp": 1, "Pa": 0, "Xx": 0}]}\n'), 2,
     ("Xx",)),
    ("jsonl-masses-sum", "f.jsonl", w(GOOD_LINE + '{"masses": {"Sp": 0.2}}\n'), 2, ("sum",)),
    ("jsonl-masses-unknown", "f.jsonl", w(GOOD_LINE + '{"masses": {"Zz": 1}}\n'), 2, ("Zz",)),
    ("jsonl-masses-negative", "f.jsonl", w(GOOD_LINE + '{"masses": {"Sp": 1.5, "Pa": -0.5}}\n'), 2, ("Pa",)),
    ("jsonl-infinite-t", "f.jsonl", w(GOOD_LINE + '{"t": Infinity, "observers": [null]}\n'), 2, ("Infinity",)),
    ("jsonl-not-json", "f.jsonl", w(GOOD_LINE + "{oops\n"), 2, ("JSON",)),
    ("jsonl-not-object", "f.jsonl", w(GOOD_LINE + "[1, 2]\n"), 2, ("object",)),
    ("jsonl-unknown-key", "f.jsonl", w(GOOD_LINE + '{"obs": []}\n'), 2, ("obs", "observers")),
    ("jsonl-blank", "f.jsonl", w(GOOD_LINE + "\n" + GOOD_LINE), 2, ("blank",)),
    ("jsonl-not-utf8", "f.jsonl", w(GOOD_LINE) + b'{"t": "' + BAD_UTF8 + b'"}\n', 2, ("UTF-8",)),
    ("csv-inf", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,0.1,0.2,inf,0.1,0.1\n"), 3,
     ("column obs2.Sp: 'inf' is not a number in [0, 1]; leave all three cells empty",)),
    ("csv-nan-observer", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,0.1,0.2,nan,nan,nan\n"), 3,
     ("column obs2.Sp: 'nan' is not a number in [0, 1]; leave all three cells empty for a missing observer",)),
    ("csv-dash-observer", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,0.1,0.2,-,-,-\n"), 3, ("obs2.Sp", "'-'")),
    ("csv-nan-t", "f.csv", w(CSV_HEAD + GOOD_ROW + "NaN,0.9,0.1,0.2,0.8,0.2,0.1\n"), 3,
     ("column t: 'NaN' is not a finite number; leave the cell empty for no time",)),
    ("csv-above-1", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,0.1,2,0.8,0.2,0.1\n"), 3, ("Cy", "[0, 1]")),
    ("csv-missing-cell", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,0.1,0.2,0.8\n"), 3, ("cells",)),
    ("csv-word", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,high,0.1,0.2,0.8,0.2,0.1\n"), 3, ("obs1.Sp", "number")),
    ("csv-part-empty", "f.csv", w(CSV_HEAD + GOOD_ROW + "1,0.9,,0.2,0.8,0.2,0.1\n"), 3, ("observer 1",)),
    ("csv-not-utf8", "f.csv", w(CSV_HEAD + GOOD_ROW) + b"1," + BAD_UTF8 + b",0,0,0,0,0\n", 3, ("UTF-8",)),
]


def run_cli(argv: list[str], stdin: bytes, monkeypatch, capsys) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8"))
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def materialise(case: Case, tmp_path: Path) -> list[str]:
    for name, data in case.files.items():
        (tmp_path / name).write_bytes(data)
    first = next(iter(case.files), None)
    return [str(tmp_path / first) if a == "{f}" and first else a for a in case.argv]


@pytest.mark.parametrize("case", STOPS, ids=lambda c: c.id)
def test_input_that_stops_the_run_is_one_line_and_status_2(case, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    status, out, err = run_cli(materialise(case, tmp_path), case.stdin, monkeypatch, capsys)
    lines = err.strip().splitlines()
    assert status == 2, err
    assert len(lines) == 1 and lines[0].startswith("dsmt-grasp: error: "), err
    assert "Traceback" not in err + out
    for word in case.words:
        assert word in lines[0], f"{word!r} not in {lines[0]!r}"
    assert not (tmp_path / "sim").exists() and not list(tmp_path.glob("x.*"))


def answers(out: str) -> list[dict]:
    return [json.loads(line) for line in out.splitlines() if line.strip()]


@pytest.mark.parametrize("name, content, line, words", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_a_bad_row_of_decide_input_is_an_error_row_and_status_1(name, content, line, words, tmp_path,
                                                                 monkeypatch, capsys):
    path = tmp_path / name
    path.write_bytes(content)
    status, out, err = run_cli(["decide", "--input", str(path)], b"", monkeypatch, capsys)
    assert status == 1 and "Traceback" not in err + out
    rows = answers(out)
    bad = [r for r in rows if "error" in r]
    assert [r["line"] for r in bad] == [line], rows
    assert set(bad[0]) == {"line", "error"}
    for word in words:
        assert word in bad[0]["error"], bad[0]["error"]
    assert all("outcome" in r for r in rows if "error" not in r)


@pytest.mark.parametrize("name, content, line, words",
                         [r[1:] for r in ROWS if r[1].endswith(".jsonl")],
                         ids=[r[0] for r in ROWS if r[1].endswith(".jsonl")])
def test_a_bad_stream_line_is_an_error_line_and_status_1(name, content, line, words, monkeypatch, capsys):
    status, out, err = run_cli(["stream"], content, monkeypatch, capsys)
    assert status == 1 and "Traceback" not in err + out
    bad = [r for r in answers(out) if "error" in r]
    assert [r["line"] for r in bad] == [line]
    for word in words:
        assert word in bad[0]["error"], bad[0]["error"]


def test_a_bad_row_in_csv_output_fills_only_line_and_error(tmp_path, monkeypatch, capsys):
    path = tmp_path / "f.csv"
    path.write_bytes(w(CSV_HEAD + GOOD_ROW + "1,nan,0.1,0.2,0.8,0.2,0.1\n"))
    target = tmp_path / "out.csv"
    status, _, err = run_cli(["decide", "--input", str(path), "--output", str(target)], b"",
                             monkeypatch, capsys)
    import csv

    rows = list(csv.DictReader(target.open(encoding="utf-8")))
    assert status == 1 and "Traceback" not in err
    assert [r["line"] for r in rows] == ["2", "3"]
    assert {k for k, v in rows[1].items() if v} == {"line", "error"}


def test_a_bom_and_crlf_are_accepted_in_csv_input(tmp_path, monkeypatch, capsys):
    path = tmp_path / "f.csv"
    path.write_bytes(b"\xef\xbb\xbf" + w((CSV_HEAD + GOOD_ROW).replace("\n", "\r\n")))
    status, out, err = run_cli(["decide", "--input", str(path)], b"", monkeypatch, capsys)
    assert status == 0, err
    assert [r["outcome"] for r in answers(out)] == ["Sp"]


def test_a_bom_and_crlf_are_accepted_in_jsonl_input_and_on_stdin(tmp_path, monkeypatch, capsys):
    data = b"\xef\xbb\xbf" + w((GOOD_LINE * 2).replace("\n", "\r\n"))
    path = tmp_path / "f.jsonl"
    path.write_bytes(data)
    status, out, err = run_cli(["decide", "--input", str(path)], b"", monkeypatch, capsys)
    assert status == 0, err
    assert [r["line"] for r in answers(out)] == [1, 2]
    status, out, err = run_cli(["stream"], data, monkeypatch, capsys)
    assert status == 0, err
    assert [r["line"] for r in answers(out)] == [1, 2]


def test_a_bom_and_crlf_are_accepted_in_mass_params_and_net_files(tmp_path, monkeypatch, capsys):
    bom = b"\xef\xbb\xbf"
    (tmp_path / "m.json").write_bytes(bom + b'{\r\n"Sp": 0.6,\r\n"Sp|Pa": 0.4\r\n}\r\n')
    (tmp_path / "p.yaml").write_bytes(bom + b"hold: 0.3\r\nt_A: 0.3\r\n")
    (tmp_path / "n.yaml").write_bytes(bom + w(SUB_NET.replace("\n", "\r\n")))
    status, out, err = run_cli(["decide", "--masses", str(tmp_path / "m.json"), "--params",
                                str(tmp_path / "p.yaml"), "--json"], b"", monkeypatch, capsys)
    assert status == 0, err
    assert json.loads(out)["outcome"] == "Sp"
    status, _, err = run_cli(["fuse", "--mass", str(tmp_path / "m.json")], b"", monkeypatch, capsys)
    assert status == 0, err
    status, _, err = run_cli(["render", str(tmp_path / "n.yaml"), "-o", str(tmp_path / "n.dot")], b"",
                             monkeypatch, capsys)
    assert status == 0, err


def test_debug_adds_the_traceback_and_keeps_the_exit_status(monkeypatch, capsys):
    status = main(["decide", "--debug", "--masses", '{"Sp": 0.5}'])
    err = capsys.readouterr().err
    assert status == 2
    assert "Traceback (most recent call last)" in err
    assert err.strip().splitlines()[-1].startswith("dsmt-grasp: error: ")
