"""The numba batch backend equals the numpy backend and the single-frame path (issue 5)."""
from __future__ import annotations

import numpy as np
import pytest

import petri
from cli.pipeline.fastpath import resolve_backend, run_batch
from cli.pipeline import Pipeline, PipelineError
from petri.batch import BatchMachine

pytest.importorskip("numba")

EDGES = np.array([0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625, 0.3, 0.75])
# one compile per rule (params, reliabilities and observer counts are runtime values)
PIPES = {
    "paper": Pipeline(),
    "classic": Pipeline(rule="classic"),
    "reliability": Pipeline(reliability=(0.9, 1.0, 0.6)),
    "params": Pipeline(params={"hold": 0.9, "t_A": 0.0}),
    "c_total": Pipeline(params={"c_total": 0.3, "c_pair": 0.45}),
}


def _bm(p):
    if p._batch is None:
        p._batch = BatchMachine(p.machine, p.net_params)
    return p._batch


def _truths(count, frames=600, seed=0):
    rng = np.random.default_rng(seed + count)
    t = rng.random((frames, count, 3))
    t[: frames // 3] = rng.choice(EDGES, size=(frames // 3, count, 3))
    t[frames // 3: frames // 2, :, 1] = t[frames // 3: frames // 2, :, 0]  # equal truths
    t[frames // 2: frames // 2 + 20] = 0.0
    t[-30:, 0] = np.nan  # a missing observer
    if count > 1:
        t[-10:, 1] = np.nan  # frames with no observer at all
    return t


def _both(p, t):
    num = run_batch(p._fast, _bm(p), t, backend="numba")
    ref = run_batch(p._fast, _bm(p), t, backend="numpy")
    assert num.backend == "numba" and ref.backend == "numpy"
    return num, ref


@pytest.mark.parametrize("name", sorted(PIPES))
@pytest.mark.parametrize("count", [1, 2, 3])
def test_numba_equals_numpy_and_the_single_frame_path(name, count):
    p = PIPES[name]
    t = _truths(count)
    num, ref = _both(p, t)
    assert np.array_equal(num.outcome, ref.outcome) and np.array_equal(num.path, ref.path)
    assert np.array_equal(num.observers, ref.observers, equal_nan=True)
    assert np.array_equal(num.fused, ref.fused)
    batch = p.run_frames(t)
    assert p._fast.last_backend == "numba"
    if p.reliability is not None and len(p.reliability) != count:
        return  # the single-frame path wants one reliability per observer
    for i in range(0, len(t), 7):
        d = p.decide([None if np.isnan(o).all() else tuple(map(float, o)) for o in t[i]])
        assert (batch.outcome[i], batch.step[i], batch.fired[i]) == (d.outcome, d.step, d.fired)
        assert np.allclose(batch.fused[i], list(d.fused.values()), rtol=0, atol=1e-12)


def test_the_paper_scenario_and_thresholds_exactly_met():
    from cli.bench import scenario_truths

    p = PIPES["paper"]
    t = scenario_truths(3003)
    num, ref = _both(p, t)
    assert np.array_equal(num.outcome, ref.outcome) and np.array_equal(num.path, ref.path)
    assert np.array_equal(num.fused, ref.fused)


@pytest.mark.parametrize("bad", [1.5, -0.1, np.inf])
def test_bad_truths_name_the_first_frame_and_observer_on_both_backends(bad):
    p = PIPES["paper"]
    t = _truths(2, frames=20000)
    t[15000, 0, 2] = bad
    t[12345, 1, 0] = np.nan  # a partial NaN row is bad too, and comes first
    t[12346, 0, 0] = bad
    messages = []
    for backend in ("numba", "numpy"):
        with pytest.raises(ValueError) as exc:
            run_batch(p._fast, _bm(p), t, backend=backend)
        messages.append(str(exc.value))
    assert messages[0] == messages[1]
    assert messages[0].startswith("frame 12346, observer 2: truths [")
    with pytest.raises(PipelineError, match="frame 12346, observer 2"):
        p.run_frames(t)


def test_the_backend_switch(monkeypatch):
    assert resolve_backend("numpy") == "numpy"
    monkeypatch.setenv("DSMT_GRASP_BACKEND", "numpy")
    p = PIPES["paper"]
    p.run_frames(_truths(2, frames=50))
    assert p._fast.last_backend == "numpy"
    monkeypatch.setenv("DSMT_GRASP_BACKEND", "fortran")
    with pytest.raises(ValueError, match="unknown batch backend"):
        resolve_backend()


def test_an_unknown_backend_in_the_environment_is_refused_when_a_pipeline_is_built(monkeypatch):
    monkeypatch.setenv("DSMT_GRASP_BACKEND", "bogus")
    for rule in ("paper", "pcr6"):
        with pytest.raises(PipelineError) as exc:
            Pipeline(rule=rule)
        assert str(exc.value) == ("unknown batch backend 'bogus' (from the environment variable "
                                  "DSMT_GRASP_BACKEND); expected one of: auto, numba, numpy")


CONFLICT = """\
net: clash
params: {lo: 0.05, hi: 0.5}
reads: {d: m(Sp)}
places: {start: {tokens: 1}, Sp: {outcome: Sp}, Pa: {outcome: Pa}}
transitions:
  - {id: big, in: [start], out: [Sp], guard: d > lo}
  - {id: small, in: [start], out: [Pa], guard: d < hi}
"""


def test_a_conflict_row_raises_the_interpreters_run_error(tmp_path):
    path = tmp_path / "clash.yaml"
    path.write_text(CONFLICT)
    p = Pipeline(net=path)
    t = np.array([[[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]]] * 3)  # m(Sp) = 0, 2/3: no conflict
    num, ref = _both(p, t)
    assert np.array_equal(num.outcome, ref.outcome) and np.array_equal(num.path, ref.path)
    t = np.concatenate([t, [[[0.6, 0.5, 0.5]]]])  # m(Sp) = 0.107: both enabled
    errors = []
    for backend in ("numba", "numpy"):
        with pytest.raises(petri.RunError) as exc:
            run_batch(p._fast, _bm(p), t, backend=backend)
        errors.append(str(exc.value))
    assert errors[0] == errors[1] and errors[0].startswith("row 6: conflict")
