"""PNML (ISO/IEC 15909-2 place/transition nets) in both directions (SPEC section 9).

Export: the flattened net as a P/T net other tools open (one ``<page>``: places with their
initial marking, transitions, weighted arcs); what a P/T net cannot say (guards and the names
they read, priorities, stages, outcomes, capacities, inhibitor arcs, ``choice``, params, data
places) goes into ``<toolspecific tool="dsmt-grasp">`` blocks, which other tools ignore and
:func:`from_pnml` reads back. Import: P/T nets as pm4py, SNAKES, TAPAAL and the Model Checking
Contest write them; what cannot be represented is a one-line error.
"""
from __future__ import annotations

import os
import re
import stat
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from petri._common import as_flat, guard_text, tool_version
from petri.errors import LoadError, describe
from petri.guards import compile_guard, split_keyed_read
from petri.loader import finite, ordered
from petri.model import DataPlace, FlatNet, FlatTransition, Net, ParamRange, Place, frozen_map
from petri.yamlio import decode_utf8

__all__ = ["PNML_NS", "PTNET_TYPE", "TOOL", "MAX_BYTES", "to_pnml", "write_pnml", "from_pnml",
           "read_pnml", "xml_id"]

PNML_NS = "http://www.pnml.org/version-2009/grammar/pnml"
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"
TOOL = "dsmt-grasp"
MAX_BYTES = 16 * 1024 * 1024
"""Largest PNML file read (a larger one is refused, not parsed)."""

_NOT_NCNAME = re.compile(r"[^A-Za-z0-9_.\-]")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_PT_TYPES = ("ptnet", "pnmlcoremodel", "placetransition")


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


# --------------------------------------------------------------------------- export


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrs: str) -> ET.Element:
    element = ET.SubElement(parent, f"{{{PNML_NS}}}{tag}", attrs)
    element.text = text
    return element


def _text(parent: ET.Element, tag: str, value: str) -> None:
    """A PNML label: ``<tag><text>value</text></tag>``."""
    _sub(_sub(parent, tag), "text", value)


def _tool(parent: ET.Element, labels: dict[str, Any] | None = None) -> ET.Element:
    """Our toolspecific block under ``parent``, with ``<key>value</key>`` per label set."""
    info = _sub(parent, "toolspecific", tool=TOOL, version=tool_version())
    for key, value in (labels or {}).items():
        if value is not None:
            _sub(info, key, str(value))
    return info


def _floats(**values: float | None) -> dict[str, str]:
    return {k: repr(float(v)) for k, v in values.items() if v is not None}


