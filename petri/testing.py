"""Net unit tests written in YAML: load a test file, run its cases, report and cover.

A test file names a net and lists cases (format: ``docs/net-format.md``)::

    net: ../sub_p2.yaml          # relative to the test file, or a net name
    binder: dsmt                 # optional: entry point in group petri.binders
    params: {t_B: 0.3}           # optional: defaults for every case
    cases:
      - name: Sp&Pa wins
        inputs: {m(Sp&Pa): 0.5, m(Sp): 0.3}
        outcome: Sp
        fired: [sub_p2/SpPa_to_Sp]   # optional: the exact ordered fired paths

Inputs are given by data-place name or by keyed read; a keyed read is resolved through the
binder, so any spelling the binder accepts matches (``m(Cy|Pa)`` for a net reading
``m(Pa|Cy)``). Absent inputs count 0; an input the net does not read is an error naming the
case. :func:`run_paths` ends with ``N passed, M failed`` and ``K/T transitions fired``.
"""
from __future__ import annotations

import difflib
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from petri.errors import LoadError, PetriError
from petri.model import Location

__all__ = [
    "Case",
    "NetTestFile",
    "CaseResult",
    "FileResult",
    "Summary",
    "Coverage",
    "NetResolver",
    "load_test_file",
    "run_case",
    "run_file",
    "run_paths",
    "find_test_files",
]

NetResolver = Callable[[str], "Path | None"]
"""Turns a ``net:`` value that is not a file next to the test into a path (or ``None``)."""

_TOP_KEYS = {"net", "binder", "params", "cases", "doc"}
_CASE_KEYS = {"name", "inputs", "params", "outcome", "fired", "doc"}


@dataclass(frozen=True)
class Case:
    """One case of a net test file."""

    name: str
    inputs: Mapping[str, float]
    params: Mapping[str, float]
    outcome: str
    fired: tuple[str, ...] | None = None
    loc: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class NetTestFile:
    """A loaded net test file: its cases and the compiled net they run on."""

    path: Path
    net_path: Path
    cases: tuple[Case, ...]
    machine: Any
    transitions: tuple[str, ...]
    keys: Mapping[str, str]  # every accepted input name (data place or key) -> input key
    binder: Any = None

    @property
    def net_id(self) -> str:
        """Identifies the net for coverage (its resolved file path)."""
        return str(self.net_path)


@dataclass(frozen=True)
class CaseResult:
    """What one case gave: ``passed``, and a message saying expected vs got when not."""

    name: str
    passed: bool
    message: str = ""
    outcome: str | None = None
    fired: tuple[str, ...] = ()


@dataclass(frozen=True)
class FileResult:
    """The results of one test file (``error`` set, and no cases, when it does not load)."""

    path: Path
    cases: tuple[CaseResult, ...] = ()
    net_id: str = ""
    transitions: tuple[str, ...] = ()
    error: str | None = None

    @property
    def passed(self) -> int:
        return sum(c.passed for c in self.cases)

    @property
    def failed(self) -> int:
        return sum(not c.passed for c in self.cases) + (self.error is not None)


class Coverage:
    """Transition coverage per net: which transitions some case fired.

    Examples
    --------
    >>> cov = Coverage()
    >>> cov.add("n.yaml", ("n/a", "n/b"), ("n/a",))
    >>> cov.lines()
    ['1/2 transitions fired', 'not fired: n/b']
    """

    def __init__(self) -> None:
        self.nets: dict[str, tuple[tuple[str, ...], set[str]]] = {}

    def add(self, net_id: str, transitions: Sequence[str], fired: Iterable[str]) -> None:
        """Record the transitions of ``net_id`` and those a case fired."""
        entry = self.nets.setdefault(net_id, (tuple(transitions), set()))
        entry[1].update(fired)

    @property
    def total(self) -> int:
        return sum(len(ts) for ts, _ in self.nets.values())

    @property
    def covered(self) -> int:
        return sum(len(set(ts) & done) for ts, done in self.nets.values())

    def unfired(self) -> list[str]:
        """The transitions no case fired, net by net, in net order."""
        return [t for ts, done in self.nets.values() for t in ts if t not in done]

    def lines(self) -> list[str]:
        """``K/T transitions fired``, then the transitions not fired (when any)."""
        out = [f"{self.covered}/{self.total} transitions fired"]
        missing = self.unfired()
        if missing:
            out.append("not fired: " + ", ".join(missing))
        return out


@dataclass
class Summary:
    """The results of a whole run over test files."""

    files: list[FileResult] = field(default_factory=list)
    coverage: Coverage = field(default_factory=Coverage)

    @property
    def passed(self) -> int:
        return sum(f.passed for f in self.files)

    @property
    def failed(self) -> int:
        return sum(f.failed for f in self.files)

    @property
    def exit_status(self) -> int:
        """0 when every case passed, 1 otherwise."""
        return 1 if self.failed else 0

    def lines(self) -> list[str]:
        """A report: one line per case (``PASS``/``FAIL``), details, summary, coverage."""
        out: list[str] = []
        for f in self.files:
            if f.error is not None:
                out.append(f"ERROR {f.path}: {f.error}")
            for c in f.cases:
                out.append(f"{'PASS' if c.passed else 'FAIL'} {f.path.name}: {c.name}")
                if not c.passed:
                    out += ["    " + line for line in c.message.splitlines()]
        out.append(f"{self.passed} passed, {self.failed} failed")
        out += self.coverage.lines()
        return out

    def format(self) -> str:
        return "\n".join(self.lines())


