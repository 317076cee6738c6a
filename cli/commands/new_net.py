"""``dsmt-grasp new-net --frame FRAME.yaml --out DIR``: write the decision cascade of a frame
(SPEC section 10).

A thin layer over :func:`cli.pipeline.netgen.write_cascade`: ``DIR/decision.yaml``,
``sub_p1.yaml``, ``sub_p2.yaml``, ``sub_p3.yaml``, net tests firing every transition
(``DIR/tests/test_*.yaml``) and a copy of the frame (``DIR/frame.yaml``, which commands and net
tests then find beside the nets). Every file is written atomically.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cli.errors import EXIT_OK, CliError, UsageError

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "new-net"
HELP = "write the decision cascade (gate, sub_p1, sub_p2, sub_p3, D) and its net tests for a frame"
EXAMPLE = ("  dsmt-grasp new-net --frame docs/examples/four-shapes/frame.yaml --out my-nets\n"
           "  dsmt-grasp test my-nets/tests && dsmt-grasp check my-nets/decision.yaml\n"
           "  dsmt-grasp decide --net my-nets/decision.yaml --obs 0.9,0.1,0.2,0.3 --obs 0.8,0.2,0.1,0.1")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--frame", metavar="FRAME.yaml", required=True,
                        help="the frame file: hypotheses (id, name, grasp), optional pairs and tasks")
    parser.add_argument("--out", metavar="DIR", required=True,
                        help="the folder to write the nets, their tests and frame.yaml into (made if needed)")


def run(args: argparse.Namespace) -> int:
    from cli.pipeline.frame import load
    from cli.pipeline.netgen import write_cascade

    spec = load(args.frame)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"new-net: --out {out}: exists and is not a folder")
    try:
        written = write_cascade(spec, out)
    except OSError as exc:
        raise CliError(f"new-net: --out {out}: cannot write: {exc.strerror or exc}") from None
    print(f"new-net: {spec.n} hypotheses ({', '.join(spec.ids)}) -> {out}/ "
          f"({', '.join(str(p.relative_to(out)) for p in written)})", file=sys.stderr)
    return EXIT_OK
