"""``--frame`` on ``sense``, ``match``, ``study`` and ``calibrate`` (SPEC section 10): the
front end matches the frame's hypotheses by their names, every output uses the frame's ids,
and a frame it cannot sense is one line naming the hypothesis and the file, exit status 2."""
from __future__ import annotations

import json

import numpy as np
import pytest

from cli.main import main
from cli.sensing.scene import make_scene
from cli.sensing.sensors import sensors_for
from cli.study.hypotheses import SHIPPED, HypothesesError, for_frame

FOUR = "docs/examples/four-shapes/frame.yaml"  # Sp, Pa, Cy and a cone: no shape model
TWO = """\
frame: two
hypotheses:
  - {id: Ball, name: sphere, grasp: {type: spherical, family: power}}
  - {id: Can, name: cylinder, grasp: {type: cylindrical, family: power}}
"""


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture(scope="module")
def two(tmp_path_factory) -> str:
    """A frame of other ids (Ball, Can) with the cascade ``new-net`` writes for it."""
    folder = tmp_path_factory.mktemp("two")
    (folder / "source.yaml").write_text(TWO)
    assert main(["new-net", "--frame", str(folder / "source.yaml"), "--out", str(folder / "nets")]) == 0
    return str(folder / "nets" / "frame.yaml")


def one_line_exit_2(status: int, out: str, err: str, *needles: str) -> None:
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1
    for needle in needles:
        assert needle in err


def test_hypotheses_are_matched_to_the_shape_models_by_name(two) -> None:
    hyp = for_frame(two)
    assert hyp.ids == ("Ball", "Can") and hyp.kinds == ("sphere", "cylinder")
    assert hyp.truths({"sphere": 0.9, "box": 0.5, "cylinder": 1.2}) == (0.9, 1.0)
    assert hyp.label("sphere") == "Ball" and hyp.label("Can") == "Can"
    assert SHIPPED.kinds == ("sphere", "box", "cylinder")
    with pytest.raises(HypothesesError, match=r"four-shapes/frame.yaml: hypotheses: Co \(cone\)"):
        for_frame(FOUR)


def test_sense_on_another_frame_uses_its_ids(capsys, two, tmp_path) -> None:
    status, out, _ = run(capsys, "sense", "--frame", two, "--shape", "sphere", "--seed", "3",
                         "--resolution", "160x120", "--json", "--out", str(tmp_path / "s"))
    result = json.loads(out)
    assert status == 0 and result["true_shape"] == "Ball" and result["decision"] == "Ball"
    assert result["shape"] == "sphere"
    for o in result["observers"]:
        assert list(o["truths"]) == ["Ball", "Can"] and set(o["masses"]) == {"Ball", "Can", "Ball|Can"}
    assert "truths (Ball, Can)" in (tmp_path / "s" / "report.md").read_text()


def test_sense_refuses_a_shape_the_frame_lacks_and_a_frame_it_cannot_sense(capsys, two) -> None:
    one_line_exit_2(*run(capsys, "sense", "--frame", two, "--shape", "box"),
                    "--shape box", "frame.yaml has no hypothesis for it")
    one_line_exit_2(*run(capsys, "sense", "--frame", FOUR), "Co (cone)", "four-shapes/frame.yaml")


def test_match_on_another_frame_and_a_frame_it_cannot_sense(capsys, two, tmp_path) -> None:
    scene = make_scene("cylinder", 5)
    rng = np.random.default_rng(0)
    paths = []
    for sensor in sensors_for("nominal"):
        view = sensor.measure(scene.solid, 160, 120, rng)
        paths.append(str(tmp_path / f"{sensor.name}.npy"))
        np.save(paths[-1], view.camera.back_project(view.depth))
    status, out, _ = run(capsys, "match", "--frame", two, "--cloud", paths[0], "--cloud", paths[1],
                         "--json")
    result = json.loads(out)
    assert status == 0 and result["decision"] == "Can"
    assert all(list(o["truths"]) == ["Ball", "Can"] for o in result["observers"])
    one_line_exit_2(*run(capsys, "match", "--frame", FOUR, "--cloud", paths[0]), "Co (cone)")


def test_study_and_calibrate_on_another_frame(capsys, two, tmp_path) -> None:
    out_dir = tmp_path / "study"
    status, out, _ = run(capsys, "study", "--frame", two, "--objects", "2", "--resolution",
                         "96x72", "--workers", "1", "--json", "--out", str(out_dir))
    result = json.loads(out)
    assert status == 0
    nominal = result["methods"]["nominal"]
    assert "paper+net" not in nominal and "classic+net" in nominal  # paper: n = 3 only
    assert set(nominal["classic+net"]["confusion"]) == {"Ball", "Can"}
    header = (out_dir / "frames.csv").read_text().splitlines()[0]
    assert header.startswith("object,condition,obs1.Ball,obs1.Can,obs2.Ball,obs2.Can")
    assert (out_dir / "confusion_weighted.png").exists()
    status, out, _ = run(capsys, "calibrate", "--frame", two, "--input", str(out_dir / "frames.csv"),
                         "--out", str(tmp_path / "cal.yaml"), "--json")
    assert status == 0 and json.loads(out)["frames"] == 8  # 2 objects x 4 conditions
    # the shipped frame's columns are not this frame's
    one_line_exit_2(*run(capsys, "calibrate", "--input", str(out_dir / "frames.csv"),
                         "--out", str(tmp_path / "x.yaml")), "expected columns obsK.Sp")


def test_study_and_calibrate_refuse_a_bad_frame(capsys, tmp_path) -> None:
    one_line_exit_2(*run(capsys, "study", "--frame", FOUR, "--objects", "1"), "Co (cone)")
    bad = tmp_path / "bad.yaml"
    bad.write_text("frame: x\nhypotheses:\n  - {id: A, name: sphere, grasp: {type: spherical, "
                   "family: power}}\n  - {id: A, name: box, grasp: {type: prismatic, family: power}}\n")
    for command in (["study", "--objects", "1"],
                    ["calibrate", "--input", str(tmp_path / "none.csv"), "--out", str(tmp_path / "p.yaml")]):
        one_line_exit_2(*run(capsys, *command, "--frame", str(bad)), "bad.yaml")


def test_calibrate_needs_no_shape_model(capsys, tmp_path) -> None:
    """calibrate reads labelled truths, not depth images: a cone frame is fine."""
    path = tmp_path / "four.csv"
    path.write_text("obs1.Sp,obs1.Pa,obs1.Cy,obs1.Co,label\n0.9,0.1,0.2,0.1,Sp\n"
                    "0.1,0.1,0.2,0.9,cone\n0.1,0.2,0.9,0.3,Cy\n")
    status, out, _ = run(capsys, "calibrate", "--frame", FOUR, "--input", str(path),
                         "--out", str(tmp_path / "p.yaml"), "--json")
    assert status == 0 and json.loads(out)["frames"] == 3
