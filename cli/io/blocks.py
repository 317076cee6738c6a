"""Frames in blocks of columns: CSV, JSON Lines and Parquet (SPEC section 12).

A long log is read as a sequence of :class:`FrameBlock`: numpy columns (line numbers, ``t``,
the observer truths ``(B, O, n)``, the ``object`` values) for the rows the batch path can
decide at once, plus a :class:`~cli.io.frames.FrameRecord` for every other row (a bad row,
a reset, fused masses, an observer given as a mapping, another observer count), which the
single-frame path answers exactly as it answers a stream line. Memory is bounded by the
block size whatever the file's length.

- *CSV*: lines are cut into blocks of whole lines (:data:`BLOCK_BYTES`); pyarrow parses a
  block's cells into floats in one call. Where pyarrow refuses a block (a cell that is not
  a number, a blank line, a row of another width, a line that is not UTF-8), the block is
  halved until the refusing lines are found, and those lines are read by
  :func:`cli.io.frames.csv_record`, the row-by-row reader: so every bad row gets today's
  message, in order, at any block boundary. Numbers that parse but cannot be truths (NaN,
  infinity, outside [0, 1], an observer partly empty) go the same way.
- *Parquet*: pyarrow reads the columns ``t``, ``obsK.ID`` (numbers) and ``object`` in
  batches of :data:`BLOCK_ROWS` rows; ``line`` is the 1-based row number; a null is an empty
  cell. A file without the columns, or with columns of other types, is refused up front.
- *JSON Lines*: each physical line is parsed by :func:`cli.io.frames.parse_json_frame`
  (the ``stream`` reader); plain frames of the block's observer count become columns.

Column names come from the pipeline's frame (its hypothesis ids), never from literals here.
"""
from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, BinaryIO

import numpy as np

from cli.io.frames import (CsvLayout, FrameRecord, FramesFormatError, csv_header,
                           csv_layout, csv_record, long_line_error, parse_json_frame,
                           physical_lines)

__all__ = ["BLOCK_BYTES", "BLOCK_ROWS", "FrameBlock", "csv_blocks", "jsonl_blocks",
           "parquet_blocks", "parquet_layout"]

#: Bytes of CSV read per block (whole lines).
BLOCK_BYTES = 8 << 20
#: Rows per block of Parquet and JSON Lines.
BLOCK_ROWS = 131072
#: Below this many lines a refused CSV piece is read row by row instead of halved again.
_SMALL = 16
_NULLS = ["", "null", "NULL", "Null"]


@dataclass
class FrameBlock:
    """Consecutive input rows as columns.

    ``line`` (B,) physical line (or Parquet row) numbers; ``t`` (B,) with NaN for no time;
    ``truths`` (B, O, n) with a NaN row for a missing observer; ``obj`` (B,) the ``object``
    values or ``None`` when the input has none; ``records`` the rows for the single-frame
    path, by position in the block (their columns hold placeholders).
    """

    line: np.ndarray
    t: np.ndarray
    truths: np.ndarray
    obj: np.ndarray | None = None
    records: dict[int, FrameRecord] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.line)

    @classmethod
    def of_records(cls, records: Sequence[FrameRecord], width: int, n: int,
                   with_obj: bool = False) -> FrameBlock:
        """A block of rows that all go the single-frame way."""
        count = len(records)
        obj = np.array([r.obj for r in records], dtype=object) if with_obj else None
        return cls(np.array([r.line for r in records], dtype=np.int64), np.full(count, np.nan),
                   np.full((count, width, n), np.nan), obj, dict(enumerate(records)))

    @staticmethod
    def concat(blocks: Sequence[FrameBlock]) -> FrameBlock:
        """One block of ``blocks`` in order (their widths agree)."""
        if len(blocks) == 1:
            return blocks[0]
        records: dict[int, FrameRecord] = {}
        offset = 0
        for b in blocks:
            records.update({offset + i: r for i, r in b.records.items()})
            offset += len(b)
        with_obj = any(b.obj is not None for b in blocks)
        obj = (np.concatenate([b.obj if b.obj is not None else np.full(len(b), None, dtype=object)
                               for b in blocks]) if with_obj else None)
        return FrameBlock(np.concatenate([b.line for b in blocks]),
                          np.concatenate([b.t for b in blocks]),
                          np.concatenate([b.truths for b in blocks]), obj, records)


