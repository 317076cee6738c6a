"""The landmarks of the paper's scenario (SPEC section 5; paper Section 6, Table 4, Figure 12),
each looked up in a run's timeline. A landmark whose frames the run does not have (it ends
before them, or its ``dt`` grid misses their times) is not checked: ``ok`` is ``None``.

>>> from cli.report.timeline import Timeline
>>> tl = Timeline((0.0, 0.01, 0.02), ("hold", "Sp", "Sp"), (None, "Sp", "Sp"), ("gate", "D", "D"))
>>> [lm.ok for lm in landmarks(tl)][:3]
[None, None, None]
>>> landmarks(tl)[0].status, landmarks(tl)[0].found
('n/a', 'no frame at 0.06 s in this run')
"""
from __future__ import annotations

from dataclasses import dataclass

from cli.report.timeline import Timeline

__all__ = ["Landmark", "landmarks", "SHAPES"]

def _shapes() -> dict[str, str]:
    from cli.pipeline.frame import load

    spec = load()
    return dict(zip(spec.ids, spec.names))


#: The shipped frame's shape names by id (``nets/frame.yaml``), whose scenario the landmarks are.
SHAPES = _shapes()


@dataclass(frozen=True)
class Landmark:
    """One landmark: its ``name``, what SPEC section 5 ``expected``, what this run ``found``,
    and ``ok``: whether it holds, ``None`` when the run has no frame to check it on."""

    name: str
    expected: str
    found: str
    ok: bool | None

    @property
    def checked(self) -> bool:
        """Whether the run has the frames this landmark is checked on."""
        return self.ok is not None

    @property
    def status(self) -> str:
        """``✓`` (holds), ``✗`` (does not) or ``n/a`` (not checked in this run)."""
        return "n/a" if self.ok is None else "✓" if self.ok else "✗"


def _shape(decision: str | None) -> str:
    return "undecided" if decision is None else SHAPES.get(decision, decision)


def _missing(t: float) -> str:
    return f"no frame at {t:.2f} s in this run"


def _run_around(tl: Timeline, i: int) -> tuple[int, int]:
    """The first and last index of the run of equal decisions that contains frame ``i``."""
    lo = hi = i
    while lo > 0 and tl.decision[lo - 1] == tl.decision[i]:
        lo -= 1
    while hi + 1 < len(tl) and tl.decision[hi + 1] == tl.decision[i]:
        hi += 1
    return lo, hi


def _undecided_until(tl: Timeline, end: float) -> Landmark:
    name = f"undecided for 0.00-{end:.2f} s"
    i_end = tl.index_at(end)
    if not len(tl) or i_end is None:
        return Landmark(name, "undecided", _missing(end), None)
    decided = [i for i in range(i_end + 1) if tl.decision[i] is not None]
    if decided:
        i = decided[0]
        return Landmark(name, "undecided", f"{_shape(tl.decision[i])} at {tl.t[i]:.2f} s", False)
    return Landmark(name, "undecided", f"undecided for {tl.t[0]:.2f}-{tl.t[i_end]:.2f} s", True)


def _first_decision(tl: Timeline, at: float) -> Landmark:
    name = f"first decision at {at:.2f} s"
    if tl.index_at(at) is None:
        return Landmark(name, f"a shape at {at:.2f} s", _missing(at), None)
    first = next((i for i, d in enumerate(tl.decision) if d is not None), None)
    if first is None:
        return Landmark(name, f"a shape at {at:.2f} s", "never decided", False)
    ok = abs(tl.t[first] - at) <= 1e-6
    return Landmark(name, f"a shape at {at:.2f} s",
                    f"{_shape(tl.decision[first])} at {tl.t[first]:.2f} s "
                    f"(step {tl.step[first]})", ok)


def _gate_holds(tl: Timeline, at: float, shape: str) -> Landmark:
    name = f"gate holds at {at:.2f} s, decision stays {SHAPES[shape]}"
    expected = f"outcome hold, decision {SHAPES[shape]}"
    i = tl.index_at(at)
    if i is None:
        return Landmark(name, expected, _missing(at), None)
    found = f"outcome {tl.outcome[i]}, decision {_shape(tl.decision[i])} (step {tl.step[i]})"
    return Landmark(name, expected, found, tl.outcome[i] == "hold" and tl.decision[i] == shape)


def _decision_at(tl: Timeline, at: float, shape: str) -> Landmark:
    name = f"{SHAPES[shape]} at {at:.2f} s"
    i = tl.index_at(at)
    if i is None:
        return Landmark(name, SHAPES[shape], _missing(at), None)
    found = f"{_shape(tl.decision[i])} (outcome {tl.outcome[i]}, step {tl.step[i]})"
    return Landmark(name, SHAPES[shape], found, tl.decision[i] == shape)


def _decision_for(tl: Timeline, start: float, end: float, shape: str) -> Landmark:
    """Every frame in [start, end] decided ``shape``, and the run is exactly that interval."""
    name = f"{SHAPES[shape]} for {start:.2f}-{end:.2f} s"
    expected = f"{SHAPES[shape]} from {start:.2f} s to {end:.2f} s"
    i0, i1 = tl.index_at(start), tl.index_at(end)
    if i0 is None or i1 is None:
        return Landmark(name, expected, _missing(start if i0 is None else end), None)
    others = [i for i in range(i0, i1 + 1) if tl.decision[i] != shape]
    if others:
        i = others[0]
        return Landmark(name, expected, f"{_shape(tl.decision[i])} at {tl.t[i]:.2f} s", False)
    lo, hi = _run_around(tl, i0)
    found = f"{SHAPES[shape]} from {tl.t[lo]:.2f} s to {tl.t[hi]:.2f} s"
    return Landmark(name, expected, found, lo == i0 and hi == i1)


def landmarks(timeline: Timeline) -> list[Landmark]:
    """Check every landmark of SPEC section 5 in ``timeline``, in the order SPEC lists them."""
    return [
        _undecided_until(timeline, 0.06),
        _first_decision(timeline, 0.07),
        _gate_holds(timeline, 3.14, "Cy"),
        _gate_holds(timeline, 6.28, "Sp"),
        _gate_holds(timeline, 9.42, "Cy"),
        _decision_at(timeline, 4.08, "Cy"),
        _decision_for(timeline, 4.32, 4.93, "Pa"),
        _decision_for(timeline, 4.94, 5.18, "Sp"),
    ]
