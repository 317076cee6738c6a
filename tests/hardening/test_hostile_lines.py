"""One hostile line never ends a stream (issue 14, items 2 and 3).

Each line below once ended ``stream`` (and ``decide --input``) with exit 2 and lost every
line after it: 400-digit integers, a key nested 5,000 parentheses deep, a lone surrogate.
Each must become that line's error row, naming the field, with the stream going on; and
what costs grew faster than the input (the mass-key parser) is linear now.
"""
from __future__ import annotations

import io
import json
import sys

import pytest

from cli.io import frames as frames_io
from cli.main import main
from dsmt import ExpressionError, Frame
from dsmt.frame import MAX_EXPRESSION_DEPTH

GOOD = '{"t": 9, "observers": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}'
BIG = "9" * 400
DEEP = "(" * 5000 + "Sp" + ")" * 5000

HOSTILE = {
    "400-digit t": ('{"t": %s, "observers": [[0.9, 0.1, 0.2]]}' % BIG, "t: an integer of 400 digits is too large"),
    "400-digit truth": ('{"t": 0, "observers": [[%s, 0.1, 0.2]]}' % BIG, "observer 1, Sp: an integer of 400 digits"),
    "400-digit truth by name": ('{"observers": [{"Sp": 0.1, "Pa": -%s, "Cy": 0}]}' % BIG, "an integer of 400 digits"),
    "400-digit mass": ('{"t": 0, "masses": {"Sp": %s}}' % BIG, "masses, Sp: an integer of 400 digits"),
    "1e400 truth": ('{"t": 0, "observers": [[1e400, 0.1, 0.2]]}', "1e400 is too large for a float"),
    "key 5000 parentheses deep": ('{"t": 0, "masses": {"%s": 1}}' % DEEP, f"nested more than {MAX_EXPRESSION_DEPTH} deep"),
    "JSON 5000 levels deep": ('{"t": 0, "observers": ' + "[" * 5000 + "]" * 5000 + "}", "JSON nested too deeply"),
    "lone surrogate key": ('{"t": 0, "masses": {"\\ud800": 1}}', "unexpected character '\\ud800'"),
    "lone surrogate truth": ('{"t": 0, "observers": [["\\ud800", 0.1, 0.2]]}', "expected a number"),
    "lone surrogate field": ('{"t": 0, "\\ud800": 1}', "unknown key '\\ud800'"),
    "lone surrogate t": ('{"t": "\\ud800", "observers": [[0.9, 0.1, 0.2]]}', "t is"),
}


def run_stream(data: bytes, monkeypatch, capsys, argv=("stream",)) -> tuple[int, list[dict], str]:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data), encoding="utf-8"))
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, [json.loads(line) for line in out.splitlines()], err


@pytest.mark.parametrize("case", sorted(HOSTILE))
def test_a_hostile_line_is_its_own_error_row_and_the_stream_goes_on(case, monkeypatch, capsys):
    line, expected = HOSTILE[case]
    status, rows, err = run_stream(f"{GOOD}\n{line}\n{GOOD}\n".encode(), monkeypatch, capsys)
    assert status == 1 and err == ""
    assert [r["line"] for r in rows] == [1, 2, 3]
    assert "outcome" in rows[0] and "outcome" in rows[2]
    assert expected in rows[1]["error"], rows[1]["error"]
    assert len(rows[1]["error"]) < 400   # a short excerpt of the input, never all of it


def test_every_hostile_line_in_one_stream_is_answered_in_order(monkeypatch, capsys):
    lines = [GOOD] + [HOSTILE[c][0] for c in sorted(HOSTILE)] + [GOOD]
    status, rows, _ = run_stream(("\n".join(lines) + "\n").encode(), monkeypatch, capsys)
    assert status == 1 and [r["line"] for r in rows] == list(range(1, len(lines) + 1))
    assert all("error" in r for r in rows[1:-1]) and "outcome" in rows[-1]


def test_decide_input_answers_hostile_lines_on_their_rows(tmp_path, monkeypatch, capsys):
    lines = [GOOD] + [HOSTILE[c][0] for c in sorted(HOSTILE)] + [GOOD]
    source = tmp_path / "in.jsonl"
    source.write_text("\n".join(lines) + "\n", encoding="utf-8", errors="surrogatepass")
    target = tmp_path / "out.jsonl"
    status, _, err = run_stream(b"", monkeypatch, capsys,
                                ("decide", "--input", str(source), "--output", str(target)))
    rows = [json.loads(x) for x in target.read_text(encoding="utf-8").splitlines()]
    assert status == 1 and [r["line"] for r in rows] == list(range(1, len(lines) + 1))
    assert "outcome" in rows[0] and "outcome" in rows[-1]