# -- columns to a block -------------------------------------------------------------------------
def _column(array: Any) -> tuple[np.ndarray, np.ndarray | None]:
    """A numeric arrow column as float64 values (NaN where null) and its null mask (``None``
    when it has no null)."""
    import pyarrow as pa

    if isinstance(array, pa.ChunkedArray):
        array = array.combine_chunks()
    if not pa.types.is_float64(array.type):
        import pyarrow.compute as pc  # only here: its import costs a tenth of a second

        array = pc.cast(array, pa.float64())
    if array.null_count == 0:
        return array.to_numpy(zero_copy_only=False), None
    nulls = array.is_null().to_numpy(zero_copy_only=False)
    return np.array(array.to_numpy(zero_copy_only=False), dtype=np.float64), nulls


def _block_of_columns(first: int, count: int, layout: CsvLayout, columns: dict[int, Any],
                      row_record: Any, also_bad: np.ndarray | None = None) -> FrameBlock:
    """A :class:`FrameBlock` from arrow columns by header index; rows whose values cannot be
    truths go to ``row_record(i)`` (the row-by-row reader of that row)."""
    n = len(layout.hypotheses)
    width = len(layout.observers)
    truths = np.empty((count, width, n))
    nulls: np.ndarray | None = None
    clean = count > 0  # no null and every value in [0, 1]: nothing to check row by row
    for k, indices in enumerate(layout.observers):
        for j, index in enumerate(indices):
            values, null = _column(columns[index])
            truths[:, k, j] = values
            if null is not None:
                if nulls is None:
                    nulls = np.zeros((count, width, n), dtype=bool)
                nulls[:, k, j] = null
                clean = False
    if clean:
        with np.errstate(invalid="ignore"):
            clean = 0.0 <= truths.min() and truths.max() <= 1.0  # False for a NaN
    if clean:
        bad = np.zeros(count, dtype=bool)
    else:
        if nulls is None:
            nulls = np.zeros((count, width, n), dtype=bool)
        missing = nulls.all(axis=2)
        with np.errstate(invalid="ignore"):
            inside = (truths >= 0.0) & (truths <= 1.0)
        bad = ((nulls.any(axis=2) & ~missing) | (~missing & ~inside.all(axis=2))).any(axis=1)
        truths[missing] = np.nan
    if layout.t_index is not None:
        t, t_null = _column(columns[layout.t_index])
        if t_null is not None or not np.isfinite(t.sum()):
            t = np.array(t, dtype=np.float64)
            if t_null is None:
                t_null = np.zeros(count, dtype=bool)
            bad |= ~t_null & ~np.isfinite(t)
            t[t_null] = np.nan
    else:
        t = np.full(count, np.nan)
    if also_bad is not None:
        bad |= also_bad
    obj = None
    if layout.obj_index is not None:
        column = columns[layout.obj_index]
        obj = np.asarray(column.to_pylist() if hasattr(column, "to_pylist") else column, dtype=object)
    records = {int(i): row_record(int(i)) for i in np.flatnonzero(bad)}
    return FrameBlock(np.arange(first, first + count, dtype=np.int64), t, truths, obj, records)


# -- CSV ----------------------------------------------------------------------------------------
def csv_blocks(stream: BinaryIO, name: str, hypotheses: Sequence[str],
               block_bytes: int = BLOCK_BYTES) -> tuple[CsvLayout, Iterator[FrameBlock]]:
    """The layout of a CSV stream (its header read now: a bad header raises
    :class:`FramesFormatError`) and its blocks, lazily."""
    lines = physical_lines(stream)
    layout, blank = csv_header(lines, name, hypotheses)
    header_line = len(blank) + 1  # the first non-blank line
    return layout, _csv_block_iter(stream, layout, blank, header_line + 1, block_bytes)


