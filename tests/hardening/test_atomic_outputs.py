"""Atomic outputs (issue 6, item 6): what simulate, decide --output, render and export write
goes to a temporary name beside the target and is renamed when complete, so an interrupted
run leaves the old file or none, never half of one."""
from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

import cli.atomic
from cli.io.writers import JsonlBlockWriter
from cli.main import main

LINE = b'{"t": 0, "observers": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}\n'


class Interrupted(KeyboardInterrupt):
    """Raised by a patched writer midway (like Ctrl-C or a kill)."""


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.rglob(".*.tmp*"))


def interrupt_before_rename(monkeypatch) -> list[Path]:
    """Make cli.atomic fail after the data is written but before the rename; return the
    temporary files it saw (to check they held data)."""
    seen: list[Path] = []

    def fail(fd):
        seen.append(Path(f"/proc/self/fd/{fd}").resolve())
        raise Interrupted()

    monkeypatch.setattr(cli.atomic.os, "fsync", fail)
    return seen


def run(argv, monkeypatch, stdin: bytes = b"") -> int:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8"))
    return main(argv)


@pytest.mark.parametrize("argv, target", [
    (["export", "decision", "--pnml", "{d}/net.pnml"], "net.pnml"),
    (["render", "decision", "-o", "{d}/net.dot"], "net.dot"),
    (["decide", "--input", "{d}/in.jsonl", "--output", "{d}/out.jsonl"], "out.jsonl"),
    (["decide", "--input", "{d}/in.jsonl", "--output", "{d}/out.csv"], "out.csv"),
    (["decide", "--obs", "0.9,0.1,0.2", "--trace", "{d}/trace.json"], "trace.json"),
    (["simulate", "--t-end", "0.05", "--trace-at", "0", "--no-plots", "--out", "{d}/sim"], "sim/timeline.csv"),
])
def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(argv, target, tmp_path, monkeypatch):
    (tmp_path / "in.jsonl").write_bytes(LINE * 3)
    path = tmp_path / target
    path.parent.mkdir(exist_ok=True)
    path.write_text("OLD\n")
    seen = interrupt_before_rename(monkeypatch)
    status = run([a.replace("{d}", str(tmp_path)) for a in argv], monkeypatch)
    assert status == 130  # interrupted
    assert seen and tmp_path in seen[0].parents  # it was writing beside the target (or its folder)
    assert path.read_text() == "OLD\n"
    assert leftovers(tmp_path) == []


def test_decide_output_interrupted_midway_leaves_no_file(tmp_path, monkeypatch):
    (tmp_path / "in.jsonl").write_bytes(LINE * 50)
    target = tmp_path / "out.jsonl"
    real = JsonlBlockWriter.write
    count = {"rows": 0}

    def write(self, block):  # the first block is written, then the run is stopped
        real(self, block)
        count["rows"] += len(block)
        raise Interrupted()

    monkeypatch.setattr(JsonlBlockWriter, "write", write)
    status = run(["decide", "--input", str(tmp_path / "in.jsonl"), "--output", str(target)], monkeypatch)
    assert status == 130 and count["rows"] == 50
    assert not target.exists() and leftovers(tmp_path) == []


def test_a_simulation_interrupted_midway_through_the_timeline_leaves_no_timeline(tmp_path, monkeypatch):
    import cli.report.timeline

    real = cli.report.timeline._num
    count = {"cells": 0}

    def num(x):
        count["cells"] += 1
        if count["cells"] == 500:
            raise Interrupted()
        return real(x)

    monkeypatch.setattr(cli.report.timeline, "_num", num)
    status = run(["simulate", "--t-end", "0.5", "--trace-at", "0", "--no-plots", "--out", str(tmp_path / "sim")], monkeypatch)
    assert status == 130
    assert not (tmp_path / "sim" / "timeline.csv").exists() and leftovers(tmp_path) == []


def test_a_completed_decide_output_is_whole(tmp_path, monkeypatch):
    (tmp_path / "in.jsonl").write_bytes(LINE * 5)
    target = tmp_path / "out.jsonl"
    assert run(["decide", "--input", str(tmp_path / "in.jsonl"), "--output", str(target)], monkeypatch) == 0
    assert [json.loads(x)["line"] for x in target.read_text().splitlines()] == [1, 2, 3, 4, 5]
    assert leftovers(tmp_path) == []
