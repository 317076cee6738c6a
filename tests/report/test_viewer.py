"""``viewer.html`` as a file (SPEC section 13): self-contained, the DOM contract in its text,
and a page that says what it could not show. The browser half is test_viewer_browser.py."""
from __future__ import annotations

import json
import re
import shutil

import pytest

from cli.main import main
from cli.pipeline import Pipeline
from cli.report import viewer as viewer_module
from cli.report.simulate import simulate, write_simulation_viewer
from cli.report.viewer import Viewer, viewer_for_pipeline
from petri._common import as_flat

needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed")


@pytest.fixture(scope="module")
def pipeline():
    return Pipeline()


@pytest.fixture(scope="module")
def short_run(pipeline):
    return simulate(pipeline, t_end=0.5, trace_at=0.2)


def _data(page: str) -> dict:
    text = re.search(r'<script type="application/json" id="viewer-data">(.*?)</script>', page, re.S)
    return json.loads(text.group(1))


@needs_dot
def test_the_page_is_self_contained(short_run, tmp_path):
    page = write_simulation_viewer(short_run, tmp_path / "viewer.html").read_text(encoding="utf-8")
    assert not re.search(r"""<(script|img|link|iframe)[^>]*\b(src|href)\s*=""", page)
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", page))
    assert urls <= {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}, urls
    assert "<svg" in page and 'id="timeline"' in page and "@import" not in page


@needs_dot
def test_the_contract_is_in_the_page_s_text(short_run, tmp_path):
    page = write_simulation_viewer(short_run, tmp_path / "viewer.html").read_text(encoding="utf-8")
    slider = re.search(r'<input type="range" id="frame"[^>]*>', page).group(0)
    assert 'min="0"' in slider and f'max="{short_run.frames - 1}"' in slider
    assert 'step="1"' in slider and f'value="{short_run.trace_index}"' in slider
    paths = re.findall(r'<g id="t\d+" class="node transition" data-path="([^"]+)"', page)
    assert sorted(paths) == sorted(t.path for t in as_flat(short_run.net).transitions)
    assert page.count("data-path=") == len(paths)
    assert 'id="decision"' in page and 'id="t"' in page


def test_the_data_follows_the_run_frame_by_frame(short_run, pipeline):
    v = viewer_for_pipeline(pipeline, "run")
    for row in viewer_module.simulation_rows(short_run):
        v.add(row)
    data = _data(v.html())
    assert data["t"] == [float(x) for x in short_run.t]
    assert data["decision"] == list(short_run.decision)
    assert [data["fired_table"][k] for k in data["fired"]] == [list(f) for f in short_run.fired]
    element = pipeline.mass_reads[0][1]
    assert data["masses"][element] == [round(x, 6) for x in short_run.fused_of(element)]
    assert data["shape_names"] == {k: row.name for k, row in pipeline.grasps.items()}


def test_text_cannot_end_the_script_early(pipeline):
    v = viewer_for_pipeline(pipeline, "a </script><b>title")
    v.add({"line": 2, "error": "line 2: '</script><script>alert(1)</script>' is not a number"})
    page = v.html()
    assert page.count("</script>") == 2           # the data block's and the program's own
    assert "<b>title" not in page and "&lt;/script&gt;&lt;b&gt;title" in page
    assert _data(page)["notes"]["0"].startswith("not decided: line 2: '</script>")


def test_bad_rows_are_gaps_the_page_lists(pipeline):
    v = viewer_for_pipeline(pipeline, "bad")
    v.add({"line": 2, "t": 0.0, "outcome": "Sp", "decision": "Sp", "step": "D",
           "fired": ["decision/D_Sp"], "fused": {"Sp": 1.0}})
    for line in range(3, 11):
        v.add({"line": line, "error": f"column obs1.Sp: 'x{line}' is not a number"})
    v.add({"line": 11, "reset": True})
    v.add(["not", "a", "row"])
    problems = v.problems()
    assert problems[0].startswith("9 rows could not be decided (shown as gaps): line 3: column")
    assert "... and 4 more" in problems[0]
    assert v.decision[1:9] == ["Sp"] * 8 and v.decision[9] is None   # kept; reset; kept
    assert v.fired_table and list(v.fired_table)[v.fired[1]] == ()


def test_fired_paths_the_drawn_net_does_not_have_are_reported(pipeline):
    v = viewer_for_pipeline(pipeline, "other net")
    v.add({"t": 0.0, "outcome": "Sp", "decision": "Sp", "step": "X",
           "fired": ["decision/gate_pass", "decision/sub_p7/mystery"], "fused": {}})
    assert any("decision/sub_p7/mystery" in p and "not transitions of the drawn net" in p
               for p in v.problems())


def test_a_page_without_graphviz_still_has_the_timeline(pipeline, monkeypatch):
    monkeypatch.setenv("PATH", "/nonexistent")
    v = viewer_for_pipeline(pipeline, "no dot")
    v.add({"t": 0.0, "outcome": "hold", "decision": None, "step": "gate",
           "fired": ["decision/gate_hold"], "fused": {"Sp|Pa|Cy": 1.0}})
    page = v.html()
    assert "needs Graphviz&#x27;s &#x27;dot&#x27; program" in page and 'id="timeline"' in page
    assert 'id="frame"' in page and "data-path=" not in page


def test_frames_beyond_the_limit_are_counted_not_kept(pipeline, monkeypatch):
    monkeypatch.setattr(viewer_module, "MAX_FRAMES", 3)
    v = viewer_for_pipeline(pipeline, "long")
    for i in range(5):
        v.add({"t": i / 100, "outcome": "hold", "decision": None, "step": "gate", "fired": []})
    assert len(v) == 3 and any("first 3 frames; 2 later" in p for p in v.problems())


@needs_dot
def test_simulate_writes_the_viewer(tmp_path, capsys):
    assert main(["simulate", "--t-end", "0.3", "--no-plots", "--out", str(tmp_path)]) == 0
    page = (tmp_path / "viewer.html").read_text(encoding="utf-8")
    assert _data(page)["t"][-1] == 0.3 and "viewer.html" in capsys.readouterr().err


@needs_dot
def test_decide_input_viewer_writes_a_page_with_its_bad_rows(tmp_path, capsys):
    frames = tmp_path / "frames.csv"
    frames.write_text("t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy\n"
                      "0,0.9,0.1,0.2,0.8,0.2,0.1\n"
                      "0.01,x,0.1,0.2,0.8,0.2,0.1\n"
                      "0.02,0.5,0.5,0.5,0.5,0.5,0.5\n", encoding="utf-8")
    page = tmp_path / "v.html"
    status = main(["decide", "--input", str(frames), "--output", str(tmp_path / "out.jsonl"),
                   "--viewer", str(page)])
    assert status == 1                                   # a bad row: done, exit status 1
    text = page.read_text(encoding="utf-8")
    data = _data(text)
    assert data["t"] == [0.0, None, 0.02] and data["decision"] == ["Sp", "Sp", "Sp"]
    assert data["line"] == [2, 3, 4] and "1 row could not be decided" in text


def test_decide_viewer_goes_with_input(capsys):
    assert main(["decide", "--obs", "0.9,0.1,0.2", "--viewer", "v.html"]) == 2
    assert "--viewer goes with --input" in capsys.readouterr().err
