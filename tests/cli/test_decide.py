"""``dsmt-grasp decide`` (SPEC section 7): one frame, given masses, or a file of frames."""
from __future__ import annotations

import csv
import io
import json

import pytest

from cli.main import main

TABLE4_314 = ["--obs", "0.5008,0.5024,0.4984", "--obs", "0.4968,0.4952,0.504"]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_table4_json_gives_the_paper_masses_and_hold(capsys) -> None:
    status, out, _ = run(capsys, "decide", "--json", *TABLE4_314)
    result = json.loads(out)
    assert status == 0 and result["outcome"] == "hold" and result["decision"] is None
    assert result["step"] == "gate" and result["fired"] == ["decision/gate_hold"]
    printed = {"Sp": 0.0006, "Pa": 0.0006, "Cy": 0.0012, "Sp|Pa": 0.0328, "Sp|Cy": 0.0325,
               "Pa|Cy": 0.0324, "Sp|Pa|Cy": 0.8999}
    assert {k: result["fused"][k] for k in printed} == pytest.approx(printed, abs=5e-4)


def test_previous_is_kept_when_the_gate_holds(capsys) -> None:
    _, out, _ = run(capsys, "decide", "--json", *TABLE4_314, "--previous", "Cy")
    assert json.loads(out)["shape"] == "cylinder"


def test_human_output_is_a_short_block(capsys) -> None:
    status, out, _ = run(capsys, "decide", "--obs", "0.9,0.1,0.2", "--obs", "0.8,0.2,0.1")
    assert status == 0
    assert out.splitlines()[0].split() == ["outcome", "Sp"]
    assert "sphere" in out and "spherical grasp, power family" in out and "decision/sub_p1/A_Sp" in out


def test_a_missing_observer_on_the_command_line(capsys) -> None:
    _, out, _ = run(capsys, "decide", "--json", "--obs", "null", "--obs", "0.1,0.2,0.9")
    assert json.loads(out)["observers"][0] is None


def test_masses_inline_and_from_fuse_output(capsys, tmp_path) -> None:
    _, out, _ = run(capsys, "decide", "--json", "--masses", '{"Pa": 0.6, "Cy|Pa": 0.4}')
    assert json.loads(out)["outcome"] == "Pa"
    path = tmp_path / "fused.json"
    path.write_text(json.dumps({"rule": "paper", "fused": {"Cy": 0.8, "Sp|Pa|Cy": 0.2}}))
    _, out, _ = run(capsys, "decide", "--json", "--masses", str(path))
    assert json.loads(out)["outcome"] == "Cy"


def test_masses_must_sum_to_one_unless_tolerance_loosened(capsys) -> None:
    status, _, err = run(capsys, "decide", "--masses", '{"Sp": 0.6, "Pa": 0.3999}')
    assert status == 2 and "sum" in err and len(err.strip().splitlines()) == 1
    status, _, _ = run(capsys, "decide", "--masses", '{"Sp": 0.6, "Pa": 0.3999}', "--tolerance", "1e-3")
    assert status == 0


def test_trace_json_and_svg(capsys, tmp_path) -> None:
    run(capsys, "decide", *TABLE4_314, "--trace", str(tmp_path / "t.json"))
    trace = json.loads((tmp_path / "t.json").read_text())
    assert trace["outcome"] == "hold"
    status, _, _ = run(capsys, "decide", *TABLE4_314, "--trace", str(tmp_path / "t.dot"))
    assert status == 0 and (tmp_path / "t.dot").read_text().startswith("digraph")


@pytest.mark.parametrize("argv, message", [
    (["--param", "hodl=1", *TABLE4_314], "unknown param 'hodl'"),
    (["--param", "hold=inf", *TABLE4_314], "finite number"),
    (["--obs", "0.5,0.5"], "three truths"),
    (["--obs", "0.5,2,0.5"], "in [0, 1]"),
    ([], "exactly one of --obs"),
    (["--net", "nope", *TABLE4_314], "neither a file nor a shipped net"),
    (["--previous", "hold", *TABLE4_314], "not a shape"),
    (["--reliability", "0.9,x", *TABLE4_314], "not a number"),
])
def test_bad_flags_exit_2_with_one_line(capsys, argv, message: str) -> None:
    status, out, err = run(capsys, "decide", *argv)
    assert status == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", [["decide", *TABLE4_314], ["simulate", "--no-plots", "--t-end", "0.1"]])
