"""``dsmt-grasp run NET``: one run of any net, or one per input row (SPEC section 9).

A thin layer over :meth:`petri.Machine.run` (one run) and :func:`petri.batch.run_many` (one
per row of ``--input``, on ``--backend``). Every backend prints byte-identical lines for a
net it accepts: the fast ones replay the fired path they found on the one firing rule.
Exit status 0: done; 1: some input rows were bad; 2: bad flags, net or input file.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Iterator, Mapping
from typing import Any

from cli.argtypes import number_flag
from cli.errors import EXIT_OK, EXIT_PARTIAL, UsageError
from cli.netref import add_net_run_arguments

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "run"
HELP = "run any net once (or once per input row) and print how it ended"
EXAMPLE = ("  dsmt-grasp run docs/examples/nets/mutex.yaml --choice random --seed 3 --steps 20 --json\n"
           "  dsmt-grasp run thermostat.yaml --value temp=21.5\n"
           "  dsmt-grasp run decision --input masses.jsonl --backend numpy --output runs.jsonl")

_count = number_flag(integer=True, low=0)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_run_arguments(parser, "the value of a data place (its name or its keyed read, e.g. "
                                  "'m(Sp)=0.4'); repeatable")
    parser.add_argument("--choice", choices=("error", "first", "random"),
                        help="what several enabled transitions of the lowest priority do "
                             "(default: the net's choice:)")
    parser.add_argument("--seed", metavar="S", type=int, default=0,
                        help="seed of --choice random (default 0: runs are reproducible)")
    parser.add_argument("--steps", metavar="N", type=_count,
                        help="stop after N firings (end: steps; default 10000)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--trace", metavar="FILE",
                        help="write the firing trace: .json (data) or .svg/.png/.pdf/.dot (a picture)")
    parser.add_argument("--input", metavar="FILE",
                        help="one run per row: CSV with a header of data-place names, or JSON "
                             "Lines of objects ('-' for stdin)")
    parser.add_argument("--backend", choices=("auto", "interpreter", "compiled", "numpy", "numba"),
                        default="auto", help="with --input: what runs the rows (default auto: "
                                             "numpy where it accepts the net, else compiled)")
    parser.add_argument("--output", metavar="FILE",
                        help="with --input: write the JSON Lines here (default stdout)")


def run(args: argparse.Namespace) -> int:
    import petri
    from cli.netref import load_net
    from cli.pipeline.params import check_ranges, collect, validate

    if args.input is None and (args.output or args.backend != "auto"):
        raise UsageError("run: --output and --backend go with --input")
    if args.input is not None and (args.trace or args.value):
        raise UsageError("run: --trace and --value go with a single run, not with --input")
    net = load_net(args.net, args.frame)
    machine = petri.compile(net, choice=args.choice, seed=args.seed,
                            max_steps=args.steps)
    params = validate(collect(args.param, args.params), machine.params)
    check_ranges(params, machine)
    keys = _input_names(machine)
    if args.input is not None:
        return _run_rows(machine, keys, params, args)
    values: dict[str, float] = {}
    for item in args.value:
        name, sep, text = item.partition("=")
        if not sep:
            raise UsageError(f"--value {item!r}: expected NAME=VALUE")
        values[_key(keys, name.strip(), "--value")] = _number(text, f"--value {name.strip()}")
    result = machine.run(values, params or None, trace=bool(args.trace))
    if args.trace:
        _write_trace(net, result, args.trace)
    if args.json:
        print(json.dumps(result.to_json()))
    else:
        print(_text(result))
    return EXIT_OK


def _input_names(machine: Any) -> dict[str, str]:
    """Each name a value may be given under (data-place name or input key) -> input key."""
    keys = {key: key for key in machine.inputs}
    for d in machine.net.data.values():
        keys.setdefault(d.name, d.key)
    return keys


def _key(keys: Mapping[str, str], name: str, where: str) -> str:
    try:
        return keys[name]
    except KeyError:
        valid = ", ".join(sorted(keys)) or "none (the net reads no data places)"
        raise UsageError(f"{where}: unknown data place {name!r}; expected one of: {valid}") from None


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or value is None or isinstance(value, (list, dict)):
        raise UsageError(f"{what} must be a number, got {json.dumps(value)[:40]}")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise UsageError(f"{what} must be a number, got {str(value)[:40]!r}") from None
    if not math.isfinite(x):
        raise UsageError(f"{what} must be a finite number, got {str(value)[:40]!r}")
    return x


def _text(result: Any) -> str:
    marking = ", ".join(f"{p}: {n}" for p, n in result.marking.items()) or "empty"
    lines = [f"end: {result.end}", f"outcome: {result.outcome}", f"steps: {result.steps}",
             f"marking: {marking}"]
    lines += [f"  {i}. {path}" for i, path in enumerate(result.fired, 1)]
    return "\n".join(lines)


def _write_trace(net: Any, result: Any, path: str) -> None:
    from cli.atomic import atomic_write_text
    from cli.report.tracepic import write_picture

    if path == "-":
        raise UsageError("run: --trace needs a file name (.json, .svg, .png, .pdf or .dot)")
    if path.lower().endswith(".json"):
        atomic_write_text(path, result.trace.to_json(indent=2) + "\n")
        return
    from petri.render import render_trace

    write_picture(render_trace(net, result.trace), path, "--trace")


# -- one run per row ------------------------------------------------------------------------
def _run_rows(machine: Any, keys: Mapping[str, str], params: Mapping[str, float],
              args: argparse.Namespace) -> int:
    import numpy as np
    import petri
    from petri.batch import run_many

    from cli.atomic import atomic_open, refuse_same_file

    refuse_same_file(args.output, "--output", [("--input", args.input)])
    good: list[tuple[int, list[float]]] = []
    answers: dict[int, dict[str, Any]] = {}
    order: list[int] = []
    for line, row, error in _rows(args.input, keys):
        order.append(line)
        if error is not None:
            answers[line] = {"line": line, "error": error}
            continue
        missing = [k for k in machine.inputs if k not in row]
        if missing:
            answers[line] = {"line": line, "error": f"missing value for {missing[0]!r}; "
                                                     f"expected: {', '.join(machine.inputs)}"}
            continue
        good.append((line, [row[k] for k in machine.inputs]))
    matrix = np.array([x for _, x in good], dtype=float).reshape(len(good), len(machine.inputs))
    try:
        results = run_many(machine, matrix, params=params or None, backend=args.backend)
    except petri.BackendError as exc:
        raise UsageError(f"run --backend {args.backend}: {exc}") from None
    for (line, _), r in zip(good, results):
        answers[line] = ({"line": line, "error": str(r)} if isinstance(r, Exception)
                         else {"line": line, **r.to_json()})
    target = args.output or "-"
    with (atomic_open(target) if target != "-" else _Stdout()) as out:
        for line in order:
            out.write(json.dumps(answers[line]) + "\n")
    return EXIT_PARTIAL if any("error" in a for a in answers.values()) else EXIT_OK


class _Stdout:
    def __enter__(self):
        return sys.stdout

    def __exit__(self, *exc: Any) -> None:
        sys.stdout.flush()


def _rows(path: str, keys: Mapping[str, str]) -> Iterator[tuple[int, dict[str, float], str | None]]:
    """``(line, {input key: value}, error)`` per row of a CSV or JSON Lines file."""
    from cli.io.frames import physical_lines

    try:
        stream = sys.stdin.buffer if path == "-" else open(path, "rb")  # noqa: SIM115
    except OSError as exc:
        raise UsageError(f"--input {path}: {exc.strerror or exc}") from None
    with stream:
        lines = physical_lines(stream)
        first = None
        for number, text, error in lines:
            if error is not None or (text is not None and text.strip()):
                first = (number, text, error)
                break
            yield number, {}, "blank line; expected a row of values"
        if first is None:
            raise UsageError(f"--input {path}: empty file; expected a CSV header of data-place "
                             "names or JSON Lines of objects")
        as_json = path.lower().endswith((".jsonl", ".ndjson", ".json")) or (
            first[1] is not None and first[1].lstrip().startswith("{"))
        if as_json:
            yield from (_json_row(n, t, e, keys) for n, t, e in _chain(first, lines))
            return
        number, text, error = first
        if error is not None:
            raise UsageError(f"--input {path}:{number}: {error}")
        header = [c.strip() for c in next(csv.reader([text]))]
        columns = [_key(keys, name, f"--input {path}:{number}") for name in header]
        for number, text, error in lines:
            if error is not None or text is None or not text.strip():
                yield number, {}, error or "blank line; expected a row of values"
                continue
            try:
                cells = next(csv.reader([text]))
                if len(cells) != len(columns):
                    raise ValueError(f"{len(cells)} cells; expected {len(columns)} under the header")
                yield number, {k: _cell(c, h) for k, c, h in zip(columns, cells, header)}, None
            except (ValueError, csv.Error) as exc:
                yield number, {}, str(exc)


def _chain(first, rest):
    yield first
    yield from rest


def _cell(text: str, column: str) -> float:
    try:
        return _number(text.strip(), f"column {column!r}")
    except UsageError as exc:
        raise ValueError(str(exc)) from None


def _json_row(number: int, text: str | None, error: str | None,
              keys: Mapping[str, str]) -> tuple[int, dict[str, float], str | None]:
    if error is not None or text is None or not text.strip():
        return number, {}, error or "blank line; expected a JSON object"
    try:
        obj = json.loads(text, parse_constant=_no_constant, parse_int=_int)
        if not isinstance(obj, dict):
            raise ValueError(f"expected a JSON object of data-place values, got {type(obj).__name__}")
        row = {}
        for name, value in obj.items():
            if name == "line":
                continue
            try:
                key = _key(keys, name, "key")
                row[key] = _number(value, f"value of {name!r}")
            except UsageError as exc:
                raise ValueError(str(exc)) from None
        return number, row, None
    except (ValueError, RecursionError) as exc:
        message = str(exc) if not isinstance(exc, RecursionError) else "nested too deeply"
        return number, {}, f"not a valid row: {message[:200]}"


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a finite number")


def _int(text: str) -> float:
    if len(text) > 300:
        raise ValueError(f"a {len(text)}-digit number is too large")
    return float(int(text))
