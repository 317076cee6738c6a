"""Safe YAML loading that remembers where every key, value and item was written.

On :class:`yaml.SafeLoader` (no Python tags); mappings, lists and strings come back as
:class:`YMap`, :class:`YList` and :class:`YStr` carrying their :class:`~petri.model.Location`.
Keys stay the text written (``yes:`` stays ``"yes"``), duplicate keys are an error, and size,
depth and node count (aliases expanded) are bounded by :class:`Limits` (docs/trust-model.md).
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import Node, ScalarNode, SequenceNode

from petri.errors import LoadError
from petri.model import Location

__all__ = ["YMap", "YList", "YStr", "Limits", "DEFAULT_LIMITS", "load_yaml", "read_yaml_file",
           "decode_utf8", "loc_of", "locate_in", "has_top_key"]


@dataclass(frozen=True)
class Limits:
    """Bounds on one YAML document: the largest file or text (UTF-8 bytes, refused before
    parsing), the deepest nesting, the most nodes counted with aliases expanded.

    >>> Limits()
    Limits(max_bytes=2097152, max_depth=64, max_nodes=100000)
    >>> Limits(max_bytes=1024).max_depth
    64
    """

    max_bytes: int = 2 * 1024 * 1024
    max_depth: int = 64
    max_nodes: int = 100_000

    def __post_init__(self) -> None:
        for name in ("max_bytes", "max_depth", "max_nodes"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"Limits.{name} must be a whole number >= 1, got {value!r}")


DEFAULT_LIMITS = Limits()
"""The limits used when none are given."""
_PLAIN_TAGS = frozenset({"tag:yaml.org,2002:seq", "tag:yaml.org,2002:map"})


class YMap(dict):
    """A YAML mapping: ``loc`` of the mapping, ``key_locs`` and ``value_locs`` per key."""

    loc: Location
    key_locs: dict[str, Location]
    value_locs: dict[str, Location]


class YList(list):
    """A YAML sequence: ``loc`` of the sequence and ``item_locs`` per item."""

    loc: Location
    item_locs: list[Location]


class YStr(str):
    """A YAML string that knows where it was written, character by character."""

    loc: Location
    _source: tuple[str, int, int, str | None]  # the document's text, start, end, style


def _loc(file: str, mark: Any) -> Location:
    return Location(file, mark.line + 1, mark.column + 1)


def _too_large(file: str, limits: Limits) -> LoadError:
    return LoadError(f"file too large: more than {limits.max_bytes} bytes, expected at most "
                     f"{limits.max_bytes} bytes (raise petri.Limits.max_bytes to accept it)",
                     file=file, line=1, column=1)


def _at(file: str, text: str | bytes, index: int) -> dict[str, Any]:
    """``file``, ``line`` and ``column`` of character (or byte) ``index`` of ``text``."""
    nl = "\n" if isinstance(text, str) else b"\n"
    return {"file": file, "line": text.count(nl, 0, index) + 1,
            "column": index - (text.rfind(nl, 0, index) + 1) + 1}


def read_yaml_file(path: str | os.PathLike[str], limits: Limits = DEFAULT_LIMITS,
                   display: str | None = None) -> str:
    """The text of a YAML file, its byte-order mark dropped; a :class:`~petri.errors.LoadError`
    when it is not UTF-8 or exceeds ``max_bytes`` (at most that much + 1 is read, so a huge
    file or a device costs no memory), ``OSError`` when it cannot be read."""
    name = display if display is not None else os.path.normpath(str(path))
    with open(Path(path), "rb") as handle:
        raw = handle.read(limits.max_bytes + 1)
    if len(raw) > limits.max_bytes:
        raise _too_large(name, limits)
    return decode_utf8(raw, name, "a UTF-8 YAML file")


def decode_utf8(raw: bytes, file: str, expected: str) -> str:
    """``raw`` as text, its byte-order mark dropped; a :class:`~petri.errors.LoadError` at the
    first byte that is not UTF-8 (``expected``: what the file should be)."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise LoadError(f"not UTF-8 text (byte {exc.start}): expected {expected}",
                        **_at(file, raw, exc.start)) from None


