"""Loading YAML nets (SPEC section 6, issue 3 item 2): every error names file:line:col."""
from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import petri
from petri.errors import GuardError, LoadError
from petri.loader import load_schema

FIXTURES = Path(__file__).parent / "fixtures"

GOOD = """\
net: demo
params: {t: 0.5}
reads: {x: null}
places:
  start: {tokens: 1}
  done: {outcome: done}
transitions:
  - id: go
    in: [start]
    out: [done]
    guard: x > t
"""


def load_error(tmp_path: Path, text: str, name: str = "net.yaml") -> LoadError:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    with pytest.raises(LoadError) as e:
        petri.load(path)
    assert e.value.file == str(path)
    return e.value


def test_a_good_net_loads_into_the_model(tmp_path):
    (tmp_path / "net.yaml").write_text(GOOD)
    net = petri.load(tmp_path / "net.yaml")
    assert net.name == "demo"
    assert net.places["start"].tokens == 1 and net.places["done"].outcome == "done"
    assert net.transitions[0].inputs == {"start": 1}
    assert net.transitions[0].guard.text == "x > t"
    assert net.data["x"].key == "x" and net.params == {"t": 0.5}


def test_text_and_path_load_the_same_net(tmp_path):
    (tmp_path / "net.yaml").write_text(GOOD)
    assert petri.load(GOOD) == petri.load(str(tmp_path / "net.yaml"))


@pytest.mark.parametrize(
    "text, line, column, words",
    [
        # unknown place in an arc
        (GOOD.replace("in: [start]", "in: [strat]"), 9, 10, "unknown place 'strat'"),
        # arc to nowhere
        (GOOD.replace("out: [done]", "out: [don]"), 10, 11, "arc to nowhere"),
        # duplicate transition id
        (GOOD + "  - {id: go, in: [start], out: [done]}\n", 12, 10, "duplicate transition id 'go'"),
        # duplicate place name
        (GOOD.replace("  done: {", "  start: {}\n  done: {"), 6, 3, "duplicate key 'start'"),
        # a place and a data place with the same name
        (GOOD.replace("reads: {x: null}", "reads: {x: null, done: null}"), 6, 3,
         "a place and a data place"),
        # a param and a data place with the same name
        (GOOD.replace("reads: {x: null}", "reads: {x: null, t: null}"), 3, 18,
         "both a param and a data place"),
        # unknown name in a guard (column inside the YAML line)
        (GOOD.replace("guard: x > t", "guard: x > tt"), 11, 16, "unknown name 'tt'"),
        # guard syntax error
        (GOOD.replace("guard: x > t", "guard: x > > t"), 11, 16, "expected an operand"),
        # wrong types
        (GOOD.replace("{tokens: 1}", "{tokens: x}"), 5, 19, "must be an integer, got 'x'"),
        (GOOD.replace("    guard: x > t", "    priority: 1.5"), 11, 15, "must be an integer"),
        (GOOD.replace("params: {t: 0.5}", "params: {t: high}"), 2, 13, "must be a number"),
        (GOOD.replace("in: [start]", "in: {start: 0}"), 9, 17, "at least 1"),
        # unknown keys
        (GOOD.replace("    guard: x > t", "    gaurd: x > t"), 11, 5, "unknown key 'gaurd'"),
        (GOOD.replace("{tokens: 1}", "{tokens: 1, color: red}"), 5, 22, "unknown key 'color'"),
        (GOOD + "extra: 1\n", 12, 1, "unknown key 'extra'"),
        # missing keys
        (GOOD.replace("net: demo\n", ""), 1, 1, "missing key 'net'"),
        (GOOD.replace("  - id: go\n    in: [start]\n", "  - id: go\n"), 8, 5, "missing key 'in'"),
        # names
        (GOOD.replace("params: {t: 0.5}", "params: {t: 0.5, min: 1}"), 2, 18, "reserved word"),
        (GOOD.replace("id: go", "id: 'g o'"), 8, 9, "invalid name 'g o'"),
        (GOOD.replace("reads: {x: null}", "reads: {x: 'x + 1'}"), 3, 12, "expected a keyed read"),
        # arcs
        (GOOD.replace("in: [start]", "in: [start, start]"), 9, 17, "listed twice"),
        (GOOD.replace("in: [start]", "in: [x]"), 9, 10, "data place 'x' is read-only"),
        (GOOD.replace("in: [start]", "in: []"), 9, 9, "no input place"),
        # ports
        (GOOD.replace("params:", "ports: {in: [enter]}\nparams:"), 2, 14, "in port 'enter' is not a place"),
        # YAML syntax error
        (GOOD.replace("places:", "places: [oops"), 5, 8, "YAML syntax error"),
        (GOOD.replace("reads: {x: null}", "reads: {x: null"), 4, 7, "YAML syntax error"),
    ],
)
def test_load_errors_name_file_line_column_and_what_was_expected(tmp_path, text, line, column, words):
    e = load_error(tmp_path, text)
    assert words in e.message
    assert (e.line, e.column) == (line, column), str(e)
    assert str(e).startswith(f"{e.file}:{line}:{column}: ")


