"""Writing answered blocks: CSV, JSON Lines or Parquet, a block at a time (SPEC section 12).

Every writer takes :class:`~cli.io.columnar.ResultBlock` objects in order and never holds
more than one block. The label cells of a row (outcome, decision, shape, grasp, step, fired)
depend only on its label codes, so they are rendered once per distinct combination, not per
row; numbers are written as Python's ``repr`` (the shortest text that reads back the same
float), as the row-by-row writer did.

Columns of CSV and Parquet (``--columns``):

``decision`` (the default)
    ``line, t, outcome, decision, shape, grasp, family, step, error``
``masses``
    adds ``mK.ELEMENT`` (observer K's masses) and ``m.ELEMENT`` (fused) before ``error``
``all``
    adds ``fired`` (the paths, space-separated) after ``step``, the truths ``obsK.ID`` before
    the masses, and ``reset`` (1 on a reset line) before ``error``

A bad row has only ``line`` and ``error``; a reset line only ``line`` (and ``reset``).
JSON Lines keeps SPEC section 7's full result per row, byte for byte as ``stream`` writes it.
"""
from __future__ import annotations

import json
from collections.abc import Sequence
from typing import IO, Any

import numpy as np

from cli.io.columnar import ERROR, FRAME, RESET, BlockDecider, ResultBlock
from cli.io.frames import error_row

__all__ = ["COLUMN_SETS", "FORMATS", "output_columns", "CsvBlockWriter", "JsonlBlockWriter",
           "ParquetBlockWriter", "describe_shape", "float_texts", "result_rows"]

#: The values of ``--columns``.
COLUMN_SETS = ("decision", "masses", "all")
#: The file formats, by the name ``--format`` takes.
FORMATS = ("csv", "jsonl", "parquet")

_LABEL_COLUMNS = ("outcome", "decision", "shape", "grasp", "family", "step")


def output_columns(columns: str, width: int, hypotheses: Sequence[str],
                   observer_elements: Sequence[str], fused_elements: Sequence[str]) -> list[str]:
    """The CSV/Parquet column names of ``--columns`` for ``width`` observers.

    >>> output_columns("decision", 2, ("Sp", "Pa", "Cy"), (), ())
    ['line', 't', 'outcome', 'decision', 'shape', 'grasp', 'family', 'step', 'error']
    """
    if columns not in COLUMN_SETS:
        raise ValueError(f"unknown column set {columns!r}; expected one of {', '.join(COLUMN_SETS)}")
    out = ["line", "t", *_LABEL_COLUMNS]
    if columns == "all":
        out.append("fired")
        out += [f"obs{k}.{h}" for k in range(1, width + 1) for h in hypotheses]
    if columns in ("masses", "all"):
        out += [f"m{k}.{e}" for k in range(1, width + 1) for e in observer_elements]
        out += [f"m.{e}" for e in fused_elements]
    if columns == "all":
        out.append("reset")
    return out + ["error"]


def describe_shape(pipeline: Any, shape: str | None) -> tuple[str | None, dict[str, str] | None]:
    """The shape name and grasp (``{"type", "family"}``) the pipeline gives a decision."""
    if shape is None:
        return None, None
    row = pipeline.grasps[shape]
    return row.name, dict(row.to_json())


class _Rendered:
    """Label texts per code combination, made once per combination."""

    def __init__(self, decider: BlockDecider) -> None:
        self.decider = decider
        self.names = [describe_shape(decider.pipeline, s) for s in (None, *decider.shapes)]

    def labels(self, outcome: int, decision: int, step: int) -> dict[str, Any]:
        d = self.decider
        shape = d.shapes[decision - 1] if decision else None
        name, grasp = self.names[decision]
        return {"outcome": d.outcomes.items[outcome], "decision": shape, "shape": name,
                "grasp": grasp, "step": d.stages.items[step]}


