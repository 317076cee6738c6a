"""End-to-end speed of ``decide --input`` on generated logs (issue 12, SPEC section 12).

:func:`write_log` writes a log of the paper's scenario (two observers, ``t`` repeating over
10 s) as CSV, JSON Lines or Parquet; :func:`log_rows_per_s` times reading, deciding and
writing it (:func:`cli.io.logs.decide_log`, default columns, output in the input's format) and
reports rows per second of wall time and of CPU time; :func:`command_rows_per_s` times the
whole command in a fresh process, start-up included. ``bench --json`` adds
``csv_rows_per_s``, ``parquet_rows_per_s``, ``jsonl_rows_per_s`` and
``parquet_command_rows_per_s`` (:func:`figures`).

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> write_log(folder / "log.csv", 3).read_text().splitlines()[0]
't,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy'
>>> log_rows_per_s(folder / "log.csv", folder / "out.csv")["rows"]
3
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["LOG_ROWS", "write_log", "log_rows_per_s", "command_rows_per_s", "figures"]

#: Rows of the generated logs of ``bench --json``.
LOG_ROWS = 1_000_000
_FORMATS = {"csv": ".csv", "parquet": ".parquet", "jsonl": ".jsonl"}


def _columns(rows: int, hypotheses: tuple[str, ...]) -> tuple[list[str], np.ndarray, np.ndarray]:
    from cli.bench import scenario_truths

    truths = scenario_truths(rows)  # (rows, 2, 3)
    t = np.round((np.arange(rows) % 1001) * 0.01, 9)
    names = [f"obs{k}.{h}" for k in range(1, truths.shape[1] + 1) for h in hypotheses]
    return names, t, np.round(truths.reshape(rows, -1), 6)


def write_log(path: str | Path, rows: int, hypotheses: tuple[str, ...] = ("Sp", "Pa", "Cy"),
              block: int = 200_000) -> Path:
    """A log of ``rows`` frames of the paper's scenario, in the format of ``path``'s extension."""
    import pyarrow as pa

    path = Path(path)
    kind = {v: k for k, v in _FORMATS.items()}[path.suffix.lower()]
    names, t, values = _columns(rows, hypotheses)
    if kind == "parquet":
        import pyarrow.parquet as pq

        table = pa.table({"t": t, **{n: values[:, i] for i, n in enumerate(names)}})
        pq.write_table(table, path, row_group_size=block)
        return path
    with open(path, "w", encoding="utf-8") as out:
        if kind == "csv":
            out.write(",".join(["t", *names]) + "\n")
        for a in range(0, rows, block):
            b = min(rows, a + block)
            cells = [list(map(repr, t[a:b].tolist()))]
            cells += [list(map(repr, values[a:b, i].tolist())) for i in range(values.shape[1])]
            if kind == "csv":
                out.write("\n".join(map(",".join, zip(*cells))) + "\n")
            else:
                n = len(hypotheses)
                count = values.shape[1] // n
                lines = []
                for row in zip(*cells):
                    obs = ", ".join("[" + ", ".join(row[1 + k * n:1 + (k + 1) * n]) + "]"
                                    for k in range(count))
                    lines.append(f'{{"t": {row[0]}, "observers": [{obs}]}}')
                out.write("\n".join(lines) + "\n")
    return path


def log_rows_per_s(source: str | Path, target: str | Path, pipeline: Any = None) -> dict[str, float]:
    """Decide ``source`` into ``target`` once: rows, seconds (wall, CPU) and rows per second."""
    from cli.io.logs import decide_log
    from cli.pipeline import Pipeline

    pipeline = pipeline or Pipeline()
    wall, cpu = time.perf_counter(), time.process_time()
    rows, _ = decide_log(pipeline, str(source), str(target), progress=False)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return {"rows": rows, "seconds": wall, "cpu_seconds": cpu, "rows_per_s": rows / wall}


def command_rows_per_s(source: str | Path, target: str | Path, repeats: int = 2) -> dict[str, float]:
    """The whole ``dsmt-grasp decide --input SOURCE --output TARGET`` in a fresh process,
    start-up included (SPEC section 12's measure): the best wall time of ``repeats`` runs
    and the CPU time (user + system) of that run."""
    import resource
    import subprocess
    import sys

    best: dict[str, float] = {}
    rows = 0
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.perf_counter()
        subprocess.run([sys.executable, "-m", "cli.main", "decide", "--input", str(source),
                        "--output", str(target)], check=True, capture_output=True)
        wall = time.perf_counter() - wall
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        if not best or wall < best["seconds"]:
            best = {"seconds": wall, "cpu_seconds": cpu}
    if str(source).endswith((".parquet", ".pq")):
        import pyarrow.parquet as pq

        rows = pq.ParquetFile(str(source)).metadata.num_rows
    else:
        with open(source, "rb") as f:
            rows = sum(block.count(b"\n") for block in iter(lambda: f.read(1 << 20), b""))
        rows -= str(source).endswith(".csv")  # the header
    return {"rows": rows, **best, "rows_per_s": rows / best["seconds"]}


def figures(rows: int = LOG_ROWS) -> dict[str, float]:
    """``csv_rows_per_s``, ``parquet_rows_per_s``, ``jsonl_rows_per_s`` (wall time, in process,
    after one warm-up) on generated logs of ``rows`` frames, plus the CPU-time rates; and
    ``parquet_command_rows_per_s``: the whole command in a fresh process on a Parquet log of
    five times ``rows`` frames (SPEC section 12's target: 1,000,000 rows/s for 5,000,000
    rows, start-up included), with its CPU seconds."""
    from cli.pipeline import Pipeline

    pipeline = Pipeline()
    out: dict[str, float] = {"log_rows": rows}
    with tempfile.TemporaryDirectory(prefix="dsmt-bench-logs-") as folder:
        for kind, suffix in _FORMATS.items():
            source = write_log(Path(folder) / f"log{suffix}", rows)
            target = Path(folder) / f"out{suffix}"
            log_rows_per_s(write_log(Path(folder) / f"warm{suffix}", 1000), target, pipeline)
            figure = log_rows_per_s(source, target, pipeline)
            out[f"{kind}_rows_per_s"] = figure["rows_per_s"]
            out[f"{kind}_rows_per_cpu_s"] = figure["rows"] / max(figure["cpu_seconds"], 1e-9)
            source.unlink()
            target.unlink()
        source = write_log(Path(folder) / "big.parquet", 5 * rows)
        command = command_rows_per_s(source, Path(folder) / "big-out.parquet")
        out["parquet_command_rows"] = command["rows"]
        out["parquet_command_rows_per_s"] = command["rows_per_s"]
        out["parquet_command_cpu_seconds"] = command["cpu_seconds"]
    return out
