"""``dsmt-grasp sense``: one simulated scene end to end (SPEC section 11).

A seeded physics drop of a sphere, box or cylinder on a table, seen by the stereo-like and the
Kinect-like depth sensors, fitted, and decided: the JSON has the keys of a decision (SPEC
section 7), ``true_shape``, and per sensor ``sensor``, ``truths``, ``points``, ``reliability``
and ``masses``. ``--out DIR`` writes the depth images, the fitted shapes and a report.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from cli.argtypes import flag_type, number_flag
from cli.errors import EXIT_OK, UsageError
from cli.pipeline.params import add_run_arguments

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "parse_resolution"]

NAME = "sense"
HELP = "simulate one scene (drop, two depth sensors, shape fitting) and decide the grasp"
EXAMPLE = ("  dsmt-grasp sense --shape cylinder --seed 4 --json\n"
           "  dsmt-grasp sense --shape random --seed 7 --condition far --out scene7")

SHAPES = ("sphere", "box", "cylinder", "random")
CONDITION_NAMES = ("nominal", "far", "noisy_stereo", "kinect_holes")


def parse_resolution(text: str) -> tuple[int, int]:
    """``"320x240"`` -> ``(320, 240)``; each side 16-1280 pixels."""
    w, sep, h = text.lower().partition("x")
    try:
        size = (int(w), int(h))
    except ValueError:
        raise ValueError(f"expected WIDTHxHEIGHT such as 320x240, got {text!r}") from None
    if not sep or not all(16 <= s <= 1280 for s in size):
        raise ValueError(f"expected WIDTHxHEIGHT with sides in 16-1280, got {text!r}")
    return size


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--shape", choices=SHAPES, default="random",
                        help="the object dropped (default random: drawn from the seed among "
                             "the frame's shapes)")
    parser.add_argument("--seed", type=number_flag(integer=True, low=0), default=0,
                        help="the scene's seed: shape, size, pose and sensor noise (default 0)")
    parser.add_argument("--condition", choices=CONDITION_NAMES, default="nominal",
                        help="the sensors' condition (default nominal)")
    parser.add_argument("--resolution", type=flag_type(parse_resolution), default=(320, 240),
                        metavar="WxH", help="depth image size (default 320x240)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--out", metavar="DIR",
                        help="write depth.png, fit.png, sense.json and report.md to DIR")
    add_run_arguments(parser, dwell=False)


def run(args: argparse.Namespace) -> int:
    from cli.sensing import require

    require("pybullet", "scipy", what="sense")
    import numpy as np

    from cli.sensing.observe import observe_scene
    from cli.sensing.scene import make_scene
    from cli.sensing.sensors import sensors_for
    from cli.sensing.shapes import KINDS
    from cli.study.observers import decide_observations, run_pipeline

    if args.reliability is not None and len(args.reliability) != 2:
        raise UsageError("sense: --reliability takes two numbers (stereo, kinect), e.g. 0.9,1")
    _, hypotheses = run_pipeline(args)  # a bad option or frame: refused before the scene
    if args.shape != "random" and args.shape not in hypotheses.kinds:
        raise UsageError(f"sense: --shape {args.shape}: the frame {hypotheses.where} has no "
                         f"hypothesis for it (its shapes: {', '.join(hypotheses.names)})")
    kinds = tuple(k for k in KINDS if k in hypotheses.kinds)  # the shipped frame: all three
    scene = make_scene(args.shape, args.seed, kinds)
    rng = np.random.default_rng(np.random.SeedSequence([int(args.seed), 29]))
    width, height = args.resolution
    observations = [observe_scene(scene, sensor, width, height, rng, keep=True)
                    for sensor in sensors_for(args.condition)]
    result = decide_observations(observations, args, true_kind=scene.shape)
    if args.out:
        _write(Path(args.out), scene, observations, result)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(_human(result, scene))
    return EXIT_OK


def _human(result: dict, scene) -> str:
    lines = [f"scene: {scene.shape} {', '.join(f'{x * 100:.1f}' for x in scene.solid.size)} cm "
             f"(true shape {result['true_shape']})"]
    for o in result["observers"]:
        if o["truths"] is None:
            lines.append(f"  {o['sensor']}: saw no object (missing observer)")
        else:
            t = ", ".join(f"{h} {v:.3f}" for h, v in o["truths"].items())
            lines.append(f"  {o['sensor']}: {o['points']} points, reliability "
                         f"{o['reliability']:.3f}, truths {t}")
    lines.append(f"decision: {result['decision'] or 'none'} ({result['shape'] or '-'}), "
                 f"outcome {result['outcome']}, step {result['step'] or '-'}")
    return "\n".join(lines)


def _write(folder: Path, scene, observations, result: dict) -> None:
    from cli.atomic import atomic_write_text
    from cli.study import report

    folder.mkdir(parents=True, exist_ok=True)
    report.plot_depth([o.view for o in observations], folder / "depth.png")
    report.plot_fits(observations, folder / "fit.png", scene.solid)
    atomic_write_text(folder / "sense.json", json.dumps(result, indent=2) + "\n")
    report.write_sense_report(result, folder)
