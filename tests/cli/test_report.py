"""The landmarks of SPEC section 5, found in a timeline, and report.md that lists them."""
from __future__ import annotations

import pytest

from cli.report.landmarks import landmarks
from cli.report.timeline import Timeline


def paper_like_timeline(**changes) -> Timeline:
    """A 0-10 s timeline shaped as SPEC section 5 describes; ``changes`` maps a time in
    hundredths of a second to (outcome, decision) to break one landmark."""
    t, outcome, decision, step = [], [], [], []
    for i in range(1001):
        ti = round(i * 0.01, 9)
        if i < 7:
            o, d = "hold", None
        elif 432 <= i <= 493:
            o, d = "Pa", "Pa"
        elif 494 <= i <= 518:
            o, d = "Sp", "Sp"
        elif i in (314, 942):
            o, d = "hold", "Cy"
        elif i == 628:
            o, d = "hold", "Sp"
        else:
            o, d = "Cy", "Cy"
        o, d = changes.get(f"t{i}", (o, d))
        t.append(ti), outcome.append(o), decision.append(d)
        step.append("gate" if o == "hold" else "sub_p1")
    return Timeline(tuple(t), tuple(outcome), tuple(decision), tuple(step))


def by_name(marks):
    return {m.name: m for m in marks}


def test_every_landmark_holds_in_a_timeline_shaped_like_the_papers():
    marks = landmarks(paper_like_timeline())
    assert [m.name for m in marks] == [
        "undecided for 0.00-0.06 s", "first decision at 0.07 s",
        "gate holds at 3.14 s, decision stays cylinder",
        "gate holds at 6.28 s, decision stays sphere",
        "gate holds at 9.42 s, decision stays cylinder",
        "cylinder at 4.08 s", "parallelepiped for 4.32-4.93 s", "sphere for 4.94-5.18 s"]
    assert all(m.ok for m in marks), [m for m in marks if not m.ok]


def test_an_early_decision_breaks_the_undecided_start_and_says_when_it_came():
    marks = by_name(landmarks(paper_like_timeline(t3=("Cy", "Cy"))))
    assert not marks["undecided for 0.00-0.06 s"].ok
    assert marks["undecided for 0.00-0.06 s"].found == "cylinder at 0.03 s"
    assert not marks["first decision at 0.07 s"].ok


def test_a_gate_that_does_not_hold_at_3_14_s_is_reported_with_the_outcome_found():
    mark = by_name(landmarks(paper_like_timeline(t314=("Cy", "Cy"))))[
        "gate holds at 3.14 s, decision stays cylinder"]
    assert not mark.ok and mark.found.startswith("outcome Cy, decision cylinder")


def test_a_run_of_parallelepiped_that_starts_early_does_not_match_4_32_to_4_93_s():
    mark = by_name(landmarks(paper_like_timeline(t431=("Pa", "Pa"))))["parallelepiped for 4.32-4.93 s"]
    assert not mark.ok
    assert mark.found == "parallelepiped from 4.31 s to 4.93 s"


def test_an_interruption_inside_the_sphere_run_names_the_frame():
    mark = by_name(landmarks(paper_like_timeline(t500=("Cy", "Cy"))))["sphere for 4.94-5.18 s"]
    assert not mark.ok and mark.found == "cylinder at 5.00 s"


def test_a_short_run_reports_the_landmarks_it_does_not_reach_as_not_checked():
    short = paper_like_timeline()
    short = Timeline(short.t[:101], short.outcome[:101], short.decision[:101], short.step[:101])
    marks = by_name(landmarks(short))
    assert marks["undecided for 0.00-0.06 s"].ok and marks["first decision at 0.07 s"].ok
    mark = marks["cylinder at 4.08 s"]
    assert mark.ok is None and not mark.checked and mark.status == "n/a"
    assert mark.found == "no frame at 4.08 s in this run"
    assert [m.status for m in marks.values()] == ["✓", "✓"] + ["n/a"] * 6


def test_landmark_times_off_the_dt_grid_are_not_checked():
    full = paper_like_timeline()
    coarse = Timeline(full.t[::2], full.outcome[::2], full.decision[::2], full.step[::2])
    marks = by_name(landmarks(coarse))
    assert marks["first decision at 0.07 s"].ok is None              # 0.06, 0.08 only
    assert marks["parallelepiped for 4.32-4.93 s"].ok is None
    assert marks["cylinder at 4.08 s"].ok is True and marks["sphere for 4.94-5.18 s"].ok is True


def test_the_report_headline_counts_only_the_checkable_landmarks():
    from cli.report.summary import landmark_headline

    full = paper_like_timeline()
    short = Timeline(full.t[:401], full.outcome[:401], full.decision[:401], full.step[:401])
    assert landmark_headline(landmarks(full)) == "8/8 hold"
    assert landmark_headline(landmarks(short)) == "3/3 checkable landmarks hold (5 not in this run)"


def test_a_timeline_of_unequal_columns_is_refused():
    with pytest.raises(ValueError, match="unequal length"):
        Timeline((0.0, 0.01), ("hold",), (None,), ("gate",))
