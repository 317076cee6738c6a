"""The compiled paths of the pipeline: one frame in microseconds, many frames with numpy.

Both follow :class:`cli.pipeline.Pipeline` step by step (SPEC sections 2-5) with the fast
kernels of :mod:`dsmt.kernels` (n = 3 neutrosophication, generated ``paper``/``classic``
fusion) and the generated code of the net (``petri.Machine.bind``, ``petri.batch``):

- :class:`FrameDecider` decides one frame from validated truths and returns the fields of a
  :class:`~cli.pipeline.Decision`;
- :func:`run_batch` decides ``(F, O, 3)`` truths in chunks over both cores and returns the
  per-frame outcome and path indices plus the observer and fused masses. It has two
  backends that give the same results: ``numba`` (one generated ``prange`` loop over the
  frames stitching :func:`dsmt.kernels.numba_source` and :func:`petri.jit.net_source`) and
  ``numpy`` (column kernels and :class:`petri.batch.BatchMachine` on a thread pool). ``auto``
  (the default; the environment variable ``DSMT_GRASP_BACKEND`` forces one) takes numba
  when it imports and the net is an acyclic state machine.

A missing observer is the vacuous mass, which is the identity of the conjunctive rules, so
the batch path fuses every observer slot and the single path only the present ones.
"""
from __future__ import annotations

import operator
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from dsmt.kernels import Kernels, exact_reciprocal, kernels, neutro3, neutro3_columns
from petri.batch import BatchMachine

__all__ = ["FAST_RULES", "FrameDecider", "BatchOutput", "run_batch", "CHUNK", "BACKENDS",
           "BACKEND_ENV", "resolve_backend", "NumbaProgram"]

#: Rules with generated kernels.
FAST_RULES = ("paper", "classic")
#: Frames per chunk of the batch path.
CHUNK = 8192
#: The batch backends (``auto`` picks numba when it can).
BACKENDS = ("auto", "numba", "numpy")
#: The environment variable that forces a backend.
BACKEND_ENV = "DSMT_GRASP_BACKEND"


class FrameDecider:
    """The single-frame fast path of one pipeline: truths -> masses -> fused -> net outcome."""

    def __init__(self, pipeline: Any) -> None:
        k: Kernels = kernels(pipeline.rule)
        if k.out_elements != tuple(pipeline.fused_elements) or k.obs_elements != tuple(
                pipeline.observer_elements):
            raise ValueError("kernel element order differs from the pipeline's")  # pragma: no cover
        self.kernels = k
        self.c_total = pipeline.c_total
        self.c_pair = pipeline.c_pair
        self.reliability = pipeline.reliability
        self.bound = pipeline.machine.bind(pipeline.net_params)
        self.run_net = self.bound.run_vector
        index = {e: i for i, e in enumerate(k.out_elements)}
        reads = [index.get(element) for _, element in pipeline.mass_reads]
        self.read_index: list[int | None] = reads
        self.vacuous = tuple(1.0 if e == str(pipeline.frame.theta) else 0.0 for e in k.out_elements)
        if all(i is not None for i in reads) and len(reads) > 1:
            self.select = operator.itemgetter(*reads)
        else:
            self.select = lambda fused: [fused[i] if i is not None else 0.0 for i in reads]

    def masses(self, truths: Sequence[tuple[float, float, float] | None]
               ) -> list[tuple[float, ...] | None]:
        """Each observer's (discounted) masses over the observer elements, None if missing."""
        out: list[tuple[float, ...] | None] = []
        rel = self.reliability
        for i, t in enumerate(truths):
            if t is None:
                out.append(None)
                continue
            m = neutro3(t[0], t[1], t[2], self.c_total, self.c_pair)
            if rel is not None and rel[i] != 1.0:
                a = rel[i]
                m = (m[0] * a, m[1] * a, m[2] * a, m[3] * a, m[4] * a, m[5] * a,
                     m[6] * a + (1.0 - a))
            out.append(m)
        return out

    def fuse(self, masses: Sequence[tuple[float, ...] | None]) -> tuple[float, ...]:
        """The fused masses over the rule's output elements (vacuous when none is present)."""
        present = [m for m in masses if m is not None]
        k = self.kernels
        if not present:
            return self.vacuous
        if len(present) == 1:
            return k.lift(present[0])
        fused = k.fuse(present[0], present[1])
        for m in present[2:]:
            fused = k.fold(fused, m)
        return fused


class BatchOutput:
    """What :func:`run_batch` returns: per-frame indices and the mass arrays."""

    def __init__(self, outcome: np.ndarray, path: np.ndarray, observers: np.ndarray,
                 fused: np.ndarray, machine: BatchMachine) -> None:
        self.outcome = outcome
        self.path = path
        self.observers = observers
        self.fused = fused
        self.machine = machine
        self.backend = "numpy"


