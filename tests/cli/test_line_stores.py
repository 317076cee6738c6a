"""The batch loop writes its masses eight frames at a time as whole cache lines
(:mod:`cli.pipeline.nontemporal`, issue 10): the values are the numpy backend's to the bit at
every edge (a chunk or a frame count that is not a multiple of eight, columns that do not
start on a cache line), and the line store itself copies its eight numbers exactly."""
from __future__ import annotations

import mmap

import numpy as np
import pytest

from cli.pipeline import Pipeline
from cli.pipeline.fastpath import Recycled, run_batch

pytest.importorskip("numba")

FOUR = "docs/examples/four-shapes/frame.yaml"
PIPES = {n: Pipeline(frame=f, rule="classic", backend="numba") for n, f in ((3, None), (4, FOUR))}


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.int64)  # NaN, -0.0 and +0.0 told apart


def test_a_line_store_copies_eight_numbers_to_the_bit_and_nothing_else():
    from numba import njit

    from cli.pipeline.nontemporal import LINE, line_store, store_fence

    @njit
    def copy(dst, at, src):
        line_store(dst.ctypes.data + at * 8, src.ctypes.data)
        store_fence()

    page = mmap.mmap(-1, mmap.PAGESIZE)  # page-aligned, so line-aligned
    dst = np.ndarray((mmap.PAGESIZE // 8,), np.float64, buffer=page)
    dst[:] = 7.0
    src = np.array([-0.0, 0.0, np.nan, 1e-310, -np.inf, 0.1, 1.0 / 3.0, 2.5])
    copy(dst, LINE // 8, src)
    assert np.array_equal(_bits(dst[8:16]), _bits(src))
    assert (dst[:8] == 7.0).all() and (dst[16:] == 7.0).all()


@pytest.mark.parametrize("n", sorted(PIPES))
@pytest.mark.parametrize("frames, chunk", [(331, 8192), (331, 13), (96, 8), (100, 24),
                                           (1, 8192)])
def test_the_line_edges_store_what_the_numpy_backend_computes(n, frames, chunk):
    # 331 frames: each fused column starts 331 * 8 bytes after the last, on a cache line
    # only every eighth time; chunk 13: groups that straddle lines; 8 and 24: groups
    # shorter than fastpath.GROUP
    p = PIPES[n]
    rng = np.random.default_rng(frames + chunk + n)
    t = rng.random((frames, 2, n))
    t[::7, 0] = np.nan  # missing observers inside the groups
    p.run_frames(t[:2])  # build the program and the batch machine
    a, b = (run_batch(p._fast, p._batch, t, backend=backend, chunk=chunk)
            for backend in ("numba", "numpy"))
    assert np.array_equal(_bits(a.fused), _bits(b.fused))
    assert np.array_equal(_bits(a.observers), _bits(b.observers))
    assert list(a.outcome) == list(b.outcome)


def test_the_pool_hands_out_arrays_that_start_on_a_cache_line():
    pool = Recycled()
    for shape in ((3,), (5, 2, 11), (100_000, 2, 7)):
        a = pool.empty(shape, np.float64)
        assert a.shape == shape and a.__array_interface__["data"][0] % 64 == 0