# --------------------------------------------------------------------------- loading


def _error(message: str, loc: Location | None, path: Path) -> LoadError:
    return LoadError.at(message, loc) if loc is not None else LoadError(message, file=str(path))


def _resolve_net(ref: str, test_path: Path, resolver: NetResolver | None) -> Path:
    here = test_path.parent
    candidates = [here / ref]
    if not ref.endswith((".yaml", ".yml")) and "/" not in ref:
        candidates += [here / f"{ref}.yaml", here.parent / f"{ref}.yaml"]
    for c in candidates:
        if c.is_file():
            return c.resolve()
    if resolver is not None:
        found = resolver(ref)
        if found is not None:
            return Path(found).resolve()
    raise FileNotFoundError(ref)


def _number(value: Any, what: str, loc: Location | None, path: Path) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _error(f"{what} must be a number, got {value!r}", loc, path)
    return float(value)


def _numbers(doc: Any, key: str, what: str, path: Path) -> dict[str, float]:
    from petri.yamlio import loc_of

    value = doc.get(key)
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise _error(f"{what} must be a mapping of name: number", loc_of(doc, key), path)
    return {str(k): _number(v, f"{what} {k!r}", loc_of(value, k), path) for k, v in value.items()}


def _check_keys(doc: Mapping, allowed: set[str], what: str, path: Path) -> None:
    from petri.yamlio import loc_of

    for key in doc:
        if key not in allowed:
            raise _error(f"unknown key {key!r} in {what}: expected one of {', '.join(sorted(allowed))}",
                         loc_of(doc, key, of_key=True), path)


def _parse_case(doc: Any, index: int, items_loc: Location | None, path: Path) -> Case:
    from petri.yamlio import loc_of

    if not isinstance(doc, Mapping):
        raise _error(f"case {index + 1} must be a mapping with name, inputs, outcome", items_loc, path)
    _check_keys(doc, _CASE_KEYS, f"case {index + 1}", path)
    where = getattr(doc, "loc", items_loc)
    for key in ("name", "outcome"):
        if not isinstance(doc.get(key), str) or not doc.get(key):
            raise _error(f"case {index + 1} needs {key!r} (text)", loc_of(doc, key), path)
    name = str(doc["name"])
    fired = doc.get("fired")
    if fired is not None and (not isinstance(fired, list) or not all(isinstance(x, str) for x in fired)):
        raise _error(f"case {name!r}: 'fired' must be a list of transition paths",
                     loc_of(doc, "fired"), path)
    return Case(
        name=name,
        inputs=_numbers(doc, "inputs", f"case {name!r}: input", path),
        params=_numbers(doc, "params", f"case {name!r}: param", path),
        outcome=str(doc["outcome"]),
        fired=tuple(str(x) for x in fired) if fired is not None else None,
        loc=where,
    )


def _input_keys(machine: Any, flat: Any) -> dict[str, str]:
    keys: dict[str, str] = {k: k for k in machine.inputs}
    for name, data in flat.data.items():
        keys.setdefault(name, data.key)
        keys.setdefault(data.key, data.key)
    return keys


def load_test_file(path: str | os.PathLike[str], *, resolve_net: NetResolver | None = None) -> NetTestFile:
    """Load a YAML net test file and compile the net it names.

    Raises :class:`~petri.errors.LoadError` (``file:line:col``) when the test file or its
    net is invalid, and :class:`~petri.errors.BinderNotFound` for an unregistered binder.
    """
    from petri import binders
    from petri.engine import compile as compile_machine
    from petri.loader import load
    from petri.yamlio import load_yaml, loc_of, read_yaml_file

    path = Path(path)
    try:
        text = read_yaml_file(path, display=str(path))
    except OSError as exc:
        raise LoadError(f"cannot read net test: {exc.strerror}", file=str(path)) from None
    doc = load_yaml(text, str(path))
    if not isinstance(doc, Mapping):
        raise LoadError("a net test must be a mapping with 'net' and 'cases'", file=str(path), line=1, column=1)
    _check_keys(doc, _TOP_KEYS, "a net test", path)
    for key in ("net", "cases"):
        if key not in doc:
            raise LoadError(f"a net test needs {key!r}", file=str(path), line=1, column=1)
    ref = doc["net"]
    if not isinstance(ref, str):
        raise _error("'net' must be a path or a net name", loc_of(doc, "net"), path)
    try:
        net_path = _resolve_net(ref, path, resolve_net)
    except FileNotFoundError:
        raise _error(f"net {ref!r} not found: expected a path relative to {path.parent} "
                     "or the name of a net", loc_of(doc, "net"), path) from None
    binder = None
    if doc.get("binder") is not None:
        if not isinstance(doc["binder"], str):
            raise _error("'binder' must be the name of a registered binder", loc_of(doc, "binder"), path)
        binder = binders.get(str(doc["binder"]))
        if callable(getattr(binder, "for_net", None)):  # a binder may depend on the net's folder
            binder = binder.for_net(str(net_path))
    cases_doc = doc["cases"]
    if not isinstance(cases_doc, list):
        raise _error("'cases' must be a list of cases", loc_of(doc, "cases"), path)
    defaults = _numbers(doc, "params", "param", path)
    cases = []
    for i, item in enumerate(cases_doc):
        case = _parse_case(item, i, loc_of(cases_doc, i), path)
        cases.append(Case(case.name, case.inputs, {**defaults, **case.params}, case.outcome,
                          case.fired, case.loc))
    machine = compile_machine(load(net_path, binder=binder), binder=binder)
    flat = machine.net
    return NetTestFile(
        path=path,
        net_path=net_path,
        cases=tuple(cases),
        machine=machine,
        transitions=tuple(t.path for t in flat.transitions),
        keys=_input_keys(machine, flat),
        binder=binder,
    )


