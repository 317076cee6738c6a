"""Load YAML nets into :class:`~petri.model.Net` objects, sub-nets resolved.

Loading runs in three passes, each with ``file:line:col`` in its errors: YAML (safe, with
marks, :mod:`petri.yamlio`), the JSON Schema (``petri/schema/net.schema.json``, types and
unknown keys), then the semantics (places, arcs, ports, guards, sub-net references).
"""
from __future__ import annotations

import json
import keyword
import math
import os
from collections.abc import Iterable, Mapping
from functools import lru_cache
from importlib.resources import files
from pathlib import Path
from typing import Any

import jsonschema

from petri.binders import Binder
from petri.errors import LoadError
from petri.guards import RESERVED, compile_guard, default_key, split_keyed_read
from petri.model import (DataPlace, Location, Net, ParamRange, Place, Substitution, Transition,
                          format_number, frozen_map)
from petri.yamlio import DEFAULT_LIMITS, Limits, YList, YMap, load_yaml, loc_of, locate_in, read_yaml_file

__all__ = ["load", "load_schema", "schema_path", "validate_schema", "KEYS"]

KEYS: Mapping[str, frozenset[str]] = {
    "net": frozenset({"net", "doc", "choice", "functions", "ports", "params", "reads", "places",
                      "transitions"}),
    "ports": frozenset({"in", "out"}),
    "param": frozenset({"default", "min", "max", "doc"}),
    "read": frozenset({"read", "min", "max", "doc"}),
    "place": frozenset({"tokens", "capacity", "outcome", "doc"}),
    "transition": frozenset({"id", "doc", "stage", "in", "out", "inhibit", "guard", "priority",
                             "subnet", "bind"}),
}
"""The keys the loader reads, per kind of mapping (a test checks them against the schema)."""

_SUBSTITUTION_ONLY = frozenset({"subnet", "bind"})
_TYPE_NAMES = {
    "integer": "an integer",
    "number": "a number",
    "string": "text",
    "array": "a list",
    "object": "a mapping",
    "null": "empty (null)",
    "boolean": "true or false",
}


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
    if kind not in ("net", "netest"):
        raise ValueError(f"unknown schema {kind!r}: expected 'net' or 'netest'")
    return json.loads(schema_path(kind).read_text(encoding="utf-8"))


# --------------------------------------------------------------------------- schema errors


def _describe_value(v: Any) -> str:
    if v is None:
        return "nothing (null)"
    if isinstance(v, Mapping):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, str) and len(v) > 40:   # a short excerpt, never a whole file (issue 14 item 5)
        return f"{repr(v[:40])[:-1]}...' ({len(v)} characters)"
    return repr(str(v)) if isinstance(v, str) else repr(v)


def _where(doc: Any, path: list[Any]) -> str:
    """A human name for the thing at ``path``: "transition 2 ('t')", "place 'p'", ..."""
    if not path:
        return "the net"
    node: Any = doc
    label = ""
    for i, step in enumerate(path):
        parent = node
        try:
            node = node[step]
        except (KeyError, IndexError, TypeError):
            break
        if i == 0:
            label = f"'{step}'"
        elif path[0] == "transitions" and i == 1 and isinstance(step, int):
            tid = node.get("id") if isinstance(node, Mapping) else None
            label = f"transition {step + 1}" + (f" ('{tid}')" if isinstance(tid, str) else "")
        elif path[0] in ("places", "params", "reads") and i == 1:
            label = f"{path[0][:-1]} '{step}'"
        elif isinstance(parent, Mapping):
            label = f"'{step}' of {label}"
        else:
            label = f"item {step + 1} of {label}"
    return label or "the net"


