"""``render --read-arcs / --collapse`` and ``decide --trace ... --read-arcs / --all-subnets``
(issue 13, item 2): read arcs off and unfired sub-nets collapsed unless asked for."""
from __future__ import annotations

import shutil
import subprocess

import pytest

from cli.main import main

TABLE4_4_08 = ["--obs", "0.096691,0.339696,0.976770", "--obs", "0.212732,0.196317,0.999896"]


def _dot(capsys, *argv: str) -> str:
    assert main(["render", *argv, "-o", "-"]) == 0
    return capsys.readouterr().out


def _reads(source: str) -> int:
    return sum(1 for line in source.splitlines() if "->" in line and "style=dashed" in line)


def test_render_draws_read_arcs_only_when_asked(capsys):
    assert _reads(_dot(capsys, "decision")) == 0
    assert _reads(_dot(capsys, "decision", "--read-arcs")) > 10


def test_render_collapse_all_or_named(capsys):
    assert _dot(capsys, "decision", "--collapse").count("shape=box3d") == 3
    named = _dot(capsys, "decision", "--collapse", "sub_p2")
    assert named.count("shape=box3d") == 1 and "subgraph cluster_sub_p1" in named


def test_render_collapse_of_an_unknown_sub_net_is_a_usage_error(capsys):
    assert main(["render", "decision", "--collapse", "sub_p9", "-o", "-"]) == 2
    err = capsys.readouterr().err
    assert "no such sub-net" in err and "sub_p1, sub_p2, sub_p3" in err


def test_the_trace_picture_collapses_unfired_sub_nets_and_hides_read_arcs(capsys, tmp_path):
    out = tmp_path / "t.dot"
    assert main(["decide", *TABLE4_4_08, "--trace", str(out)]) == 0
    source = out.read_text(encoding="utf-8")
    assert source.count("shape=box3d") == 2 and _reads(source) == 0   # sub_p2, sub_p3
    assert main(["decide", *TABLE4_4_08, "--trace", str(out), "--read-arcs", "--all-subnets"]) == 0
    source = out.read_text(encoding="utf-8")
    assert "box3d" not in source and _reads(source) > 0


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' not installed")
def test_render_of_a_label_ending_in_a_backslash_gives_dot_that_dot_reads(capsys, tmp_path):
    net = tmp_path / "odd.yaml"
    net.write_text('net: odd\nplaces: {a: {tokens: 1}, b: {outcome: "end\\\\"}}\n'
                   'transitions:\n  - {id: go, stage: "st\\\\", in: [a], out: [b]}\n',
                   encoding="utf-8")
    source = _dot(capsys, str(net))
    done = subprocess.run(["dot", "-Tsvg"], input=source, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "end\\" in done.stdout and "st\\" in done.stdout


def test_simulate_s_trace_takes_the_same_flags(tmp_path, monkeypatch):
    import cli.report.tracepic

    monkeypatch.setattr(cli.report.tracepic, "have_dot", lambda: False)   # trace.dot: DOT text
    base = ["simulate", "--t-end", "0.1", "--trace-at", "0", "--no-plots"]   # the gate holds
    assert main([*base, "--out", str(tmp_path / "a")]) == 0
    plain = (tmp_path / "a" / "trace.dot").read_text(encoding="utf-8")
    assert "box3d" in plain and _reads(plain) == 0
    assert main([*base, "--out", str(tmp_path / "b"), "--read-arcs", "--all-subnets"]) == 0
    full = (tmp_path / "b" / "trace.dot").read_text(encoding="utf-8")
    assert "box3d" not in full and _reads(full) > 0
