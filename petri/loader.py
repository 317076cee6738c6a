"""Load YAML nets into :class:`~petri.model.Net` objects, sub-nets resolved.

Three passes, each with ``file:line:col`` in its errors: safe YAML with marks
(:mod:`petri.yamlio`), the JSON Schema (``petri/schema/``: types and unknown keys, for nets and
for the net tests of :mod:`petri.testing`), then the meaning (places, arcs, ports, guards,
sub-net references).
"""
from __future__ import annotations

import json
import keyword
import math
import os
from collections.abc import Iterable, Mapping
from functools import lru_cache, partial
from importlib.resources import files
from pathlib import Path
from typing import Any

import jsonschema

from petri.binders import Binder
from petri.errors import LoadError, describe
from petri.guards import RESERVED, compile_guard, input_key, split_keyed_read
from petri.model import (DataPlace, Location, Net, ParamRange, Place, Substitution, Transition,
                          format_number, frozen_map)
from petri.yamlio import (DEFAULT_LIMITS, Limits, YMap, has_top_key, load_yaml, loc_of,
                          locate_in, read_yaml_file)

__all__ = ["load", "load_schema", "schema_path", "validate_schema", "schema_problems",
           "input_key", "finite", "optional_text"]

_SUBSTITUTION_ONLY = frozenset({"subnet", "bind"})
_TYPE_NAMES = {"integer": "an integer", "number": "a number", "string": "text",
               "array": "a list", "object": "a mapping", "null": "empty (null)",
               "boolean": "true or false"}
_ITEMS = {"transitions": ("transition", "id"), "cases": ("case", "name")}
_SINGULAR = {"places": "place", "params": "param", "reads": "data place", "inputs": "input"}
_ROOTS = {"net": "the net", "netest": "a net test"}
_MUST = {"maximum": "be at most {:,} (token counts and arc weights are bounded), got {got}",
         "minimum": "be at least {}, got {got}", "enum": "be one of: {}, got {got}",
         "minLength": "not be empty"}
"""What a value breaking each schema keyword must be (the keyword's value in ``{}``)."""


def schema_path(kind: str = "net") -> Path:
    """The path of the JSON Schema ``kind`` (``"net"`` or ``"netest"``), for editors.

    >>> schema_path().name
    'net.schema.json'
    """
    return Path(str(files("petri") / "schema" / f"{kind}.schema.json"))


@lru_cache(maxsize=None)
def _validator(kind: str) -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(load_schema(kind))


def load_schema(kind: str = "net") -> dict[str, Any]:
    """The JSON Schema ``kind`` (``"net"`` or ``"netest"``) as a dict."""
    if kind not in _ROOTS:
        raise ValueError(f"unknown schema {kind!r}: expected 'net' or 'netest'")
    return json.loads(schema_path(kind).read_text(encoding="utf-8"))


# --------------------------------------------------------------------------- schema errors


def _where(doc: Any, path: list[Any], root: str) -> str:
    """A human name for the thing at ``path``: "transition 2 ('t')", "place 'p'", ..."""
    node, label = doc, root
    for i, step in enumerate(path):
        parent, node = node, node[step]  # the path exists: _schema_error walked it
        outer = path[i - 1] if i else None
        if step in _SINGULAR and i + 1 < len(path):
            continue  # named by the item below: "place 'p'", "case 1: input 'x'"
        if outer in _ITEMS and isinstance(step, int):
            noun, key = _ITEMS[outer]
            name = node.get(key) if isinstance(node, Mapping) else None
            label = f"{noun} {step + 1}" + (f" ('{name}')" if isinstance(name, str) else "")
        elif outer in _SINGULAR and isinstance(parent, Mapping):
            own = f"{_SINGULAR[outer]} '{step}'"
            label = own if i == 1 else f"{label}: {own}"
        elif i == 0:
            label = f"'{step}'"
        else:
            label = f"'{step}' of {label}" if isinstance(parent, Mapping) else \
                f"item {step + 1} of {label}"
    return label


