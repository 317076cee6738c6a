"""``dsmt-grasp bench --statespace``: the figures it reports (no timing is asserted)."""
from __future__ import annotations

import json

from cli import bench_statespace
from cli.main import main


def test_the_bench_explores_kanban_and_reports_states_per_second():
    figures = bench_statespace.run(n=1)
    assert (figures["states"], figures["net"]) == (160, "kanban N=1")
    assert figures["states_per_s"] > 0 and figures["seconds"] >= 0
    try:
        import pm4py  # noqa: F401
    except ImportError:
        assert "pm4py_states_per_s" not in figures  # pm4py is optional, never faked
    else:
        assert figures["pm4py_states_per_s"] > 0


def test_the_command_prints_json(capsys, monkeypatch):
    small = bench_statespace.run(n=1)
    monkeypatch.setattr(bench_statespace, "run", lambda: small)
    assert main(["bench", "--statespace", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == small
