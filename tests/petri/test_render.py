"""Graphviz pictures of nets and traces; writing DOT, SVG, PNG, PDF."""
from __future__ import annotations

import re
import shutil

import graphviz
import pytest

from ext_nets import fixture, flat
from petri.engine import compile as compile_machine
from petri.errors import PetriError
from petri.loader import load
from petri.render import RenderError, element_ids, render_net, render_trace, write

needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed")


@pytest.fixture
def cascade():
    return load(fixture("cascade"))


def test_sub_nets_are_clusters_and_data_places_have_their_own_cluster(cascade):
    source = render_net(cascade).source
    assert "subgraph cluster_pick" in source
    assert "subgraph cluster_data" in source  # the root's data places
    assert "subgraph cluster_pick__data" in source  # the sub-net's, inside its cluster
    assert "rankdir=LR" in source


def test_guards_are_transition_labels_and_outcome_places_are_double_circles(cascade):
    source = render_net(cascade).source
    assert "[u >= hold - eps]" in source
    assert source.count("doublecircle") == 3  # held, A, B


def _reads(source: str) -> list[str]:
    return [line for line in source.splitlines() if "->" in line and "style=dashed" in line]


def test_read_arcs_are_off_by_default_and_dashed_when_asked_for(cascade):
    assert _reads(render_net(cascade).source) == []
    assert len(_reads(render_net(cascade, show_reads=True).source)) == 3  # u -> gate, x, y -> to_A


def test_initial_tokens_are_dots(cascade):
    assert "start\\n\u25cf" in render_net(cascade).source


def test_arc_weights_above_one_are_labelled():
    from petri.model import FlatNet, FlatTransition, Place

    net = FlatNet("w", {"a": Place("a", 2), "b": Place("b")},
                  (FlatTransition("w/t", {"a": 2}, {"b": 1}, None),), {}, {})
    source = render_net(net).source
    assert source.count("label=2") == 1


def test_a_trace_numbers_fired_transitions_in_order_and_greys_the_others(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, trace=True)
    source = render_trace(cascade, result).source
    assert '"1. go_on' in source and '"2. to_A' in source
    assert source.count("fontcolor=\"#a0a0a0\"") == 2  # gate, to_B


def test_a_trace_keeps_only_the_read_arcs_of_fired_transitions(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, trace=True)
    assert _reads(render_trace(cascade, result).source) == []
    source = render_trace(cascade, result, show_reads=True).source
    assert len(_reads(source)) == 2  # x and y into to_A; u's read of the unfired gate is hidden


def test_a_trace_shows_the_final_marking_and_the_data_values(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, trace=True)
    source = render_trace(cascade, result).source
    assert "A\\n\u25cf" in source and "start\\n\u25cf" not in source
    assert "= 0.6" in source and "= 0.2" in source and "= 0.1" in source


def test_a_trace_object_alone_is_enough(cascade):
    trace = compile_machine(cascade).run({"u": 0.9, "x": 0, "y": 0}, trace=True).trace
    source = render_trace(cascade, trace).source
    assert '"1. gate' in source and "= 0.9" in source


def test_dot_is_written_without_the_graphviz_binary(tmp_path, monkeypatch, cascade):
    monkeypatch.setenv("PATH", str(tmp_path))
    out = write(render_net(cascade), tmp_path / "net.dot")
    assert out.read_text().startswith("digraph")
    assert write(render_net(cascade), tmp_path / "net.gv").read_text() == out.read_text()


def test_svg_without_the_binary_asks_for_graphviz_in_one_line(tmp_path, monkeypatch, cascade):
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(RenderError, match="needs the Graphviz 'dot' program") as info:
        write(render_net(cascade), tmp_path / "net.svg")
    assert "\n" not in str(info.value)
    assert isinstance(info.value, PetriError)


def test_an_unknown_extension_lists_the_known_ones(tmp_path, cascade):
    with pytest.raises(RenderError, match=r"expected one of \.svg, \.png, \.pdf, \.dot, \.gv"):
        write(render_net(cascade), tmp_path / "net.jpeg")


