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
``m(Pa|Cy)``). Absent inputs count 0; inputs are finite numbers; an input the net does not
read is an error at its key; a binder may check the inputs as a whole (``check_inputs``:
masses summing above 1). A broken case is that case's ``ERROR``, the other cases and files
still run. ``net:`` is confined like sub-net paths (beside the test or in the folder above;
no absolute paths), else a net registered under the ``petri.nets`` entry points.
:func:`run_paths` ends with ``N passed, M failed`` and ``K/T transitions fired``.
"""
from __future__ import annotations

import difflib
import math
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
    "registered_nets",
]

NetResolver = Callable[[str], "Path | None"]
"""Turns a ``net:`` value that is not a file next to the test into a path (or ``None``)."""

_TOP_KEYS = {"net", "binder", "params", "cases", "doc"}
_CASE_KEYS = {"name", "inputs", "params", "outcome", "fired", "doc", "end", "steps"}


@dataclass(frozen=True)
class Case:
    """One case of a net test file."""

    name: str
    inputs: Mapping[str, float]
    params: Mapping[str, float]
    outcome: str | None
    fired: tuple[str, ...] | None = None
    loc: Location | None = field(default=None, compare=False)
    error: str | None = None   # the case itself is broken (a bad input value, key, ...)
    input_locs: Mapping[str, Location] = field(default_factory=dict, compare=False)
    end: str | None = None
    """For a net without outcome places: the expected end (``dead`` or ``steps``)."""
    steps: int | None = None
    """Run at most this many firings (``end: steps`` when the net is still live then)."""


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
    error: bool = False   # the case could not run (reported ERROR, not FAIL)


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
                verdict = "PASS" if c.passed else "ERROR" if c.error else "FAIL"
                out.append(f"{verdict} {f.path.name}: {c.name}")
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


class _NetNotAllowed(Exception):
    """A ``net:`` that names a file a net test may not read (outside, absolute, not YAML)."""


def registered_nets(ref: str) -> Path | None:
    """The net named ``ref`` by a package registered under the entry-point group
    ``petri.nets`` (a callable name -> path; the application registers its shipped nets),
    or ``None``. The default resolver of :func:`load_test_file`, so ``dsmt-grasp test`` and
    pytest's plugin find the same nets."""
    from importlib.metadata import entry_points

    for point in entry_points(group="petri.nets"):
        try:
            found = point.load()(ref)
        except (KeyError, LookupError, ValueError, ImportError):
            continue
        if found is not None:
            return Path(found)
    return None


def _inside(path: Path, root: Path) -> bool:
    try:
        path.relative_to(root)
    except ValueError:
        return False
    return True


def _resolve_net(ref: str, test_path: Path, resolver: NetResolver | None,
                 allow_outside: bool = False) -> Path:
    """The net file a test's ``net:`` names: a YAML file beside the test or in the folder
    above (where its links lead too), else a name the resolver knows. Like sub-net paths,
    an absolute path, a path leaving that folder and a file that is not ``.yaml``/``.yml``
    are refused (``allow_outside=True`` lifts the first two)."""
    here = test_path.parent
    root = here.resolve().parent
    if os.path.isabs(ref) and not allow_outside:
        raise _NetNotAllowed(f"is an absolute path; a net test names its net relative to "
                             f"its own file (inside {root}) or by a registered net's name")
    candidates = [here / ref]
    if not ref.endswith((".yaml", ".yml")) and "/" not in ref:
        candidates += [here / f"{ref}.yaml", here.parent / f"{ref}.yaml"]
    for c in candidates:
        if not c.exists():
            continue
        real = c.resolve()
        if not allow_outside and not _inside(real, root):
            raise _NetNotAllowed(f"leads to {'a file' if c.is_symlink() else 'a path'} "
                                 f"outside {root}; a net test's net stays in the folder of "
                                 "the test or the one above it")
        if not real.is_file():
            raise _NetNotAllowed("is not a regular file; expected a YAML net")
        if real.suffix not in (".yaml", ".yml"):
            raise _NetNotAllowed("is not a .yaml or .yml file; expected a YAML net")
        return real
    found = (resolver or registered_nets)(ref)
    if found is not None:
        return Path(found).resolve()
    raise FileNotFoundError(ref)


