"""Graphviz pictures of a net and of a firing trace over it, drawn for a person to read.

A net: control places as circles (outcome places double, tokens as dots), transitions as boxes
labelled with their guard, sub-nets as clusters, data places as notes in a dashed cluster of
the (sub-)net that declares them, the params with their values, a legend; the read arcs of
guards only when asked (``show_reads``: on a cascade they cross everything). A trace: the
same net with the fired transitions numbered in firing order, the others grey, each sub-net in
which nothing fired collapsed into one box, the final marking and the values read.

Every node has a Graphviz ``id`` (:func:`element_ids`) and a ``class`` (``place``,
``transition``, ``data``, ``subnet``, ``params``, ``legend``), every arc the class ``arc
arc-<id of its transition>``, so an SVG of the picture can be scripted (SPEC section 13).
"""
from __future__ import annotations

import html
import os
import textwrap
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import graphviz

from petri._common import as_flat, guard_text, local_name
from petri.errors import PetriError
from petri.model import FlatNet, FlatTransition, Net

__all__ = ["RenderError", "FORMATS", "ElementIds", "element_ids", "render_net", "render_trace",
           "write"]

FORMATS: Mapping[str, str | None] = {".svg": "svg", ".png": "png", ".pdf": "pdf", ".dot": None,
                                     ".gv": None}
"""File extension -> Graphviz output format (``None``: DOT source, no binary needed)."""

_FONT = "Helvetica"
_WRAP = 44
_FIRED = "#e8590c"
_FIRED_FILL = "#ffe8cc"
_GREY = "#a0a0a0"
_GREY_FILL = "#f2f2f2"
_TRANSITION_FILL = "#dde6f5"
_DATA_FILL = "#fff8d6"
_DATA_LINE = "#b0a060"
_SUBNET_FILL = "#f4f6fa"
_SUBNET_LINE = "#9aa5b8"
_TOKEN = "\u25cf"
_GREYED = {"fillcolor": _GREY_FILL, "color": _GREY, "fontcolor": _GREY}
"""What did not fire in a trace: a transition, a collapsed sub-net."""


class RenderError(PetriError, RuntimeError):
    """A picture that cannot be written: unknown file type, or no Graphviz ``dot`` binary."""


@dataclass(frozen=True)
class ElementIds:
    """The node ids (SVG ``<g id=...>``) by place, transition path, data place and sub-net path."""

    places: Mapping[str, str]
    transitions: Mapping[str, str]
    data: Mapping[str, str]
    subnets: Mapping[str, str]


def _prefixes(names: Iterable[str]) -> set[tuple[str, ...]]:
    """The sub-nets (``("sub_p2", "inner")``) that hold the elements of these local names."""
    return {c[:k] for c in map(_cluster_of, names) for k in range(1, len(c) + 1)}


def _clusters(flat: FlatNet) -> list[tuple[str, ...]]:
    """Every sub-net of the flat net, outermost first."""
    names = [*flat.places, *(local_name(flat, t.path) for t in flat.transitions), *flat.data]
    return sorted(_prefixes(names), key=lambda c: (len(c), c))


def element_ids(net_or_flat: Net | FlatNet) -> ElementIds:
    """The node id of each element, by its position in the flat net: ``p<i>`` places, ``t<i>``
    transitions, ``d<i>`` data places, ``s<i>`` sub-nets (the box of one collapsed).

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b", outcome="done")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 1}, None),), {}, {})
    >>> element_ids(flat).transitions
    {'n/go': 't0'}
    """
    flat = as_flat(net_or_flat)
    return ElementIds(
        places={name: f"p{i}" for i, name in enumerate(flat.places)},
        transitions={t.path: f"t{i}" for i, t in enumerate(flat.transitions)},
        data={name: f"d{i}" for i, name in enumerate(flat.data)},
        subnets={"/".join(c): f"s{i}" for i, c in enumerate(_clusters(flat))},
    )


