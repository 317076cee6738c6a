"""Signals, closed streams and messages a user can act on (issue 14, items 7 and 8)."""
from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli.main import main

ROOT = Path(__file__).parents[2]

SLOW_CLEANUP = r"""
import sys, time
import cli.atomic
from cli.main import main
real = cli.atomic._unlink_quietly
def slow(path):
    print("cleaning", file=sys.stderr, flush=True)
    time.sleep(1.5)          # the second SIGTERM lands here
    real(path)
cli.atomic._unlink_quietly = slow
real_commit = cli.atomic._commit
def commit(tmp, plan):
    print("writing", file=sys.stderr, flush=True)
    time.sleep(60)
cli.atomic._commit = commit
sys.exit(main(["export", "decision", "--pnml", sys.argv[1]]))
"""


def test_a_second_sigterm_during_cleanup_prints_no_traceback(tmp_path):
    target = tmp_path / "net.pnml"
    child = subprocess.Popen([sys.executable, "-c", SLOW_CLEANUP, str(target)], cwd=ROOT,
                             stderr=subprocess.PIPE, text=True)
    assert child.stderr.readline() == "writing\n"
    child.send_signal(signal.SIGTERM)
    assert child.stderr.readline() == "cleaning\n"
    child.send_signal(signal.SIGTERM)          # during the clean-up
    _, err = child.communicate(timeout=60)
    assert child.returncode == 143
    assert "Traceback" not in err and err.strip() == "dsmt-grasp: terminated"
    assert not target.exists() and list(tmp_path.iterdir()) == []


def run(argv, monkeypatch, stdin: bytes = b"") -> int:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8"))
    return main([str(a) for a in argv])


def test_a_closed_stdout_is_named_not_a_nonetype_error(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdout", None)
    status = run(["stream"], monkeypatch, b'{"t": 0, "observers": [[0.9, 0.1, 0.2]]}\n')
    err = capsys.readouterr().err
    assert status == 2 and "standard output is closed" in err and "NoneType" not in err


def test_closed_stdout_of_a_real_process():
    done = subprocess.run([sys.executable, "-m", "cli.main", "decide", "--obs", "0.9,0.1,0.2"],
                          cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          timeout=120, preexec_fn=lambda: os.close(1))
    assert done.returncode == 2 and "standard output is closed" in done.stderr


def test_a_sub_command_is_named_once_in_a_flag_error(monkeypatch, capsys):
    assert run(["decide", "--obs", "x"], monkeypatch) == 2
    err = capsys.readouterr().err
    assert err.startswith("dsmt-grasp: error: decide: argument --obs") and err.count("dsmt-grasp") == 1


def test_a_negative_truth_is_a_value_out_of_range_not_a_missing_one(monkeypatch, capsys):
    assert run(["decide", "--obs", "-0.1,0,0", "--obs", "0.5,0.5,0.5"], monkeypatch) == 2
    err = capsys.readouterr().err
    assert "Sp is -0.1; expected a number in [0, 1]" in err and "expected one argument" not in err


@pytest.mark.parametrize("value", ["1e12", "1000000000000", "0", "1.5", "1e999", "nan"])
def test_bench_counts_are_bounded_before_allocating(value, monkeypatch, capsys):
    assert run(["bench", "--calls", value], monkeypatch) == 2
    err = capsys.readouterr().err
    assert "expected a whole number in [1, 1,000,000]" in err and "allocate" not in err


def test_an_empty_output_name_is_not_device_busy(tmp_path, monkeypatch, capsys):
    source = tmp_path / "in.jsonl"
    source.write_bytes(b'{"t": 0, "observers": [[0.9, 0.1, 0.2]]}\n')
    monkeypatch.chdir(tmp_path)
    assert run(["decide", "--input", source, "--output", ""], monkeypatch) == 2
    err = capsys.readouterr().err
    assert "empty file name" in err and "busy" not in err


PARENT = """net: parent
places:
  start: {tokens: 1}
  done: {outcome: A}
transitions:
  - id: use
    subnet: zero
    bind: {}
"""


@pytest.mark.parametrize("what, expected", [
    ("device link", "leaves the root net's folder"),      # a link only: /dev is never opened
    ("folder", "zero.yaml in"),
])
def test_a_sub_net_that_is_not_a_file_is_named_as_such(tmp_path, monkeypatch, capsys, what, expected):
    (tmp_path / "parent.yaml").write_text(PARENT)
    if what == "device link":
        (tmp_path / "zero.yaml").symlink_to("/dev/zero")
    else:
        (tmp_path / "zero.yaml").mkdir()
    assert run(["check", tmp_path / "parent.yaml"], monkeypatch) == 2
    err = capsys.readouterr().err
    assert expected in err and "no zero.yaml" not in err


BIG = "9" * 400


@pytest.mark.parametrize("argv", [
    ["decide", "--obs", f"{BIG},0,0"],
    ["decide", "--obs", "0.5,0.5,0.5", "--param", f"hold={BIG}"],
    ["stream", "--dwell", BIG],
    ["decide", "--masses", f'{{"Sp": {BIG}}}'],
    ["decide", "--obs", "0.5,0.5,0.5", "--previous", BIG],
    ["fuse", "--mass", f'{{"{"(" * 5000}Sp{")" * 5000}": 1}}'],
    ["check", "x" * 5000 + ".yaml"],
])
def test_messages_quote_short_excerpts_and_name_the_problem(argv, monkeypatch, capsys):
    assert run(argv, monkeypatch) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and len(err) < 400, err
    assert "9" * 100 not in err and "(" * 100 not in err and "x" * 100 not in err
    assert "int too large" not in err and "recursion" not in err
