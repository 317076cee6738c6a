"""Reading, deciding and writing on threads (cli.io.overlap): the order is kept, an error
in a thread is raised in the caller where it happened, and a run that fails midway leaves
no output (SPEC section 12)."""
from __future__ import annotations

import threading

import pytest

from cli.errors import CliError
from cli.io import writers
from cli.io.logs import LogOptions, decide_log
from cli.io.overlap import Background, prefetch
from cli.pipeline import Pipeline


def _threads() -> set[str]:
    return {t.name for t in threading.enumerate() if t.name.startswith("dsmt-grasp-")}


def test_prefetch_gives_every_item_in_order():
    assert list(prefetch(iter(range(100)), depth=3)) == list(range(100))
    assert not _threads()


def test_an_error_of_the_source_comes_after_the_items_before_it():
    def items():
        yield from range(5)
        raise ValueError("row 6 is bad")

    got = []
    with pytest.raises(ValueError, match="row 6 is bad"):
        for item in prefetch(items()):
            got.append(item)
    assert got == [0, 1, 2, 3, 4]
    assert not _threads()


def test_stopping_early_stops_the_reading_thread():
    made = []

    def items():
        for i in range(1000):
            made.append(i)
            yield i

    stream = prefetch(items(), depth=2)
    assert next(stream) == 0
    stream.close()
    assert not _threads()
    assert len(made) < 10  # it read a few blocks ahead, not the whole input


def test_background_writes_in_order_and_raises_a_write_error():
    out = []
    with Background(out.append) as sink:
        for i in range(50):
            sink.put(i)
    assert out == list(range(50))

    def write(item):
        if item == 3:
            raise OSError("disk full")
        out.append(item)

    out.clear()
    with pytest.raises(OSError, match="disk full"):
        with Background(write) as sink:
            for i in range(20):
                sink.put(i)
    assert out == [0, 1, 2]
    assert not _threads()


def test_an_error_in_the_caller_drops_the_queued_writes():
    out = []
    with pytest.raises(KeyError):
        with Background(out.append) as sink:
            sink.put(1)
            raise KeyError("stop")
    assert out in ([], [1])
    assert not _threads()


@pytest.mark.parametrize("suffix", [".parquet", ".csv", ".jsonl"])
def test_a_write_that_fails_midway_leaves_no_output(tmp_path, monkeypatch, suffix):
    from cli.bench_logs import write_log

    source = write_log(tmp_path / "log.parquet", 3000)
    target = tmp_path / f"out{suffix}"
    kind = {".parquet": writers.ParquetBlockWriter, ".csv": writers.CsvBlockWriter,
            ".jsonl": writers.JsonlBlockWriter}[suffix]
    calls = []
    original = kind.write

    def failing(self, block):
        calls.append(len(block))
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        original(self, block)

    monkeypatch.setattr(kind, "write", failing)
    with pytest.raises(CliError, match="cannot write: No space left on device"):
        decide_log(Pipeline(), str(source), str(target), LogOptions(block_rows=1000),
                   progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.parquet"]
    assert not _threads()


def test_a_parquet_read_error_midway_leaves_no_output(tmp_path, monkeypatch):
    from cli.bench_logs import write_log
    from cli.io import blocks

    source = write_log(tmp_path / "log.parquet", 3000)
    made = blocks._block_of_columns

    def failing(first, *args, **kwargs):
        if first > 1000:
            raise blocks.FramesFormatError("--input log.parquet: the Parquet data cannot be read")
        return made(first, *args, **kwargs)

    monkeypatch.setattr(blocks, "_block_of_columns", failing)
    with pytest.raises(CliError, match="cannot be read"):
        decide_log(Pipeline(), str(source), str(tmp_path / "out.parquet"),
                   LogOptions(block_rows=1000), progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.parquet"]


def test_parquet_from_stdin_or_a_pipe_reads_like_the_file(tmp_path, monkeypatch):
    import io
    import os

    from cli.bench_logs import write_log

    source = write_log(tmp_path / "log.parquet", 2500)
    want = tmp_path / "want.parquet"
    decide_log(Pipeline(), str(source), str(want), LogOptions(block_rows=1000), progress=False)
    stdin = io.BufferedReader(io.BytesIO(source.read_bytes()))  # peekable, as a real stdin
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(stdin))
    decide_log(Pipeline(), "-", str(tmp_path / "stdin.parquet"), LogOptions(block_rows=1000),
               progress=False)
    assert (tmp_path / "stdin.parquet").read_bytes() == want.read_bytes()
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    feeder = threading.Thread(target=lambda: fifo.write_bytes(source.read_bytes()))
    feeder.start()
    decide_log(Pipeline(), str(fifo), str(tmp_path / "pipe.parquet"), LogOptions(block_rows=1000),
               progress=False)
    feeder.join()
    assert (tmp_path / "pipe.parquet").read_bytes() == want.read_bytes()
