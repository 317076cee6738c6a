"""pytest plugin: collect YAML net tests (``test_*.yaml`` with a top-level ``cases:`` key).

Registered under the ``pytest11`` entry point as ``petri_nets``, so it loads in every pytest
run: it imports nothing heavy at import time and ignores every other file.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

__all__ = ["pytest_collect_file", "pytest_terminal_summary", "NetTestYamlFile", "NetTestItem",
           "NetCaseFailure"]

_COVERAGE_KEY = pytest.StashKey["Coverage"]()


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    """Collect a YAML net test file; leave every other file alone."""
    if not (file_path.name.startswith("test_") and file_path.suffix in (".yaml", ".yml")):
        return None
    from petri.yamlio import has_top_key

    return NetTestYamlFile.from_parent(parent, path=file_path) \
        if has_top_key(file_path, "cases") else None


class NetCaseFailure(Exception):
    """A net-test case did not give what it expected (carries the runner's message)."""


def _failure(excinfo: Any, what: str) -> str | None:
    """One line (plus the runner's details) for a petri error; ``None``: pytest's report."""
    from petri.errors import PetriError

    if isinstance(excinfo.value, NetCaseFailure):
        return f"{what} failed:\n{excinfo.value}"
    if isinstance(excinfo.value, PetriError):
        return f"{what}: {excinfo.value}"
    return None


class NetTestYamlFile(pytest.File):
    """One YAML net test file: one item per case."""

    def collect(self):
        from petri.testing import load_test_file

        loaded = load_test_file(self.path)
        for index, case in enumerate(loaded.cases):
            yield NetTestItem.from_parent(self, name=case.name, loaded=loaded, index=index)

    def repr_failure(self, excinfo, style=None):  # noqa: D102 - pytest hook
        return _failure(excinfo, f"net test file {self.path.name} does not load") or \
            super().repr_failure(excinfo, style=style)


class NetTestItem(pytest.Item):
    """One case of a YAML net test."""

    def __init__(self, *, loaded: Any, index: int, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.loaded = loaded
        self.index = index

    def runtest(self) -> None:
        from petri.testing import Coverage, run_case

        result = run_case(self.loaded, self.index)
        coverage = self.config.stash.setdefault(_COVERAGE_KEY, Coverage())
        coverage.add(str(self.loaded.net_path), self.loaded.transitions, result.fired)
        if not result.passed:
            raise NetCaseFailure(result.message)

    def repr_failure(self, excinfo, style=None):  # noqa: D102 - pytest hook
        return _failure(excinfo, f"net test case {self.name!r} in {self.path.name}") or \
            super().repr_failure(excinfo, style=style)

    def reportinfo(self):
        return self.path, None, f"net case: {self.name}"


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:
    """Print the transition coverage of the net tests that ran (nothing when none ran)."""
    cov = config.stash.get(_COVERAGE_KEY, None)
    if cov is None or not cov.nets:
        return
    terminalreporter.section("petri net coverage")
    for line in cov.lines():
        terminalreporter.write_line(line)