def _esc(text: Any) -> str:
    """``text`` for a DOT string, a backslash kept as one (else a final one eats the quote)."""
    return str(text).replace("\\", "\\\\")


def _label(lines: Iterable[Any]) -> str:
    """One DOT label from plain text lines (each escaped, joined by DOT's centred ``\\n``)."""
    return graphviz.nohtml("\\n".join(_esc(line) for line in lines))


def _dots(n: int) -> str:
    return "" if n <= 0 else _TOKEN * n if n <= 4 else f"{n}{_TOKEN}"


def _tail(name: str) -> str:
    return name.rsplit("/", 1)[-1]


def _cluster_of(name: str) -> tuple[str, ...]:
    return tuple(name.split("/")[:-1])


def _fmt(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, (int, float)) else str(value)


def _node(g: graphviz.Digraph, node_id: str, css: str, lines: Iterable[Any], tooltip: str,
          **attrs: str) -> None:
    """A node with its label, tooltip, SVG ``id`` and ``class`` (SPEC section 13)."""
    g.node(node_id, label=_label(lines), tooltip=_label([tooltip]), id=node_id,
           **{"class": css}, **attrs)


@dataclass
class _Picture:
    """Builds one Digraph from a flat net and, for a trace, ``order`` (each transition's steps)."""

    flat: FlatNet
    order: Mapping[str, list[int]] | None = None
    marking: Mapping[str, int] | None = None
    values: Mapping[str, Any] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)
    show_reads: bool = False
    collapsed: Sequence[tuple[str, ...]] = ()  # outermost first: one inside another is hidden
    legend: bool = True

    def __post_init__(self) -> None:
        self.marking = self.flat.initial_marking if self.marking is None else self.marking
        self.params = {**self.flat.params, **self.params}
        self.ids = element_ids(self.flat)

    def _end(self, kind: str, name: str) -> str:
        """The id an arc to ``name`` goes to: its own, or that of a collapsed sub-net hiding it."""
        cluster = _cluster_of(local_name(self.flat, name) if kind == "t" else name)
        hidden = next((c for c in self.collapsed if cluster[:len(c)] == c), None)
        if hidden is not None:
            return self.ids.subnets["/".join(hidden)]
        return {"p": self.ids.places, "t": self.ids.transitions, "d": self.ids.data}[kind][name]

    def build(self) -> graphviz.Digraph:
        flat = self.flat
        title = flat.name if self.order is None else f"{flat.name}: firing trace"
        g = graphviz.Digraph(name=_esc(flat.name))
        g.attr(rankdir="LR", fontname=_FONT, fontsize="12", label=_label([title]), labelloc="t",
               nodesep="0.25", ranksep="0.45", newrank="true")
        g.attr("node", fontname=_FONT, fontsize="10")
        g.attr("edge", fontname=_FONT, fontsize="9", arrowsize="0.7")
        tree: dict[tuple[str, ...], list[tuple[str, Any]]] = {c: [] for c in _clusters(flat)}
        members = [*(("p", n, n) for n in flat.places), *(("d", n, n) for n in flat.data),
                   *(("t", t, local_name(flat, t.path)) for t in flat.transitions)]
        for kind, item, local in members:
            tree.setdefault(_cluster_of(local), []).append((kind, item))
        self._emit_cluster(g, (), tree)
        self._emit_arcs(g)
        if self.params:
            lines = ["params"] + [f"{k} = {_fmt(v)}" for k, v in sorted(self.params.items())]
            _node(g, "params", "params", lines, "the params this picture is drawn with",
                  shape="note", style="filled", fillcolor="#e6f4ea", color="#6a9a70",
                  fontsize="9")
        if self.legend:
            self._legend(g)
        return g

    # -- nodes

    def _emit_cluster(self, g: graphviz.Digraph, prefix: tuple[str, ...], tree) -> None:
        members = tree.get(prefix, [])
        for kind, item in members:
            if kind == "p":
                self._place(g, item)
            elif kind == "t":
                self._transition(g, item)
        data = [name for kind, name in members if kind == "d"]
        if data:
            with g.subgraph(name="cluster_" + _esc("__".join((*prefix, "data")))) as sub:
                sub.attr(label="data (read by guards)", style="dashed", color=_DATA_LINE,
                         fontname=_FONT, fontsize="10", fillcolor="none")
                for name in data:
                    self._data(sub, name)
        children = sorted({k[: len(prefix) + 1] for k in tree
                           if len(k) > len(prefix) and k[: len(prefix)] == prefix})
        for child in children:
            if child in self.collapsed:
                self._collapsed(g, child, tree)
                continue
            with g.subgraph(name="cluster_" + _esc("__".join(child))) as sub:
                sub.attr(label=_label(["/".join(child)]), style="rounded,filled",
                         fillcolor=_SUBNET_FILL, color=_SUBNET_LINE, fontname=_FONT,
                         fontsize="11")
                self._emit_cluster(sub, child, tree)

    def _collapsed(self, g: graphviz.Digraph, prefix: tuple[str, ...], tree) -> None:
        """One box for a whole sub-net (grey in a trace: nothing in it fired)."""
        inside = [(kind, item) for c, members in tree.items() if c[: len(prefix)] == prefix
                  for kind, item in members]
        n_transitions = sum(1 for kind, _ in inside if kind == "t")
        tokens = sum(self.marking.get(item, 0) for kind, item in inside if kind == "p")
        path = "/".join(prefix)
        why = "sub-net, nothing fired" if self.order is not None else "sub-net"
        lines = [path, f"({why}: {n_transitions} transition{'s' if n_transitions != 1 else ''})"]
        if tokens:
            lines.append(_dots(tokens))
        look = _GREYED if self.order is not None else {
            "fillcolor": _SUBNET_FILL, "color": _SUBNET_LINE, "fontcolor": "black"}
        _node(g, self.ids.subnets[path], "subnet", lines, f"{path} (collapsed)", shape="box3d",
              style="filled", **look)

    def _place(self, g: graphviz.Digraph, name: str) -> None:
        place = self.flat.places[name]
        tokens = self.marking.get(name, 0)
        lines = [_tail(name)]
        if place.outcome is not None and place.outcome != lines[0]:
            lines.append(f"\u2192 {place.outcome}")
        if tokens:
            lines.append(_dots(tokens))
        look = {"color": _FIRED, "penwidth": "2"} if tokens and self.order is not None else {}
        _node(g, self.ids.places[name], "place", lines, name, width="0.5", margin="0.02",
              shape="doublecircle" if place.outcome is not None else "circle", **look)

    def _transition(self, g: graphviz.Digraph, t: FlatTransition) -> None:
        lines = [_tail(t.path)]
        guard = guard_text(t)
        if guard:
            lines += textwrap.wrap(f"[{guard}]", _WRAP)
        extras = [f"prio {t.priority}"] if t.priority else []
        if t.stage:
            extras.append(f"stage {t.stage}")
        if extras:
            lines.append(", ".join(extras))
        look = {"fillcolor": _TRANSITION_FILL, "color": "#4a5a78"}
        if self.order is not None:
            steps = self.order.get(t.path)
            if steps:
                lines[0] = f"{', '.join(map(str, steps))}. {lines[0]}"
                look = {"fillcolor": _FIRED_FILL, "color": _FIRED, "penwidth": "2.5"}
            else:
                look = _GREYED
        _node(g, self.ids.transitions[t.path], "transition", lines, t.path, shape="box",
              style="filled", height="0.3", margin="0.08,0.04", **look)

    def _data(self, g: graphviz.Digraph, name: str) -> None:
        data = self.flat.data[name]
        shown = data.read or _tail(name)
        lines = [shown] if _tail(name) == shown else [_tail(name), shown]
        if data.key in self.values:
            lines.append(f"= {_fmt(self.values[data.key])}")
        _node(g, self.ids.data[name], "data", lines, data.key, shape="note", style="filled",
              fillcolor=_DATA_FILL, color=_DATA_LINE, fontsize="9")

    def _legend(self, g: graphviz.Digraph) -> None:
        """A small key to the picture (an HTML-like table: its cells take the colours)."""
        rows = [("white", "\u25cb control place, \u25ce outcome place, \u25cf token"),
                (_TRANSITION_FILL, "transition [guard as written]")]
        if self.order is not None:
            rows += [(_FIRED_FILL, "fired (numbered in firing order)"),
                     (_GREY_FILL, "did not fire")]
        rows += [(_DATA_FILL, "data place: the value read" if self.order is not None
                  else "data place (read by guards)"),
                 (_SUBNET_FILL, "sub-net" + (" (a 3-D box: collapsed)" if self.collapsed else ""))]
        if not self.show_reads and self.flat.data:
            rows.append(("white", "read arcs hidden"))
        cells = "".join(
            f'<TR><TD BGCOLOR="{colour}" ALIGN="LEFT">{html.escape(text)}</TD></TR>'
            for colour, text in rows)
        table = (f'<<TABLE BORDER="0" CELLBORDER="1" CELLSPACING="0" CELLPADDING="3">'
                 f'<TR><TD><B>legend</B></TD></TR>{cells}</TABLE>>')
        g.node("legend", label=table, shape="plaintext", fontsize="9", id="legend",
               **{"class": "legend"})

    # -- arcs

    def _emit_arcs(self, g: graphviz.Digraph) -> None:
        drawn: set[tuple[str, str]] = set()
        for t in self.flat.transitions:
            fired = self.order is not None and bool(self.order.get(t.path))
            greyed = self.order is not None and not fired
            style = ({"color": _FIRED, "penwidth": "2"} if fired
                     else ({"color": _GREY} if greyed else {}))
            tid = self._end("t", t.path)
            own = tid == self.ids.transitions[t.path]
            css = {"class": f"arc arc-{tid}"}
            ends = [(self._end("p", p), tid, w) for p, w in t.inputs.items()]
            for tail, head, weight in ends + [(tid, self._end("p", p), w)
                                              for p, w in t.outputs.items()]:
                if tail == head or (not own and (tail, head) in drawn):
                    continue  # both ends in one collapsed sub-net, or that sub-net's arc drawn
                drawn.add((tail, head))
                label = {"label": str(weight)} if weight > 1 and own else {}
                g.edge(tail, head, **label, **style, **css)
            if self.show_reads and not greyed and own:
                color = _FIRED if fired else "#c8b870"
                for data in dict.fromkeys(v for v in t.names.values() if v in self.flat.data):
                    source = self._end("d", data)
                    if source != self.ids.data[data]:
                        continue  # the data place is inside a collapsed sub-net
                    g.edge(source, tid, style="dashed", color=color, arrowhead="vee",
                           arrowsize="0.5", constraint="false", **{"class": "read"})


