"""YAML net tests: the runner (petri.testing) and the pytest plugin (petri.pytest_plugin)."""
from __future__ import annotations

import shutil
import textwrap

import pytest

import petri.binders
from ext_nets import FIXTURES, fixture
from petri.errors import LoadError
from petri.testing import _CASE_KEYS, _TOP_KEYS, load_test_file, run_file, run_paths

pytest_plugins = ["pytester"]


class SortedBinder:
    """A stand-in for the application's binder: ``m(B|A)`` and ``m(A|B)`` are one key."""

    functions = {"m"}

    def key(self, func: str, arg: str) -> str:
        parts = [p.strip() for p in arg.split("|")]
        if not all(parts):
            raise ValueError(f"empty alternative in {arg!r}")
        return f"{func}({'|'.join(sorted(parts))})"


@pytest.fixture
def sorted_binder(monkeypatch):
    real = petri.binders.get
    monkeypatch.setattr(petri.binders, "get",
                        lambda name: SortedBinder() if name == "ext_sorted" else real(name))


# ---------------------------------------------------------------- the runner


def test_a_file_whose_cases_all_pass():
    result = run_file(FIXTURES / "ext_cases_ok.yaml")
    assert [c.passed for c in result.cases] == [True, True, True]
    assert result.error is None


def test_case_params_override_the_file_params():
    result = run_file(FIXTURES / "ext_cases_ok.yaml")
    assert result.cases[2].outcome == "B"


def test_a_wrong_outcome_says_expected_and_got_and_shows_the_path():
    case = run_file(FIXTURES / "ext_cases_fail.yaml").cases[1]
    assert not case.passed
    assert "outcome: expected 'A', got 'B'" in case.message
    assert "fired: ext_cascade/go_on, ext_cascade/pick/to_B" in case.message


def test_a_wrong_fired_path_shows_a_diff():
    case = run_file(FIXTURES / "ext_cases_fail.yaml").cases[2]
    assert case.message.splitlines() == [
        "fired: expected (-) vs got (+):",
        "  - ext_cascade/go_on",
        "  + ext_cascade/gate",
    ]


def test_an_unknown_input_is_an_error_naming_the_case_at_its_key():
    case = run_file(FIXTURES / "ext_cases_fail.yaml").cases[3]
    assert not case.passed and case.error
    assert "case 'unknown input': unknown input 'z'" in case.message
    assert "ext_cases_fail.yaml:14:14:" in case.message   # the key z, not the case's line


def test_the_summary_and_coverage_lines():
    summary = run_paths([FIXTURES / "ext_cases_ok.yaml", FIXTURES / "ext_cases_fail.yaml"])
    lines = summary.lines()
    assert "4 passed, 3 failed" in lines
    assert "4/4 transitions fired" in lines
    assert summary.exit_status == 1
    assert lines[0] == "PASS ext_cases_ok.yaml: the gate holds on a high u"


def test_coverage_names_the_transitions_no_case_fired(tmp_path):
    for name in ("cascade", "pick"):
        shutil.copy(fixture(name), tmp_path)
    (tmp_path / "t.yaml").write_text(
        "net: ext_cascade.yaml\ncases:\n  - {name: hold, inputs: {u: 1}, outcome: hold}\n")
    summary = run_paths([tmp_path / "t.yaml"])
    assert summary.lines()[-3:] == [
        "1 passed, 0 failed",
        "1/4 transitions fired",
        "not fired: ext_cascade/go_on, ext_cascade/pick/to_A, ext_cascade/pick/to_B",
    ]
    assert summary.exit_status == 0


def test_a_net_given_by_name_is_found_next_to_the_test_file():
    test = load_test_file(FIXTURES / "ext_cases_fail.yaml")  # net: ext_cascade
    assert test.net_path == fixture("cascade").resolve()


def test_a_net_resolver_finds_named_nets_elsewhere(tmp_path):
    (tmp_path / "t.yaml").write_text("net: elsewhere\ncases: []\n")
    test = load_test_file(tmp_path / "t.yaml", resolve_net=lambda name: fixture("cascade"))
    assert test.transitions[0] == "ext_cascade/gate"


def test_keyed_reads_are_matched_through_the_binder(sorted_binder):
    result = run_file(FIXTURES / "ext_cases_keyed.yaml")
    assert [(c.name, c.passed, c.message) for c in result.cases] == [
        (c.name, True, "") for c in result.cases]


def test_an_unregistered_binder_fails_the_file_with_the_registered_names():
    result = run_file(FIXTURES / "ext_cases_keyed.yaml")
    assert "no binder named 'ext_sorted'" in result.error
    assert result.failed == 1


@pytest.mark.parametrize("text, message", [
    ("cases: []\n", "missing key 'net' in a net test"),
    ("net: ext_cascade\ncases: []\nextra: 1\n", "unknown key 'extra' in a net test"),
    ("net: no_such_net\ncases: []\n", "net 'no_such_net' not found"),
])
def test_a_malformed_test_file_is_a_load_error_with_its_line(tmp_path, text, message):
    path = tmp_path / "t.yaml"
    shutil.copy(fixture("cascade"), tmp_path)
    shutil.copy(fixture("pick"), tmp_path)
    path.write_text(text.replace("ext_cascade", "ext_cascade.yaml"))
    with pytest.raises(LoadError, match=message) as info:
        load_test_file(path)
    assert str(info.value).startswith(str(path))