def _schema_error(err: jsonschema.ValidationError, doc: Any, root: str) -> LoadError:
    path = list(err.absolute_path)
    container: Any = doc
    for step in path[:-1]:
        container = container[step]
    node = container[path[-1]] if path else doc  # err.instance, or for a key its mapping
    loc = loc_of(container, path[-1]) if path else getattr(doc, "loc", None)
    what, validator, got = _where(doc, path, root), err.validator, describe(err.instance)
    if validator == "additionalProperties":  # false in this schema: the keys are 'properties'
        key = next(k for k in node if k not in err.schema["properties"])
        return LoadError.at(f"unknown key {describe(key)} in {what}; expected one of: "
                            f"{', '.join(sorted(err.schema['properties']))}",
                            loc_of(node, key, of_key=True))
    if validator == "pattern":  # a name: a value, or a key ('propertyNames')
        if "propertyNames" in err.relative_schema_path:
            loc = loc_of(node, err.instance, of_key=True)
        return LoadError.at(f"invalid name {got} in {what}: expected a letter or '_' then "
                            "letters, digits, '_'" + (", '.', '-'" if "." in err.validator_value
                                                       else ""), loc)
    if validator == "required":
        missing = next(k for k in err.validator_value if k not in err.instance)
        return LoadError.at(f"missing key {missing!r} in {what}", loc)
    if validator == "type":
        wants = [err.validator_value] if isinstance(err.validator_value, str) \
            else err.validator_value
        hint = " (write it in quotes to keep it text)" if "string" in wants and \
            isinstance(err.instance, (bool, int, float)) else ""
        return LoadError.at(f"{what} must be {' or '.join(_TYPE_NAMES[w] for w in wants)}, "
                            f"got {got}{hint}", loc)
    if validator in _MUST:
        value = err.validator_value
        shown = ", ".join(value) if isinstance(value, list) else value
        return LoadError.at(f"{what} must " + _MUST[validator].format(shown, got=got), loc)
    if validator is None or err.schema is False:
        # jsonschema reports a false sub-schema of 'properties' at the owning mapping
        key = next((k for k, v in node.items() if v is err.instance), "?")
        loc = loc_of(node, key, of_key=True)
        if key in _SUBSTITUTION_ONLY:
            return LoadError.at(f"key {key!r} is only allowed on a substitution transition "
                                "(one with 'subnet')", loc)
        return LoadError.at(f"key {key!r} is not allowed on a substitution transition "
                            "(one with 'subnet'); it takes only id, doc, subnet, bind", loc)
    return LoadError.at(f"{what}: {err.message}", loc)


def schema_problems(doc: Any, kind: str = "net") -> list[tuple[tuple[Any, ...], LoadError]]:
    """Each problem of a loaded YAML document against the JSON Schema ``kind``, in file order,
    with the path of the value it is about."""
    found = [(tuple(e.absolute_path), _schema_error(e, doc, _ROOTS[kind]))
             for e in _validator(kind).iter_errors(doc)]
    return sorted(found, key=lambda p: (p[1].line or 0, p[1].column or 0))


def validate_schema(doc: Any, kind: str = "net") -> None:
    """Check a loaded YAML document against the JSON Schema ``kind``.

    Raises :class:`~petri.errors.LoadError` for the first problem in file order.
    """
    problems = schema_problems(doc, kind)
    if problems:
        raise problems[0][1]


# --------------------------------------------------------------------------- loading


def _looks_like_path(s: str) -> bool:
    return "\n" not in s and (
        s.endswith((".yaml", ".yml", ".json")) or os.sep in s or "/" in s or Path(s).is_file()
    )


def _named(ref: str, folder: Path) -> tuple[Path, Path]:
    return folder / f"{ref}.yaml", folder / f"{ref}.yml"


