"""``dsmt-grasp fuse`` (issue 2 item 5; SPEC section 7): output keys, models, one-line errors."""
import io
import json

import pytest

from cli.main import main
from cli.io.masses import read_mass_arg
from cli.errors import CliError


def run(capsys, *argv):
    status = main(["fuse", *argv])
    out, err = capsys.readouterr()
    return status, out, err


def run_json(capsys, *argv):
    status, out, err = run(capsys, *argv, "--json")
    assert status == 0, err
    return json.loads(out)


def test_obs_mode_reproduces_table4_at_942(capsys):
    # the paper's Table 4 at 9.42 s (SPEC section 3 names the row slip of observer 2)
    data = run_json(capsys, "--obs", "0.5024,0.5072,0.4952", "--obs", "0.4904,0.4857,0.5119")
    assert list(data) == ["observers", "fused"]
    assert [len(o) for o in data["observers"]] == [7, 7]
    assert data["observers"][1]["Cy"] == pytest.approx(0.0067, abs=5e-4)
    assert len(data["fused"]) == 15                      # paper: 15 elements, zeros included
    assert data["fused"]["Sp|Pa|Cy"] == pytest.approx(0.7145, abs=5e-4)
    assert data["fused"]["Sp&Cy|Pa&Cy"] == pytest.approx(0.0002, abs=5e-4)


def test_mass_mode_keys_are_canonical_and_complete(capsys):
    data = run_json(capsys, "--rule", "classic", "--mass", '{"Cy|Pa": 1}', "--mass",
                    '{"Sp|Cy": 0.5, "Sp|Pa|Cy": 0.5}')
    assert list(data) == ["fused"] and len(data["fused"]) == 18
    assert data["fused"]["Cy|Sp&Pa"] == pytest.approx(0.5)   # (Pa|Cy)&(Sp|Cy)
    assert data["fused"]["Pa|Cy"] == pytest.approx(0.5)


@pytest.mark.parametrize("argv, count", [
    (["--rule", "dempster"], 7), (["--rule", "pcr5"], 7), (["--rule", "pcr6"], 7),
    (["--rule", "hybrid"], 18), (["--rule", "paper"], 15), (["--rule", "classic"], 18),
    (["--rule", "hybrid", "--model", "shafer"], 7),
])
def test_default_models_per_rule(capsys, argv, count):
    data = run_json(capsys, *argv, "--mass", '{"Sp": 0.5, "Sp|Pa|Cy": 0.5}',
                    "--mass", '{"Pa": 0.5, "Sp|Pa|Cy": 0.5}')
    assert len(data["fused"]) == count
    assert sum(data["fused"].values()) == pytest.approx(1.0)


def test_hybrid_with_empty_constraints(capsys):
    # DSmH on free + {Sp&Pa}: m1(Sp) m2(Pa) = .25 goes to Sp|Pa
    data = run_json(capsys, "--rule", "hybrid", "--empty", "Sp&Pa",
                    "--mass", '{"Sp": 0.5, "Sp|Pa|Cy": 0.5}', "--mass", '{"Pa": 0.5, "Sp|Pa|Cy": 0.5}')
    assert data["fused"]["Sp|Pa"] == pytest.approx(0.25)
    assert "Sp&Pa" not in data["fused"]


def test_fuse_json_output_feeds_back_as_a_mass(capsys, tmp_path):
    first = run_json(capsys, "--rule", "pcr5", "--mass", '{"Sp": 0.6, "Pa": 0.4}',
                     "--mass", '{"Pa": 0.7, "Sp|Pa|Cy": 0.3}')
    path = tmp_path / "fused.json"
    path.write_text(json.dumps(first))
    again = run_json(capsys, "--rule", "pcr5", "--mass", str(path), "--mass", '{"Sp|Pa|Cy": 1}',
                     "--focal")
    # PCR5 by hand: Sp = .6*.3 + .42*.6/1.3, Pa = .4*.7 + .4*.3 + .42*.7/1.3
    assert again["fused"] == pytest.approx({"Sp": 0.18 + 0.252 / 1.3, "Pa": 0.4 + 0.294 / 1.3})


