"""``decide --input`` in every format (SPEC section 12): Parquet in and out, the column sets,
an ``object`` column, globs to a folder, Dask, and bad input answered in one line."""
from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

import loglines
from cli.main import main

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def frames_csv(rows: int = 40) -> str:
    lines = ["t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy"]
    for i in range(rows):
        a = (i % 7) / 7
        lines.append(f"{i / 100!r},{a!r},0.2,{1 - a!r},0.5,0.5,{0.5 + a / 3!r}")
    return "\n".join(lines) + "\n"


def to_parquet(csv_text: str, path: Path) -> Path:
    import pyarrow.csv as pacsv

    pq.write_table(pacsv.read_csv(io.BytesIO(csv_text.encode())), path)
    return path


def jsonl(path: Path) -> list[dict]:
    return [json.loads(x) for x in path.read_text().splitlines()]


def test_parquet_in_gives_the_decisions_of_the_same_csv_with_row_numbers_as_lines(capsys, tmp_path):
    text = frames_csv()
    (tmp_path / "f.csv").write_text(text)
    to_parquet(text, tmp_path / "f.parquet")
    assert run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output", str(tmp_path / "a.jsonl"))[0] == 0
    assert run(capsys, "decide", "--input", str(tmp_path / "f.parquet"), "--output", str(tmp_path / "b.jsonl"))[0] == 0
    from_csv, from_parquet = jsonl(tmp_path / "a.jsonl"), jsonl(tmp_path / "b.jsonl")
    assert [r["line"] for r in from_parquet] == list(range(1, 41))  # CSV lines are 2..41
    assert [{**r, "line": 0} for r in from_csv] == [{**r, "line": 0} for r in from_parquet]


@pytest.mark.parametrize("columns,extra", [
    ("decision", []), ("masses", ["m1.Sp", "m2.Sp|Pa|Cy", "m.Sp&Pa"]),
    ("all", ["fired", "obs1.Sp", "obs2.Cy", "m1.Sp", "m.Sp", "reset"])])
def test_parquet_and_csv_outputs_carry_the_same_cells(capsys, tmp_path, columns, extra):
    (tmp_path / "f.csv").write_text(frames_csv() + "1,2,3\n")
    for name in ("o.csv", "o.parquet"):
        status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output",
                           str(tmp_path / name), "--columns", columns)
        assert status == 1  # the last row is bad
    rows = list(csv.DictReader(io.StringIO((tmp_path / "o.csv").read_text())))
    table = pq.read_table(tmp_path / "o.parquet").to_pylist()
    assert list(rows[0])[:9] == ["line", "t", "outcome", "decision", "shape", "grasp", "family", "step",
                                 *(["fired"] if columns == "all" else ["error"] if columns == "decision" else ["m1.Sp"])]
    assert all(c in rows[0] for c in extra) and list(rows[0]) == list(table[0])
    for row, record in zip(rows, table):
        for key, cell in row.items():
            value = record[key]
            if isinstance(value, float):
                assert float(cell) == value
            else:
                assert cell == ("" if value is None else "1" if value is True else str(value))
    assert rows[-1]["error"] == table[-1]["error"] == "row has 3 cells; the header has 7"


def test_an_object_column_starts_a_new_sequence_each_time_it_changes(capsys, tmp_path):
    head = "object,t,obs1.Sp,obs1.Pa,obs1.Cy"
    sure, unsure = "0.9,0.1,0.2", "0.5,0.5,0.5"
    rows = [f"cup,0,{sure}", f"cup,1,{unsure}", f"bowl,2,{unsure}", f"bowl,3,{sure}", f"cup,4,{unsure}"]
    (tmp_path / "f.csv").write_text("\n".join([head, *rows]) + "\n")
    run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output", str(tmp_path / "o.jsonl"))
    assert [r["decision"] for r in jsonl(tmp_path / "o.jsonl")] == ["Sp", "Sp", None, "Sp", None]


def test_the_stream_path_answers_a_log_as_decide_input_does(capsys, tmp_path, monkeypatch):
    (tmp_path / "f.jsonl").write_text(loglines.jsonl_log(200))
    run(capsys, "decide", "--input", str(tmp_path / "f.jsonl"), "--output", str(tmp_path / "o.jsonl"),
        "--dwell", "2")
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO((tmp_path / "f.jsonl").read_bytes())))
    status, out, _ = run(capsys, "stream", "--dwell", "2")
    assert status == 1 and out == (tmp_path / "o.jsonl").read_text()