def _combos(block: ResultBlock, with_fired: bool) -> tuple[np.ndarray, np.ndarray]:
    """The distinct (outcome, decision, step[, fired]) combinations of the block's frame rows
    and the index of each row's combination (``len(unique)`` for rows that are no frame).

    The codes are small, so each combination is one integer in a dense key space and the
    distinct ones are found by counting, not sorting."""
    frame = block.kind == FRAME
    every = bool(frame.all())
    keys = [block.outcome, block.decision, block.step]
    if with_fired:
        keys.append(block.fired)
    sizes = [int(k.max()) + 1 if len(k) else 1 for k in keys]
    key = keys[0].copy()
    for k, size in zip(keys[1:], sizes[1:]):
        key *= size
        key += k
    if not every:
        key[~frame] = 0
    present = np.zeros(int(np.prod(sizes)), dtype=bool)
    present[key if every else key[frame]] = True
    found = np.flatnonzero(present)
    lookup = np.full(len(present), len(found), dtype=np.int64)
    lookup[found] = np.arange(len(found))
    unique = np.empty((len(found), len(keys)), dtype=np.int64)
    rest = found.copy()
    for j in range(len(keys) - 1, -1, -1):
        unique[:, j] = rest % sizes[j]
        rest //= sizes[j]
    index = lookup[key]
    if not every:
        index[~frame] = len(found)
    return unique, index


def _reprs(values: np.ndarray, empty: str) -> list[str]:
    """``repr`` of each float, ``empty`` for NaN."""
    out = list(map(repr, values.tolist()))
    for i in np.flatnonzero(np.isnan(values)).tolist():
        out[i] = empty
    return out


def float_texts(values: np.ndarray, empty: str = "") -> Any:
    """``repr`` of each float as an arrow string array (``empty`` for NaN), made in C++.

    pyarrow prints the shortest digits that read back the same float, as ``repr`` does, but
    spells some numbers differently (``1`` for ``1.0``, exponents in other ranges): its text
    is kept where it is positional (``repr``'s form for 1e-4 <= |x| < 1e16), ``.0`` is added
    to integers, and every other value is printed by ``repr`` itself.

    >>> float_texts(np.array([0.07, 1.0, 1e-05, np.nan, 123456789012345.6]), "-").to_pylist()
    ['0.07', '1.0', '1e-05', '-', '123456789012345.6']
    """
    import pyarrow as pa
    import pyarrow.compute as pc

    values = np.asarray(values, dtype=np.float64)
    texts = pc.cast(pa.array(values), pa.string())
    size = np.abs(values)
    with np.errstate(invalid="ignore"):
        odd = ~((size >= 1e-4) & (size < 1e16)) & (size != 0.0)  # NaN is odd too
    odd |= pc.match_substring(texts, "e").to_numpy(zero_copy_only=False)  # NaN, inf: odd above
    whole = ~odd & ~pc.match_substring(texts, ".").to_numpy(zero_copy_only=False)
    if whole.any():
        texts = pc.if_else(pa.array(whole), pc.binary_join_element_wise(texts, ".0", ""), texts)
    if odd.any():
        where = np.flatnonzero(odd)
        fixed = [empty if x != x else repr(x) for x in values[where].tolist()]
        texts = pc.replace_with_mask(texts, pa.array(odd), pa.array(fixed, type=pa.string()))
    return texts


def _joined_bytes(columns: list[Any], separator: str) -> memoryview:
    """The cells of each row joined by ``separator`` (arrow string arrays of equal length),
    the rows concatenated: a view of the arrow result's value buffer (no copy)."""
    import pyarrow.compute as pc

    joined = pc.binary_join_element_wise(*columns, separator)
    offsets = np.frombuffer(joined.buffers()[1], dtype=np.int32)[joined.offset:joined.offset + len(joined) + 1]
    return memoryview(joined.buffers()[2])[int(offsets[0]):int(offsets[-1])]


def _quote(text: str) -> str:
    """A CSV cell as ``csv.writer`` (QUOTE_MINIMAL) writes it."""
    if any(c in text for c in ',"\r\n'):
        return '"' + text.replace('"', '""') + '"'
    return text


class _ColumnSetWriter:
    """What the CSV and Parquet writers share: the column set of ``--columns`` for ``width``
    observers, and the label texts."""

    def __init__(self, decider: BlockDecider, columns: str, width: int) -> None:
        p = decider.pipeline
        self.decider = decider
        self.mode = columns
        self.width = width
        self.columns = output_columns(columns, width, p.hypotheses, p.observer_elements,
                                      p.fused_elements)
        self.render = _Rendered(decider)