def _number(value: Any, what: str, loc: Location | None, path: Path) -> float:
    """A finite number, or a LoadError at ``loc`` naming ``what`` (a short excerpt only)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        shown = _describe(value)
        raise _error(f"{what} must be a number, got {shown}", loc, path)
    try:
        number = float(value)
    except OverflowError:
        raise _error(f"{what} is {_describe(value)}, too large for a float; expected a finite "
                     "number", loc, path) from None
    if not math.isfinite(number):
        raise _error(f"{what} is {value}; expected a finite number (NaN and infinity are not "
                     "inputs)", loc, path)
    return number


def _describe(value: Any) -> str:
    """A short excerpt of a value for a message (never a whole document)."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 64:
        return f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:40]}... ({len(text)} characters)"


def _numbers(doc: Any, key: str, what: str, path: Path) -> dict[str, float]:
    from petri.yamlio import loc_of

    value = doc.get(key)
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise _error(f"{what} must be a mapping of name: number", loc_of(doc, key), path)
    return {str(k): _number(v, f"{what} {_describe(str(k))}", loc_of(value, k), path)
            for k, v in value.items()}


def _key_locs(doc: Any, key: str) -> dict[str, Location]:
    from petri.yamlio import loc_of

    value = doc.get(key) if isinstance(doc, Mapping) else None
    if not isinstance(value, Mapping):
        return {}
    return {str(k): loc for k in value if (loc := loc_of(value, k, of_key=True)) is not None}


def _check_keys(doc: Mapping, allowed: set[str], what: str, path: Path) -> None:
    from petri.yamlio import loc_of

    for key in doc:
        if key not in allowed:
            raise _error(f"unknown key {_describe(key)} in {what}: expected one of {', '.join(sorted(allowed))}",
                         loc_of(doc, key, of_key=True), path)


def _parse_case(doc: Any, index: int, items_loc: Location | None, path: Path) -> Case:
    """One case; a case that is itself broken (a bad value, an unknown key) becomes a Case
    with ``error`` set, so it is that case's ERROR and the other cases still run."""
    where = getattr(doc, "loc", items_loc)
    name = doc.get("name") if isinstance(doc, Mapping) else None
    name = name if isinstance(name, str) and name else f"case {index + 1}"
    try:
        return _parse_case_strict(doc, index, items_loc, path)
    except LoadError as exc:
        return Case(name=name, inputs={}, params={}, outcome="", loc=where, error=str(exc))


def _parse_case_strict(doc: Any, index: int, items_loc: Location | None, path: Path) -> Case:
    from petri.yamlio import loc_of

    if not isinstance(doc, Mapping):
        raise _error(f"case {index + 1} must be a mapping with name, inputs, outcome", items_loc, path)
    _check_keys(doc, _CASE_KEYS, f"case {index + 1}", path)
    where = getattr(doc, "loc", items_loc)
    for key in ("name", "outcome") if doc.get("end") is None else ("name", "end"):
        if not isinstance(doc.get(key), str) or not doc.get(key):
            raise _error(f"case {index + 1} needs {key!r} (text)", loc_of(doc, key), path)
    steps = doc.get("steps")
    if steps is not None and (not isinstance(steps, int) or isinstance(steps, bool) or steps < 0):
        raise _error(f"case {index + 1}: 'steps' must be a whole number >= 0",
                     loc_of(doc, "steps"), path)
    name = str(doc["name"])
    fired = doc.get("fired")
    if fired is not None and (not isinstance(fired, list) or not all(isinstance(x, str) for x in fired)):
        raise _error(f"case {_describe(name)}: 'fired' must be a list of transition paths",
                     loc_of(doc, "fired"), path)
    return Case(
        name=name,
        inputs=_numbers(doc, "inputs", f"case {_describe(name)}: input", path),
        params=_numbers(doc, "params", f"case {_describe(name)}: param", path),
        outcome=None if doc.get("outcome") is None else str(doc["outcome"]),
        fired=tuple(str(x) for x in fired) if fired is not None else None,
        loc=where,
        input_locs=_key_locs(doc, "inputs"),
        end=None if doc.get("end") is None else str(doc["end"]),
        steps=steps,
    )


def _input_keys(machine: Any, flat: Any) -> dict[str, str]:
    keys: dict[str, str] = {k: k for k in machine.inputs}
    for name, data in flat.data.items():
        keys.setdefault(name, data.key)
        keys.setdefault(data.key, data.key)
    return keys


