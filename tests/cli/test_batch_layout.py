"""The batch path's mass arrays (issue 10, speed of n = 4): the fused masses come column-major
and the numba loop stores, for each observer count, only the outputs that count can make
non-zero; every other column is exactly +0.0, and the values equal the numpy backend's and
the single-frame path's for every frame, observer count and reuse of the arrays."""
from __future__ import annotations

import numpy as np
import pytest

from cli.pipeline import Pipeline
from cli.pipeline.fastpath import Recycled, written

pytest.importorskip("numba")

FOUR = "docs/examples/four-shapes/frame.yaml"
EDGES = np.array([0.0, 1.0, 0.5, 0.25, 0.125, 0.375, 0.625, 0.3, 0.75])
FRAMES = {3: None, 4: FOUR}
# one numba compile per frame: counts and reliabilities are runtime values
NUMBA = {n: Pipeline(frame=f, rule="classic", backend="numba") for n, f in FRAMES.items()}
NUMPY = {n: Pipeline(frame=f, rule="classic", backend="compiled") for n, f in FRAMES.items()}


def _truths(n: int, count: int, frames: int = 500, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed + 10 * n + count)
    t = rng.random((frames, count, n))
    t[: frames // 4] = rng.choice(EDGES, size=(frames // 4, count, n))  # ties, edges
    t[-25:, 0] = np.nan  # a missing observer
    if count > 1:
        t[-8:, 1] = np.nan  # frames with no observer at all
    return t


@pytest.mark.parametrize("n", sorted(FRAMES))
@pytest.mark.parametrize("count", [1, 2, 3, 7])
def test_numba_masses_equal_numpy_and_the_single_path(n, count):
    t = _truths(n, count)
    num, ref = NUMBA[n].run_frames(t), NUMPY[n].run_frames(t)
    assert NUMBA[n].last_backend == "numba" and NUMPY[n].last_backend == "numpy"
    assert num.fused.shape == ref.fused.shape == (len(t), len(NUMBA[n].fused_elements))
    assert num.fused.dtype == np.float64 and num.fused.flags.f_contiguous
    assert np.array_equal(num.fused, ref.fused)
    assert np.array_equal(num.observers, ref.observers, equal_nan=True)
    assert list(num.outcome) == list(ref.outcome)
    single = NUMPY[n]
    for i in (0, 3, len(t) // 2, len(t) - 20, len(t) - 1):
        observers = [None if np.isnan(row[0]) else tuple(row) for row in t[i]]
        d = single.decide(observers)
        assert [d.fused[e] for e in single.fused_elements] == num.fused[i].tolist()


@pytest.mark.parametrize("n", sorted(FRAMES))
@pytest.mark.parametrize("count", [1, 2, 3])
def test_the_columns_left_unwritten_are_positive_zeros(n, count):
    p = NUMBA[n]
    fused = p.run_frames(_truths(n, count)).fused
    stored = written(p._fast.kernels.supports, count)
    rest = np.setdiff1d(np.arange(fused.shape[1]), stored)
    assert len(rest) or (n, count) == (3, 3)  # n = 3: three observers reach all 18
    assert not fused[:, rest].any() and not np.signbit(fused[:, rest]).any()


def test_four_shapes_two_observers_store_44_of_166_columns():
    k = NUMBA[4]._fast.kernels
    assert len(k.out_elements) == 166 and len(written(k.supports, 2)) == 44
    assert len(written(k.supports, 9)) == 113


@pytest.mark.parametrize("n", sorted(FRAMES))
def test_a_reused_array_shows_nothing_a_caller_wrote_into_it(n):
    p, t = NUMBA[n], _truths(n, 2, frames=3000)
    expected = NUMPY[n].run_frames(t).fused
    first = p.run_frames(t)
    address = first.fused.__array_interface__["data"][0]
    first.fused[:] = 7.0  # every column, the unwritten ones too
    first.observers[:] = 7.0
    del first
    again = p.run_frames(t)
    if Recycled.ZERO_PAGES:  # the pool handed the same memory out again
        assert again.fused.__array_interface__["data"][0] == address
    assert np.array_equal(again.fused, expected)


def test_a_result_still_held_is_not_reused():
    p, t = NUMBA[4], _truths(4, 2)
    held = p.run_frames(t)
    view = held.fused[:, :3]  # a view keeps its base alive
    before = held.fused.copy()
    del held
    p.run_frames(t[::-1].copy())
    assert np.array_equal(view, before[:, :3])


def test_the_pool_rezeroes_every_unwritten_run_of_columns():
    pool = Recycled()
    for frames in (3, 700, 5000):  # inside one page, across pages
        a = pool.columns(frames, 6, (1, 4))
        a[:] = 1.5
        del a
        b = pool.columns(frames, 6, (1, 4))
        assert b.flags.f_contiguous and b.shape == (frames, 6)
        assert not b[:, [0, 2, 3, 5]].any()
        del b
