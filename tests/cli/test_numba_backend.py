"""The numba batch backend equals the compiled (numpy) one and the single-frame path (issue 5);
the backend is a keyword of :class:`Pipeline` (issue 10, item 6)."""
from __future__ import annotations

import numpy as np
import pytest

import petri
from cli.pipeline import BACKENDS, Pipeline, PipelineError

pytest.importorskip("numba")

EDGES = np.array([0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625, 0.3, 0.75])
# one compile per rule (params, reliabilities and observer counts are runtime values)
KWARGS = {
    "paper": {},
    "classic": {"rule": "classic"},
    "reliability": {"reliability": (0.9, 1.0, 0.6)},
    "params": {"params": {"hold": 0.9, "t_A": 0.0}},
    "c_total": {"params": {"c_total": 0.3, "c_pair": 0.45}},
}
PIPES = {name: Pipeline(**kw, backend="numba") for name, kw in KWARGS.items()}
COMPILED = {name: Pipeline(**kw, backend="compiled") for name, kw in KWARGS.items()}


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


def _both(name_or_pair, t):
    p, q = PIPES[name_or_pair], COMPILED[name_or_pair]
    num, ref = p.run_frames(t), q.run_frames(t)
    assert p.last_backend == "numba" and q.last_backend == "numpy"
    return num, ref


def _same(num, ref):
    assert list(num.outcome) == list(ref.outcome) and list(num.fired) == list(ref.fired)
    assert list(num.step) == list(ref.step)


@pytest.mark.parametrize("name", sorted(PIPES))
@pytest.mark.parametrize("count", [1, 2, 3])
def test_numba_equals_numpy_and_the_single_frame_path(name, count):
    p = PIPES[name]
    t = _truths(count)
    num, ref = _both(name, t)
    _same(num, ref)
    assert np.array_equal(num.observers, ref.observers, equal_nan=True)
    assert np.array_equal(num.fused, ref.fused)
    batch = num
    if p.reliability is not None and len(p.reliability) != count:
        return  # the single-frame path wants one reliability per observer
    for i in range(0, len(t), 7):
        d = p.decide([None if np.isnan(o).all() else tuple(map(float, o)) for o in t[i]])
        assert (batch.outcome[i], batch.step[i], batch.fired[i]) == (d.outcome, d.step, d.fired)
        assert np.allclose(batch.fused[i], list(d.fused.values()), rtol=0, atol=1e-12)


def test_the_paper_scenario_and_thresholds_exactly_met():
    from cli.bench import scenario_truths

    t = scenario_truths(3003)
    num, ref = _both("paper", t)
    _same(num, ref)
    assert np.array_equal(num.fused, ref.fused)


@pytest.mark.parametrize("bad", [1.5, -0.1, np.inf])
def test_bad_truths_name_the_first_frame_and_observer_on_both_backends(bad):
    t = _truths(2, frames=20000)
    t[15000, 0, 2] = bad
    t[12345, 1, 0] = np.nan  # a partial NaN row is bad too, and comes first
    t[12346, 0, 0] = bad
    messages = []
    for p in (PIPES["paper"], COMPILED["paper"], Pipeline(backend="interpreter")):
        with pytest.raises(PipelineError) as exc:
            p.run_frames(t)
        messages.append(str(exc.value))
    assert messages[0] == messages[1] == messages[2]
    assert messages[0].startswith("frame 12346, observer 2: truths [")


def test_the_backend_is_a_keyword_and_every_backend_decides_alike():
    t = _truths(2, frames=300)
    runs = {b: Pipeline(backend=b).run_frames(t) for b in BACKENDS}
    for b in BACKENDS:
        _same(runs[b], runs["interpreter"])
        assert np.allclose(runs[b].fused, runs["interpreter"].fused, rtol=0, atol=1e-12)


def test_an_unknown_backend_or_one_without_kernels_is_refused_when_a_pipeline_is_built():
    with pytest.raises(PipelineError, match="unknown backend 'bogus'; expected one of: auto, "
                                            "interpreter, compiled, numba"):
        Pipeline(backend="bogus")
    with pytest.raises(PipelineError, match="backend numba has kernels for the rules paper, "
                                            "classic only; got rule pcr6"):
        Pipeline(rule="pcr6", backend="numba")
    assert Pipeline(rule="pcr6").run_frames(_truths(2, frames=5)).fused.shape == (5, 7)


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
    pipes = [Pipeline(net=path, backend=b) for b in ("numba", "compiled")]
    t = np.array([[[0.0, 0.0, 0.0]], [[1.0, 0.0, 0.0]]] * 3)  # m(Sp) = 0, 2/3: no conflict
    _same(pipes[0].run_frames(t), pipes[1].run_frames(t))
    t = np.concatenate([t, [[[0.6, 0.5, 0.5]]]])  # m(Sp) = 0.107: both enabled
    errors = []
    for p in pipes:
        with pytest.raises(petri.RunError) as exc:
            p.run_frames(t)
        errors.append(str(exc.value))
    assert errors[0] == errors[1] and errors[0].startswith("row 6: conflict")


@pytest.fixture(scope="module")
def four_shapes():
    """The bench's four-hypothesis cascade (classic) on both batch backends."""
    from cli.bench import four_shape_pipeline

    return four_shape_pipeline("numba"), four_shape_pipeline("compiled")


@pytest.mark.parametrize("count", [1, 2, 3])
def test_for_n4_numba_equals_numpy_to_the_last_bit(four_shapes, count):
    # the numba fusion of n = 4 (straight-line fuse, table-driven fold) adds the same terms in
    # the same order as the numpy path's straight-line kernels: exact equality, not a tolerance
    num, ref = four_shapes
    rng = np.random.default_rng(40 + count)
    t = rng.random((2000, count, 4))
    t[:400] = rng.choice(EDGES, size=(400, count, 4))
    t[400:600, :, 2] = t[400:600, :, 0]  # equal truths
    t[-30:, 0] = np.nan  # a missing observer
    a, b = num.run_frames(t), ref.run_frames(t)
    assert num.last_backend == "numba" and ref.last_backend == "numpy"
    _same(a, b)
    assert np.array_equal(a.observers, b.observers, equal_nan=True)
    assert np.array_equal(a.fused, b.fused)
    assert len(set(a.outcome)) > 1  # the frames reach more than one outcome


def test_auto_takes_numba_for_n4(four_shapes):
    from cli.bench import four_shape_pipeline
    from cli.pipeline.scenario import scenario_observers

    p = four_shape_pipeline()
    truths = scenario_observers(np.linspace(0.0, 10.0, 300), 4)  # past SINGLE_WARMUP
    batch = p.run_frames(truths)
    assert p.last_backend == "numba"
    assert p._fast.numba.with_net  # the net runs inside the numba loop (argmax helpers)
    single = [p.decide([tuple(map(float, o)) for o in row]) for row in truths]
    assert p._frame_kernels.get(2) is not None  # the single path compiled its kernel too
    assert [d.outcome for d in single] == list(batch.outcome)
    assert [d.fired for d in single] == list(batch.fired)