def _schema_error(err: jsonschema.ValidationError, doc: Any, kind: str) -> LoadError:
    path = list(err.absolute_path)
    container: Any = doc
    for step in path[:-1]:
        container = container[step]
    loc = loc_of(container, path[-1]) if path else getattr(doc, "loc", None)
    what = _where(doc, path)
    validator = err.validator
    if validator == "additionalProperties" and isinstance(err.instance, Mapping) and \
            "properties" in err.schema:
        allowed = sorted(err.schema["properties"])
        extra = [k for k in err.instance if k not in err.schema["properties"]]
        key = extra[0]
        loc = loc_of(err.instance, key, of_key=True)
        return LoadError.at(
            f"unknown key {key!r} in {what}; expected one of: {', '.join(allowed)}", loc
        )
    if "propertyNames" in err.relative_schema_path:
        key = err.instance
        loc = loc_of(container[path[-1]] if path else doc, key, of_key=True)
        return LoadError.at(
            f"invalid name {key!r} in {what}: expected a letter or '_' then letters, digits, '_'"
            + ("" if path and path[0] in ("params", "reads") else ", '.', '-'"),
            loc,
        )
    if validator == "required":
        missing = [k for k in err.validator_value if k not in err.instance]
        return LoadError.at(f"missing key {missing[0]!r} in {what}", loc)
    if validator == "type":
        want = err.validator_value
        wants = [want] if isinstance(want, str) else list(want)
        expected = " or ".join(_TYPE_NAMES.get(w, w) for w in wants)
        hint = ""
        if isinstance(err.instance, (bool, int, float)) and "string" in wants:
            hint = " (write it in quotes to keep it text)"
        return LoadError.at(
            f"{what} must be {expected}, got {_describe_value(err.instance)}{hint}", loc)
    if validator == "maximum":
        return LoadError.at(
            f"{what} must be at most {err.validator_value:,} (token counts and arc weights are "
            f"bounded), got {_describe_value(err.instance)[:40]}", loc)
    if validator == "minimum":
        return LoadError.at(
            f"{what} must be at least {err.validator_value}, got {_describe_value(err.instance)}",
            loc,
        )
    if validator == "pattern":
        return LoadError.at(
            f"invalid name {_describe_value(err.instance)} in {what}: expected a letter or '_' "
            "then letters, digits, '_', '.', '-'",
            loc,
        )
    if validator is None or err.schema is False:
        # jsonschema reports a false sub-schema of 'properties' at the owning mapping
        owner: Any = doc
        for step in path:
            owner = owner[step]
        key = next((k for k, v in owner.items() if v is err.instance), "?") \
            if isinstance(owner, Mapping) else "?"
        loc = loc_of(owner, key, of_key=True)
        what = _where(doc, path)
        if key in _SUBSTITUTION_ONLY:
            return LoadError.at(f"key {key!r} is only allowed on a substitution transition "
                                "(one with 'subnet')", loc)
        return LoadError.at(f"key {key!r} is not allowed on a substitution transition "
                            "(one with 'subnet'); it takes only id, doc, subnet, bind", loc)
    return LoadError.at(f"{what}: {err.message}", loc)


def validate_schema(doc: Any, kind: str = "net") -> None:
    """Check a loaded YAML document against the JSON Schema ``kind``.

    Raises :class:`~petri.errors.LoadError` for the first problem in file order.
    """
    errors = list(_validator(kind).iter_errors(doc))
    if not errors:
        return
    converted = [_schema_error(e, doc, kind) for e in errors]
    converted.sort(key=lambda e: (e.line or 0, e.column or 0))
    raise converted[0]


# --------------------------------------------------------------------------- loading


def _looks_like_path(s: str) -> bool:
    return "\n" not in s and (
        s.endswith((".yaml", ".yml", ".json")) or os.sep in s or "/" in s or Path(s).is_file()
    )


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
        Folders where sub-nets (and a bare root name) referenced by name are also looked up,
        after the referring file's folder.
    allow_outside
        Let sub-net paths leave the root net's folder.
    filename
        The name shown in error messages for YAML text (default ``<string>``).
    limits
        Bounds on each YAML file (size, nesting depth, nodes with aliases expanded);
        default :data:`petri.yamlio.DEFAULT_LIMITS` (2 MiB, 64 levels, 100 000 nodes).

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
    try:
        return _load(path_or_text, binder, search_paths, allow_outside, filename, limits)
    except RecursionError:
        raise LoadError("net nested too deeply (Python's recursion limit): expected fewer "
                        "levels of sub-nets or YAML nesting") from None


