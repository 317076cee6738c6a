"""Run parameters: ``--param NAME=VALUE`` and ``--params FILE.yaml`` (SPEC section 7).

One namespace: the decision net's params (``hold``, ``t_A``, ``t_B``, ``t_C``, ``eps``,
SPEC section 5) and the neutrosophication's ``c_total`` and ``c_pair`` (SPEC section 3).
Values are finite numbers; an unknown name is an error that lists the valid ones, and a value
outside the range the net declares for the param (``name: {default, min, max}``) is an error
naming the range. A file gives several at once; ``--param`` flags override the file.

>>> parse_assignments(["hold=0.3", "t_A = 0.25"])
{'hold': 0.3, 't_A': 0.25}
>>> validate({"hold": 0.3}, ["eps", "hold"])
{'hold': 0.3}
"""
from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from cli.argtypes import number_flag, parse_number
from cli.errors import UsageError

__all__ = [
    "NEUTRO_PARAMS",
    "ParamError",
    "parse_value",
    "parse_assignments",
    "read_params_file",
    "collect",
    "collect_with_sources",
    "parse_number_value",
    "add_frame_argument",
    "validate",
    "check_ranges",
    "add_run_arguments",
    "parse_reliability",
    "parse_dwell",
    "pipeline_from_args",
]

#: The neutrosophication's params and their defaults (SPEC section 3).
NEUTRO_PARAMS: Mapping[str, float] = {"c_total": 0.125, "c_pair": 0.5}


class ParamError(UsageError):
    """A bad param name or value (exit status 2); ``param`` names the param when known."""

    def __init__(self, message: str, param: str | None = None) -> None:
        super().__init__(message)
        self.param = param


def parse_value(name: str, value: object, where: str = "") -> float:
    """``value`` as a finite float, or :class:`ParamError` naming ``name`` (and ``where``)."""
    prefix = f"{where}: " if where else ""
    shown = _excerpt(value)
    if isinstance(value, bool):
        raise ParamError(f"{prefix}param {name}: expected a finite number, got {shown}", name)
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        raise ParamError(f"{prefix}param {name}: expected a finite number, got {shown}",
                         name) from None
    if not math.isfinite(number):
        raise ParamError(f"{prefix}param {name}: expected a finite number, got {shown}", name)
    return number


def _excerpt(value: object) -> str:
    text = repr(value) if not isinstance(value, int) or abs(value) < 10 ** 40 else "a huge integer"
    return text if len(text) <= 60 else text[:57] + "..."


def parse_number_value(name: str, value: object, where: str = "") -> float:
    """A param value given as data (a ``--params`` file, the Python API): a number, not
    text (``'0.3'`` in quotes is refused: YAML and JSON write numbers without them)."""
    if isinstance(value, str):
        prefix = f"{where}: " if where else ""
        raise ParamError(f"{prefix}param {name}: expected a number, got the text {_excerpt(value)}"
                         " (write numbers without quotes)", name)
    return parse_value(name, value, where)


def parse_assignments(items: Iterable[str] | None) -> dict[str, float]:
    """Parse ``NAME=VALUE`` strings (later ones win)."""
    result: dict[str, float] = {}
    for item in items or ():
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParamError(f"--param {item!r}: expected NAME=VALUE, e.g. --param hold=0.3")
        result[name] = parse_value(name, value.strip(), "--param")
    return result


