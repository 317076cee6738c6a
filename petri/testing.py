"""Net unit tests written in YAML: load a test file, run its cases, report and cover.

A test file names a net and lists cases (``docs/net-format.md``; checked against
``petri/schema/netest.schema.json`` by the loader's schema pass)::

    net: ../sub_p2.yaml          # relative to the test file, or a net name
    binder: dsmt                 # optional: entry point in group petri.binders
    params: {t_B: 0.3}           # optional: defaults for every case
    cases:
      - name: Sp&Pa wins
        inputs: {m(Sp&Pa): 0.5, m(Sp): 0.3}
        outcome: Sp
        fired: [sub_p2/SpPa_to_Sp]   # optional: the exact ordered fired paths

Inputs are given by data-place name or by keyed read, resolved through the binder (``m(Cy|Pa)``
matches a net reading ``m(Pa|Cy)``); absent inputs count 0. A broken case is that case's
``ERROR``: the other cases and files still run. ``net:`` is confined like sub-net paths.
"""
from __future__ import annotations

import difflib
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from petri import binders
from petri.engine import compile as compile_machine
from petri.errors import LoadError, PetriError, describe
from petri.guards import input_key, split_keyed_read
from petri.loader import finite, load, optional_text, schema_problems
from petri.model import Location
from petri.yamlio import load_yaml, loc_of, read_yaml_file

__all__ = ["Case", "NetTestFile", "CaseResult", "FileResult", "Summary", "Coverage", "NetResolver",
           "load_test_file", "run_case", "run_file", "run_paths", "find_test_files",
           "registered_nets"]

NetResolver = Callable[[str], "Path | None"]
"""Turns a ``net:`` value that is not a file next to the test into a path (or ``None``)."""

_TOP_KEYS = {"net", "binder", "params", "cases", "doc"}
_CASE_KEYS = {"name", "inputs", "params", "outcome", "fired", "doc", "end", "steps"}
"""The keys the runner reads (a test checks them against the schema)."""


@dataclass(frozen=True)
class Case:
    """One case of a net test file; ``error`` set when the case itself is broken."""

    name: str
    inputs: Mapping[str, float]
    params: Mapping[str, float]
    outcome: str | None
    fired: tuple[str, ...] | None = None
    loc: Location | None = field(default=None, compare=False)
    error: str | None = None
    input_locs: Mapping[str, Location] = field(default_factory=dict, compare=False)
    end: str | None = None   # a net without outcome places: the expected end (dead or steps)
    steps: int | None = None  # at most this many firings (end: steps when still live then)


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


@dataclass(frozen=True)
class CaseResult:
    """What one case gave: ``passed``, and a message saying expected vs got when not."""

    name: str
    passed: bool
    message: str = ""
    outcome: str | None = None
    fired: tuple[str, ...] = ()
    error: bool = False   # the case could not run (reported ERROR, not FAIL)


@dataclass(frozen=True)
class FileResult:
    """The results of one test file (``error`` set, and no cases, when it does not load)."""

    path: Path
    cases: tuple[CaseResult, ...] = ()
    net_id: str = ""   # the net's resolved path, for coverage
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
        self.nets.setdefault(net_id, (tuple(transitions), set()))[1].update(fired)

    def lines(self) -> list[str]:
        """``K/T transitions fired``, then the transitions not fired (when any)."""
        total = sum(len(ts) for ts, _ in self.nets.values())
        missing = [t for ts, done in self.nets.values() for t in ts if t not in done]
        out = [f"{total - len(missing)}/{total} transitions fired"]
        return out + (["not fired: " + ", ".join(missing)] if missing else [])


@dataclass
class Summary:
    """The results of a whole run over test files."""

    files: list[FileResult] = field(default_factory=list)

    @property
    def coverage(self) -> Coverage:
        """Which transitions of the nets tested some case fired."""
        cov = Coverage()
        for f in (f for f in self.files if f.net_id):
            cov.add(f.net_id, f.transitions, (t for c in f.cases for t in c.fired))
        return cov

    @property
    def passed(self) -> int:
        return sum(f.passed for f in self.files)

    @property
    def failed(self) -> int:
        return sum(f.failed for f in self.files)

    @property
    def exit_status(self) -> int:
        """0 when every case passed, 1 otherwise."""
        return int(self.failed > 0)

    def lines(self) -> list[str]:
        """A report: one line per case (``PASS``/``FAIL``/``ERROR``), details, summary, coverage."""
        out: list[str] = []
        for f in self.files:
            if f.error is not None:
                out.append(f"ERROR {f.path}: {f.error}")
            for c in f.cases:
                verdict = "PASS" if c.passed else "ERROR" if c.error else "FAIL"
                out.append(f"{verdict} {f.path.name}: {c.name}")
                out += ["    " + line for line in c.message.splitlines()]  # "" when passed
        out.append(f"{self.passed} passed, {self.failed} failed")
        return out + self.coverage.lines()

    def format(self) -> str:
        return "\n".join(self.lines())


