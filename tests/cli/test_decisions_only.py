"""The decision-only batch path (issue 10, speed of n = 4): ``run_batch(masses=False)``
stores no mass yet gives every frame the outcome and path of the full path, on both
backends, for the shipped frame and the four-shape frame."""
from __future__ import annotations

import numpy as np
import pytest

import petri

from cli.pipeline import Pipeline
from cli.pipeline.fastpath import _loop_source, run_batch

FOUR = "docs/examples/four-shapes/frame.yaml"
EDGES = np.array([0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625, 0.3, 0.75])


def _truths(n: int, count: int = 2, frames: int = 3000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed + n)
    t = rng.random((frames, count, n))
    t[: frames // 3] = rng.choice(EDGES, size=(frames // 3, count, n))  # ties, edges
    t[frames // 3: frames // 2, :, 1] = t[frames // 3: frames // 2, :, 0]  # equal truths
    t[frames // 2: frames // 2 + 20] = 0.0
    t[-30:, 0] = np.nan  # a missing observer
    t[-10:, 1] = np.nan  # no observer at all
    return t


def _runs(frame: str | None, rule: str | None, backend: str, truths: np.ndarray):
    p = Pipeline(frame=frame, rule=rule, backend=backend)
    p.run_frames(truths[:10])  # builds the batch machine
    name = {"compiled": "numpy", "numba": "numba"}[backend]
    full = run_batch(p._fast, p._batch, truths, backend=name)
    slim = run_batch(p._fast, p._batch, truths, backend=name, masses=False)
    return p, full, slim


CASES = [(None, None, 3), (None, "classic", 3), (FOUR, None, 4)]


@pytest.mark.parametrize("backend", ["compiled", "numba"])
@pytest.mark.parametrize("frame, rule, n", CASES)
def test_decisions_only_gives_the_outcome_and_path_of_the_full_path(frame, rule, n, backend):
    if backend == "numba":
        pytest.importorskip("numba")
    truths = _truths(n)
    p, full, slim = _runs(frame, rule, backend, truths)
    assert slim.observers is None and slim.fused is None
    assert full.observers.shape == (len(truths), 2, len(p.observer_elements))
    assert np.array_equal(slim.outcome, full.outcome)
    assert np.array_equal(slim.path, full.path)
    assert slim.backend == full.backend == {"compiled": "numpy", "numba": "numba"}[backend]


@pytest.mark.parametrize("frame, rule, n", CASES)
def test_run_frames_without_masses_has_the_same_labels(frame, rule, n):
    truths = _truths(n, count=3, frames=800, seed=1)
    p = Pipeline(frame=frame, rule=rule)
    full, slim = p.run_frames(truths, dwell=2), p.run_frames(truths, dwell=2, masses=False)
    assert slim.observers is None and slim.fused is None
    for column in ("outcome", "decision", "step", "fired"):
        assert list(getattr(slim, column)) == list(getattr(full, column))


def test_the_decision_only_loop_is_the_template_without_the_stores():
    with_masses = _loop_source(3, 7, 18, [0, 1, None])
    without = _loop_source(3, 7, 18, [0, 1, None], masses=False)
    # the per-frame stores (into the loop's scratch lines, which it writes out whole)
    assert "observers[s, o, j] = m[j]" in with_masses and "fused[0, j] = f[0]" in with_masses
    assert "observers[s, o, j]" not in without and "] = f[" not in without
    kept = [line for line in with_masses.splitlines()
            if "observers[s, o, j]" not in line and "] = f[" not in line
            and line.strip() not in ("for j in range(7):", "")]
    assert [line for line in without.splitlines() if line.strip()] == kept
    with pytest.raises(ValueError, match="needs the net"):
        _loop_source(3, 7, 18, [0, 1, None], with_net=False, masses=False)


def test_an_unusual_row_is_decided_from_its_masses_computed_again(tmp_path):
    pytest.importorskip("numba")
    from tests.cli.test_numba_backend import CONFLICT

    path = tmp_path / "clash.yaml"
    path.write_text(CONFLICT)
    p = Pipeline(net=path, backend="numba")
    t = np.array([[[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]]] * 3)
    assert list(p.run_frames(t, masses=False).outcome) == list(p.run_frames(t).outcome)
    t = np.concatenate([t, [[[0.6, 0.5, 0.5]]]])  # both guards enabled: the numpy machine's error
    errors = []
    for masses in (True, False):
        with pytest.raises(petri.RunError) as exc:
            p.run_frames(t, masses=masses)
        errors.append(str(exc.value))
    assert errors[0] == errors[1] and errors[0].startswith("row 6: conflict")


@pytest.mark.parametrize("frame", [None, FOUR])
def test_a_log_with_the_slim_columns_is_decided_without_masses(frame, tmp_path, monkeypatch):
    import csv

    from cli.io.logs import LogOptions, decide_log

    p = Pipeline(frame=frame)
    ids = p.hypotheses
    truths = _truths(len(ids), frames=400, seed=2)
    source = tmp_path / "log.csv"
    header = ["t"] + [f"obs{k + 1}.{h}" for k in range(2) for h in ids]
    rows = [[f"{i * 0.01:.2f}"] + ["" if x != x else repr(float(x)) for x in frame_t.ravel()]
            for i, frame_t in enumerate(truths)]
    source.write_text("\n".join(",".join(r) for r in [header] + rows) + "\n")
    asked = []
    run_frames = Pipeline.run_frames
    monkeypatch.setattr(Pipeline, "run_frames", lambda self, t, dwell=None, masses=True: (
        asked.append(masses), run_frames(self, t, dwell, masses))[1])
    outputs = {}
    for columns in ("decision", "masses"):
        target = tmp_path / f"{columns}.csv"
        decide_log(p, str(source), str(target), LogOptions(columns=columns), progress=False)
        with open(target, newline="") as f:
            outputs[columns] = list(csv.DictReader(f))
    assert asked[0] is False and all(asked[1:]) and len(asked) >= 2
    slim = outputs["decision"]
    assert len(slim) == len(truths)
    assert slim == [{k: row[k] for k in slim[0]} for row in outputs["masses"]]


def test_bench_reports_the_decision_only_figures_beside_the_ones_with_masses():
    from cli import bench

    out = bench.n4_figures(frames=2000, calls=20, repeats=1)
    for key in ("batch_frames_per_s_n4", "batch_frames_per_s_n3_classic",
                "batch_decisions_per_s_n3", "batch_decisions_per_s_n4"):
        assert out[key] > 0
    assert out["batch_n4_over_n3_time_per_decision"] == pytest.approx(
        out["batch_decisions_per_s_n3"] / out["batch_decisions_per_s_n4"])
    assert out["batch_n4_over_n3_time_per_frame"] == pytest.approx(
        out["batch_frames_per_s_n3_classic"] / out["batch_frames_per_s_n4"])
    assert out["batch_cpu_ns_per_frame_n4"] > 0 and out["batch_cpu_ns_per_frame_n3_classic"] > 0
    assert out["batch_n4_over_n3_cpu_per_frame"] == pytest.approx(
        out["batch_cpu_ns_per_frame_n4"] / out["batch_cpu_ns_per_frame_n3_classic"])
