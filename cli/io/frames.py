"""Frames in, results out: JSON Lines and CSV (SPEC section 7, ``decide --input`` and ``stream``).

Input frames
    *JSON Lines*, one object per physical line: ``{"t": 0.5, "observers": [[sp, pa, cy],
    {"Sp": .., "Pa": .., "Cy": ..}, null]}``; ``{"t": .., "masses": {ELEMENT: mass}}`` gives
    fused masses directly; ``{"reset": true}`` starts a new object. *CSV* with a header naming ``t`` (optional) and
    ``obsK.ID`` for each hypothesis ID of the frame per observer K (``obsK.Sp``, ``obsK.Pa``,
    ``obsK.Cy``), as in ``timeline.csv`` (an ``object`` column is read too, other columns are
    ignored; a column read twice is refused); an observer whose cells are all empty (or
    ``null``) is missing, an empty (or ``null``) ``t`` is no time; ``nan``/``inf`` in any cell
    is a bad row. Hostile values are that row's error: an integer too large for a float, a
    mass key nested too deeply, a lone surrogate (shown escaped in the message).
Line numbers
    are 1-based physical lines (a CSV header is line 1). A line that cannot be read (a blank
    one too) becomes a :class:`FrameRecord` with ``error`` set, never an exception: the run
    goes on, and every line but a CSV header is answered once, in order. Lines are
    read in bounded pieces (no line, however long, is held beyond :data:`MAX_LINE_BYTES`), a
    UTF-8 byte-order mark and CRLF endings are accepted, and a last line without a newline
    is still read.
Results
    :class:`JsonlWriter` writes one JSON object per line, flushed per line (``stream``);
    ``decide --input`` writes whole blocks with :mod:`cli.io.writers`.
"""
from __future__ import annotations

import csv
import json
import math
import re
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import IO, Any, BinaryIO

from cli.jsonutil import unique_keys
from cli.errors import CliError, excerpt

__all__ = [
    "MAX_LINE_BYTES",
    "FrameRecord",
    "FramesFormatError",
    "CsvLayout",
    "csv_layout",
    "csv_record",
    "physical_lines",
    "long_line_error",
    "parse_json_frame",
    "read_jsonl",
    "read_csv",
    "read_frames",
    "detect_format",
    "result_row",
    "error_row",
    "reset_row",
    "JsonlWriter",
    "answer",
    "decide_record",
    "decide_error",
]

#: The longest physical line read (bytes); a longer one is skipped with an error answer and
#: never held in memory. 1 MiB is tens of thousands of observers; parsing a JSON line costs
#: about 70 times its size in memory (a 28 MB line took 2 GB), so this bounds a line's cost.
MAX_LINE_BYTES = 1024 * 1024

_BOM = b"\xef\xbb\xbf"
_KEYS = ("t", "observers", "masses", "reset")
_MISSING_CELLS = {"", "null"}
_HYPOTHESES = ("Sp", "Pa", "Cy")
_COUNT_WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def _not_a_truth(hypotheses: Sequence[str]) -> str:
    n = len(hypotheses)
    return (f"a number in [0, 1]; leave all {_COUNT_WORDS[n] if n < 10 else n} cells empty "
            "for a missing observer")


class FramesFormatError(CliError, ValueError):
    """An input file that cannot be read at all (bad CSV header, not text): exit status 2."""


@dataclass(frozen=True)
class FrameRecord:
    """One input line: observers (or fused masses), a reset, or an error.

    ``observers`` is a list with one entry per observer (truths or ``None``), ``masses`` a
    mapping element -> mass; exactly one of ``observers``, ``masses``, ``reset``, ``error``
    is set.
    """

    line: int
    t: float | None = None
    observers: tuple[Any, ...] | None = None
    masses: Mapping[str, Any] | None = None
    reset: bool = False
    error: str | None = None
    obj: Any = None


