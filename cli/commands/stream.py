"""``dsmt-grasp stream``: JSON Lines in, one JSON line out per line in (SPEC section 7).

Each input line is a frame ``{"t": .., "observers": [[sp, pa, cy] | {"Sp":..,"Pa":..,"Cy":..}
| null, ...]}`` (or ``{"t": .., "masses": {ELEMENT: mass}}``), or ``{"reset": true}``. The
answer carries ``line`` (1-based physical line), ``t`` and the SPEC section 7 keys, and is
flushed at once; the decision state (hold, dwell) is kept across lines. A bad or blank line
is answered ``{"line": N, "error": "..."}`` and leaves the state unchanged; the stream goes on,
and the exit status is 1 at the end if any line was bad.
"""
from __future__ import annotations

import argparse
import io
import sys

from cli.errors import EXIT_OK, EXIT_PARTIAL
from cli.commands.decide import parse_tolerance
from cli.pipeline.params import add_run_arguments, pipeline_from_args

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "stream"
HELP = "decide a stream of frames: JSON Lines on stdin, one result line per input line on stdout"
EXAMPLE = ("  printf '%s\\n' '{\"t\": 0, \"observers\": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}' \\\n"
           "               '{\"t\": 0.01, \"observers\": [[0.5, 0.5, 0.5], null]}' | dsmt-grasp stream --dwell 2")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--tolerance", metavar="TOL", type=parse_tolerance, default=1e-6,
                        help="masses given on a line must sum to 1 within TOL (default 1e-6)")
    add_run_arguments(parser, dwell=True)


def run(args: argparse.Namespace, stdin: io.BufferedIOBase | None = None,
        stdout: io.TextIOBase | None = None) -> int:
    from cli.io import frames as frames_io

    pipeline = pipeline_from_args(args)
    sequence = pipeline.sequence(dwell=args.dwell)
    source = stdin if stdin is not None else sys.stdin.buffer
    writer = frames_io.JsonlWriter(stdout if stdout is not None else sys.stdout)
    bad = False
    for record in frames_io.read_jsonl(source, hypotheses=pipeline.hypotheses):
        row = frames_io.answer(sequence, record, tolerance=args.tolerance)
        bad = bad or "error" in row
        writer.write(row)
    return EXIT_PARTIAL if bad else EXIT_OK