def test_a_net_whose_outcome_is_no_shape_is_refused_with_exit_2(capsys, tmp_path, command) -> None:
    net = tmp_path / "foo.yaml"
    net.write_text("net: x\nreads: {a: m(Sp)}\nplaces: {s: {tokens: 1}, b: {outcome: foo}}\n"
                   "transitions:\n  - {id: t1, in: [s], out: [b]}\n")
    status, out, err = run(capsys, *command, "--net", str(net), *(
        ["--out", str(tmp_path / "sim")] if command[0] == "simulate" else []))
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "'foo'" in err and "foo.yaml" in err and "expected one of: Sp, Pa, Cy, hold" in err
    assert not (tmp_path / "sim").exists()


CSV_INPUT = """t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy,outcome
0.00,0.5,0.5,0.5,0.5,0.5,0.5,hold
0.01,0.9,0.1,0.2,0.8,0.2,0.1,Sp
0.02,0.9,x,0.2,0.8,0.2,0.1,
0.03,0.5008,0.5024,0.4984,,,,
0.04,0.1,0.2,0.9,0.2,0.1,0.8,Cy
"""


def test_input_csv_gives_one_result_per_row_in_order(capsys, tmp_path) -> None:
    source = tmp_path / "timeline.csv"
    source.write_text(CSV_INPUT)
    status, out, _ = run(capsys, "decide", "--input", str(source))
    rows = [json.loads(line) for line in out.splitlines()]
    assert status == 1
    assert [r["line"] for r in rows] == [2, 3, 4, 5, 6]
    assert rows[2] == {"line": 4, "error": rows[2]["error"]} and "obs1.Pa" in rows[2]["error"]
    assert [r.get("decision") for r in rows] == [None, "Sp", None, "Sp", "Cy"]
    assert rows[3]["outcome"] == "hold" and rows[3]["observers"][1] is None and rows[3]["t"] == 0.03


def test_in_csv_only_empty_or_null_cells_are_a_missing_observer_and_nan_is_a_bad_row(capsys, tmp_path) -> None:
    source = tmp_path / "frames.csv"
    source.write_text("t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy\n"
                      "0.00,0.9,0.1,0.2,,,\n"
                      "null,0.9,0.1,0.2,null,NULL,null\n"
                      "0.02,0.9,0.1,0.2,nan,nan,nan\n"
                      "nan,0.9,0.1,0.2,0.8,0.2,0.1\n"
                      "0.04,0.9,0.1,0.2,0.8,inf,0.1\n")
    status, out, _ = run(capsys, "decide", "--input", str(source))
    rows = [json.loads(line) for line in out.splitlines()]
    assert status == 1
    assert [r["observers"][1] for r in rows[:2]] == [None, None] and rows[1]["t"] is None
    assert [r.get("error") for r in rows[2:]] == [
        "column obs2.Sp: 'nan' is not a number in [0, 1]; leave all three cells empty for a missing observer",
        "column t: 'nan' is not a finite number; leave the cell empty for no time",
        "column obs2.Pa: 'inf' is not a number in [0, 1]; leave all three cells empty for a missing observer",
    ]


def test_input_jsonl_to_csv_output_with_dwell(capsys, tmp_path) -> None:
    source, target = tmp_path / "frames.jsonl", tmp_path / "out.csv"
    lines = [{"t": i / 100, "observers": [[0.1, 0.2, 0.9]]} for i in range(3)]
    source.write_text("\n".join(json.dumps(x) for x in lines) + "\nnot json\n")
    status, _, _ = run(capsys, "decide", "--input", str(source), "--output", str(target), "--dwell", "2",
                       "--columns", "masses")
    rows = list(csv.DictReader(io.StringIO(target.read_text())))
    assert status == 1
    assert [r["decision"] for r in rows] == ["", "Cy", "Cy", ""] and rows[3]["error"]
    assert rows[1]["grasp"] == "cylindrical" and rows[1]["m1.Cy"] and rows[1]["m.Sp|Pa|Cy"]