def load(
    path_or_text: str | os.PathLike[str],
    *,
    binder: Binder | None = None,
    search_paths: Iterable[str | os.PathLike[str]] = (),
    allow_outside: bool = False,
    filename: str | None = None,
    limits: Limits | None = None,
) -> Net:
    """Load a net from a YAML file, YAML text or a net name found in ``search_paths``.

    Parameters
    ----------
    path_or_text
        A path (``os.PathLike``, or text ending in ``.yaml``/``.yml`` or naming a file), YAML
        text (anything with a line break), or a bare net name looked up as ``NAME.yaml``
        in ``search_paths``.
    binder
        Resolves keyed reads (``m(Sp&Pa)``) to input keys; see :mod:`petri.binders`.
    search_paths
        Folders where sub-nets (and a bare root name) are also looked up, after the
        referring file's folder.
    allow_outside
        Let sub-net paths leave the root net's folder.
    filename
        The name shown in error messages for YAML text (default ``<string>``).
    limits
        Bounds on each YAML file; default :data:`petri.yamlio.DEFAULT_LIMITS`.

    Examples
    --------
    >>> net = load('''
    ... net: tiny
    ... params: {t: 0.5}
    ... reads: {x: null}
    ... places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}
    ... transitions:
    ...   - {id: up, in: [start], out: [hi], guard: x > t}
    ...   - {id: down, in: [start], out: [lo], priority: 1}
    ... ''')
    >>> net.name, [t.id for t in net.transitions], dict(net.params)
    ('tiny', ['up', 'down'], {'t': 0.5})
    """
    if not isinstance(path_or_text, (str, os.PathLike)):
        raise LoadError(f"petri.load needs a path, YAML text or a net name, got "
                        f"{type(path_or_text).__name__}")
    if limits is not None and not isinstance(limits, Limits):
        raise LoadError(f"limits must be a petri.Limits, got {type(limits).__name__}")
    search = tuple(Path(p) for p in search_paths)
    loader = partial(_Loader, binder, search, allow_outside, limits or DEFAULT_LIMITS)
    try:
        if isinstance(path_or_text, os.PathLike) or _looks_like_path(path_or_text):
            path = Path(path_or_text)
            return loader(path.parent).load_file(path, None)
        name = path_or_text.strip()
        if name and "\n" not in name and ":" not in name and search:
            found = next((c for f in search for c in _named(name, f) if c.is_file()), None)
            if found is None:
                raise LoadError(f"no net named {name!r}: expected {name}.yaml in one of: "
                                + ", ".join(map(str, search)))
            return loader(found.parent).load_file(found, None)
        return loader(Path.cwd()).load_text(path_or_text, filename or "<string>", Path.cwd(), ())
    except RecursionError:
        raise LoadError("net nested too deeply (Python's recursion limit): expected fewer "
                        "levels of sub-nets or YAML nesting") from None


class _Loader:
    """One load: the root folder, the cache of loaded sub-nets, the chain being loaded."""

    def __init__(self, binder: Binder | None, search: tuple[Path, ...], allow_outside: bool,
                 limits: Limits, root_dir: Path) -> None:
        self.binder = binder
        self.limits = limits
        self.search = search
        self.allow_outside = allow_outside
        self.root_dir = root_dir.resolve()
        self.cache: dict[Path, Net] = {}

    def load_file(self, path: Path, ref: Location | None, chain: tuple[Path, ...] = ()) -> Net:
        real = path.resolve()
        if real in chain:
            names = [os.path.relpath(p, self.root_dir) for p in (*chain[chain.index(real):], real)]
            raise LoadError.at(f"sub-net cycle: {' -> '.join(names)}", ref)
        if real in self.cache:
            return self.cache[real]
        display = os.path.normpath(str(path))
        if chain and real.is_relative_to(self.root_dir):  # a sub-net: relative to the root's folder
            display = os.path.relpath(real, self.root_dir)
        try:
            text = read_yaml_file(real, self.limits, display)
        except OSError as exc:
            raise LoadError.at(f"cannot read net file {display}: {exc.strerror or exc}", ref) from None
        net = self.cache[real] = self.load_text(text, display, real.parent, (*chain, real))
        return net

    def check_inside(self, ref: str, cand: Path, loc: Location | None) -> None:
        """Refuse a sub-net file outside the root net's folder (symlinks followed)."""
        if not self.allow_outside and not cand.resolve().is_relative_to(self.root_dir):
            raise LoadError.at(
                f"sub-net path {ref!r} leaves the root net's folder {self.root_dir}; "
                "expected a path inside it (or load with allow_outside=True)", loc)

    def resolve_ref(self, ref: str, folder: Path, loc: Location | None,
                    from_text: bool = False) -> Path:
        """The file of sub-net ``ref``; ``from_text``: the referring net is YAML text, whose
        base folder is the current folder (named in the message when ``ref`` is not there)."""
        if "/" in ref or "\\" in ref or ref.endswith((".yaml", ".yml")):
            cand = folder / ref
            self.check_inside(ref, cand, loc)  # first: say nothing of files outside
            if not cand.is_file():
                raise LoadError.at(f"unknown sub-net {ref!r}: no file {os.path.normpath(cand)}", loc)
            return cand
        for where in (folder, *self.search):
            for cand in _named(ref, where):
                if not (cand.is_file() or cand.is_symlink() or cand.exists()):
                    continue
                if where is folder:  # a link next to the net may not lead outside either
                    self.check_inside(ref, cand, loc)
                if cand.is_file():
                    return cand
                raise LoadError.at(f"sub-net {ref!r}: {cand.name} in {where} is not a regular "
                                   "file; expected a YAML net file", loc)  # a folder, a device
        known = sorted({p.stem for where in (folder, *self.search) if where.is_dir()
                        for p in where.iterdir() if p.suffix in (".yaml", ".yml")
                        and has_top_key(p, "net")})
        where = f"in the current folder {folder}" if from_text else "next to this file"
        raise LoadError.at(
            f"unknown sub-net {ref!r}: no {ref}.yaml {where}"
            + (" or in the search paths" if self.search else "")
            + f"; expected one of: {', '.join(known) or 'none found'}", loc)

    def load_text(self, text: str, file: str, folder: Path, chain: tuple[Path, ...]) -> Net:
        doc = load_yaml(text, file, self.limits)
        if doc is None:
            raise LoadError("empty file: expected a net, a mapping with keys "
                            "'net', 'places' and 'transitions'", file=file, line=1, column=1)
        validate_schema(doc, "net")
        return _NetBuilder(self, doc, file, folder, chain).build()