def test_unknown_place_lists_the_valid_ones(tmp_path):
    e = load_error(tmp_path, GOOD.replace("in: [start]", "in: [strat]"))
    assert "expected one of: start, done" in str(e)


def test_unknown_key_lists_the_valid_ones(tmp_path):
    e = load_error(tmp_path, GOOD.replace("    guard: x > t", "    gaurd: x > t"))
    assert "expected one of: bind, doc, guard, id, in, inhibit, out, priority, stage, subnet" in str(e)


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n"])
def test_an_empty_file_is_an_error(tmp_path, text):
    e = load_error(tmp_path, text)
    assert "empty file" in e.message and e.line == 1


def test_a_file_that_is_not_a_mapping_is_an_error(tmp_path):
    e = load_error(tmp_path, "- a\n- b\n")
    assert "must be a mapping" in e.message


@pytest.mark.parametrize(
    "guard, line, column",
    [
        ("guard: x > tt", 11, 16),  # plain
        ("guard: 'x > tt'", 11, 17),  # single-quoted
        ('guard: "x > tt"', 11, 17),  # double-quoted
        ("guard: >-\n      x > t\n      and tt > 0", 13, 11),  # folded
        ("guard: |-\n      x > t or\n      tt > 0", 13, 7),  # literal
        ("guard: x > t and\n      tt > 0", 12, 7),  # plain, two lines
    ],
)
def test_guard_errors_point_inside_the_yaml_scalar(tmp_path, guard, line, column):
    e = load_error(tmp_path, GOOD.replace("guard: x > t", guard))
    assert isinstance(e, GuardError)
    assert (e.line, e.column) == (line, column), str(e)


def subnet_parent(sub: str, bind: str) -> str:
    return f"""\
net: parent
places: {{start: {{tokens: 1}}, a: {{outcome: a}}, b: {{outcome: b}}}}
transitions:
  - id: s
    subnet: {sub}
    bind: {bind}
"""


SUB = """\
net: child
ports: {in: [enter], out: [hi, lo]}
places: {enter: {}, hi: {}, lo: {}}
transitions:
  - {id: t, in: [enter], out: [hi]}
"""


