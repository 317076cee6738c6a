"""``dsmt-grasp simulate`` and :func:`cli.report.simulate.simulate` (SPEC sections 2, 5, 7; issue 4)."""
from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from cli.report.landmarks import landmarks
from cli.main import main
from cli.pipeline import Pipeline
from cli.progress import Progress
from cli.pipeline.scenario import paper_observers, time_grid
from cli.report.simulate import simulate
from cli.report.timeline import read_timeline

FIGURES = ["fig08_observers.png", "fig09_observer_masses.png", "fig10_observers_compared.png",
           "fig11_fused_masses.png", "fig12_decisions.png"]


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """The default scenario, run once through the command: 0-10 s, dt 0.01 s, 1001 frames."""
    out = tmp_path_factory.mktemp("simulation")
    assert main(["simulate", "--out", str(out)]) == 0
    return out


def test_the_default_run_meets_every_landmark_of_spec_section_5_in_timeline_csv(paper_run):
    timeline = read_timeline(paper_run / "timeline.csv")
    assert len(timeline) == 1001 and timeline.t[-1] == 10.0
    failed = [(m.name, m.found) for m in landmarks(timeline) if not m.ok]
    assert failed == []


def test_the_landmarks_read_straight_from_the_csv_cells(paper_run):
    with open(paper_run / "timeline.csv", newline="", encoding="utf-8") as f:
        rows = {round(float(row["t"]) * 100): row for row in csv.DictReader(f)}   # by 1/100 s
    assert all(rows[i]["decision"] == "" for i in range(7))          # undecided 0.00-0.06 s
    assert rows[7]["decision"] != ""                                  # first decision at 0.07 s
    for i, shape in ((314, "Cy"), (628, "Sp"), (942, "Cy")):
        assert (rows[i]["outcome"], rows[i]["decision"], rows[i]["step"]) == ("hold", shape, "gate")
    assert rows[408]["decision"] == "Cy"
    assert {rows[i]["decision"] for i in range(432, 494)} == {"Pa"}   # 4.32-4.93 s
    assert {rows[i]["decision"] for i in range(494, 519)} == {"Sp"}   # 4.94-5.18 s


def test_report_md_lists_every_landmark_as_met_with_the_values_found(paper_run):
    report = (paper_run / "report.md").read_text(encoding="utf-8")
    assert "## Landmarks (SPEC section 5): 8/8 hold" in report
    for m in landmarks(read_timeline(paper_run / "timeline.csv")):
        assert f"| ✓ | {m.name} | {m.expected} | {m.found} |" in report
    assert "✗" not in report
    assert "| rule | `paper` |" in report and "| frames | 1001 |" in report
    assert "hold fraction" in report and "| sub_p2 |" in report
    for name in FIGURES + ["trace.svg"]:
        assert f"]({name})" in report


def test_timeline_csv_has_the_columns_of_issue_4(paper_run):
    with open(paper_run / "timeline.csv", newline="", encoding="utf-8") as f:
        header = next(csv.reader(f))
    p = Pipeline()
    expected = (["t"] + [f"obs{i}.{h}" for i in (1, 2) for h in ("Sp", "Pa", "Cy")]
                + [f"m{i}.{e}" for i in (1, 2) for e in p.observer_elements]
                + [f"m.{e}" for e in p.fused_elements] + ["outcome", "decision", "step"])
    assert header == expected
    assert len(p.observer_elements) == 7 and len(p.fused_elements) == 15


