"""Write the decision cascade of a frame as YAML nets (SPEC section 10; ``dsmt-grasp new-net``).

:func:`cascade_files` gives ``decision.yaml``, ``sub_p1.yaml``, ``sub_p2.yaml``,
``sub_p3.yaml`` and net tests that fire every transition, from the groups of
:func:`cli.pipeline.cascade.cascade`. The shipped nets are exactly what it writes for the
shipped frame (a test keeps them equal). Each argmax is the guard function
``argmax(eps, x0, x1, ...)`` (the 0-based index of the first value within ``eps`` of the
maximum, ``petri.guards``), so a guard reads as its stage does in SPEC section 5.

>>> files = cascade_files()
>>> sorted(files)[:3]
['decision.yaml', 'frame.yaml', 'sub_p1.yaml']
>>> print(files["sub_p1.yaml"].split("guard: ")[1].splitlines()[0])
argmax(eps, a_Sp, a_Pa, a_Cy) == 0 and a_Sp >= t_A - eps
"""
from __future__ import annotations

import json
import textwrap
from pathlib import Path

from cli.pipeline.cascade import Cascade, Member, cascade
from cli.pipeline.frame import FrameSpec, load

__all__ = ["cascade_files", "write_cascade", "NET_FILES", "PARAMS"]

#: The nets of a cascade, in the order they are written.
NET_FILES = ("decision.yaml", "sub_p1.yaml", "sub_p2.yaml", "sub_p3.yaml")

#: SPEC section 5's params: (name, default, min, max, doc), the same for every frame.
PARAMS = (
    ("hold", 0.25, 0, 1, "gate: hold when m(Θ) >= hold"),
    ("t_A", 0.3, 0, 1, "sub_p1 threshold on the largest partial contradiction"),
    ("t_B", 0.3, 0, 1, "sub_p2 threshold on the largest contradiction"),
    ("t_C", 0.3, 0, 1, "sub_p3 threshold on the largest uncertainty (strict)"),
    ("eps", 1.0e-12, 0, 0.01, "values within eps are equal (SPEC section 5)"),
)


def _folded(text: str, indent: str = "  ", width: int = 96) -> list[str]:
    """``text`` as the lines of a folded block scalar (``>-``: YAML joins them with spaces)."""
    return [indent + line for line in textwrap.wrap(text, width - len(indent),
                                                      break_long_words=False,
                                                      break_on_hyphens=False)]


def _q(text: str) -> str:
    """A YAML double-quoted scalar (JSON's string syntax is valid YAML)."""
    return json.dumps(text, ensure_ascii=False)


def _number(x: float) -> str:
    """A float as YAML 1.1 reads it back as a float (``1.0e-12``, not ``1e-12``)."""
    text = repr(float(x))
    mantissa, e, exp = text.partition("e")
    if e and "." not in mantissa:
        text = f"{mantissa}.0e{exp}"
    return text


def _params(names: tuple[str, ...], theta: str) -> list[str]:
    out = ["params:"]
    for name, default, lo, hi, doc in PARAMS:
        if name in names:
            out.append(f"  {name}: {{default: {_number(default)}, min: {lo}, max: {hi}, "
                       f"doc: {_q(doc.replace('Θ', theta))}}}")
    return out


def _reads(members: list[tuple[str, str, str]]) -> list[str]:
    out = ["reads:"]
    width = max((len(f"{r}: m({e})") for r, e, _ in members), default=0)
    for read, element, note in members:
        text = f"  {read}: m({element})"
        out.append(f"{text.ljust(width + 2)}  # {note}" if note else text)
    return out


def _argmax(members: tuple[Member, ...], k: int) -> str:
    return f"argmax(eps, {', '.join(m.read for m in members)}) == {k}"


def _transition(tid: str, doc: str, inp: str, out: str, guard: str | None = None,
                stage: str | None = None, priority: int | None = None) -> list[str]:
    lines = [f"  - id: {tid}"]
    if stage:
        lines.append(f"    stage: {stage}")
    lines += [f"    doc: {_q(doc)}", f"    in: [{inp}]", f"    out: [{out}]"]
    if priority is not None:
        lines.append(f"    priority: {priority}")
    if guard is not None:
        if len(guard) + 11 > 96 or "\n" in guard:
            lines.append("    guard: >-")
            for part in guard.split("\n"):
                lines += _folded(part, "      ")
        else:
            lines.append(f"    guard: {guard}")
    return lines


