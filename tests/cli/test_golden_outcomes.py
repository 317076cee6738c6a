"""Nothing of the shipped frame's behaviour changes (issue 10): the same outcome, decision,
stage and fired transition on every frame of every input as ``main`` gave before the shapes
became data. The frozen answers (``golden/outcomes.json.gz``) were captured by
``golden/capture.py`` from commit 822f6f8: the paper's scenario through ``simulate`` and a
seeded 4,000-row log of three observers (near-ties, missing observers, bad cells) through
``decide --input`` (batch path, dwell 1 and 3) and ``stream`` (single path), for the rules
``paper`` and ``classic``.
"""
from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from cli.main import main

GOLDEN = Path(__file__).parent / "golden"


@pytest.fixture(scope="module")
def captured():
    import importlib.util

    spec = importlib.util.spec_from_file_location("golden_capture", GOLDEN / "capture.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.capture(main)


@pytest.fixture(scope="module")
def frozen():
    with gzip.open(GOLDEN / "outcomes.json.gz", "rt", encoding="utf-8") as f:
        return json.load(f)


def test_the_frozen_runs_cover_both_paths_and_every_stage(frozen):
    stages = {row[3] for rows in frozen.values() for row in rows if len(row) > 3}
    assert {"gate", "sub_p1", "sub_p2", "sub_p3", "D"} <= stages
    assert {"simulate/paper", "decide-input/classic/dwell3", "stream/paper"} <= set(frozen)


@pytest.mark.parametrize("run", ["simulate/paper", "simulate/classic",
                                 "decide-input/paper/dwell1", "decide-input/paper/dwell3",
                                 "decide-input/classic/dwell1", "decide-input/classic/dwell3",
                                 "stream/paper", "stream/classic"])
def test_every_frame_is_decided_as_before(captured, frozen, run):
    got, want = captured[run], frozen[run]
    assert len(got) == len(want)
    differ = [(w, g) for w, g in zip(want, got) if w != g]
    assert differ[:5] == []