def render_net(net_or_flat: Net | FlatNet, *, show_reads: bool = False,
               collapse: bool | Iterable[str] = False, legend: bool = True,
               params: Mapping[str, Any] | None = None) -> graphviz.Digraph:
    """A Graphviz picture of the net (flattened) with the params' values (``params``
    overrides the defaults); ``show_reads`` draws the dashed read arcs, ``collapse`` draws
    sub-nets as one box each (``True``: every one; or their paths, e.g. ``["sub_p3"]``).

    Examples
    --------
    >>> from petri.model import FlatNet, FlatTransition, Place
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b", outcome="done")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 2}, None),), {"k": 0.5}, {})
    >>> dot = render_net(flat).source
    >>> "doublecircle" in dot and "rankdir=LR" in dot and "k = 0.5" in dot
    True
    """
    flat = as_flat(net_or_flat)
    known = {"/".join(c): c for c in _clusters(flat)}
    names = list(known) if collapse is True else [] if collapse is False else list(collapse)
    unknown = [c for c in names if c not in known]
    if unknown:
        raise RenderError(f"cannot collapse {', '.join(map(repr, unknown))}: no such "
                          f"sub-net in {flat.name!r}; sub-nets: {', '.join(known) or 'none'}")
    chosen = sorted({known[c] for c in names}, key=len)
    return _Picture(flat, show_reads=show_reads, collapsed=chosen, legend=legend,
                    params=params or {}).build()


