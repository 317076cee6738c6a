"""``sense``, ``match``, ``study`` and ``calibrate`` (SPEC section 11): the JSON keys, bad input
as one line and exit status 2, a blind sensor as a missing observer, a small seeded study."""
from __future__ import annotations

import importlib.util
import json
from types import SimpleNamespace

import numpy as np
import pytest

from cli.main import main
from cli.sensing.observe import observe_scene
from cli.sensing.scene import make_scene
from cli.sensing.sensors import Kinect, Stereo, sensors_for
from cli.study.methods import CONDITIONS, METHODS, evaluate, pignistic_choice
from cli.study.observers import decide_observations
from cli.study.scenes import observe_objects

DECISION_KEYS = {"outcome", "decision", "shape", "grasp", "step", "fired", "observers", "fused"}


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_sense_json_has_the_decision_keys_true_shape_and_observers(capsys, tmp_path) -> None:
    status, out, _ = run(capsys, "sense", "--shape", "cylinder", "--seed", "4", "--json",
                         "--out", str(tmp_path / "scene"))
    result = json.loads(out)
    assert status == 0 and set(result) == DECISION_KEYS | {"true_shape"}
    assert result["true_shape"] == "Cy" and result["decision"] == "Cy"
    assert [o["sensor"] for o in result["observers"]] == ["stereo", "kinect"]
    for o in result["observers"]:
        assert set(o) == {"sensor", "truths", "points", "reliability", "masses"}
        assert set(o["truths"]) == {"Sp", "Pa", "Cy"} and len(o["masses"]) == 7
        assert o["points"] > 100 and 0.5 < o["reliability"] <= 1
    for name in ("depth.png", "fit.png", "report.md", "sense.json"):
        assert (tmp_path / "scene" / name).stat().st_size > 0


def test_a_sensor_that_sees_nothing_is_a_missing_observer() -> None:
    scene = make_scene("sphere", 2)
    rng = np.random.default_rng(0)
    blind = observe_scene(scene, Kinect(near=3.0), 160, 120, rng)
    seeing = observe_scene(scene, Stereo(), 320, 240, rng)
    assert blind.scores is None and blind.points == 0
    args = SimpleNamespace(rule="paper", param=[], params=[], net="decision", reliability=None)
    result = decide_observations([seeing, blind], args, true_kind="sphere")
    assert result["true_shape"] == "Sp"
    assert result["observers"][1]["truths"] is None and result["observers"][1]["masses"] is None
    assert result["decision"] == "Sp"


def test_match_reads_clouds_and_decides(capsys, tmp_path) -> None:
    scene = make_scene("box", 3)
    rng = np.random.default_rng(0)
    paths = []
    for sensor in sensors_for("nominal"):
        view = sensor.measure(scene.solid, 320, 240, rng)
        paths.append(tmp_path / f"{sensor.name}.npy")
        np.save(paths[-1], view.camera.back_project(view.depth))
    status, out, _ = run(capsys, "match", "--cloud", str(paths[0]), "--cloud", str(paths[1]), "--json")
    result = json.loads(out)
    assert status == 0 and set(result) == DECISION_KEYS and result["decision"] == "Pa"
    assert all(set(o) == {"truths", "points", "masses"} for o in result["observers"])


@pytest.mark.parametrize("content, message", [
    (b"not a cloud", "not a numeric .npy"),
    (None, "not a finite number"),
])
def test_match_bad_cloud_is_one_line_and_exit_2(capsys, tmp_path, content, message) -> None:
    path = tmp_path / "c.npy"
    if content is None:
        np.save(path, np.full((100, 3), np.nan))
    else:
        path.write_bytes(content)
    status, out, err = run(capsys, "match", "--cloud", str(path))
    assert status == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


def test_match_table_only_cloud_is_exit_2(capsys, tmp_path) -> None:
    path = tmp_path / "table.xyz"
    rng = np.random.default_rng(0)
    np.savetxt(path, np.c_[rng.uniform(-0.2, 0.2, (500, 2)), np.zeros(500)])
    status, _, err = run(capsys, "match", "--cloud", str(path))
    assert status == 2 and "points above the table" in err


def test_unknown_shape_is_exit_2(capsys) -> None:
    status, _, err = run(capsys, "sense", "--shape", "pyramid")
    assert status == 2 and "invalid choice: 'pyramid'" in err and len(err.strip().splitlines()) == 1


def test_missing_extra_names_it(capsys, monkeypatch) -> None:
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pybullet" else real(name, *a))
    status, _, err = run(capsys, "sense")
    assert status == 2 and "pip install 'dsmt-grasp[sense]'" in err
    assert run(capsys, "decide", "--obs", "0.9,0.1,0.2")[0] == 0  # the rest still works


def test_small_seeded_study_is_accurate_under_nominal_conditions() -> None:
    records = observe_objects(9, seed=5, conditions=["nominal"], resolution=(160, 120))
    methods = evaluate(records, ["nominal"])
    nominal = methods["nominal"]
    assert set(nominal) == set(METHODS)
    assert nominal["paper+net"]["accuracy"] >= 8 / 9
    assert nominal["kinect"]["accuracy"] >= 8 / 9
    conf = nominal["paper+net"]["confusion"]
    assert sum(sum(row.values()) for row in conf.values()) == 9
    assert all(sum(conf[h].values()) == 3 for h in ("Sp", "Pa", "Cy"))  # shapes in turn


