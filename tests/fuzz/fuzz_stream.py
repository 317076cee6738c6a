"""atheris fuzz target: the stream line reader (issue 14, item 2).

Any bytes given as ``stream``'s standard input must be answered line by line: exactly one
output object per physical line, in order, each with its ``line`` number, each printable as
JSON; no exception of any kind escapes (a RecursionError, an OverflowError, a
UnicodeEncodeError from a lone surrogate ...). The line limit is lowered to 4 KiB so the
long-line path is reached. Run with tests/fuzz/run.sh (or ``make fuzz``).
"""
from __future__ import annotations

import io
import json
import sys

try:
    import atheris
except ImportError:   # tests/hardening/test_line_reader_fuzz.py uses check() without it
    atheris = None

if atheris is not None:
    with atheris.instrument_imports():
        from cli.io import frames
        import dsmt.frame  # noqa: F401 - instrumented: the mass-key parser
else:
    from cli.io import frames

__all__ = ["TestOneInput", "check", "LIMIT"]

#: The line limit of the fuzz runs: low, so the long-line path is reached.
LIMIT = 4096
_PIPELINE = None


def check(data: bytes) -> list[dict]:
    """Run ``data`` through the reader and the sequence; return the rows (asserts the
    invariants). Shared with tests/hardening/test_line_reader_fuzz.py."""
    global _PIPELINE
    if _PIPELINE is None:
        from cli.pipeline import Pipeline

        _PIPELINE = Pipeline()
    sequence = _PIPELINE.sequence()
    out = io.StringIO()
    writer = frames.JsonlWriter(out)
    numbers = []
    for record in frames.read_jsonl(io.BytesIO(data), LIMIT):
        row = frames.answer(sequence, record)
        writer.write(row)
        numbers.append(row["line"])
    physical = data.count(b"\n") + (0 if not data or data.endswith(b"\n") else 1)
    assert numbers == list(range(1, physical + 1)), (numbers, physical)
    rows = [json.loads(line) for line in out.getvalue().splitlines()]
    assert len(rows) == physical
    return rows


def TestOneInput(data: bytes) -> None:
    check(data)


def main() -> None:
    atheris.Setup(sys.argv, TestOneInput)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
