"""PNML (ISO/IEC 15909-2 place/transition nets) in both directions.

Export: the flattened net as a plain P/T net that other Petri-net tools open: one ``<page>``
with places (name, initial marking), transitions and weighted arcs. What a P/T net cannot
say (guards and the names they read, priorities, stage and outcome labels, trace paths,
capacities, inhibitor arcs, ``choice``, params and data places) is kept in
``<toolspecific tool="dsmt-grasp">`` elements, which other tools ignore and :func:`from_pnml`
reads back.

Import: :func:`from_pnml` / :func:`read_pnml` read P/T nets as pm4py, SNAKES, TAPAAL and the
Model Checking Contest write them; what cannot be represented is a one-line error.
"""
from __future__ import annotations

import os
import re
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

from typing import Any

from petri._common import as_flat, guard_text, tool_version
from petri.errors import LoadError
from petri.guards import compile_guard, split_keyed_read
from petri.model import DataPlace, FlatNet, FlatTransition, Net, Place, frozen_map

__all__ = ["PNML_NS", "PTNET_TYPE", "TOOL", "MAX_BYTES", "to_pnml", "write_pnml", "from_pnml",
           "read_pnml", "xml_id"]

PNML_NS = "http://www.pnml.org/version-2009/grammar/pnml"
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"
TOOL = "dsmt-grasp"

_NOT_NCNAME = re.compile(r"[^A-Za-z0-9_.\-]")


def xml_id(prefix: str, name: str, taken: set[str]) -> str:
    """A unique XML ID (an NCName) for ``name``: ``/`` becomes ``.``, other odd characters ``_``.

    Examples
    --------
    >>> taken = set()
    >>> xml_id("t", "decision/sub_p2/SpPa_to_Sp", taken)
    't_decision.sub_p2.SpPa_to_Sp'
    >>> xml_id("p", "a b", taken), xml_id("p", "a:b", taken)
    ('p_a_b', 'p_a_b-2')
    """
    return _unique(f"{prefix}_" + _NOT_NCNAME.sub("_", name.replace("/", ".")), taken, "-")


def _unique(base: str, taken: set[str], sep: str) -> str:
    """``base``, or ``base{sep}2``, ``base{sep}3``, ... the first not in ``taken`` (now taken)."""
    candidate, n = base, 1
    while candidate in taken:
        n += 1
        candidate = f"{base}{sep}{n}"
    taken.add(candidate)
    return candidate


def _q(tag: str) -> str:
    return f"{{{PNML_NS}}}{tag}"


def _sub(parent: ET.Element, tag: str, **attrs: str) -> ET.Element:
    return ET.SubElement(parent, _q(tag), attrs)


def _text(parent: ET.Element, tag: str, value: str) -> ET.Element:
    element = _sub(parent, tag)
    _sub(element, "text").text = value
    return element


def _tool(parent: ET.Element) -> ET.Element:
    return _sub(parent, "toolspecific", tool=TOOL, version=tool_version())


