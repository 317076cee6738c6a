"""``dsmt-grasp study``: many scenes under four sensor conditions, decided by eight methods.

Each object (a seeded drop; shapes in turn) is seen by both sensors under the conditions
``nominal``, ``far``, ``noisy_stereo`` and ``kinect_holes``, and decided by each sensor
alone, the average and the reliability-weighted average of the truths, ``dempster``,
``pcr5``, ``classic`` + net and ``paper`` + net (:mod:`cli.study.methods`). JSON:
``methods[condition][method]`` -> ``accuracy``, ``hold_rate``, ``confusion``,
``ms_per_object``. ``--out DIR`` writes the report, the pictures and ``frames.csv`` (the
labelled frames ``calibrate`` learns from).
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import sys
import time
from pathlib import Path

from cli.argtypes import flag_type, number_flag
from cli.commands.sense import parse_resolution
from cli.errors import EXIT_OK
from cli.pipeline.params import add_frame_argument

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "frames_csv", "add_dask_argument"]

NAME = "study"
HELP = "measure accuracy of each sensor and fusion method over many simulated scenes"
EXAMPLE = ("  dsmt-grasp study --objects 60 --seed 1 --json\n"
           "  dsmt-grasp study --objects 300 --workers 2 --out study\n"
           "  dsmt-grasp study --objects 300 --dask tcp://scheduler:8786 --out study")


#: The +net methods' thresholds unless ``--params`` names others: learnt by ``calibrate`` on a
#: study with seed 7 (docs/sensing.md section 5).
NET_PARAMS = [str(Path(__file__).resolve().parent.parent / "study" / "net_params.yaml")]


def add_dask_argument(parser: argparse.ArgumentParser) -> None:
    """``--dask [ADDRESS]``: a local Dask cluster, or the scheduler at ADDRESS."""
    parser.add_argument("--dask", nargs="?", const=True, default=None, metavar="ADDRESS",
                        help="run on Dask: a local cluster, or the scheduler at ADDRESS (tcp://host:8786)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from cli.study.scenes import default_workers

    parser.add_argument("--objects", type=number_flag(integer=True, low=1), default=60,
                        help="number of scenes (default 60; shapes in turn)")
    parser.add_argument("--seed", type=number_flag(integer=True, low=0), default=0,
                        help="the study's seed (default 0)")
    parser.add_argument("--resolution", type=flag_type(parse_resolution), default=(320, 240),
                        metavar="WxH", help="depth image size (default 320x240)")
    parser.add_argument("--workers", type=number_flag(integer=True, low=1, high=64),
                        default=default_workers(),
                        help=f"processes observing scenes (default {default_workers()}: the cores)")
    add_dask_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", metavar="DIR",
                        help="write report.md, study.json, frames.csv and the pictures to DIR")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[],
                        help="a param of the net methods (hold, t_A, ...); repeatable")
    parser.add_argument("--params", metavar="FILE", action="append", default=None,
                        help="a YAML file of params, e.g. from calibrate (--param wins; default "
                             "the thresholds calibrated on a seed-7 study, cli/study/net_params.yaml)")
    parser.add_argument("--net", metavar="NET", default=None,
                        help="the decision net of the +net methods (default: the decision.yaml "
                             "beside --frame, else the shipped decision)")
    add_frame_argument(parser)


def run(args: argparse.Namespace) -> int:
    from cli.sensing import require

    require("pybullet", "scipy", what="study")
    from cli.pipeline.params import collect
    from cli.pipeline import Pipeline
    from cli.sensing.shapes import KINDS
    from cli.study.hypotheses import of_frame
    from cli.study.methods import CONDITIONS, evaluate
    from cli.study.scenes import observe_objects

    params = collect(args.param, NET_PARAMS if args.params is None else args.params)
    # bad params, net or frame: refused before the long part
    hypotheses = of_frame(Pipeline(params=params, net=args.net, frame=args.frame).spec)
    wall = time.perf_counter()
    done = [0]

    def progress(_record):
        done[0] += 1
        if sys.stderr.isatty():
            print(f"\rstudy: {done[0]}/{args.objects} objects", end="", file=sys.stderr)

    kinds = [k for k in KINDS if k in hypotheses.kinds]  # the shipped frame: all three
    records = observe_objects(args.objects, args.seed, CONDITIONS, args.resolution,
                              workers=args.workers, dask=args.dask, progress=progress,
                              kinds=None if len(kinds) == len(KINDS) else kinds)
    if sys.stderr.isatty():
        print(file=sys.stderr)
    methods = evaluate(records, CONDITIONS, hypotheses=hypotheses,
                       pipeline_args={"params": params, "net": args.net, "frame": args.frame})
    cpu = sum(o["cpu_s"] for r in records for obs in r["conditions"].values() for o in obs)
    summary = {"objects": args.objects, "seed": args.seed, "resolution": list(args.resolution),
               "workers": args.workers if args.dask is None else "dask",
               "wall_s": round(time.perf_counter() - wall, 3), "cpu_s": round(cpu, 3),
               "methods": methods}
    if args.out:
        _write(Path(args.out), summary, records, hypotheses)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(_human(summary))
    return EXIT_OK


def _human(summary: dict) -> str:
    methods = summary["methods"]
    names = list(next(iter(methods.values())))
    lines = [f"{summary['objects']} objects, wall {summary['wall_s']:.1f} s, sensing CPU "
             f"{summary['cpu_s']:.1f} s; accuracy (hold rate):",
             f"{'method':<12}" + "".join(f"{c:>20}" for c in methods)]
    for name in names:
        lines.append(f"{name:<12}" + "".join(
            f"{methods[c][name]['accuracy']:>12.3f} ({methods[c][name]['hold_rate']:.2f})"
            for c in methods))
    return "\n".join(lines)


def frames_csv(records, hypotheses=None) -> str:
    """The labelled frames of a study: one row per object and condition, the columns of
    ``decide --input`` (``obs1.*`` stereo, ``obs2.*`` Kinect, by the frame's ids; empty
    cells for a sensor that saw nothing) plus ``object``, ``condition``, the reliabilities
    and ``label`` (default the shipped frame's :class:`~cli.study.hypotheses.Hypotheses`)."""
    from cli.study.hypotheses import SHIPPED

    hyp = SHIPPED if hypotheses is None else hypotheses
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["object", "condition", *(f"obs{k}.{h}" for k in (1, 2) for h in hyp.ids),
                     "rel1", "rel2", "label"])
    for r in records:
        for condition, obs in r["conditions"].items():
            cells = []
            for o in obs:
                row = hyp.truths(o["scores"])
                cells += [""] * len(hyp.ids) if row is None else [f"{v:.6f}" for v in row]
            writer.writerow([r["index"], condition, *cells,
                             *(f"{o['reliability']:.6f}" for o in obs), hyp.label(r["shape"])])
    return out.getvalue()


def _write(folder: Path, summary: dict, records, hypotheses=None) -> None:
    from cli.atomic import atomic_write_text
    from cli.study import report

    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(folder / "study.json", json.dumps(summary, indent=2) + "\n")
    atomic_write_text(folder / "frames.csv", frames_csv(records, hypotheses))
    report.plot_accuracy(summary["methods"], folder / "accuracy.png")
    methods = next(iter(summary["methods"].values()))
    for method in (m for m in report.CONFUSION_METHODS if m in methods):
        report.plot_confusion(summary["methods"], method, folder / f"confusion_{method}.png")
    report.write_study_report(summary, folder)
