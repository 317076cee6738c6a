"""Any place/transition net runs (SPEC section 9): choice, dead markings and step bounds as
normal ends, inhibitor arcs, capacities, declared ranges of data places, stepping."""
from __future__ import annotations

import pickle

import pytest

import petri
from petri.semantics import conditions, is_enabled

MUTEX = """
net: mutex
choice: CHOICE
places:
  idle1: {tokens: 1}
  idle2: {tokens: 1}
  crit1: {}
  crit2: {}
  lock: {tokens: 1}
transitions:
  - {id: enter1, in: [idle1, lock], out: [crit1]}
  - {id: enter2, in: [idle2, lock], out: [crit2]}
  - {id: leave1, in: [crit1], out: [idle1, lock]}
  - {id: leave2, in: [crit2], out: [idle2, lock]}
"""

DRAIN = """
net: drain
places: {src: {tokens: 3}, sink: {capacity: 2}, stop: {}}
transitions:
  - {id: move, in: [src], out: [sink], inhibit: {stop: 1}}
"""


def machine(text, **kw):
    return petri.compile(petri.load(text), **kw)


def test_a_conflict_is_an_error_with_the_transitions_and_the_marking():
    m = machine(MUTEX.replace("CHOICE", "error"))
    with pytest.raises(petri.ConflictError) as err:
        m.run()
    assert err.value.transitions == ("mutex/enter1", "mutex/enter2")
    assert err.value.marking == petri.Marking({"idle1": 1, "idle2": 1, "lock": 1})
    assert "both enabled at priority 0" in str(err.value)
    again = pickle.loads(pickle.dumps(err.value))
    assert again.transitions == err.value.transitions and str(again) == str(err.value)


def test_choice_first_runs_a_net_without_outcomes_to_its_step_bound():
    m = machine(MUTEX.replace("CHOICE", "first"))
    r = m.run(max_steps=6)
    assert r.end == "steps" and r.outcome is None and r.steps == 6
    assert r.fired == ("mutex/enter1", "mutex/leave1") * 3
    assert r.to_json() == {"end": "steps", "outcome": None, "fired": list(r.fired),
                           "marking": {"idle1": 1, "idle2": 1, "lock": 1}, "steps": 6}
    assert m.run() == m.interpret() and m.run().steps == petri.DEFAULT_MAX_STEPS


def test_choice_random_is_seeded_and_covers_both_processes():
    m = machine(MUTEX.replace("CHOICE", "random"))
    a, b = m.run(max_steps=40, seed=1), m.run(max_steps=40, seed=1)
    assert a == b
    firsts = {m.run(max_steps=2, seed=s).fired[0] for s in range(20)}
    assert firsts == {"mutex/enter1", "mutex/enter2"}
    assert m.run(max_steps=40) == m.interpret(max_steps=40)  # seed 0 on both paths


def test_the_choice_can_be_overridden_per_run_and_is_checked():
    m = machine(MUTEX.replace("CHOICE", "error"))
    assert m.run(max_steps=2, choice="first").fired == ("mutex/enter1", "mutex/leave1")
    with pytest.raises(petri.InputError, match="unknown choice 'best'"):
        m.run(choice="best")
    with pytest.raises(petri.LoadError, match="choice"):
        petri.load(MUTEX.replace("CHOICE", "best"))


def test_inhibitor_arcs_and_capacities_stop_a_run_at_a_dead_marking():
    r = machine(DRAIN).run()
    assert r.end == "dead" and r.marking == petri.Marking({"src": 1, "sink": 2})
    blocked = machine(DRAIN.replace("stop: {}", "stop: {tokens: 1}")).run()
    assert blocked.end == "dead" and blocked.steps == 0
    as_list = petri.load(DRAIN.replace("inhibit: {stop: 1}", "inhibit: [stop]"))
    assert as_list.transitions[0].inhibit == {"stop": 1}
    flat = petri.flatten(as_list)
    t = flat.transitions[0]
    assert conditions(t, {"sink": 2}) == (("src", ">=", 1), ("stop", "<", 1), ("sink", "<=", 1))
    assert not is_enabled(t, {"src": 1, "sink": 2}, {"sink": 2})


def test_an_initial_marking_above_the_capacity_is_a_load_error():
    with pytest.raises(petri.LoadError, match="above its capacity 2"):
        petri.load(DRAIN.replace("sink: {capacity: 2}", "sink: {capacity: 2, tokens: 3}"))


def test_data_places_declare_their_range():
    net = petri.load("""
net: thermostat
reads: {temp: {read: null, min: 10, max: 35}, m: {read: "m(a)", max: 1}}
places: {start: {tokens: 1}, warm: {outcome: heating}, idle: {outcome: idle}}
transitions:
  - {id: heat, in: [start], out: [warm], guard: temp < 18}
  - {id: wait, in: [start], out: [idle], guard: temp >= 18}
""")
    temp, m = net.data["temp"], net.data["m"]
    assert (temp.read, temp.key, temp.low, temp.high) == (None, "temp", 10.0, 35.0)
    assert (m.read, m.key, m.low, m.high) == ("m(a)", "m(a)", None, 1.0)
    assert petri.compile(net).run({"temp": 12, "m(a)": 0}).outcome == "heating"
    bad = "net: x\nreads: {t: {read: null, min: 5, max: 1}}\nplaces: {p: {}}\ntransitions: [{id: a, in: [p]}]\n"
    with pytest.raises(petri.LoadError, match="max 1 is below min 5"):
        petri.load(bad)
    with pytest.raises(petri.LoadError, match="finite number"):
        petri.load(bad.replace("min: 5", "min: .nan"))


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "{default: .nan}"])
def test_param_defaults_must_be_finite(value):
    with pytest.raises(petri.LoadError, match="finite number"):
        petri.load(f"net: x\nparams: {{t: {value}}}\nplaces: {{p: {{}}}}\ntransitions: [{{id: a, in: [p]}}]\n")


