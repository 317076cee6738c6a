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
           "ParquetBlockWriter", "describe_shape"]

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
    and the index of each row's combination (``len(unique)`` for rows that are no frame)."""
    frame = block.kind == FRAME
    keys = [block.outcome, block.decision, block.step]
    if with_fired:
        keys.append(block.fired)
    stacked = np.stack(keys, axis=1)
    unique, inverse = np.unique(stacked[frame], axis=0, return_inverse=True)
    index = np.full(len(block), len(unique), dtype=np.int64)
    index[frame] = inverse.reshape(-1)
    return unique, index


def _reprs(values: np.ndarray, empty: str) -> list[str]:
    """``repr`` of each float, ``empty`` for NaN."""
    out = list(map(repr, values.tolist()))
    for i in np.flatnonzero(np.isnan(values)).tolist():
        out[i] = empty
    return out


def _quote(text: str) -> str:
    """A CSV cell as ``csv.writer`` (QUOTE_MINIMAL) writes it."""
    if any(c in text for c in ',"\r\n'):
        return '"' + text.replace('"', '""') + '"'
    return text


# -- CSV ------------------------------------------------------------------------------------------
class CsvBlockWriter:
    """CSV rows (header first) of the chosen column set."""

    def __init__(self, stream: IO[str], decider: BlockDecider, columns: str, width: int) -> None:
        p = decider.pipeline
        self.stream = stream
        self.mode = columns
        self.width = width
        self.columns = output_columns(columns, width, p.frame.names, p.observer_elements,
                                      p.fused_elements)
        self.render = _Rendered(decider)
        stream.write(",".join(map(_quote, self.columns)) + "\n")

    def _middle(self, outcome: int, decision: int, step: int, fired: int | None) -> str:
        labels = self.render.labels(outcome, decision, step)
        grasp = labels["grasp"] or {}
        cells = [labels["outcome"], labels["decision"], labels["shape"], grasp.get("type"),
                 grasp.get("family"), labels["step"]]
        if fired is not None:
            cells.append(" ".join(self.render.decider.paths.items[fired]))
        return ",".join("" if c is None else _quote(str(c)) for c in cells)

    def write(self, block: ResultBlock) -> None:
        count = len(block)
        if not count:
            return
        full = self.mode == "all"
        unique, inverse = _combos(block, full)
        middles = np.array([self._middle(*(int(x) for x in u[:3]), int(u[3]) if full else None)
                            for u in unique] + [""], dtype=object)
        cols: list[list[str]] = [list(map(str, block.line.tolist())), _reprs(block.t, ""),
                                 middles[inverse].tolist()]
        if full:
            for k in range(self.width):
                for j in range(block.truths.shape[2]):
                    cols.append(_reprs(block.truths[:, k, j], "") if k < block.truths.shape[1]
                                else [""] * count)
        if self.mode in ("masses", "all"):
            for k in range(self.width):
                for j in range(block.observers.shape[2]):
                    cols.append(_reprs(block.observers[:, k, j], "") if k < block.observers.shape[1]
                                else [""] * count)
            for j in range(block.fused.shape[1]):
                cols.append(_reprs(block.fused[:, j], ""))
        if full:
            cols.append([""] * count)
        cols.append([""] * count)
        rows = list(map(",".join, zip(*cols)))
        blank = "," * (len(self.columns) - 2)
        for i in np.flatnonzero(block.kind != FRAME).tolist():
            line = str(int(block.line[i]))
            if block.kind[i] == ERROR:
                rows[i] = f"{line}{blank},{_quote(error_row(0, block.errors[i])['error'])}"
            else:
                rows[i] = (f"{line}{',' * (len(self.columns) - 2)}1," if full
                           else f"{line}{blank},")
        self.stream.write("\n".join(rows) + "\n")

    def close(self) -> None:
        """Nothing to finish (the stream's owner closes it)."""


