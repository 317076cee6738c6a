"""``dsmt-grasp check NET``: analyse a decision net (SPEC sections 6 and 7).

A thin layer over :func:`petri.analysis.check` with the application's sampler of fused
masses (:class:`cli.pipeline.sampler.FusedMassSampler`; the net's other inputs uniform on [0, 1]): structure, the control skeleton's
reachability, boundedness and dead ends, conflicts without priority, and, over the samples,
that every input ends in exactly one outcome and every transition is enabled by some input.
Exit status 0: no finding; 1: findings (printed, with a counterexample input); 2: the net
does not load or a flag is bad.
"""
from __future__ import annotations

import argparse

from cli.argtypes import number_flag
from cli.netref import add_net_argument
from cli.errors import UsageError

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "check"
HELP = "analyse a net: structure, reachability, dead ends, conflicts, and sampled inputs"
EXAMPLE = ("  dsmt-grasp check decision\n"
           "  dsmt-grasp check my_net.yaml --samples 20000 --seed 7 --json")


_count = number_flag(integer=True, low=0)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_argument(parser)
    parser.add_argument("--samples", metavar="N", type=_count, default=2000,
                        help="random inputs to run after the edge cases (default 2000; 0 = no sampling)")
    parser.add_argument("--seed", metavar="S", type=int, default=0, help="seed of the sampler (default 0)")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("-v", "--verbose", action="store_true",
                        help="also print the warnings (e.g. structural conflicts no sample made real)")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[],
                        help="override a param for the sampled runs (the net's, or c_total/c_pair); repeatable")
    from cli.pipeline.params import add_frame_argument

    add_frame_argument(parser)
    parser.add_argument("--params", metavar="FILE", action="append", default=[],
                        help="a YAML file NAME: VALUE with several params (--param wins)")


def run(args: argparse.Namespace) -> int:
    import petri
    from petri.analysis import check
    from petri.sampling import input_ranges

    from cli.netref import load_net
    from cli.pipeline.params import NEUTRO_PARAMS, check_ranges, collect, validate
    from cli.pipeline.sampler import FusedMassSampler

    from cli.netref import STDIN, binder_for, resolve
    from cli.pipeline.frame import frame_next_to, load

    net = load_net(args.net, args.frame)
    binder = binder_for(None if args.net == STDIN else resolve(args.net), args.frame)
    beside = None if args.net == STDIN else frame_next_to(resolve(args.net))
    spec = load(args.frame if args.frame is not None else beside)
    machine = petri.compile(net, binder=binder)
    net_params = dict(machine.params)
    params = validate(collect(args.param, args.params), list(net_params) + list(NEUTRO_PARAMS))
    overrides = {k: v for k, v in params.items() if k in net_params}
    check_ranges(overrides, machine)
    sampler = FusedMassSampler({**net_params, **params}, keys=machine.inputs,
                               ranges=input_ranges(machine.net), spec=spec)
    if args.samples == 0 or not sampler.reads_masses:
        sampler = None  # petri's own: each input uniform over its declared range
    report = check(net, sampler=sampler, samples=args.samples, seed=args.seed,
                   params=overrides or None, binder=binder)
    if report.load_error is not None:
        raise UsageError(f"net {args.net}: {report.load_error}")
    if args.json:
        print(report.dumps())
    else:
        lines = report.lines()
        if not args.verbose and report.warnings:
            lines = [ln for ln in lines if not ln.startswith("warning ")]
            lines.insert(len(report.findings),
                         f"({len(report.warnings)} warning(s) not shown; --verbose shows them)")
        print("\n".join(lines))
    return report.exit_status