def test_mass_from_stdin_and_yaml_file(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr("sys.stdin", io.StringIO('{"Sp": 1.0}'))
    yaml_file = tmp_path / "m.yaml"
    yaml_file.write_text("Sp|Pa: 1.0\n")
    data = run_json(capsys, "--rule", "classic", "--mass", "-", "--mass", str(yaml_file), "--focal")
    assert data["fused"] == {"Sp": 1.0}


def test_human_output_is_an_aligned_table(capsys):
    status, out, _ = run(capsys, "--obs", "0.9,0.1,0.2", "--obs", "0.8,0.2,0.1")
    lines = out.splitlines()
    assert status == 0 and lines[0] == "# paper on free"
    assert lines[1].split() == ["element", "obs1", "obs2", "fused"]
    assert len({len(line) for line in lines[2:9]}) == 1       # observer rows line up
    assert lines[2].split()[0] == "Sp"


def test_params_and_missing_observer(capsys):
    data = run_json(capsys, "--obs", "0.55,0.5,0.5", "--obs", "null", "--param", "c_total=1")
    assert data["observers"][1] is None
    # spread .05 / c_total 1 -> m(Θ) = .95
    assert data["observers"][0]["Sp|Pa|Cy"] == pytest.approx(0.95)
    assert data["fused"]["Sp|Pa|Cy"] == pytest.approx(0.95)


def test_other_frames_and_tolerance(capsys):
    data = run_json(capsys, "--frame", "A,B", "--rule", "dempster",
                    "--mass", '{"A": 0.6, "B": 0.3, "A|B": 0.1}',
                    "--mass", '{"A": 0.2, "B": 0.3, "A|B": 0.49995}', "--tolerance", "1e-4")
    assert list(data["fused"]) == ["A", "B", "A|B"]
    assert sum(data["fused"].values()) == pytest.approx(1.0)


@pytest.mark.parametrize("argv, message", [
    ([], "either as --mass"),
    (["--mass", '{"Sp": 1}', "--obs", "0.1,0.2,0.3"], "not both"),
    (["--mass", '{"Sp": 0.5}'], "sum to 0.5, expected 1 within 1e-06"),
    (["--mass", '{"Sp": 0.5, "Sp|Xx": 0.5}'], "unknown hypothesis 'Xx'"),
    (["--mass", '{"Sp": "x"}'], "mass of 'Sp' is 'x'"),
    (["--mass", '{"Sp": 1, "Sp": 1}'], "given twice"),
    (["--mass", '{"Sp": 1'], "not valid JSON"),
    (["--mass", "no/such/file.json"], "--mass #1 no/such/file.json: cannot read"),
    (["--mass", "[1, 2]"], "expected a mapping"),
    (["--obs", "0.1,0.2"], "expected three truths (Sp,Pa,Cy)"),
    (["--obs", "0.1,0.2,1.5"], "Cy is 1.5; expected a number in [0, 1]"),
    (["--obs", "0.1,0.2,0.3", "--param", "hold=0.3"], "unknown param 'hold'"),
    (["--rule", "yager", "--obs", "0.1,0.2,0.3"], "valid rules: classic, paper"),
    (["--rule", "classic", "--model", "shafer", "--mass", '{"Sp": 1}'], "supports only the free"),
    (["--rule", "paper", "--empty", "Sp&Pa", "--mass", '{"Sp": 1}'], "supports only the free"),
    (["--rule", "dempster", "--mass", '{"Sp": 1}', "--mass", '{"Pa": 1}'], "total conflict"),
    (["--model", "hybrid", "--mass", '{"Sp": 1}'], "invalid choice"),
    (["--frame", "A,A", "--mass", '{"A": 1}'], "appears twice"),
    (["--empty", "Sp&", "--rule", "hybrid", "--mass", '{"Sp": 1}'], "expression ends early"),
    (["--mass", "-", "--mass", "-"], "only one --mass"),
    (["--obs", "0.1,0.2,0.3", "--reliability", "1,1"], "2 values for 1 sources"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, message):
    status, out, err = run(capsys, *argv)
    assert status == 2 and out == ""
    assert message in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_read_mass_arg_accepts_the_fused_key_and_names_the_flag():
    assert read_mass_arg('{"fused": {"Sp": 1}, "observers": []}') == {"Sp": 1.0}
    with pytest.raises(CliError, match="^--masses: expected a mapping"):
        read_mass_arg("{}", flag="--masses")


def test_frames_above_five_hypotheses_fuse_and_print_the_focal_elements(capsys):
    argv = ["--frame", "a,b,c,d,e,f", "--rule", "classic", "--mass", '{"a": 1}',
            "--mass", '{"b": 0.5, "a|c": 0.5}']
    status, out, err = run(capsys, *argv, "--focal")
    assert status == 0, err
    assert "a&b" in out and "a" in out.split()
    data = run_json(capsys, *argv, "--focal")
    assert data["fused"] == pytest.approx({"a": 0.5, "a&b": 0.5})


def test_without_focal_a_large_free_frame_lists_the_focal_elements_with_a_note(capsys):
    status, out, err = run(capsys, "--frame", "a,b,c,d,e,f", "--rule", "hybrid", "--json",
                           "--mass", '{"a": 1}', "--mass", '{"b": 0.5, "a|c": 0.5}')
    assert status == 0
    assert json.loads(out)["fused"] == pytest.approx({"a": 0.5, "a&b": 0.5})
    assert "--focal" in err and len(err.strip().splitlines()) == 1