def to_pnml(net_or_flat: Net | FlatNet) -> str:
    """The net, flattened, as a PNML document (P/T net type, one page).

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b", outcome="done")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 2}, None),), {}, {})
    >>> text = to_pnml(flat)
    >>> 'type="http://www.pnml.org/version-2009/grammar/ptnet"' in text
    True
    >>> from_pnml(text).places["b"].outcome
    'done'
    """
    flat = as_flat(net_or_flat)
    ET.register_namespace("", PNML_NS)
    root = ET.Element(_q("pnml"))
    taken: set[str] = set()
    net = _sub(root, "net", id=xml_id("net", flat.name, taken), type=PTNET_TYPE)
    _text(net, "name", flat.name)
    extra = _tool(net)
    if getattr(flat, "choice", "error") != "error":
        _sub(extra, "choice").text = flat.choice
    for name, value in flat.params.items():
        attrs = {"name": name, "value": repr(float(value))}
        span = flat.param_ranges.get(name)
        if span is not None:
            attrs.update(min=repr(float(span.low)), max=repr(float(span.high)))
        _sub(extra, "param", **attrs)
    for data in flat.data.values():
        attrs = {"name": data.name, "key": data.key}
        if data.read is not None:
            attrs["read"] = data.read
        for side in ("low", "high"):
            if getattr(data, side, None) is not None:
                attrs[side] = repr(float(getattr(data, side)))
        _sub(extra, "data", **attrs)
    page = _sub(net, "page", id=xml_id("page", flat.name, taken))

    place_ids: dict[str, str] = {}
    for name, place in flat.places.items():
        pid = place_ids[name] = xml_id("p", name, taken)
        element = _sub(page, "place", id=pid)
        _text(element, "name", name)
        if place.tokens:
            _text(element, "initialMarking", str(place.tokens))
        if place.outcome is not None or place.capacity is not None:
            info = _tool(element)
            if place.outcome is not None:
                _sub(info, "outcome").text = place.outcome
            if place.capacity is not None:
                _sub(info, "capacity").text = str(place.capacity)

    arcs: list[tuple[str, str, int]] = []
    for t in flat.transitions:
        tid = xml_id("t", t.path, taken)
        element = _sub(page, "transition", id=tid)
        _text(element, "name", t.path)
        info = _tool(element)
        _sub(info, "path").text = t.path
        _sub(info, "priority").text = str(t.priority)
        if t.stage is not None:
            _sub(info, "stage").text = t.stage
        guard = guard_text(t)
        if guard is not None:
            _sub(info, "guard").text = guard
            for local, flat_name in t.names.items():
                _sub(info, "name", local=local, flat=flat_name)
        for p, n in t.inhibit.items():
            _sub(info, "inhibit", place=p, below=str(n))
        arcs += [(place_ids[p], tid, w) for p, w in t.inputs.items()]
        arcs += [(tid, place_ids[p], w) for p, w in t.outputs.items()]
    for source, target, weight in arcs:
        element = _sub(page, "arc", id=xml_id("a", f"{source}-{target}", taken),
                       source=source, target=target)
        _text(element, "inscription", str(weight))

    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_pnml(net_or_flat: Net | FlatNet, path: str | os.PathLike[str]) -> Path:
    """Write :func:`to_pnml` of the net to ``path`` atomically (temporary file, then rename)."""
    target = Path(path)
    text = to_pnml(net_or_flat)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return target


# --------------------------------------------------------------------------- import

MAX_BYTES = 16 * 1024 * 1024
"""Largest PNML file read (a larger one is refused, not parsed)."""

_PT_TYPES = ("ptnet", "pnmlcoremodel", "placetransition")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def _local(tag: str) -> str:
    """A tag without its namespace (PNML is written with and without one)."""
    return tag.rsplit("}", 1)[-1]


def _child(element: ET.Element, tag: str) -> ET.Element | None:
    return next((c for c in element if _local(c.tag) == tag), None)


def _children(element: ET.Element, tag: str) -> list[ET.Element]:
    return [c for c in element if _local(c.tag) == tag]


def _label(element: ET.Element, tag: str) -> str | None:
    """The ``<tag><text>..</text></tag>`` label of ``element`` (stripped), or ``None``."""
    node = _child(element, tag)
    if node is None:
        return None
    text = _child(node, "text")
    if text is not None and text.text is not None:
        return text.text.strip()
    return None


def _tool_of(element: ET.Element) -> ET.Element | None:
    for node in _children(element, "toolspecific"):
        if node.get("tool") == TOOL:
            return node
    return None


def _tool_text(info: ET.Element | None, tag: str) -> str | None:
    if info is None:
        return None
    node = _child(info, tag)
    return None if node is None or node.text is None else node.text.strip()


