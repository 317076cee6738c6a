"""Every backend of one net on the same rows: the interpreter is the reference (SPEC 9)."""
from __future__ import annotations

import numpy as np

import petri
from petri.batch import BatchMachine

try:
    from petri import jit
    HAVE_NUMBA = jit.available()
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False


def _one(fn):
    try:
        return fn()
    except petri.RunError as exc:
        return type(exc).__name__, str(exc).split(": ", 1)[-1] if str(exc).startswith("row ") else str(exc)


def reference(machine: petri.Machine, rows) -> list:
    """The interpreter's (outcome, fired) per row, or its error (type name, message)."""
    out = []
    for x in rows:
        r = _one(lambda: machine.interpret(dict(zip(machine.inputs, x))))
        out.append((r.outcome, r.fired) if isinstance(r, petri.RunResult) else r)
    return out


def compiled(machine: petri.Machine, rows) -> list:
    """The generated-Python run per row (through ``run`` and ``run_vector``)."""
    out = []
    for x in rows:
        r = _one(lambda: machine.run(dict(zip(machine.inputs, x))))
        v = _one(lambda: machine.run_vector(list(x)))
        r = (r.outcome, r.fired) if isinstance(r, petri.RunResult) else r
        assert (v[:2] if len(v) == 3 else v) == r
        out.append(r)
    return out


def numpy_rows(machine: petri.Machine, rows) -> list | str:
    """BatchMachine's answer per row, or ``"refused"``; an error applies to each row alone,
    so rows are run one per call when the whole batch raises."""
    try:
        bm = BatchMachine(machine, threads=1)
    except petri.BackendError:
        return "refused"
    arr = np.asarray(rows, dtype=float).reshape(len(rows), len(machine.inputs))
    out = []
    for i in range(len(arr)):
        r = _one(lambda: bm.run(arr[i:i + 1]).row(0))
        out.append(r[:2] if len(r) == 3 else r)
    return out


def numba_rows(machine: petri.Machine, rows) -> list | str | None:
    """JitNet's answer per row, ``"refused"``, or None when numba is absent or the net is
    not one numba compiles (not an acyclic state machine)."""
    if not HAVE_NUMBA:
        return None
    try:
        src = jit.net_source(machine)
    except petri.BackendError:
        return "refused"
    if src is None:
        return None
    net = jit.JitNet(machine)
    arr = np.asarray(rows, dtype=float).reshape(len(rows), len(machine.inputs))
    out = []
    for i in range(len(arr)):
        r = _one(lambda: net.run(arr[i:i + 1]))
        if isinstance(r, tuple) and isinstance(r[0], str):
            out.append(r)
            continue
        o, p = r
        fired = tuple(machine.net.transitions[k].path for k in net.paths[int(p[0])])
        out.append((net.outcomes[int(o[0])], fired))
    return out