def read_params_file(path: str | Path) -> dict[str, float]:
    """Read a YAML (or JSON) mapping ``NAME: VALUE`` from ``path`` (``-`` = stdin).

    Read with petri's bounded safe YAML reader (size, depth and alias limits; no tags).
    """
    from petri.errors import LoadError
    from petri.yamlio import DEFAULT_LIMITS, load_yaml, read_yaml_file

    where = str(path)
    try:
        if where == "-":
            text = sys.stdin.read(DEFAULT_LIMITS.max_bytes + 1)
        else:
            text = read_yaml_file(path, display=where)
        data = load_yaml(text, where)
    except OSError as exc:
        raise ParamError(f"--params {where}: cannot read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise ParamError(f"--params {where}: not UTF-8 text") from None
    except LoadError as exc:
        raise ParamError(f"--params {exc}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ParamError(f"--params {where}: expected a mapping NAME: VALUE, got "
                         f"{'a list' if isinstance(data, list) else repr(data)}")
    return {str(k): parse_number_value(str(k), v, f"--params {where}") for k, v in data.items()}


def collect(assignments: Iterable[str] | None = None, files: Iterable[str | Path] | str | Path | None = None) -> dict[str, float]:
    """Merge ``--params`` files (in order) and then ``--param`` assignments (they win)."""
    return collect_with_sources(assignments, files)[0]


def collect_with_sources(assignments: Iterable[str] | None = None,
                         files: Iterable[str | Path] | str | Path | None = None
                         ) -> tuple[dict[str, float], dict[str, str]]:
    """:func:`collect` and, for each name, where its value came from (``--params FILE`` or
    ``--param``), so a later error about it can name the file."""
    result: dict[str, float] = {}
    sources: dict[str, str] = {}
    if isinstance(files, (str, Path)):
        files = [files]
    for path in files or ():
        values = read_params_file(path)
        result.update(values)
        sources.update({k: f"--params {path}" for k in values})
    values = parse_assignments(assignments)
    result.update(values)
    sources.update({k: "--param" for k in values})
    return result, sources


def validate(params: Mapping[str, object] | None, valid: Iterable[str]) -> dict[str, float]:
    """Check every name of ``params`` is in ``valid`` and every value a finite number."""
    names = sorted(set(valid))
    result: dict[str, float] = {}
    for name, value in (params or {}).items():
        if name not in names:
            raise ParamError(f"unknown param {_excerpt(name)}; valid params: {', '.join(names)}",
                             name if isinstance(name, str) else None)
        result[name] = parse_number_value(name, value)
    return result


def check_ranges(params: Mapping[str, float], machine: Any) -> None:
    """Check each of ``params`` that ``machine`` (a ``petri.Machine``) declares a range for
    lies in it; a :class:`ParamError` names the param, the value and the range."""
    from petri.model import format_number

    for name, value in params.items():
        rng = machine.param_ranges.get(name)
        if rng is not None and value not in rng:
            raise ParamError(f"param {name!r} = {format_number(value)} is outside its range "
                             f"{rng} for net {machine.net.name!r}", name)


# -- the run options shared by decide, stream (and any command that builds a pipeline) ------
def add_run_arguments(parser: Any, dwell: bool = True) -> None:
    """Add ``--rule``, ``--param``, ``--params``, ``--net``, ``--reliability`` (and ``--dwell``)."""
    parser.add_argument("--rule", metavar="R", default=None,
                        help="fusion rule: paper (default for 3 hypotheses), classic (default "
                             "otherwise), hybrid, dempster, pcr5, pcr6")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[],
                        help="override a param (hold, t_A, t_B, t_C, eps, c_total, c_pair); repeatable")
    parser.add_argument("--params", metavar="FILE", action="append", default=[],
                        help="a YAML file NAME: VALUE with several params (--param wins)")
    parser.add_argument("--net", metavar="NET", default=None,
                        help="the decision net: a shipped name or a YAML file (default: the "
                             "decision.yaml beside --frame, else the shipped decision)")
    add_frame_argument(parser)
    parser.add_argument("--task", metavar="TASK", default=None,
                        help="a task of the frame (paper Table 1: transport, pour, receive, "
                             "rotation, open for the shipped frame) whose grasps replace the "
                             "shapes' own")
    parser.add_argument("--reliability", metavar="A1,A2,...", type=parse_reliability, default=None,
                        help="one reliability in [0, 1] per observer (Shafer discounting), e.g. 0.9,1")
    if dwell:
        parser.add_argument("--dwell", metavar="N", type=parse_dwell, default=1,
                            help="frames a new shape must persist before it replaces the decision (default 1)")


def parse_reliability(text: str) -> tuple[float, ...]:
    """``"0.9,1"`` -> ``(0.9, 1.0)``: each a number in [0, 1]."""
    values = []
    for i, item in enumerate(text.split(","), 1):
        try:
            values.append(parse_number(item.strip(), low=0, high=1))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r}: item {i} ({item.strip()!r}) is not a number in [0, 1]; expected e.g. 0.9,1") from None
    return tuple(values)


#: ``--dwell N``: a whole number of frames >= 1.
parse_dwell = number_flag(integer=True, low=1, what="a whole number of frames")


def add_frame_argument(parser: Any) -> None:
    """Add ``--frame FRAME.yaml`` (SPEC section 10)."""
    parser.add_argument("--frame", metavar="FRAME.yaml", default=None,
                        help="the frame file (hypotheses, names, grasps, tasks; default: the "
                             "frame.yaml beside the net, else the shipped nets/frame.yaml)")


def pipeline_from_args(args: Any) -> Any:
    """The :class:`cli.pipeline.Pipeline` the run options in ``args`` describe; an error
    about a param names the ``--params`` file (or ``--param``) it came from."""
    from cli.pipeline import Pipeline, PipelineError

    params, sources = collect_with_sources(args.param, args.params)
    try:
        return Pipeline(rule=args.rule, params=params, net=args.net,
                        reliability=args.reliability, dwell=getattr(args, "dwell", 1),
                        frame=getattr(args, "frame", None), task=getattr(args, "task", None))
    except PipelineError as exc:
        name = getattr(exc, "param", None)
        if name in sources:
            raise ParamError(f"{sources[name]}: {exc}", name) from None
        raise