def test_an_error_row_holding_a_lone_surrogate_still_prints():
    """A message quoting raw input could hold a lone surrogate, which UTF-8 cannot encode:
    the row is written with escapes instead of failing (and ending the stream)."""
    raw = io.BytesIO()
    out = io.TextIOWrapper(raw, encoding="utf-8", write_through=True)
    writer = frames_io.JsonlWriter(out)
    writer.write({"line": 1, "error": "bad \ud800 key"})
    writer.write({"line": 2, "error": "fine"})
    rows = [json.loads(x) for x in raw.getvalue().decode("utf-8").splitlines()]
    assert rows == [{"line": 1, "error": "bad \ud800 key"}, {"line": 2, "error": "fine"}]


def test_an_unexpected_failure_on_one_line_is_that_lines_error(monkeypatch, capsys):
    from cli import sequence

    real = sequence.Sequence.push

    def push(self, observers, t=None):
        if t == 2:
            raise OverflowError("something nobody foresaw")
        return real(self, observers, t=t)

    monkeypatch.setattr(sequence.Sequence, "push", push)
    lines = [GOOD.replace('"t": 9', f'"t": {t}') for t in (1, 2, 3)]
    status, rows, err = run_stream(("\n".join(lines) + "\n").encode(), monkeypatch, capsys)
    assert status == 1 and [r["line"] for r in rows] == [1, 2, 3]
    assert "internal error" in rows[1]["error"] and "OverflowError" in rows[1]["error"]
    assert "outcome" in rows[2]


def test_a_mass_key_near_the_line_limit_is_parsed_in_linear_time(monkeypatch, capsys):
    """300,000 terms (900 KB): the old parser copied the rest of the text per token."""
    key = "|".join(["Sp"] * 300_000)
    line = json.dumps({"t": 0, "masses": {key: 1}})
    assert len(line) < frames_io.MAX_LINE_BYTES
    status, rows, _ = run_stream((line + "\n").encode(), monkeypatch, capsys)
    assert status == 0 and rows[0]["fused"]["Sp"] == 1.0


# --- the element parser itself (dsmt) --------------------------------------------------------

FRAME = Frame(("Sp", "Pa", "Cy"))


@pytest.mark.parametrize("depth, ok", [(MAX_EXPRESSION_DEPTH, True), (MAX_EXPRESSION_DEPTH + 1, False),
                                       (5000, False), (100_000, False)])
def test_parentheses_nest_up_to_the_limit(depth, ok):
    text = "(" * depth + "Sp|Pa" + ")" * depth
    if ok:
        assert str(FRAME.parse(text)) == "Sp|Pa"
    else:
        with pytest.raises(ExpressionError, match=f"nested more than {MAX_EXPRESSION_DEPTH} deep"):
            FRAME.parse(text)


def test_expression_errors_quote_a_short_excerpt():
    with pytest.raises(ExpressionError) as info:
        FRAME.parse("Sp|" * 100_000 + "Qq")
    message = str(info.value)
    assert "unknown hypothesis 'Qq' at column 300001" in message
    assert "(300002 characters)" in message and len(message) < 300


@pytest.mark.parametrize("text, spelled", [("  Sp  |  Pa ", "Sp|Pa"), ("Sp\t&\nPa", "Sp&Pa"),
                                           ("(Sp)", "Sp"), ("Sp ∪ Pa ∩ Cy", "Sp|Pa&Cy")])
def test_white_space_and_symbols_still_parse(text, spelled):
    assert str(FRAME.parse(text)) == spelled


@pytest.mark.parametrize("text, message", [("Sp |", "expression ends early"), ("Sp Pa", "unexpected 'Pa'"),
                                           ("Sp + Pa", "unexpected character '+' at column 4"),
                                           ("   ", "empty expression"), ("(Sp", "missing ')'")])
def test_bad_expressions_name_the_column(text, message):
    with pytest.raises(ExpressionError, match=message.replace("(", r"\(").replace(")", r"\)").replace("+", r"\+")):
        FRAME.parse(text)
