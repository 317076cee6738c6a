"""``decide --input``: a log of frames in, its decisions out, block by block (SPEC section 12).

:func:`decide_log` reads one CSV, JSON Lines or Parquet input (:mod:`cli.io.blocks`),
decides it block by block with the sequence state carried across blocks
(:mod:`cli.io.columnar`) and writes CSV, JSON Lines or Parquet (:mod:`cli.io.writers`),
chosen by the output's extension, through :func:`cli.atomic.atomic_open` so a run that is
stopped leaves no half-written file. :func:`decide_logs` does the same for every file a glob
matches (each file its own sequence), one output per input in a folder, in this process or
on Dask (:mod:`cli.cluster`); the outputs are the same either way.
"""
from __future__ import annotations

import contextlib
import glob
import os
import stat
import sys
import tempfile
import threading
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, BinaryIO

from cli.errors import CliError, UsageError
from cli.io.blocks import (BLOCK_BYTES, BLOCK_ROWS, FrameBlock, csv_blocks, jsonl_blocks,
                           jsonl_width, parquet_blocks, parquet_layout)
from cli.io.columnar import BlockDecider
from cli.io.frames import detect_format
from cli.io.overlap import Background, prefetch
from cli.io.writers import (COLUMN_SETS, FORMATS, CsvBlockWriter, JsonlBlockWriter,
                            ParquetBlockWriter, result_rows)

__all__ = ["LogOptions", "input_format", "output_format", "is_glob", "decide_log",
           "decide_logs", "expand_inputs"]

_EXTENSIONS = {".csv": "csv", ".jsonl": "jsonl", ".ndjson": "jsonl", ".json": "jsonl",
               ".parquet": "parquet", ".pq": "parquet"}
_SUFFIX = {"csv": ".csv", "jsonl": ".jsonl", "parquet": ".parquet"}
#: JSON Lines blocks are smaller: each result row is about ten times its input line.
_JSONL_BLOCK_BYTES = 2 << 20


@dataclass(frozen=True)
class LogOptions:
    """How to decide a log: sequence options, output columns and block sizes."""

    dwell: int = 1
    previous: str | None = None
    tolerance: float = 1e-6
    columns: str = "decision"
    block_bytes: int = BLOCK_BYTES
    block_rows: int = BLOCK_ROWS


def is_glob(text: str) -> bool:
    """Whether ``--input`` is a pattern (``*``, ``?`` or ``[``), SPEC section 12."""
    return any(c in text for c in "*?[")


def input_format(path: str, head: bytes = b"") -> str:
    """``csv``, ``jsonl`` or ``parquet``: by extension, else by the first bytes."""
    suffix = Path(path).suffix.lower()
    if suffix in _EXTENSIONS:
        return _EXTENSIONS[suffix]
    if head.startswith(b"PAR1"):
        return "parquet"
    return detect_format(path, head)


def output_format(path: str) -> str:
    """The output format by extension: ``.csv``, ``.parquet``/``.pq``, else JSON Lines."""
    return {"csv": "csv", "parquet": "parquet"}.get(_EXTENSIONS.get(Path(path).suffix.lower(), ""),
                                                    "jsonl")


@contextlib.contextmanager
def _source(source: str, name: str) -> Iterator[BinaryIO]:
    if source == "-":
        yield sys.stdin.buffer
        return
    try:
        stream = open(source, "rb")
    except OSError as exc:
        raise CliError(f"{name}: cannot read: {exc.strerror or exc}") from None
    with stream:
        yield stream


@contextlib.contextmanager
def _seekable(stream: BinaryIO) -> Iterator[BinaryIO]:
    """``stream``, spooled to a temporary file first when it cannot seek (stdin)."""
    try:
        seekable = stream.seekable()
    except (OSError, ValueError):
        seekable = False
    if seekable:
        yield stream
        return
    with tempfile.TemporaryFile() as spool:
        while True:
            data = stream.read(1 << 20)
            if not data:
                break
            spool.write(data)
        spool.seek(0)
        yield spool


def _head(stream: BinaryIO) -> bytes:
    peek = getattr(stream, "peek", None)
    return peek(64)[:64] if peek is not None else b""


