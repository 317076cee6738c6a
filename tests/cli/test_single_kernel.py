"""The compiled single-frame kernel (issue 12, item 3): ``Pipeline.decide`` on numba's
``decide_one`` gives exactly the decisions of the Python fast path (``backend="compiled"``),
masses included, and hands anything unusual to that path."""
from __future__ import annotations

import json

import numpy as np
import pytest

from cli.pipeline import Pipeline, PipelineError
from cli.pipeline.fastpath import FrameKernel, MassView
from cli.pipeline.pipeline import SINGLE_WARMUP

pytest.importorskip("numba")

EDGES = [0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625, 0.3, 0.75]
KWARGS = {
    "paper": {},
    "classic": {"rule": "classic"},
    "reliability": {"reliability": (0.9, 1.0, 0.6)},
    "params": {"params": {"hold": 0.9, "t_A": 0.0}},
}


def _frames(count, frames=300, seed=0):
    rng = np.random.default_rng(seed + count)
    t = rng.random((frames, count, 3))
    t[: frames // 3] = rng.choice(EDGES, size=(frames // 3, count, 3))
    t[frames // 3: frames // 2, :, 1] = t[frames // 3: frames // 2, :, 0]  # equal truths
    out = [[tuple(map(float, o)) for o in row] for row in t]
    for row in out[-20:]:
        row[0] = None  # a missing observer
    if count > 1:
        for row in out[-5:]:
            row[1] = None  # no observer at all
    return out


@pytest.mark.parametrize("name", list(KWARGS))
@pytest.mark.parametrize("count", [1, 2, 3])
def test_kernel_decisions_equal_the_python_fast_path(name, count):
    kw = dict(KWARGS[name])
    if "reliability" in kw:
        kw["reliability"] = kw["reliability"][:count]  # one per observer
    kernel, python = Pipeline(**kw, backend="numba"), Pipeline(**kw, backend="compiled")
    for observers in _frames(count):
        got, want = kernel.decide(observers), python.decide(observers)
        assert got == want
        assert repr(got) == repr(want) and got.to_json() == want.to_json()
    assert isinstance(kernel._frame_kernels[count], FrameKernel)
    assert python._frame_kernels.get(count) is None


def test_previous_decision_carries_over_a_hold():
    kernel, python = Pipeline(backend="numba"), Pipeline(backend="compiled")
    unsure = [(0.5, 0.5, 0.5), (0.5, 0.5, 0.5)]
    assert kernel.decide(unsure, previous="Cy") == python.decide(unsure, previous="Cy")
    assert kernel.decide(unsure, previous="Cy").decision == "Cy"


def test_auto_takes_the_kernel_after_its_warm_up():
    auto, python = Pipeline(), Pipeline(backend="compiled")
    frames = _frames(2, frames=SINGLE_WARMUP + 20)
    for i, observers in enumerate(frames):
        assert auto.decide(observers) == python.decide(observers)
        if i < SINGLE_WARMUP - 2:
            assert 2 not in auto._frame_kernels
    assert isinstance(auto._frame_kernels[2], FrameKernel)


@pytest.mark.parametrize("bad", [
    [(0.2, 1.5, 0.1), (0.1, 0.2, 0.3)],       # out of [0, 1]
    [(0.2, float("nan"), 0.1), None],         # NaN inside a truth
    [(float("nan"),) * 3, (0.1, 0.2, 0.3)],   # all NaN is not "missing" on this path
    [(0.2, 0.1), (0.1, 0.2, 0.3)],            # too short
    [(True, 0.1, 0.2), (0.1, 0.2, 0.3)],      # not a number
])
def test_bad_truths_raise_as_on_the_python_path(bad):
    kernel, python = Pipeline(backend="numba"), Pipeline(backend="compiled")
    kernel.decide([(0.1, 0.2, 0.3), (0.3, 0.2, 0.1)])  # the kernel is built
    with pytest.raises(PipelineError) as want:
        python.decide(bad)
    with pytest.raises(PipelineError) as got:
        kernel.decide(bad)
    assert str(got.value) == str(want.value)


def test_other_inputs_take_the_checked_path():
    kernel, python = Pipeline(backend="numba"), Pipeline(backend="compiled")
    by_id = [{"Sp": 0.9, "Pa": 0.1, "Cy": 0.2}, [0.8, 0.2, 0.1]]
    ints = [(1, 0, 0), (0.8, 0.2, 0.1)]
    for observers in (by_id, ints, tuple(by_id)):
        assert kernel.decide(observers) == python.decide(observers)


def test_masses_read_like_dicts():
    d = Pipeline(backend="numba").decide([(0.9, 0.1, 0.2), (0.8, 0.2, 0.1)])
    assert isinstance(d.fused, MassView)
    assert dict(d.fused) == d.fused and list(d.fused) == list(Pipeline().fused_elements)
    assert abs(sum(d.fused.values()) - 1.0) < 1e-12
    assert json.loads(json.dumps(d.to_json()))["fused"] == dict(d.fused)
    assert all(set(o) == set(Pipeline().observer_elements) for o in d.observers)


def test_run_frames_decisions_are_the_sequence_semantics():
    p = Pipeline()
    frames = _frames(2, frames=200)
    truths = np.array([[o if o is not None else (np.nan,) * 3 for o in row] for row in frames])
    results = p.run_frames(truths)
    seq = p.sequence()
    assert list(results.decision) == [seq.push(row).decision for row in frames]
    assert len(results.decision) == 200 and results.decision.codes.shape == (200,)


def test_decisions_pickle_with_their_masses():
    import pickle

    for backend in ("numba", "compiled"):
        d = Pipeline(backend=backend).decide([(0.9, 0.1, 0.2), None, (0.8, 0.2, 0.1)])
        back = pickle.loads(pickle.dumps(d))
        assert back == d and back.fused == d.fused and back.observers == d.observers