def _header(spec: FrameSpec) -> list[str]:
    return [f"# Written by `dsmt-grasp new-net` from the frame {spec.label!r} "
            f"({', '.join(spec.ids)}); SPEC section 10.",
            "# Edit the frame file and write the nets again rather than editing them by hand."]


def _places(spec: FrameSpec, entry: str, passed: str, decided: str) -> list[str]:
    out = ["places:", f"  enter: {{doc: {_q(entry)}}}"]
    out += [f"  {h}: {{doc: {_q(f'decided {spec.name_of(h)}')}}}" for h in spec.ids]
    out.append(f"  pass: {{doc: {_q(passed)}}}")
    return out


def _decision(c: Cascade) -> str:
    s = c.spec
    theta = s.theta
    ids = ", ".join(s.ids)
    lines = _header(s) + [
        "net: decision",
        "doc: >-",
        *_folded(f"The grasp decision cascade (paper Figure 4; SPEC sections 5 and 10) for the "
                 f"frame {{{ids}}}. The gate holds when the total ignorance m({theta}) reaches "
                 "`hold` (too uncertain: the hand keeps its previous decision); otherwise the "
                 "token goes through sub_p1 (partial contradictions, Figure 5), sub_p2 "
                 "(contradictions, Figure 6) and sub_p3 (uncertainties, Figure 7); each stage "
                 "that does not decide passes it on, and the certainty stage D decides by argmax "
                 "of the singletons. All masses are the fused ones. Params form one namespace "
                 "with the sub-nets'."),
    ]
    lines += _params(("hold", "t_A", "t_B", "t_C", "eps"), theta)
    lines += _reads([("theta", theta, "total ignorance")]
                    + [(m.read, m.element, "certainties D" if i == 0 else "")
                       for i, m in enumerate(c.D)])
    lines += ["places:", "  start: {tokens: 1, doc: one token per decision}",
              "  p1: {doc: entry of sub_p1}", "  p2: {doc: entry of sub_p2}",
              "  p3: {doc: entry of sub_p3}", "  pD: {doc: entry of the certainty stage D}",
              "  hold: {outcome: hold, doc: too uncertain; keep the previous decision}"]
    lines += [f"  {h}: {{outcome: {h}, doc: {_q(s.name_of(h))}}}" for h in s.ids]
    lines.append("transitions:")
    lines += _transition("gate_hold", "The total ignorance reaches the hold threshold; do not "
                         "decide.", "start", "hold", "theta >= hold - eps", stage="gate")
    lines += _transition("gate_pass", "The total ignorance is below the hold threshold; go on "
                         "to the cascade.", "start", "p1", "theta < hold - eps")
    binds = ", ".join(f"{h}: {h}" for h in s.ids)
    for sub, entry, after, doc in (
            ("sub_p1", "p1", "p2", "Partial contradictions (paper Figure 5)."),
            ("sub_p2", "p2", "p3", "Contradictions between two certainties (paper Figure 6)."),
            ("sub_p3", "p3", "pD", "Uncertainties between two certainties (paper Figure 7).")):
        lines += [f"  - id: {sub}", f"    doc: {_q(doc)}", f"    subnet: {sub}",
                  f"    bind: {{enter: {entry}, {binds}, pass: {after}}}"]
    for k, m in enumerate(c.D):
        lines += _transition(f"D_{m.hypothesis}", f"m({m.hypothesis}) is the largest certainty"
                             f"{' (first in order)' if k == 0 else ', the first in order'}.",
                             "pD", m.hypothesis, _argmax(c.D, k), stage="D")
    return "\n".join(lines) + "\n"


def _sub_p1(c: Cascade) -> str:
    s = c.spec
    labels = ", ".join(m.label for m in c.A) or "none for two hypotheses"
    lines = _header(s) + [
        "net: sub_p1",
        "doc: >-",
        *_folded("Stage 1 of the cascade, partial contradictions (paper Figure 5; SPEC section "
                 f"10, sub_p1). k = argmax of A = ({labels}), the first in this order within eps "
                 "of the maximum; when A_k >= t_A the object is the hypothesis of k, otherwise "
                 "the token passes on to sub_p2."),
        f"ports: {{in: [enter], out: [{', '.join(s.ids)}, pass]}}",
    ]
    lines += _params(("t_A", "eps"), s.theta)
    lines += (_reads([(m.read, m.label, "partial contradictions A" if i == 0 else "")
                      for i, m in enumerate(c.A)]) if c.A else ["reads: {}"])
    lines += _places(s, "the token arrives here from the gate",
                     "no partial contradiction reaches t_A; go on to sub_p2", "")
    lines.append("transitions:")
    for k, m in enumerate(c.A):
        tid = f"A_{m.read[2:]}"
        lines += _transition(tid, f"{m.label} is the largest partial contradiction (the first "
                             f"in order) and reaches t_A.", "enter", m.hypothesis,
                             f"{_argmax(c.A, k)} and {m.read} >= t_A - eps", stage="sub_p1")
    lines += _transition("pass", "No decider is enabled (the largest partial contradiction is "
                         "below t_A); pass on.", "enter", "pass", priority=1)
    return "\n".join(lines) + "\n"