def decide_log(pipeline: Any, source: str, target: str, options: LogOptions = LogOptions(),
               fmt: str | None = None, progress: bool = True, viewer: Any = None) -> tuple[int, int]:
    """Decide every frame of ``source`` into ``target`` (``-`` = stdin/stdout); returns
    (rows answered, bad rows). A file that cannot be read at all, or has no frame, raises
    :class:`CliError` (exit status 2) before any output is made. ``viewer``: a
    :class:`cli.report.viewer.Viewer` that also receives the result rows (up to its limit)."""
    if options.columns not in COLUMN_SETS:
        raise UsageError(f"--columns {options.columns}: expected one of {', '.join(COLUMN_SETS)}")
    name = "--input " + ("<stdin>" if source == "-" else source)
    out_fmt = fmt or ("jsonl" if target == "-" else output_format(target))
    if out_fmt == "parquet" and target == "-":
        raise UsageError("--output -: Parquet cannot go to stdout; give a file name")
    hypotheses = pipeline.hypotheses
    # CSV/Parquet with the slim columns (SPEC section 12) show no mass: decisions only
    masses = out_fmt == "jsonl" or options.columns != "decision" or viewer is not None
    decider = BlockDecider(pipeline, options.dwell, options.previous, options.tolerance,
                           masses=masses)
    warm = threading.Thread(target=pipeline.prepare_batch, kwargs={"masses": masses},
                            name="dsmt-grasp-warm", daemon=True)
    warm.start()  # numba's import and cache load while the input is opened and read
    with _source(source, name) as raw:
        in_fmt = input_format(source if source != "-" else "", _head(raw))
        with contextlib.ExitStack() as stack:
            if in_fmt == "parquet" and source != "-" and _regular(raw):
                stream: Any = source  # pyarrow reads the file itself, without the GIL
            elif in_fmt == "parquet" or (in_fmt == "jsonl" and out_fmt != "jsonl"
                                         and options.columns != "decision"):
                stream = stack.enter_context(_seekable(raw))
            else:
                stream = raw
            need_width = out_fmt != "jsonl" and options.columns != "decision"
            blocks, width, total = _blocks(stream, in_fmt, name, hypotheses, options,
                                           need_width)
            blocks = stack.enter_context(contextlib.closing(prefetch(blocks)))
            first = next(blocks, None)  # a bad header or an empty file fails before any output
            if first is None:
                raise CliError(f"{name}: empty file; expected one frame per line (CSV with a "
                               "header t," + ",".join(f"obs1.{h}" for h in hypotheses)
                               + ",... or JSON Lines) or a Parquet file with rows")
            warm.join()
            return _write(decider, _chain(first, blocks), target, out_fmt, options.columns,
                          width, raw if progress else None, viewer, total)


def _regular(stream: BinaryIO) -> bool:
    """Whether ``stream`` is a regular file (which pyarrow can open by its name and seek)."""
    try:
        return stat.S_ISREG(os.fstat(stream.fileno()).st_mode)
    except (OSError, ValueError, AttributeError):
        return False


def _chain(first: FrameBlock, rest: Iterator[FrameBlock]) -> Iterator[FrameBlock]:
    yield first
    yield from rest


def _blocks(stream: Any, fmt: str, name: str, hypotheses: Any, options: LogOptions,
            need_width: bool) -> tuple[Iterator[FrameBlock], int, int | None]:
    """The blocks, the observer count of the output's columns and the row count when the
    input knows it (Parquet)."""
    if fmt == "csv":
        layout, blocks = csv_blocks(stream, name, hypotheses, options.block_bytes)
        return blocks, len(layout.observers), None
    if fmt == "parquet":
        handle, layout = parquet_layout(stream, name, hypotheses)
        return (parquet_blocks(handle, layout, name, options.block_rows), len(layout.observers),
                handle.metadata.num_rows)
    width = 0
    if need_width:  # the columns depend on the largest observer count: a first pass
        at = stream.tell()
        width = jsonl_width(stream, hypotheses)
        stream.seek(at)
    return jsonl_blocks(stream, name, hypotheses, options.block_rows,
                        min(options.block_bytes, _JSONL_BLOCK_BYTES)), width, None


def _write(decider: BlockDecider, blocks: Iterator[FrameBlock], target: str, fmt: str,
           columns: str, width: int, stream: BinaryIO | None, viewer: Any = None,
           total: int | None = None) -> tuple[int, int]:
    """Decide ``blocks`` into ``target``: the blocks come from a reading thread
    (:func:`cli.io.overlap.prefetch`), the answers go to a writing thread
    (:class:`cli.io.overlap.Background`), the batch kernel runs here on one core. The
    progress bar follows the bytes read, or the rows of ``total`` (Parquet)."""
    from cli.atomic import atomic_open, atomic_path

    rows = bad = 0
    bar = _progress(stream)
    try:
        with contextlib.ExitStack() as stack:
            if fmt == "parquet":
                path = stack.enter_context(atomic_path(target))
                writer: Any = ParquetBlockWriter(str(path), decider, columns, width)
            else:
                if target == "-":
                    sys.stdout.flush()
                binary: IO[bytes] = (sys.stdout.buffer if target == "-" else stack.enter_context(
                    atomic_open(target, "wb")))
                writer = (CsvBlockWriter(binary, decider, columns, width) if fmt == "csv"
                          else JsonlBlockWriter(binary, decider))
            stack.enter_context(_kernel_threads(1))
            with Background(writer.write) as sink:
                for block in blocks:
                    result = decider.decide(block)
                    sink.put(result)
                    if viewer is not None:
                        _show(viewer, decider, result)
                    rows += len(result)
                    bad += len(result.errors)
                    if bar is not None:
                        done = stream.tell() if total is None else bar.total * rows // max(total, 1)
                        bar.advance(f"{rows} frames", steps=done - bar.done)
            writer.close()
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise CliError(f"--output {target}: cannot write: {exc.strerror or exc}") from None
    finally:
        if bar is not None:
            bar.close()
    return rows, bad