def render_trace(
    net_or_flat: Net | FlatNet,
    result_or_trace: Any,
    *,
    values: Mapping[str, Any] | None = None,
    show_reads: bool = False,
    collapse_unfired: bool = True,
    legend: bool = True,
) -> graphviz.Digraph:
    """A picture of a run (a ``RunResult`` or a ``Trace``) over the net: fired transitions
    numbered in firing order, the others grey, every sub-net in which nothing fired one box
    (unless ``collapse_unfired`` is false), the params the run used; ``values`` (input key ->
    value) adds to the values shown, ``show_reads`` draws the fired transitions' read arcs.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> from petri.model import FlatNet, FlatTransition, Place, Marking
    >>> flat = FlatNet("n", {"a": Place("a", 1), "b": Place("b", outcome="done")},
    ...                (FlatTransition("n/go", {"a": 1}, {"b": 1}, None),), {}, {})
    >>> run = SimpleNamespace(outcome="done", fired=("n/go",), marking=Marking({"b": 1}), trace=None)
    >>> "1. go" in render_trace(flat, run).source
    True
    """
    from petri.trace import Trace

    flat = as_flat(net_or_flat)
    run = result_or_trace
    trace = run if isinstance(run, Trace) else getattr(run, "trace", None)
    order: dict[str, list[int]] = {t.path: [] for t in flat.transitions}
    for step, path in enumerate(run.fired, start=1):
        order.setdefault(path, []).append(step)
    entered = _prefixes(local_name(flat, p) for p in run.fired)
    collapse = [c for c in _clusters(flat) if c not in entered] if collapse_unfired else []
    shown = {**(trace.inputs if trace else {}), **(values or {})}
    return _Picture(flat, order=order, marking=run.marking, values=shown,
                    params=dict(trace.params) if trace else {}, show_reads=show_reads,
                    collapsed=collapse, legend=legend).build()


