"""``dsmt-grasp decide``: one decision, or a whole sequence of frames (SPEC section 7).

A thin layer over :class:`cli.pipeline.Pipeline`:

* ``--obs SP,PA,CY`` (repeatable, one per observer; ``null`` or ``-`` for a missing one)
  decides one frame from observer truths;
* ``--masses FILE|JSON`` decides from fused masses given directly (a plain mapping, or an
  object with a ``fused`` or ``masses`` mapping such as ``fuse --json`` prints);
* ``--input FILE --output FILE`` decides every frame of a CSV, JSON Lines or Parquet file in
  order, with the sequence semantics of SPEC section 5 (``--dwell``, ``--previous`` as the
  start), columnar and block by block (:mod:`cli.io.logs`); a bad row is answered with an
  error row and the run goes on (exit status 1). ``--input GLOB --output DIR`` decides each
  matching file into DIR, on Dask with ``--dask [ADDRESS]`` (SPEC section 12).
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
from typing import Any

from cli.io.masses import read_mass_arg
from cli.argtypes import flag_type, number_flag, parse_truths
from cli.errors import EXIT_OK, EXIT_PARTIAL, CliError, UsageError
from cli.report.tracepic import add_trace_picture_arguments, trace_picture_options
from cli.pipeline.params import add_run_arguments, pipeline_from_args

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "parse_obs", "parse_tolerance", "format_human", "decide_file", "read_masses"]

NAME = "decide"
HELP = "decide the grasp from observer truths, fused masses, or a file of frames"
EXAMPLE = ("  dsmt-grasp decide --obs 0.9,0.1,0.2 --obs 0.8,0.2,0.1\n"
           "  dsmt-grasp decide --json --obs 0.5008,0.5024,0.4984 --obs 0.4968,0.4952,0.504 --previous Cy\n"
           "  dsmt-grasp decide --masses '{\"Sp\": 0.6, \"Sp|Pa\": 0.4}' --trace trace.svg\n"
           "  dsmt-grasp decide --input simulation/timeline.csv --output decisions.jsonl --dwell 3\n"
           "  dsmt-grasp decide --input simulation/timeline.csv --output out.csv --viewer viewer.html\n"
           "  dsmt-grasp decide --input log.parquet --output decisions.parquet --columns masses\n"
           "  dsmt-grasp decide --input 'logs/*.csv' --output out/ --format parquet --dask")



def parse_obs(text: str, hypotheses: tuple[str, ...] = ("Sp", "Pa", "Cy")) -> tuple[float, ...] | None:
    """``--obs V1,V2,...`` -> one truth per hypothesis of the frame; ``null`` or ``-`` ->
    ``None`` (missing)."""
    return parse_truths(text, hypotheses)


#: ``--tolerance TOL``: how far user masses may sum from 1 (SPEC section 7).
parse_tolerance = number_flag(low=0, high=1, high_open=True)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_argument_group("what to decide (one of)")
    source.add_argument("--obs", metavar="SP,PA,CY", action="append", default=None,
                        help="one observer's truths in [0, 1], one per hypothesis of the frame; "
                             "repeat per observer; null or - for a missing one")
    source.add_argument("--masses", metavar="FILE|JSON",
                        help="fused masses: a JSON/YAML file ('-' = stdin) or inline JSON {ELEMENT: mass}")
    source.add_argument("--input", metavar="FILE",
                        help="frames, one per row: CSV (t,obs1.Sp,obs1.Pa,obs1.Cy,...: obsK.ID for the frame's "
                             "ids), JSON Lines or Parquet; '-' = stdin; a glob ('logs/*.csv') or a Parquet "
                             "dataset folder decides each file")
    parser.add_argument("--output", metavar="FILE", default="-",
                        help="with --input: where results go ('-' = stdout, default); .csv writes CSV, "
                             ".parquet Parquet, else JSON Lines; with a glob, a folder")
    logs = parser.add_argument_group("logs (--input)")
    logs.add_argument("--columns", choices=("decision", "masses", "all"), default=None,
                      help="CSV/Parquet output columns: decision (default: line,t,outcome,decision,"
                           "shape,grasp,family,step,error), masses (adds the masses), all (adds the "
                           "truths, fired, reset)")
    logs.add_argument("--format", choices=("csv", "jsonl", "parquet"), default=None,
                      help="with a glob: the outputs' format (default: each input's)")
    logs.add_argument("--dask", metavar="ADDRESS", nargs="?", const="", default=None,
                      help="with a glob: decide the files on Dask, on a local cluster, or on the "
                           "scheduler at ADDRESS (tcp://host:8786)")
    parser.add_argument("--viewer", metavar="FILE.html",
                        help="with --input: also write a self-contained page to step through the "
                             "frames (timeline, the net with each frame's fired path)")
    parser.add_argument("--previous", metavar="SHAPE", choices=None, default=None,
                        help="the decision in force before (a hypothesis id: Sp, Pa or Cy for the "
                             "shipped frame): kept when the gate holds")
    parser.add_argument("--json", action="store_true", help="print the result as JSON (SPEC section 7 keys)")
    parser.add_argument("--trace", metavar="FILE",
                        help="write the firing trace: .json (data) or .svg/.png/.pdf/.dot (a picture)")
    add_trace_picture_arguments(parser, "with a --trace picture")
    parser.add_argument("--tolerance", metavar="TOL", type=parse_tolerance, default=1e-6,
                        help="given masses must sum to 1 within TOL (default 1e-6)")
    add_run_arguments(parser, dwell=True)
    parser.set_defaults(dwell=None)  # None: not given (it applies to --input only)


def run(args: argparse.Namespace) -> int:
    modes = [name for name in ("obs", "masses", "input") if getattr(args, name) is not None]
    if len(modes) != 1:
        raise UsageError("decide: give exactly one of --obs (repeatable), --masses or --input"
                         + (f"; got --{' and --'.join(modes)}" if modes else ""))
    if args.input is None and args.output != "-":
        raise UsageError("decide: --output goes with --input (one result per input frame)")
    if args.input is None and args.viewer:
        raise UsageError("decide: --viewer goes with --input (a page to step through its frames)")
    if args.input is not None and (args.trace or args.json):
        raise UsageError("decide: --trace and --json go with --obs or --masses; "
                         "--input writes JSON Lines (or CSV) already")
    if args.input is None and args.dwell is not None:
        raise UsageError("decide: --dwell applies to --input (a sequence of frames); "
                         "one frame has no memory")
    if args.trace == "-":
        raise UsageError("decide: --trace needs a file name (.json, .svg, .png, .pdf or .dot); "
                         "'-' is not taken, stdout carries the decision")
    if args.dwell is None:
        args.dwell = 1
    _check_log_flags(args)
    from cli.io.logs import is_glob

    if args.input is not None and (is_glob(args.input) or os.path.isdir(args.input)):
        return _decide_many(args)
    pipeline = pipeline_from_args(args)
    if args.input is not None:
        return decide_file(pipeline, args.input, args.output, dwell=args.dwell,
                           previous=args.previous, tolerance=args.tolerance,
                           columns=args.columns or "decision", viewer=args.viewer)
    want_trace = bool(args.trace)
    if args.obs is not None:
        observers = []
        for text in args.obs:
            try:
                observers.append(parse_obs(text, pipeline.hypotheses))
            except ValueError as exc:
                raise UsageError(f"decide: argument --obs: {exc}") from None
        decision = pipeline.decide(observers, previous=args.previous, trace=want_trace)
    else:
        masses = read_masses(args.masses)
        where = "--masses" if args.masses.strip()[:1] in ("{", "[") else (
            "--masses stdin" if args.masses == "-" else f"--masses {args.masses}")
        try:
            decision = pipeline.decide_masses(masses, previous=args.previous,
                                              trace=want_trace, tolerance=args.tolerance)
        except ValueError as exc:  # the masses' own problem (sum, element, value)
            raise CliError(f"{where}: {exc}") from None
    if args.trace:
        _write_trace(pipeline, decision, args.trace, **trace_picture_options(args))
    if args.json:
        print(json.dumps(decision.to_json(), indent=2, ensure_ascii=False))
    else:
        print(format_human(decision))
    return EXIT_OK


def _check_log_flags(args: argparse.Namespace) -> None:
    """--columns, --format and --dask go with --input (--format and --dask with a glob)."""
    from cli.io.logs import is_glob, output_format

    many = args.input is not None and (is_glob(args.input) or os.path.isdir(args.input))
    if args.input is None and (args.columns or args.format or args.dask is not None):
        raise UsageError("decide: --columns, --format and --dask go with --input")
    if not many and (args.format or args.dask is not None):
        raise UsageError("decide: --format and --dask go with a glob or folder --input "
                         "(e.g. --input 'logs/*.csv' --output out/); one file's format is its "
                         "--output extension")
    if many and getattr(args, "viewer", None):
        raise UsageError("decide: --viewer goes with one --input file, not a glob")
    if args.columns and not many and output_format(args.output) == "jsonl":
        raise UsageError("decide: --columns applies to CSV and Parquet output; JSON Lines "
                         "keeps the full result (SPEC section 7)")


def decide_file(pipeline: Any, source: str, target: str, dwell: int = 1,
                previous: str | None = None, tolerance: float = 1e-6,
                columns: str = "decision", fmt: str | None = None,
                viewer: str | None = None) -> int:
    """Decide every frame of ``source`` into ``target`` (one result per row, in order, on the
    columnar path of :mod:`cli.io.logs`); exit status 1 when some rows were bad,
    :class:`CliError` (2) for an unreadable file. ``viewer``: also write ``viewer.html`` of
    the frames there (SPEC section 13)."""
    from cli.atomic import refuse_same_file
    from cli.io.logs import LogOptions, decide_log

    refuse_same_file(target, "--output", [("--input", source)])
    page = None
    if viewer:
        from cli.report.viewer import viewer_for_pipeline

        refuse_same_file(viewer, "--viewer", [("--input", source), ("--output", target)])
        name = "--input " + ("<stdin>" if source == "-" else source)
        page = viewer_for_pipeline(pipeline, f"dsmt-grasp decide {name}",
                                   {"rule": pipeline.rule, "dwell": dwell})
    options = LogOptions(dwell=dwell, previous=previous, tolerance=tolerance, columns=columns)
    _, bad = decide_log(pipeline, source, target, options, fmt=fmt, viewer=page)
    if page is not None:
        _write_viewer(page, viewer)
    return EXIT_PARTIAL if bad else EXIT_OK


def _decide_many(args: argparse.Namespace) -> int:
    """``--input GLOB --output DIR``: one output per input file, here or on Dask."""
    from cli.io.logs import LogOptions, decide_logs

    if args.output == "-":
        raise UsageError("decide: with a glob, --output names a folder for one output per input")
    options = LogOptions(dwell=args.dwell, previous=args.previous, tolerance=args.tolerance,
                         columns=args.columns or "decision")
    run_options = {k: v for k, v in vars(args).items()
                   if isinstance(v, (str, int, float, bool, tuple, list, type(None)))}
    _, bad = decide_logs(run_options, args.input, args.output, options, fmt=args.format,
                         dask=args.dask is not None, address=args.dask or None)
    return EXIT_PARTIAL if bad else EXIT_OK


def _write_viewer(page: Any, target: str) -> None:
    try:
        page.write(target)
    except OSError as exc:
        raise CliError(f"--viewer {target}: cannot write: {exc.strerror or exc}") from None


def read_masses(text: str) -> dict[str, Any]:
    """``--masses``: inline JSON, a JSON/YAML file, or ``-`` (stdin); a plain mapping or one
    under ``fused``/``masses`` (the shared reader of ``fuse --mass``)."""
    return dict(read_mass_arg(text, flag="--masses"))


def _write_trace(pipeline: Any, decision: Any, target: str, show_reads: bool = False,
                 collapse_unfired: bool = True) -> None:
    path = Path(target)
    if path.suffix.lower() == ".json":
        from cli.atomic import atomic_write_text

        try:
            atomic_write_text(path, decision.trace.to_json(indent=2) + "\n")
        except OSError as exc:
            raise CliError(f"--trace {target}: cannot write: {exc.strerror or exc}") from None
        return
    from petri import render

    if path.suffix.lower() not in render.FORMATS:
        raise UsageError(f"--trace {target}: unknown file type {path.suffix or '(none)'!r}; "
                         f"expected .json or one of {', '.join(render.FORMATS)}")
    from cli.report.tracepic import write_picture

    graph = render.render_trace(pipeline.net, decision.trace, values=pipeline.bind(decision.fused),
                                show_reads=show_reads, collapse_unfired=collapse_unfired)
    write_picture(graph, path, flag="--trace")


def format_human(decision: Any, top: int = 5) -> str:
    """A short readable block: outcome and step, decision and grasp, fired path, top masses."""
    if decision.decision is None:
        chosen = "undecided (the hand keeps its start pose)"
    else:
        grasp = decision.grasp or {}
        chosen = (f"{decision.decision} ({decision.shape}): {grasp.get('type')} grasp, "
                  f"{grasp.get('family')} family")
    held = (f"  ({decision.step or 'the net'} holds: the previous decision stays)"
            if decision.outcome == "hold" else "")
    ranked = sorted(decision.fused.items(), key=lambda kv: -kv[1])[:top]
    masses = "  ".join(f"m({k})={v:.4f}" for k, v in ranked if v > 0) or "-"
    return "\n".join([
        f"outcome   {decision.outcome}{held}",
        f"decision  {chosen}",
        f"step      {decision.step or '-'}",
        f"fired     {' -> '.join(decision.fired)}",
        f"masses    {masses}",
    ])
