"""Writing net and trace pictures atomically (SPEC section 6), falling back to DOT source
where Graphviz's ``dot`` program is missing.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

from cli.atomic import atomic_write_bytes, atomic_write_text
from cli.errors import CliError

__all__ = ["write_picture", "write_trace_picture", "have_dot", "add_trace_picture_arguments",
           "trace_picture_options"]


def add_trace_picture_arguments(parser: Any, what: str = "the trace picture") -> None:
    """The flags of a trace picture (``decide --trace``, ``simulate``'s ``trace.svg``): read
    arcs and unfired sub-nets, both left out by default (issue 13: pictures for a person)."""
    parser.add_argument("--read-arcs", action="store_true",
                        help=f"{what}: draw the dashed read arcs of the fired transitions")
    parser.add_argument("--all-subnets", action="store_true",
                        help=f"{what}: draw the sub-nets in which nothing fired in full "
                             "(by default each is one grey box)")


def trace_picture_options(args: Any) -> dict[str, bool]:
    """The keyword arguments of :func:`petri.render.render_trace` the flags ask for."""
    return {"show_reads": bool(getattr(args, "read_arcs", False)),
            "collapse_unfired": not getattr(args, "all_subnets", False)}


def have_dot() -> bool:
    """Whether Graphviz's ``dot`` program is on PATH."""
    return shutil.which("dot") is not None


def write_picture(graph: Any, path: str | os.PathLike[str], flag: str | None = None) -> Path:
    """Write a ``graphviz.Digraph`` to ``path`` atomically (format from the extension, as
    :func:`petri.render.write`: ``.svg``, ``.png``, ``.pdf``, ``.dot``, ``.gv``).

    The extension and, for a picture format, Graphviz's ``dot`` are checked before anything
    is written; every error is a :class:`cli.errors.CliError` (exit status 2) naming ``flag``
    and ``path``, never the temporary file.
    """
    import graphviz
    from petri.render import FORMATS

    target = Path(path)
    where = f"{flag} {target}" if flag else str(target)
    suffix = target.suffix.lower()
    if suffix not in FORMATS:
        raise CliError(f"{where}: unknown picture type {suffix or '(none)'!r}; "
                       f"expected one of {', '.join(FORMATS)}")
    fmt = FORMATS[suffix]
    missing = (f"{where}: {str(fmt).upper()} needs the Graphviz 'dot' program, which is not on "
               "PATH; install Graphviz (e.g. apt-get install graphviz) or write .dot")
    if fmt is not None and not have_dot():
        raise CliError(missing)
    try:
        if fmt is None:
            atomic_write_text(target, graph.source)
            return target
        try:
            data = graph.pipe(format=fmt)
        except graphviz.ExecutableNotFound:
            raise CliError(missing) from None
        except graphviz.CalledProcessError as exc:
            raise CliError(f"{where}: Graphviz failed: {' '.join(str(exc).split())}") from None
        atomic_write_bytes(target, data)
    except OSError as exc:
        raise CliError(f"{where}: cannot write: {exc.strerror or exc}") from None
    return target


def write_trace_picture(net: Any, trace: Any, folder: str | os.PathLike[str], stem: str = "trace",
                        *, render: bool = True, **options: Any) -> tuple[Path, str]:
    """Draw ``trace`` (a run result or ``petri`` Trace) over ``net`` as ``folder/stem.svg``, or
    as ``stem.dot`` when ``dot`` is missing or ``render`` is false.

    Returns the path written and a one-line note for the report ("" when the SVG was made).
    """
    from petri.render import render_trace

    graph = render_trace(net, trace, **options)   # options: trace_picture_options
    folder = Path(folder)
    if render and have_dot():
        return write_picture(graph, folder / f"{stem}.svg"), ""
    path = write_picture(graph, folder / f"{stem}.dot")
    why = "Graphviz 'dot' is not installed" if render else "rendering was not asked for"
    return path, (f"{why}: wrote the DOT source {path.name} instead of {stem}.svg "
                  f"(render it with `dot -Tsvg {path.name} -o {stem}.svg`).")
