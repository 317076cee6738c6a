"""``dsmt-grasp simulate``: the paper's scenario through the pipeline (SPEC sections 2, 5, 7).

A thin layer over :func:`cli.report.simulate.simulate` and :func:`cli.report.simulate.write_outputs`:
writes ``timeline.csv``, the plots like the paper's Figures 8-12, ``trace.svg`` (the net with
the firing trace of the frame at ``--trace-at``: by default the paper's 4.08 s, or the last
frame when the run ends before it) and ``report.md`` into ``--out``, every file atomically. A progress bar is drawn on stderr when stderr is a terminal.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cli.argtypes import number_flag
from cli.pipeline.params import add_run_arguments, pipeline_from_args
from cli.errors import EXIT_OK, CliError, UsageError
from cli.report.tracepic import add_trace_picture_arguments, trace_picture_options

__all__ = ["NAME", "HELP", "EXAMPLE", "TRACE_AT", "add_arguments", "run"]

#: The default traced frame (s): the paper's 4.08 s (Table 4), when the run reaches it.
TRACE_AT = 4.08

NAME = "simulate"
HELP = "run the paper's scenario (two sine observers, 0-10 s) and write a timeline, plots and a report"
EXAMPLE = ("  dsmt-grasp simulate --out simulation\n"
           "  dsmt-grasp simulate --t-end 6 --param hold=0.22 --dwell 3 --trace-at 4.5 --out sim-hold")


def _seconds(flag: str, positive: bool = False):
    return number_flag(low=0, low_open=positive, what="a number of seconds")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", metavar="DIR", default="simulation",
                        help="the folder to write into (made if needed; default ./simulation)")
    parser.add_argument("--t-end", metavar="S", type=_seconds("t-end"), default=10.0,
                        help="end time in seconds (default 10)")
    parser.add_argument("--dt", metavar="S", type=_seconds("dt", positive=True), default=0.01,
                        help="time step in seconds (default 0.01; frames = round(t_end/dt) + 1)")
    add_run_arguments(parser)
    parser.add_argument("--trace-at", metavar="T", type=_seconds("trace-at"), default=None,
                        help="the frame whose firing trace is drawn in trace.svg (default 4.08 s, "
                             "or the last frame when --t-end is earlier)")
    add_trace_picture_arguments(parser, "trace.svg")
    parser.add_argument("--no-plots", action="store_true", help="skip the PNG plots")


def run(args: argparse.Namespace) -> int:
    from cli.atomic import atomic_folder
    from cli.progress import Progress
    from cli.pipeline.scenario import frame_count
    from cli.report.simulate import simulate, write_outputs

    try:
        frames = frame_count(args.t_end, args.dt)
    except ValueError as exc:
        raise UsageError(f"simulate: {exc}") from None
    if args.trace_at is None:
        trace_at = min(TRACE_AT, args.t_end)
    elif args.trace_at > args.t_end + args.dt / 2:
        raise UsageError(f"simulate: --trace-at {args.trace_at:g} s is after --t-end {args.t_end:g} s")
    else:
        trace_at = args.trace_at
    pipeline = pipeline_from_args(args)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"simulate: --out {out}: exists and is not a folder")
    steps = 5 + (0 if args.no_plots else 5)   # frames, timeline, plots, trace, viewer, report
    bar = Progress(steps, f"simulate {frames} frames")
    try:
        result = simulate(pipeline, t_end=args.t_end, dt=args.dt, dwell=args.dwell,
                          trace_at=trace_at)
        bar.advance("frames decided")
        with atomic_folder(out) as staging:   # a killed run leaves --out as it was
            written = write_outputs(result, staging, plots=not args.no_plots,
                                    progress=bar.advance,
                                    trace_options=trace_picture_options(args))
        written = [out / p.name for p in written]
    except OSError as exc:
        raise CliError(f"simulate: --out {out}: cannot write: {exc.strerror or exc}") from None
    finally:
        bar.close()
    print(f"simulate: {result.frames} frames -> {out}/ ({', '.join(p.name for p in written)})",
          file=sys.stderr)
    return EXIT_OK
