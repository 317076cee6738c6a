"""Net tests (YAML) hold the line too (issue 14 items 5, 6, 10; issue 13 item 3).

A test's ``net:`` is confined like sub-net paths and never leaks a file into a message; a
broken case is that case's ERROR while every other case and file still runs; NaN and huge
inputs are refused at their key; masses summing above 1 are refused through the binder; a
shipped net's name works the same under ``dsmt-grasp test`` and pytest's plugin; the root
conftest runs without hypothesis.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from cli.main import main

ROOT = Path(__file__).parents[2]
CASE = "  - name: {name}\n    inputs: {{{inputs}}}\n    outcome: {outcome}\n"
GOOD = CASE.format(name="sphere wins", inputs="m(Sp): 0.9, m(Sp|Pa|Cy): 0.1", outcome="Sp")


def write_test(folder: Path, name: str, net: str, cases: str = GOOD, binder: bool = True) -> Path:
    path = folder / name
    path.write_text(f"net: {net}\n" + ("binder: dsmt\n" if binder else "") + "cases:\n" + cases)
    return path


def run_test(paths, capsys) -> tuple[int, str]:
    status = main(["test", *map(str, paths)])
    out, err = capsys.readouterr()
    return status, out + err


@pytest.fixture
def secret(tmp_path: Path) -> Path:
    """A file outside the test folder whose content must never show up in a message."""
    path = tmp_path / "secret.txt"
    path.write_text("root:x:0:0:TOP-SECRET-CONTENT:/root:/bin/bash\n" * 50)
    return path


@pytest.mark.parametrize("how", ["absolute", "relative", "symlink", "not yaml", "device link"])
def test_a_net_outside_the_tests_folder_is_refused_without_its_content(tmp_path, secret, capsys, how):
    tests = tmp_path / "project" / "tests"
    tests.mkdir(parents=True)
    net = {"absolute": str(secret), "relative": "../../secret.txt", "symlink": "linked.yaml",
           "not yaml": "notes.txt", "device link": "zero.yaml"}[how]
    if how == "symlink":
        (tests / "linked.yaml").symlink_to(secret)
    elif how == "not yaml":
        (tests / "notes.txt").write_text(secret.read_text())
    elif how == "device link":
        (tests / "zero.yaml").symlink_to("/dev/zero")   # a link only: /dev is never opened
    write_test(tests, "test_leak.yaml", net)
    status, text = run_test([tests / "test_leak.yaml"], capsys)
    assert status == 1 and "ERROR" in text
    assert "TOP-SECRET" not in text and "root:x" not in text
    expected = {"absolute": "absolute path", "relative": "outside", "symlink": "outside",
                "not yaml": "not a .yaml or .yml file", "device link": "outside"}[how]
    assert expected in text


def test_a_net_read_as_a_yaml_scalar_is_quoted_as_a_short_excerpt(tmp_path, capsys):
    (tmp_path / "scalar.yaml").write_text("x" * 5000 + "\n")
    write_test(tmp_path, "test_scalar.yaml", "scalar.yaml")
    status, text = run_test([tmp_path / "test_scalar.yaml"], capsys)
    assert status == 1 and "(5000 characters)" in text and "x" * 100 not in text


def test_a_broken_case_is_its_error_and_the_other_cases_and_files_run(tmp_path, capsys):
    big = "9" * 400
    cases = (CASE.format(name="huge", inputs=f"m(Sp): {big}", outcome="Sp") + GOOD
             + CASE.format(name="not a number", inputs="m(Sp): .nan", outcome="Sp")
             + CASE.format(name="infinite", inputs="m(Sp): .inf", outcome="Sp"))
    first = write_test(tmp_path, "test_a.yaml", "decision", cases)
    second = write_test(tmp_path, "test_b.yaml", "decision")
    status, text = run_test([first, second], capsys)
    assert status == 1
    lines = text.splitlines()
    assert "ERROR test_a.yaml: huge" in lines and "PASS test_a.yaml: sphere wins" in lines
    assert "ERROR test_a.yaml: not a number" in lines and "ERROR test_a.yaml: infinite" in lines
    assert "PASS test_b.yaml: sphere wins" in lines and "2 passed, 3 failed" in lines
    assert "an integer of about 401 digits, too large" in text and big not in text
    assert "must be a finite number, got nan" in text and "got inf" in text
    assert "test_a.yaml:5:21:" in text   # the huge value's own place


def test_masses_summing_above_one_are_refused_through_the_binder(tmp_path, capsys):
    cases = (CASE.format(name="too much", inputs="m(Sp): 0.7, m(Pa): 0.6", outcome="Sp")
             + CASE.format(name="partial", inputs="m(Sp): 0.7", outcome="Sp"))
    status, text = run_test([write_test(tmp_path, "test_sum.yaml", "decision", cases)], capsys)
    assert status == 1
    assert "ERROR test_sum.yaml: too much" in text and "sum to 1.3, above 1" in text
    assert "PASS test_sum.yaml: partial" in text   # absent elements count 0


def test_an_unknown_input_points_at_its_key(tmp_path, capsys):
    cases = ("  - name: typo\n    outcome: Sp\n    inputs:\n      m(Sp): 0.5\n"
             "      m(Qq): 0.5\n")
    status, text = run_test([write_test(tmp_path, "test_key.yaml", "decision", cases)], capsys)
    assert status == 1 and "test_key.yaml:8:7:" in text and "m(Qq)" in text


def test_a_shipped_net_name_passes_under_the_cli_and_under_pytest(tmp_path, capsys):
    path = write_test(tmp_path, "test_shipped.yaml", "decision")
    status, text = run_test([path], capsys)
    assert status == 0 and "1 passed, 0 failed" in text
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           str(path)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "1 passed" in done.stdout


def test_the_root_conftest_runs_without_hypothesis():
    """`pytest nets/` in a checkout without the dev extra: hypothesis is not installed."""
    code = ("import sys, runpy; sys.modules['hypothesis'] = None; "
            f"runpy.run_path({str(ROOT / 'conftest.py')!r}); print('loaded')")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0 and done.stdout.strip() == "loaded", done.stderr
