"""``dsmt-grasp statespace NET``: the reachability graph of a net for given inputs (SPEC section 9).

A thin layer over :func:`petri.statespace.statespace`: ``--value`` binds data places (absent
ones count 0), ``--param`` overrides params; together they fix every guard. Prints states,
edges, deadlocks, dead transitions, bounds, safeness and reversibility (``--json``: the keys
of SPEC section 9, plus ``p_invariants``/``t_invariants`` in the text form). ``--graph``
writes the graph as DOT, JSON or GraphML (by suffix). Exit status 0 whenever an answer was
computed (an unbounded net and a cut search are answers); 2 for bad input or ``--graph`` of
an unbounded net.
"""
from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from cli.argtypes import number_flag
from cli.errors import EXIT_OK, CliError, UsageError
from cli.netref import add_net_run_arguments

if TYPE_CHECKING:
    from petri.statespace import StateSpace

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run"]

NAME = "statespace"
HELP = "explore a net's reachability graph: states, edges, deadlocks, bounds, invariants"
EXAMPLE = ("  dsmt-grasp statespace docs/examples/nets/mutex.yaml\n"
           "  dsmt-grasp statespace docs/examples/nets/kanban.yaml --json\n"
           "  dsmt-grasp statespace thermostat.yaml --value temp=30 --graph space.dot")

_count = number_flag(integer=True, low=1, high=2**31 - 1)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_net_run_arguments(parser, "the value of a data place (input key); repeatable; absent ones count 0")
    parser.add_argument("--max-states", metavar="N", type=_count, default=10_000_000,
                        help="stop after N states (default 10000000); the counts are then lower bounds")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--graph", metavar="FILE",
                        help="write the graph: FILE.dot, FILE.json or FILE.graphml ('-' = DOT on stdout)")


def _values(items: list[str]) -> dict[str, float]:
    from cli.pipeline.params import parse_assignments

    try:
        return parse_assignments(items)
    except CliError as exc:
        raise UsageError(str(exc).replace("param", "value", 1)) from None


def _word(value: bool | None) -> str:
    return "unknown" if value is None else ("yes" if value else "no")


def _summary(space: StateSpace) -> list[str]:
    """The text form of a state space (names without the net's), before the invariants."""
    cut = len(space.net) + 1
    if space.bounded is False:
        head = f"{space.net}: unbounded: {', '.join(space.unbounded_places)} grow without bound"
    else:
        lower = "" if space.complete else " (at least: --max-states cut the search)"
        head = f"{space.net}: {space.states:,} states, {space.edges:,} edges{lower}"
    out = [head, f"deadlocks: {space.deadlocks:,}", "dead transitions: "
           + (", ".join(t[cut:] for t in space.dead_transitions) or "none")]
    if space.bounded is not False:
        out.append(f"bounded: {_word(space.bounded)}, safe: {_word(space.safe)}, "
                   f"reversible: {_word(space.reversible)}")
    out.append("bounds: " + ", ".join(f"{p[cut:]} {'ω' if b is None else b}"
                                       for p, b in space.bounds.items()))
    return out


def run(args: argparse.Namespace) -> int:
    import petri
    from petri.invariants import InvariantLimit, invariant_text, p_invariants, t_invariants
    from petri.statespace import statespace

    from cli.commands.export import write_text_output
    from cli.netref import load_net
    from cli.pipeline.params import collect, validate

    net = load_net(args.net, args.frame)
    flat = petri.flatten(net) if isinstance(net, petri.Net) else net
    machine = petri.compile(flat)
    params = validate(collect(args.param, args.params), list(machine.params))
    values = _values(args.value)
    unknown = [k for k in values if k not in machine.inputs]
    if unknown:
        raise UsageError(f"--value {unknown[0]}: the net reads no such input; expected one of: "
                         f"{', '.join(machine.inputs) or '(none: the net reads no input)'}")
    if args.graph:
        suffix = args.graph.rsplit(".", 1)[-1].lower() if "." in args.graph else ""
        if args.graph != "-" and suffix not in ("dot", "gv", "json", "graphml"):
            raise UsageError(f"--graph {args.graph}: unknown format; expected FILE.dot, "
                             "FILE.json or FILE.graphml")
    try:  # the guards' values from the machine compiled above (statespace would compile again)
        mask = machine.guard_values({k: values.get(k, 0.0) for k in machine.inputs}, params or None)
        space = statespace(flat, mask=[int(g) for g in mask], max_states=args.max_states,
                           keep_graph=bool(args.graph))
    except petri.PetriError as exc:
        raise UsageError(f"net {args.net}: {exc}") from None
    if args.graph and space.bounded is False:
        raise UsageError(f"--graph {args.graph}: the net is unbounded "
                         f"({', '.join(space.unbounded_places)} grow without bound): "
                         "its reachability graph is infinite")
    try:
        pinv = [invariant_text(y, {p: pl.tokens for p, pl in flat.places.items()})
                for y in p_invariants(flat)]
        prefix = len(flat.name) + 1
        tinv = [invariant_text({t[prefix:]: n for t, n in x.items()}) for x in t_invariants(flat)]
    except InvariantLimit as exc:
        pinv = tinv = None
        note = str(exc)
    else:
        note = None
    if args.json:
        out = space.to_json()
        out["p_invariants"] = pinv
        out["t_invariants"] = tinv
        print(json.dumps(out))
    else:
        lines = _summary(space)
        if pinv is None:
            lines.append(f"invariants: not computed ({note})")
        else:
            lines += [f"P-invariant: {text}" for text in pinv] or ["P-invariants: none"]
            lines += [f"T-invariant: {text}" for text in tinv] or ["T-invariants: none"]
        print("\n".join(lines))
    if args.graph:
        text = space.write_graph(args.graph if args.graph != "-" else "graph.dot")
        write_text_output(args.graph, text, "--graph")
    return EXIT_OK
