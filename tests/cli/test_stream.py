"""``dsmt-grasp stream`` (SPEC section 7): one answer per input line, in order, with state."""
from __future__ import annotations

import io
import json
import sys

import pytest

from cli.main import main

SPHERE = {"observers": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}
UNSURE = {"observers": [[0.5, 0.5, 0.5], None]}
CYLINDER = {"observers": [{"Sp": 0.1, "Pa": 0.2, "Cy": 0.9}]}


def stream(monkeypatch, capsys, data: bytes, *argv: str) -> tuple[int, list[dict]]:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data)))
    status = main(["stream", *argv])
    out = capsys.readouterr().out
    return status, [json.loads(line) for line in out.splitlines()]


def lines(*objects) -> bytes:
    return b"".join((o if isinstance(o, bytes) else json.dumps(o).encode()) + b"\n" for o in objects)


def test_state_is_kept_across_lines(monkeypatch, capsys) -> None:
    status, out = stream(monkeypatch, capsys, lines({"t": 0, **UNSURE}, {"t": 0.01, **SPHERE}, {"t": 0.02, **UNSURE}))
    assert status == 0
    assert [(r["line"], r["t"], r["outcome"], r["decision"]) for r in out] == [
        (1, 0, "hold", None), (2, 0.01, "Sp", "Sp"), (3, 0.02, "hold", "Sp")]
    assert set(out[1]) == {"line", "t", "outcome", "decision", "shape", "grasp", "step", "fired", "observers", "fused"}


def test_bad_and_blank_lines_get_errors_and_leave_the_state(monkeypatch, capsys) -> None:
    data = lines(SPHERE, b"", b"{oops", {"observers": [[2, 0, 0]]}, {"t": 1, "speed": 3}, UNSURE)
    status, out = stream(monkeypatch, capsys, data)
    assert status == 1 and [r["line"] for r in out] == [1, 2, 3, 4, 5, 6]
    assert all(set(r) == {"line", "error"} for r in out[1:5])
    assert "blank line" in out[1]["error"] and "invalid JSON" in out[2]["error"]
    assert "truth of Sp" in out[3]["error"] and "unknown key 'speed'" in out[4]["error"]
    assert out[5]["decision"] == "Sp"


def test_reset_goes_back_to_undecided(monkeypatch, capsys) -> None:
    _, out = stream(monkeypatch, capsys, lines(SPHERE, {"reset": True}, UNSURE))
    assert out[1] == {"line": 2, "reset": True} and out[2]["decision"] is None


def test_dwell_across_lines(monkeypatch, capsys) -> None:
    _, out = stream(monkeypatch, capsys, lines(SPHERE, CYLINDER, CYLINDER, CYLINDER), "--dwell", "3")
    assert [r["decision"] for r in out] == [None, None, None, "Cy"]


def test_bom_crlf_and_a_truncated_last_line(monkeypatch, capsys) -> None:
    data = b"\xef\xbb\xbf" + json.dumps(SPHERE).encode() + b"\r\n" + json.dumps(UNSURE).encode() + b"\r\n{\"observers\": [[0.1"
    status, out = stream(monkeypatch, capsys, data)
    assert status == 1 and [r["line"] for r in out] == [1, 2, 3]
    assert out[0]["outcome"] == "Sp" and out[1]["decision"] == "Sp" and "invalid JSON" in out[2]["error"]


def test_non_utf8_nan_and_non_object_lines(monkeypatch, capsys) -> None:
    data = lines(b"\xff\xfe", b'{"observers": [[NaN, 0, 0]]}', b"[1, 2]", b'{"t": 1e999, "observers": [null]}')
    _, out = stream(monkeypatch, capsys, data)
    assert [r["line"] for r in out] == [1, 2, 3, 4] and all("error" in r for r in out)


def test_masses_lines(monkeypatch, capsys) -> None:
    _, out = stream(monkeypatch, capsys, lines({"t": 5, "masses": {"Pa": 0.7, "Pa|Cy": 0.3}}))
    assert out[0]["outcome"] == "Pa" and out[0]["t"] == 5


def test_a_huge_line_is_answered_once(monkeypatch, capsys) -> None:
    from cli.io import frames as frames_io

    monkeypatch.setattr(frames_io, "MAX_LINE_BYTES", 64)
    huge = {"observers": [[0.1, 0.2, 0.9]] * 40}
    status, out = stream(monkeypatch, capsys, lines(SPHERE, huge, UNSURE))
    assert status == 1 and [r["line"] for r in out] == [1, 2, 3]
    assert "longer than 64 bytes" in out[1]["error"] and out[2]["decision"] == "Sp"


@pytest.mark.parametrize("argv", [["--param", "nope=1"], ["--dwell", "0"], ["--rule", "yager"]])
def test_bad_flags_exit_2(monkeypatch, capsys, argv) -> None:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"")))
    assert main(["stream", *argv]) == 2


@pytest.mark.parametrize("line, words", [
    (b'{"observers": [[0.9, 0.1, 0.2], [0.5, NaN, 0.1]]}', "observer 2, Pa: NaN is not a number; expected a finite number in [0, 1]"),
    (b'{"observers": [{"Sp": 0.1, "Pa": 0.2, "Cy": Infinity}]}', "observer 1, Cy: Infinity is not a number"),
    (b'{"observers": [-Infinity]}', "observer 1: -Infinity is not a number"),
    (b'{"t": NaN, "observers": [[0.9, 0.1, 0.2]]}', "t: NaN is not a number"),
    (b'{"masses": {"Sp": NaN, "Pa": 1}}', "masses, Sp: NaN is not a number"),
])
def test_a_nan_names_its_field(monkeypatch, capsys, line: bytes, words: str) -> None:
    status, out = stream(monkeypatch, capsys, lines(line, SPHERE))
    assert status == 1 and words in out[0]["error"] and out[1]["decision"] == "Sp"


def test_a_key_given_twice_is_an_error_row_naming_it(monkeypatch, capsys) -> None:
    status, out = stream(monkeypatch, capsys, lines(
        b'{"t": 1, "t": 2, "observers": [[0.9, 0.1, 0.2]]}',
        b'{"observers": [{"Sp": 0.1, "Sp": 0.2, "Pa": 0.3, "Cy": 0.4}]}', SPHERE))
    assert status == 1 and [r["line"] for r in out] == [1, 2, 3]
    assert out[0] == {"line": 1, "error": 'key "t" is given twice; expected each key once'}
    assert 'key "Sp" is given twice' in out[1]["error"] and out[2]["decision"] == "Sp"


def test_masses_on_a_line_follow_the_rules_model(monkeypatch, capsys) -> None:
    status, out = stream(monkeypatch, capsys, lines(
        {"masses": {"Pa": 0.7, "Pa|Cy": 0.3}}, {"masses": {"Sp&Pa": 0.7, "Pa": 0.3}}), "--rule", "dempster")
    assert status == 1 and len(out[0]["fused"]) == 7 and out[0]["decision"] == "Pa"
    assert "'Sp&Pa' is empty on the shafer model" in out[1]["error"]