def _csv_block_iter(stream: BinaryIO, layout: CsvLayout, blank: list[int], first: int,
                    block_bytes: int) -> Iterator[FrameBlock]:
    n, width = len(layout.hypotheses), len(layout.observers)
    with_obj = layout.obj_index is not None
    if blank:
        yield FrameBlock.of_records([FrameRecord(b, error=layout.blank_error) for b in blank],
                                    width, n, with_obj)
    number = first
    for chunk in _line_chunks(stream, block_bytes):
        if isinstance(chunk, int):  # a line over the limit, drained
            yield FrameBlock.of_records([FrameRecord(number, error=long_line_error(number, chunk))],
                                        width, n, with_obj)
            number += 1
            continue
        count = chunk.count(b"\n") + (0 if chunk.endswith(b"\n") else 1)
        yield _csv_piece(chunk, number, count, layout)
        number += count


def _line_chunks(stream: BinaryIO, size: int) -> Iterator[bytes | int]:
    """Whole lines of ``stream`` in pieces of about ``size`` bytes; a line longer than
    :data:`MAX_LINE_BYTES` is drained and given as that limit (an int)."""
    from cli.io import frames

    limit = frames.MAX_LINE_BYTES  # read now: a test may lower it
    rest = b""
    while True:
        data = stream.read(size)
        if not data:
            if rest:
                yield from _without_long_lines(rest, limit)
            return
        buffer = rest + data if rest else data
        cut = buffer.rfind(b"\n")
        if cut < 0:
            if len(buffer) <= limit:
                rest = buffer
                continue
            while True:  # drain the long line without keeping it
                data = stream.read(size)
                end = data.find(b"\n")
                if not data or end >= 0:
                    break
            yield limit
            rest = data[end + 1:] if data else b""
            continue
        yield from _without_long_lines(buffer[:cut + 1], limit)
        rest = buffer[cut + 1:]


def _without_long_lines(chunk: bytes, limit: int) -> Iterator[bytes | int]:
    """``chunk`` (whole lines), with each line longer than ``limit`` given as the limit."""
    if len(chunk) <= limit:
        yield chunk
        return
    ends = np.flatnonzero(np.frombuffer(chunk, dtype=np.uint8) == 10)
    lengths = np.diff(ends, prepend=-1) - 1
    start = 0
    for index in np.flatnonzero(lengths > limit).tolist():
        begin = int(ends[index - 1]) + 1 if index else 0
        if begin > start:
            yield chunk[start:begin]
        yield limit
        start = int(ends[index]) + 1
    tail = chunk.rfind(b"\n") + 1  # a last line without its newline
    if len(chunk) - tail > limit:
        if tail > start:
            yield chunk[start:tail]
        yield limit
    elif start < len(chunk):
        yield chunk[start:]


