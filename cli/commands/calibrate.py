"""``dsmt-grasp calibrate``: learn hold, t_A, t_B, t_C from labelled frames (SPEC section 11).

The input has the columns of ``decide --input`` plus ``label`` (``study --out`` writes one:
``frames.csv``); the thresholds are searched on the batch path (:mod:`cli.study.calibrate`)
and written as a params file that ``--params`` takes; the command reports accuracy and hold
rate before and after.
"""
from __future__ import annotations

import argparse
import json

from cli.argtypes import number_flag
from cli.commands.study import add_dask_argument
from cli.errors import EXIT_OK, UsageError
from cli.pipeline.params import add_run_arguments

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "calibrate"
HELP = "learn the thresholds hold, t_A, t_B, t_C from labelled frames; write a params file"
EXAMPLE = ("  dsmt-grasp study --objects 90 --out study && "
           "dsmt-grasp calibrate --input study/frames.csv --out calibrated.yaml\n"
           "  dsmt-grasp decide --input frames.csv --params calibrated.yaml --output decisions.jsonl")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from cli.study.calibrate import OBJECTIVES

    parser.add_argument("--input", metavar="LABELLED.csv", required=True,
                        help="frames with obsK.ID columns (the frame's ids: obsK.Sp,obsK.Pa,obsK.Cy "
                             "for the shipped frame) and a label column ('-' = stdin)")
    parser.add_argument("--out", metavar="PARAMS.yaml", required=True,
                        help="where the learnt params go (a file --params takes)")
    parser.add_argument("--objective", choices=OBJECTIVES, default="accuracy",
                        help="accuracy (holds count wrong, default) or precision (among decided frames)")
    parser.add_argument("--max-hold", type=number_flag(low=0, high=1), default=0.2, metavar="RATE",
                        help="with --objective precision: the highest hold rate allowed (default 0.2)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_dask_argument(parser)
    add_run_arguments(parser, dwell=False)


def run(args: argparse.Namespace) -> int:
    from cli.atomic import atomic_write_text
    from cli.pipeline import Pipeline
    from cli.pipeline.params import collect
    from cli.study.calibrate import calibrate, params_yaml, read_labelled_file
    from cli.study.hypotheses import of_frame

    if args.out == "-":
        raise UsageError("calibrate: --out needs a file name (stdout carries the report)")
    pipeline_args = {"rule": args.rule, "params": collect(args.param, args.params),
                     "net": args.net, "reliability": args.reliability, "frame": args.frame}
    # a bad option or frame is refused before the file is read; its ids name the columns
    spec = Pipeline(**pipeline_args).spec
    data = read_labelled_file(args.input, of_frame(spec, sensing=False))
    if args.reliability is not None and len(args.reliability) != data.truths.shape[1]:
        raise UsageError(f"calibrate: {data.truths.shape[1]} observers but "
                         f"{len(args.reliability)} reliabilities; give one per observer")
    if args.dask is not None:
        from cli import cluster

        with cluster.client(None if args.dask is True else args.dask) as client:
            result = calibrate(data, pipeline_args, args.objective, args.max_hold, dask_client=client)
    else:
        result = calibrate(data, pipeline_args, args.objective, args.max_hold)
    atomic_write_text(args.out, params_yaml(result, args.input, args.rule))
    if args.json:
        print(json.dumps({**result, "out": args.out}, indent=2))
    else:
        b, a = result["before"], result["after"]
        print(f"{result['frames']} frames, {result['candidates']} candidates; params: "
              + ", ".join(f"{k}={v:g}" for k, v in result["params"].items()))
        print(f"before: accuracy {b['accuracy']:.4f}, hold rate {b['hold_rate']:.4f}")
        print(f"after:  accuracy {a['accuracy']:.4f}, hold rate {a['hold_rate']:.4f} -> {args.out}")
    return EXIT_OK