def has_top_key(path: str | os.PathLike[str], key: str) -> bool:
    """Whether the file at ``path`` has a top-level ``key:`` in its first 64 KiB (a cheap
    sniff: which YAML files are nets, which are net tests)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            head = f.read(1 << 16)
    except OSError:
        return False
    return re.search(rf"^{re.escape(key)}\s*:", head, re.MULTILINE) is not None


class _BoundedLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that stops composing at ``max_nodes`` nodes (the memory a document
    may cost; nesting is bounded by :class:`_Builder`, which sees aliases expanded)."""

    def __init__(self, stream: str, limits: Limits) -> None:
        super().__init__(stream)
        self.limits = limits
        self.composed = 0

    def compose_node(self, parent: Any, index: Any) -> Any:  # type: ignore[override]
        self.composed += 1
        if self.composed > self.limits.max_nodes:
            raise yaml.composer.ComposerError(
                None, None, f"too many YAML nodes: expected at most {self.limits.max_nodes}",
                self.peek_event().start_mark)
        return super().compose_node(parent, index)


def load_yaml(text: str, file: str = "<string>", limits: Limits = DEFAULT_LIMITS) -> Any:
    """Parse one YAML document; ``None`` when it holds nothing (empty or comments only).

    Only plain YAML: ``yaml.SafeLoader`` (no Python tags), no tags on lists and mappings.
    Raises :class:`~petri.errors.LoadError` with ``file:line:col`` on a syntax error, a
    duplicate key, an alias bomb, too deep nesting, or too large an input (``limits``).

    Examples
    --------
    >>> doc = load_yaml("net: a\\nplaces:\\n  p: {tokens: 1}\\n", "a.yaml")
    >>> doc["places"]["p"]["tokens"], str(doc["places"].key_locs["p"])
    (1, 'a.yaml:3:3')
    >>> load_yaml("[[[1]]]", limits=Limits(max_depth=2))
    Traceback (most recent call last):
    ...
    petri.errors.LoadError: <string>:1:3: YAML nested too deeply: expected at most 2 levels of lists and mappings
    """
    if len(text) > limits.max_bytes or len(text.encode("utf-8", "surrogatepass")) > limits.max_bytes:
        raise _too_large(file, limits)
    try:
        loader = _BoundedLoader(text, limits)
    except yaml.reader.ReaderError as exc:  # a control character such as NUL
        raise LoadError(f"character #x{exc.character:04x} is not allowed in YAML: expected "
                        "printable text", **_at(file, text, exc.position)) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        return _Builder(loader, file, text, limits).build(node, 0)[0]
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        prefix = "" if problem.startswith("too many YAML") else "YAML syntax error: "
        raise LoadError(prefix + plain_yaml_problem(problem), file=file,
                        line=mark and mark.line + 1, column=mark and mark.column + 1) from None
    except yaml.YAMLError as exc:
        raise LoadError(f"YAML error: {exc}", file=file, line=1, column=1) from None
    except RecursionError:
        raise LoadError(f"YAML nested too deeply: expected at most {limits.max_depth} levels",
                        file=file, line=1, column=1) from None
    finally:
        loader.dispose()


_INDENT = ("this line is indented differently from the lines above it (keys of one mapping "
           "start in the same column)")
_PLAIN = (  # PyYAML's words -> what a user can act on
    ("expected <block end>, but found '-'",
     "this list item '-' is indented differently from the items above it"),
    ("expected <block end>", _INDENT),
    ("did not find expected key", _INDENT),
    ("did not find expected '-' indicator", "this line is indented like a list item but does "
     "not start with '-'"),
    ("could not find expected ':'", "expected 'key: value' here (a missing ':', or a line "
     "indented too far)"),
    ("mapping values are not allowed here", "a ':' where a plain value was expected (put the "
     "nested keys on their own indented lines, or quote text that contains ': ')"),
    ("that cannot start any token", "this character cannot start a value (a tab? indent with "
     "spaces; or quote the text)"),
    ("expected ',' or '}'", "a '{...}' mapping that is not closed: expected ',' or '}'"),
    ("expected ',' or ']'", "a '[...]' list that is not closed: expected ',' or ']'"),
    ("found unexpected end of stream", "the file ends inside a quoted text or a bracket"),
    ("found duplicate anchor", "an anchor '&name' is defined twice"),
)


def plain_yaml_problem(problem: str) -> str:
    """PyYAML's description of a syntax error in plain words (unknown ones as they are).

    >>> plain_yaml_problem("expected <block end>, but found '<block mapping start>'")
    'this line is indented differently from the lines above it (keys of one mapping start in the same column)'
    """
    for jargon, plain in _PLAIN:
        if jargon in problem:
            return plain
    return problem


