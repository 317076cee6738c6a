"""``viewer.html``: one self-contained page to step through a run frame by frame (SPEC section 13).

The page holds, inline and with no network access: the timeline (the fused masses the net
reads, the held decision and the deciding stage, with a cursor), the net drawn by Graphviz as
SVG (every ordinary transition's ``<g>`` carries ``data-path``; those fired in the current
frame get the class ``fired``, their arcs ``arc-fired``; each data place shows the current
frame's mass), the params' values, and a list of what could not be shown. The frames come as
result rows, the objects ``decide --input`` writes as JSON Lines (SPEC section 7 keys plus
``line`` and ``t``; a bad row ``{"line", "error"}``, a reset ``{"line", "reset"}``), so
``simulate`` and ``decide --input ... --viewer`` build the page the same way.

DOM contract (checked in a real browser by ``tests/report/test_viewer_browser.py``):
``<input type="range" id="frame">`` (0-based frame index, on ``input``/``change`` and the
arrow keys), ``[data-path]`` once per ordinary transition, class ``fired`` on exactly the
current frame's fired ones, ``#decision`` the decision's shape name (``undecided`` before
the first), ``#t`` the time with two decimals.

>>> import nets, petri
>>> v = Viewer(petri.load(nets.path("decision")), reads=[("m(Sp)", "Sp")], shape_names={"Sp": "sphere"})
>>> v.add({"t": 0.0, "outcome": "Sp", "decision": "Sp", "step": "D",
...        "fired": ["decision/gate_pass"], "fused": {"Sp": 1.0}})
>>> v.add({"line": 3, "error": "line 3: column obs1.Sp: expected a number"})
>>> len(v), v.problems()[0]
(2, '1 row could not be decided (shown as gaps): line 3: column obs1.Sp: expected a number')
"""
from __future__ import annotations

import html
import json
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["Viewer", "MAX_FRAMES", "viewer_for_pipeline", "simulation_rows", "write_viewer"]

#: Frames kept in one page (about 100 bytes each); later ones are counted and reported.
MAX_FRAMES = 50_000
_BAD_SHOWN = 5    # bad rows whose messages the page quotes

_PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
            "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#843c39",
            "#7b4173", "#3182bd", "#e6550d", "#31a354")
_UNDECIDED = "#d9d9d9"


