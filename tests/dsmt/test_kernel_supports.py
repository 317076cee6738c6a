"""The supports of the generated kernels (issue 10, speed of n = 4): the outputs that the
fusion of k observers can make non-zero, derived from the product tables; every other
output of ``lift``, ``fuse`` and ``fold`` is exactly +0.0 for any valid truths."""
from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dsmt import Frame, combine, neutrosophy
from dsmt.kernels import kernels, neutro_for

TRUTH = st.one_of(st.sampled_from([0.0, 1.0, 0.5, 0.25, 0.125]), st.floats(0.0, 1.0))
FRAMES = {3: ("Sp", "Pa", "Cy"), 4: ("Sp", "Pa", "Cy", "Co")}
CASES = [("classic", 3), ("paper", 3), ("classic", 4)]


@pytest.mark.parametrize("rule, n", CASES)
def test_each_support_holds_the_one_before_and_ends_at_a_fixed_point(rule, n):
    k = kernels(rule, FRAMES[n])
    levels = [set(s) for s in k.supports]
    assert all(a <= b for a, b in zip(levels, levels[1:]))
    assert len(levels[0]) == len(k.obs_elements)  # one observer: its own elements
    assert k.support(len(levels) + 5) == k.supports[-1]
    assert k.support(1) == k.supports[0]


def test_the_supports_of_the_four_shape_frame():
    k = kernels("classic", FRAMES[4])
    assert [len(s) for s in k.supports] == [11, 44, 86, 106, 112, 113]
    assert len(k.out_elements) == 166


@pytest.mark.parametrize("rule, n", CASES)
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_outputs_outside_the_support_are_positive_zeros(rule, n, data):
    k = kernels(rule, FRAMES[n])
    neutro = neutro_for(n)
    count = data.draw(st.integers(1, 4))
    truths = [data.draw(st.tuples(*[TRUTH] * n)) for _ in range(count)]
    masses = [neutro(*t) for t in truths]
    fused = k.lift(masses[0]) if count == 1 else k.fuse(masses[0], masses[1])
    for m in masses[2:]:
        fused = k.fold(fused, m)
    inside = set(k.support(count))
    for e, x in enumerate(fused):
        if e not in inside:
            assert x == 0.0 and math.copysign(1.0, x) == 1.0
    if rule == "classic":  # and the support holds every mass the library's rule gives
        frame = Frame(FRAMES[n])
        want = combine([neutrosophy(frame, t) for t in truths], rule).to_dict(k.out_elements)
        assert all(e in inside for e, x in enumerate(want.values()) if x != 0.0)