def finite(value: Any, what: str, loc: Location | None) -> float:
    """A number (the schema checked its type) as a finite float, else a LoadError at ``loc``.

    >>> finite(10 ** 400, "param 't'", None)
    Traceback (most recent call last):
    ...
    petri.errors.LoadError: param 't' is an integer of about 401 digits, too large for a float; expected a finite number
    """
    try:
        number = float(value)
    except OverflowError:
        raise LoadError.at(f"{what} is {describe(value)}, too large for a float; expected a "
                           "finite number", loc) from None
    if not math.isfinite(number):
        raise LoadError.at(f"{what} must be a finite number, got {format_number(number)}", loc)
    return number


def _finite(spec: Mapping[str, Any], key: str, what: str, label: str | None = None) -> float | None:
    """``spec[key]`` as a finite float, ``None`` when absent."""
    return finite(spec[key], f"{what}: {label or key}", loc_of(spec, key)) if key in spec else None


def _bounds(spec: Mapping[str, Any], what: str) -> tuple[float | None, float | None]:
    """The declared ``min`` and ``max`` of a param or a data place (None when absent)."""
    return ordered(_finite(spec, "min", what), _finite(spec, "max", what), what,
                   loc_of(spec, "max"))


def ordered(low: float | None, high: float | None, what: str, loc: Location | None,
            names: tuple[str, str] = ("min", "max")) -> tuple[float | None, float | None]:
    """A declared range (either end may be open, ``None``), refused when reversed."""
    if low is not None and high is not None and low > high:
        raise LoadError.at(f"{what}: {names[1]} {format_number(high)} is below {names[0]} "
                           f"{format_number(low)}; expected {names[0]} <= {names[1]}", loc)
    return low, high


def optional_text(spec: Mapping[str, Any], key: str) -> str | None:
    """``spec[key]`` as text, ``None`` when absent or null."""
    return None if spec.get(key) is None else str(spec[key])


def _known(name: str, names: Iterable[str], problem: str, loc: Location | None,
           none: str = "no places declared") -> None:
    """Refuse ``name`` (saying ``problem`` and the valid names) unless it is one of ``names``."""
    if name not in names:
        raise LoadError.at(f"{problem}; expected one of: {', '.join(names) or none}", loc)


def _check_name(name: str, what: str, loc: Location | None) -> None:
    if name in RESERVED or keyword.iskeyword(name):
        raise LoadError.at(
            f"{what} {name!r} is a reserved word of the guard language; expected another name "
            f"(reserved: {', '.join(sorted(RESERVED))} and Python keywords)", loc)


