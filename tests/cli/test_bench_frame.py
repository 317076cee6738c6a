"""``bench --frame`` (SPEC section 10): the benchmarked pipeline is the frame's, default the
shipped one; a bad frame is one line, exit status 2."""
from __future__ import annotations

import json

import pytest

from cli import bench
from cli.main import main

FOUR = "docs/examples/four-shapes/frame.yaml"


def test_the_measures_run_on_the_frames_pipeline() -> None:
    assert bench.scenario_truths(10).shape == (10, 2, 3)
    assert bench.scenario_truths(10, 4).shape == (10, 2, 4)
    median, p99 = bench.single_latency(calls=30, frame=FOUR)
    assert 0 < median <= p99
    per_s, backend = bench.batch_throughput(frames=2000, repeats=1, frame=FOUR)
    assert per_s > 0 and backend in ("numba", "numpy")


def test_bench_passes_its_frame_on(capsys, monkeypatch) -> None:
    seen = {}

    def fake(frames, calls, frame=None):
        seen["frame"] = frame
        return {"batch_frames": frames, "frame": "x", "frame_ids": ["Sp"]}

    monkeypatch.setattr(bench, "run_all", fake)
    monkeypatch.setattr("cli.bench_logs.figures", lambda rows: {})
    assert main(["bench", "--frame", FOUR, "--frames", "1000", "--calls", "10", "--json"]) == 0
    assert seen["frame"] == FOUR and json.loads(capsys.readouterr().out)["frame"] == "x"
    assert main(["bench", "--frames", "1000", "--calls", "10", "--json"]) == 0
    assert seen["frame"] is None  # the shipped frame


@pytest.mark.parametrize("text, needle", [
    (None, "cannot read the frame file"),
    ("frame: x\nhypotheses: []\n", "bad.yaml"),
])
def test_bench_refuses_a_bad_frame_in_one_line(capsys, tmp_path, text, needle) -> None:
    path = tmp_path / "bad.yaml"
    if text is not None:
        path.write_text(text)
    status = main(["bench", "--frame", str(path), "--frames", "1000"])
    out, err = capsys.readouterr()
    assert status == 2 and out == "" and needle in err and len(err.strip().splitlines()) == 1
