"""``viewer.html`` in a real headless browser (SPEC section 13): Debian's chromium, driven by
selenium through chromium-driver (both installed by ``make``, like Graphviz).

The page is the one ``simulate`` writes for the paper's scenario; the test moves the slider
(by setting its value and firing ``input`` / ``change``, and with the arrow keys) and reads
the DOM contract: ``#t``, ``#decision``, the ``[data-path]`` elements with class ``fired``.
Expected values: the landmarks of SPEC section 5 (4.08 s cylinder through ``sub_p1``; the
gate holds at 3.14 s and 6.28 s, the decision staying cylinder and sphere; undecided until
0.06 s, a shape at 0.07 s), and for every other frame checked, the pipeline's own result.
"""
from __future__ import annotations

import shutil

import pytest

from cli.pipeline import Pipeline
from cli.report.simulate import simulate, write_simulation_viewer
from cli.report.viewer import Viewer
from petri._common import as_flat

webdriver = pytest.importorskip("selenium.webdriver")
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
pytestmark = [
    pytest.mark.skipif(not (CHROMIUM and DRIVER),
                       reason="chromium and chromium-driver not installed (make installs them)"),
    pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed"),
]


@pytest.fixture(scope="module")
def run():
    pipeline = Pipeline()
    return simulate(pipeline, trace_at=4.08)


@pytest.fixture(scope="module")
def page(run, tmp_path_factory):
    path = tmp_path_factory.mktemp("viewer") / "viewer.html"
    return write_simulation_viewer(run, path)


@pytest.fixture(scope="module")
def browser():
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1000"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield driver
    driver.quit()


@pytest.fixture
def viewer(browser, page):
    browser.get(page.as_uri())
    return browser


def _move(browser, frame: int, event: str = "input") -> None:
    browser.execute_script(
        "var s = document.getElementById('frame'); s.value = arguments[0];"
        "s.dispatchEvent(new Event(arguments[1], {bubbles: true}));", frame, event)


def _fired(browser) -> list[str]:
    return browser.execute_script(
        "return Array.from(document.querySelectorAll('.fired'))"
        ".map(function (e) { return e.getAttribute('data-path'); });")


def _text(browser, element_id: str) -> str:
    return browser.execute_script(f"return document.getElementById('{element_id}').textContent;")


def test_the_slider_spans_every_frame(viewer, run):
    attrs = viewer.execute_script(
        "var s = document.getElementById('frame');"
        "return [s.type, s.min, s.max, s.step, s.value];")
    assert attrs == ["range", "0", str(run.frames - 1), "1", str(run.trace_index)]


def test_exactly_one_element_per_ordinary_transition_carries_its_path(viewer, run):
    paths = viewer.execute_script(
        "return Array.from(document.querySelectorAll('[data-path]'))"
        ".map(function (e) { return e.getAttribute('data-path'); });")
    expected = [t.path for t in as_flat(run.net).transitions]
    assert sorted(paths) == sorted(expected) and len(paths) == len(set(paths))
    # arcs, clusters and substitution transitions carry none
    assert viewer.execute_script(
        "return document.querySelectorAll('.edge[data-path], .cluster[data-path]').length") == 0
    assert not any(p.endswith(("/sub_p1", "/sub_p2", "/sub_p3")) for p in paths)


def test_4_08_s_is_cylinder_through_sub_p1(viewer):
    _move(viewer, 408)
    assert _text(viewer, "t") == "4.08"
    assert _text(viewer, "decision") == "cylinder"
    assert sorted(_fired(viewer)) == ["decision/gate_pass", "decision/sub_p1/A_Cy"]


def test_the_gate_holds_at_3_14_s_and_6_28_s_and_the_decision_stays(viewer):
    _move(viewer, 314)
    assert (_text(viewer, "t"), _text(viewer, "decision")) == ("3.14", "cylinder")
    assert _fired(viewer) == ["decision/gate_hold"]
    _move(viewer, 628, event="change")
    assert (_text(viewer, "t"), _text(viewer, "decision")) == ("6.28", "sphere")
    assert _fired(viewer) == ["decision/gate_hold"]


def test_undecided_until_the_first_decision_at_0_07_s(viewer, run):
    _move(viewer, 6)
    assert (_text(viewer, "t"), _text(viewer, "decision")) == ("0.06", "undecided")
    _move(viewer, 7)
    assert _text(viewer, "t") == "0.07"
    assert _text(viewer, "decision") == run.pipeline.grasps[run.decision[7]].name


def test_the_highlight_follows_the_pipeline_frame_by_frame(viewer, run):
    for frame in (0, 100, 433, 500, 942, run.frames - 1):
        _move(viewer, frame)
        assert sorted(_fired(viewer)) == sorted(run.fired[frame]), frame
        shown = run.decision[frame]
        assert _text(viewer, "decision") == (
            "undecided" if shown is None else run.pipeline.grasps[shown].name)


def test_the_arrow_keys_step_one_frame(viewer, run):
    from selenium.webdriver.common.keys import Keys

    _move(viewer, 408)
    body = viewer.find_element("tag name", "body")
    body.send_keys(Keys.ARROW_RIGHT)
    assert (viewer.execute_script("return document.getElementById('frame').value"),
            _text(viewer, "t")) == ("409", "4.09")
    assert sorted(_fired(viewer)) == sorted(run.fired[409])
    body.send_keys(Keys.ARROW_LEFT, Keys.ARROW_LEFT)
    assert _text(viewer, "t") == "4.07"
    slider = viewer.find_element("id", "frame")   # focused on the slider: still one frame a key
    slider.send_keys(Keys.ARROW_RIGHT)
    assert _text(viewer, "t") == "4.08"


def test_the_data_places_show_the_frame_s_masses(viewer):
    _move(viewer, 408)
    cy = viewer.execute_script(
        "var g = document.querySelector('[data-key=\"m(Cy)\"]');"
        "var t = g.querySelectorAll('text'); return t[t.length - 1].textContent;")
    assert cy == "= 0.4444"   # SPEC section 5: the fused m(Cy) at 4.08 s


def test_a_page_with_bad_rows_and_unknown_paths_shows_what_it_can(browser, run, tmp_path):
    names = {k: row.name for k, row in run.pipeline.grasps.items()}
    page = Viewer(run.net, run.pipeline.mass_reads, names, run.pipeline.net_params)
    page.add({"t": 0.0, "outcome": "Sp", "decision": "Sp", "step": "D",
              "fired": ["decision/gate_pass", "decision/sub_p9/mystery"], "fused": {"Sp": 1.0}})
    page.add({"line": 3, "error": "line 3: column obs1.Sp: expected a number, got 'x'"})
    page.add({"t": "soon", "outcome": "Pa"})                         # a row that is not a result
    page.add({"t": 0.03, "outcome": "hold", "decision": "Sp", "step": "gate",
              "fired": ["decision/gate_hold"], "fused": {"Sp|Pa|Cy": 1.0}})
    browser.get(page.write(tmp_path / "bad.html").as_uri())
    problems = _text(browser, "problems")
    assert "2 rows could not be decided" in problems and "line 3" in problems
    assert "decision/sub_p9/mystery" in problems
    _move(browser, 0)
    assert _fired(browser) == ["decision/gate_pass"] and _text(browser, "decision") == "sphere"
    assert "(not in the picture)" in _text(browser, "fired-list")
    _move(browser, 1)
    assert _fired(browser) == [] and _text(browser, "decision") == "sphere"
    assert "not decided" in _text(browser, "note")
    _move(browser, 3)
    assert (_text(browser, "t"), _fired(browser)) == ("0.03", ["decision/gate_hold"])