class _Reader:
    """One PNML document read into a :class:`~petri.model.FlatNet` (see :func:`from_pnml`)."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.taken: dict[str, set[str]] = {}

    def error(self, message: str) -> LoadError:
        return LoadError(message, file=self.file)

    def whole(self, text: str | None, what: str, *, low: int = 0) -> int:
        """A token count or weight: a whole number >= ``low``."""
        value = (text or "").strip()
        if not re.fullmatch(r"\+?[0-9]{1,18}", value) or int(value) < low:
            shown = value if len(value) <= 40 else value[:40] + "..."
            raise self.error(f"{what}: {shown!r} is not a whole number >= {low}; a P/T net "
                             "weighs arcs and counts tokens with plain numbers (a colored or "
                             "symbolic inscription cannot be represented)")
        return int(value)

    def name(self, raw: str, prefix: str) -> str:
        """``raw`` made a valid, unique name (``p-1`` -> ``p_1``; ``3`` -> ``p_3``)."""
        base = re.sub(r"[^A-Za-z0-9_]", "_", raw) or prefix
        if not _NAME.match(base):
            base = f"{prefix}_{base}"
        return _unique(base, self.taken.setdefault(prefix, set()), "_")

    def marking(self, node: ET.Element, pid: str) -> int:
        """The initial marking of a place: ``<initialMarking><text>N`` (PNML), or a
        SNAKES-style ``<multiset>`` of black tokens."""
        label = _child(node, "initialMarking")
        if label is None:
            return 0
        text = _child(label, "text")
        if text is not None:
            return self.whole(text.text, f"place {pid!r}: initial marking")
        multiset = _child(label, "multiset")
        if multiset is not None:
            total = 0
            for item in _children(multiset, "item"):
                value = _child(item, "value")
                obj = _child(value, "object") if value is not None else None
                if obj is None or obj.get("type") not in ("BlackToken", "dot") and \
                        "BlackToken" not in (obj.get("class") or "") + (obj.get("type") or ""):
                    raise self.error(f"place {pid!r}: a token that is not a black token "
                                     "(a colored marking) cannot be represented in a P/T net")
                total += self.whole(_tool_text(item, "multiplicity") or "1",
                                    f"place {pid!r}: token multiplicity", low=1)
            return total
        return 0

    def weight(self, node: ET.Element, aid: str) -> int:
        """An arc's weight: ``<inscription><text>N`` (PNML; absent: 1), or SNAKES' value."""
        label = _child(node, "inscription")
        if label is None:
            return 1
        text = _child(label, "text")
        if text is not None:
            return self.whole(text.text, f"arc {aid!r}: inscription", low=1)
        value = _child(label, "value")
        if value is not None:
            obj = _child(value, "object")
            if obj is not None and obj.get("type") == "int":
                return self.whole(obj.text, f"arc {aid!r}: inscription", low=1)
            if obj is not None and "BlackToken" in (obj.get("class") or "") + (obj.get("type") or ""):
                return 1
        raise self.error(f"arc {aid!r}: an inscription that is not a number (a colored or "
                         "symbolic one) cannot be represented in a P/T net")


def read_pnml(path: str | os.PathLike[str], *, binder: Any = None) -> FlatNet:
    """Read a ``.pnml`` file (see :func:`from_pnml`); a file over :data:`MAX_BYTES`, one that
    cannot be read or is not UTF-8 is a one-line :class:`~petri.errors.LoadError`."""
    name = str(path)
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_BYTES + 1)
    except OSError as exc:
        raise LoadError(f"cannot read: {exc.strerror or exc}", file=name) from None
    if len(raw) > MAX_BYTES:
        raise LoadError(f"PNML file too large: more than {MAX_BYTES} bytes", file=name)
    return from_pnml(raw, filename=name, binder=binder)


def from_pnml(text: str | bytes, *, filename: str = "<pnml>", binder: Any = None) -> FlatNet:
    """Read a PNML place/transition net as a :class:`~petri.model.FlatNet`.

    Reads ISO/IEC 15909-2 P/T nets as pm4py, SNAKES, TAPAAL and the Model Checking Contest
    write them (with or without the PNML namespace): every page flattened (reference nodes
    followed), arc inscriptions as weights, initial markings, TAPAAL's inhibitor arcs; ids
    become place names and transition ids, made valid where needed (``p-1`` -> ``p_1``).
    A file our own :func:`to_pnml` wrote comes back whole: names, guards (parsed and checked
    again, keyed reads through ``binder``), priorities, stages, outcomes, capacities,
    inhibitor arcs, params, data places and ``choice``; another tool's net gets
    ``choice: random`` (a P/T net leaves conflicts open). What a P/T net cannot say (a colored
    net, a symbolic inscription, reset or transport arcs, several nets in one file) is a
    one-line :class:`~petri.errors.LoadError`, never dropped in silence.

    Examples
    --------
    >>> net = from_pnml('''<pnml><net id="n1" type="http://www.pnml.org/version-2009/grammar/ptnet">
    ...   <page id="pg"><place id="p-1"><initialMarking><text>2</text></initialMarking></place>
    ...   <transition id="t1"/><arc id="a1" source="p-1" target="t1"/></page></net></pnml>''')
    >>> dict(net.initial_marking), [t.path for t in net.transitions]
    ({'p_1': 2}, ['n1/t1'])
    """
    from petri.model import ParamRange

    reader = _Reader(filename)
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise reader.error(f"not UTF-8 text (byte {exc.start}): expected a PNML (XML) file") from None
    if "<!ENTITY" in text:
        raise reader.error("XML entity declarations are not read (a PNML file needs none)")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line, column = getattr(exc, "position", (None, None))
        reason = str(exc).split(":")[0]
        raise LoadError(f"not XML: {reason}; expected a PNML document", file=filename,
                        line=line, column=None if column is None else column + 1) from None
    nets = _children(root, "net")
    if _local(root.tag) != "pnml" or not nets:
        raise reader.error("not a PNML document: expected <pnml> with a <net>")
    if len(nets) > 1:
        raise reader.error(f"{len(nets)} nets in one file: expected one (split the file)")
    net = nets[0]
    kind = (net.get("type") or "").rstrip("/#").rsplit("/", 1)[-1].lower()
    if kind and kind not in _PT_TYPES and (net.get("type") or "").strip().lower() != "p/t net":
        raise reader.error(f"net type {net.get('type')!r} is not a place/transition net "
                           f"(a colored or high-level net cannot be represented); expected "
                           f"{PTNET_TYPE}")
    extra = _tool_of(net)
    ours = extra is not None
    name = _label(net, "name") if ours else None
    name = name or reader.name(net.get("id") or _label(net, "name") or "net", "net")
    params: dict[str, float] = {}
    ranges: dict[str, ParamRange] = {}
    data: dict[str, DataPlace] = {}
    # Another tool's P/T net has no conflict rule: nondeterminism is part of the net, so a run
    # picks at random (what pm4py's and SNAKES' simulators do); our own files say theirs.
    choice = "random"
    if extra is not None:
        choice = _tool_text(extra, "choice") or "error"
        for node in _children(extra, "param"):
            pname = node.get("name", "")
            params[pname] = float(node.get("value", "0"))
            if node.get("min") is not None:
                ranges[pname] = ParamRange(float(node.get("min")), float(node.get("max")))
        for node in _children(extra, "data"):
            dname = node.get("name", "")
            low, high = node.get("low"), node.get("high")
            data[dname] = DataPlace(dname, node.get("read"), node.get("key", dname),
                                    low=None if low is None else float(low),
                                    high=None if high is None else float(high))

    nodes: list[ET.Element] = []

    def walk(element: ET.Element) -> None:
        for child in element:
            tag = _local(child.tag)
            if tag == "page":
                walk(child)
            elif tag in ("place", "transition", "arc", "referencePlace", "referenceTransition"):
                nodes.append(child)

    walk(net)
    refs = {n.get("id"): n.get("ref") for n in nodes if _local(n.tag).startswith("reference")}
    ids = [n.get("id") for n in nodes]
    seen: set[str] = set()
    for nid in ids:
        if not nid:
            raise reader.error("a node without an id: every place, transition and arc needs one")
        if nid in seen:
            raise reader.error(f"id {nid!r} is used twice: expected unique ids")
        seen.add(nid)

    def target(nid: str | None) -> str | None:
        hops = 0
        while nid in refs and hops <= len(refs):
            nid, hops = refs[nid], hops + 1
        return nid

    places: dict[str, Place] = {}
    place_names: dict[str, str] = {}
    transitions: dict[str, dict[str, Any]] = {}
    for node in nodes:
        nid, tag = node.get("id", ""), _local(node.tag)
        info = _tool_of(node)
        if tag == "place":
            pname = (_label(node, "name") if ours else None) or reader.name(nid, "p")
            capacity = _tool_text(info, "capacity")
            places[pname] = Place(pname, reader.marking(node, nid), _tool_text(info, "outcome"),
                                  capacity=None if capacity is None else int(capacity))
            place_names[nid] = pname
        elif tag == "transition":
            path = _tool_text(info, "path") or f"{name}/{reader.name(nid, 't')}"
            guard = _tool_text(info, "guard")
            foreign_guard = _label(node, "condition")
            if foreign_guard is not None and guard is None:
                raise reader.error(f"transition {nid!r}: a guard (condition) written by another "
                                   "tool cannot be read; only guards in the dsmt-grasp block are")
            transitions[nid] = {
                "path": path,
                "priority": int(_tool_text(info, "priority") or 0),
                "stage": _tool_text(info, "stage"),
                "guard": guard,
                "names": {n.get("local", ""): n.get("flat", "") for n in _children(info, "name")}
                if info is not None else {},
                "inhibit": {n.get("place", ""): int(n.get("below", "1"))
                            for n in _children(info, "inhibit")} if info is not None else {},
                "inputs": {}, "outputs": {},
            }
    for node in nodes:
        if _local(node.tag) != "arc":
            continue
        aid = node.get("id", "")
        source, dest = target(node.get("source")), target(node.get("target"))
        kind = (node.get("type") or "normal").lower()
        weight = reader.weight(node, aid)
        if kind not in ("normal", "inhibitor"):
            raise reader.error(f"arc {aid!r}: a {kind} arc cannot be represented (expected "
                               "normal or inhibitor arcs)")
        if source in place_names and dest in transitions:
            side = "inhibit" if kind == "inhibitor" else "inputs"
            arcs = transitions[dest][side]
            arcs[place_names[source]] = arcs.get(place_names[source], 0) + weight
        elif source in transitions and dest in place_names and kind == "normal":
            arcs = transitions[source]["outputs"]
            arcs[place_names[dest]] = arcs.get(place_names[dest], 0) + weight
        else:
            raise reader.error(f"arc {aid!r} joins {node.get('source')!r} -> {node.get('target')!r}: "
                               "expected a place and a transition that the file declares")
    functions = {split_keyed_read(d.read)[0] for d in data.values()
                 if d.read is not None and split_keyed_read(d.read) is not None}
    flat_transitions = []
    for nid, t in transitions.items():
        guard = None
        if t["guard"] is not None:
            allowed = {k for k in t["names"] if split_keyed_read(k) is None}
            try:
                guard = compile_guard(t["guard"], names=allowed | set(params) | set(data),
                                      functions=functions, binder=binder)
            except LoadError as exc:
                raise reader.error(f"transition {t['path']!r}: guard {t['guard']!r}: "
                                   f"{exc.message}") from None
        for p in t["inhibit"]:
            if p not in places:
                raise reader.error(f"transition {t['path']!r}: inhibitor arc from unknown place {p!r}")
        flat_transitions.append(FlatTransition(
            t["path"], frozen_map(t["inputs"]), frozen_map(t["outputs"]), guard, t["priority"],
            t["stage"], names=frozen_map(t["names"] or {n: n for n in (guard.names() if guard else ())}),
            inhibit=frozen_map(t["inhibit"])))
    return FlatNet(name, frozen_map(places), tuple(flat_transitions), frozen_map(params),
                   frozen_map(data), source=filename, param_ranges=frozen_map(ranges),
                   choice=choice)