# --------------------------------------------------------------------------- loading


def registered_nets(ref: str) -> Path | None:
    """The net named ``ref`` by a package registered under the entry-point group
    ``petri.nets`` (a callable name -> path), or ``None``: the default resolver, so
    ``dsmt-grasp test`` and pytest's plugin find the same nets."""
    from importlib.metadata import entry_points

    for point in entry_points(group="petri.nets"):
        try:
            found = point.load()(ref)
        except (LookupError, ValueError, ImportError):
            continue
        if found is not None:
            return Path(found)
    return None


def _resolve_net(ref: str, test_path: Path, resolver: NetResolver | None,
                 allow_outside: bool, loc: Location | None) -> Path:
    """The net file a test's ``net:`` names (see :func:`load_test_file`; links are followed)."""
    here = test_path.parent
    root = here.resolve().parent
    candidates = [here / ref]
    if not ref.endswith((".yaml", ".yml")) and "/" not in ref:
        candidates += [here / f"{ref}.yaml", here.parent / f"{ref}.yaml"]
    cand = next((c for c in candidates if c.exists()), None)
    real = None if cand is None else cand.resolve()
    if os.path.isabs(ref) and not allow_outside:
        problem = (f"is an absolute path; a net test names its net relative to its own file "
                   f"(inside {root}) or by a registered net's name")
    elif real is None:
        found = (resolver or registered_nets)(ref)
        if found is not None:
            return Path(found).resolve()
        problem = (f"not found: expected a YAML file relative to {here} or the name of a net "
                   "registered under the entry-point group petri.nets (the shipped nets: "
                   "decision, sub_p1, ...)")
    elif not allow_outside and not real.is_relative_to(root):
        problem = (f"leads to {'a file' if cand.is_symlink() else 'a path'} outside "
                   f"{root}; a net test's net stays in the folder of the test or the one above it")
    elif not real.is_file():
        problem = "is not a regular file; expected a YAML net"
    elif real.suffix not in (".yaml", ".yml"):
        problem = "is not a .yaml or .yml file; expected a YAML net"
    else:
        return real
    raise LoadError.at(f"net {describe(ref)} {problem}", loc)


def _numbers(doc: Mapping, key: str, what: str) -> dict[str, float]:
    value = doc.get(key) or {}
    return {str(k): finite(v, f"{what} {describe(str(k))}", loc_of(value, k))
            for k, v in value.items()}


def _case(doc: Any, index: int, loc: Location | None, error: str | None,
          defaults: Mapping[str, float]) -> Case:
    """Case ``index``; a broken one (``error``: the schema's first word on it, or a number
    that is not finite) keeps its name and ``error``, so it alone is an ERROR."""
    loc = getattr(doc, "loc", loc)
    name = doc.get("name") if isinstance(doc, Mapping) else None
    name = str(name) if isinstance(name, str) and name else f"case {index + 1}"
    try:
        if error is None:
            inputs = _numbers(doc, "inputs", f"case {describe(name)}: input")
            params = {**defaults, **_numbers(doc, "params", f"case {describe(name)}: param")}
    except LoadError as exc:
        error = str(exc)
    if error is not None:
        return Case(name=name, inputs={}, params={}, outcome="", loc=loc, error=error)
    inputs_doc = doc.get("inputs") or {}
    return Case(name, inputs, params, optional_text(doc, "outcome"),
                None if doc.get("fired") is None else tuple(map(str, doc["fired"])), loc,
                input_locs={str(k): loc_of(inputs_doc, k, of_key=True) for k in inputs_doc},
                end=optional_text(doc, "end"), steps=doc.get("steps"))


