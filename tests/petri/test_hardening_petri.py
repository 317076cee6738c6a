"""Hardening of petri (issues 13.3, 14.3, 14.4, 14.8-14.10): what loads runs, or is refused
at load with the reason; costs stay linear; messages say what and where."""
from __future__ import annotations

import pytest

import petri
import importlib

from petri import codegen
from petri.batch import BatchMachine

flatten_module = importlib.import_module("petri.flatten")


def _chain(n: int) -> str:
    places = ", ".join(f"p{i}: {{}}" for i in range(1, n + 1))
    ts = "\n".join(f"  - {{id: t{i}, in: [p{i}], out: [p{i + 1}]}}" for i in range(n))
    return (f"net: chain\nplaces: {{p0: {{tokens: 1}}, {places}, end: {{outcome: end}}}}\n"
            f"transitions:\n{ts}\n  - {{id: last, in: [p{n}], out: [end]}}\n")


def test_a_long_chain_runs_on_every_python_backend_without_recursion_limits():
    m = petri.compile(petri.load(_chain(1200), limits=petri.Limits(max_nodes=1_000_000)))
    r = m.run()
    assert r.outcome == "end" and r.steps == 1201
    assert m.interpret() == r
    assert BatchMachine(m).run([[]] * 3).row(0)[1] == r.fired


def test_a_chain_longer_than_the_default_step_bound_is_not_a_cycle(monkeypatch):
    from petri import engine

    monkeypatch.setattr(engine, "DEFAULT_MAX_STEPS", 40)  # the 10,000-step chain, made small
    m = petri.compile(petri.load(_chain(50)))
    assert m.max_steps == 52 and m.run().steps == 51 and m.interpret().steps == 51
    with pytest.raises(petri.StepBoundError, match="repeats no cycle"):
        petri.compile(petri.load(_chain(50)), max_steps=40).run()


def test_generated_code_grows_linearly_with_a_places_fan_out():
    def size(n):
        outs = ", ".join(f"o{i}: {{outcome: o{i}}}" for i in range(n))
        ts = "\n".join(f"  - {{id: t{i}, in: [s], out: [o{i}], guard: x > {i}}}" for i in range(n))
        m = petri.compile(petri.load(f"net: fan\nreads: {{x: null}}\nplaces: {{s: {{tokens: 1}}, "
                                     f"{outs}}}\ntransitions:\n{ts}\n"))
        assert m.run({"x": 1.5}).outcome == "o0" if n == 1 else True
        return len(codegen.generate_source(m.codegen_tables(), None)[0])
    small, big = size(100), size(800)
    assert big < 10 * small  # 8x the transitions: about 8x the code, not 64x


def test_flattening_refuses_a_net_above_the_size_limit(tmp_path, monkeypatch):
    for i in range(12):
        body = ("places: {a: {tokens: 1}, b: {}}\ntransitions:\n  - {id: t, in: [a], out: [b]}\n"
                if i == 11 else
                f"ports: {{in: [a], out: [b]}}\nplaces: {{a: {{}}, m: {{}}, b: {{}}}}\ntransitions:\n"
                f"  - {{id: x, subnet: n{i + 1}, bind: {{a: a, b: m}}}}\n"
                f"  - {{id: y, subnet: n{i + 1}, bind: {{a: m, b: b}}}}\n")
        if i == 11:
            body = "ports: {in: [a], out: [b]}\n" + body.replace("{tokens: 1}", "{}")
        (tmp_path / f"n{i}.yaml").write_text(f"net: n{i}\n{body}")
    net = petri.load(tmp_path / "n0.yaml")
    assert flatten_module.flat_size(net) > 4000
    monkeypatch.setattr(flatten_module, "MAX_FLAT_SIZE", 4000)
    with pytest.raises(petri.LoadError, match=r"flattens to \d+ places and transitions, above the limit of 4000"):
        petri.flatten(net)


def test_a_call_with_too_many_arguments_is_refused_at_load():
    args = ", ".join(f"x" for _ in range(150))
    with pytest.raises(petri.GuardError, match="max\\(\\) has 150 arguments; expected at most 32"):
        petri.compile_guard(f"max({args}) > 0", names={"x"})
    ok = ", ".join("x" for _ in range(32))
    g = petri.compile_guard(f"max({ok}) > 0", names={"x"})
    assert g.evaluate({"x": 1.0})


def test_huge_arc_weights_are_a_load_error_naming_the_limit():
    text = ("net: a\nplaces: {p: {tokens: 1}, q: {outcome: q}}\ntransitions:\n"
            "  - {id: t, in: {p: 1000000000000000000000000000000}, out: [q]}\n")
    with pytest.raises(petri.LoadError, match="must be at most 1,000,000,000"):
        petri.load(text)


@pytest.mark.parametrize("call", [
    lambda: petri.compile(None),
    lambda: petri.compile("net.yaml"),
    lambda: petri.load("net: a\nplaces: {}\ntransitions: []\n", limits="x"),
    lambda: petri.load(None),
])
def test_the_api_raises_petri_errors_for_bad_arguments(call):
    with pytest.raises(petri.PetriError):
        call()


def test_a_memory_error_in_a_run_becomes_a_run_error(monkeypatch):
    m = petri.compile(petri.load(_chain(3)))

    def boom(*a, **k):
        raise MemoryError

    monkeypatch.setattr(m, "_fast", boom)  # the generated run
    with pytest.raises(petri.RunError, match="out of memory"):
        m.run()


def test_yaml_indentation_errors_are_said_in_plain_words():
    with pytest.raises(petri.LoadError) as err:
        petri.load("net: a\nplaces:\n  p: {}\n   q: {}\ntransitions: []\n")
    assert "<string>:4:4" in str(err.value)
    assert "indented differently from the lines above" in str(err.value)
    assert "block" not in str(err.value)


def test_arrow_comparisons_suggest_the_operator_meant():
    with pytest.raises(petri.GuardError, match="did you mean '>='"):
        petri.compile_guard("theta => hold", names={"theta", "hold"})
    with pytest.raises(petri.GuardError, match="did you mean '<='"):
        petri.compile_guard("theta =< hold", names={"theta", "hold"})


def test_errors_inside_sub_nets_name_the_file_relative_to_the_top_net(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "top.yaml").write_text(
        "net: top\nplaces: {a: {tokens: 1}, b: {outcome: b}}\ntransitions:\n"
        "  - {id: s, subnet: lib/sub.yaml, bind: {i: a, o: b}}\n")
    (tmp_path / "lib" / "sub.yaml").write_text(
        "net: sub\nports: {in: [i], out: [o]}\nplaces: {i: {}, o: {}}\ntransitions:\n"
        "  - {id: t, in: [i], out: [o], guard: nope > 1}\n")
    with pytest.raises(petri.LoadError) as err:
        petri.load(tmp_path / "top.yaml")
    assert str(err.value).startswith("lib/sub.yaml:5:")
    assert str(tmp_path) not in str(err.value)


def test_unknown_sub_net_offers_only_loadable_nets(tmp_path):
    (tmp_path / "top.yaml").write_text(
        "net: top\nplaces: {a: {tokens: 1}, b: {outcome: b}}\ntransitions:\n"
        "  - {id: s, subnet: missing, bind: {i: a, o: b}}\n")
    (tmp_path / "other.yaml").write_text("net: other\nplaces: {}\ntransitions: []\n")
    (tmp_path / "grasps.yaml").write_text("Sp: {type: spherical}\n")
    with pytest.raises(petri.LoadError, match="expected one of: other, top$"):
        petri.load(tmp_path / "top.yaml")