HOSTILE = [
    ('{"t": 1%s, "observers": [[0.5, 0.2, 0.1]]}' % ("0" * 400), "401 digits"),
    ('{"t": 0, "observers": [[1%s, 0.2, 0.1]]}' % ("0" * 400), "401 digits"),
    ('{"t": 0, "masses": {"%sSp%s": 1}}' % ("(" * 5000, ")" * 5000), "nested more than"),
    ('{"t": 0, "observers": [[0.5, 0.2, 0.1]], "\\ud800": 1}', "unknown key '\\\\ud800'"),
    ('{"t": 0, "masses": {"\\ud800": 1}}', "\\\\ud800"),
]


def test_hostile_lines_are_their_rows_errors_and_the_run_goes_on(capsys, tmp_path):
    good = '{"t": 9, "observers": [[0.9, 0.1, 0.2]]}'
    (tmp_path / "f.jsonl").write_text("\n".join([h for h, _ in HOSTILE] + [good]) + "\n")
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "f.jsonl"), "--output", str(tmp_path / "o.jsonl"))
    rows = jsonl(tmp_path / "o.jsonl")
    assert status == 1 and err == "" and [r["line"] for r in rows] == [1, 2, 3, 4, 5, 6]
    for row, (_, words) in zip(rows, HOSTILE):
        assert words.replace("\\\\", "\\") in row["error"]
    assert rows[-1]["decision"] == "Sp"


def test_a_400_digit_number_in_a_csv_cell_is_that_rows_error(capsys, tmp_path):
    (tmp_path / "f.csv").write_text(f"t,obs1.Sp,obs1.Pa,obs1.Cy\n0,1{'0' * 400},0.2,0.1\n1,0.9,0.1,0.2\n")
    status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output", str(tmp_path / "o.jsonl"))
    rows = jsonl(tmp_path / "o.jsonl")
    assert status == 1 and "is not a number in [0, 1]" in rows[0]["error"] and rows[1]["decision"] == "Sp"


@pytest.mark.parametrize("name,content,words", [
    ("cr.csv", b"t,obs1.Sp,obs1.Pa,obs1.Cy\r0,0.5,0.2,0.1\r", "lone CR"),
    ("blank.csv", b"\n \n", "empty CSV"),
    ("blank.jsonl", b"\n  \n\n", "only blank lines"),
    ("empty.jsonl", b"", "empty file"),
    ("header.csv", b"t,obs1.Sp,obs1.Pa,obs1.Cy\n", "empty file"),
    ("bad.parquet", b"PAR1 not really", "not a readable Parquet file"),
])
def test_a_file_that_cannot_be_read_is_one_line_and_exit_2(capsys, tmp_path, name, content, words):
    (tmp_path / name).write_bytes(content)
    status, out, err = run(capsys, "decide", "--input", str(tmp_path / name), "--output", str(tmp_path / "o.jsonl"))
    assert status == 2 and out == "" and words in err and err.count("\n") == 1
    assert not (tmp_path / "o.jsonl").exists()


@pytest.mark.parametrize("table,words", [
    ({"t": [0.0], "obs1.Sp": [0.5], "obs1.Pa": [0.2]}, "no column obs1.Cy"),
    ({"x": [1]}, "names no observer"),
    ({"obs1.Sp": ["a"], "obs1.Pa": [0.2], "obs1.Cy": [0.1]}, "column obs1.Sp has type string"),
])
def test_parquet_with_wrong_columns_or_types_is_one_line_and_exit_2(capsys, tmp_path, table, words):
    pq.write_table(pa.table(table), tmp_path / "f.parquet")
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "f.parquet"), "--output", str(tmp_path / "o.csv"))
    assert status == 2 and words in err and err.count("\n") == 1