@pytest.mark.parametrize("content, message", [
    ("t,a,b\n1,2,3\n", "names no observer"),
    ("t,obs1.Sp,obs1.Pa\n1,0.2,0.3\n", "obs1.Cy"),
])
def test_an_invalid_input_file_exits_2(capsys, tmp_path, content: str, message: str) -> None:
    source = tmp_path / "bad.csv"
    source.write_text(content)
    status, out, err = run(capsys, "decide", "--input", str(source))
    assert status == 2 and out == "" and message in err


def test_an_unreadable_input_file_exits_2(capsys, tmp_path) -> None:
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "missing.csv"))
    assert status == 2 and "cannot read" in err


def test_dwell_is_refused_for_a_single_frame(capsys) -> None:
    status, out, err = run(capsys, "decide", *TABLE4_314, "--dwell", "3")
    assert status == 2 and out == ""
    assert "--dwell applies to --input" in err and len(err.strip().splitlines()) == 1
    status, _, err = run(capsys, "decide", "--masses", '{"Sp": 1}', "--dwell", "1")
    assert status == 2 and "--dwell" in err


def test_a_csv_header_naming_a_column_twice_is_refused(capsys, tmp_path) -> None:
    source = tmp_path / "twice.csv"
    source.write_text("t,obs1.Sp,obs1.Pa,obs1.Cy,obs1.Sp\n0,0.9,0.1,0.2,0.8\n")
    status, out, err = run(capsys, "decide", "--input", str(source))
    assert status == 2 and out == ""
    assert f"--input {source}:1: the CSV header names column obs1.Sp twice" in err


def test_a_bad_input_file_is_a_cli_error_with_exit_status_2() -> None:
    from cli.io import frames as frames_io
    from cli.errors import CliError

    with pytest.raises(CliError) as info:
        list(frames_io.read_csv(io.BytesIO(b"t,a\n1,2\n"), "f.csv"))
    assert isinstance(info.value, frames_io.FramesFormatError) and info.value.exit_status == 2


@pytest.mark.parametrize("rule, count", [("paper", 15), ("classic", 18), ("dempster", 7), ("pcr6", 7)])
def test_given_masses_come_out_on_the_rules_target_model(capsys, rule: str, count: int) -> None:
    status, out, _ = run(capsys, "decide", "--json", "--rule", rule, "--masses", '{"Pa": 0.7, "Cy|Pa": 0.3}')
    fused = json.loads(out)["fused"]
    assert status == 0 and len(fused) == count and fused["Pa"] == 0.7 and fused["Pa|Cy"] == 0.3


@pytest.mark.parametrize("rule, masses, words", [
    ("dempster", '{"Sp&Pa": 0.7, "Pa": 0.3}', ["'Sp&Pa'", "empty on the shafer model", "dempster", "--rule classic"]),
    ("pcr5", '{"Sp&Pa&Cy": 1}', ["'Sp&Pa&Cy'", "shafer", "pcr5"]),
    ("paper", '{"Sp|Pa&Cy": 0.7, "Sp": 0.3}', ["'Sp|Pa&Cy'", "rule paper", "give Sp instead", "--rule classic"]),
    ("paper", '{"Pa&Cy|Sp": 0.7, "Pa": 0.3}', ["'Pa&Cy|Sp'", "give Sp instead"]),
])
def test_a_given_mass_outside_the_rules_model_is_refused(capsys, rule: str, masses: str, words) -> None:
    status, out, err = run(capsys, "decide", "--rule", rule, "--masses", masses)
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert all(w in err for w in words), err


def test_equivalent_spellings_on_the_rules_model_are_accepted(capsys) -> None:
    # on Shafer's model Sp&Pa is empty, so Cy|Sp&Pa is Cy; a zero mass anywhere is no mass
    status, out, _ = run(capsys, "decide", "--json", "--rule", "dempster",
                         "--masses", '{"Cy|Sp&Pa": 0.6, "Pa|Cy": 0.4, "Sp&Pa": 0}')
    fused = json.loads(out)["fused"]
    assert status == 0 and len(fused) == 7 and fused["Cy"] == 0.6 and fused["Pa|Cy"] == 0.4


def test_trace_dash_is_refused_with_a_reason(capsys) -> None:
    status, out, err = run(capsys, "decide", *TABLE4_314, "--trace", "-")
    assert status == 2 and out == "" and "--trace needs a file name" in err