def _load(path_or_text: str | os.PathLike[str], binder: Binder | None, search_paths: Iterable,
          allow_outside: bool, filename: str | None, limits: Limits | None) -> Net:
    search = tuple(Path(p) for p in search_paths)
    lim = DEFAULT_LIMITS if limits is None else limits
    if isinstance(path_or_text, os.PathLike) or (
        isinstance(path_or_text, str) and _looks_like_path(path_or_text)
    ):
        path = Path(path_or_text)
        return _Loader(binder, search, allow_outside, lim, path.parent).load_file(path, None)
    text = str(path_or_text)
    name = text.strip()
    if name and "\n" not in name and ":" not in name and search:
        for folder in search:
            for cand in (folder / f"{name}.yaml", folder / f"{name}.yml"):
                if cand.is_file():
                    return _Loader(binder, search, allow_outside, lim, cand.parent).load_file(cand, None)
        raise LoadError(
            f"no net named {name!r}: expected {name}.yaml in one of: "
            + ", ".join(str(p) for p in search)
        )
    base = Path.cwd()
    return _Loader(binder, search, allow_outside, lim, base).load_text(
        text, filename or "<string>", base, ()
    )


class _Loader:
    """One load: the root folder, the cache of loaded sub-nets, the chain being loaded."""

    def __init__(
        self, binder: Binder | None, search: tuple[Path, ...], allow_outside: bool,
        limits: Limits, root_dir: Path,
    ) -> None:
        self.binder = binder
        self.limits = limits
        self.search = search
        self.allow_outside = allow_outside
        self.root_dir = root_dir.resolve()
        self.cache: dict[Path, Net] = {}

    # -- files -------------------------------------------------------------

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
        net = self.load_text(text, display, real.parent, (*chain, real))
        self.cache[real] = net
        return net

    def check_inside(self, ref: str, cand: Path, loc: Location | None) -> None:
        """Refuse a sub-net file outside the root net's folder (symlinks followed)."""
        if not self.allow_outside and not cand.resolve().is_relative_to(self.root_dir):
            raise LoadError.at(
                f"sub-net path {ref!r} leaves the root net's folder {self.root_dir}; "
                "expected a path inside it (or load with allow_outside=True)",
                loc,
            )

    def resolve_ref(self, ref: str, folder: Path, loc: Location | None,
                    from_text: bool = False) -> Path:
        """The file of sub-net ``ref``; ``from_text``: the referring net is YAML text, whose
        base folder is the current folder (named in the message when ``ref`` is not there)."""
        is_path = "/" in ref or "\\" in ref or ref.endswith((".yaml", ".yml"))
        if is_path:
            cand = folder / ref
            self.check_inside(ref, cand, loc)  # first: say nothing of files outside
            if not cand.is_file():
                raise LoadError.at(f"unknown sub-net {ref!r}: no file {os.path.normpath(cand)}", loc)
            return cand
        for where in (folder, *self.search):
            for cand in (where / f"{ref}.yaml", where / f"{ref}.yml"):
                if cand.is_file():
                    if where is folder:  # a symlink next to the net may not lead outside either
                        self.check_inside(ref, cand, loc)
                    return cand
                if cand.is_symlink() or cand.exists():   # a folder, a device, a dangling link
                    if where is folder:
                        self.check_inside(ref, cand, loc)
                    raise LoadError.at(f"sub-net {ref!r}: {cand.name} in {where} is not a regular "
                                       "file; expected a YAML net file", loc)
        known = sorted(
            {p.stem for where in (folder, *self.search) if where.is_dir()
             for p in where.iterdir() if p.suffix in (".yaml", ".yml") and _is_net_file(p)}
        )
        where = f"in the current folder {folder}" if from_text else "next to this file"
        raise LoadError.at(
            f"unknown sub-net {ref!r}: no {ref}.yaml {where}"
            + (" or in the search paths" if self.search else "")
            + f"; expected one of: {', '.join(known) or 'none found'}",
            loc,
        )

    # -- one document ------------------------------------------------------

    def load_text(self, text: str, file: str, folder: Path, chain: tuple[Path, ...]) -> Net:
        doc = load_yaml(text, file, self.limits)
        if doc is None:
            raise LoadError("empty file: expected a net, a mapping with keys "
                            "'net', 'places' and 'transitions'", file=file, line=1, column=1)
        validate_schema(doc, "net")
        return _NetBuilder(self, doc, file, folder, chain).build()