def load_test_file(path: str | os.PathLike[str], *, resolve_net: NetResolver | None = None,
                   allow_outside: bool = False) -> NetTestFile:
    """Load a YAML net test file and compile the net it names.

    ``net:`` is a YAML file beside the test or in the folder above it (an absolute path or one
    leaving that folder is refused unless ``allow_outside``), else a name that ``resolve_net``
    (default :func:`registered_nets`) knows. Raises :class:`~petri.errors.LoadError`
    (``file:line:col``) for an invalid file or net, :class:`~petri.errors.BinderNotFound` for
    an unregistered binder; a broken case loads with ``error`` set.
    """
    path = Path(path)
    try:
        text = read_yaml_file(path, display=str(path))
    except OSError as exc:
        raise LoadError(f"cannot read net test: {exc.strerror}", file=str(path)) from None
    doc = load_yaml(text, str(path))
    if not isinstance(doc, Mapping):
        raise LoadError("a net test must be a mapping with 'net' and 'cases'", file=str(path),
                        line=1, column=1)
    broken: dict[int, str] = {}
    for where, error in schema_problems(doc, "netest"):
        if where[:1] != ("cases",) or len(where) < 2:
            raise error
        broken.setdefault(where[1], str(error))
    net_path = _resolve_net(doc["net"], path, resolve_net, allow_outside, loc_of(doc, "net"))
    binder = None if doc.get("binder") is None else binders.get(str(doc["binder"]))
    if callable(getattr(binder, "for_net", None)):  # a binder may depend on the net's folder
        binder = binder.for_net(str(net_path))
    defaults = _numbers(doc, "params", "param")
    cases = tuple(_case(item, i, loc_of(doc["cases"], i), broken.get(i), defaults)
                  for i, item in enumerate(doc["cases"]))
    machine = compile_machine(load(net_path, binder=binder), binder=binder)
    keys = {name: d.key for name, d in machine.net.data.items()} | {k: k for k in machine.inputs}
    return NetTestFile(path, net_path, cases, machine,
                       tuple(t.path for t in machine.net.transitions), keys, binder)


# --------------------------------------------------------------------------- running


def _bind(test: NetTestFile, case: Case) -> dict[str, float]:
    """The run values of a case: every input key, absent ones 0."""
    values = {k: 0.0 for k in test.machine.inputs}
    given: dict[str, str] = {}
    what = f"case {describe(case.name)}:"
    for name, value in case.inputs.items():
        at = case.input_locs.get(name) or case.loc
        key = test.keys.get(name)
        split = split_keyed_read(name) if key is None else None
        if split is not None:
            try:
                key = input_key(test.binder, *split)
            except ValueError as exc:
                raise LoadError.at(f"{what} invalid input {describe(name)}: {exc}", at) from None
            key = key if key in values else None
        if key is None:
            raise LoadError.at(f"{what} unknown input {describe(name)}: the net reads "
                               f"{', '.join(sorted(test.keys))}", at)
        if key in given and values[key] != value:
            raise LoadError.at(f"{what} inputs {given[key]!r} and {describe(name)} are the "
                               f"same value {key!r} with different numbers", at)
        given[key] = name
        values[key] = value
    return values


def _error(exc: Exception) -> str:
    """A petri error as it says itself; any other named by its type, its text excerpted."""
    return str(exc) if isinstance(exc, PetriError) else \
        f"{type(exc).__name__}: {describe(str(exc))}"


def run_case(test: NetTestFile, index: int) -> CaseResult:
    """Run case ``index`` of a loaded test file.

    A case whose inputs do not fit the net (or that the binder's optional
    ``check_inputs(values)`` refuses: masses summing above 1), or whose run raises, is an
    ERROR with that message.
    """
    case = test.cases[index]
    if case.error is not None:
        return CaseResult(case.name, False, f"error: {case.error}", error=True)
    try:
        values = _bind(test, case)
        check = getattr(test.binder, "check_inputs", None)
        problem = check(values) if callable(check) else None
        if problem:
            raise LoadError.at(f"case {describe(case.name)}: inputs: {problem}",
                               next(iter(case.input_locs.values()), None) or case.loc)
        result = test.machine.run(values, params=case.params or None, trace=False,
                                  max_steps=case.steps)
    except Exception as exc:  # noqa: BLE001 - one broken case never ends the run
        return CaseResult(case.name, False, f"error: {_error(exc)}", error=True)
    fired = tuple(result.fired)
    problems = []
    if case.end is not None and result.end != case.end:
        problems.append(f"end: expected {case.end!r}, got {result.end!r}")
    if (case.end is None or case.outcome is not None) and result.outcome != case.outcome:
        problems.append(f"outcome: expected {case.outcome!r}, got {result.outcome!r}")
    if case.fired is not None and case.fired != fired:
        problems.append("fired: expected (-) vs got (+):\n" + "\n".join(
            "  " + line for line in difflib.ndiff(case.fired, fired) if not line.startswith("?")))
    if problems and case.fired is None:
        problems.append("fired: " + (", ".join(fired) or "(nothing)"))
    return CaseResult(case.name, not problems, "\n".join(problems), result.outcome, fired)


def run_file(path: str | os.PathLike[str], *, resolve_net: NetResolver | None = None) -> FileResult:
    """Run every case of one test file (a file that does not load gives ``error``)."""
    path = Path(path)
    try:
        test = load_test_file(path, resolve_net=resolve_net)
    except Exception as exc:  # noqa: BLE001 - one broken file never hides the others
        return FileResult(path, error=_error(exc))
    results = tuple(run_case(test, i) for i in range(len(test.cases)))
    return FileResult(path, results, str(test.net_path), test.transitions)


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
    return Summary([run_file(p, resolve_net=resolve_net) for p in find_test_files(paths)])