@needs_dot
@pytest.mark.parametrize("suffix, magic", [(".svg", b"<?xml"), (".png", b"\x89PNG"), (".pdf", b"%PDF")])
def test_pictures_are_rendered_with_the_binary(tmp_path, cascade, suffix, magic):
    out = write(render_net(cascade), tmp_path / f"net{suffix}")
    assert out.read_bytes().startswith(magic)


def test_render_net_returns_a_graphviz_digraph(cascade):
    assert isinstance(render_net(flat("cascade")), graphviz.Digraph)


# -- pictures for a person (issue 13, item 2) ---------------------------------------------------

def test_the_params_are_shown_with_their_values(cascade):
    source = render_net(cascade).source
    assert "hold = 0.5" in source and "t = 0.3" in source and "eps = 1e-12" in source
    assert "hold = 0.2" in render_net(cascade, params={"hold": 0.2}).source


def test_a_trace_shows_the_params_the_run_used(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, params={"t": 0.4},
                                          trace=True)
    source = render_trace(cascade, result).source
    assert "t = 0.4" in source and "t = 0.3" not in source


def test_a_legend_explains_the_colours_unless_turned_off(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, trace=True)
    source = render_trace(cascade, result).source
    assert "legend" in source and "fired (numbered in firing order)" in source
    assert "legend" not in render_net(cascade, legend=False).source


def test_a_sub_net_in_which_nothing_fired_is_one_grey_box(cascade):
    held = compile_machine(cascade).run({"u": 0.9, "x": 0, "y": 0}, trace=True)
    source = render_trace(cascade, held).source
    assert "subgraph cluster_pick " not in source and "subgraph cluster_pick {" not in source
    assert "pick\\n(sub-net, nothing fired: 2 transitions)" in source
    assert "to_A" not in source and "shape=box3d" in source
    # its arcs go to the places it is bound to, each once
    box = element_ids(cascade).subnets["pick"]
    assert source.count(f"{box} -> ") == len(set(re.findall(rf"\b{box} -> (\w+)", source)))
    assert "subgraph cluster_pick" in render_trace(cascade, held, collapse_unfired=False).source


def test_a_sub_net_that_fired_stays_open(cascade):
    result = compile_machine(cascade).run({"u": 0.1, "x": 0.6, "y": 0.2}, trace=True)
    source = render_trace(cascade, result).source
    assert "subgraph cluster_pick" in source and "box3d" not in source


def test_render_net_collapses_all_or_named_sub_nets(cascade):
    assert "shape=box3d" in render_net(cascade, collapse=True).source
    assert "shape=box3d" in render_net(cascade, collapse=["pick"]).source
    with pytest.raises(RenderError, match=r"no such sub-net in 'ext_cascade'; sub-nets: pick"):
        render_net(cascade, collapse=["pik"])


def test_every_node_has_a_fixed_id_and_a_class(cascade):
    ids = element_ids(cascade)
    source = render_net(cascade).source
    for path, node in ids.transitions.items():
        assert re.search(rf"\b{node} \[.*class=transition.*id={node}\b", source), path
    assert set(ids.transitions) == {t.path for t in flat("cascade").transitions}
    assert "class=\"arc arc-" in source


@pytest.mark.parametrize("where", ["outcome", "stage"])
def test_a_label_ending_in_a_backslash_is_valid_dot(where, tmp_path):
    """Issue 14 item 10: ``\\`` before the closing quote made invalid DOT (exit 0 for -o -)."""
    label = "odd\\\\" if where == "outcome" else "st\\\\"
    (tmp_path / "n.yaml").write_text(
        "net: n\nplaces:\n  a: {tokens: 1}\n"
        f"  b: {{outcome: \"{label if where == 'outcome' else 'b'}\"}}\n"
        "transitions:\n"
        f"  - {{id: go, in: [a], out: [b]{', stage: ' + chr(34) + label + chr(34) if where == 'stage' else ''}}}\n",
        encoding="utf-8")
    net = load(tmp_path / "n.yaml")
    source = render_net(net).source
    assert ("odd" if where == "outcome" else "st") + "\\\\\"" in source   # the backslash doubled
    if shutil.which("dot"):
        import subprocess

        done = subprocess.run(["dot", "-Tsvg"], input=source, capture_output=True, text=True)
        assert done.returncode == 0 and "syntax error" not in done.stderr, done.stderr
