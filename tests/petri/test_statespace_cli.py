"""``dsmt-grasp statespace``: SPEC section 9's JSON keys and exit statuses."""
from __future__ import annotations

import json
from pathlib import Path

import networkx as nx

from cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nets"
KEYS = {"states", "edges", "deadlocks", "dead_transitions", "bounded", "bounds", "safe",
        "reversible", "complete", "p_invariants", "t_invariants"}

PRODUCER = """net: producer
places: {ready: {tokens: 1}, buffer: {}}
transitions:
  - {id: produce, in: [ready], out: [ready, buffer]}
"""


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_the_json_has_exactly_the_spec_keys(capsys):
    status, out, _ = run(capsys, "statespace", str(EXAMPLES / "kanban.yaml"), "--json",
                         "--max-states", "1000")
    data = json.loads(out)
    assert status == 0 and set(data) == KEYS
    assert data["complete"] is False and data["states"] == 1000


def test_an_unbounded_net_is_an_answer_and_its_graph_an_error(capsys, tmp_path):
    net = tmp_path / "producer.yaml"
    net.write_text(PRODUCER)
    status, out, _ = run(capsys, "statespace", str(net), "--json")
    data = json.loads(out)
    assert status == 0
    assert data["bounded"] is False and data["states"] is None and data["edges"] is None
    assert data["unbounded_places"] == ["producer/buffer"]
    status, out, err = run(capsys, "statespace", str(net), "--graph", str(tmp_path / "g.dot"))
    assert status == 2 and "unbounded" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "g.dot").exists()


def test_the_p_invariants_are_printed_with_the_tokens_they_keep(capsys):
    status, out, _ = run(capsys, "statespace", str(EXAMPLES / "mutex.yaml"))
    assert status == 0
    assert "P-invariant: crit1 + crit2 + lock = 1" in out


def test_graph_files_by_suffix(capsys, tmp_path):
    for suffix in ("dot", "json", "graphml"):
        target = tmp_path / f"g.{suffix}"
        status, _, _ = run(capsys, "statespace", str(EXAMPLES / "mutex.yaml"), "--graph", str(target))
        assert status == 0 and target.stat().st_size > 0
    assert nx.read_graphml(tmp_path / "g.graphml").number_of_nodes() == 3


def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path):
    mutex = str(EXAMPLES / "mutex.yaml")
    for argv in (["--value", "nope=1"], ["--graph", str(tmp_path / "g.png")],
                 ["--max-states", "0"], ["--param", "nope=1"]):
        status, out, err = run(capsys, "statespace", mutex, *argv)
        assert status == 2 and out == "" and len(err.strip().splitlines()) == 1, (argv, err)