def resolve_backend(backend: str | None = None) -> str:
    """``backend``, else ``$DSMT_GRASP_BACKEND``, else ``auto``; checked against BACKENDS
    (``ValueError`` naming the value and where it came from)."""
    name = backend or os.environ.get(BACKEND_ENV, "").strip().lower() or "auto"
    if name not in BACKENDS:
        origin = "the caller" if backend else f"the environment variable {BACKEND_ENV}"
        raise ValueError(f"unknown batch backend {name!r} (from {origin}); "
                         f"expected one of: {', '.join(BACKENDS)}")
    return name


def run_batch(decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
              threads: int | None = None, chunk: int = CHUNK,
              backend: str | None = None) -> BatchOutput:
    """Decide ``truths`` ``(F, O, 3)`` (a NaN row is a missing observer) in chunks.

    ``backend`` is ``auto``, ``numba`` or ``numpy`` (default: ``$DSMT_GRASP_BACKEND`` or
    ``auto``); ``numba`` raises ``RuntimeError`` when numba or the net cannot serve.
    """
    name = resolve_backend(backend)
    decider.last_backend = "numpy"
    if name != "numpy":
        program = NumbaProgram.of(decider, batch)
        reason = program if isinstance(program, str) else program.unsupported(decider, truths)
        if reason is None:
            out = program.run(decider, batch, truths, chunk)
            decider.last_backend = out.backend = "numba"
            return out
        if name == "numba":
            raise RuntimeError(f"the numba batch backend cannot run this: {reason}")
    return _run_numpy(decider, batch, truths, threads, chunk)


def _run_numpy(decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
               threads: int | None, chunk: int) -> BatchOutput:
    frames, count, _ = truths.shape
    k = decider.kernels
    n_out = len(k.out_elements)
    # column-major stores (each chunk writes contiguous runs); returned as (F, O, 7), (F, E) views
    observers = np.empty((count, 7, frames))
    fused = np.empty((n_out, frames))
    outcome = np.empty(frames, dtype=np.int32)
    path = np.empty(frames, dtype=np.int32)
    reads = decider.read_index
    rel = decider.reliability

    def one(a: int) -> None:
        b = min(frames, a + chunk)
        t = truths[a:b]
        cols = None
        nan = np.isnan(t)
        inside = (t >= 0.0) & (t <= 1.0)
        wrong = ~(inside.all(axis=2) | nan.all(axis=2))  # (frames, observers)
        if wrong.any():  # the first frame, then the first observer of that frame
            i, o = divmod(int(np.argmax(wrong.reshape(-1))), count)
            raise ValueError(bad_truths_message(a + i, o, t[i, o]))
        for o in range(count):
            tt = np.ascontiguousarray(t[:, o, :].T)
            nan = np.isnan(tt)
            missing = nan[0] & nan[1] & nan[2]
            m = neutro3_columns(tt[0], tt[1], tt[2], decider.c_total, decider.c_pair)
            if rel is not None and rel[o] != 1.0:
                m = [x * rel[o] for x in m[:6]] + [m[6] * rel[o] + (1.0 - rel[o])]
            if missing.any():
                m = [np.where(missing, 0.0, x) for x in m[:6]] + [np.where(missing, 1.0, m[6])]
            store = observers[o, :, a:b]
            for j, x in enumerate(m):
                store[j] = x
            if missing.any():
                store[:, missing] = np.nan
            if o == 0:
                first = m
            elif o == 1:
                cols = k.fuse(first, m)
            else:
                cols = k.fold(cols, m)
        if count == 1:
            cols = k.lift(first)
        for e, c in enumerate(cols):
            fused[e, a:b] = c
        cols = list(fused[:, a:b])
        zeros = np.zeros(b - a)
        net_cols = [cols[i] if i is not None else zeros for i in reads]
        outcome[a:b], path[a:b] = batch.run_columns(net_cols, offset=a)

    starts = range(0, frames, chunk)
    workers = threads or max(1, min(2, os.cpu_count() or 1))
    if workers > 1 and len(starts) > 1:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(one, starts))
    else:
        for a in starts:
            one(a)
    return BatchOutput(outcome, path, observers.transpose(2, 0, 1), fused.T, batch)



def bad_truths_message(frame: int, observer: int, truths: Any) -> str:
    """The error of bad truths at ``frame``, ``observer`` (both from 0)."""
    return (f"frame {frame + 1}, observer {observer + 1}: truths "
            f"{np.asarray(truths).tolist()!r}; expected numbers in [0, 1] "
            "(a row of NaN marks a missing observer)")