def load_test_file(path: str | os.PathLike[str], *, resolve_net: NetResolver | None = None,
                   allow_outside: bool = False) -> NetTestFile:
    """Load a YAML net test file and compile the net it names.

    ``net:`` is a YAML file beside the test or in the folder above it (absolute paths and
    paths leaving that folder are refused unless ``allow_outside``), else a name that
    ``resolve_net`` (default :func:`registered_nets`) knows. Raises
    :class:`~petri.errors.LoadError` (``file:line:col``) when the test file or its net is
    invalid, and :class:`~petri.errors.BinderNotFound` for an unregistered binder. A broken
    case does not stop the file: it loads with ``error`` set and runs as that case's ERROR.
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
        net_path = _resolve_net(ref, path, resolve_net, allow_outside)
    except _NetNotAllowed as exc:
        raise _error(f"net {_describe(ref)} {exc}", loc_of(doc, "net"), path) from None
    except FileNotFoundError:
        raise _error(f"net {_describe(ref)} not found: expected a YAML file relative to "
                     f"{path.parent} or the name of a net registered under the entry-point "
                     "group petri.nets (the shipped nets: decision, sub_p1, ...)",
                     loc_of(doc, "net"), path) from None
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
                          case.fired, case.loc, case.error, case.input_locs, case.end,
                          case.steps))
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

    def at(name: str) -> Location | None:
        return case.input_locs.get(name) or case.loc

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
                        raise LoadError.at(f"case {_describe(case.name)}: invalid input "
                                           f"{_describe(name)}: {exc}", at(name)) from None
                else:
                    key = default_key(func, arg)
                if key not in values:
                    key = None
        if key is None:
            valid = ", ".join(sorted(test.keys))
            raise LoadError.at(f"case {_describe(case.name)}: unknown input {_describe(name)}: "
                               f"the net reads {valid}", at(name))
        if key in given and values[key] != value:
            raise LoadError.at(f"case {_describe(case.name)}: inputs {given[key]!r} and "
                               f"{_describe(name)} are the same value {key!r} with different "
                               "numbers", at(name))
        given[key] = name
        values[key] = value
    return values


def _binder_check(test: NetTestFile, values: Mapping[str, float]) -> str | None:
    """The binder's word on a case's inputs as a whole (``check_inputs(values)``, optional
    in the binder protocol): e.g. masses that sum above 1 cannot be one mass assignment."""
    check = getattr(test.binder, "check_inputs", None)
    return check(values) if callable(check) else None


def _fired_diff(expected: Sequence[str], got: Sequence[str]) -> str:
    lines = difflib.ndiff(list(expected), list(got))
    return "\n".join("  " + line for line in lines if not line.startswith("?"))


def run_case(test: NetTestFile, index: int) -> CaseResult:
    """Run case ``index`` of a loaded test file.

    A case whose inputs do not fit the net, or whose run raises a
    :class:`~petri.errors.PetriError`, fails with that message.
    """
    case = test.cases[index]
    if case.error is not None:
        return CaseResult(case.name, False, f"error: {case.error}", error=True)
    try:
        values = _bind(test, case)
        problem = _binder_check(test, values)
        if problem:
            raise LoadError.at(f"case {_describe(case.name)}: inputs: {problem}",
                               next(iter(case.input_locs.values()), None) or case.loc)
        result = test.machine.run(values, params=case.params or None, trace=False,
                                  max_steps=case.steps)
    except PetriError as exc:
        return CaseResult(case.name, False, f"error: {exc}", error=True)
    except Exception as exc:  # noqa: BLE001 - one broken case never ends the run
        return CaseResult(case.name, False, f"error: {type(exc).__name__}: {_describe(str(exc))}",
                          error=True)
    fired = tuple(result.fired)
    problems = []
    if case.end is not None and result.end != case.end:
        problems.append(f"end: expected {case.end!r}, got {result.end!r}")
    if (case.end is None or case.outcome is not None) and result.outcome != case.outcome:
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
    except Exception as exc:  # noqa: BLE001 - one broken file never hides the others
        return FileResult(path, error=f"{type(exc).__name__}: {_describe(str(exc))}")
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