@pytest.mark.parametrize("case, message", [
    ("{name: a, outcome: A, colour: red}", "unknown key 'colour' in case 1"),
    ("{name: a}", "missing key 'outcome' in case 1"),
    ("{name: a, outcome: A, inputs: {x: high}}", "input 'x' must be a number"),
])
def test_a_malformed_case_is_that_cases_error_with_its_line(tmp_path, case, message):
    """A broken case does not stop the file (issue 14 item 6): it is that case's ERROR."""
    path = tmp_path / "t.yaml"
    shutil.copy(fixture("cascade"), tmp_path)
    shutil.copy(fixture("pick"), tmp_path)
    path.write_text(f"net: ext_cascade.yaml\ncases:\n  - {case}\n"
                    "  - {name: fine, inputs: {x: 0.9}, outcome: A}\n")
    result = run_file(path)
    broken, other = result.cases
    assert broken.error and message in broken.message and f"{path}:3:" in broken.message
    assert other.name == "fine" and not other.error


def test_the_keys_the_runner_accepts_are_the_schemas():
    from petri.loader import load_schema

    schema = load_schema("netest")
    assert _TOP_KEYS == set(schema["properties"])
    assert _CASE_KEYS == set(schema["$defs"]["case"]["properties"])


# ---------------------------------------------------------------- the pytest plugin


def _copy_net(pytester):
    for name in ("cascade", "pick"):
        pytester.makefile(".yaml", **{f"ext_{name}": fixture(name).read_text()})


CASES = textwrap.dedent("""\
    net: ext_cascade.yaml
    cases:
      - name: gate holds
        inputs: {u: 0.9}
        outcome: hold
      - name: A wins
        inputs: {x: 0.6, y: 0.2}
        outcome: A
    """)


def test_the_plugin_collects_one_item_per_case(pytester):
    _copy_net(pytester)
    pytester.makefile(".yaml", test_cascade=CASES)
    result = pytester.runpytest("-v")
    result.assert_outcomes(passed=2)
    result.stdout.fnmatch_lines(["*test_cascade.yaml::gate holds PASSED*",
                                 "*petri net coverage*", "3/4 transitions fired",
                                 "not fired: ext_cascade/pick/to_B"])


def test_a_failing_case_is_reported_readably(pytester):
    _copy_net(pytester)
    pytester.makefile(".yaml", test_cascade=CASES.replace("outcome: A", "outcome: B"))
    result = pytester.runpytest()
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*net test case 'A wins' in test_cascade.yaml failed:*",
                                 "*outcome: expected 'B', got 'A'*"])
    assert "Traceback" not in result.stdout.str()


def test_the_plugin_leaves_other_yaml_files_and_python_tests_alone(pytester):
    pytester.makefile(".yaml", test_config="settings: {a: 1}\n", other="cases: []\n")
    pytester.makepyfile(test_plain="def test_one():\n    assert 1 + 1 == 2\n")
    result = pytester.runpytest()
    result.assert_outcomes(passed=1)
    assert "petri net coverage" not in result.stdout.str()


def test_a_test_file_that_does_not_load_is_a_collection_error_in_one_line(pytester):
    pytester.makefile(".yaml", test_broken="net: missing.yaml\ncases: []\n")
    result = pytester.runpytest()
    result.assert_outcomes(errors=1)
    result.stdout.fnmatch_lines(["*test_broken.yaml:1:6: net 'missing.yaml' not found*"])
    assert "Traceback" not in result.stdout.str()


def test_a_folder_is_searched_for_test_files(tmp_path):
    for name in ("cascade", "pick"):
        shutil.copy(fixture(name), tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "test_a.yaml").write_text(
        "net: ../ext_cascade.yaml\ncases:\n  - {name: hold, inputs: {u: 1}, outcome: hold}\n")
    (tmp_path / "notes.yaml").write_text("cases: []\n")
    summary = run_paths([tmp_path])
    assert [f.path.name for f in summary.files] == ["test_a.yaml"]
    assert summary.passed == 1


PLAIN_REPORTS = textwrap.dedent("""\
    def _plain(value):
        if isinstance(value, dict):
            return all(_plain(k) and _plain(v) for k, v in value.items())
        if isinstance(value, (list, tuple)):
            return all(_plain(v) for v in value)
        return type(value) in (str, int, float, bool, type(None))


    def pytest_configure(config):
        global CONFIG
        CONFIG = config


    def pytest_runtest_logreport(report):
        data = CONFIG.hook.pytest_report_to_serializable(config=CONFIG, report=report)
        assert _plain(data), data
    """)


def test_the_plugins_reports_hold_only_plain_values_so_xdist_can_send_them(pytester):
    """execnet (pytest-xdist) sends builtin types only: a YAML string subclass would not go."""
    _copy_net(pytester)
    pytester.makefile(".yaml", test_cascade=CASES.replace("outcome: A", "outcome: B"))
    pytester.makeconftest(PLAIN_REPORTS)
    pytester.runpytest().assert_outcomes(passed=1, failed=1)
