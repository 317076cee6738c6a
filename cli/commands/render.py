"""``dsmt-grasp render NET [-o FILE]``: a Graphviz picture of a net (SPEC section 6).

A thin layer over :func:`petri.render.render_net`: the params with their values and a legend
are drawn; the dashed read arcs (data place -> guard) only with ``--read-arcs``; ``--collapse``
draws every sub-net (or the named ones) as one box. The format follows FILE's extension
(``.svg``, ``.png``, ``.pdf``, ``.dot``); the default is NET's name with ``.svg`` in the current
folder; ``-o -`` prints the DOT source; NET ``-`` reads the net from stdin. Files are written
atomically; the extension and Graphviz's ``dot`` are checked first.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cli.atomic import refuse_same_file
from cli.errors import EXIT_OK, UsageError
from cli.pipeline.params import add_frame_argument
from cli.netref import STDIN, add_net_argument, load_net, resolve
from cli.report.tracepic import write_picture

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "render"
HELP = "draw a net with Graphviz (sub-nets as clusters, guards as labels, data places and params apart)"
EXAMPLE = ("  dsmt-grasp render decision -o decision.svg\n"
           "  dsmt-grasp render decision --collapse -o overview.svg       # one box per sub-net\n"
           "  dsmt-grasp render sub_p2 --read-arcs -o sub_p2.svg         # with the dashed read arcs\n"
           "  dsmt-grasp render nets/sub_p2.yaml -o - | dot -Tpng > sub_p2.png\n"
           "  cat my_net.yaml | dsmt-grasp render - -o my_net.svg")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_argument(parser)
    add_frame_argument(parser)
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="the picture to write: .svg, .png, .pdf or .dot (default NET.svg; '-' = DOT on stdout)")
    parser.add_argument("--read-arcs", action="store_true",
                        help="draw the dashed arcs from each data place to the guards that read it")
    parser.add_argument("--collapse", metavar="SUBNET", nargs="*", default=None,
                        help="draw sub-nets as one box each: all of them, or the ones named "
                             "(paths such as sub_p2)")


def run(args: argparse.Namespace) -> int:
    from petri.render import RenderError, render_net

    net = load_net(args.net, args.frame)
    collapse = False if args.collapse is None else (args.collapse or True)
    try:
        graph = render_net(net, show_reads=args.read_arcs, collapse=collapse)
    except RenderError as exc:
        raise UsageError(f"render: --collapse: {exc}") from None
    if args.output == "-":
        sys.stdout.write(graph.source)
        return EXIT_OK
    if args.output:
        target, flag = Path(args.output), "-o"
        if args.net != STDIN:
            refuse_same_file(args.output, "-o", [("NET", resolve(args.net))])
    else:  # NET.svg; a net from stdin is named by its ``net:``
        stem = net.name if args.net == STDIN else resolve(args.net).stem
        target, flag = Path(f"{stem}.svg"), None
    write_picture(graph, target, flag=flag)
    print(f"wrote {target}", file=sys.stderr)
    return EXIT_OK
