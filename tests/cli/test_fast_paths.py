"""The compiled paths of the pipeline decide exactly as the reference path (issue 5)."""
from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli import bench
from cli.bench_baseline import decide_baseline
from cli.main import main
from cli.pipeline import Pipeline, PipelineError
from cli.pipeline.scenario import paper_observers, time_grid

EDGE = st.sampled_from([0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625])
TRUTH = st.one_of(EDGE, st.floats(0.0, 1.0))
OBSERVER = st.one_of(st.none(), st.tuples(TRUTH, TRUTH, TRUTH))
PIPELINES = {(rule, rel): Pipeline(rule=rule, reliability=rel)
             for rule in ("paper", "classic") for rel in (None, (0.9, 1.0))}


def _same(fast, slow):
    assert (fast.outcome, fast.decision, fast.shape, fast.grasp, fast.step, fast.fired) == (
        slow.outcome, slow.decision, slow.shape, slow.grasp, slow.step, slow.fired)
    assert list(fast.fused) == list(slow.fused)
    assert np.allclose(list(fast.fused.values()), list(slow.fused.values()), rtol=0, atol=1e-12)
    for a, b in zip(fast.observers, slow.observers):
        assert (a is None) == (b is None)
        if a is not None:
            assert list(a) == list(b)
            assert np.allclose(list(a.values()), list(b.values()), rtol=0, atol=1e-15)


@pytest.mark.parametrize("key", sorted(PIPELINES, key=str))
@settings(max_examples=60, deadline=None)
@given(obs=st.tuples(OBSERVER, OBSERVER), previous=st.sampled_from([None, "Cy"]))
def test_the_fast_single_frame_equals_the_traced_reference(key, obs, previous):
    p = PIPELINES[key]
    _same(p.decide(list(obs), previous=previous), p.decide(list(obs), previous=previous, trace=True))


def _frames(rows):
    return np.array([[o if o is not None else (np.nan,) * 3 for o in row] for row in rows])


@pytest.mark.parametrize("dwell", [1, 3])
@settings(max_examples=25, deadline=None)
@given(rows=st.lists(st.tuples(OBSERVER, OBSERVER), min_size=1, max_size=25))
def test_run_frames_equals_the_single_frame_sequence(dwell, rows):
    p = PIPELINES[("paper", None)]
    truths = _frames(rows)
    batch = p.run_frames(truths, dwell=dwell)
    seq = p.sequence(dwell)
    for i, row in enumerate(rows):
        d = seq.push(list(row))
        assert (batch.outcome[i], batch.decision[i], batch.step[i], batch.fired[i]) == (
            d.outcome, d.decision, d.step, d.fired)
        assert np.allclose(batch.fused[i], list(d.fused.values()), rtol=0, atol=1e-12)
        for j, m in enumerate(d.observers):
            if m is None:
                assert np.isnan(batch.observers[i, j]).all()
            else:
                assert np.allclose(batch.observers[i, j], list(m.values()), rtol=0, atol=1e-15)


def test_the_scenario_batch_equals_single_frames_and_bad_rows_are_named():
    p = Pipeline()
    truths = paper_observers(time_grid())
    batch = p.run_frames(truths)
    seq = p.sequence()
    assert [seq.push([tuple(map(float, o)) for o in row]).decision for row in truths] == batch.decision
    truths[7, 1] = (0.5, 1.5, 0.2)
    with pytest.raises(PipelineError, match="frame 8, observer 2"):
        p.run_frames(truths)


def test_the_baseline_decides_the_scenario_as_frozen_before_the_nets_were_generated():
    """The baseline is tied to frozen expected outputs, not to the live nets (issue 10, item
    3): the outcome and stage of every frame of the paper's scenario as ``simulate`` gave them
    on main before the shapes became data (tests/cli/golden/outcomes.json.gz)."""
    import gzip
    from pathlib import Path

    golden = Path(__file__).parent / "golden" / "outcomes.json.gz"
    with gzip.open(golden, "rt", encoding="utf-8") as f:
        frozen = json.load(f)["simulate/paper"]  # [t, outcome, decision, step] per frame
    rows = paper_observers(time_grid())
    assert len(rows) == len(frozen) == 1001
    for row, (_, outcome, _, step) in zip(rows, frozen):
        assert decide_baseline([tuple(map(float, o)) for o in row]) == (outcome, step)


@settings(max_examples=100, deadline=None)
@given(st.tuples(TRUTH, TRUTH, TRUTH), st.tuples(TRUTH, TRUTH, TRUTH))
def test_the_baselines_written_out_equations_equal_the_paper_rule(t1, t2):
    """The baseline's equations (9)-(21), eq. (10) fixed, are dsmt's ``paper`` rule."""
    from cli.bench_baseline import fuse_paper, neutrosophy as neutro_baseline
    from dsmt import Frame, combine, neutrosophy

    frame = Frame(("Sp", "Pa", "Cy"))
    ours = combine([neutrosophy(frame, t1), neutrosophy(frame, t2)], rule="paper").to_dict()
    theirs = fuse_paper(neutro_baseline(t1, 0.125, 0.5), neutro_baseline(t2, 0.125, 0.5))
    for element in set(ours) | set(theirs):
        assert theirs.get(element, 0.0) == pytest.approx(ours.get(element, 0.0), abs=1e-12)


def test_bench_runs_and_prints_the_json_keys(capsys, monkeypatch):
    monkeypatch.setattr(bench, "peak_memory", lambda frames, frame=None: {"seconds": 0.0, "peak_mib": 1.0})
    assert main(["bench", "--json", "--frames", "300", "--calls", "50"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("single_us_median", "single_us_p99", "batch_frames_per_s", "batch_peak_mib",
                "baseline_us_median", "single_over_baseline", "batch_over_baseline"):
        assert out[key] > 0
    assert bench.peak_memory is not None


def test_the_batch_child_reports_its_peak_memory():
    child = bench.__dict__["peak_memory"](200)
    assert child["peak_mib"] > 10 and child["seconds"] >= 0


def test_bench_scale_prints_the_sizes(capsys):
    assert main(["bench", "--scale", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [(r["n"], r["sources"]) for r in out["scale"]] == [(4, 10), (5, 10)]
    assert out["hyperpower_n5_seconds"] > 0