def _csv_piece(chunk: bytes, first: int, count: int, layout: CsvLayout) -> FrameBlock:
    """Lines ``first..first+count-1`` as a block: pyarrow where it reads them all, halves
    where it refuses, row by row below :data:`_SMALL` lines."""
    import pyarrow as pa

    if count > _SMALL or count == 1:
        try:
            if not chunk.isascii():
                chunk.decode("utf-8")
            table = _arrow_csv(chunk, layout)
            if table.num_rows == count:
                columns = {int(c[1:]): table.column(c) for c in table.column_names}
                lines = _LineRecords(chunk, first, layout)
                block = _block_of_columns(first, count, layout, columns, lines)
                # pyarrow reads an empty line as a row of nulls: such rows are read again
                empty = np.isnan(block.truths).all(axis=(1, 2)) & np.isnan(block.t)
                for i in np.flatnonzero(empty).tolist():
                    block.records.setdefault(i, lines(i))
                return block
        except (pa.ArrowInvalid, UnicodeDecodeError):
            pass
    if count <= _SMALL:
        return _csv_rows(chunk, first, layout)
    middle = chunk.find(b"\n", len(chunk) // 2)
    if middle < 0 or middle == len(chunk) - 1:
        middle = chunk.rfind(b"\n", 0, len(chunk) - 1)
    head = chunk[:middle + 1]
    lines = head.count(b"\n")
    return FrameBlock.concat([_csv_piece(head, first, lines, layout),
                              _csv_piece(chunk[middle + 1:], first + lines, count - lines, layout)])


def _arrow_csv(chunk: bytes, layout: CsvLayout) -> Any:
    import pyarrow as pa
    import pyarrow.csv as pacsv

    names = [f"c{i}" for i in range(len(layout.header))]
    numeric = [i for obs in layout.observers for i in obs]
    if layout.t_index is not None:
        numeric.append(layout.t_index)
    types = {names[i]: pa.float64() for i in numeric}
    include = list(numeric)
    if layout.obj_index is not None:
        types[names[layout.obj_index]] = pa.string()
        include.append(layout.obj_index)
    return pacsv.read_csv(
        pa.BufferReader(chunk),
        read_options=pacsv.ReadOptions(column_names=names, use_threads=True,
                                       block_size=max(1 << 20, len(chunk) + 1)),
        parse_options=pacsv.ParseOptions(newlines_in_values=False, ignore_empty_lines=False),
        convert_options=pacsv.ConvertOptions(column_types=types,
                                             include_columns=[names[i] for i in include],
                                             null_values=_NULLS, strings_can_be_null=False,
                                             quoted_strings_can_be_null=True))


def _split_lines(chunk: bytes) -> list[bytes]:
    lines = chunk.split(b"\n")
    if chunk.endswith(b"\n"):
        lines.pop()
    return lines


def _line_text(raw: bytes, number: int) -> tuple[str | None, str | None]:
    if raw.endswith(b"\r"):
        raw = raw[:-1]
    try:
        return raw.decode("utf-8"), None
    except UnicodeDecodeError:
        return None, f"line {number} is not UTF-8 text"


class _LineRecords:
    """``self(i)``: the row-by-row record of line i of a chunk (line ends found once)."""

    def __init__(self, chunk: bytes, first: int, layout: CsvLayout) -> None:
        self.chunk, self.first, self.layout = chunk, first, layout
        self.ends: np.ndarray | None = None

    def __call__(self, index: int) -> FrameRecord:
        if self.ends is None:
            self.ends = np.flatnonzero(np.frombuffer(self.chunk, dtype=np.uint8) == 10)
        ends = self.ends
        start = int(ends[index - 1]) + 1 if index > 0 else 0
        end = int(ends[index]) if index < len(ends) else len(self.chunk)
        number = self.first + index
        return csv_record(self.layout, number, *_line_text(self.chunk[start:end], number))


def _csv_rows(chunk: bytes, first: int, layout: CsvLayout) -> FrameBlock:
    records = [csv_record(layout, first + i, *_line_text(raw, first + i))
               for i, raw in enumerate(_split_lines(chunk))]
    return _records_block(records, len(layout.observers), len(layout.hypotheses),
                          layout.obj_index is not None)


def _records_block(records: Sequence[FrameRecord], width: int, n: int, with_obj: bool) -> FrameBlock:
    """Records as a block: plain frames of ``width`` observers become columns."""
    return _plain_to_columns(FrameBlock.of_records(records, width, n, with_obj))


def _plain_to_columns(block: FrameBlock) -> FrameBlock:
    """``block`` with its records that are plain frames of its width moved into the columns."""
    _, width, n = block.truths.shape
    for i, record in list(block.records.items()):
        truths = _plain_truths(record, width, n)
        if truths is not None:
            block.truths[i] = truths
            block.t[i] = np.nan if record.t is None else record.t
            del block.records[i]
    return block


def _plain_truths(record: FrameRecord, width: int, n: int) -> list[list[float]] | None:
    """The truths of a plain frame (``width`` observers, each None or n numbers in [0, 1]),
    else None (the row goes the single-frame way)."""
    observers = record.observers
    if not observers or record.error is not None or len(observers) != width:
        return None
    out = []
    for item in observers:
        if item is None:
            out.append([math.nan] * n)
            continue
        if type(item) is not list or len(item) != n:
            return None
        for v in item:
            if not ((type(v) is float or type(v) is int) and 0.0 <= v <= 1.0):
                return None
        out.append(item)
    return out


# -- JSON Lines ---------------------------------------------------------------------------------
def jsonl_blocks(stream: BinaryIO, name: str, hypotheses: Sequence[str],
                 block_rows: int = BLOCK_ROWS, block_bytes: int = BLOCK_BYTES) -> Iterator[FrameBlock]:
    """The blocks of a JSON Lines stream (the width of a block: its first frame's observer count).

    Lines of the plain frame form (``{"t": T, "observers": [[a, b, c], null, ...]}``, numbers
    only) are matched by one regular expression and their numbers parsed by pyarrow, a block
    at a time; every other line (fused masses, resets, mappings, anything odd) is parsed by
    :func:`cli.io.frames.parse_json_frame`, the ``stream`` reader. A file of blank lines only
    is refused like an empty CSV (:class:`FramesFormatError`)."""
    n = len(hypotheses)
    chunks = _line_chunks(_without_bom(stream), min(block_bytes, block_rows * 64))
    number, first = 1, True
    for chunk in chunks:
        if isinstance(chunk, int):
            yield FrameBlock.of_records([FrameRecord(number, error=long_line_error(number, chunk))], 1, n)
            number, first = number + 1, False
            continue
        count = chunk.count(b"\n") + (0 if chunk.endswith(b"\n") else 1)
        if first and not chunk.strip():
            following = next(chunks, None)
            if following is None:
                raise FramesFormatError(f"{name}: only blank lines; expected one JSON object per "
                                        "line, e.g. {\"t\": 0.0, \"observers\": [[0.9, 0.1, 0.2]]}")
            chunks = _chain_chunks(following, chunks)
        first = False
        yield _jsonl_piece(chunk, number, count, hypotheses)
        number += count


def _without_bom(stream: BinaryIO) -> BinaryIO:
    """``stream`` with a UTF-8 byte-order mark at its start skipped."""
    peek = getattr(stream, "peek", None)
    if peek is not None and peek(3)[:3] == b"\xef\xbb\xbf":
        stream.read(3)
    return stream


def _chain_chunks(head: Any, rest: Iterator[Any]) -> Iterator[Any]:
    yield head
    yield from rest


def _jsonl_piece(chunk: bytes, first: int, count: int, hypotheses: Sequence[str]) -> FrameBlock:
    import pyarrow as pa

    n = len(hypotheses)
    lines = _LineTexts(chunk)
    width = None
    for i in range(min(count, 64)):  # the width: the first plain frame's observer count
        record = parse_json_frame(lines.text(i) or "", first + i, hypotheses)
        if record.observers:
            width = len(record.observers)
            break
    if width is not None:
        try:
            return _jsonl_columns(chunk, first, count, width, hypotheses, lines)
        except (pa.ArrowInvalid, UnicodeDecodeError):
            pass
    records = [FrameRecord(first + i, error=error) if error
               else parse_json_frame(text or "", first + i, hypotheses)
               for i, (text, error) in enumerate(_line_text(raw, first + i)
                                                 for raw in _split_lines(chunk))]
    return _records_block(records, width or 1, n, with_obj=False)


class _LineTexts:
    """The lines of a chunk by index (line ends found once)."""

    def __init__(self, chunk: bytes) -> None:
        self.chunk = chunk
        self.ends = np.flatnonzero(np.frombuffer(chunk, dtype=np.uint8) == 10)

    def raw(self, index: int) -> bytes:
        start = int(self.ends[index - 1]) + 1 if index > 0 else 0
        end = int(self.ends[index]) if index < len(self.ends) else len(self.chunk)
        return self.chunk[start:end]

    def text(self, index: int) -> str | None:
        return _line_text(self.raw(index), 0)[0]


_WS = "[ \t]*"
_NUM = r"-?(?:0|[1-9][0-9]{0,20})(?:\.[0-9]{1,40})?(?:[eE][+-]?[0-9]{1,3})?"


def _frame_pattern(width: int, n: int) -> str:
    """The regular expression of a plain JSON frame line of ``width`` observers."""
    sep = f"{_WS},{_WS}"
    observers = [f"(?:\\[{_WS}" + sep.join(f"(?P<o{k}_{j}>{_NUM})" for j in range(n))
                 + f"{_WS}\\]|(?P<o{k}_null>null))" for k in range(width)]
    return (f'^{_WS}\\{{{_WS}"t"{_WS}:{_WS}(?P<t>{_NUM}|null){sep}"observers"{_WS}:{_WS}'
            f"\\[{_WS}" + sep.join(observers) + f"{_WS}\\]{_WS}\\}}{_WS}\r?$")


def _jsonl_columns(chunk: bytes, first: int, count: int, width: int, hypotheses: Sequence[str],
                   lines: _LineTexts) -> FrameBlock:
    """A block of JSON lines: plain frame lines as columns, the others row by row."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.csv as pacsv

    n = len(hypotheses)
    if not chunk.isascii():
        chunk.decode("utf-8")
    table = pacsv.read_csv(
        pa.BufferReader(chunk),
        read_options=pacsv.ReadOptions(column_names=["line"], use_threads=True,
                                       block_size=max(1 << 20, len(chunk) + 1)),
        parse_options=pacsv.ParseOptions(delimiter="\x1f", quote_char=False, escape_char=False,
                                          newlines_in_values=False, ignore_empty_lines=False),
        convert_options=pacsv.ConvertOptions(column_types={"line": pa.string()},
                                             strings_can_be_null=False))
    if table.num_rows != count:
        raise pa.ArrowInvalid("lines and rows differ")
    parts = pc.extract_regex(table.column("line").combine_chunks(), _frame_pattern(width, n))
    plain = parts.is_valid().to_numpy(zero_copy_only=False)

    def field(name: str) -> Any:  # "" where the line is not plain or the group took no part
        return pc.fill_null(pc.struct_field(parts, name), "")

    def where(texts: Any, mask: Any) -> np.ndarray:
        return np.asarray(mask(texts).to_numpy(zero_copy_only=False), dtype=bool)

    t_text = field("t")
    t_none = where(t_text, lambda x: pc.equal(x, "null"))
    odd = ~plain | where(t_text, lambda x: pc.equal(x, "-0"))  # the int -0 is 0, not -0.0
    t = _numbers(pc.if_else(pa.array(t_none | ~plain), "0", t_text))
    t[t_none | ~plain] = np.nan
    truths = np.full((count, width, n), np.nan)
    for k in range(width):
        missing = where(field(f"o{k}_null"), lambda x: pc.not_equal(x, ""))
        for j in range(n):
            text = field(f"o{k}_{j}")
            odd |= where(text, lambda x: pc.starts_with(x, "-"))
            values = _numbers(pc.if_else(pa.array(missing | ~plain), "0", text))
            values[missing | ~plain] = np.nan
            truths[:, k, j] = values
    with np.errstate(invalid="ignore"):
        inside = ((truths >= 0.0) & (truths <= 1.0)) | np.isnan(truths)
    odd |= ~inside.all(axis=(1, 2)) | (~np.isfinite(t) & ~np.isnan(t))
    records = {}
    for i in np.flatnonzero(odd | ~plain).tolist():
        text, error = _line_text(lines.raw(i), first + i)
        records[i] = (FrameRecord(first + i, error=error) if error
                      else parse_json_frame(text or "", first + i, hypotheses))
    return _plain_to_columns(FrameBlock(np.arange(first, first + count, dtype=np.int64), t,
                                        truths, None, records))


def _numbers(texts: Any) -> np.ndarray:
    """Float values of number texts (pyarrow's correctly rounded parse)."""
    import pyarrow as pa
    import pyarrow.compute as pc

    return np.array(pc.cast(texts, pa.float64()).to_numpy(zero_copy_only=False), dtype=np.float64)


def jsonl_width(stream: BinaryIO, hypotheses: Sequence[str]) -> int:
    """The largest observer count of any frame of a JSON Lines stream (a first pass, for
    outputs whose columns depend on it)."""
    width = 0
    for number, text, error in physical_lines(stream):
        if not error:
            record = parse_json_frame(text or "", number, hypotheses)
            if record.observers is not None:
                width = max(width, len(record.observers))
    return width


# -- Parquet ------------------------------------------------------------------------------------
def parquet_layout(path: str, name: str, hypotheses: Sequence[str]) -> tuple[Any, CsvLayout]:
    """The opened ``pyarrow.parquet.ParquetFile`` and the layout of its columns; a file that
    is not Parquet, lacks the observer columns or has them of another type is refused."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        handle = pq.ParquetFile(path)
    except (pa.ArrowException, OSError) as exc:
        raise FramesFormatError(f"{name}: not a readable Parquet file "
                                f"({' '.join(str(exc).split())[:120]})") from None
    schema = handle.schema_arrow
    try:
        layout = csv_layout(schema.names, name, 1, hypotheses)
    except FramesFormatError as exc:
        raise FramesFormatError(str(exc).replace(f"{name}:1: the CSV header", f"{name}: the Parquet file")) from None
    numeric = [i for obs in layout.observers for i in obs]
    if layout.t_index is not None:
        numeric.append(layout.t_index)
    for i in numeric:
        kind = schema.field(i).type
        if not (pa.types.is_floating(kind) or pa.types.is_integer(kind) or pa.types.is_null(kind)):
            raise FramesFormatError(f"{name}: column {schema.names[i]} has type {kind}; "
                                    "expected numbers (float or integer)")
    return handle, layout


def parquet_blocks(handle: Any, layout: CsvLayout, name: str,
                   block_rows: int = BLOCK_ROWS) -> Iterator[FrameBlock]:
    """The blocks of an opened Parquet file (row numbers from 1)."""
    import pyarrow as pa

    wanted = [i for obs in layout.observers for i in obs]
    wanted += [i for i in (layout.t_index, layout.obj_index) if i is not None]
    names = [layout.header[i] for i in wanted]
    first = 1
    try:
        for batch in handle.iter_batches(batch_size=block_rows, columns=names):
            columns = {i: batch.column(names.index(layout.header[i])) for i in wanted}
            if layout.obj_index is not None:
                obj = columns[layout.obj_index]
                columns[layout.obj_index] = obj.to_pylist()

            def record(i: int, columns: dict = columns, first: int = first) -> FrameRecord:
                cells = [""] * len(layout.header)
                for index in wanted:
                    if index == layout.obj_index:
                        continue
                    value = columns[index][i].as_py()
                    cells[index] = "" if value is None else repr(float(value))
                out = csv_record(layout, first + i, ",".join(cells))
                if out.error is None and layout.obj_index is not None:
                    out = replace(out, obj=columns[layout.obj_index][i])
                return out

            yield _block_of_columns(first, batch.num_rows, layout, columns, record)
            first += batch.num_rows
    except (pa.ArrowException, OSError) as exc:
        raise FramesFormatError(f"{name}: the Parquet data cannot be read at row "
                                f"{first}: {' '.join(str(exc).split())[:120]}") from None
