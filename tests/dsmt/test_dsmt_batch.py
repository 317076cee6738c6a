"""dsmt.batch: the numpy kernels agree with the scalar library (SPEC section 4)."""
import numpy as np
import pytest

from dsmt import (DEFAULT_FRAME as F, OBS_ELEMENTS, Frame, ParameterError, batch_elements,
                  combine, combine_batch, neutrosophy, neutrosophy_batch, obs_elements)


def test_orders_are_exposed():
    assert OBS_ELEMENTS == ("Sp", "Pa", "Cy", "Sp|Pa", "Sp|Cy", "Pa|Cy", "Sp|Pa|Cy")
    assert len(batch_elements("paper")) == 15 and len(batch_elements("classic")) == 18


def test_scenario_frames_match_scalar():
    # the paper's scenario (SPEC section 2) on 101 frames
    t = np.round(np.arange(0, 101) * 0.1, 9)
    obs1 = 0.5 + 0.5 * np.stack([np.sin(t), np.sin(3 * t), np.sin(2 * t)], axis=1)
    obs2 = 0.5 + 0.5 * np.stack([np.sin(4 * t), np.sin(6 * t), np.sin(5 * t)], axis=1)
    truths = np.stack([obs1, obs2], axis=1)
    fused = combine_batch(neutrosophy_batch(truths), "paper")
    out = batch_elements("paper")
    for i in (0, 7, 41, 100):
        scalar = combine([neutrosophy(F, obs1[i].tolist()), neutrosophy(F, obs2[i].tolist())])
        assert fused[i] == pytest.approx([scalar[e] for e in out], abs=1e-13)


def test_missing_observers_are_vacuous():
    truths = np.array([[[0.9, 0.1, 0.2], [np.nan, np.nan, np.nan]],
                       [[np.nan] * 3, [np.nan] * 3]])
    fused = combine_batch(neutrosophy_batch(truths), "classic")
    single = combine([neutrosophy(F, (0.9, 0.1, 0.2))], "classic")
    out = batch_elements("classic")
    assert fused[0] == pytest.approx([single[e] for e in out])
    assert fused[1].tolist() == [1.0 if str(e) == "Sp|Pa|Cy" else 0.0 for e in out]


def test_a_row_with_one_nan_is_an_error_as_on_every_path():
    """A row of NaN is a missing observer; one NaN among truths is a bad row (SPEC section 2),
    the same rule as the pipeline's single, numpy and numba paths (issue 10, item 6)."""
    from dsmt.errors import ParameterError

    with pytest.raises(ParameterError, match="frame 2, observer 1: truths"):
        neutrosophy_batch(np.array([[[0.9, 0.1, 0.2]], [[np.nan, 0.5, 0.5]]]))


def test_other_frame_sizes():
    f = Frame(("a", "b", "c", "d"))
    rng = np.random.default_rng(7)
    truths = rng.random((5, 3, 4))
    masses = neutrosophy_batch(truths)
    assert masses.shape == (5, 3, len(obs_elements(f)))
    fused = combine_batch(masses, "classic", frame=f)
    out = batch_elements("classic", f)
    for i in range(5):
        scalar = combine([neutrosophy(f, truths[i, o].tolist()) for o in range(3)], "classic")
        assert fused[i] == pytest.approx([scalar[e] for e in out], abs=1e-13)


def test_bad_arrays_are_refused():
    with pytest.raises(ParameterError, match="shape"):
        neutrosophy_batch(np.zeros((3, 3)))
    with pytest.raises(ParameterError, match=r"\[0, 1\]"):
        neutrosophy_batch(np.full((1, 1, 3), 1.5))
    with pytest.raises(ParameterError, match="supports rules 'paper' and 'classic'"):
        combine_batch(np.zeros((1, 2, 7)), "pcr5")
    with pytest.raises(ParameterError, match="Sp, Pa, Cy"):
        combine_batch(np.zeros((1, 2, 5)))