@contextlib.contextmanager
def _kernel_threads(count: int) -> Iterator[None]:
    """numba's parallel loops on ``count`` threads of this thread while in the block (the
    setting is per thread), when numba is loaded: the reading and writing threads have the
    other core."""
    numba = sys.modules.get("numba")
    if numba is None:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(min(count, before))
    try:
        yield
    finally:
        numba.set_num_threads(before)


def _show(viewer: Any, decider: BlockDecider, result: Any) -> None:
    """Give the viewer the block's result rows, as JSON Lines would carry them, while it
    takes more (beyond its limit it only counts them)."""
    from cli.report.viewer import MAX_FRAMES

    room = MAX_FRAMES - len(viewer)
    for row in result_rows(decider, result, max(room, 0)):
        viewer.add(row)
    if room < len(result):
        viewer.dropped += len(result) - max(room, 0)


def _progress(stream: BinaryIO | None) -> Any:
    """A progress bar by bytes read, when stderr is a terminal and the input a file."""
    if stream is None or stream is sys.stdin.buffer:
        return None
    from cli.progress import Progress

    try:
        size = os.fstat(stream.fileno()).st_size
    except (OSError, ValueError, AttributeError):
        return None
    bar = Progress(size, "decide", percent=True)
    return bar if size and bar.enabled else None


# -- many files -------------------------------------------------------------------------------------
def expand_inputs(pattern: str) -> list[str]:
    """The files ``--input`` names: a glob's matches (sorted), or a folder's Parquet files
    (a Parquet dataset); none is a one-line :class:`CliError`."""
    if os.path.isdir(pattern):
        files = sorted(str(p) for p in Path(pattern).iterdir()
                       if p.suffix.lower() in (".parquet", ".pq") and p.is_file())
        if not files:
            raise CliError(f"--input {pattern}: a folder without .parquet files; expected a "
                           "Parquet dataset or a glob such as 'logs/*.csv'")
        return files
    files = sorted(p for p in glob.glob(pattern) if os.path.isfile(p))
    if not files:
        raise CliError(f"--input {pattern}: the pattern matches no file; expected e.g. "
                       "'logs/*.csv' (quote it so the shell does not expand it)")
    return files


def decide_logs(run_options: Mapping[str, Any], pattern: str, out_dir: str,
                options: LogOptions = LogOptions(), fmt: str | None = None,
                dask: bool = False, address: str | None = None) -> tuple[int, int]:
    """Decide every file ``pattern`` names into ``out_dir`` (created), one output per input
    under its file name in ``fmt`` (default: the input's format); on Dask when ``dask``.

    ``run_options`` are the pipeline's command-line options (see
    :func:`cli.params.pipeline_from_args`), so each worker builds the same pipeline.
    Returns the total (rows, bad rows)."""
    if fmt is not None and fmt not in FORMATS:
        raise UsageError(f"--format {fmt}: expected one of {', '.join(FORMATS)}")
    files = expand_inputs(pattern)
    folder = Path(out_dir)
    if folder.exists() and not folder.is_dir():
        raise CliError(f"--output {out_dir}: not a folder; with a glob --output names a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CliError(f"--output {out_dir}: cannot create the folder: {exc.strerror or exc}") from None
    jobs, seen = [], {}
    for source in files:
        kind = fmt or input_format(source, _file_head(source))
        target = str(folder / (Path(source).stem + _SUFFIX[kind]))
        if target in seen:
            raise CliError(f"--input {pattern}: {seen[target]} and {source} would both be "
                           f"written to {target}; expected distinct file names")
        seen[target] = source
        jobs.append((source, target, kind))
    if dask:
        from cli.cluster import client, map_ordered

        with client(address) as dask_client:
            results = map_ordered(dask_client, _decide_job, jobs,
                                  run_options=dict(run_options), options=options)
    else:
        results = [_decide_job(job, run_options=run_options, options=options) for job in jobs]
    return sum(r[0] for r in results), sum(r[1] for r in results)


def _file_head(path: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read(64)
    except OSError:
        return b""


_PIPELINES: dict[str, Any] = {}


def _decide_job(job: tuple[str, str, str], run_options: Mapping[str, Any],
                options: LogOptions) -> tuple[int, int]:
    """One file of :func:`decide_logs` (runs on a Dask worker too): the pipeline is built
    from the options once per process."""
    import argparse

    from cli.pipeline.params import pipeline_from_args

    key = repr(sorted(run_options.items()))
    pipeline = _PIPELINES.get(key)
    if pipeline is None:
        pipeline = _PIPELINES[key] = pipeline_from_args(argparse.Namespace(**run_options))
    source, target, kind = job
    return decide_log(pipeline, source, target, options, fmt=kind, progress=False)