def _is_net_file(path: Path) -> bool:
    """Whether ``path`` looks like a net (a top-level ``net:`` key in its first 64 KiB), so
    that "unknown sub-net" offers nets, not tables or tests."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            head = f.read(1 << 16)
    except OSError:
        return False
    return any(line.startswith("net:") for line in head.splitlines())


def _finite(spec: Mapping[str, Any], side: str, what: str) -> float | None:
    """``spec[side]`` as a finite float (None when absent); a LoadError for nan/inf."""
    if side not in spec:
        return None
    value = float(spec[side])
    if not math.isfinite(value):
        raise LoadError.at(f"{what}: {side} must be a finite number, got {format_number(value)}",
                           loc_of(spec, side))
    return value


def _check_name(name: str, what: str, loc: Location | None) -> None:
    if name in RESERVED or keyword.iskeyword(name):
        raise LoadError.at(
            f"{what} {name!r} is a reserved word of the guard language; expected another name "
            f"(reserved: {', '.join(sorted(RESERVED))} and Python keywords)",
            loc,
        )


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
        functions |= set(doc.get("functions", ()))
        places = self.places(data)
        ports_in, ports_out = self.ports(places)
        transitions, subs = self.transitions(places, params, data, functions)
        return Net(
            name=str(doc["net"]),
            places=frozen_map(places),
            transitions=tuple(transitions),
            params=frozen_map(params),
            data=frozen_map(data),
            substitutions=tuple(subs),
            ports_in=ports_in,
            ports_out=ports_out,
            doc=str(doc.get("doc", "")),
            source=self.file,
            param_ranges=frozen_map(ranges),
            choice=str(doc.get("choice", "error")),
        )

    def params(self) -> tuple[dict[str, float], dict[str, ParamRange]]:
        """Defaults by name, and the range of each param written ``{default, min, max, doc}``."""
        raw = self.doc.get("params") or YMap()
        out: dict[str, float] = {}
        ranges: dict[str, ParamRange] = {}
        for name, value in raw.items():
            kloc = loc_of(raw, name, of_key=True)
            _check_name(name, "param", kloc)
            if not isinstance(value, Mapping):
                out[name] = float(value)
                if not math.isfinite(out[name]):
                    raise LoadError.at(f"param {name!r}: the default must be a finite number, "
                                       f"got {format_number(out[name])}", loc_of(raw, name))
                continue
            bounds = {}
            for side, open_end in (("min", -math.inf), ("max", math.inf)):
                bound = float(value.get(side, open_end))
                if side in value and not math.isfinite(bound):
                    raise LoadError.at(f"param {name!r}: {side} must be a finite number, got "
                                       f"{format_number(bound)}", loc_of(value, side))
                bounds[side] = bound
            if bounds["min"] > bounds["max"]:
                raise LoadError.at(
                    f"param {name!r}: max {format_number(bounds['max'])} is below min "
                    f"{format_number(bounds['min'])}; expected min <= max", loc_of(value, "max"))
            rng = ParamRange(bounds["min"], bounds["max"], str(value.get("doc", "")), kloc)
            default = float(value["default"])
            if not math.isfinite(default):
                raise LoadError.at(f"param {name!r}: the default must be a finite number, "
                                   f"got {format_number(default)}", loc_of(value, "default"))
            if default not in rng:
                raise LoadError.at(
                    f"param {name!r}: default {format_number(default)} is outside its range "
                    f"{rng}; expected min <= default <= max", loc_of(value, "default"))
            out[name] = default
            ranges[name] = rng
        return out, ranges

    def reads(self, params: Mapping[str, float]) -> tuple[dict[str, DataPlace], set[str]]:
        raw = self.doc.get("reads") or YMap()
        data: dict[str, DataPlace] = {}
        functions: set[str] = set()
        for name, read in raw.items():
            kloc = loc_of(raw, name, of_key=True)
            _check_name(name, "data place", kloc)
            if name in params:
                raise LoadError.at(
                    f"duplicate name {name!r}: it is both a param and a data place; "
                    "expected distinct names", kloc)
            low = high = None
            if isinstance(read, Mapping):
                low, high = (_finite(read, side, f"data place {name!r}") for side in ("min", "max"))
                if low is not None and high is not None and low > high:
                    raise LoadError.at(
                        f"data place {name!r}: max {format_number(high)} is below min "
                        f"{format_number(low)}; expected min <= max", loc_of(read, "max"))
                read = read["read"]
            if read is None:
                data[name] = DataPlace(name, None, name, kloc, low, high)
                continue
            vloc = loc_of(raw, name)
            parts = split_keyed_read(read)
            if parts is None:
                raise LoadError.at(
                    f"data place {name!r} reads {read!r}: expected a keyed read such as "
                    "m(Sp&Pa), or null to bind the value by the place's name", vloc)
            func, arg = parts
            functions.add(func)
            data[name] = DataPlace(name, str(read).strip(), self.key(func, arg, vloc), kloc,
                                   low, high)
        return data, functions

    def key(self, func: str, arg: str, loc: Location | None) -> str:
        binder = self.loader.binder
        if binder is not None and func in binder.functions:
            try:
                return binder.key(func, arg)
            except ValueError as exc:
                raise LoadError.at(f"invalid keyed read {func}({arg}): {exc}", loc) from None
        return default_key(func, arg)

    def places(self, data: Mapping[str, DataPlace]) -> dict[str, Place]:
        raw = self.doc["places"]
        out: dict[str, Place] = {}
        for name, spec in raw.items():
            kloc = loc_of(raw, name, of_key=True)
            if name in data:
                first = data[name].loc
                raise LoadError.at(
                    f"duplicate name {name!r}: a place and a data place"
                    + (f" (the data place is at line {first.line})" if first else "")
                    + "; expected distinct names", kloc)
            spec = spec or {}
            outcome = spec.get("outcome")
            tokens, capacity = int(spec.get("tokens", 0)), spec.get("capacity")
            if capacity is not None and tokens > capacity:
                raise LoadError.at(f"place {name!r} starts with {tokens} tokens, above its "
                                   f"capacity {capacity}; expected at most {capacity}",
                                   loc_of(spec, "tokens"))
            out[name] = Place(
                name,
                tokens=tokens,
                outcome=None if outcome is None else str(outcome),
                doc=str(spec.get("doc", "")),
                loc=kloc,
                capacity=None if capacity is None else int(capacity),
            )
        return out

    def ports(self, places: Mapping[str, Place]) -> tuple[tuple[str, ...], tuple[str, ...]]:
        raw = self.doc.get("ports") or YMap()
        seen: dict[str, str] = {}
        result = []
        for side in ("in", "out"):
            items = raw.get(side) or YList()
            names = []
            for i, name in enumerate(items):
                loc = loc_of(items, i)
                if name not in places:
                    raise LoadError.at(
                        f"{side} port {name!r} is not a place of net {self.doc['net']!r}; "
                        f"expected one of: {', '.join(places) or 'no places declared'}", loc)
                if name in seen:
                    raise LoadError.at(f"port {name!r} is listed twice (already an "
                                       f"{seen[name]} port); expected each port once", loc)
                seen[name] = side
                names.append(str(name))
            result.append(tuple(names))
        return result[0], result[1]

    def arcs(self, t: YMap, side: str, places: Mapping[str, Place],
             data: Mapping[str, DataPlace]) -> dict[str, int]:
        raw = t.get(side)
        tid = t["id"]
        if raw is None:
            return {}
        if isinstance(raw, list):
            pairs = [(name, 1, loc_of(raw, i)) for i, name in enumerate(raw)]
        else:
            pairs = [(name, int(w), loc_of(raw, name, of_key=True)) for name, w in raw.items()]
        out: dict[str, int] = {}
        for name, weight, loc in pairs:
            if name in data:
                raise LoadError.at(
                    f"data place {name!r} is read-only: it cannot be on an arc of transition "
                    f"{tid!r}; read it in the guard instead", loc)
            if name not in places:
                valid = ", ".join(places) or "no places declared"
                if side != "out":
                    kind = "input" if side == "in" else "inhibitor"
                    msg = f"unknown place {name!r} in the {kind} arcs of transition {tid!r}"
                else:
                    msg = f"arc to nowhere: transition {tid!r} outputs to {name!r}, which is not a place"
                raise LoadError.at(f"{msg}; expected one of: {valid}", loc)
            if name in out:
                raise LoadError.at(
                    f"place {name!r} is listed twice in '{side}' of transition {tid!r}; "
                    f"expected each place once (write a mapping {{{name}: 2}} for a weight)", loc)
            out[str(name)] = weight
        return out

    def transitions(
        self,
        places: Mapping[str, Place],
        params: Mapping[str, float],
        data: dict[str, DataPlace],
        functions: set[str],
    ) -> tuple[list[Transition], list[Substitution]]:
        raw = self.doc["transitions"]
        seen: dict[str, Location | None] = {}
        transitions: list[Transition] = []
        subs: list[Substitution] = []
        names = set(params) | set(data)
        for t in raw:
            tid = str(t["id"])
            iloc = loc_of(t, "id")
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
            if t.get("guard") is not None:
                text = t["guard"]
                gloc = loc_of(t, "guard")
                if isinstance(text, bool):
                    text = "true" if text else "false"
                guard = compile_guard(
                    text,
                    names=names,
                    functions=functions,
                    binder=self.loader.binder,
                    locate=lambda off, s=text, g=gloc: locate_in(s, off) or g,
                    loc=gloc,
                )
                for kr in guard.keyed_reads():
                    if not any(d.key == kr.key for d in data.values()):
                        data[kr.key] = DataPlace(kr.key, kr.text, kr.key, gloc)
            transitions.append(
                Transition(
                    id=tid,
                    inputs=frozen_map(inputs),
                    outputs=frozen_map(outputs),
                    guard=guard,
                    priority=int(t.get("priority", 0)),
                    stage=None if t.get("stage") is None else str(t["stage"]),
                    doc=str(t.get("doc", "")),
                    loc=iloc,
                    inhibit=frozen_map(inhibit),
                )
            )
        return transitions, subs

    def substitution(self, t: YMap, places: Mapping[str, Place]) -> Substitution:
        tid = str(t["id"])
        ref = str(t["subnet"])
        rloc = loc_of(t, "subnet")
        path = self.loader.resolve_ref(ref, self.folder, rloc, from_text=not self.chain)
        sub = self.loader.load_file(path, rloc, self.chain)
        ports = (*sub.ports_in, *sub.ports_out)
        bind = t["bind"]
        for port, target in bind.items():
            if port not in ports:
                raise LoadError.at(
                    f"bind of {tid!r}: {port!r} is not a port of sub-net {sub.name!r}; "
                    f"expected one of: {', '.join(ports) or 'the sub-net declares no ports'}",
                    loc_of(bind, port, of_key=True))
            if target not in places:
                raise LoadError.at(
                    f"bind of {tid!r}: port {port!r} is bound to {target!r}, which is not a place; "
                    f"expected one of: {', '.join(places)}", loc_of(bind, port))
        missing = [p for p in ports if p not in bind]
        if missing:
            raise LoadError.at(
                f"bind of {tid!r} misses port(s) {', '.join(map(repr, missing))} of sub-net "
                f"{sub.name!r}; expected every port bound: {', '.join(ports)}",
                loc_of(t, "bind"))
        return Substitution(tid, sub, frozen_map({str(k): str(v) for k, v in bind.items()}),
                            doc=str(t.get("doc", "")), loc=loc_of(t, "id"))