def test_workers_do_not_change_the_result() -> None:
    one = observe_objects(2, seed=1, conditions=["far"], resolution=(96, 72), workers=1)
    two = observe_objects(2, seed=1, conditions=["far"], resolution=(96, 72), workers=2)
    strip = lambda rs: [{**r, "conditions": {c: [{k: v for k, v in o.items() if k != "cpu_s"}
                                                 for o in obs] for c, obs in r["conditions"].items()}}
                        for r in rs]
    assert strip(one) == strip(two)


def test_study_json_has_every_condition_and_method_and_calibrate_round_trips(capsys, tmp_path) -> None:
    out_dir = tmp_path / "study"
    status, out, _ = run(capsys, "study", "--objects", "3", "--resolution", "96x72",
                         "--workers", "1", "--json", "--out", str(out_dir))
    result = json.loads(out)
    assert status == 0 and list(result["methods"]) == list(CONDITIONS)
    for condition in CONDITIONS:
        assert list(result["methods"][condition]) == list(METHODS)
        for entry in result["methods"][condition].values():
            assert set(entry) == {"accuracy", "hold_rate", "confusion", "ms_per_object"}
    for name in ("report.md", "accuracy.png", "confusion_paper+net.png", "frames.csv"):
        assert (out_dir / name).exists()
    params = tmp_path / "cal.yaml"
    status, out, _ = run(capsys, "calibrate", "--input", str(out_dir / "frames.csv"),
                         "--out", str(params), "--json")
    cal = json.loads(out)
    assert status == 0 and set(cal["params"]) == {"hold", "t_A", "t_B", "t_C"}
    assert cal["after"]["accuracy"] >= cal["before"]["accuracy"]
    status, out, _ = run(capsys, "decide", "--obs", "0.9,0.1,0.2", "--params", str(params))
    assert status == 0


def test_calibrate_bad_label_is_exit_2(capsys, tmp_path) -> None:
    path = tmp_path / "l.csv"
    path.write_text("obs1.Sp,obs1.Pa,obs1.Cy,label\n0.9,0.1,0.2,Sp\n0.1,0.2,0.9,cone\n")
    status, _, err = run(capsys, "calibrate", "--input", str(path), "--out", str(tmp_path / "p.yaml"))
    assert status == 2 and "l.csv:3: label: unknown shape 'cone'" in err


def test_calibrate_learns_a_threshold_that_helps() -> None:
    """Frames where observer truths are close (high ignorance): the default gate holds them;
    calibration raises ``hold`` so they are decided, correctly."""
    from cli.study.calibrate import Labelled, calibrate

    truths = np.array([[[0.54, 0.50, 0.50], [0.53, 0.50, 0.50]]] * 20)
    data = Labelled(truths, np.array(["Sp"] * 20, dtype=object))
    result = calibrate(data, {"rule": "paper"})
    assert result["before"]["hold_rate"] == 1.0
    assert result["after"]["accuracy"] == 1.0 and result["params"]["hold"] > 0.25


def test_pignistic_choice_splits_unions_evenly() -> None:
    assert pignistic_choice({"Sp": 0.3, "Pa|Cy": 0.7}) == "Pa"
    assert pignistic_choice({"Sp": 0.4, "Pa|Cy": 0.6}) == "Sp"


def test_dask_gives_the_same_records_as_processes() -> None:
    pytest.importorskip("distributed")
    local = observe_objects(2, seed=3, conditions=["nominal"], resolution=(64, 48), workers=1)
    on_dask = observe_objects(2, seed=3, conditions=["nominal"], resolution=(64, 48), workers=1,
                              dask=True)
    drop = lambda rs: [[{k: v for k, v in o.items() if k != "cpu_s"} for o in r["conditions"]["nominal"]]
                       for r in rs]
    assert drop(local) == drop(on_dask)


def test_study_net_thresholds_default_to_the_seed_7_calibration() -> None:
    from cli.commands.study import NET_PARAMS
    from cli.pipeline.params import collect

    params = collect([], NET_PARAMS)
    assert params["t_A"] == 0.05 and params["t_C"] == 0.35  # calibrate's choice on seed 7
    assert collect(["t_A=0.3"], NET_PARAMS)["t_A"] == 0.3  # --param still wins
    assert "seed 7" in open(NET_PARAMS[0], encoding="utf-8").read()


def test_records_carry_relative_discounts_and_the_absolute_reliability() -> None:
    (record,) = observe_objects(1, seed=3, conditions=["kinect_holes"], resolution=(160, 120))
    obs = record["conditions"]["kinect_holes"]
    assert max(o["reliability"] for o in obs) == 1.0
    assert all(0 <= o["reliability"] <= 1 and 0 <= o["absolute_reliability"] <= 1 for o in obs)
