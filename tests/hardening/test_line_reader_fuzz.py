"""The stream line reader answers any bytes line by line (issue 14, item 2).

The invariants of the atheris target ``tests/fuzz/fuzz_stream.py`` (one answer per physical
line, in order, every answer printable as JSON, no exception escaping), checked here with
hypothesis on random bytes, mutated frames and the hostile lines of issue 14, so they run in
``make test`` too; ``make fuzz`` runs the coverage-guided target.
"""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

_SPEC = importlib.util.spec_from_file_location(
    "fuzz_stream", Path(__file__).parents[1] / "fuzz" / "fuzz_stream.py")
fuzz_stream = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(fuzz_stream)

SEEDS = sorted((Path(__file__).parents[1] / "fuzz" / "corpus" / "stream").iterdir())
FRAME = {"t": 0.5, "observers": [[0.9, 0.1, 0.2], {"Sp": 0.2, "Pa": 0.3, "Cy": 0.4}, None]}
PIECES = [b'{"t": ', b'"observers": ', b'"masses": ', b'[', b']', b'{', b'}', b',', b':',
          b'9' * 400, b'1e400', b'NaN', b'"\\ud800"', b'"Sp&(Pa|Cy)"', b'(' * 200, b'\n',
          b'\r\n', b'\xef\xbb\xbf', b'\xff', b' ' * 5000, b'null', b'true', b'{"reset": true}']


def test_the_seed_corpus_is_answered():
    for seed in SEEDS:
        assert fuzz_stream.check(seed.read_bytes())


@settings(max_examples=80)
@given(st.binary(max_size=6000))
def test_any_bytes_are_answered_line_by_line(data):
    fuzz_stream.check(data)


@settings(max_examples=80)
@given(st.lists(st.sampled_from(PIECES), max_size=40))
def test_token_soups_are_answered_line_by_line(pieces):
    fuzz_stream.check(b"".join(pieces))


@settings(max_examples=50)
@given(st.integers(0, 200), st.binary(max_size=20))
def test_a_cut_or_spliced_frame_is_answered(cut, junk):
    line = json.dumps(FRAME).encode()
    fuzz_stream.check(line[:cut] + junk + b"\n" + line + b"\n")
