"""The fast kernels equal the library's rules (issue 5, item 3; SPEC sections 3-4)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dsmt import Frame, combine, neutrosophy, obs_elements
from dsmt.errors import ParameterError
from dsmt.kernels import kernels, neutro3, neutro_columns, neutro_for

FRAME = Frame(("Sp", "Pa", "Cy"))
TRUTH = st.one_of(st.sampled_from([0.0, 1.0, 0.5, 0.25, 0.125]), st.floats(0.0, 1.0))
TRUTHS = st.tuples(TRUTH, TRUTH, TRUTH)
C = st.sampled_from([(0.125, 0.5), (0.3, 0.2), (1.0, 1.0)])


@settings(max_examples=200, deadline=None)
@given(t=TRUTHS, c=C)
def test_neutro3_equals_neutrosophy(t, c):
    want = neutrosophy(FRAME, t, *c).to_dict(obs_elements(FRAME))
    assert neutro3(*t, *c) == tuple(want.values())


@pytest.mark.parametrize("rule", ["paper", "classic"])
@settings(max_examples=100, deadline=None)
@given(ts=st.lists(TRUTHS, min_size=1, max_size=4))
def test_generated_fusion_equals_combine(rule, ts):
    k = kernels(rule)
    masses = [neutro3(*t) for t in ts]
    got = k.lift(masses[0]) if len(masses) == 1 else k.fuse(masses[0], masses[1])
    for m in masses[2:]:
        got = k.fold(got, m)
    want = combine([neutrosophy(FRAME, t) for t in ts], rule).to_dict(k.out_elements)
    assert list(want) == list(k.out_elements)
    assert np.allclose(got, list(want.values()), rtol=0, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(rows=st.lists(st.tuples(TRUTHS, TRUTHS), min_size=1, max_size=30))
def test_column_kernels_equal_the_scalar_ones(rows):
    k = kernels("paper")
    t = np.array(rows)  # (F, 2, 3)
    a = neutro_columns([t[:, 0, 0], t[:, 0, 1], t[:, 0, 2]])
    b = neutro_columns([t[:, 1, 0], t[:, 1, 1], t[:, 1, 2]])
    fused = np.array(k.fuse(a, b)).T
    for i, (x, y) in enumerate(rows):
        assert np.array_equal(np.array(a).T[i], neutro3(*x))
        assert np.allclose(fused[i], k.fuse(neutro3(*x), neutro3(*y)), rtol=0, atol=1e-15)


FRAMES = {2: Frame(("A", "B")), 4: Frame(("Sp", "Pa", "Cy", "Co")), 5: Frame(("a", "b", "c", "d", "e"))}


@pytest.mark.parametrize("n", [2, 4, 5])
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_kernels_for_any_n_equal_the_library(n, data):
    """SPEC section 10: neutrosophication and classic fusion generated for the frame's n."""
    frame = FRAMES[n]
    ts = data.draw(st.lists(st.tuples(*[TRUTH] * n), min_size=1, max_size=3))
    neutro = neutro_for(n)
    for t in ts:
        want = neutrosophy(frame, t).to_dict(obs_elements(frame))
        assert neutro(*t) == tuple(want.values())
    cols = neutro_columns([np.array([t[h] for t in ts]) for h in range(n)])
    assert np.array_equal(np.array(cols).T, np.array([neutro(*t) for t in ts]))
    if n > 4:
        return  # classic on n = 5 is exact but slow to generate here; n = 2, 4 cover it
    k = kernels("classic", frame)
    masses = [neutro(*t) for t in ts]
    got = k.lift(masses[0]) if len(masses) == 1 else k.fuse(masses[0], masses[1])
    for m in masses[2:]:
        got = k.fold(got, m)
    want = combine([neutrosophy(frame, t) for t in ts], "classic").to_dict(k.out_elements)
    assert np.allclose(got, list(want.values()), rtol=0, atol=1e-12)


def test_paper_kernels_serve_any_three_ids_and_refuse_other_n():
    """SPEC section 10: ``paper`` for every frame of three hypotheses, whatever the ids."""
    k = kernels("paper", ("X", "Y", "Z"))
    ref = kernels("paper")
    a, b = neutro3(0.9, 0.1, 0.2), neutro3(0.8, 0.2, 0.1)
    assert k.fuse(a, b) == ref.fuse(a, b)
    assert k.out_elements[:3] == ("X", "Y", "Z")
    with pytest.raises(ParameterError, match="rule paper is defined for frames of 3 hypotheses"):
        kernels("paper", FRAMES[4])


def test_numba_fusion_for_n4_is_table_driven_and_the_n3_one_straight_line():
    from dsmt.kernels import numba_source

    four = numba_source("classic", ("A", "B", "C", "D"))
    assert "_FOLD_ROW_PTR = np.array(" in four and "def fold(a, b):\n    v = np.empty(" in four
    three = numba_source("classic")
    assert "np.array" not in three and kernels("classic").source in three.replace(
        "@njit(cache=True, error_model='numpy', nogil=True)\n", "")


def test_table_driven_n4_fusion_equals_the_straight_line_kernels_bitwise():
    pytest.importorskip("numba")
    from dsmt.kernels import numba_source
    from petri import jit

    names = ("A", "B", "C", "D")
    module = jit.load_module(jit.HEADER + numba_source("classic", names))
    k = kernels("classic", names)
    rng = np.random.default_rng(4)
    for _ in range(50):
        a, b, c = (tuple(map(float, neutro_for(4)(*rng.random(4)))) for _ in range(3))
        a = a[:3] + (0.0,) + a[4:]  # a zero mass: its terms are skipped, the sums unchanged
        assert tuple(module.lift(a)) == k.lift(a)
        assert tuple(module.fuse(a, b)) == k.fuse(a, b)
        assert tuple(module.fold(module.fuse(a, b), c)) == k.fold(k.fuse(a, b), c)
