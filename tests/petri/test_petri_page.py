"""The Python examples of docs/petri.md run, and print what the page shows (the ``# ...``
line after each ``print``)."""
from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = (ROOT / "docs" / "petri.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"^```python\n(.*?)^```", PAGE, re.S | re.M)


def test_the_page_has_python_examples():
    assert len(BLOCKS) >= 4


def test_every_python_example_prints_what_the_page_shows(monkeypatch):
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    for block in BLOCKS:
        code = "\n".join(ln for ln in block.splitlines() if not ln.startswith("# "))
        expected = [ln[2:] for ln in block.splitlines() if ln.startswith("# ")]
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, "docs/petri.md", "exec"), namespace)
        assert out.getvalue().splitlines() == expected, block