# -- CSV ------------------------------------------------------------------------------------------
class CsvBlockWriter(_ColumnSetWriter):
    """CSV rows (header first) of the chosen column set, to a binary stream (UTF-8); each
    block's cells are printed and joined by pyarrow, so no Python runs per row."""

    def __init__(self, stream: IO[bytes], decider: BlockDecider, columns: str, width: int) -> None:
        super().__init__(decider, columns, width)
        self.stream = stream
        stream.write((",".join(map(_quote, self.columns)) + "\n").encode("utf-8"))

    def _middle(self, outcome: int, decision: int, step: int, fired: int | None) -> str:
        labels = self.render.labels(outcome, decision, step)
        grasp = labels["grasp"] or {}
        cells = [labels["outcome"], labels["decision"], labels["shape"], grasp.get("type"),
                 grasp.get("family"), labels["step"]]
        if fired is not None:
            cells.append(" ".join(self.render.decider.paths.items[fired]))
        return ",".join("" if c is None else _quote(str(c)) for c in cells)

    def write(self, block: ResultBlock) -> None:
        import pyarrow as pa
        import pyarrow.compute as pc

        count = len(block)
        if not count:
            return
        full = self.mode == "all"
        unique, inverse = _combos(block, full)
        middles = [self._middle(*(int(x) for x in u[:3]), int(u[3]) if full else None)
                   for u in unique] + [""]
        cols: list[Any] = [pc.cast(pa.array(block.line), pa.string()), float_texts(block.t),
                           pa.array(middles).take(pa.array(inverse))]
        nothing = pa.scalar("")
        if full:
            for k in range(self.width):
                for j in range(block.truths.shape[2]):
                    cols.append(float_texts(block.truths[:, k, j]) if k < block.truths.shape[1]
                                else nothing)
        if self.mode in ("masses", "all"):
            for k in range(self.width):
                for j in range(block.observers.shape[2]):
                    cols.append(float_texts(block.observers[:, k, j])
                                if k < block.observers.shape[1] else nothing)
            for j in range(block.fused.shape[1]):
                cols.append(float_texts(block.fused[:, j]))
        if full:
            cols.append(nothing)  # reset
        cols.append(nothing)  # error
        rows = pc.binary_join_element_wise(*cols, ",")
        special = block.kind != FRAME
        if special.any():  # a bad row has only line and error; a reset line only line (and reset)
            blank = "," * (len(self.columns) - 2)
            texts = []
            for i in np.flatnonzero(special).tolist():
                line = str(int(block.line[i]))
                if block.kind[i] == ERROR:
                    texts.append(f"{line}{blank},{_quote(error_row(0, block.errors[i])['error'])}")
                else:
                    texts.append(f"{line}{blank[:-1]},1," if full else f"{line}{blank},")
            rows = pc.replace_with_mask(rows, pa.array(special), pa.array(texts, type=pa.string()))
        self.stream.write(_joined_bytes([rows, pa.scalar("\n")], ""))

    def close(self) -> None:
        """Nothing to finish (the stream's owner closes it)."""


