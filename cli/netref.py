"""NET arguments (SPEC sections 6 and 9): a shipped net's name (``decision``, ``sub_p1``, ...),
a path to a YAML file, or a ``.pnml`` file (:func:`petri.pnml.read_pnml`), loaded with the
application's binder (:class:`cli.pipeline.binder.MassBinder`).
``check``, ``render`` and ``export`` also take ``-``: a net read from stdin (SPEC section 7),
bounded like a file, shown as ``<stdin>``, its sub-nets found from the current folder.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import nets
from cli.errors import CliError

__all__ = ["STDIN", "STDIN_NAME", "resolve", "load_net", "is_pnml", "read_stdin_net", "add_net_argument",
           "add_net_run_arguments"]

STDIN = "-"
"""The NET that means: read the YAML from stdin."""
STDIN_NAME = "<stdin>"
"""The file name shown in messages about a net read from stdin."""


def resolve(ref: str) -> Path:
    """The YAML file NET names: an existing path, else a shipped net's name.

    >>> resolve("decision").name
    'decision.yaml'
    """
    text = str(ref)
    if text == STDIN:
        raise CliError("net '-': a net from stdin is taken by check, render and export only; "
                       "expected a YAML file or a shipped net's name here")
    candidate = Path(text)
    looks_like_path = candidate.suffix.lower() in (".yaml", ".yml", ".pnml") or "/" in text or "\\" in text
    if candidate.is_file():
        return candidate
    if looks_like_path:
        if candidate.exists():
            raise CliError(f"net {text}: not a file (expected a YAML net or a .pnml file)")
        raise CliError(f"net {text}: no such file")
    try:
        return nets.path(text)
    except KeyError:
        raise CliError(f"net {text!r}: neither a file nor a shipped net; "
                       f"shipped nets: {', '.join(nets.names())}") from None


def load_net(ref: str, frame: Any = None) -> Any:
    """Load NET (a name, a path, or ``-`` for stdin) with the app binder of ``frame`` (a frame
    file; default the ``frame.yaml`` beside the net, else the shipped frame); a bad net raises
    the loader's one-line error (``petri.LoadError``, file:line:column), which ``dsmt-grasp``
    turns into exit status 2."""
    import petri

    binder = binder_for(None if str(ref) == STDIN else resolve(ref), frame)
    if str(ref) == STDIN:
        return petri.load(read_stdin_net(), binder=binder, filename=STDIN_NAME)
    path = resolve(ref)
    if is_pnml(path):
        from petri.pnml import read_pnml

        return read_pnml(path, binder=binder)
    return petri.load(path, binder=binder)


def binder_for(net_path: Any, frame: Any = None) -> Any:
    """The mass binder of ``frame`` (a frame file), else of the frame beside ``net_path``,
    else of the shipped frame (SPEC section 10)."""
    from cli.pipeline.binder import MassBinder
    from cli.pipeline.frame import load

    if frame is not None:
        return MassBinder(load(frame).frame)
    binder = MassBinder()
    return binder.for_net(str(net_path)) if net_path is not None else binder


def is_pnml(path: Path) -> bool:
    """Whether NET names a PNML file (by its ``.pnml`` suffix), read by
    :func:`petri.pnml.read_pnml` instead of the YAML loader."""
    return path.suffix.lower() == ".pnml"


def read_stdin_net() -> str:
    """The YAML text on stdin, read as :func:`petri.yamlio.read_yaml_file` reads a file: at
    most ``max_bytes + 1`` bytes (the default :class:`petri.Limits`), UTF-8, BOM dropped."""
    from petri.yamlio import DEFAULT_LIMITS

    limit = DEFAULT_LIMITS.max_bytes
    raw = sys.stdin.buffer.read(limit + 1)
    if len(raw) > limit:
        raise CliError(f"{STDIN_NAME}:1:1: net too large: more than {limit} bytes, expected "
                       "at most that (raise petri.Limits.max_bytes to accept it)")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise CliError(f"{STDIN_NAME}:{line}: not UTF-8 text (byte {exc.start}): "
                       "expected a UTF-8 YAML net") from None
    return text if "\n" in text else text + "\n"  # one line of YAML is still text, not a path


def add_net_argument(parser: Any) -> None:
    """The positional NET of ``check``, ``render`` and ``export``."""
    parser.add_argument("net", metavar="NET",
                        help="a shipped net's name (decision, sub_p1, ...), a YAML file, a .pnml file, or '-' (stdin)")


def add_net_run_arguments(parser: Any, value_help: str) -> None:
    """NET plus the inputs of one run of any net (``run``, ``statespace``): ``--frame`` for
    the masses a net reads, ``--value`` for data places, ``--param`` and ``--params`` for the
    net's params."""
    from cli.pipeline.params import add_frame_argument

    add_net_argument(parser)
    add_frame_argument(parser)
    parser.add_argument("--value", metavar="NAME=VALUE", action="append", default=[],
                        help=value_help)
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[],
                        help="override a param of the net; repeatable")
    parser.add_argument("--params", metavar="FILE", action="append", default=[],
                        help="a YAML file NAME: VALUE with several params (--param wins)")
