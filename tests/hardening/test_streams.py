"""Streams lose nothing (issue 6, item 5): ``stream`` and ``decide --input`` answer every input
line exactly once and in order, whatever mix of good and bad lines comes in."""
from __future__ import annotations

import io
import json
import random
import sys

import pytest

from cli.main import main


def good_line(rng: random.Random) -> str:
    obs = [[round(rng.random(), 4) for _ in range(3)] for _ in range(2)]
    if rng.random() < 0.1:
        obs[1] = None
    return json.dumps({"t": round(rng.random() * 10, 2), "observers": obs})


GARBAGE = [
    "",                                           # blank
    "   ",                                        # blank with spaces
    "{oops",                                      # not JSON
    '{"t": 1, "observers": [[0.1, 0.2',           # truncated
    '{"t": 1, "observers": [[NaN, 0.1, 0.2]]}',    # NaN
    '{"t": 1, "observers": [[1.5, 0.1, 0.2]]}',    # outside [0, 1]
    '{"t": 1, "observers": [[0.5, 0.1]]}',         # wrong count
    '{"t": 1, "observers": []}',                  # no observer
    '{"masses": {"Sp": 0.3}}',                    # does not sum to 1
    '{"masses": {"Qq": 1}}',                      # unknown element
    '{"obs": 1}',                                 # unknown key
    "[1, 2, 3]",                                  # not an object
    '"text"',
    "\x00\x01",
    '{"reset": "yes"}',
]
BAD_BYTES = b'{"t": "caf\xe9"}'                    # not UTF-8


def run_stream(data: bytes, monkeypatch, capsys, argv=("stream",)) -> tuple[int, list[dict]]:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data), encoding="utf-8"))
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return status, [json.loads(line) for line in out.splitlines()]


def mixed(n: int, garbage_rate: float, seed: int = 0) -> tuple[list[bytes], set[int]]:
    """``n`` lines, about ``garbage_rate`` of them bad; returns the lines and the bad numbers."""
    rng = random.Random(seed)
    lines, bad = [], set()
    for number in range(1, n + 1):
        if rng.random() < garbage_rate:
            bad.add(number)
            lines.append(BAD_BYTES if rng.random() < 0.1 else rng.choice(GARBAGE).encode())
        else:
            lines.append(good_line(rng).encode())
    return lines, bad


def without_line(row: dict) -> dict:
    return {k: v for k, v in row.items() if k != "line"}


def test_ten_thousand_lines_with_garbage_are_each_answered_once_in_order(monkeypatch, capsys):
    lines, bad = mixed(10_000, 0.05)
    assert 350 < len(bad) < 650
    status, rows = run_stream(b"\n".join(lines) + b"\n", monkeypatch, capsys, ("stream", "--dwell", "2"))
    assert status == 1
    assert [r["line"] for r in rows] == list(range(1, 10_001))
    assert {r["line"] for r in rows if "error" in r} == bad
    good = [lines[i - 1] for i in range(1, 10_001) if i not in bad]
    status, clean = run_stream(b"\n".join(good) + b"\n", monkeypatch, capsys, ("stream", "--dwell", "2"))
    assert status == 0
    assert [without_line(r) for r in rows if "error" not in r] == [without_line(r) for r in clean]


@pytest.mark.parametrize("ending", [b"", b"\r\n", b"\n"])
def test_a_truncated_last_line_is_answered(ending, monkeypatch, capsys):
    rng = random.Random(1)
    data = good_line(rng).encode() + b"\n" + b'{"t": 1, "observers": [[0.1,' + ending
    status, rows = run_stream(data, monkeypatch, capsys)
    assert status == 1 and [r["line"] for r in rows] == [1, 2]
    assert "outcome" in rows[0] and "JSON" in rows[1]["error"]


def test_a_last_line_without_newline_is_still_decided(monkeypatch, capsys):
    rng = random.Random(2)
    data = (good_line(rng) + "\n" + good_line(rng)).encode()
    status, rows = run_stream(data, monkeypatch, capsys)
    assert status == 0 and [r["line"] for r in rows] == [1, 2] and "outcome" in rows[1]


