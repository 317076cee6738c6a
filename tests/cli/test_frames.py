"""Shapes are data (SPEC section 10; issue 10): the frame file, the cascade generator, any n,
tasks, and the bad input around them (one line naming file and key, exit status 2)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import nets
from cli.main import main
from cli.pipeline import FrameFileError, Pipeline, PipelineError
from cli.pipeline.frame import load
from cli.pipeline.netgen import NET_FILES, cascade_files

ROOT = Path(__file__).resolve().parents[2]
FOUR = ROOT / "docs" / "examples" / "four-shapes"
SHIPPED_FRAME = nets.DIRECTORY / "frame.yaml"


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


# -- the frame file --------------------------------------------------------------------------
def test_the_shipped_frame_describes_spec_section_5():
    spec = load()
    assert spec.ids == ("Sp", "Pa", "Cy")
    assert {h: (g.name, g.grasp, g.family) for h, g in spec.grasps().items()} == {
        "Sp": ("sphere", "spherical", "power"),
        "Pa": ("parallelepiped", "prismatic", "precision"),
        "Cy": ("cylinder", "cylindrical", "power")}
    assert spec.pairs == (("Sp", "Pa"), ("Sp", "Cy"), ("Cy", "Pa"))   # SPEC section 10's pairs
    assert set(spec.tasks) >= {"transport", "pour", "rotation"}           # paper Table 1


def test_pairs_default_to_frame_order(tmp_path):
    path = tmp_path / "f.yaml"
    path.write_text("frame: t\nhypotheses:\n"
                    "  - {id: A, name: a, grasp: {type: x, family: power}}\n"
                    "  - {id: B, name: b, grasp: {type: y, family: power}}\n"
                    "  - {id: C, name: c, grasp: {type: z, family: power}}\n")
    assert load(path).pairs == (("A", "B"), ("A", "C"), ("B", "C"))


BAD_FRAMES = [
    ("duplicate", "hypotheses:\n  - {id: A, name: a, grasp: {type: x, family: p}}\n"
                  "  - {id: A, name: b, grasp: {type: x, family: p}}\n", "hypotheses[1].id",
     "duplicate id 'A'"),
    ("one", "hypotheses:\n  - {id: A, name: a, grasp: {type: x, family: p}}\n", "hypotheses",
     "at least two hypotheses"),
    ("pair", "hypotheses:\n  - {id: A, name: a, grasp: {type: x, family: p}}\n"
             "  - {id: B, name: b, grasp: {type: x, family: p}}\npairs: [[A, Z]]\n", "pairs[0]",
     "unknown id 'Z'"),
    ("task", "hypotheses:\n  - {id: A, name: a, grasp: {type: x, family: p}}\n"
             "  - {id: B, name: b, grasp: {type: x, family: p}}\n"
             "tasks: {pour: {Q: {type: x, family: p}}}\n", "tasks.pour.Q", "unknown id 'Q'"),
    ("grasp", "hypotheses:\n  - {id: A, name: a, grasp: spherical}\n"
              "  - {id: B, name: b, grasp: {type: x, family: p}}\n", "hypotheses[0].grasp",
     "expected a mapping {type: TEXT, family: TEXT}"),
    ("key", "hypotheses: []\nshapes: {}\n", "shapes", "unknown key"),
]


@pytest.mark.parametrize("name,text,key,message", BAD_FRAMES, ids=[b[0] for b in BAD_FRAMES])
def test_a_bad_frame_file_is_one_line_naming_file_and_key_exit_2(capsys, tmp_path, name, text,
                                                                  key, message):
    path = tmp_path / "frame.yaml"
    path.write_text(text)
    with pytest.raises(FrameFileError, match=f"{key}: .*{message}".replace("[", r"\[")
                       .replace("]", r"\]").replace("{", r"\{").replace("}", r"\}")):
        load(path)
    for argv in (["decide", "--frame", str(path), "--obs", "0.5,0.5"],
                 ["new-net", "--frame", str(path), "--out", str(tmp_path / "out")]):
        status, out, err = run(capsys, *argv)
        assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
        assert str(path) in err and key in err and message in err


def test_a_net_made_for_another_frame_is_refused_with_exit_2(capsys):
    status, out, err = run(capsys, "decide", "--net", str(FOUR / "decision.yaml"),
                           "--frame", str(SHIPPED_FRAME), "--obs", "0.9,0.1,0.2")
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "not a mass on the frame {Sp, Pa, Cy}" in err and "decision.yaml" in err


def test_an_observer_with_the_wrong_number_of_values_is_refused_with_exit_2(capsys):
    status, _, err = run(capsys, "decide", "--frame", str(FOUR / "frame.yaml"),
                         "--obs", "0.9,0.1,0.2")
    assert status == 2 and "--obs" in err and "expected four truths (Sp,Pa,Cy,Co)" in err
    with pytest.raises(PipelineError, match="observer 1: gives 3 truths; expected 4"):
        Pipeline(frame=FOUR / "frame.yaml").decide([(0.9, 0.1, 0.2)])


# -- the generator ---------------------------------------------------------------------------
def test_the_shipped_nets_are_the_generators_output_for_the_shipped_frame():
    files = cascade_files(load())
    for name in NET_FILES:
        assert (nets.DIRECTORY / name).read_text(encoding="utf-8") == files[name], name


def test_the_four_shape_example_is_the_generators_output():
    files = cascade_files(load(FOUR / "frame.yaml"))
    for name, text in files.items():
        assert (FOUR / name).read_text(encoding="utf-8") == text, name


def test_the_generated_guards_use_the_argmax_function():
    text = (nets.DIRECTORY / "sub_p1.yaml").read_text()
    assert "argmax(eps, a_Sp, a_Pa, a_Cy) == 1 and a_Pa >= t_A - eps" in text
    assert "max(a_Sp, a_Pa, a_Cy) - eps" not in text


@pytest.mark.parametrize("ids", [("A", "B"), ("Sp", "Pa", "Cy", "Co", "Pl")])
def test_new_net_writes_a_cascade_whose_tests_fire_every_transition(capsys, tmp_path, ids):
    frame = tmp_path / "frame.yaml"
    frame.write_text("frame: f\nhypotheses:\n" + "".join(
        f"  - {{id: {h}, name: shape{h}, grasp: {{type: t{h}, family: power}}}}\n" for h in ids))
    out = tmp_path / "nets"
    status, _, err = run(capsys, "new-net", "--frame", str(frame), "--out", str(out))
    assert status == 0 and f"{len(ids)} hypotheses" in err
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [*NET_FILES, "frame.yaml", "tests"])
    status, text, _ = run(capsys, "test", str(out / "tests"))
    assert status == 0 and " 0 failed" in text
    fired, total = text.strip().splitlines()[-1].split()[0].split("/")
    assert fired == total


def test_check_of_the_four_shape_cascade_finds_nothing(capsys):
    status, text, _ = run(capsys, "check", str(FOUR / "decision.yaml"), "--samples", "300")
    assert status == 0 and "0 finding(s)" in text


# -- any n through the pipeline --------------------------------------------------------------
def test_four_shapes_decide_on_every_path_alike():
    rng = np.random.default_rng(4)
    truths = rng.random((200, 2, 4))
    truths[:40] = rng.choice([0.0, 0.5, 1.0, 0.25], size=(40, 2, 4))
    p = Pipeline(frame=FOUR / "frame.yaml")
    assert p.rule == "classic" and p.hypotheses == ("Sp", "Pa", "Cy", "Co")
    batch = p.run_frames(truths)
    ref = Pipeline(frame=FOUR / "frame.yaml", backend="interpreter").run_frames(truths)
    assert list(batch.outcome) == list(ref.outcome) and list(batch.fired) == list(ref.fired)
    assert np.allclose(batch.fused, ref.fused, rtol=0, atol=1e-12)
    assert {*batch.outcome} - {"hold"} <= {"Sp", "Pa", "Cy", "Co"}
    for i in range(0, 200, 9):
        d = p.decide([tuple(map(float, o)) for o in truths[i]])
        assert (d.outcome, d.fired) == (batch.outcome[i], batch.fired[i])


def test_paper_serves_any_three_ids_and_is_refused_with_one_line_for_other_n(capsys, tmp_path):
    frame = tmp_path / "frame.yaml"
    frame.write_text("frame: xyz\nhypotheses:\n" + "".join(
        f"  - {{id: {h}, name: n{h}, grasp: {{type: t, family: power}}}}\n" for h in "XYZ"))
    assert run(capsys, "new-net", "--frame", str(frame), "--out", str(tmp_path))[0] == 0
    p = Pipeline(frame=frame)
    assert p.rule == "paper" and p.decide([(0.9, 0.1, 0.2), (0.8, 0.2, 0.1)]).decision == "X"
    status, out, err = run(capsys, "decide", "--frame", str(FOUR / "frame.yaml"), "--rule",
                           "paper", "--obs", "0.9,0.1,0.2,0.3")
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "rule paper is defined for frames of 3 hypotheses" in err and "use --rule classic" in err


def test_csv_columns_and_json_keys_use_the_frames_ids(capsys, tmp_path):
    out = tmp_path / "sim"
    status, _, _ = run(capsys, "simulate", "--frame", str(FOUR / "frame.yaml"), "--out", str(out),
                       "--no-plots", "--t-end", "0.5")
    assert status == 0
    header = (out / "timeline.csv").read_text().splitlines()[0].split(",")
    assert header[:9] == ["t", "obs1.Sp", "obs1.Pa", "obs1.Cy", "obs1.Co", "obs2.Sp", "obs2.Pa",
                          "obs2.Cy", "obs2.Co"]
    assert "cone" in (out / "report.md").read_text() or "Co" in (out / "report.md").read_text()
    status, text, _ = run(capsys, "decide", "--frame", str(FOUR / "frame.yaml"), "--input",
                          str(out / "timeline.csv"))
    rows = [json.loads(line) for line in text.splitlines()]
    assert status == 0 and len(rows) == 51
    assert set(rows[-1]["observers"][0]) == {"Sp", "Pa", "Cy", "Co", "Sp|Pa", "Sp|Cy", "Sp|Co",
                                             "Pa|Cy", "Pa|Co", "Cy|Co", "Sp|Pa|Cy|Co"}


def test_the_scenario_of_other_frames_follows_spec_section_10():
    from cli.pipeline.scenario import scenario_observers

    t = np.array([0.3])
    got = scenario_observers(t, 4)[0]
    assert np.allclose(got[0], 0.5 + 0.5 * np.sin([0.3, 0.6, 0.9, 1.2]))
    assert np.allclose(got[1], 0.5 + 0.5 * np.sin([1.5, 1.8, 2.1, 2.4]))


# -- tasks -----------------------------------------------------------------------------------
PA = ["--obs", "0.1,0.9,0.2", "--obs", "0.2,0.8,0.1"]     # decides Pa


@pytest.mark.parametrize("argv", [["decide", "--json", *PA]])
def test_a_task_picks_its_grasp_and_the_default_keeps_the_papers(capsys, argv):
    status, out, _ = run(capsys, *argv)
    assert status == 0 and json.loads(out)["grasp"] == {"type": "prismatic", "family": "precision"}
    status, out, _ = run(capsys, *argv, "--task", "pour")
    assert json.loads(out)["grasp"] == {"type": "lateral", "family": "power"}   # Table 1: cups
    assert json.loads(out)["decision"] == "Pa"


def test_task_on_stream_decide_input_and_simulate(capsys, tmp_path, monkeypatch):
    import io
    import sys

    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(
        b'{"observers": [[0.1, 0.9, 0.2], [0.2, 0.8, 0.1]]}\n')))
    status, out, _ = run(capsys, "stream", "--task", "receive")
    assert status == 0 and json.loads(out)["grasp"] == {"type": "lateral", "family": "power"}
    log = tmp_path / "log.csv"
    log.write_text("t,obs1.Sp,obs1.Pa,obs1.Cy\n0,0.1,0.9,0.2\n")
    status, out, _ = run(capsys, "decide", "--input", str(log), "--task", "pour")
    assert json.loads(out)["grasp"]["type"] == "lateral"
    status, _, _ = run(capsys, "simulate", "--task", "rotation", "--no-plots", "--t-end", "0.2",
                       "--out", str(tmp_path / "sim"))
    assert status == 0


def test_an_unknown_task_is_one_line_listing_the_frames_tasks(capsys):
    status, out, err = run(capsys, "decide", *PA, "--task", "juggle")
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "unknown task 'juggle'" in err and "pour" in err and "frame.yaml" in err


# -- the Python API's own errors (issue 14, item 9) -----------------------------------------
@pytest.mark.parametrize("call", [
    lambda p: p.decide([(10 ** 400, 0.1, 0.2)]),
    lambda p: p.decide([object()]),
    lambda p: p.decide(None),
    lambda p: p.decide_masses({"Sp": 10 ** 400}),
    lambda p: p.decide_masses(None),
    lambda p: p.decide_masses({1: 0.5}),
    lambda p: p.decide_masses({"Sp": 1.0}, previous=["x"]),
    lambda p: p.run_frames("abc"),
])
def test_the_python_api_raises_its_own_error(call):
    with pytest.raises(PipelineError):
        call(Pipeline())


@pytest.mark.parametrize("kwargs", [{"params": "hold=1"}, {"params": {"hold": "0.3"}},
                                    {"reliability": "0.9"}, {"frame": 3}, {"net": 3},
                                    {"rule": 5}, {"task": "nope"}])
def test_a_pipeline_with_bad_arguments_raises_its_own_error(kwargs):
    with pytest.raises(PipelineError):
        Pipeline(**kwargs)
    assert issubclass(PipelineError, ValueError)


def test_params_file_errors_name_the_file(capsys, tmp_path):
    """Issue 13, item 3: --params FILE errors name the file; issue 14, item 10: string numbers
    in a --params file are refused."""
    path = tmp_path / "p.yaml"
    for text, message in (("hold: 2\n", "outside its range"), ("bogus: 1\n", "unknown param"),
                          ("hold: '0.3'\n", "expected a number, got the text '0.3'")):
        path.write_text(text)
        status, out, err = run(capsys, "decide", *PA, "--params", str(path))
        assert status == 2 and out == "" and f"--params {path}" in err and message in err


def test_fuse_takes_a_frame_file_or_a_list_of_ids(capsys):
    for frame in (str(FOUR / "frame.yaml"), "Sp,Pa,Cy,Co"):
        status, out, _ = run(capsys, "fuse", "--frame", frame, "--obs", "0.9,0.1,0.2,0.3",
                             "--obs", "0.8,0.2,0.1,0.2", "--rule", "classic", "--json")
        assert status == 0 and "Sp|Pa|Cy|Co" in json.loads(out)["fused"]


# -- run and statespace read the masses of the frame too -------------------------------------
def test_statespace_reads_a_four_shape_net_on_the_frame_beside_it(capsys):
    status, text, err = run(capsys, "statespace", str(FOUR / "decision.yaml"),
                            "--value", "m(Co)=0.9", "--json")
    assert status == 0, err
    assert json.loads(text)["bounds"]["decision/Co"] == 1      # the cone is decided


def test_run_and_statespace_refuse_a_net_made_for_another_frame(capsys):
    for command in ("run", "statespace"):
        status, _, err = run(capsys, command, str(FOUR / "decision.yaml"),
                             "--frame", str(SHIPPED_FRAME))
        assert status == 2
        assert len(err.strip().splitlines()) == 1
        assert "decision.yaml:" in err and "unknown hypothesis 'Co'" in err


def test_run_takes_the_frame_beside_the_net_for_its_inputs(capsys):
    status, _, err = run(capsys, "run", str(FOUR / "decision.yaml"))
    assert status == 2 and "missing input value" in err and "m(Co)" in err   # not "not a mass"