def test_a_step_bound_error_carries_the_cycle():
    net = """
net: loop
places: {a: {tokens: 1}, b: {}, done: {outcome: done}}
transitions:
  - {id: ab, in: [a], out: [b]}
  - {id: ba, in: [b], out: [a]}
"""
    with pytest.raises(petri.StepBoundError) as err:
        machine(net).run()
    assert err.value.cycle in (("loop/ab", "loop/ba"), ("loop/ba", "loop/ab"))
    assert err.value.steps == petri.DEFAULT_MAX_STEPS


def test_a_long_chain_without_a_cycle_is_not_called_a_cycle():
    n = 30
    places = ", ".join(f"p{i}: {{}}" for i in range(1, n + 1))
    ts = "\n".join(f"  - {{id: t{i}, in: [p{i}], out: [p{i + 1}]}}" for i in range(n))
    text = f"net: chain\nplaces: {{p0: {{tokens: 1}}, {places}, end: {{outcome: end}}}}\ntransitions:\n{ts}\n  - {{id: last, in: [p{n}], out: [end]}}\n"
    with pytest.raises(petri.StepBoundError, match="repeats no cycle") as err:
        machine(text, max_steps=10).run()
    assert err.value.cycle == ()
    assert machine(text).run().steps == n + 1


def test_a_simulator_steps_fires_and_keeps_its_history():
    m = machine(MUTEX.replace("CHOICE", "error"))
    sim = m.simulate()
    assert sim.enabled() == ("mutex/enter1", "mutex/enter2")
    with pytest.raises(petri.ConflictError):
        sim.step()
    step = sim.fire("mutex/enter2")
    assert step.transition == "mutex/enter2" and sim.enabled() == ("mutex/leave2",)
    with pytest.raises(petri.RunError, match="may not fire"):
        sim.fire("mutex/enter1")
    sim.step()
    assert [s.transition for s in sim.history] == ["mutex/enter2", "mutex/leave2"]
    r = sim.run(until="crit1", max_steps=5) if False else None  # noqa: F841 - conflict again
    first = m.simulate(choice="first")
    r = first.run(until="crit1")
    assert r.end == "until" and r.fired == ("mutex/enter1",) and r.trace is not None
    assert m.enabled({"crit1": 1, "idle2": 1}) == ("mutex/leave1",)
    assert m.fire({"crit1": 1, "idle2": 1}, "mutex/leave1") == petri.Marking(
        {"idle1": 1, "idle2": 1, "lock": 1})


# -- large nets: the interpreter looks only at transitions whose input place is marked ------
def _random_net(rng, transitions: int) -> str:
    """A random P/T net text: weights, inhibitor arcs, capacities, priorities, tokens on a
    few of its places."""
    places = [f"p{i}" for i in range(transitions // 2 + 3)]
    lines = ["net: big", "choice: first", "places:"]
    for p in places:
        cap = f", capacity: {rng.randrange(2, 6)}" if rng.random() < 0.2 else ""
        lines.append(f"  {p}: {{tokens: {rng.choice([0, 0, 0, 1, 2])}{cap}}}")
    lines.append("transitions:")
    for k in range(transitions):
        ins = {p: rng.choice([1, 1, 2]) for p in rng.sample(places, rng.randrange(1, 3))}
        outs = {p: rng.choice([1, 1, 2]) for p in rng.sample(places, rng.randrange(0, 3))}
        inhibit = {rng.choice(places): rng.randrange(1, 3)} if rng.random() < 0.15 else {}
        lines.append(f"  - {{id: t{k}, in: {ins}, out: {outs}, inhibit: {inhibit}, "
                     f"priority: {rng.choice([0, 0, 0, 1])}}}")
    return "\n".join(lines) + "\n"


def _by_the_firing_rule(flat, steps: int) -> tuple[str, ...]:
    """The run of ``choice: first`` computed from :mod:`petri.semantics` alone."""
    from petri.semantics import capacities, choose, fire

    marking, fired = flat.initial_marking, []
    capacity = capacities(flat)
    for _ in range(steps):
        enabled = [t for t in flat.transitions if is_enabled(t, marking, capacity)]
        if not enabled:
            break
        low = min(t.priority for t in enabled)
        t = choose([t for t in enabled if t.priority == low], "first", None)
        marking = fire(t, marking, capacity)
        fired.append(t.path)
    return tuple(fired)


@pytest.mark.parametrize("seed", range(12))
def test_a_large_net_fires_what_the_firing_rule_says(seed):
    import random

    from petri.flatten import flatten

    net = petri.load(_random_net(random.Random(seed), 40 + 7 * seed))
    result = petri.compile(net).run(max_steps=200)
    assert result.fired == _by_the_firing_rule(flatten(net), 200)