def test_a_line_up_to_the_limit_is_answered_a_longer_one_refused_and_the_stream_goes_on(monkeypatch, capsys):
    from cli.io.frames import MAX_LINE_BYTES

    rng = random.Random(3)
    head = '{"t": 0, "observers": [[0.9, 0.1, 0.2]]'
    padded = head + " " * (MAX_LINE_BYTES - len(head) - 1) + "}"      # exactly the limit
    too_long = head + " " * MAX_LINE_BYTES + "}"
    garbage = "x" * (5 << 20)
    data = "\n".join([good_line(rng), padded, too_long, garbage, good_line(rng)]).encode() + b"\n"
    status, rows = run_stream(data, monkeypatch, capsys)
    assert status == 1 and [r["line"] for r in rows] == [1, 2, 3, 4, 5]
    assert "outcome" in rows[1] and "outcome" in rows[4]
    for row in rows[2:4]:
        assert f"longer than {MAX_LINE_BYTES} bytes" in row["error"]
        assert "MAX_LINE_BYTES" in row["error"] and len(row["error"]) < 300  # no echo


def test_reset_lines_are_answered_in_place(monkeypatch, capsys):
    rng = random.Random(4)
    data = "\n".join([good_line(rng), '{"reset": true}', "", good_line(rng)]).encode()
    status, rows = run_stream(data, monkeypatch, capsys)
    assert [r["line"] for r in rows] == [1, 2, 3, 4]
    assert rows[1] == {"line": 2, "reset": True} and "error" in rows[2]
    assert status == 1


def test_decide_input_answers_every_jsonl_line_once_in_order(tmp_path, monkeypatch, capsys):
    lines, bad = mixed(2_000, 0.05, seed=5)
    lines.append(b'{"t": 3, "observers": [[0.2, 0.3')  # truncated last line, no newline
    bad.add(len(lines))
    source = tmp_path / "frames.jsonl"
    source.write_bytes(b"\n".join(lines))
    target = tmp_path / "out.jsonl"
    status, _ = run_stream(b"", monkeypatch, capsys,
                           ("decide", "--input", str(source), "--output", str(target)))
    rows = [json.loads(x) for x in target.read_text(encoding="utf-8").splitlines()]
    assert status == 1
    assert [r["line"] for r in rows] == list(range(1, len(lines) + 1))
    assert {r["line"] for r in rows if "error" in r} == bad


def test_decide_input_answers_every_csv_row_once_in_order(tmp_path, monkeypatch, capsys):
    rng = random.Random(6)
    rows_in, bad = ["t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy"], set()
    for number in range(2, 1_002):
        if rng.random() < 0.05:
            bad.add(number)
            rows_in.append(rng.choice(["1,x,0,0,0,0,0", "1,0.1,0.2", "1,2,0,0,0,0,0",
                                       "1,inf,0,0,0,0,0", '1,"0.1,0.2,0.3,0.4,0.5,0.6'])) 
        else:
            rows_in.append(",".join([str(number)] + [str(round(rng.random(), 3)) for _ in range(6)]))
    source = tmp_path / "frames.csv"
    source.write_bytes(("\r\n".join(rows_in) + "\r\n").encode())
    status, out = run_stream(b"", monkeypatch, capsys, ("decide", "--input", str(source)))
    assert status == 1
    assert [r["line"] for r in out] == list(range(2, 1_002))
    assert {r["line"] for r in out if "error" in r} == bad


def test_decide_input_answers_blank_csv_lines_with_error_rows_in_order(tmp_path, monkeypatch, capsys):
    source = tmp_path / "frames.csv"
    source.write_bytes(b"\n".join([
        b"",                                       # 1: blank before the header
        b"t,obs1.Sp,obs1.Pa,obs1.Cy",              # 2: the header
        b"0,0.9,0.1,0.2",                          # 3
        b"",                                       # 4: blank
        b"  ",                                     # 5: blank with spaces
        b"0.02,0.1,0.2,0.9",                       # 6
        b"\r",                                     # 7: blank with a CRLF ending
    ]) + b"\n")
    target = tmp_path / "out.jsonl"
    status, _ = run_stream(b"", monkeypatch, capsys,
                           ("decide", "--input", str(source), "--output", str(target)))
    rows = [json.loads(x) for x in target.read_text(encoding="utf-8").splitlines()]
    assert status == 1
    assert [r["line"] for r in rows] == [1, 3, 4, 5, 6, 7]
    assert [r.get("decision") for r in rows] == [None, "Sp", None, None, "Cy", None]
    for r in (rows[0], rows[2], rows[3], rows[5]):
        assert set(r) == {"line", "error"} and r["error"].startswith("blank line; expected a row")