# -- JSON Lines -------------------------------------------------------------------------------------
class JsonlBlockWriter:
    """SPEC section 7's result object per row (``line``, ``t`` first), one line each, to a
    binary stream (UTF-8)."""

    def __init__(self, stream: IO[bytes], decider: BlockDecider) -> None:
        p = decider.pipeline
        self.stream = stream
        self.render = _Rendered(decider)
        self.paths = decider.paths
        key = lambda e: json.dumps(e, ensure_ascii=False)  # noqa: E731
        self.obs_template = "{" + ", ".join(f"{key(e)}: %r" for e in p.observer_elements) + "}"
        self.fused_template = ", ".join(f"{key(e)}: %r" for e in p.fused_elements)

    def _middle(self, outcome: int, decision: int, step: int, fired: int) -> str:
        labels = self.render.labels(outcome, decision, step)
        labels["fired"] = list(self.paths.items[fired])
        text = json.dumps(labels, ensure_ascii=False)
        return text[1:-1] + ", "

    def write(self, block: ResultBlock) -> None:
        import pyarrow as pa
        import pyarrow.compute as pc

        count = len(block)
        if not count:
            return
        unique, inverse = _combos(block, True)
        middles = pa.array([self._middle(*(int(x) for x in u)) for u in unique] + [""])
        p = self.render.decider.pipeline
        width = block.observers.shape[1]
        observers = []
        for k in range(width):
            values = block.observers[:, k, :]
            pieces: list[Any] = []
            for j, e in enumerate(p.observer_elements):
                pieces += [pa.scalar(("{" if j == 0 else ", ") + json.dumps(e, ensure_ascii=False) + ": "),
                           float_texts(values[:, j], "0")]
            text = pc.binary_join_element_wise(*pieces, pa.scalar("}"), "")
            observers.append(pc.if_else(pa.array(np.isnan(values[:, 0])), pa.scalar("null"), text))
        pieces = []
        for j, e in enumerate(p.fused_elements):
            pieces += [pa.scalar(("" if j == 0 else ", ") + json.dumps(e, ensure_ascii=False) + ": "),
                       float_texts(block.fused[:, j])]
        fused = pc.binary_join_element_wise(*pieces, "")
        joined = (pc.binary_join_element_wise(*observers, ", ") if width > 1
                  else observers[0] if width else pa.scalar(""))
        rows = pc.binary_join_element_wise(
            pa.scalar('{"line": '), pc.cast(pa.array(block.line), pa.string()), pa.scalar(', "t": '),
            float_texts(block.t, "null"), pa.scalar(", "), middles.take(pa.array(inverse)),
            pa.scalar('"observers": ['), joined, pa.scalar('], "fused": {'), fused,
            pa.scalar("}}\n"), "")
        special = (block.kind != FRAME) | (block.width != width)
        if special.any():  # bad rows, resets and rows of another observer count, one by one
            texts = [self._row(block, i, unique) + "\n" for i in np.flatnonzero(special).tolist()]
            rows = pc.replace_with_mask(rows, pa.array(special), pa.array(texts, type=pa.string()))
        self.stream.write(_joined_bytes([rows], ""))
        self.stream.flush()

    def _row(self, block: ResultBlock, i: int, unique: np.ndarray) -> str:
        """Row ``i`` as JSON text, the slow way (a row the columns do not fit)."""
        line = int(block.line[i])
        if block.kind[i] == ERROR:
            return json.dumps(error_row(line, block.errors[i]), ensure_ascii=False)
        if block.kind[i] == RESET:
            return '{"line": %d, "reset": true}' % line
        middle = self._middle(int(block.outcome[i]), int(block.decision[i]), int(block.step[i]),
                              int(block.fired[i]))
        observers = ", ".join("null" if np.isnan(block.observers[i, k, 0])
                              else self.obs_template % tuple(block.observers[i, k].tolist())
                              for k in range(int(block.width[i])))
        t = "null" if np.isnan(block.t[i]) else repr(float(block.t[i]))
        fused = self.fused_template % tuple(block.fused[i].tolist())
        return '{"line": %d, "t": %s, %s"observers": [%s], "fused": {%s}}' % (
            line, t, middle, observers, fused)

    def close(self) -> None:
        """Nothing to finish."""


