"""``dsmt-grasp fuse``: the command-line face of the ``dsmt`` library (SPEC sections 3, 4, 7).

Two modes:

* ``--mass JSON|FILE`` (repeatable, one per source; ``-`` = stdin) fuses given masses with
  ``--rule`` on ``--model`` plus the ``--empty`` constraints and prints the fused masses;
* ``--obs T1,T2,...`` (repeatable, one per observer; ``null`` for a missing one) runs the
  neutrosophication of SPEC section 3 (``--param c_total=..``, ``c_pair``) and then the fusion,
  and prints the observers' and the fused masses.

Masses are keyed by canonical element expressions and list every non-empty element of the
rule's target model, zeros included (``--focal`` keeps only the non-zero ones). The free
model's hyper-power set is listed for n <= 5 only: for n > 5 (free or hybrid target) the
output is the focal elements, as with ``--focal``, with a note on stderr.
"""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from cli import argtypes
from cli.argtypes import number_flag
from cli.errors import EXIT_OK, CliError, UsageError
from cli.io.masses import mass_from_arg
from cli.pipeline.params import NEUTRO_PARAMS, collect, parse_reliability, validate
from dsmt import (RULES, DsmtError, Frame, Mass, combine, discount, models_for, neutrosophy,
                  obs_elements, target_elements)

#: The largest frame whose hyper-power set (the free model's elements) is listed.
LISTED_N = 5

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "parse_frame", "parse_truths",
           "format_table"]

NAME = "fuse"
HELP = "fuse masses (or observer truths) with a DSmT combination rule"
EXAMPLE = ("  dsmt-grasp fuse --obs 0.5008,0.5024,0.4984 --obs 0.4968,0.4952,0.504\n"
           "  dsmt-grasp fuse --rule pcr5 --mass '{\"Sp\": 0.6, \"Pa\": 0.4}' "
           "--mass '{\"Pa\": 0.7, \"Sp|Pa|Cy\": 0.3}' --json\n"
           "  dsmt-grasp fuse --rule hybrid --empty 'Sp&Pa' --mass m1.json --mass m2.json")

_MISSING = {"null", "none", "-"}


def parse_frame(text: str) -> Frame:
    """``--frame Sp,Pa,Cy`` -> a :class:`dsmt.Frame`; a value ending in ``.yaml``/``.yml`` is
    a frame file (SPEC section 10), whose ids are taken."""
    if text.lower().endswith((".yaml", ".yml")):
        from cli.pipeline.frame import load

        return load(text).frame
    try:
        return Frame(part.strip() for part in text.split(","))
    except DsmtError as exc:
        raise UsageError(f"--frame {text!r}: {exc}") from None


def parse_truths(text: str, frame: Frame, index: int) -> tuple[float, ...] | None:
    """``--obs T1,...,Tn`` -> the truths in frame order; ``null`` -> ``None`` (missing)."""
    try:
        return argtypes.parse_truths(text, frame.names)
    except ValueError as exc:
        raise UsageError(f"--obs #{index}: {exc}") from None


_tolerance = number_flag(low=0, high=1, high_open=True)


def _rule(text: str) -> str:
    if text not in RULES:
        raise argparse.ArgumentTypeError(f"unknown rule {text!r}; valid rules: {', '.join(RULES)}")
    return text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    source = parser.add_argument_group("what to fuse (one of)")
    source.add_argument("--mass", metavar="JSON|FILE", action="append", default=None,
                        help="one source's masses {ELEMENT: mass}: inline JSON, a JSON/YAML file, "
                             "'-' = stdin, or the output of 'fuse --json'; repeat per source")
    source.add_argument("--obs", metavar="T1,T2,...", action="append", default=None,
                        help="one observer's truths in [0, 1], in frame order; null for a "
                             "missing one; repeat per observer")
    parser.add_argument("--frame", metavar="H1,H2,...", default="Sp,Pa,Cy",
                        help="the hypotheses, in order (default Sp,Pa,Cy), or a frame file FRAME.yaml")
    parser.add_argument("--rule", metavar="R", type=_rule, default="paper",
                        help=f"fusion rule: {', '.join(RULES)} (default paper)")
    parser.add_argument("--model", choices=("free", "shafer"), default=None,
                        help="the model the sources live on (default shafer for dempster, pcr5, "
                             "pcr6; free otherwise)")
    parser.add_argument("--empty", metavar="EXPR", action="append", default=[],
                        help="declare an element empty (integrity constraint); repeatable")
    parser.add_argument("--reliability", metavar="A1,A2,...", type=parse_reliability,
                        default=None, help="one reliability in [0, 1] per source (Shafer "
                                           "discounting), e.g. 0.9,1")
    parser.add_argument("--param", metavar="NAME=VALUE", action="append", default=[],
                        help="neutrosophication param c_total or c_pair (with --obs); repeatable")
    parser.add_argument("--params", metavar="FILE", action="append", default=[],
                        help="a YAML file NAME: VALUE with c_total and/or c_pair")
    parser.add_argument("--tolerance", metavar="T", type=_tolerance, default=1e-6,
                        help="given masses must sum to 1 within T (default 1e-6)")
    parser.add_argument("--focal", action="store_true",
                        help="list only the elements with non-zero mass")
    parser.add_argument("--json", action="store_true",
                        help='print JSON: {"fused": {...}} (with --obs also "observers")')