class _NetBuilder:
    """The semantic pass over one schema-valid document."""

    def __init__(self, loader: _Loader, doc: YMap, file: str, folder: Path,
                 chain: tuple[Path, ...]) -> None:
        self.loader = loader
        self.doc = doc
        self.file = file
        self.folder = folder
        self.chain = chain

    def build(self) -> Net:
        doc = self.doc
        params, ranges = self.params()
        data, functions = self.reads(params)
        places = self.places(data)
        ports = self.ports(places)
        transitions, subs = self.transitions(places, params, data,
                                             functions | set(doc.get("functions", ())))
        return Net(name=str(doc["net"]), places=frozen_map(places),
                   transitions=tuple(transitions), params=frozen_map(params),
                   data=frozen_map(data), substitutions=tuple(subs), **ports,
                   doc=str(doc.get("doc", "")), source=self.file,
                   param_ranges=frozen_map(ranges), choice=str(doc.get("choice", "error")))

    def params(self) -> tuple[dict[str, float], dict[str, ParamRange]]:
        """Defaults by name, and the range of each param written ``{default, min, max, doc}``."""
        raw = self.doc.get("params") or YMap()
        out: dict[str, float] = {}
        ranges: dict[str, ParamRange] = {}
        for name, value in raw.items():
            kloc, what = loc_of(raw, name, of_key=True), f"param {name!r}"
            _check_name(name, "param", kloc)
            if not isinstance(value, Mapping):
                out[name] = _finite(raw, name, what, "the default")
                continue
            low, high = _bounds(value, what)
            rng = ranges[name] = ParamRange(-math.inf if low is None else low,
                                            math.inf if high is None else high,
                                            str(value.get("doc", "")), kloc)
            default = out[name] = _finite(value, "default", what, "the default")
            if default not in rng:
                raise LoadError.at(
                    f"{what}: default {format_number(default)} is outside its range {rng}; "
                    "expected min <= default <= max", loc_of(value, "default"))
        return out, ranges

    def reads(self, params: Mapping[str, float]) -> tuple[dict[str, DataPlace], set[str]]:
        """The data places by name, and the keyed-read functions they use."""
        raw = self.doc.get("reads") or YMap()
        data: dict[str, DataPlace] = {}
        for name, read in raw.items():
            kloc, vloc = loc_of(raw, name, of_key=True), loc_of(raw, name)
            _check_name(name, "data place", kloc)
            if name in params:
                raise LoadError.at(f"duplicate name {name!r}: it is both a param and a data "
                                   "place; expected distinct names", kloc)
            spec = read if isinstance(read, Mapping) else {"read": read}  # the short form
            low, high = _bounds(spec, f"data place {name!r}")
            read = spec["read"]
            parts = None if read is None else split_keyed_read(read)
            if read is not None and parts is None:
                raise LoadError.at(
                    f"data place {name!r} reads {read!r}: expected a keyed read such as "
                    "m(Sp&Pa), or null to bind the value by the place's name", vloc)
            try:
                key = name if parts is None else input_key(self.loader.binder, *parts)
            except ValueError as exc:
                raise LoadError.at(f"invalid keyed read {parts[0]}({parts[1]}): {exc}", vloc) from None
            data[name] = DataPlace(name, None if read is None else str(read).strip(), key, kloc,
                                   low, high)
        return data, {split_keyed_read(d.read)[0] for d in data.values() if d.read is not None}

    def places(self, data: Mapping[str, DataPlace]) -> dict[str, Place]:
        raw = self.doc["places"]
        out: dict[str, Place] = {}
        for name, spec in raw.items():
            kloc, spec = loc_of(raw, name, of_key=True), spec or {}
            if name in data:
                first = data[name].loc
                raise LoadError.at(
                    f"duplicate name {name!r}: a place and a data place"
                    + (f" (the data place is at line {first.line})" if first else "")
                    + "; expected distinct names", kloc)
            tokens, capacity = spec.get("tokens", 0), spec.get("capacity")
            if capacity is not None and tokens > capacity:
                raise LoadError.at(f"place {name!r} starts with {tokens} tokens, above its "
                                   f"capacity {capacity}; expected at most {capacity}",
                                   loc_of(spec, "tokens"))
            out[name] = Place(name, tokens, optional_text(spec, "outcome"),
                              str(spec.get("doc", "")), kloc, capacity)
        return out

    def ports(self, places: Mapping[str, Place]) -> dict[str, tuple[str, ...]]:
        """``ports_in`` and ``ports_out``: places of this net, each listed once."""
        raw = self.doc.get("ports") or YMap()
        seen: dict[str, str] = {}
        for side in ("in", "out"):
            for i, name in enumerate(raw.get(side, ())):
                loc = loc_of(raw[side], i)
                _known(name, places, f"{side} port {name!r} is not a place of net "
                       f"{self.doc['net']!r}", loc)
                if name in seen:
                    raise LoadError.at(f"port {name!r} is listed twice (already an "
                                       f"{seen[name]} port); expected each port once", loc)
                seen[name] = side
        return {f"ports_{side}": tuple(str(n) for n, s in seen.items() if s == side)
                for side in ("in", "out")}

    def arcs(self, t: YMap, side: str, places: Mapping[str, Place],
             data: Mapping[str, DataPlace]) -> dict[str, int]:
        raw, tid = t.get(side) or [], t["id"]
        pairs = [(name, 1, loc_of(raw, i)) for i, name in enumerate(raw)] \
            if isinstance(raw, list) else \
            [(name, w, loc_of(raw, name, of_key=True)) for name, w in raw.items()]
        out: dict[str, int] = {}
        for name, weight, loc in pairs:
            if name in data:
                raise LoadError.at(
                    f"data place {name!r} is read-only: it cannot be on an arc of transition "
                    f"{tid!r}; read it in the guard instead", loc)
            kind = {"in": "input", "inhibit": "inhibitor"}.get(side)
            _known(name, places, f"unknown place {name!r} in the {kind} arcs of transition "
                   f"{tid!r}" if kind else f"arc to nowhere: transition {tid!r} outputs to "
                   f"{name!r}, which is not a place", loc)
            if name in out:
                raise LoadError.at(
                    f"place {name!r} is listed twice in '{side}' of transition {tid!r}; "
                    f"expected each place once (write a mapping {{{name}: 2}} for a weight)", loc)
            out[str(name)] = weight
        return out

    def transitions(self, places: Mapping[str, Place], params: Mapping[str, float],
                    data: dict[str, DataPlace], functions: set[str]
                    ) -> tuple[list[Transition], list[Substitution]]:
        seen: dict[str, Location | None] = {}
        transitions: list[Transition] = []
        subs: list[Substitution] = []
        for t in self.doc["transitions"]:
            tid, iloc = str(t["id"]), loc_of(t, "id")
            if tid in seen:
                first = seen[tid]
                raise LoadError.at(
                    f"duplicate transition id {tid!r}"
                    + (f" (first defined at line {first.line})" if first else "")
                    + "; expected unique ids", iloc)
            seen[tid] = iloc
            if "subnet" in t:
                subs.append(self.substitution(t, places))
                continue
            inputs = self.arcs(t, "in", places, data)
            if not inputs:
                raise LoadError.at(
                    f"transition {tid!r} has no input place: expected at least one place in 'in'",
                    loc_of(t, "in"))
            outputs = self.arcs(t, "out", places, data)
            inhibit = self.arcs(t, "inhibit", places, data)
            guard = None
            if "guard" in t:
                text, gloc = t["guard"], loc_of(t, "guard")
                text = str(text).lower() if isinstance(text, bool) else text
                guard = compile_guard(text, names=set(params) | set(data), functions=functions,
                                      binder=self.loader.binder, loc=gloc,
                                      locate=lambda off, s=text, g=gloc: locate_in(s, off) or g)
                for kr in guard.keyed_reads():
                    if not any(d.key == kr.key for d in data.values()):
                        data[kr.key] = DataPlace(kr.key, kr.text, kr.key, gloc)
            transitions.append(Transition(
                tid, frozen_map(inputs), frozen_map(outputs), guard, t.get("priority", 0),
                optional_text(t, "stage"), str(t.get("doc", "")), iloc, frozen_map(inhibit)))
        return transitions, subs

    def substitution(self, t: YMap, places: Mapping[str, Place]) -> Substitution:
        tid, ref, rloc = str(t["id"]), str(t["subnet"]), loc_of(t, "subnet")
        path = self.loader.resolve_ref(ref, self.folder, rloc, from_text=not self.chain)
        sub = self.loader.load_file(path, rloc, self.chain)
        ports, bind = (*sub.ports_in, *sub.ports_out), t["bind"]
        for port, target in bind.items():
            _known(port, ports, f"bind of {tid!r}: {port!r} is not a port of sub-net "
                   f"{sub.name!r}", loc_of(bind, port, of_key=True),
                   "the sub-net declares no ports")
            _known(target, places, f"bind of {tid!r}: port {port!r} is bound to {target!r}, "
                   "which is not a place", loc_of(bind, port))
        missing = [p for p in ports if p not in bind]
        if missing:
            raise LoadError.at(
                f"bind of {tid!r} misses port(s) {', '.join(map(repr, missing))} of sub-net "
                f"{sub.name!r}; expected every port bound: {', '.join(ports)}", loc_of(t, "bind"))
        return Substitution(tid, sub, frozen_map({str(k): str(v) for k, v in bind.items()}),
                            doc=str(t.get("doc", "")), loc=loc_of(t, "id"))