def _pair_stage(c: Cascade, stage: str) -> str:
    s = c.spec
    two = stage == "sub_p2"
    group = c.B if two else c.C
    what = "contradictions" if two else "uncertainties"
    t, cmp, at = ("t_B", ">=", "-") if two else ("t_C", ">", "+")
    lines = _header(s) + [
        f"net: {stage}",
        "doc: >-",
        *_folded(f"Stage {2 if two else 3} of the cascade, {what} between two certainties "
                 f"(paper Figure {6 if two else 7}; SPEC section 10, {stage}). (x, y) = argmax of "
                 f"{'B' if two else 'C'} = ({', '.join(m.label for m in group)}), the first in "
                 f"this order within eps of the maximum; when it "
                 f"{'reaches' if two else 'exceeds'} {t}, x wins when "
                 + ("s(x) > s(y), s(z) = m(z) plus the uncertainties z shares with the other "
                    "hypotheses;" if two else "m(x) > m(y);")
                 + " otherwise y (a tie goes to the second, as in the paper's \"otherwise\"). "
                 f"Otherwise the token passes on to {'sub_p3' if two else 'the certainty stage D'}."),
        f"ports: {{in: [enter], out: [{', '.join(s.ids)}, pass]}}",
    ]
    lines += _params((t, "eps"), s.theta)
    reads = [(m.read, m.element, f"{what} {'B' if two else 'C'}" if i == 0 else "")
             for i, m in enumerate(group)]
    reads += [(m.read, m.element, "certainties D" if i == 0 else "") for i, m in enumerate(c.D)]
    if two:
        reads += [(m.read, m.element, "uncertainties C" if i == 0 else "")
                  for i, m in enumerate(c.C)]
    lines += _reads(reads)
    lines += _places(s, f"the token arrives here from {'sub_p1' if two else 'sub_p2'}",
                     f"no {what[:-3] + 'y' if not two else 'contradiction'} "
                     f"{'reaches' if two else 'exceeds'} {t}; go on to "
                     f"{'sub_p3' if two else 'the certainty stage D'}", "")
    lines.append("transitions:")
    for k, m in enumerate(group):
        x, y = m.pair  # type: ignore[misc]
        name = m.read[2:]
        if two:
            sx, sy = " + ".join(c.support(x, m.pair)), " + ".join(c.support(y, m.pair))
            why = "support"
        else:
            sx, sy = f"d_{x}", f"d_{y}"
            why = "certainty"
        head = f"{_argmax(group, k)} and {m.read} {cmp} {t} {at} eps"
        lines += _transition(f"{name}_to_{x}", f"{m.label} is the largest {what[:-1] if two else 'uncertainty'} "
                             f"and {'reaches' if two else 'exceeds'} {t}; {x} has more {why} "
                             f"than {y}.", "enter", x, f"{head}\nand {sx} > {sy} + eps",
                             stage=stage)
        lines += _transition(f"{name}_to_{y}", f"{m.label} is the largest {what[:-1] if two else 'uncertainty'} "
                             f"and {'reaches' if two else 'exceeds'} {t}; {x} has no more {why} "
                             f"than {y}.", "enter", y, f"{head}\nand {sx} <= {sy} + eps",
                             stage=stage)
    lines += _transition("pass", f"No decider is enabled (the largest {what[:-3] + 'y' if not two else 'contradiction'} "
                         f"is {'below' if two else 'not above'} {t}); pass on.", "enter", "pass",
                         priority=1)
    return "\n".join(lines) + "\n"