_PLACE_LABELS = {"outcome": str, "capacity": int}
_TRANSITION_LABELS = {"path": str, "priority": int, "stage": str, "guard": str}
"""What our toolspecific blocks say of a place and of a transition: the label and its type
(written by :func:`to_pnml`, read back by :func:`from_pnml`)."""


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
    root = ET.Element(f"{{{PNML_NS}}}pnml")
    taken: set[str] = set()
    net = _sub(root, "net", id=xml_id("net", flat.name, taken), type=PTNET_TYPE)
    _text(net, "name", flat.name)
    extra = _tool(net, {"choice": None if flat.choice == "error" else flat.choice})
    for name, value in flat.params.items():
        span = flat.param_ranges.get(name)
        _sub(extra, "param", name=name, **_floats(value=value, min=span and span.low,
                                                  max=span and span.high))
    for data in flat.data.values():
        _sub(extra, "data", name=data.name, key=data.key,
             **({"read": data.read} if data.read is not None else {}),
             **_floats(low=data.low, high=data.high))
    page = _sub(net, "page", id=xml_id("page", flat.name, taken))
    ids: dict[str, str] = {}
    for name, place in flat.places.items():
        element = _sub(page, "place", id=xml_id("p", name, taken))
        ids[name] = element.get("id")
        _text(element, "name", name)
        if place.tokens:
            _text(element, "initialMarking", str(place.tokens))
        labels = {key: getattr(place, key) for key in _PLACE_LABELS}
        if any(v is not None for v in labels.values()):
            _tool(element, labels)
    arcs: list[tuple[str, str, int]] = []
    for t in flat.transitions:
        tid = xml_id("t", t.path, taken)
        element = _sub(page, "transition", id=tid)
        _text(element, "name", t.path)
        info = _tool(element, {"path": t.path, "priority": t.priority, "stage": t.stage,
                               "guard": guard_text(t)})
        if t.guard is not None:
            for local, flat_name in t.names.items():
                _sub(info, "name", local=local, flat=flat_name)
        for p, n in t.inhibit.items():
            _sub(info, "inhibit", place=p, below=str(n))
        arcs += [(ids[p], tid, w) for p, w in t.inputs.items()]
        arcs += [(tid, ids[p], w) for p, w in t.outputs.items()]
    for source, target, weight in arcs:
        element = _sub(page, "arc", id=xml_id("a", f"{source}-{target}", taken),
                       source=source, target=target)
        _text(element, "inscription", str(weight))
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_pnml(net_or_flat: Net | FlatNet, path: str | os.PathLike[str]) -> Path:
    """Write :func:`to_pnml` of the net to ``path``: a file atomically (a temporary file beside
    it, then a rename; an existing file's mode kept, a new one's from the umask), through a
    symlink to the file it names (the link stays a link); a device or FIFO is written into,
    never replaced (as the command-line writers do)."""
    text = to_pnml(net_or_flat)
    target = Path(os.path.realpath(path))
    mode = target.stat().st_mode if target.exists() else None
    if mode is not None and not stat.S_ISREG(mode):
        with open(target, "w", encoding="utf-8") as handle:  # a folder: IsADirectoryError
            handle.write(text)
        return Path(path)
    tmp = target.with_name(f".{target.name}.{os.getpid()}-{os.urandom(4).hex()}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # the umask applies
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        if mode is not None:
            os.chmod(tmp, stat.S_IMODE(mode))
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return Path(path)


# --------------------------------------------------------------------------- import


def _local(tag: str) -> str:
    """A tag without its namespace (PNML is written with and without one)."""
    return tag.rsplit("}", 1)[-1]


def _children(element: ET.Element | None, tag: str) -> list[ET.Element]:
    return [c for c in (() if element is None else element) if _local(c.tag) == tag]


def _child(element: ET.Element | None, *path: str) -> ET.Element | None:
    """The first element down ``path`` (tags without namespace), or ``None``."""
    for tag in path:
        element = next(iter(_children(element, tag)), None)
    return element


def _text_of(element: ET.Element | None, *path: str) -> str | None:
    """The stripped text at the end of ``path`` (a label is ``tag, "text"``), or ``None``."""
    node = _child(element, *path)
    return None if node is None or node.text is None else node.text.strip()


def _tool_of(element: ET.Element) -> ET.Element | None:
    return next((n for n in _children(element, "toolspecific") if n.get("tool") == TOOL), None)


def _labels(element: ET.Element, table: dict[str, type]) -> dict[str, Any]:
    """The labels of ``table`` that our toolspecific block of ``element`` gives, typed."""
    info = _tool_of(element)
    return {k: kind(v) for k, kind in table.items() if (v := _text_of(info, k)) is not None}


def _nodes(element: ET.Element) -> Iterator[ET.Element]:
    """The places, transitions, arcs and references of ``element``, pages flattened."""
    for child in element:
        if _local(child.tag) == "page":
            yield from _nodes(child)
        elif _local(child.tag) in ("place", "transition", "arc", "referencePlace",
                                   "referenceTransition"):
            yield child


def _black(obj: ET.Element | None) -> bool:
    """Whether a SNAKES ``<object>`` is a black token."""
    return obj is not None and "BlackToken" in (obj.get("class") or "") + (obj.get("type") or "")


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
            raise self.error(f"{what}: {describe(value)} is not a whole number >= {low}; a P/T "
                             "net weighs arcs and counts tokens with plain numbers (a colored or "
                             "symbolic inscription cannot be represented)")
        return int(value)

    def name(self, raw: str, prefix: str) -> str:
        """``raw`` made a valid, unique name (``p-1`` -> ``p_1``; ``3`` -> ``p_3``)."""
        base = re.sub(r"[^A-Za-z0-9_]", "_", raw) or prefix
        if not _NAME.match(base):
            base = f"{prefix}_{base}"
        return _unique(base, self.taken.setdefault(prefix, set()), "_")

    def number(self, node: ET.Element, key: str, default: str | None = None) -> Any:
        """The number attribute ``key`` of one of our toolspecific labels (None if absent),
        finite as in a YAML net (:func:`petri.loader.finite`)."""
        text, where = node.get(key, default), f"<{_local(node.tag)} name={node.get('name')!r}>"
        try:
            return None if text is None else finite(float(text), f"{where}: {key}", None)
        except LoadError as exc:
            raise self.error(exc.message) from None
        except ValueError:
            raise self.error(f"{where}: {key}={describe(text)} is not a number") from None

    def bounds(self, node: ET.Element, low: str, high: str) -> tuple[float | None, float | None]:
        """The range ``low``..``high`` of a param or data label (None where absent)."""
        try:
            return ordered(self.number(node, low), self.number(node, high),
                           f"<{_local(node.tag)} name={node.get('name')!r}>", None, (low, high))
        except LoadError as exc:
            raise self.error(exc.message) from None

    def marking(self, node: ET.Element, pid: str) -> int:
        """A place's initial marking: ``<initialMarking><text>N`` (PNML), or a SNAKES-style
        ``<multiset>`` of black tokens."""
        label = _child(node, "initialMarking")
        if _child(label, "text") is not None:
            return self.whole(_text_of(label, "text"), f"place {pid!r}: initial marking")
        total = 0
        for item in _children(_child(label, "multiset"), "item"):
            obj = _child(item, "value", "object")
            if obj is None or obj.get("type") not in ("BlackToken", "dot") and not _black(obj):
                raise self.error(f"place {pid!r}: a token that is not a black token "
                                 "(a colored marking) cannot be represented in a P/T net")
            total += self.whole(_text_of(item, "multiplicity") or "1",
                                f"place {pid!r}: token multiplicity", low=1)
        return total

    def weight(self, node: ET.Element, aid: str) -> int:
        """An arc's weight: ``<inscription><text>N`` (PNML; absent: 1), or SNAKES' value."""
        label = _child(node, "inscription")
        obj = _child(label, "value", "object")
        text = _child(label, "text")
        if label is None or text is None and _black(obj):
            return 1
        if text is None and (obj is None or obj.get("type") != "int"):
            raise self.error(f"arc {aid!r}: an inscription that is not a number (a colored or "
                             "symbolic one) cannot be represented in a P/T net")
        return self.whole((obj if text is None else text).text, f"arc {aid!r}: inscription",
                          low=1)

    def document(self, text: str | bytes) -> ET.Element:
        """The one ``<net>`` of a P/T net document."""
        if isinstance(text, bytes):
            text = decode_utf8(text, self.file, "a PNML (XML) file")
        if "<!ENTITY" in text:
            raise self.error("XML entity declarations are not read (a PNML file needs none)")
        try:
            root = ET.fromstring(text)
        except ET.ParseError as exc:
            line, column = getattr(exc, "position", (None, None))
            raise LoadError(f"not XML: {str(exc).split(':')[0]}; expected a PNML document",
                            file=self.file, line=line,
                            column=None if column is None else column + 1) from None
        nets = _children(root, "net")
        if _local(root.tag) != "pnml" or not nets:
            raise self.error("not a PNML document: expected <pnml> with a <net>")
        if len(nets) > 1:
            raise self.error(f"{len(nets)} nets in one file: expected one (split the file)")
        kind = nets[0].get("type") or ""
        if kind and kind.rstrip("/#").rsplit("/", 1)[-1].lower() not in _PT_TYPES \
                and kind.strip().lower() != "p/t net":
            raise self.error(f"net type {kind!r} is not a place/transition net (a colored or "
                             f"high-level net cannot be represented); expected {PTNET_TYPE}")
        return nets[0]


def read_pnml(path: str | os.PathLike[str], *, binder: Any = None) -> FlatNet:
    """Read a ``.pnml`` file (see :func:`from_pnml`; one over :data:`MAX_BYTES` is refused)."""
    try:
        with open(path, "rb") as handle:
            raw = handle.read(MAX_BYTES + 1)
    except OSError as exc:
        raise LoadError(f"cannot read: {exc.strerror or exc}", file=str(path)) from None
    if len(raw) > MAX_BYTES:
        raise LoadError(f"PNML file too large: more than {MAX_BYTES} bytes", file=str(path))
    return from_pnml(raw, filename=str(path), binder=binder)


def from_pnml(text: str | bytes, *, filename: str = "<pnml>", binder: Any = None) -> FlatNet:
    """Read a PNML place/transition net as a :class:`~petri.model.FlatNet`: pages flattened
    (references followed), inscriptions as weights, initial markings, TAPAAL's inhibitor arcs,
    ids made valid names (``p-1`` -> ``p_1``). A file of :func:`to_pnml` comes back whole (its
    guards checked again, keyed reads through ``binder``); another tool's net gets ``choice:
    random``. What a P/T net cannot say (colors, symbolic inscriptions, reset or transport
    arcs, several nets) is a one-line :class:`~petri.errors.LoadError`.

    Examples
    --------
    >>> net = from_pnml('''<pnml><net id="n1" type="http://www.pnml.org/version-2009/grammar/ptnet">
    ...   <page id="pg"><place id="p-1"><initialMarking><text>2</text></initialMarking></place>
    ...   <transition id="t1"/><arc id="a1" source="p-1" target="t1"/></page></net></pnml>''')
    >>> dict(net.initial_marking), [t.path for t in net.transitions]
    ({'p_1': 2}, ['n1/t1'])
    """
    reader = _Reader(filename)
    net = reader.document(text)
    extra = _tool_of(net)
    ours = extra is not None  # our own file: names as written, and what the toolspecific says
    name = (_text_of(net, "name", "text") if ours else None) \
        or reader.name(net.get("id") or _text_of(net, "name", "text") or "net", "net")
    num = reader.number
    params = {n.get("name", ""): num(n, "value", "0") for n in _children(extra, "param")}
    ranges = {n.get("name", ""): ParamRange(*reader.bounds(n, "min", "max"))
              for n in _children(extra, "param") if n.get("min") is not None}
    data = {}
    for n in _children(extra, "data"):
        low, high = reader.bounds(n, "low", "high")
        data[n.get("name", "")] = DataPlace(n.get("name", ""), n.get("read"),
                                            n.get("key", n.get("name", "")), low=low, high=high)
    functions = {split_keyed_read(d.read)[0] for d in data.values()
                 if d.read is not None and split_keyed_read(d.read) is not None}
    nodes = list(_nodes(net))
    if not all(n.get("id") for n in nodes):
        raise reader.error("a node without an id: every place, transition and arc needs one")
    twice = [nid for nid, k in Counter(n.get("id") for n in nodes).items() if k > 1]
    if twice:
        raise reader.error(f"id {twice[0]!r} is used twice: expected unique ids")
    refs = {n.get("id"): n.get("ref") for n in nodes if _local(n.tag).startswith("reference")}

    def target(nid: str | None) -> str | None:
        for _ in range(len(refs) + 1):
            nid = refs.get(nid, nid)
        return nid

    places: dict[str, Place] = {}
    place_names: dict[str, str] = {}
    transitions: dict[str, dict[str, Any]] = {}
    for node in nodes:
        nid, tag, info = node.get("id", ""), _local(node.tag), _tool_of(node)
        if tag == "place":
            pname = (_text_of(node, "name", "text") if ours else None) or reader.name(nid, "p")
            place_names[nid] = pname
            places[pname] = Place(pname, reader.marking(node, nid),
                                  **_labels(node, _PLACE_LABELS))
        elif tag == "transition":
            t = transitions[nid] = {"path": f"{name}/{reader.name(nid, 't')}",
                                    **_labels(node, _TRANSITION_LABELS), "inputs": {},
                                    "outputs": {}}
            if "guard" not in t and _text_of(node, "condition", "text") is not None:
                raise reader.error(f"transition {nid!r}: a guard (condition) written by another "
                                   "tool cannot be read; only guards in the dsmt-grasp block are")
            t["names"] = {n.get("local", ""): n.get("flat", "") for n in _children(info, "name")}
            t["inhibit"] = {n.get("place", ""): reader.whole(n.get("below", "1"), f"transition "
                                                             f"{nid!r}: inhibitor", low=1)
                            for n in _children(info, "inhibit")}
    for node in (n for n in nodes if _local(n.tag) == "arc"):
        aid, kind = node.get("id", ""), (node.get("type") or "normal").lower()
        source, dest = target(node.get("source")), target(node.get("target"))
        weight = reader.weight(node, aid)
        if kind not in ("normal", "inhibitor"):
            raise reader.error(f"arc {aid!r}: a {kind} arc cannot be represented (expected "
                               "normal or inhibitor arcs)")
        if source in place_names and dest in transitions:
            arcs, place = transitions[dest]["inhibit" if kind == "inhibitor" else "inputs"], source
        elif source in transitions and dest in place_names and kind == "normal":
            arcs, place = transitions[source]["outputs"], dest
        else:
            raise reader.error(f"arc {aid!r} joins {node.get('source')!r} -> "
                               f"{node.get('target')!r}: expected a place and a transition "
                               "that the file declares")
        arcs[place_names[place]] = arcs.get(place_names[place], 0) + weight
    flat_transitions = []
    for t in transitions.values():
        guard = None
        if "guard" in t:
            allowed = {k for k in t["names"] if split_keyed_read(k) is None}
            try:
                guard = compile_guard(t["guard"], names=allowed | set(params) | set(data),
                                      functions=functions, binder=binder)
            except LoadError as exc:
                raise reader.error(f"transition {t['path']!r}: guard {t['guard']!r}: "
                                   f"{exc.message}") from None
        unknown = [p for p in t["inhibit"] if p not in places]
        if unknown:
            raise reader.error(f"transition {t['path']!r}: inhibitor arc from unknown place "
                               f"{unknown[0]!r}")
        names = t["names"] or {n: n for n in (guard.names() if guard else ())}
        flat_transitions.append(FlatTransition(
            t["path"], frozen_map(t["inputs"]), frozen_map(t["outputs"]), guard,
            t.get("priority", 0), t.get("stage"), names=frozen_map(names),
            inhibit=frozen_map(t["inhibit"])))
    # Another tool's P/T net has no conflict rule: nondeterminism is part of the net, so a run
    # picks at random (what pm4py's and SNAKES' simulators do); our own files say theirs.
    choice = (_text_of(extra, "choice") or "error") if ours else "random"
    return FlatNet(name, frozen_map(places), tuple(flat_transitions), frozen_map(params),
                   frozen_map(data), source=filename, param_ranges=frozen_map(ranges),
                   choice=choice)