# ----------------------------------------------------------------------------- numba
_LOOP = """
@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def observe(truths, i, o, rel, c_total, c_pair, observers):
    # c_total, c_pair < 0: their exact reciprocals, negated (see dsmt.kernels.neutro3r)
    t0 = truths[i, o, 0]
    t1 = truths[i, o, 1]
    t2 = truths[i, o, 2]
    if t0 >= 0.0 and t0 <= 1.0 and t1 >= 0.0 and t1 <= 1.0 and t2 >= 0.0 and t2 <= 1.0:
        if c_total < 0.0:
            m = neutro3r(t0, t1, t2, -c_total, -c_pair)
        else:
            m = neutro3(t0, t1, t2, c_total, c_pair)
        r = rel[o]
        if r != 1.0:
            m = (m[0] * r, m[1] * r, m[2] * r, m[3] * r, m[4] * r, m[5] * r,
                 m[6] * r + (1.0 - r))
        for j in range(7):
            observers[i, o, j] = m[j]
        return 0, m
    if math.isnan(t0) and math.isnan(t1) and math.isnan(t2):
        for j in range(7):
            observers[i, o, j] = math.nan
        return 0, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    return 1, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, error_model='numpy', nogil=True, parallel=True)
def run(truths, rel, c_total, c_pair, p, observers, fused, outcome, path, bad, chunk):
    frames = truths.shape[0]
    count = truths.shape[1]
    for c in prange((frames + chunk - 1) // chunk):
        a = c * chunk
        b = min(frames, a + chunk)
        for i in range(a, b):
            st, m = observe(truths, i, 0, rel, c_total, c_pair, observers)
            if st:
                bad[c] = i * count
                break
            if count == 1:
                f = lift(m)
            else:
                st, m1 = observe(truths, i, 1, rel, c_total, c_pair, observers)
                if st:
                    bad[c] = i * count + 1
                    break
                f = fuse(m, m1)
                err = -1
                for o in range(2, count):
                    st, m1 = observe(truths, i, o, rel, c_total, c_pair, observers)
                    if st:
                        err = i * count + o
                        break
                    f = fold(f, m1)
                if err >= 0:
                    bad[c] = err
                    break
@STORE@
            oc, pc = net((@READS@), p)
            outcome[i] = oc
            path[i] = pc
"""


class NumbaProgram:
    """The generated numba module of one pipeline's batch path (see :func:`run_batch`)."""

    def __init__(self, decider: FrameDecider, batch: BatchMachine) -> None:
        from petri import jit

        k = decider.kernels
        src = jit.net_source(batch.machine)
        if src is None:
            raise LookupError("the net is not an acyclic state machine")
        if src.outcomes != batch.outcomes or tuple(src.paths) != batch.fired_sequences[:len(src.paths)]:
            raise LookupError("the generated path table differs from the numpy one")  # pragma: no cover
        n_out = len(k.out_elements)
        store = "\n".join(f"            fused[i, {e}] = f[{e}]" for e in range(n_out))
        reads = ", ".join(f"f[{int(i)}]" if i is not None else "0.0"
                          for i in decider.read_index)
        if len(decider.read_index) == 1:
            reads += ","
        loop = _LOOP.replace("@STORE@", store).replace("@READS@", reads)
        from dsmt.kernels import numba_source

        self.source = jit.HEADER + numba_source(k.rule) + "\n" + src.source + loop
        self.module = jit.load_module(self.source)
        self.n_out = n_out
        self.params = np.array(list(batch.bound.params.values()), dtype=np.float64)

    @classmethod
    def of(cls, decider: FrameDecider, batch: BatchMachine) -> "NumbaProgram | str":
        """The program of ``decider`` (built once and kept on it), or why there is none."""
        program = getattr(decider, "_numba", None)
        if program is None:
            from petri import jit

            if not jit.available():
                program = "numba is not installed"
            else:
                try:
                    program = cls(decider, batch)
                except LookupError as exc:
                    program = str(exc)
            decider._numba = program
        return program

    def unsupported(self, decider: FrameDecider, truths: np.ndarray) -> str | None:
        """Why these truths go to the numpy path, or None."""
        count = truths.shape[1]
        if count == 0:
            return "no observer slot"
        if decider.reliability is not None and len(decider.reliability) < count:
            return "fewer reliabilities than observers"
        return None

    def run(self, decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
            chunk: int) -> BatchOutput:
        frames, count, _ = truths.shape
        t = np.ascontiguousarray(truths, dtype=np.float64)
        rel = np.ones(count) if decider.reliability is None else np.array(
            decider.reliability[:count], dtype=np.float64)
        observers = np.empty((frames, count, 7))
        fused = np.empty((frames, self.n_out))
        outcome = np.empty(frames, dtype=np.int32)
        path = np.empty(frames, dtype=np.int32)
        chunk = max(1, int(chunk))
        bad = np.full((frames + chunk - 1) // chunk, -1, dtype=np.int64)
        c_total, c_pair = float(decider.c_total), float(decider.c_pair)
        r_total, r_pair = exact_reciprocal(c_total), exact_reciprocal(c_pair)
        if r_total is not None and r_pair is not None:  # multiply instead of divide
            c_total, c_pair = -r_total, -r_pair
        if frames:
            self.module.run(t, rel, c_total, c_pair, self.params,
                            observers, fused, outcome, path, bad, chunk)
        hit = np.flatnonzero(bad >= 0)
        if len(hit):
            i, o = divmod(int(bad[hit[0]]), count)
            raise ValueError(bad_truths_message(i, o, truths[i, o]))
        redo = np.flatnonzero(outcome < 0)
        if len(redo):
            zeros = np.zeros(frames)
            cols = [fused[:, i] if i is not None else zeros for i in decider.read_index]
            batch._redo(redo, cols, None, 0, outcome, path)
        return BatchOutput(outcome, path, observers, fused, batch)