def test_parquet_nulls_nan_and_out_of_range_values_are_bad_rows_named_like_csv_cells(capsys, tmp_path):
    table = pa.table({"t": [0.0, None, 2.0, 3.0], "obs1.Sp": [0.9, None, float("nan"), 1.5],
                      "obs1.Pa": [0.1, None, 0.1, 0.1], "obs1.Cy": [0.2, None, 0.2, 0.2]})
    pq.write_table(table, tmp_path / "f.parquet")
    status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "f.parquet"), "--output", str(tmp_path / "o.jsonl"))
    rows = jsonl(tmp_path / "o.jsonl")
    assert status == 1 and rows[0]["decision"] == "Sp" and rows[1]["outcome"] == "hold"
    assert rows[2] == {"line": 3, "error": "column obs1.Sp: 'nan' is not a number in [0, 1]; "
                                           "leave all three cells empty for a missing observer"}
    assert "truth of Sp is 1.5" in rows[3]["error"]


def test_a_glob_writes_one_output_per_input_into_a_created_folder(capsys, tmp_path):
    for name in ("a", "b"):
        (tmp_path / f"{name}.csv").write_text(frames_csv(10 if name == "a" else 20))
    out = tmp_path / "out" / "deep"
    status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "*.csv"), "--output", str(out),
                       "--format", "parquet")
    assert status == 0 and sorted(p.name for p in out.iterdir()) == ["a.parquet", "b.parquet"]
    assert pq.read_table(out / "b.parquet").num_rows == 20
    status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "[a].csv"), "--output", str(tmp_path / "one"))
    assert status == 0 and [p.name for p in (tmp_path / "one").iterdir()] == ["a.csv"]


def test_a_glob_that_matches_nothing_is_one_line_and_exit_2(capsys, tmp_path):
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "*.csv"), "--output", str(tmp_path / "o"))
    assert status == 2 and "matches no file" in err and err.count("\n") == 1


def test_dask_on_a_local_cluster_writes_what_one_process_writes(capsys, tmp_path):
    pytest.importorskip("distributed")
    (tmp_path / "a.csv").write_text(frames_csv(30))
    (tmp_path / "b.jsonl").write_text(loglines.jsonl_log(50))
    to_parquet(frames_csv(25), tmp_path / "c.parquet")
    pattern = str(tmp_path / "[abc].*")
    assert run(capsys, "decide", "--input", pattern, "--output", str(tmp_path / "one"))[0] == 1
    assert run(capsys, "decide", "--input", pattern, "--output", str(tmp_path / "many"), "--dask")[0] == 1
    for name in ("a.csv", "b.jsonl"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "many" / name).read_bytes()
    assert pq.read_table(tmp_path / "one" / "c.parquet") == pq.read_table(tmp_path / "many" / "c.parquet")


def test_an_unreachable_scheduler_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr("cli.cluster.CONNECT_TIMEOUT_S", 1)
    (tmp_path / "a.csv").write_text(frames_csv(3))
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "*.csv"), "--output", str(tmp_path / "o"),
                         "--dask", "tcp://127.0.0.1:1")
    assert status == 2 and "cannot reach the Dask scheduler" in err and err.count("\n") == 1


def test_columns_with_json_lines_output_is_a_usage_error(capsys, tmp_path):
    (tmp_path / "f.csv").write_text(frames_csv(3))
    status, _, err = run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output", str(tmp_path / "o.jsonl"),
                         "--columns", "masses")
    assert status == 2 and "--columns applies to CSV and Parquet" in err


def test_a_line_over_the_limit_is_its_rows_error_in_a_csv_as_in_a_stream(capsys, tmp_path, monkeypatch):
    from cli.io import frames

    monkeypatch.setattr(frames, "MAX_LINE_BYTES", 64)
    long = "0.1," + "9" * 100 + ",0.2,0.1"
    rows = ["t,obs1.Sp,obs1.Pa,obs1.Cy", "0,0.9,0.1,0.2", long, "1,0.9,0.1,0.2", long]
    (tmp_path / "f.csv").write_text("\n".join(rows[:-1]) + "\n" + long)  # the last without newline
    status, _, _ = run(capsys, "decide", "--input", str(tmp_path / "f.csv"), "--output", str(tmp_path / "o.jsonl"))
    out = jsonl(tmp_path / "o.jsonl")
    assert status == 1 and [r["line"] for r in out] == [2, 3, 4, 5]
    assert out[1]["error"] == out[3]["error"].replace("line 5", "line 3") == frames.long_line_error(3, 64)
    assert out[0]["decision"] == out[2]["decision"] == "Sp"