def _sources(args: Any, frame: Frame) -> tuple[list[Mass | None], list[dict[str, float] | None]]:
    """The sources to fuse (None = missing observer) and, with --obs, the observers' masses."""
    if (args.mass is None) == (args.obs is None):
        raise UsageError("fuse: give the sources either as --mass JSON|FILE (repeatable) or as "
                         "--obs T1,T2,... (repeatable), not both and not neither")
    if args.mass is not None:
        if args.param or args.params:
            raise UsageError("fuse: --param and --params (c_total, c_pair) go with --obs")
        if sum(1 for m in args.mass if m == "-") > 1:
            raise UsageError("fuse: '-' (stdin) can give only one --mass")
        masses: list[Mass | None] = [
            mass_from_arg(frame, text, f"--mass #{i}", args.tolerance)
            for i, text in enumerate(args.mass, 1)]
        return masses, []
    params = validate(collect(args.param, args.params), NEUTRO_PARAMS)
    settings = {**NEUTRO_PARAMS, **params}
    truths = [parse_truths(text, frame, i) for i, text in enumerate(args.obs, 1)]
    masses = []
    try:
        for t in truths:
            masses.append(None if t is None else neutrosophy(
                frame, t, settings["c_total"], settings["c_pair"]))
    except DsmtError as exc:
        raise UsageError(f"fuse --obs: {exc}") from None
    elements = obs_elements(frame)
    return masses, [None if m is None else m.to_dict(elements) for m in masses]


def run(args: Any) -> int:
    frame = parse_frame(args.frame)
    masses, observers = _sources(args, frame)
    if args.reliability is not None:
        if len(args.reliability) != len(masses):
            raise UsageError(f"--reliability gives {len(args.reliability)} values for "
                             f"{len(masses)} sources; expected one per source")
        masses = [None if m is None else discount(m, a) for m, a in zip(masses, args.reliability)]
    present = [m for m in masses if m is not None] or [Mass.vacuous(frame)]
    try:
        fused = combine(present, args.rule, args.model, args.empty)
        focal = args.focal or _unlisted(frame, args)
        elements = None if focal else target_elements(frame, args.rule, args.model, args.empty)
    except DsmtError as exc:
        raise CliError(f"fuse --rule {args.rule}: {exc}") from None
    table = fused.to_dict() if elements is None else fused.to_dict(elements)
    if args.json:
        out: dict[str, Any] = {}
        if args.obs is not None:
            out["observers"] = observers
        out["fused"] = table
        print(json.dumps(out, ensure_ascii=False))
    else:
        print(format_table(table, observers if args.obs is not None else None,
                           f"{args.rule} on {fused.model}"))
    return EXIT_OK


def _unlisted(frame: Frame, args: Any) -> bool:
    """True (after a note on stderr) when the target model's elements are too many to list:
    a free or hybrid model of more than :data:`LISTED_N` hypotheses."""
    _, target = models_for(frame, args.rule, args.model, args.empty)
    if frame.n <= LISTED_N or target.is_exclusive:
        return False
    print(f"fuse: note: the {target} model of {frame.n} hypotheses has too many elements to "
          f"list (the hyper-power set is listed for n <= {LISTED_N}); printing the focal "
          "elements only, as with --focal", file=sys.stderr)
    return True


def format_table(fused: dict[str, float], observers: list[dict[str, float] | None] | None,
                 title: str) -> str:
    """An aligned table: one row per element, a column per observer (with --obs) and fused."""
    heads = ["element"]
    if observers is not None:
        heads += [f"obs{i}" for i in range(1, len(observers) + 1)]
    heads.append("fused")
    rows = [heads]
    for element, value in fused.items():
        row = [element]
        if observers is not None:
            for obs in observers:
                if obs is None:
                    row.append("-")
                else:
                    row.append(f"{obs[element]:.6f}" if element in obs else "")
        row.append(f"{value:.6f}")
        rows.append(row)
    widths = [max(len(r[c]) for r in rows) for c in range(len(heads))]
    lines = [f"# {title}"]
    for r in rows:
        cells = [r[0].ljust(widths[0])] + [r[c].rjust(widths[c]) for c in range(1, len(r))]
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)