# -- physical lines -------------------------------------------------------------------------
def physical_lines(stream: BinaryIO, limit: int | None = None) -> Iterator[tuple[int, str | None, str | None]]:
    """``(line number, text, error)`` for each physical line of a binary stream.

    ``text`` has its line ending (LF or CRLF) removed, and the first line its UTF-8 BOM;
    ``error`` is set (and ``text`` is ``None``) for a line over ``limit`` bytes (default
    :data:`MAX_LINE_BYTES`) or not UTF-8.

    >>> import io
    >>> list(physical_lines(io.BytesIO(b"\\xef\\xbb\\xbfa\\r\\nb\\n\\xff\\nc")))
    [(1, 'a', None), (2, 'b', None), (3, None, 'line 3 is not UTF-8 text'), (4, 'c', None)]
    """
    limit = MAX_LINE_BYTES if limit is None else limit
    number = 0
    while True:
        chunk = stream.readline(limit + 1)
        if not chunk:
            return
        number += 1
        if len(chunk) > limit and not chunk.endswith(b"\n"):
            while True:  # drain the rest of the long line without keeping it
                more = stream.readline(1 << 20)
                if not more or more.endswith(b"\n"):
                    break
            yield number, None, long_line_error(number, limit)
            continue
        if number == 1 and chunk.startswith(_BOM):
            chunk = chunk[len(_BOM):]
        if chunk.endswith(b"\n"):
            chunk = chunk[:-1]
        if chunk.endswith(b"\r"):
            chunk = chunk[:-1]
        try:
            yield number, chunk.decode("utf-8"), None
        except UnicodeDecodeError:
            yield number, None, f"line {number} is not UTF-8 text"


def long_line_error(number: int, limit: int) -> str:
    """The error of a line longer than ``limit`` bytes (its end of line not counted)."""
    return (f"line {number} is longer than {limit} bytes, the limit on one line "
            "(cli.io.frames.MAX_LINE_BYTES); skipped")


# -- JSON Lines -----------------------------------------------------------------------------
class _NonFinite:
    """A number of a JSON line that no float holds (``NaN``, ``Infinity``, ``1e400``, a
    400-digit integer), kept until the field it sits in is known, so the message names it."""

    __slots__ = ("name", "problem")

    def __init__(self, name: str, problem: str = "is not a number") -> None:
        self.name = name
        self.problem = problem

    def __repr__(self) -> str:
        return self.name


#: Digits of the longest integer read from a JSON line as a number (floats end near 1e308).
_MAX_INT_DIGITS = 300


def _json_int(text: str) -> Any:
    digits = len(text) - text.startswith("-")
    if digits > _MAX_INT_DIGITS:
        return _NonFinite(f"an integer of {digits} digits", "is too large")
    return int(text)


def _json_float(text: str) -> Any:
    value = float(text)
    if math.isfinite(value):
        return value
    return _NonFinite(excerpt(text).strip("'"), "is too large for a float")


def _refuse_non_finite(value: Any, what: str, expected: str = "a finite number") -> None:
    """Raise naming ``what`` when ``value`` is (or holds) a JSON number no float holds."""
    if isinstance(value, _NonFinite):
        raise ValueError(f"{what}: {value.name} {value.problem}; expected {expected}")
    if isinstance(value, list):
        for index, item in enumerate(value, 1):
            _refuse_non_finite(item, f"{what}, item {index}", expected)
    elif isinstance(value, dict):
        for key, item in value.items():
            _refuse_non_finite(item, f"{what}, {key}", expected)


def _check_observers(observers: list[Any], hypotheses: Sequence[str] = _HYPOTHESES) -> None:
    """Name the observer and hypothesis of a ``NaN``/``Infinity`` (or huge) truth."""
    for k, item in enumerate(observers, 1):
        if isinstance(item, list):
            for index, value in enumerate(item):
                name = hypotheses[index] if index < len(hypotheses) else f"value {index + 1}"
                _refuse_non_finite(value, f"observer {k}, {name}", "a finite number in [0, 1]")
        else:
            _refuse_non_finite(item, f"observer {k}", "a finite number in [0, 1]")


def _finite(value: Any, what: str) -> float:
    _refuse_non_finite(value, what)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{what} is {excerpt(json.dumps(value))}; expected a number")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f"{what} is {value!r}; expected a finite number")
    return number


def parse_json_frame(text: str, line: int, hypotheses: Sequence[str] = _HYPOTHESES) -> FrameRecord:
    """Parse one JSON Lines frame (the ``stream`` line format); errors go into the record.

    >>> parse_json_frame('{"t": 1, "observers": [[0.9, 0.1, 0.2], null]}', 3).observers
    ([0.9, 0.1, 0.2], None)
    >>> parse_json_frame('', 4).error
    'blank line; expected a JSON object such as {"t": 0.0, "observers": [[0.9, 0.1, 0.2]]}'
    """
    try:
        return _parse_json_frame(text, line, hypotheses)
    except (ValueError, TypeError) as exc:
        return FrameRecord(line, error=_one_line(str(exc)))
    except Exception as exc:  # noqa: BLE001 - a line never ends the stream
        return FrameRecord(line, error=_one_line(f"cannot read this line ({type(exc).__name__}: "
                                                 f"{exc}); expected a JSON frame object"))


