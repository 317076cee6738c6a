"""State spaces (SPEC section 9): reachability with priorities, coverability, properties, graphs.

Golden counts: Ciardo's Kanban model (Ciardo and Tilgner 1996, the counts as published in
Ciardo, Marmorstein and Siminiceanu 2001, Table 1): N = 1: 160 states, N = 4: 454,475 states
and 3,979,850 edges. Every other expectation is worked out by hand in its test, and a
property test compares the compiled explorer with an independent breadth-first search over
:class:`petri.Marking` values that uses :mod:`petri.semantics` directly.
"""
from __future__ import annotations

import io
import json
import re
from collections import deque
from pathlib import Path

import networkx as nx
import pytest
from hypothesis import given, settings, strategies as st

from petri.loader import load
from petri.model import FlatNet, FlatTransition, Marking, Place
from petri.semantics import capacities, fire, is_enabled
from petri.statespace import MAYBE, StateSpaceError, statespace

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples" / "nets"

MUTEX = """
net: mutex
places: {idle1: {tokens: 1}, idle2: {tokens: 1}, crit1: {}, crit2: {}, lock: {tokens: 1}}
transitions:
  - {id: enter1, in: [idle1, lock], out: [crit1]}
  - {id: leave1, in: [crit1], out: [idle1, lock]}
  - {id: enter2, in: [idle2, lock], out: [crit2]}
  - {id: leave2, in: [crit2], out: [idle2, lock]}
"""


def kanban(n: int) -> str:
    text = (EXAMPLES / "kanban.yaml").read_text()
    return re.sub(r"tokens: 4", f"tokens: {n}", text)


# ---------------------------------------------------------------- golden counts


def test_kanban_n4_has_ciardos_454475_states_and_3979850_edges():
    space = statespace(load(kanban(4)))
    assert (space.states, space.edges) == (454_475, 3_979_850)
    assert space.complete and space.bounded and space.reversible
    assert space.deadlocks == 0 and space.dead_transitions == ()
    assert set(space.bounds.values()) == {4} and not space.safe


def test_kanban_n1_has_160_states_in_both_explorers():
    net = load(kanban(1))
    compiled, plain = statespace(net), statespace(net, compiled=False)
    assert compiled.states == plain.states == 160
    assert compiled.to_json() == plain.to_json()


# ---------------------------------------------------------------- the properties


def test_a_mutex_has_three_states_four_edges_and_is_safe_and_reversible():
    space = statespace(load(MUTEX))
    assert space.to_json() == {
        "states": 3, "edges": 4, "deadlocks": 0, "dead_transitions": [], "bounded": True,
        "bounds": {"mutex/idle1": 1, "mutex/idle2": 1, "mutex/crit1": 1, "mutex/crit2": 1,
                   "mutex/lock": 1},
        "safe": True, "reversible": True, "complete": True}


def test_only_the_lowest_priority_number_fires_and_the_rest_are_dead():
    space = statespace(load("""
net: pri
places: {a: {tokens: 1}, b: {}, c: {}}
transitions:
  - {id: slow, in: [a], out: [c], priority: 1}
  - {id: fast, in: [a], out: [b]}
"""))
    assert (space.states, space.edges, space.deadlocks) == (2, 1, 1)
    assert space.dead_transitions == ("pri/slow",)
    assert not space.reversible


def test_every_choice_is_explored_and_a_self_loop_is_an_edge():
    space = statespace(load("""
net: loops
choice: first
places: {a: {tokens: 1}, b: {}}
transitions:
  - {id: stay, in: [a], out: [a]}
  - {id: go, in: [a], out: [b]}
"""))
    assert (space.states, space.edges, space.deadlocks) == (2, 2, 1)


def test_guards_are_fixed_by_the_values_given():
    net = load("""
net: thermostat
params: {limit: 24}
reads: {temp: {read: null, min: 10, max: 35}}
places: {idle: {tokens: 1}, heating: {}}
transitions:
  - {id: heat, in: [idle], out: [heating], guard: temp < limit}
  - {id: rest, in: [heating], out: [idle], guard: temp >= limit}
""")
    cold, warm = statespace(net, {"temp": 15}), statespace(net, {"temp": 30})
    assert (cold.states, cold.dead_transitions) == (2, ("thermostat/rest",))
    assert (warm.states, warm.deadlocks) == (1, 1)
    assert statespace(net, {"temp": 30}, {"limit": 31}).states == 2


def test_an_unbounded_net_names_the_growing_places_and_counts_nothing():
    space = statespace(load("""
net: producer
places: {ready: {tokens: 1}, buffer: {}}
transitions:
  - {id: produce, in: [ready], out: [ready, buffer]}
"""))
    assert space.bounded is False and space.states is None and space.edges is None
    assert space.to_json()["unbounded_places"] == ["producer/buffer"]
    assert space.bounds["producer/buffer"] is None and space.bounds["producer/ready"] == 1