class Viewer:
    """Collects result rows and writes the page.

    Parameters
    ----------
    net : petri Net or FlatNet, or None
        The net to draw (``None``: the page says there is no picture).
    reads : sequence of (input key, element)
        Which fused mass each of the net's data places reads (``Pipeline.mass_reads``).
    shape_names : mapping id -> name
        The frame's shape names (``Pipeline.grasps``), shown for the decision.
    params : mapping, optional
        The params the run used (shown in a table and on the picture).
    title : str
        The page's title.
    """

    def __init__(self, net: Any, reads: Sequence[tuple[str, str]],
                 shape_names: Mapping[str, str], params: Mapping[str, float] | None = None,
                 title: str = "dsmt-grasp run", settings: Mapping[str, Any] | None = None,
                 start: int = 0) -> None:
        self.net = net
        self.reads = [(str(k), str(e)) for k, e in reads]
        self.elements = list(dict.fromkeys(e for _, e in self.reads))
        self.shape_names = dict(shape_names)
        self.params = dict(params or {})
        self.title = title
        self.settings = dict(settings or {})
        self.start = start
        self.t: list[float | None] = []
        self.line: list[int | None] = []
        self.outcome: list[str] = []
        self.decision: list[str | None] = []
        self.step: list[str] = []
        self.fired: list[int] = []
        self.fired_table: dict[tuple[str, ...], int] = {}
        self.masses: dict[str, list[float | None]] = {e: [] for e in self.elements}
        self.notes: dict[int, str] = {}
        self.bad: list[str] = []          # the first messages of the rows not shown
        self.bad_rows = 0
        self.dropped = 0

    def __len__(self) -> int:
        return len(self.t)

    # -- collecting -----------------------------------------------------------------------------
    def add(self, row: Mapping[str, Any]) -> None:
        """One result row (a decided frame, a bad row or a reset), in order."""
        if len(self) >= MAX_FRAMES:
            self.dropped += 1
            return
        previous = self.decision[-1] if self.decision else None
        try:
            frame = self._frame(row, previous)
        except (TypeError, ValueError, AttributeError, KeyError) as exc:
            where = f"line {row.get('line')}" if isinstance(row, Mapping) and row.get("line") \
                else f"frame {len(self)}"
            message = f"{where}: could not be shown ({exc})"
            self._bad(message)
            frame = self._gap(row, previous, message)
        t, line, outcome, decision, step, fired, masses, note = frame
        index = len(self)
        self.t.append(t)
        self.line.append(line)
        self.outcome.append(outcome)
        self.decision.append(decision)
        self.step.append(step)
        self.fired.append(self.fired_table.setdefault(fired, len(self.fired_table)))
        for e in self.elements:
            self.masses[e].append(masses.get(e))
        if note:
            self.notes[index] = note

    def collect(self, rows: Iterable[Mapping[str, Any]]) -> Iterator[Mapping[str, Any]]:
        """``rows`` unchanged, each one added on its way through (for a writer loop)."""
        for row in rows:
            self.add(row)
            yield row

    def _frame(self, row: Mapping[str, Any], previous: str | None) -> tuple:
        if not isinstance(row, Mapping):
            raise TypeError(f"expected a result object, got {type(row).__name__}")
        line = _int_or_none(row.get("line"))
        if "error" in row:
            message = str(row["error"])
            self._bad(message if line is None or message.startswith(f"line {line}")
                      else f"line {line}: {message}")
            return self._gap(row, previous, f"not decided: {message}")
        if row.get("reset"):
            return (_float_or_none(row.get("t")), line, "", None, "", (), {},
                    "reset: a new object, back to undecided")
        decision = row.get("decision")
        if decision is not None and not isinstance(decision, str):
            raise TypeError(f"decision {decision!r} is not a shape id")
        fused = row.get("fused") or {}
        if not isinstance(fused, Mapping):
            raise TypeError("fused is not a mapping of element -> mass")
        masses = {e: _float_or_none(fused.get(e, 0.0)) for e in self.elements}
        fired = tuple(str(p) for p in (row.get("fired") or ()))
        return (_float_or_none(row.get("t")), line, str(row.get("outcome") or ""), decision,
                str(row.get("step") or ""), fired, masses, "")

    def _gap(self, row: Any, previous: str | None, note: str) -> tuple:
        """A frame that was not decided: the state is unchanged, nothing fired, no masses."""
        line = _int_or_none(row.get("line")) if isinstance(row, Mapping) else None
        try:
            t = _float_or_none(row.get("t")) if isinstance(row, Mapping) else None
        except (TypeError, ValueError):
            t = None
        return (t, line, "", previous, "", (), {}, note)

    def _bad(self, message: str) -> None:
        """Count a row that was not shown; its message is kept for the first few."""
        self.bad_rows += 1
        if len(self.bad) < _BAD_SHOWN:
            self.bad.append(message)

    # -- what the page says it could not show -------------------------------------------------
    def _paths_in_picture(self) -> set[str]:
        if self.net is None:
            return set()
        from petri._common import as_flat

        return {t.path for t in as_flat(self.net).transitions}

    def problems(self, svg_note: str = "") -> list[str]:
        """One line per thing the page cannot show (bad rows, unknown paths, cut frames)."""
        out = []
        if self.bad_rows:
            n = self.bad_rows
            shown = "; ".join(self.bad) + (f"; ... and {n - len(self.bad)} more"
                                           if n > len(self.bad) else "")
            out.append(f"{n} row{'s' if n != 1 else ''} could not be decided (shown as gaps): "
                       f"{shown}")
        if self.dropped:
            out.append(f"the page holds the first {MAX_FRAMES} frames; {self.dropped} later "
                       f"frame(s) are not in it")
        if svg_note:
            out.append(svg_note)
        elif self.net is not None:
            known = self._paths_in_picture()
            unknown = sorted({p for fired in self.fired_table for p in fired} - known)
            if unknown:
                out.append(f"{len(unknown)} fired path(s) are not transitions of the drawn net "
                           f"{_net_name(self.net)!r} (listed under 'fired', not highlighted): "
                           + ", ".join(unknown[:8]) + (" ..." if len(unknown) > 8 else ""))
        if not len(self):
            out.append("no frames: nothing to step through")
        return out

    # -- the page -------------------------------------------------------------------------------
    def html(self) -> str:
        """The page's text."""
        svg, svg_note = net_svg(self.net, self.params, self.reads)
        data = {
            "title": self.title,
            "t": self.t,
            "line": self.line,
            "outcome": self.outcome,
            "decision": self.decision,
            "step": self.step,
            "fired": self.fired,
            "fired_table": [list(k) for k in self.fired_table],
            "elements": self.elements,
            "masses": {e: [_round(v) for v in vs] for e, vs in self.masses.items()},
            "reads": self.reads,
            "shape_names": self.shape_names,
            "notes": {str(k): v for k, v in self.notes.items()},
            "start": min(max(self.start, 0), max(len(self) - 1, 0)),
            "axis": [_LEFT, _RIGHT, _W],
        }
        problems = self.problems(svg_note)
        page = _template()
        fill = {
            "TITLE": html.escape(self.title),
            "DATA": _script_json(data),
            "NET_SVG": svg or f'<p class="missing">{html.escape(svg_note)}</p>',
            "TIMELINE_SVG": timeline_svg(self),
            "LEGEND": self._legend_html(),
            "PARAMS": self._params_html(),
            "SETTINGS": html.escape(", ".join(f"{k} {v}" for k, v in self.settings.items())),
            "PROBLEMS": "".join(f"<li>{html.escape(p)}</li>" for p in problems),
            "PROBLEMS_CLASS": "problems" if problems else "problems none",
            "MAX": str(max(len(self) - 1, 0)),
            "START": str(data["start"]),
        }
        return re.sub(r"\{\{([A-Z_]+)\}\}", lambda m: fill[m.group(1)], page)

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write the page atomically; returns its path."""
        from cli.atomic import atomic_write_text

        atomic_write_text(path, self.html())
        return Path(path)

    def _legend_html(self) -> str:
        items = [f'<li data-series="{i}"><span class="sw" style="background:{_colour(i)}">'
                 f'</span>m({html.escape(e)})</li>' for i, e in enumerate(self.elements)]
        for band, values in band_colours(self).items():
            used = set(self.decision if band == "decision" else self.step)
            items += [f'<li class="band"><span class="sw box" style="background:{colour}"></span>'
                      f'{band}: {html.escape(text)}</li>'
                      for value, (text, colour) in values.items() if value in used]
        return "".join(items)

    def _params_html(self) -> str:
        if not self.params:
            return "<tr><td colspan=2>none</td></tr>"
        return "".join(f"<tr><td>{html.escape(k)}</td><td>{v:g}</td></tr>"
                       for k, v in sorted(self.params.items()))


def _net_name(net: Any) -> str:
    return str(getattr(net, "name", "net"))


def _int_or_none(value: Any) -> int | None:
    return value if isinstance(value, int) and not isinstance(value, bool) else None


def _float_or_none(value: Any) -> float | None:
    if value is None or value == "":
        return None
    if isinstance(value, bool):
        raise TypeError(f"{value!r} is not a number")
    x = float(value)
    return x if math.isfinite(x) else None


def _round(value: float | None) -> float | None:
    return None if value is None else round(value, 6)


def _colour(i: int) -> str:
    return _PALETTE[i % len(_PALETTE)]


def _script_json(data: Any) -> str:
    """JSON safe inside ``<script>``: no ``</``, no ``<!--``."""
    text = json.dumps(data, ensure_ascii=False, allow_nan=False, separators=(",", ":"))
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def _template() -> str:
    return resources.files("cli.report").joinpath("viewer.html").read_text(encoding="utf-8")


# -- the net ----------------------------------------------------------------------------------
def net_svg(net: Any, params: Mapping[str, float],
            reads: Sequence[tuple[str, str]] = ()) -> tuple[str, str]:
    """The net as inline SVG for the page, and "" (or, with no SVG, a note why).

    Every sub-net is drawn open (the viewer highlights any transition), read arcs are left
    out, each data place shows a placeholder value the page replaces per frame; every
    transition node gets ``data-path``, every data place ``data-key``.
    """
    if net is None:
        return "", "no net was given: the picture of the net is missing"
    import graphviz

    from petri._common import as_flat
    from petri.render import element_ids, render_trace
    from petri.trace import Trace

    try:
        flat = as_flat(net)
        empty = Trace(flat.name, (), params=params)   # no marking: the page shows the path
        placeholder = {d.key: "0.0000" for d in flat.data.values()}
        graph = render_trace(flat, empty, values=placeholder, collapse_unfired=False, legend=False)
        graph.attr(label="")
        svg = graph.pipe(format="svg").decode("utf-8")
    except graphviz.ExecutableNotFound:
        return "", ("the picture of the net needs Graphviz's 'dot' program, which is not on "
                    "PATH (apt-get install graphviz); the timeline still works")
    except Exception as exc:  # a net the renderer cannot draw: say so, keep the page
        return "", f"the net could not be drawn: {' '.join(str(exc).split())}"
    ids = element_ids(flat)
    by_id = {v: ("data-path", k) for k, v in ids.transitions.items()}
    by_id.update({v: ("data-key", flat.data[k].key) for k, v in ids.data.items()})

    def annotate(m: re.Match[str]) -> str:
        attr = by_id.get(m.group(1))
        if attr is None:
            return m.group(0)
        return f'{m.group(0)} {attr[0]}="{html.escape(attr[1], quote=True)}"'

    svg = svg[svg.find("<svg"):]
    svg = re.sub(r'<g id="([a-z]\d+)" class="node (?:transition|data)"', annotate, svg)
    svg = re.sub(r"<!--.*?-->", "", svg, flags=re.S)
    return svg, ""


# -- the timeline -----------------------------------------------------------------------------
_W, _LEFT, _RIGHT, _TOP, _PLOT_H, _BAND_H = 960, 46, 12, 8, 190, 16


def _x(i: int, n: int) -> float:
    return _LEFT + (i / (n - 1) if n > 1 else 0.5) * (_W - _LEFT - _RIGHT)


def _runs(values: Sequence[Any]) -> Iterator[tuple[int, int, Any]]:
    start = 0
    for i in range(1, len(values) + 1):
        if i == len(values) or values[i] != values[start]:
            yield start, i - 1, values[start]
            start = i


def timeline_svg(viewer: Viewer) -> str:
    """The timeline as SVG: masses (one polyline per element the net reads; gaps where a
    frame has none), then a band for the held decision and one for the deciding stage, and a
    cursor line (``id="cursor"``) the page moves."""
    n = len(viewer)
    bands_top = _TOP + _PLOT_H + 10
    height = bands_top + 2 * (_BAND_H + 4) + 22
    out = [f'<svg id="timeline" xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {_W} {height}" '
           f'width="{_W}" height="{height}">']
    y = lambda v: _TOP + (1 - v) * _PLOT_H  # noqa: E731 - masses are in [0, 1]
    out.append(f'<rect x="{_LEFT}" y="{_TOP}" width="{_W - _LEFT - _RIGHT}" height="{_PLOT_H}" '
               f'class="plot"/>')
    for v in (0, 0.25, 0.5, 0.75, 1):
        out.append(f'<line x1="{_LEFT}" x2="{_W - _RIGHT}" y1="{y(v):.1f}" y2="{y(v):.1f}" '
                   f'class="grid"/><text x="{_LEFT - 4}" y="{y(v) + 3:.1f}" class="tick" '
                   f'text-anchor="end">{v:g}</text>')
    for k, element in enumerate(viewer.elements):
        segments, current = [], []
        for i, value in enumerate(viewer.masses[element]):
            if value is None:
                if current:
                    segments.append(current)
                current = []
            else:
                current.append(f"{_x(i, n):.1f},{y(min(max(value, 0.0), 1.0)):.1f}")
        if current:
            segments.append(current)
        path = " ".join("M" + " L".join(seg) for seg in segments)
        out.append(f'<path d="{path}" class="series" data-series="{k}" stroke="{_colour(k)}">'
                   f'<title>m({html.escape(element)})</title></path>')
    colours = band_colours(viewer)
    labels = [("decision", viewer.decision), ("stage", viewer.step)]
    for row, (name, values) in enumerate(labels):
        top = bands_top + row * (_BAND_H + 4)
        out.append(f'<text x="{_LEFT - 4}" y="{top + 12}" class="tick" text-anchor="end">'
                   f'{name}</text>')
        for a, b, value in _runs(values):
            text, colour = colours[name][value]
            x0 = _x(a, n) - (0 if n < 2 else (_W - _LEFT - _RIGHT) / (2 * (n - 1)))
            x1 = _x(b, n) + (0 if n < 2 else (_W - _LEFT - _RIGHT) / (2 * (n - 1)))
            out.append(f'<rect x="{max(x0, _LEFT):.1f}" y="{top}" '
                       f'width="{max(min(x1, _W - _RIGHT) - max(x0, _LEFT), 0.5):.1f}" '
                       f'height="{_BAND_H}" fill="{colour}"><title>{html.escape(text)}</title>'
                       f'</rect>')
    ticks = top + _BAND_H + 14
    for i in _tick_frames(viewer.t):
        out.append(f'<text x="{_x(i, n):.1f}" y="{ticks}" class="tick" text-anchor="middle">'
                   f'{viewer.t[i]:g}</text>')
    out.append(f'<line id="cursor" x1="{_x(0, n):.1f}" x2="{_x(0, n):.1f}" y1="{_TOP}" '
               f'y2="{top + _BAND_H}"/>')
    out.append("</svg>")
    return "".join(out)


def band_colours(viewer: Viewer) -> dict[str, dict[Any, tuple[str, str]]]:
    """Text and colour of each value of the decision band (shapes in the frame's order, then
    any other id; ``None`` undecided) and of the stage band (stages as they first appear)."""
    shapes = list(viewer.shape_names)
    shapes += sorted({d for d in viewer.decision if d is not None and d not in shapes})
    decision: dict[Any, tuple[str, str]] = {None: ("undecided", _UNDECIDED)}
    decision.update({d: (viewer.shape_names.get(d, d), _colour(i)) for i, d in enumerate(shapes)})
    stages = list(dict.fromkeys(s for s in viewer.step if s))
    stage: dict[Any, tuple[str, str]] = {"": ("(none)", "#ffffff")}
    stage.update({st: (st, _colour(i + len(shapes))) for i, st in enumerate(stages)})
    return {"decision": decision, "stage": stage}


def _tick_frames(t: Sequence[float | None], count: int = 10) -> list[int]:
    known = [i for i, v in enumerate(t) if v is not None]
    if not known:
        return []
    step = max(1, len(known) // count)
    return known[::step]


# -- building it from a run -------------------------------------------------------------------
def viewer_for_pipeline(pipeline: Any, title: str, settings: Mapping[str, Any] | None = None,
                        start: int = 0) -> Viewer:
    """An empty :class:`Viewer` for the frames a :class:`cli.pipeline.Pipeline` decides:
    its net, mass reads, shape names and params."""
    names = {shape: row.name for shape, row in pipeline.grasps.items()}
    return Viewer(pipeline.net, pipeline.mass_reads, names, dict(pipeline.net_params),
                  title=title, settings=settings, start=start)


def simulation_rows(result: Any) -> Iterator[dict[str, Any]]:
    """The frames of a :class:`cli.report.simulate.SimulationResult` as result rows."""
    elements = result.fused_elements
    for i in range(result.frames):
        yield {"t": float(result.t[i]), "outcome": result.outcome[i],
               "decision": result.decision[i], "step": result.step[i],
               "fired": list(result.fired[i]),
               "fused": dict(zip(elements, map(float, result.fused[i])))}


def write_viewer(pipeline: Any, rows: Iterable[Mapping[str, Any]], path: str | os.PathLike[str],
                 title: str, settings: Mapping[str, Any] | None = None, start: int = 0) -> Path:
    """Build and write the page for ``rows`` decided by ``pipeline``."""
    viewer = viewer_for_pipeline(pipeline, title, settings, start)
    for row in rows:
        viewer.add(row)
    return viewer.write(path)
