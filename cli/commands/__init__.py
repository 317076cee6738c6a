"""One module per ``dsmt-grasp`` command, each a thin layer over the Python API.

Every module defines ``NAME``, ``HELP`` (one line), ``EXAMPLE`` (shown in ``--help``),
``add_arguments(parser)`` and ``run(args) -> int`` (the exit status).
"""
from __future__ import annotations

import importlib

__all__ = ["COMMANDS", "load"]

# The order is the order of ``dsmt-grasp --help``.
COMMANDS = ("simulate", "decide", "stream", "fuse", "check", "render", "test", "export", "run",
            "statespace", "new-net", "sense", "match", "study", "calibrate", "bench")


def load(name: str):
    """Import the command module of ``name`` (``new-net`` lives in ``new_net``)."""
    return importlib.import_module(f"{__name__}.{name.replace('-', '_')}")