def test_a_capacity_bounds_a_place_and_an_inhibitor_arc_blocks():
    space = statespace(load("""
net: capped
places: {ready: {tokens: 1}, buffer: {capacity: 3}, alarm: {}}
transitions:
  - {id: produce, in: [ready], out: [ready, buffer]}
  - {id: ring, in: [ready], out: [ready, alarm], inhibit: [alarm], priority: 1}
"""))
    assert space.bounded is True
    assert space.bounds["capped/buffer"] == 3 and space.bounds["capped/alarm"] == 1
    assert space.states == 5  # buffer 0..3, then the alarm rings once at buffer = 3


def test_max_states_cuts_the_search_and_the_counts_are_lower_bounds():
    space = statespace(load(kanban(2)), max_states=100)
    assert not space.complete and space.states == 100 and space.edges >= 99
    assert space.bounded is True  # the P-invariants bound every place
    assert space.reversible is None


def test_a_maybe_mask_never_pre_empts_a_higher_priority_number():
    net = load("""
net: m
reads: {x: null}
places: {a: {tokens: 1}, b: {}, c: {}}
transitions:
  - {id: guarded, in: [a], out: [b], guard: x > 0}
  - {id: fallback, in: [a], out: [c], priority: 1}
""")
    assert statespace(net, mask=[MAYBE, 1]).states == 3
    assert statespace(net, mask=[1, 1]).states == 2


def test_a_bad_max_states_is_refused():
    with pytest.raises(StateSpaceError, match="max_states"):
        statespace(load(MUTEX), max_states=0)


# ---------------------------------------------------------------- the graph


def test_the_graph_as_networkx_dot_json_and_graphml():
    space = statespace(load(MUTEX), keep_graph=True)
    g = space.graph()
    assert (g.number_of_nodes(), g.number_of_edges()) == (3, 4)
    assert g.nodes[0]["marking"] == "idle1 idle2 lock"
    assert sorted(d["transition"] for *_, d in g.edges(data=True)) == [
        "mutex/enter1", "mutex/enter2", "mutex/leave1", "mutex/leave2"]
    dot = space.write_graph("x.dot")
    assert dot.startswith('digraph "mutex"') and dot.count("->") == 4
    data = json.loads(space.write_graph("x.json"))
    assert data["states"] == 3 and len(data["graph_edges"]) == 4
    assert data["markings"][0] == {"mutex/idle1": 1, "mutex/idle2": 1, "mutex/lock": 1}
    back = nx.read_graphml(io.BytesIO(space.write_graph("x.graphml").encode()))
    assert back.number_of_edges() == 4
    with pytest.raises(StateSpaceError, match="expected .dot, .json or .graphml"):
        space.write_graph("x.png")


def test_the_graph_must_be_kept_to_be_drawn():
    with pytest.raises(StateSpaceError, match="keep_graph"):
        statespace(load(MUTEX)).graph()


# ---------------------------------------------------------------- against a reference


def reference(flat: FlatNet):
    """An independent BFS over Marking values using petri.semantics (no guards)."""
    caps = capacities(flat)
    m0 = flat.initial_marking
    seen, queue, edges, dead = {m0}, deque([m0]), 0, 0
    while queue:
        m = queue.popleft()
        on = [t for t in flat.transitions if is_enabled(t, m, caps)]
        if on:
            low = min(t.priority for t in on)
            on = [t for t in on if t.priority == low]
        dead += not on
        for t in on:
            edges += 1
            m2 = fire(t, m, caps)
            if m2 not in seen:
                seen.add(m2)
                queue.append(m2)
                assert len(seen) < 5000
    return len(seen), edges, dead


@st.composite
def small_nets(draw):
    n_places = draw(st.integers(2, 4))
    places = {f"p{i}": Place(f"p{i}", draw(st.integers(0, 2)),
                             capacity=draw(st.sampled_from([None, None, 2, 3])))
              for i in range(n_places)}
    for name, place in places.items():
        if place.capacity is not None and place.tokens > place.capacity:
            places[name] = Place(name, place.capacity, capacity=place.capacity)
    names = list(places)
    arcs = st.dictionaries(st.sampled_from(names), st.integers(1, 2), max_size=2)
    transitions = []
    for k in range(draw(st.integers(1, 4))):
        inputs = draw(st.dictionaries(st.sampled_from(names), st.integers(1, 2), min_size=1, max_size=2))
        outputs = draw(arcs)
        inhibit = draw(st.dictionaries(st.sampled_from(names), st.integers(1, 2), max_size=1))
        transitions.append(FlatTransition(f"n/t{k}", inputs, outputs, None,
                                          priority=draw(st.integers(0, 1)), inhibit=inhibit))
    return FlatNet("n", places, tuple(transitions), {}, {})


@settings(max_examples=60, deadline=None)
@given(small_nets())
def test_the_compiled_explorer_agrees_with_a_plain_bfs_over_semantics(flat):
    space = statespace(flat, max_states=4000)
    if space.bounded is False:
        return  # grows without bound: the reference would not end
    assert (space.states, space.edges, space.deadlocks) == reference(flat)