def test_the_plots_and_the_trace_picture_are_written_and_nothing_half_written_is_left(paper_run):
    for name in FIGURES:
        assert (paper_run / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    trace = paper_run / "trace.svg"
    if trace.exists():
        assert "<svg" in trace.read_text(encoding="utf-8")
    else:
        assert (paper_run / "trace.dot").exists()
    assert [p.name for p in paper_run.iterdir() if p.name.startswith(".")] == []


def test_the_scenario_is_the_papers_sines_on_the_spec_time_grid():
    t = time_grid(10.0, 0.01)
    assert len(t) == 1001 and t[7] == 0.07 and t[314] == 3.14
    truths = paper_observers(np.array([np.pi / 2]))[0]
    assert truths[0] == pytest.approx(0.5 + 0.5 * np.sin([np.pi / 2, 3 * np.pi / 2, np.pi]))
    assert truths[1] == pytest.approx(0.5 + 0.5 * np.sin([2 * np.pi, 3 * np.pi, 2.5 * np.pi]))
    assert len(time_grid(1.0, 0.3)) == round(1.0 / 0.3) + 1


def test_simulate_api_returns_every_frame_and_the_traced_frame():
    result = simulate(Pipeline(), t_end=0.2, trace_at=0.1)
    assert result.frames == 21
    assert result.truths.shape == (21, 2, 3)
    assert result.observer_masses.shape == (21, 2, 7) and result.fused.shape == (21, 15)
    assert np.allclose(result.fused.sum(axis=1), 1.0)
    assert result.decision[:7] == (None,) * 7 and result.decision[7] is not None
    assert result.trace_index == 10 and result.traced.trace is not None
    assert result.traced.outcome == result.outcome[10]


def test_a_longer_dwell_delays_the_first_decision():
    paper = simulate(Pipeline(), t_end=0.3)
    dwelt = simulate(Pipeline(), t_end=0.3, dwell=5)
    first = lambda r: next(i for i, d in enumerate(r.decision) if d is not None)
    assert first(dwelt) > first(paper) == 7


def test_params_and_rule_reach_the_run_and_the_report(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "0.3", "--no-plots",
                 "--rule", "classic", "--param", "hold=0.5", "--trace-at", "0.2"]) == 0
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "| rule | `classic` |" in report and "`hold=0.5`" in report
    assert not list(out.glob("*.png"))
    with open(out / "timeline.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 31 and "m.Sp|Pa&Cy" in rows[0]      # classic keeps all 18 elements


def test_a_short_run_marks_the_landmarks_it_cannot_reach(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "0.5", "--no-plots", "--trace-at", "0.1"]) == 0
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "| ✓ | first decision at 0.07 s |" in report
    assert "| n/a | cylinder at 4.08 s | cylinder | no frame at 4.08 s in this run |" in report
    assert "## Landmarks (SPEC section 5): 2/2 checkable landmarks hold (6 not in this run)" in report
    assert "| ✗ |" not in report


def test_a_run_on_a_coarser_grid_does_not_check_the_landmarks_off_it(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "5.2", "--dt", "0.02", "--no-plots"]) == 0
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "| n/a | first decision at 0.07 s | a shape at 0.07 s | no frame at 0.07 s in this run |" in report
    assert "| n/a | parallelepiped for 4.32-4.93 s |" in report
    assert "checkable landmarks hold (4 not in this run)" in report


@pytest.mark.parametrize("flags, words", [
    (["--dt", "0"], "--dt"),
    (["--t-end", "-1"], "--t-end"),
    (["--t-end", "nan"], "--t-end"),
    (["--dwell", "0"], "--dwell"),
    (["--param", "nope=1"], "nope"),
    (["--rule", "majority"], "majority"),
    (["--t-end", "1", "--trace-at", "5"], "--trace-at"),
])
def test_bad_flags_are_one_line_errors_with_status_2_and_write_nothing(tmp_path, capsys, flags, words):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), *flags]) == 2
    err = capsys.readouterr().err
    assert words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_the_progress_bar_draws_on_a_terminal_and_stays_silent_otherwise():
    class Tty(io.StringIO):
        def isatty(self):
            return True
    tty, pipe = Tty(), io.StringIO()
    for stream in (tty, pipe):
        bar = Progress(4, "simulate", stream=stream)
        bar.advance("frames")
        bar.advance("timeline.csv")
        bar.close()
    assert "simulate [" in tty.getvalue() and "2/4" in tty.getvalue()
    assert tty.getvalue().endswith("\n")
    assert pipe.getvalue() == ""


def test_without_graphviz_the_trace_is_written_as_dot_source_and_the_report_says_so(tmp_path, monkeypatch):
    import cli.report.tracepic

    monkeypatch.setattr(cli.report.tracepic, "have_dot", lambda: False)
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "0.2", "--trace-at", "0.1", "--no-plots"]) == 0
    assert "digraph decision {" in (out / "trace.dot").read_text(encoding="utf-8")
    assert not (out / "trace.svg").exists()
    assert "Graphviz 'dot' is not installed" in (out / "report.md").read_text(encoding="utf-8")


def test_a_run_ending_before_4_08_s_traces_its_last_frame_by_default(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "1", "--no-plots"]) == 0
    assert "| traced frame | t = 1.00 s |" in (out / "report.md").read_text(encoding="utf-8")


def test_a_run_past_4_08_s_traces_the_papers_frame_by_default(tmp_path):
    out = tmp_path / "sim"
    assert main(["simulate", "--out", str(out), "--t-end", "4.2", "--no-plots"]) == 0
    assert "| traced frame | t = 4.08 s |" in (out / "report.md").read_text(encoding="utf-8")


def test_an_out_that_cannot_be_made_names_the_flag_and_the_folder(tmp_path, capsys):
    blocked = tmp_path / "file"
    blocked.write_text("")
    assert main(["simulate", "--out", str(blocked / "sim"), "--t-end", "0.1", "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert f"--out {blocked / 'sim'}: cannot write:" in err and "Errno" not in err
    assert len(err.strip().splitlines()) == 1