def write(graph: graphviz.Digraph, path: str | os.PathLike[str]) -> Path:
    """Write ``graph`` to ``path`` in the format of its extension: ``.dot``/``.gv`` the DOT
    source, ``.svg``/``.png``/``.pdf`` through Graphviz ``dot`` (a :class:`RenderError`
    when it is missing).

    Examples
    --------
    >>> import graphviz, tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = write(graphviz.Digraph(), pathlib.Path(tmp) / "net.dot")
    ...     out.read_text().startswith("digraph")
    True
    """
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in FORMATS:
        raise RenderError(f"cannot write {str(target)!r}: unknown picture type "
                          f"{suffix or '(none)'!r}; expected one of {', '.join(FORMATS)}")
    fmt = FORMATS[suffix]
    try:
        data = graph.source.encode("utf-8") if fmt is None else graph.pipe(format=fmt)
    except graphviz.ExecutableNotFound:
        raise RenderError(f"cannot write {str(target)!r}: {fmt.upper()} needs the Graphviz "
                          "'dot' program, which is not on PATH; install Graphviz (e.g. apt-get "
                          "install graphviz) or write .dot") from None
    except graphviz.CalledProcessError as exc:
        raise RenderError(f"Graphviz failed writing {str(target)!r}: {exc}") from None
    target.write_bytes(data)
    return target