def test_missing_port_in_a_bind(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    e = load_error(tmp_path, subnet_parent("child", "{enter: start, hi: a}"))
    assert (e.line, e.column) == (6, 11)
    assert "misses port(s) 'lo'" in e.message and "enter, hi, lo" in e.message


def test_bind_to_an_unknown_port(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    e = load_error(tmp_path, subnet_parent("child", "{enter: start, hi: a, lo: b, mid: a}"))
    assert (e.line, e.column) == (6, 40)
    assert "'mid' is not a port of sub-net 'child'" in e.message


def test_bind_to_an_unknown_place(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    e = load_error(tmp_path, subnet_parent("child", "{enter: start, hi: a, lo: c}"))
    assert (e.line, e.column) == (6, 37)
    assert "bound to 'c', which is not a place" in e.message


def test_an_unknown_subnet_of_a_net_given_as_text_names_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(LoadError) as e:
        petri.load(subnet_parent("chlid", "{enter: start}"), filename="<stdin>")
    assert e.value.message == (f"unknown sub-net 'chlid': no chlid.yaml in the current folder "
                               f"{tmp_path}; expected one of: none found")
    assert "next to this file" in load_error(tmp_path, subnet_parent("chlid", "{enter: start}")).message


def test_unknown_subnet_file(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    e = load_error(tmp_path, subnet_parent("chlid", "{enter: start}"))
    assert (e.line, e.column) == (5, 13)
    assert "unknown sub-net 'chlid'" in e.message and "child" in e.message
    e = load_error(tmp_path, subnet_parent("sub/chlid.yaml", "{enter: start}"))
    assert (e.line, e.column) == (5, 13)


def test_subnet_keys_are_not_mixed_with_arcs(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    text = subnet_parent("child", "{enter: start, hi: a, lo: b}") + "    in: [start]\n"
    e = load_error(tmp_path, text)
    assert (e.line, e.column) == (7, 5)
    assert "not allowed on a substitution transition" in e.message


def test_a_subnet_cycle_is_an_error():
    with pytest.raises(LoadError) as e:
        petri.load(FIXTURES / "core_cycle_a.yaml")
    assert "sub-net cycle: core_cycle_a.yaml -> core_cycle_b.yaml -> core_cycle_a.yaml" in str(e.value)
    assert e.value.file.endswith("core_cycle_b.yaml") and e.value.line == 6


def test_subnet_paths_may_not_leave_the_root_folder(tmp_path):
    (tmp_path / "child.yaml").write_text(SUB)
    root = tmp_path / "inner"
    root.mkdir()
    e = load_error(root, subnet_parent("../child.yaml", "{enter: start, hi: a, lo: b}"))
    assert "leaves the root net's folder" in e.message and e.line == 5
    net = petri.load(root / "net.yaml", allow_outside=True)
    assert net.substitutions[0].net.name == "child"


def test_subnets_by_name_are_found_in_search_paths(tmp_path):
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / "child.yaml").write_text(SUB)
    (tmp_path / "net.yaml").write_text(subnet_parent("child", "{enter: start, hi: a, lo: b}"))
    net = petri.load(tmp_path / "net.yaml", search_paths=[lib])
    assert net.substitutions[0].net.name == "child"
    assert petri.load("child", search_paths=[lib]).name == "child"


def test_a_reused_subnet_is_loaded_once():
    net = petri.load(FIXTURES / "core_twice.yaml")
    one, two = net.substitutions
    assert one.net is two.net


def test_keyed_reads_in_guards_become_data_places():
    sub = petri.load(FIXTURES / "core_subsub.yaml")
    assert sub.data["v"].read == "m(A | B)" and sub.data["v"].key == "m(A|B)"
    assert sub.data["m(C)"].key == "m(C)"


def test_a_binder_keys_the_reads_and_its_errors_point_at_the_read(tmp_path):
    class Binder:
        functions = {"m"}

        def key(self, func, arg):
            if arg == "bad":
                raise ValueError("no such element")
            return f"{func}<{arg}>"

    text = GOOD.replace("reads: {x: null}", "reads: {x: m(A)}")
    assert petri.load(text, binder=Binder()).data["x"].key == "m<A>"
    path = tmp_path / "n.yaml"
    path.write_text(GOOD.replace("reads: {x: null}", "reads: {x: m(bad)}"))
    with pytest.raises(LoadError) as e:
        petri.load(path, binder=Binder())
    assert (e.value.line, e.value.column) == (3, 12) and "no such element" in str(e.value)


def test_unknown_keyed_read_functions_are_rejected(tmp_path):
    e = load_error(tmp_path, GOOD.replace("guard: x > t", "guard: q(A) > t"))
    assert "unknown function 'q'" in e.message
    ok = GOOD.replace("guard: x > t", "guard: q(A) > t").replace("net: demo", "net: demo\nfunctions: [q]")
    assert petri.load(ok).data["q(A)"].key == "q(A)"


def test_yaml_aliases_cannot_explode(tmp_path):
    bomb = "a: &a [1,1,1,1,1,1,1,1,1,1]\n"
    for i in range(1, 8):
        prev = chr(ord("a") + i - 1)
        cur = chr(ord("a") + i)
        bomb += f"{cur}: &{cur} [" + ",".join(f"*{prev}" for _ in range(10)) + "]\n"
    e = load_error(tmp_path, bomb)
    assert "too many YAML nodes" in e.message


def test_python_tags_are_refused(tmp_path):
    e = load_error(tmp_path, "net: !!python/object/apply:os.system ['true']\n")
    assert "YAML" in e.message


EVERY_KEY = """\
net: full
doc: every key the schema allows
choice: first
functions: [n]
ports: {in: [start], out: [done]}
params: {t: 0.5, u: {default: 0.2, min: 0, max: 1, doc: a ranged param}}
reads: {x: null, y: {read: m(A), min: -1, max: 2, doc: a ranged read}}
places:
  start: {tokens: 1, capacity: 2, doc: the start}
  done: {outcome: finished}
transitions:
  - {id: go, doc: goes, stage: S, in: {start: 1}, out: [done], inhibit: [done],
     guard: x > t and n(Q) >= 0, priority: 3}
  - {id: sub, subnet: child, bind: {a: start, b: done}}
"""
CHILD = "net: child\nports: {in: [a], out: [b]}\nplaces: {a: {}, b: {}}\ntransitions: []\n"


def test_every_key_the_schema_allows_reaches_the_model(tmp_path):
    """The schema is the one list of keys; each of them must mean something to the loader."""
    schema = load_schema("net")
    defs = schema["$defs"]
    used = {"net": set(schema["properties"]), "ports": set(schema["properties"]["ports"]["properties"]),
            "param": set(defs["param"]["properties"]), "read": set(defs["read"]["properties"]),
            "place": set(defs["place"]["properties"]), "transition": set(defs["transition"]["properties"])}
    assert used == {
        "net": {"net", "doc", "choice", "functions", "ports", "params", "reads", "places", "transitions"},
        "ports": {"in", "out"}, "param": {"default", "min", "max", "doc"},
        "read": {"read", "min", "max", "doc"}, "place": {"tokens", "capacity", "outcome", "doc"},
        "transition": {"id", "doc", "stage", "in", "out", "inhibit", "guard", "priority",
                       "subnet", "bind"}}
    (tmp_path / "child.yaml").write_text(CHILD)
    (tmp_path / "full.yaml").write_text(EVERY_KEY)
    net = petri.load(tmp_path / "full.yaml")
    assert (net.name, net.doc, net.choice, net.ports_in, net.ports_out) == \
        ("full", "every key the schema allows", "first", ("start",), ("done",))
    assert dict(net.params) == {"t": 0.5, "u": 0.2}
    u = net.param_ranges["u"]
    assert (u.low, u.high, u.doc) == (0, 1, "a ranged param")
    y = net.data["y"]
    assert (y.read, y.key, y.low, y.high) == ("m(A)", "m(A)", -1, 2)
    start, done = net.places["start"], net.places["done"]
    assert (start.tokens, start.capacity, start.doc, done.outcome) == (1, 2, "the start", "finished")
    go = net.transitions[0]
    assert (go.id, go.doc, go.stage, dict(go.inputs), dict(go.outputs), dict(go.inhibit),
            go.guard.text, go.priority) == ("go", "goes", "S", {"start": 1}, {"done": 1},
                                            {"done": 1}, "x > t and n(Q) >= 0", 3)
    assert net.data["n(Q)"].read == "n(Q)"   # 'functions' lets guards read n(...)
    sub = net.substitutions[0]
    assert (sub.id, sub.net.name, dict(sub.bind)) == ("sub", "child", {"a": "start", "b": "done"})


def test_schemas_are_valid_draft_2020_12():
    import jsonschema

    for kind in ("net", "netest"):
        jsonschema.Draft202012Validator.check_schema(load_schema(kind))


def test_fixtures_validate_against_the_schema():
    import jsonschema
    import yaml

    validator = jsonschema.Draft202012Validator(load_schema("net"))
    for path in FIXTURES.glob("core_*.yaml"):
        assert not list(validator.iter_errors(yaml.safe_load(path.read_text()))), path
