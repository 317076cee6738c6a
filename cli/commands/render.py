"""``dsmt-grasp render NET [-o FILE]``: a Graphviz picture of a net (SPEC section 6).

A thin layer over :func:`petri.render.render_net`. The format follows FILE's extension
(``.svg``, ``.png``, ``.pdf``, ``.dot``); the default is NET's name with ``.svg`` in the current
folder; ``-o -`` prints the DOT source; NET ``-`` reads the net from stdin. Files are written
atomically; the extension and Graphviz's ``dot`` are checked first.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cli.errors import EXIT_OK
from cli.pipeline.params import add_frame_argument
from cli.netref import STDIN, add_net_argument, load_net, resolve
from cli.tracepic import write_picture

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "render"
HELP = "draw a net with Graphviz (sub-nets as clusters, guards as labels, data places apart)"
EXAMPLE = ("  dsmt-grasp render decision -o decision.svg\n"
           "  dsmt-grasp render nets/sub_p2.yaml -o - | dot -Tpng > sub_p2.png\n"
           "  cat my_net.yaml | dsmt-grasp render - -o my_net.svg")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_argument(parser)
    add_frame_argument(parser)
    parser.add_argument("-o", "--output", metavar="FILE",
                        help="the picture to write: .svg, .png, .pdf or .dot (default NET.svg; '-' = DOT on stdout)")


def run(args: argparse.Namespace) -> int:
    from petri.render import render_net

    net = load_net(args.net, args.frame)
    graph = render_net(net)
    if args.output == "-":
        sys.stdout.write(graph.source)
        return EXIT_OK
    if args.output:
        target, flag = Path(args.output), "-o"
    else:  # NET.svg; a net from stdin is named by its ``net:``
        stem = net.name if args.net == STDIN else resolve(args.net).stem
        target, flag = Path(f"{stem}.svg"), None
    write_picture(graph, target, flag=flag)
    print(f"wrote {target}", file=sys.stderr)
    return EXIT_OK
