"""``decide --input`` on the columnar path answers every row exactly as the row-by-row path of
``main`` did (SPEC sections 7 and 12): same decisions, same error messages, in order, nothing
lost, whatever the block size (bad rows sit at and around the block boundaries)."""
from __future__ import annotations

import csv
import gzip
import io
import json
from pathlib import Path

import pytest

import loglines
from cli.io.logs import LogOptions, decide_log
from cli.main import main
from cli.pipeline import Pipeline

GOLDEN = Path(__file__).parent / "golden"


def golden(name: str) -> str:
    return gzip.decompress((GOLDEN / f"{name}.gz").read_bytes()).decode("utf-8")


@pytest.fixture(scope="module")
def logs(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("logs")
    (folder / "log.csv").write_text(loglines.csv_log())
    (folder / "log.jsonl").write_text(loglines.jsonl_log())
    return folder


@pytest.fixture(scope="module")
def pipeline() -> Pipeline:
    return Pipeline()


# byte blocks for CSV (a few lines to a whole file), row blocks for JSON Lines
SIZES = [(200, 3), (700, 7), (4096, 64), (1 << 23, 4096)]


@pytest.mark.parametrize("block_bytes,block_rows", SIZES)
@pytest.mark.parametrize("source,dwell,previous,expected", [
    ("log.csv", 1, None, "out_csv.jsonl"), ("log.jsonl", 1, None, "out_jsonl.jsonl"),
    ("log.csv", 3, None, "out_csv_dwell3.jsonl"), ("log.jsonl", 2, "Pa", "out_jsonl_dwell2.jsonl")])
def test_json_lines_output_is_byte_identical_to_mains(logs, pipeline, tmp_path, source, dwell, previous,
                                                       expected, block_bytes, block_rows):
    target = tmp_path / "out.jsonl"
    options = LogOptions(dwell=dwell, previous=previous, block_bytes=block_bytes, block_rows=block_rows)
    rows, bad = decide_log(pipeline, str(logs / source), str(target), options)
    want = golden(expected)
    assert target.read_text() == want
    assert rows == want.count("\n") and bad == want.count('"error"') > 0


@pytest.mark.parametrize("block_bytes,block_rows", SIZES[:2])
@pytest.mark.parametrize("source,expected", [("log.csv", "out_csv.csv"), ("log.jsonl", "out_jsonl.csv")])
def test_csv_output_has_mains_cells_in_every_column_main_wrote(logs, pipeline, tmp_path, source, expected,
                                                               block_bytes, block_rows):
    target = tmp_path / "out.csv"
    decide_log(pipeline, str(logs / source), str(target),
               LogOptions(columns="all", block_bytes=block_bytes, block_rows=block_rows))
    old = list(csv.DictReader(io.StringIO(golden(expected))))
    new = list(csv.DictReader(io.StringIO(target.read_text())))
    assert len(new) == len(old)
    for before, after in zip(old, new):
        assert {k: after[k] for k in before} == before


def test_the_command_writes_the_same_and_exits_1_for_bad_rows(logs, tmp_path):
    target = tmp_path / "out.jsonl"
    status = main(["decide", "--input", str(logs / "log.csv"), "--output", str(target)])
    assert status == 1 and target.read_text() == golden("out_csv.jsonl")


def test_default_csv_columns_are_the_slim_set_of_spec_12(logs, tmp_path):
    target = tmp_path / "out.csv"
    main(["decide", "--input", str(logs / "log.csv"), "--output", str(target)])
    rows = list(csv.DictReader(io.StringIO(target.read_text())))
    assert list(rows[0]) == ["line", "t", "outcome", "decision", "shape", "grasp", "family", "step", "error"]
    old = {int(r["line"]): r for r in csv.DictReader(io.StringIO(golden("out_csv.csv")))}
    for row in rows:
        assert row == {k: old[int(row["line"])][k] for k in row}


def test_every_golden_row_is_json_with_line_numbers_in_order():
    lines = [json.loads(x)["line"] for x in golden("out_jsonl.jsonl").splitlines()]
    assert lines == list(range(1, loglines.ROWS + 1))
