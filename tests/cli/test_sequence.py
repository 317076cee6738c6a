"""Sequence semantics (SPEC section 5): hold keeps the decision, undecided first, dwell."""
from __future__ import annotations

import pytest
from hypothesis import given, strategies as st

from cli.pipeline import Pipeline
from cli.sequence import SequenceState, advance, check_dwell, decisions

outcomes = st.lists(st.sampled_from(["Sp", "Pa", "Cy", "hold"]), max_size=40)


def shape(outcome: str) -> bool:
    return outcome != "hold"


def test_undecided_before_the_first_shape_then_hold_keeps_it() -> None:
    assert decisions(["hold", "hold", "Cy", "hold", "Sp", "hold"], shape) == [None, None, "Cy", "Cy", "Sp", "Sp"]


def test_dwell_delays_a_new_shape_until_it_persists() -> None:
    got = decisions(["Cy", "Cy", "Cy", "Pa", "Pa", "Cy", "Pa", "Pa", "Pa"], shape, dwell=3)
    assert got == [None, None, "Cy", "Cy", "Cy", "Cy", "Cy", "Cy", "Pa"]


def test_a_hold_frame_breaks_a_run_of_equal_outcomes() -> None:
    assert decisions(["Sp", "hold", "Sp", "Sp"], shape, dwell=2) == [None, None, None, "Sp"]


def test_the_current_decision_breaks_a_candidates_run() -> None:
    assert decisions(["Sp", "Sp", "Pa", "Sp", "Pa", "Pa"], shape, dwell=2) == [None, "Sp", "Sp", "Sp", "Sp", "Pa"]


@given(outcomes)
def test_dwell_one_is_the_last_shape_outcome(sequence: list[str]) -> None:
    expected, last = [], None
    for o in sequence:
        last = o if o != "hold" else last
        expected.append(last)
    assert decisions(sequence, shape, dwell=1) == expected


@given(outcomes, st.integers(1, 5))
def test_a_decision_changes_only_to_a_shape_seen_dwell_times_in_a_row(sequence: list[str], dwell: int) -> None:
    got = decisions(sequence, shape, dwell=dwell)
    previous = None
    for i, d in enumerate(got):
        if d != previous:
            assert i + 1 >= dwell and sequence[i + 1 - dwell:i + 1] == [d] * dwell
        previous = d


@pytest.mark.parametrize("dwell", [0, -1, 1.5, True, "2"])
def test_dwell_must_be_a_whole_number_of_frames(dwell) -> None:
    with pytest.raises(ValueError, match="dwell"):
        check_dwell(dwell)


def test_state_is_a_value() -> None:
    state = advance(SequenceState(), "Pa", True, dwell=2)
    assert state == SequenceState(None, "Pa", 1)
    assert advance(state, "Pa", True, dwell=2) == SequenceState("Pa")


@pytest.fixture(scope="module")
def pipeline() -> Pipeline:
    return Pipeline()


SPHERE = [(0.9, 0.1, 0.2), (0.8, 0.2, 0.1)]
CYLINDER = [(0.1, 0.2, 0.9), (0.2, 0.1, 0.8)]
UNSURE = [(0.5, 0.5, 0.5), (0.5, 0.5, 0.5)]


def test_sequence_over_the_pipeline(pipeline: Pipeline) -> None:
    seq = pipeline.sequence(dwell=2)
    got = [seq.push(obs) for obs in (UNSURE, SPHERE, SPHERE, CYLINDER, UNSURE)]
    assert [d.outcome for d in got] == ["hold", "Sp", "Sp", "Cy", "hold"]
    assert [d.decision for d in got] == [None, None, "Sp", "Sp", "Sp"]
    assert got[-1].shape == "sphere" and got[1].shape is None and got[1].grasp is None


def test_reset_goes_back_to_undecided(pipeline: Pipeline) -> None:
    seq = pipeline.sequence()
    assert seq.push(SPHERE).decision == "Sp"
    seq.reset()
    assert seq.state == SequenceState() and seq.push(UNSURE).decision is None


def test_a_bad_frame_leaves_the_state_unchanged(pipeline: Pipeline) -> None:
    seq = pipeline.sequence(dwell=2)
    seq.push(CYLINDER)
    before = seq.state
    with pytest.raises(ValueError):
        seq.push([(2.0, 0.0, 0.0)])
    assert seq.state == before and seq.push(CYLINDER).decision == "Cy"


def test_push_masses_and_a_previous_start(pipeline: Pipeline) -> None:
    seq = pipeline.sequence(previous="Pa")
    assert seq.push_masses({"Sp|Pa|Cy": 1.0}).decision == "Pa"
    assert seq.push_masses({"Cy": 1.0}).decision == "Cy"


# -- the column form (SPEC section 12) equals the definition frame by frame -------------------
import numpy as np  # noqa: E402

from cli.sequence import advance_codes, forward_fill  # noqa: E402

_LABELS = ["hold", "Sp", "Pa", "Cy"]


def _by_advance(codes, dwell, restarts, start):
    state, out = start, []
    for code, restart in zip(codes, restarts):
        if restart:
            state = SequenceState()
        state = advance(state, code, code != 0, dwell)
        out.append(state.decision or 0)
    return out, state


@given(st.lists(st.tuples(st.integers(0, 3), st.booleans()), max_size=60), st.integers(1, 4),
       st.lists(st.integers(1, 20), min_size=1, max_size=8))
def test_advance_codes_in_blocks_equals_advance_frame_by_frame(frames, dwell, cuts) -> None:
    codes = [c for c, _ in frames]
    restarts = [r and i % 3 == 0 for i, (_, r) in enumerate(frames)]
    expected, end = _by_advance(codes, dwell, restarts, SequenceState())
    got, state, at = [], SequenceState(), 0
    for size in cuts * 10:  # the blocks of a long log, the state carried between them
        if at >= len(codes):
            break
        part, state = advance_codes(np.array(codes[at:at + size]), dwell, state,
                                    np.array(restarts[at:at + size], bool))
        got += part.tolist()
        at += size
    assert got == expected
    assert state == (end if codes else SequenceState())


@given(outcomes, st.integers(1, 4), st.sampled_from([None, "Pa"]))
def test_forward_fill_equals_decisions(sequence, dwell, start) -> None:
    codes = np.array([_LABELS.index(o) for o in sequence], dtype=int)
    got = forward_fill(codes, np.array([False, True, True, True]), _LABELS, dwell, start)
    assert list(got) == decisions(sequence, shape, dwell, SequenceState(start))
