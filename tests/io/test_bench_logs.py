"""``bench --json`` measures ``decide --input`` end to end on generated logs (issue 12, item 4)."""
from __future__ import annotations

import csv
import io

from cli import bench_logs
from cli.main import main


def test_generated_logs_decide_in_every_format_with_rates(tmp_path):
    figures = bench_logs.figures(500)
    for kind in ("csv", "parquet", "jsonl"):
        assert figures[f"{kind}_rows_per_s"] > 0 and figures[f"{kind}_rows_per_cpu_s"] > 0
    # the whole command in a fresh process, start-up included, on five times the rows
    assert figures["parquet_command_rows"] == 2500
    assert figures["parquet_command_rows_per_s"] > 0 and figures["parquet_command_cpu_seconds"] > 0


def test_a_generated_log_reads_back_as_the_papers_scenario(tmp_path):
    path = bench_logs.write_log(tmp_path / "log.csv", 1002)
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    assert len(rows) == 1002 and rows[7]["t"] == "0.07" and rows[1001]["t"] == "0.0"
    assert main(["decide", "--input", str(path), "--output", str(tmp_path / "o.csv")]) == 0
    decided = list(csv.DictReader(io.StringIO((tmp_path / "o.csv").read_text())))
    assert [r["decision"] for r in decided[:7]] == [""] * 7 and decided[7]["decision"]  # first at 0.07 s


def test_bench_json_has_the_log_rates(capsys):
    import json

    assert main(["bench", "--json", "--frames", "300", "--calls", "50"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert {"csv_rows_per_s", "parquet_rows_per_s", "jsonl_rows_per_s"} <= set(figures)
