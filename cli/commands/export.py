"""``dsmt-grasp export NET --pnml FILE``: the net as a PNML place/transition net (SPEC section 6).

A thin layer over :func:`petri.pnml.to_pnml`; the file is written atomically (``-`` = stdout).
"""
from __future__ import annotations

import argparse
import sys

from cli.atomic import atomic_write_text, refuse_same_file
from cli.errors import EXIT_OK, CliError
from cli.pipeline.params import add_frame_argument
from cli.netref import STDIN, add_net_argument, load_net, resolve

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "write_text_output"]

NAME = "export"
HELP = "export a net as PNML (ISO/IEC 15909-2 place/transition net) for other Petri-net tools"
EXAMPLE = ("  dsmt-grasp export decision --pnml decision.pnml\n"
           "  cat my_net.yaml | dsmt-grasp export - --pnml -")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_argument(parser)
    add_frame_argument(parser)
    parser.add_argument("--pnml", metavar="FILE", required=True, help="the PNML file to write ('-' = stdout)")


def run(args: argparse.Namespace) -> int:
    from petri.pnml import to_pnml

    if args.net != STDIN:
        refuse_same_file(args.pnml, "--pnml", [("NET", resolve(args.net))])
    write_text_output(args.pnml, to_pnml(load_net(args.net, args.frame)), "--pnml")
    return EXIT_OK


def write_text_output(target: str, text: str, flag: str) -> None:
    """``text`` to stdout (``-``, with a final newline) or atomically to the file ``target``
    (then ``wrote FILE`` on stderr); a file that cannot be written is one line naming
    ``flag``."""
    if target == "-":
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    try:
        atomic_write_text(target, text)
    except OSError as exc:
        raise CliError(f"{flag} {target}: cannot write: {exc.strerror or exc}") from None
    print(f"wrote {target}", file=sys.stderr)