class _Builder:
    """Turns the composed node graph into values. Each node is built once (an alias shares
    its anchor's value) with its size (aliases expanded) and height, so an alias bomb costs
    what its text costs and is refused by ``max_nodes`` where it grows too big."""

    def __init__(self, loader: yaml.SafeLoader, file: str, text: str, limits: Limits) -> None:
        self.loader = loader
        self.limits = limits
        self.file = file
        self.text = text
        self.active: set[int] = set()
        self.built: dict[int, tuple[Any, int, int]] = {}  # id(node) -> value, size, height

    def error(self, message: str, node: Node) -> LoadError:
        return LoadError.at(message, _loc(self.file, node.start_mark))

    def build(self, node: Node, depth: int) -> tuple[Any, int, int]:
        """``(value, size, height)`` of ``node`` found ``depth`` levels below the root."""
        done = self.built.get(id(node))
        if depth + (0 if done is None else done[2]) >= self.limits.max_depth:
            raise self.error(f"YAML nested too deeply: expected at most {self.limits.max_depth} "
                             "levels of lists and mappings", node)
        if done is not None:
            return done
        if id(node) in self.active:
            raise self.error("recursive YAML alias: an anchor used inside itself", node)
        if isinstance(node, ScalarNode):
            done = self.built[id(node)] = (self.scalar(node), 1, 0)
            return done
        if node.tag not in _PLAIN_TAGS:
            raise self.error(f"YAML tag {node.tag!r} is not allowed: expected plain lists and mappings",
                             node)
        self.active.add(id(node))
        out = YList() if isinstance(node, SequenceNode) else YMap()
        out.loc = _loc(self.file, node.start_mark)
        size, height = 1, 0
        if isinstance(out, YList):
            out.item_locs = []
            for item in node.value:
                value, n, h = self.build(item, depth + 1)
                out.append(value)
                out.item_locs.append(_loc(self.file, item.start_mark))
                size, height = size + n, max(height, h + 1)
        else:
            out.key_locs, out.value_locs = {}, {}
            for knode, vnode in node.value:
                if not isinstance(knode, ScalarNode):
                    raise self.error("mapping keys must be plain text, not lists or mappings", knode)
                key = knode.value
                if key in out:
                    raise self.error(f"duplicate key {key!r} (first written at line "
                                     f"{out.key_locs[key].line})", knode)
                out[key], n, h = self.build(vnode, depth + 1)
                out.key_locs[key] = _loc(self.file, knode.start_mark)
                out.value_locs[key] = _loc(self.file, vnode.start_mark)
                size, height = size + n + 1, max(height, h + 1)
        self.active.discard(id(node))
        if size > self.limits.max_nodes:
            raise self.error("too many YAML nodes (aliases expanded; an alias bomb?): expected "
                             f"at most {self.limits.max_nodes}", node)
        done = self.built[id(node)] = (out, size, height)
        return done

    def scalar(self, node: ScalarNode) -> Any:
        value = self.loader.construct_object(node, deep=True)
        if not isinstance(value, str):
            return value
        s = YStr(value)
        s.loc = _loc(self.file, node.start_mark)
        s._source = (self.text, node.start_mark.index, node.end_mark.index, node.style)
        return s


def loc_of(container: Any, key: Any, *, of_key: bool = False) -> Location | None:
    """The location of ``container[key]`` (or of the key itself), when known."""
    if isinstance(container, YMap):
        table = container.key_locs if of_key else container.value_locs
        return table.get(key, container.loc)
    if isinstance(container, YList) and isinstance(key, int) and 0 <= key < len(container.item_locs):
        return container.item_locs[key]
    return getattr(container, "loc", None)


def locate_in(s: str, offset: int) -> Location | None:
    """The file location of character ``offset`` of a :class:`YStr`'s value.

    Plain, quoted and block (``|``, ``>``, ``>-``) scalars are handled by aligning the value
    with the raw text written (folded line breaks and indentation are skipped).

    Examples
    --------
    >>> doc = load_yaml("g: >-\\n  a > 1\\n  and b < 2\\n")
    >>> str(locate_in(doc["g"], doc["g"].index("b")))
    '<string>:3:7'
    """
    if not isinstance(s, YStr):
        return None
    text, start, end, style = s._source
    raw = text[start:end]
    i = 0  # where the value starts: after an opening quote, or on the line after '|' or '>'
    if style in ('"', "'"):
        i = 1
    elif style in ("|", ">"):
        i = raw.find("\n") + 1 or len(raw)
    target = min(max(offset, 0), len(s))
    pos = i
    for k, ch in enumerate(str(s)):
        j = i
        while j < len(raw) and raw[j] != ch and raw[j] in " \t\r\n\\\"'":
            j += 1
        if j < len(raw) and raw[j] == ch:
            pos, i = j, j + 1
        else:
            pos = min(i, max(len(raw) - 1, 0))
        if k == target:
            break
    else:
        pos = i if target >= len(s) else pos
    return Location(**_at(s.loc.file, text, start + pos))