def _parse_json_frame(text: str, line: int, hypotheses: Sequence[str]) -> FrameRecord:
    if not text.strip():
        raise ValueError('blank line; expected a JSON object such as '
                         '{"t": 0.0, "observers": [[0.9, 0.1, 0.2]]}')
    try:
        doc = json.loads(text, parse_constant=_NonFinite, parse_int=_json_int,
                         parse_float=_json_float, object_pairs_hook=unique_keys("key"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"invalid JSON at column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise ValueError("JSON nested too deeply (lists or objects inside each other hundreds "
                         "of levels deep); expected a frame object such as "
                         '{"t": 0.0, "observers": [[0.9, 0.1, 0.2]]}') from None
    if not isinstance(doc, dict):
        raise ValueError(f"expected a JSON object, got {type(doc).__name__}")
    unknown = [k for k in doc if k not in _KEYS]
    if unknown:
        raise ValueError(f"unknown key {unknown[0]!r}; expected: {', '.join(_KEYS)}")
    t = None if doc.get("t") is None else _finite(doc["t"], "t")
    if "reset" in doc:
        if doc["reset"] is not True or set(doc) - {"reset", "t"}:
            raise ValueError('a reset line is {"reset": true} (optionally with "t")')
        return FrameRecord(line, t=t, reset=True)
    if ("observers" in doc) == ("masses" in doc):
        raise ValueError('expected exactly one of "observers" (a list of [sp, pa, cy], '
                         '{"Sp":..,"Pa":..,"Cy":..} or null) and "masses"')
    if "masses" in doc:
        masses = doc["masses"]
        if not isinstance(masses, dict):
            raise ValueError('"masses" must be an object {ELEMENT: mass}')
        _refuse_non_finite(masses, "masses", "a finite number in [0, 1]")
        return FrameRecord(line, t=t, masses=masses)
    observers = doc["observers"]
    if not isinstance(observers, list):
        raise ValueError('"observers" must be a list with one entry per observer')
    _check_observers(observers, hypotheses)
    return FrameRecord(line, t=t, observers=tuple(observers))


def read_jsonl(stream: BinaryIO, limit: int | None = None,
               hypotheses: Sequence[str] = _HYPOTHESES) -> Iterator[FrameRecord]:
    """The frames of a JSON Lines stream, one record per physical line (at most ``limit``
    bytes a line, default :data:`MAX_LINE_BYTES`)."""
    for number, text, error in physical_lines(stream, limit):
        yield (FrameRecord(number, error=error) if error
               else parse_json_frame(text or "", number, hypotheses))


# -- CSV ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CsvLayout:
    """Where a CSV's cells are: the header, each observer's cells (one per hypothesis, in
    frame order), the ``t`` and ``object`` cells (or ``None``) and the blank-line message."""

    header: tuple[str, ...]
    observers: tuple[tuple[int, ...], ...]
    t_index: int | None
    obj_index: int | None
    hypotheses: tuple[str, ...]
    blank_error: str


def csv_layout(header: Sequence[str], name: str, line: int = 1,
               hypotheses: Sequence[str] = _HYPOTHESES) -> CsvLayout:
    """The :class:`CsvLayout` of a header (cells already stripped); columns ``obsK.ID`` with
    the frame's hypothesis ids. Raises :class:`FramesFormatError` for a header without a
    complete observer, or naming a column it reads twice.

    >>> csv_layout(["t", "obs1.Sp", "obs1.Pa", "obs1.Cy"], "f.csv").observers
    ((1, 2, 3),)
    """
    header = list(header)
    hypotheses = tuple(hypotheses)
    pattern = re.compile(r"^obs([1-9][0-9]*)\.(" + "|".join(map(re.escape, hypotheses)) + r")$")
    found: dict[int, dict[str, int]] = {}
    for index, column in enumerate(header):
        match = pattern.match(column)
        if (match or column in ("t", "object")) and column in header[:index]:
            raise FramesFormatError(f"{name}:{line}: the CSV header names column {column} twice "
                                    f"(cells {header.index(column) + 1} and {index + 1}); "
                                    "expected each column once")
        if match:
            found.setdefault(int(match.group(1)), {})[match.group(2)] = index
    example = ",".join(f"obs1.{h}" for h in hypotheses)
    if not found:
        raise FramesFormatError(f"{name}:{line}: the CSV header names no observer; expected columns "
                                f"t,{example},obs2.{hypotheses[0]},... (as in timeline.csv)")
    expected = list(range(1, max(found) + 1))
    for k in expected:
        missing = [h for h in hypotheses if h not in found.get(k, {})]
        if missing:
            raise FramesFormatError(f"{name}:{line}: the CSV header has no column "
                                    f"obs{k}.{missing[0]}; each observer needs "
                                    + ", ".join(f"obsK.{h}" for h in hypotheses))
    blank_error = (f"blank line; expected a row of {len(header)} cells under the header "
                   f"{','.join(header[:4])}{',...' if len(header) > 4 else ''}")
    return CsvLayout(tuple(header), tuple(tuple(found[k][h] for h in hypotheses) for k in expected),
                     header.index("t") if "t" in header else None,
                     header.index("object") if "object" in header else None,
                     hypotheses, blank_error)


def csv_header(lines: Iterator[tuple[int, str | None, str | None]], name: str,
               hypotheses: Sequence[str] = _HYPOTHESES) -> tuple[CsvLayout, list[int]]:
    """Read physical lines up to the header (the first non-blank line): its layout and the
    numbers of the blank lines before it. A lone CR (old Mac line ends) is named as such."""
    blank: list[int] = []
    for number, text, error in lines:
        if error:
            raise FramesFormatError(f"{name}:{number}: {error}")
        if text is not None and text.strip():
            if "\r" in text:
                raise FramesFormatError(
                    f"{name}:{number}: the lines end with a lone CR (carriage return, the old "
                    "Mac convention), so the whole file reads as one line; expected LF or "
                    "CRLF line ends")
            try:
                cells = next(csv.reader([text]))
            except csv.Error as exc:
                raise FramesFormatError(f"{name}:{number}: the CSV header cannot be read: "
                                        f"{exc}") from None
            return csv_layout([cell.strip() for cell in cells], name, number, hypotheses), blank
        blank.append(number)
    raise FramesFormatError(f"{name}: empty CSV; expected a header t,"
                            + ",".join(f"obs1.{h}" for h in hypotheses) + ",...")


def read_csv(stream: BinaryIO, name: str = "<input>",
             hypotheses: Sequence[str] = _HYPOTHESES) -> Iterator[FrameRecord]:
    """The frames of a CSV stream: the header is the first non-blank line; every other line,
    a blank one too, is answered (blank lines with an error record).

    Raises :class:`FramesFormatError` when the header names no complete observer or names
    a column it reads twice.
    """
    lines = physical_lines(stream)
    layout, blank = csv_header(lines, name, hypotheses)
    for number in blank:  # blank lines before the header
        yield FrameRecord(number, error=layout.blank_error)
    for number, text, error in lines:
        yield csv_record(layout, number, text, error)


def csv_record(layout: CsvLayout, number: int, text: str | None, error: str | None = None) -> FrameRecord:
    """The record of one physical CSV line under ``layout`` (an error record when it is bad)."""
    if error:
        return FrameRecord(number, error=error)
    if text is None or not text.strip():
        return FrameRecord(number, error=layout.blank_error)
    try:
        return _csv_frame(next(csv.reader([text])), layout, number)
    except (ValueError, csv.Error) as exc:
        return FrameRecord(number, error=_one_line(str(exc)))


def _cell_number(cell: str, column: str, expected: str) -> float:
    """The number in ``cell``; else a ``ValueError`` saying it is not ``expected``."""
    try:
        number = float(cell)
    except ValueError:
        number = math.nan
    if not math.isfinite(number):  # a word, nan or inf
        raise ValueError(f"column {column}: {cell[:40]!r} is not {expected}")
    return number


def _csv_frame(cells: list[str], layout: CsvLayout, number: int) -> FrameRecord:
    header = layout.header
    if len(cells) != len(header):
        raise ValueError(f"row has {len(cells)} cells; the header has {len(header)}")
    t = None
    t_index = layout.t_index
    if t_index is not None and cells[t_index].strip().lower() not in _MISSING_CELLS:
        t = _cell_number(cells[t_index].strip(), "t", "a finite number; leave the cell empty for no time")
    observers: list[Any] = []
    for k, indices in enumerate(layout.observers, 1):
        raw = [cells[i].strip() for i in indices]
        empty = [c.lower() in _MISSING_CELLS for c in raw]
        if all(empty):
            observers.append(None)
        elif any(empty):
            raise ValueError(f"observer {k} is partly empty; give all of "
                             + ", ".join(f"obs{k}.{h}" for h in layout.hypotheses)
                             + " or none (a missing observer)")
        else:
            expected = _not_a_truth(layout.hypotheses)
            observers.append([_cell_number(c, header[i], expected) for c, i in zip(raw, indices)])
    obj = cells[layout.obj_index] if layout.obj_index is not None else None
    return FrameRecord(number, t=t, observers=tuple(observers), obj=obj)


# -- format ---------------------------------------------------------------------------------
def detect_format(name: str, head: bytes = b"") -> str:
    """``"csv"`` or ``"jsonl"``: by the file extension, else by the first non-blank byte."""
    lower = name.lower()
    if lower.endswith(".csv"):
        return "csv"
    if lower.endswith((".jsonl", ".ndjson", ".json")):
        return "jsonl"
    stripped = head.lstrip(_BOM).lstrip()
    return "jsonl" if stripped[:1] in (b"{", b"") else "csv"


def read_frames(stream: BinaryIO, name: str = "<input>", fmt: str | None = None,
                hypotheses: Sequence[str] = _HYPOTHESES) -> Iterator[FrameRecord]:
    """The frames of ``stream`` in format ``fmt`` (default: detected from name and content)."""
    if fmt is None:
        peek = getattr(stream, "peek", None)
        head = peek(64) if peek is not None else b""
        fmt = detect_format(name, head)
    return read_csv(stream, name, hypotheses) if fmt == "csv" else read_jsonl(stream, hypotheses=hypotheses)


# -- results --------------------------------------------------------------------------------
def result_row(line: int, t: float | None, decision: Any) -> dict[str, Any]:
    """The output object of one decided frame: ``line``, ``t`` and the SPEC section 7 keys."""
    return {"line": line, "t": t, **decision.to_json()}


def error_row(line: int, message: str) -> dict[str, Any]:
    """The output object of a bad line."""
    return {"line": line, "error": _one_line(message)}


def reset_row(line: int) -> dict[str, Any]:
    """The answer to ``{"reset": true}``."""
    return {"line": line, "reset": True}


class JsonlWriter:
    """Writes one JSON object per line and flushes it (SPEC section 7, ``stream``)."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream

    def write(self, row: Mapping[str, Any]) -> None:
        try:
            self.stream.write(json.dumps(row, ensure_ascii=False, allow_nan=False) + "\n")
        except UnicodeEncodeError:   # a lone surrogate (or a non-UTF-8 stdout): escape it all
            self.stream.write(json.dumps(row, ensure_ascii=True, allow_nan=False) + "\n")
        self.stream.flush()


#: The longest message of an error row (characters); inputs are quoted as short excerpts.
MAX_MESSAGE_CHARS = 500


def _one_line(text: str) -> str:
    """One line of printable text: whitespace runs to one space, lone surrogates escaped,
    at most :data:`MAX_MESSAGE_CHARS` characters."""
    text = str(text).encode("utf-8", "backslashreplace").decode("utf-8")
    line = " ".join(text.split()) or "error"
    return line if len(line) <= MAX_MESSAGE_CHARS else line[:MAX_MESSAGE_CHARS] + "..."


def answer(sequence: Any, record: FrameRecord, tolerance: float = 1e-6) -> dict[str, Any]:
    """The output object for one input record, pushed through ``sequence`` (a
    :class:`cli.sequence.Sequence`): a result, an error (state unchanged) or a reset."""
    if record.error is not None:
        return error_row(record.line, record.error)
    if record.reset:
        sequence.reset()
        return reset_row(record.line)
    try:
        if record.masses is not None:
            decision = sequence.push_masses(record.masses, t=record.t, tolerance=tolerance)
        else:
            decision = sequence.push(record.observers, t=record.t)
    except Exception as exc:  # noqa: BLE001 - a line never ends the stream
        return error_row(record.line, decide_error(exc))
    return result_row(record.line, record.t, decision)


def decide_record(pipeline: Any, record: FrameRecord, tolerance: float = 1e-6) -> Any:
    """The memoryless decision of one observer or masses record on the single-frame path
    (what :func:`answer` pushes); any problem is a ``ValueError`` (:func:`decide_error`)."""
    try:
        if record.masses is not None:
            return pipeline.decide_masses(record.masses, tolerance=tolerance)
        return pipeline.decide(record.observers)
    except Exception as exc:  # noqa: BLE001 - a row never ends the run
        raise ValueError(decide_error(exc)) from None


def decide_error(exc: BaseException) -> str:
    """The error row's message for a frame that could not be decided."""
    from petri import RunError

    if isinstance(exc, (ValueError, RunError)):
        return str(exc)
    if isinstance(exc, RecursionError):
        return ("the frame is nested too deeply to decide; expected observers as [sp, pa, cy] "
                "and masses as {ELEMENT: mass}")
    return (f"internal error deciding this line ({type(exc).__name__}: {exc}); please report "
            "it with the line")
