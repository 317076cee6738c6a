"""``dsmt-grasp test [PATH ...]``: run YAML net tests (SPEC section 6).

A thin layer over :func:`petri.testing.run_paths`. Without PATH it runs the shipped tests in
``nets/tests``. It prints each case (``PASS``/``FAIL`` with expected vs got), then
``N passed, M failed`` and ``K/T transitions fired``. Exit status 0 when all pass, 1 when a
case fails or a test file is invalid, 2 when a PATH does not exist or holds no test.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import nets
from cli.errors import CliError

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "test"
HELP = "run YAML net tests (default: the shipped tests in nets/tests)"
EXAMPLE = "  dsmt-grasp test\n  dsmt-grasp test nets/tests/test_sub_p2.yaml my_tests/"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from cli.pipeline.params import add_frame_argument

    parser.add_argument("paths", nargs="*", metavar="PATH",
                        help="test files (test_*.yaml) or folders holding them (default: the shipped tests)")
    add_frame_argument(parser)


def run(args: argparse.Namespace) -> int:
    from petri.testing import find_test_files, run_paths

    if "-" in args.paths:
        raise CliError("test: '-' (stdin) is not taken: a net test finds its net beside its own "
                       "file; expected test files (test_*.yaml) or folders")
    paths = [Path(p) for p in args.paths] or [nets.DIRECTORY / "tests"]
    for p in paths:
        if not p.exists():
            raise CliError(f"test path {p}: no such file or folder")
    if not find_test_files(paths):
        raise CliError(f"no net tests (test_*.yaml) in {', '.join(map(str, paths))}")
    summary = run_paths(paths)   # shipped names come from the petri.nets entry point
    print(summary.format())
    return summary.exit_status