# -- JSON Lines -------------------------------------------------------------------------------------
class JsonlBlockWriter:
    """SPEC section 7's result object per row (``line``, ``t`` first), one line each."""

    def __init__(self, stream: IO[str], decider: BlockDecider) -> None:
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
        count = len(block)
        if not count:
            return
        unique, inverse = _combos(block, True)
        middles = np.array([self._middle(*(int(x) for x in u)) for u in unique] + [""], dtype=object)
        middle = middles[inverse].tolist()
        ts = _reprs(block.t, "null")
        width = block.observers.shape[1]
        per_observer = []
        for k in range(width):
            values = block.observers[:, k, :]
            template = self.obs_template
            texts = [template % tuple(v) for v in values.tolist()]
            for i in np.flatnonzero(np.isnan(values[:, 0])).tolist():
                texts[i] = "null"
            per_observer.append(texts)
        if width and (block.width == width).all():
            observers = list(map(", ".join, zip(*per_observer)))
        else:
            observers = [", ".join(per_observer[k][i] for k in range(int(w)))
                         for i, w in enumerate(block.width.tolist())]
        template = self.fused_template
        fused = [template % tuple(v) for v in block.fused.tolist()]
        lines = block.line.tolist()
        rows = ['{"line": %d, "t": %s, %s"observers": [%s], "fused": {%s}}' % row
                for row in zip(lines, ts, middle, observers, fused)]
        for i in np.flatnonzero(block.kind != FRAME).tolist():
            if block.kind[i] == ERROR:
                rows[i] = json.dumps(error_row(lines[i], block.errors[i]), ensure_ascii=False)
            else:
                rows[i] = '{"line": %d, "reset": true}' % lines[i]
        self.stream.write("\n".join(rows) + "\n")
        self.stream.flush()

    def close(self) -> None:
        """Nothing to finish."""


# -- Parquet ------------------------------------------------------------------------------------------
class ParquetBlockWriter:
    """A Parquet file of the chosen column set, one row group per block."""

    def __init__(self, path: str, decider: BlockDecider, columns: str, width: int) -> None:
        import pyarrow as pa
        import pyarrow.parquet as pq

        p = decider.pipeline
        self.decider = decider
        self.mode = columns
        self.width = width
        self.columns = output_columns(columns, width, p.frame.names, p.observer_elements,
                                      p.fused_elements)
        self.render = _Rendered(decider)
        types = {"line": pa.int64(), "reset": pa.bool_()}
        fields = [pa.field(c, types.get(c, pa.string() if c in (*_LABEL_COLUMNS, "fired", "error")
                                        else pa.float64())) for c in self.columns]
        self.schema = pa.schema(fields)
        self.writer = pq.ParquetWriter(path, self.schema)

    def write(self, block: ResultBlock) -> None:
        import pyarrow as pa

        count = len(block)
        if not count:
            return
        frame = block.kind == FRAME
        full = self.mode == "all"
        unique, inverse = _combos(block, full)
        data: dict[str, Any] = {"line": pa.array(block.line)}
        t = block.t.copy()
        t[~frame] = np.nan
        data["t"] = pa.array(t, mask=np.isnan(t))
        rendered = [self.render.labels(*(int(x) for x in u[:3])) for u in unique]
        cells = {
            "outcome": [r["outcome"] for r in rendered], "decision": [r["decision"] for r in rendered],
            "shape": [r["shape"] for r in rendered],
            "grasp": [(r["grasp"] or {}).get("type") for r in rendered],
            "family": [(r["grasp"] or {}).get("family") for r in rendered],
            "step": [r["step"] for r in rendered]}
        if full:
            cells["fired"] = [" ".join(self.decider.paths.items[int(u[3])]) for u in unique]
        index = pa.array(inverse)
        for name, values in cells.items():
            data[name] = pa.array(values + [None], type=pa.string()).take(index)

        def floats(values: np.ndarray) -> Any:
            values = np.where(frame, values, np.nan)
            return pa.array(values, mask=np.isnan(values))

        if full:
            for k in range(self.width):
                for j, h in enumerate(self.decider.pipeline.frame.names):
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
        errors = [None] * count
        for i, message in block.errors.items():
            errors[i] = error_row(0, message)["error"]
        data["error"] = pa.array(errors, type=pa.string())
        self.writer.write_table(pa.table([data[c] for c in self.columns], schema=self.schema))

    def close(self) -> None:
        """Write the Parquet footer."""
        self.writer.close()