# -- Parquet ------------------------------------------------------------------------------------------
class ParquetBlockWriter(_ColumnSetWriter):
    """A Parquet file of the chosen column set, one row group per block."""

    def __init__(self, path: str, decider: BlockDecider, columns: str, width: int) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        super().__init__(decider, columns, width)
        labels = pa.dictionary(pa.int32(), pa.string())  # a few distinct values per column
        types = {"line": pa.int64(), "reset": pa.bool_(), "error": pa.string(),
                 **{c: labels for c in (*_LABEL_COLUMNS, "fired")}}
        fields = [pa.field(c, types.get(c, pa.float64())) for c in self.columns]
        self.schema = pa.schema(fields)
        # dictionary pages for the label columns only (numbers do not repeat), statistics for line
        self.writer = pq.ParquetWriter(path, self.schema, write_statistics=["line"],
                                       use_dictionary=[c for c in self.columns
                                                       if c in (*_LABEL_COLUMNS, "fired")])

    def write(self, block: ResultBlock) -> None:
        import pyarrow as pa

        count = len(block)
        if not count:
            return
        frame = block.kind == FRAME
        every = bool(frame.all())
        full = self.mode == "all"
        unique, inverse = _combos(block, full)
        data: dict[str, Any] = {"line": pa.array(block.line)}
        data["t"] = _nullable(block.t if every else np.where(frame, block.t, np.nan))
        rendered = [self.render.labels(*(int(x) for x in u[:3])) for u in unique]
        cells = {
            "outcome": [r["outcome"] for r in rendered], "decision": [r["decision"] for r in rendered],
            "shape": [r["shape"] for r in rendered],
            "grasp": [(r["grasp"] or {}).get("type") for r in rendered],
            "family": [(r["grasp"] or {}).get("family") for r in rendered],
            "step": [r["step"] for r in rendered]}
        if full:
            cells["fired"] = [" ".join(self.decider.paths.items[int(u[3])]) for u in unique]
        for name, values in cells.items():  # nulls in the indices, never in the dictionary
            words = sorted({v for v in values if v is not None})
            table = np.array([words.index(v) if v is not None else -1 for v in values] + [-1],
                             dtype=np.int32)
            code = table[inverse]
            nulls = (table[:-1] < 0).any() or not every
            data[name] = pa.DictionaryArray.from_arrays(pa.array(code, mask=code < 0 if nulls else None),
                                                        pa.array(words, type=pa.string()))

        def floats(values: np.ndarray) -> Any:
            return _nullable(values if every else np.where(frame, values, np.nan))

        if full:
            for k in range(self.width):
                for j, h in enumerate(self.decider.pipeline.hypotheses):
                    data[f"obs{k + 1}.{h}"] = floats(block.truths[:, k, j]) \
                        if k < block.truths.shape[1] else pa.nulls(count, pa.float64())
        if self.mode in ("masses", "all"):
            p = self.decider.pipeline
            for k in range(self.width):
                for j, e in enumerate(p.observer_elements):
                    data[f"m{k + 1}.{e}"] = floats(block.observers[:, k, j]) \
                        if k < block.observers.shape[1] else pa.nulls(count, pa.float64())
            for j, e in enumerate(p.fused_elements):
                data[f"m.{e}"] = floats(block.fused[:, j])
        if full:
            reset = block.kind == RESET
            data["reset"] = pa.array(reset, mask=~reset)
        if block.errors:
            errors = [None] * count
            for i, message in block.errors.items():
                errors[i] = error_row(0, message)["error"]
            data["error"] = pa.array(errors, type=pa.string())
        else:
            data["error"] = pa.nulls(count, pa.string())
        self.writer.write_table(pa.table([data[c] for c in self.columns], schema=self.schema))

    def close(self) -> None:
        """Write the Parquet footer."""
        self.writer.close()


def _nullable(values: np.ndarray) -> Any:
    """Floats as an arrow array, NaN as null (no mask when there is no NaN)."""
    import pyarrow as pa

    nan = np.isnan(values)
    return pa.array(values, mask=nan if nan.any() else None)


def result_rows(decider: BlockDecider, block: ResultBlock, limit: int | None = None) -> list[dict]:
    """The first ``limit`` rows of ``block`` as the JSON objects JSON Lines carries."""
    import io

    from cli.io.columnar import ResultBlock as Block

    if limit is not None and limit < len(block):
        keep = slice(0, limit)
        block = Block(block.line[keep], block.t[keep], block.kind[keep], block.outcome[keep],
                      block.step[keep], block.fired[keep], block.decision[keep],
                      block.observers[keep], block.width[keep], block.fused[keep],
                      block.truths[keep], {i: m for i, m in block.errors.items() if i < limit})
    data = io.BytesIO()
    JsonlBlockWriter(data, decider).write(block)
    return [json.loads(line) for line in data.getvalue().decode("utf-8").splitlines()]