def _test_file(net: str, header: str, cases: list[tuple]) -> str:
    lines = [f"# {header}", "# Written by `dsmt-grasp new-net`: every transition fires in some case.",
             f"net: ../{net}.yaml", "binder: dsmt", "cases:"]
    for name, inputs, outcome, fired, *params in cases:
        shown = ", ".join(f"{_q(f'm({k})')}: {v!r}" for k, v in inputs.items())
        lines += [f"  - name: {_q(name)}", f"    inputs: {{{shown}}}"]
        if params and params[0]:
            lines.append(f"    params: {{{', '.join(f'{k}: {v!r}' for k, v in params[0].items())}}}")
        lines += [f"    outcome: {outcome}", f"    fired: [{', '.join(fired)}]"]
    return "\n".join(lines) + "\n"


def _tests(c: Cascade) -> dict[str, str]:
    s = c.spec
    gate = ["decision/gate_pass"]
    passes = {"sub_p1": "decision/sub_p1/pass", "sub_p2": "decision/sub_p2/pass",
              "sub_p3": "decision/sub_p3/pass"}
    dec: list = [("the total ignorance at hold holds", {s.theta: 1.0}, "hold", ["decision/gate_hold"])]
    for m in c.D:
        dec.append((f"a certainty of {m.hypothesis} alone decides {m.hypothesis} in D",
                    {m.element: 1.0}, m.hypothesis,
                    gate + list(passes.values()) + [f"decision/D_{m.hypothesis}"]))
    for m in c.A:
        dec.append((f"{m.label} decides {m.hypothesis} in sub_p1", {m.element: 1.0},
                    m.hypothesis, gate + [f"decision/sub_p1/A_{m.read[2:]}"]))
    for stage, group in (("sub_p2", c.B), ("sub_p3", c.C)):
        before = [passes["sub_p1"]] + ([passes["sub_p2"]] if stage == "sub_p3" else [])
        for m in group:
            for z in m.pair:  # type: ignore[union-attr]
                inputs = {m.element: 0.5, z: 0.3}
                params = {}
                if m.element == s.theta:  # two hypotheses: their union is Θ, which the gate reads
                    params = {"hold": 0.9}
                dec.append((f"{m.label} with more for {z} decides {z} in {stage}", inputs, z,
                            gate + before + [f"decision/{stage}/{m.read[2:]}_to_{z}"], params))
    p1 = [(f"{m.label} is the largest and reaches t_A -> {m.hypothesis}", {m.element: 0.5},
           m.hypothesis, [f"sub_p1/A_{m.read[2:]}"]) for m in c.A]
    p1.append(("nothing reaches t_A: pass on", {}, "pass", ["sub_p1/pass"]))
    files = {"tests/test_decision.yaml": _test_file("decision", "Net tests of the cascade "
                                                    "(SPEC section 10).", dec),
             "tests/test_sub_p1.yaml": _test_file("sub_p1", "Net tests of sub_p1, partial "
                                                  "contradictions.", p1)}
    for stage, group, what in (("sub_p2", c.B, "contradictions"), ("sub_p3", c.C, "uncertainties")):
        cases = []
        for m in group:
            x, y = m.pair  # type: ignore[misc]
            cases.append((f"{m.label} with more for {x} -> {x}", {m.element: 0.5, x: 0.3}, x,
                          [f"{stage}/{m.read[2:]}_to_{x}"]))
            cases.append((f"{m.label} with more for {y} -> {y}", {m.element: 0.5, y: 0.3}, y,
                          [f"{stage}/{m.read[2:]}_to_{y}"]))
        cases.append(("nothing reaches the threshold: pass on", {}, "pass", [f"{stage}/pass"]))
        files[f"tests/test_{stage}.yaml"] = _test_file(stage, f"Net tests of {stage}, {what}.",
                                                       cases)
    return files


def cascade_files(spec: FrameSpec | None = None) -> dict[str, str]:
    """File name (relative to the output folder) -> text, for the frame ``spec`` (default
    the shipped one): the four nets, their tests and ``frame.yaml``."""
    spec = spec or load()
    c = cascade(spec)
    files = {"decision.yaml": _decision(c), "sub_p1.yaml": _sub_p1(c),
             "sub_p2.yaml": _pair_stage(c, "sub_p2"), "sub_p3.yaml": _pair_stage(c, "sub_p3")}
    files.update(_tests(c))
    files["frame.yaml"] = spec.to_yaml()
    return files


def write_cascade(spec: FrameSpec, out: str | Path) -> list[Path]:
    """Write :func:`cascade_files` into the folder ``out`` (made if needed), every file
    atomically; returns the paths written."""
    from cli.atomic import atomic_write_text

    folder = Path(out)
    (folder / "tests").mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in cascade_files(spec).items():
        atomic_write_text(folder / name, text)
        written.append(folder / name)
    return written
