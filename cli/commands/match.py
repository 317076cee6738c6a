"""``dsmt-grasp match``: truths from point clouds a user has, then the decision (SPEC section 11).

One ``--cloud`` per sensor (PLY, ``.xyz`` text or ``.npy``; N x 3 metres, z up, the table at
``--table-z``, 0 by default; table points are optional). Each cloud is cut above the table,
clustered, fitted with a sphere, a box and a cylinder (1-12 cm radius or half extent), and its
three scores are that observer's truths; its reliability comes from its point count and the
noise measured on it (or ``--reliability``). JSON: the decision keys (SPEC section 7), each
``observers`` entry with ``truths``, ``points`` and ``masses``.
"""
from __future__ import annotations

import argparse
import json

from cli.argtypes import number_flag
from cli.errors import EXIT_OK, UsageError
from cli.pipeline.params import add_run_arguments

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "match"
HELP = "fit sphere, box and cylinder to point clouds (one per sensor) and decide the grasp"
EXAMPLE = ("  dsmt-grasp match --cloud stereo.ply --cloud kinect.xyz --json\n"
           "  dsmt-grasp match --cloud scan.npy --table-z 0.72 --sigma 0.002")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--cloud", metavar="FILE", action="append", required=True,
                        help="one sensor's cloud: .ply, .xyz (x y z per line) or .npy (N x 3 m); repeat per sensor")
    parser.add_argument("--table-z", type=number_flag(), default=0.0, metavar="Z",
                        help="the table's height in the clouds' frame (m, default 0)")
    parser.add_argument("--sigma", type=number_flag(low=0, low_open=True, high=0.1), default=None,
                        metavar="M", help="the clouds' depth noise (m); default measured on each cloud")
    parser.add_argument("--seed", type=number_flag(integer=True, low=0), default=0,
                        help="seed of the subsampling and hypotheses (default 0)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    add_run_arguments(parser, dwell=False)


def run(args: argparse.Namespace) -> int:
    from cli.sensing import require

    require("scipy", what="match")
    from cli.sensing.clouds import read_cloud
    from cli.sensing.observe import observe_points
    from cli.study.observers import decide_observations, run_pipeline

    if args.reliability is not None and len(args.reliability) != len(args.cloud):
        raise UsageError(f"match: {len(args.cloud)} clouds but {len(args.reliability)} "
                         "reliabilities; give one per cloud")
    run_pipeline(args)  # a bad option or a frame the front end cannot sense: refused first
    observations = [observe_points(path, read_cloud(path), args.table_z, args.sigma,
                                   seed=args.seed) for path in args.cloud]
    result = decide_observations(observations, args, sensor_keys=False)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for path, o in zip(args.cloud, result["observers"]):
            t = ", ".join(f"{h} {v:.3f}" for h, v in o["truths"].items())
            print(f"{path}: {o['points']} object points, truths {t}")
        print(f"decision: {result['decision'] or 'none'} ({result['shape'] or '-'}), "
              f"outcome {result['outcome']}, step {result['step'] or '-'}")
    return EXIT_OK