# --------------------------------------------------------------------------- running


def _bind(test: NetTestFile, case: Case) -> dict[str, float]:
    """The run values of a case: every input key, absent ones 0."""
    from petri.guards import default_key, split_keyed_read

    values = {k: 0.0 for k in test.machine.inputs}
    given: dict[str, str] = {}
    for name, value in case.inputs.items():
        key = test.keys.get(name)
        if key is None:
            split = split_keyed_read(name)
            if split is not None:
                func, arg = split
                if test.binder is not None and func in test.binder.functions:
                    try:
                        key = test.binder.key(func, arg)
                    except ValueError as exc:
                        raise LoadError.at(f"case {case.name!r}: invalid input {name!r}: {exc}",
                                           case.loc) from None
                else:
                    key = default_key(func, arg)
                if key not in values:
                    key = None
        if key is None:
            valid = ", ".join(sorted(test.keys))
            raise LoadError.at(f"case {case.name!r}: unknown input {name!r}: the net reads {valid}",
                               case.loc)
        if key in given and values[key] != value:
            raise LoadError.at(f"case {case.name!r}: inputs {given[key]!r} and {name!r} are the "
                               f"same value {key!r} with different numbers", case.loc)
        given[key] = name
        values[key] = value
    return values


def _fired_diff(expected: Sequence[str], got: Sequence[str]) -> str:
    lines = difflib.ndiff(list(expected), list(got))
    return "\n".join("  " + line for line in lines if not line.startswith("?"))


def run_case(test: NetTestFile, index: int) -> CaseResult:
    """Run case ``index`` of a loaded test file.

    A case whose inputs do not fit the net, or whose run raises a
    :class:`~petri.errors.PetriError`, fails with that message.
    """
    case = test.cases[index]
    try:
        values = _bind(test, case)
        result = test.machine.run(values, params=case.params or None, trace=False)
    except PetriError as exc:
        return CaseResult(case.name, False, f"error: {exc}")
    fired = tuple(result.fired)
    problems = []
    if result.outcome != case.outcome:
        problems.append(f"outcome: expected {case.outcome!r}, got {result.outcome!r}")
    if case.fired is not None and tuple(case.fired) != fired:
        problems.append("fired: expected (-) vs got (+):\n" + _fired_diff(case.fired, fired))
    if problems and case.fired is None:
        problems.append("fired: " + (", ".join(fired) or "(nothing)"))
    return CaseResult(case.name, not problems, "\n".join(problems), result.outcome, fired)


def run_file(path: str | os.PathLike[str], *, resolve_net: NetResolver | None = None) -> FileResult:
    """Run every case of one test file (a file that does not load gives ``error``)."""
    path = Path(path)
    try:
        test = load_test_file(path, resolve_net=resolve_net)
    except PetriError as exc:
        return FileResult(path, error=str(exc))
    results = tuple(run_case(test, i) for i in range(len(test.cases)))
    return FileResult(path, results, test.net_id, test.transitions)


def find_test_files(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The test files named: files as given, directories searched for ``test_*.yaml``."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out += sorted(q for q in p.rglob("test_*.y*ml") if q.suffix in (".yaml", ".yml"))
        else:
            out.append(p)
    return out


def run_paths(paths: Iterable[str | os.PathLike[str]], *,
              resolve_net: NetResolver | None = None) -> Summary:
    """Run the net tests in ``paths`` (files, or directories holding ``test_*.yaml``).

    Examples
    --------
    >>> summary = run_paths([])
    >>> summary.lines(), summary.exit_status
    (['0 passed, 0 failed', '0/0 transitions fired'], 0)
    """
    summary = Summary()
    for p in find_test_files(paths):
        result = run_file(p, resolve_net=resolve_net)
        summary.files.append(result)
        if result.net_id:
            summary.coverage.add(result.net_id, result.transitions,
                                 (f for c in result.cases for f in c.fired))
    return summary
