"""The worked examples of docs/petri.md: their net tests pass, their state spaces are as shown.

The state-space figures are worked out by hand where small: the mutex has 3 markings (both
idle, 1 critical, 2 critical) and 4 firings; the traffic light cycles through 6 markings;
the producer/consumer is 2 (producer) x 4 (buffer 0..3, its capacity) x 2 (consumer) = 16
markings, with 8 + 6 + 6 + 8 = 28 firings (make, deliver below capacity, take from a
non-empty buffer, consume). The five philosophers' 82 states and 1 deadlock (all holding their left fork) are
checked against the reference search of test_statespace.py.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from petri.loader import load
from petri.statespace import statespace
from petri.testing import run_paths
from test_statespace import reference

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nets"


def test_every_example_net_test_passes():
    summary = run_paths([EXAMPLES])
    assert summary.failed == 0 and summary.passed >= 9, summary.format()


@pytest.mark.parametrize("name, states, edges, deadlocks, safe, reversible", [
    ("mutex", 3, 4, 0, True, True),
    ("traffic_light", 6, 6, 0, True, True),
    ("philosophers", 82, 265, 1, True, False),
    ("producer_consumer", 16, 28, 0, False, True),
])
def test_the_state_spaces_shown_in_the_docs(name, states, edges, deadlocks, safe, reversible):
    net = load(EXAMPLES / f"{name}.yaml")
    space = statespace(net)
    assert (space.states, space.edges, space.deadlocks) == (states, edges, deadlocks)
    assert (space.safe, space.reversible, space.complete) == (safe, reversible, True)
    assert reference(space_net(net)) == (states, edges, deadlocks)


def space_net(net):
    from petri.flatten import flatten

    return flatten(net)


def test_the_producer_consumer_buffer_is_bounded_by_its_capacity():
    space = statespace(load(EXAMPLES / "producer_consumer.yaml"))
    assert space.bounds["producer_consumer/buffer"] == 3
