"""The compiled paths of the pipeline: one frame in microseconds, many frames at machine speed.

Both follow :class:`cli.pipeline.Pipeline` step by step (SPEC sections 2-5) with the kernels
:mod:`dsmt.kernels` generates for the frame's n (neutrosophication, ``paper``/``classic``
fusion) and the generated code of the net (``petri.Machine.bind``, ``petri.batch``,
``petri.jit``):

- :class:`FrameDecider` decides one frame from validated truths and returns the fields of a
  :class:`~cli.pipeline.Decision`;
- :func:`run_batch` decides ``(F, O, n)`` truths in chunks and returns the per-frame outcome
  and path indices plus the observer and fused masses, on one of two backends that give the
  same results: ``numba`` (one generated ``prange`` loop over the frames stitching
  :func:`dsmt.kernels.numba_source` and :func:`petri.jit.net_source`, which writes the masses
  :data:`GROUP` frames at a time as whole cache lines with :mod:`cli.pipeline.nontemporal`'s
  stores) or ``numpy`` (column kernels and :class:`petri.batch.BatchMachine` on a thread
  pool over both cores).

The rules of meaning are written once: a valid truth (:func:`dsmt.neutro.is_truth`, the array
form :func:`dsmt.neutro.truth_rows`: a row all NaN is a missing observer), the
neutrosophication (:func:`dsmt.kernels.neutro_source`) and Shafer discounting
(:func:`dsmt.neutro.discount_values`; numba compiles :func:`discount_source`, its text).
A missing observer is the vacuous mass, the identity of the conjunctive rules, so the batch
path fuses every observer slot and the single path only the present ones.
"""
from __future__ import annotations

import math
import mmap
import operator
import os
import struct
import sys
import threading
import weakref
from collections.abc import Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from dsmt.kernels import (KERNEL_RULES, Kernels, exact_reciprocal, kernels, neutro_columns,
                          neutro_for)
from dsmt.neutro import bad_truths_message, discount_values, truth_rows
from petri.batch import BatchMachine

__all__ = ["FAST_RULES", "FrameDecider", "BatchOutput", "run_batch", "CHUNK", "BATCH_BACKENDS",
           "NumbaProgram", "FrameKernel", "MassView", "discount_source", "bad_truths_message",
           "frame_call_source", "Recycled"]

#: Rules with generated kernels.
FAST_RULES = KERNEL_RULES
#: Frames per chunk of the batch path.
CHUNK = 8192
#: The largest frame whose numba program also runs the net (:func:`petri.jit.net_source`;
#: the n = 4 program compiles in about 25 s of CPU, cached after); larger frames stop at the fused
#: masses and the numpy net decides them (the n = 5 program takes numba minutes).
NUMBA_NET_MAX_N = 4
#: The batch backends (``auto`` takes numba when it can).
BATCH_BACKENDS = ("auto", "numba", "numpy")


class FrameDecider:
    """The single-frame fast path of one pipeline: truths -> masses -> fused -> net outcome.

    Built from what the pipeline decided (its frame, rule, params, reliabilities and bound
    net); nothing is read back from the pipeline afterwards.
    """

    def __init__(self, frame: Any, rule: str, c_total: float, c_pair: float,
                 reliability: Sequence[float] | None, machine: Any,
                 net_params: Any, reads: Sequence[str]) -> None:
        k: Kernels = kernels(rule, frame)
        self.frame = frame
        self.kernels = k
        self.n = k.n
        self.neutro = neutro_for(k.n)
        self.c_total = c_total
        self.c_pair = c_pair
        self.reliability = reliability
        self.bound = machine.bind(net_params)
        self.run_net = self.bound.run_vector
        index = {e: i for i, e in enumerate(k.out_elements)}
        read_index = [index.get(element) for element in reads]
        self.read_index: list[int | None] = read_index
        theta = str(frame.theta)
        self.vacuous = tuple(1.0 if e == theta else 0.0 for e in k.out_elements)
        if all(i is not None for i in read_index) and len(read_index) > 1:
            self.select = operator.itemgetter(*read_index)
        else:
            self.select = lambda fused: [fused[i] if i is not None else 0.0 for i in read_index]
        self.numba: NumbaProgram | str | None = None

    def masses(self, truths: Sequence[tuple[float, ...] | None]) -> list[tuple[float, ...] | None]:
        """Each observer's (discounted) masses over the observer elements, None if missing."""
        out: list[tuple[float, ...] | None] = []
        rel = self.reliability
        neutro, c_total, c_pair = self.neutro, self.c_total, self.c_pair
        for i, t in enumerate(truths):
            if t is None:
                out.append(None)
                continue
            m = neutro(*t, c_total, c_pair)
            if rel is not None and rel[i] != 1.0:
                m = discount_values(m, rel[i])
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
    """What :func:`run_batch` returns: per-frame indices, the mass arrays (``None`` when
    asked for decisions only), the backend used."""

    def __init__(self, outcome: np.ndarray, path: np.ndarray, observers: np.ndarray | None,
                 fused: np.ndarray | None, backend: str) -> None:
        self.outcome = outcome
        self.path = path
        self.observers = observers
        self.fused = fused
        self.backend = backend


def run_batch(decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
              backend: str = "auto", threads: int | None = None,
              chunk: int = CHUNK, masses: bool = True) -> BatchOutput:
    """Decide ``truths`` ``(F, O, n)`` (a NaN row is a missing observer) in chunks.

    ``backend`` is one of :data:`BATCH_BACKENDS`; ``numba`` raises ``RuntimeError`` when
    numba or the net cannot serve, ``auto`` then takes ``numpy``. Bad truths raise
    ``ValueError`` naming the first bad frame and observer. ``masses`` False: the caller
    needs only the outcome and path (the observer and fused masses come back ``None``); the
    numba program then stores no mass (much less memory traffic for n = 4), the numpy
    backend computes them and drops them.
    """
    if backend not in BATCH_BACKENDS:
        raise ValueError(f"unknown batch backend {backend!r}; expected one of: "
                         f"{', '.join(BATCH_BACKENDS)}")
    if backend != "numpy":
        program = NumbaProgram.of(decider, batch)
        reason = program if isinstance(program, str) else program.unsupported(decider, truths)
        if reason is None:
            return program.run(decider, batch, truths, chunk, masses)
        if backend == "numba":
            raise RuntimeError(f"the numba batch backend cannot run this: {reason}")
    out = _run_numpy(decider, batch, truths, threads, chunk)
    if not masses:
        out.observers = out.fused = None
    return out


def _run_numpy(decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
               threads: int | None, chunk: int) -> BatchOutput:
    frames, count, n = truths.shape
    k = decider.kernels
    n_obs, n_out = len(k.obs_elements), len(k.out_elements)
    # column-major stores (each chunk writes contiguous runs); returned as (F, O, K), (F, E) views
    observers = np.empty((count, n_obs, frames))
    fused = np.empty((n_out, frames))
    outcome = np.empty(frames, dtype=np.int32)
    path = np.empty(frames, dtype=np.int32)
    reads = decider.read_index
    rel = decider.reliability

    def one(a: int) -> None:
        b = min(frames, a + chunk)
        t = truths[a:b]
        missing_rows = truth_rows(t, first=a)
        cols = None
        first = None
        for o in range(count):
            tt = np.ascontiguousarray(t[:, o, :].T)
            missing = missing_rows[:, o]
            m = neutro_columns(list(tt), decider.c_total, decider.c_pair)
            if rel is not None and rel[o] != 1.0:
                m = list(discount_values(m, rel[o]))
            if missing.any():
                m = [np.where(missing, 0.0, x) for x in m[:-1]] + [np.where(missing, 1.0, m[-1])]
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

    _each_chunk(one, frames, chunk, threads)
    return BatchOutput(outcome, path, observers.transpose(2, 0, 1), fused.T, "numpy")


def _net_columns(decider: FrameDecider, batch: BatchMachine, fused: np.ndarray,
                 outcome: np.ndarray, path: np.ndarray, chunk: int,
                 threads: int | None = None) -> None:
    """The numpy net over the fused masses ``(F, E)`` in chunks, into ``outcome`` and ``path``."""
    frames = len(fused)
    reads = decider.read_index

    def one(a: int) -> None:
        b = min(frames, a + chunk)
        block = fused[a:b].T
        zeros = np.zeros(b - a)
        cols = [np.ascontiguousarray(block[i]) if i is not None else zeros for i in reads]
        outcome[a:b], path[a:b] = batch.run_columns(cols, offset=a)

    _each_chunk(one, frames, chunk, threads)


def _each_chunk(one: Any, frames: int, chunk: int, threads: int | None) -> None:
    """``one(start)`` for each chunk, on a thread pool over both cores when there are several."""
    starts = range(0, frames, chunk)
    workers = threads or max(1, min(2, os.cpu_count() or 1))
    if workers > 1 and len(starts) > 1:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(one, starts))
    else:
        for a in starts:
            one(a)


def discount_source(k: int, name: str = "discount") -> str:
    """The text of :func:`dsmt.neutro.discount_values` for ``k`` masses (Θ last), unrolled
    for numba (tuples of fixed size): the same operations in the same order."""
    outs = [f"m[{j}] * r" for j in range(k - 1)] + [f"m[{k - 1}] * r + (1.0 - r)"]
    return f"def {name}(m, r):\n    return ({', '.join(outs)},)\n"


# ----------------------------------------------------------------------------- numba
_LOOP = """
@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def observe(truths, i, o, rel, c_total, c_pair, observers, s):
    # c_total, c_pair < 0: their exact reciprocals, negated (see dsmt.kernels.neutro_source)
@LOADS@
    if @INSIDE@:
        if c_total < 0.0:
            m = neutror(@TRUTHS@, -c_total, -c_pair)
        else:
            m = neutro(@TRUTHS@, c_total, c_pair)
        r = rel[o]
        if r != 1.0:
            m = discount(m, r)
@OBS_STORE@
        return 0, m
    if @ALLNAN@:
@OBS_NAN@
        return 0, @VACUOUS@
    return 1, @ZEROS@


@njit(cache=True, error_model='numpy', nogil=True, inline='always')
def decide(truths, i, rel, c_total, c_pair, p, observers, fused, j, outcome, path):
    # frame i: masses, fusion, the net; -1, or the flat index i * count + o of a bad truth;
    # the masses go to row j of observers (*, count, k) and column j of fused (E, *)
    count = truths.shape[1]
    st, m = observe(truths, i, 0, rel, c_total, c_pair, observers, j)
    if st:
        return i * count
    if count == 1:
        f = lift(m)
@FINISH1@
        return -1
    st, m1 = observe(truths, i, 1, rel, c_total, c_pair, observers, j)
    if st:
        return i * count + 1
    f = fuse(m, m1)
    if count == 2:
@FINISH2@
        return -1
    for o in range(2, count):
        st, m1 = observe(truths, i, o, rel, c_total, c_pair, observers, j)
        if st:
            return i * count + o
        f = fold(f, m1)
@FINISH@
    return -1


@njit(cache=True, error_model='numpy', nogil=True, parallel=True)
def run(truths, rel, c_total, c_pair, p, observers, fused, outcome, path, bad, chunk, columns):
    # @G@ frames at a time: their masses gather in scratch rows (line: @G@ frames of each
    # element, oline: the @G@ frames' observer rows), then go out as whole cache lines
    # with non-temporal stores (cli.pipeline.nontemporal): the 44 fused columns of n = 4 each
    # a stream of their own; columns: the rows of fused (E, F) this observer count writes
    frames, count = truths.shape[0], truths.shape[1]
    base, stride, obase = fused.ctypes.data, fused.strides[0], observers.ctypes.data
    olines = count * @K@ * @G@ // 8 if observers.shape[0] else 0  # lines of a group's observers
    for c in prange((frames + chunk - 1) // chunk):
        a = c * chunk
        b = min(frames, a + chunk)
        line = np.empty((fused.shape[0], @G@))
        oline = np.empty((@G@, count, @K@))
        at, oat = line.ctypes.data, oline.ctypes.data
        for g in range(a, b, @G@):
            h = min(b, g + @G@)
            err = -1
            for i in range(g, h):
                err = decide(truths, i, rel, c_total, c_pair, p, oline, line, i - g, outcome,
                             path)
                if err >= 0:
                    break
            if err >= 0:
                bad[c] = err
                break
            for e in columns:
                to = base + e * stride + g * 8
                if h - g == @G@ and to % 64 == 0:
                    for j in range(@G@ // 8):
                        line_store(to + j * 64, at + e * @G@ * 8 + j * 64)
                else:  # a chunk's or a column's unaligned edge
                    for j in range(h - g):
                        fused[e, g + j] = line[e, j]
            to = obase + g * count * @K@ * 8
            if h - g == @G@ and to % 64 == 0:
                for j in range(olines):
                    line_store(to + j * 64, oat + j * 64)
            elif olines:
                for j in range(h - g):
                    for o in range(count):
                        for q in range(@K@):
                            observers[g + j, o, q] = oline[j, o, q]
        store_fence()


@njit(cache=True, error_model='numpy', nogil=True)
def decide_one(work, count, n_params):
    # one frame on the caller's thread (no thread launch), for Pipeline.decide: work holds
    # c_total, c_pair, the params, the reliabilities (count), the truths (count, n), the
    # observer masses (count, k), the fused masses: one array, so a call converts little
    p = work[2:2 + n_params]
    rel = work[2 + n_params:2 + n_params + count]
    a = 2 + n_params + count
    b = a + count * @N@
    c = b + count * @K@
    truths = work[a:b].reshape((1, count, @N@))
    observers = work[b:c].reshape((1, count, @K@))
    fused = work[c:c + @E@].reshape((@E@, 1))
    codes = np.empty(2, dtype=np.int32)
    err = decide(truths, 0, rel, work[0], work[1], p, observers, fused, 0, codes[:1],
                 codes[1:])
    return err, codes[0], codes[1]
"""

#: Frames the batch loop decides before it writes their masses out, as whole cache lines
#: (a multiple of eight: a line holds eight float64; see docs/performance.md, session 5).
GROUP = 16

#: The stores of the observer masses (a present observer, then a missing one), left out of
#: the decision-only variant (``masses=False``), whose masses stay in registers.
_OBS_STORE = """\
        for j in range(@K@):
            observers[s, o, j] = m[j]"""
_OBS_NAN = """\
        for j in range(@K@):
            observers[s, o, j] = math.nan"""


def written(supports: Sequence[Sequence[int]], count: int) -> tuple[int, ...]:
    """The fused outputs the batch loop stores for ``count`` observers: those it can make
    non-zero (:meth:`dsmt.kernels.Kernels.support`) for one and two observers, the closure
    of all counts for more (the loop has one branch each). The others are exactly ``+0.0``
    and are left to the array, which comes zeroed there (:meth:`Recycled.columns`): with
    two observers on four hypotheses 44 stores of 166.

    >>> written([(0,), (0, 2), (0, 1, 2)], 2), written([(0,), (0, 2), (0, 1, 2)], 5)
    ((0, 2), (0, 1, 2))
    """
    return tuple(supports[min(count, len(supports)) - 1] if count <= 2 else supports[-1])


def _finish_source(stores: Sequence[int], indent: int, masses: bool, with_net: bool) -> str:
    """A branch's end of the per-frame function: the stores of ``stores`` (``fused`` is
    ``(E, F)``), then the net step (``@READS@`` filled in later).

    >>> print(_finish_source((0, 2), 4, True, False))
        fused[0, j] = f[0]
        fused[2, j] = f[2]
    """
    lines = [f"fused[{e}, j] = f[{e}]" for e in stores] if masses else []
    if with_net:
        lines += ["oc, pc = net((@READS@), p)", "outcome[i] = oc", "path[i] = pc"]
    return "\n".join(" " * indent + line for line in lines or ["pass"])


def _loop_source(n: int, k: int, n_out: int, read_index: Sequence[int | None],
                 with_net: bool = True, masses: bool = True,
                 supports: Sequence[Sequence[int]] | None = None) -> str:
    """The batch loop for frames of ``n`` hypotheses, ``k`` observer and ``n_out`` fused
    elements; ``masses`` False (only with the net) stores no mass: the outcome and path only,
    each frame's masses kept in local values (LLVM drops the fused sums the net never reads).
    ``supports``: the fused outputs each observer count can make non-zero (the loop stores
    :func:`written`; default all of them for every count).
    """
    if not (masses or with_net):
        raise ValueError("a decision-only loop needs the net")
    supports = supports or [tuple(range(n_out))]
    ts = [f"t{h}" for h in range(n)]
    values = {
        "@FINISH1@": _finish_source(written(supports, 1), 8, masses, with_net),
        "@FINISH2@": _finish_source(written(supports, 2), 8, masses, with_net),
        "@FINISH@": _finish_source(written(supports, 3), 4, masses, with_net),
        "@OBS_STORE@": _OBS_STORE if masses else "",
        "@OBS_NAN@": _OBS_NAN if masses else "",
        "@LOADS@": "\n".join(f"    t{h} = truths[i, o, {h}]" for h in range(n)),
        # the numba spelling of dsmt.neutro.is_truth: NaN fails both comparisons
        "@INSIDE@": " and ".join(f"{t} >= 0.0 and {t} <= 1.0" for t in ts),
        "@ALLNAN@": " and ".join(f"math.isnan({t})" for t in ts),
        "@TRUTHS@": ", ".join(ts),
        "@K@": str(k),
        "@G@": str(GROUP),
        "@N@": str(n),
        "@E@": str(n_out),
        "@VACUOUS@": "(" + "0.0, " * (k - 1) + "1.0)",
        "@ZEROS@": "(" + "0.0, " * k + ")",
        "@READS@": ", ".join(f"f[{int(i)}]" if i is not None else "0.0" for i in read_index)
                   + ("," if len(read_index) == 1 else ""),
    }
    loop = "from cli.pipeline.nontemporal import line_store, store_fence\n" + _LOOP
    for key, value in values.items():
        loop = loop.replace(key, value)
    return loop


class NumbaProgram:
    """The generated numba module of one pipeline's batch path (see :func:`run_batch`).

    Up to :data:`NUMBA_NET_MAX_N` hypotheses the loop also runs the net
    (:func:`petri.jit.net_source`, whose ``argmax`` guards call one helper per arity); for
    larger frames (:attr:`with_net` False) it stops at the fused masses and
    :meth:`petri.batch.BatchMachine.run_columns` decides them.
    """

    def __init__(self, decider: FrameDecider, batch: BatchMachine) -> None:
        from dsmt.kernels import NUMBA_DECORATOR, numba_source
        from petri import jit

        k = decider.kernels
        self.with_net = k.n <= NUMBA_NET_MAX_N
        net = ""
        if self.with_net:
            src = jit.net_source(batch.machine)
            if src is None:
                raise LookupError("the net is not an acyclic state machine")
            if src.outcomes != batch.outcomes or tuple(src.paths) != batch.fired_sequences[:len(src.paths)]:
                raise LookupError("the generated path table differs from the numpy one")  # pragma: no cover
            net = src.source
        n_out = len(k.out_elements)
        n_obs = len(k.obs_elements)
        def source(masses: bool) -> str:
            # decisions only: the kernels inlined into the loop, so LLVM sees which of the
            # fused sums the net reads (a 166-tuple returned by a call is computed whole);
            # with the masses, fuse only (the sums stored and read; the rest costs minutes
            # of compiling for little)
            decorator = NUMBA_DECORATOR if masses else NUMBA_DECORATOR[:-1] + ", inline='always')"
            return (jit.HEADER + numba_source(k.rule, decider.frame, decorator, ("fuse",))
                    + decorator + "\n" + discount_source(n_obs) + "\n" + net
                    + _loop_source(k.n, n_obs, n_out, decider.read_index, self.with_net, masses,
                                   k.supports))

        self._source_of = source
        self.source = source(True)
        self.module = jit.load_module(self.source)
        self._decisions_module: Any = None
        self.n_out = n_out
        self.n_obs = n_obs
        self.params = np.array(list(batch.bound.params.values()), dtype=np.float64)
        self.outputs = Recycled()

    @classmethod
    def of(cls, decider: FrameDecider, batch: BatchMachine) -> "NumbaProgram | str":
        """The program of ``decider`` (built once and kept on it), or why there is none."""
        program = decider.numba
        if program is None:
            from petri import jit

            if not jit.available():
                program = "numba is not installed"
            else:
                try:
                    program = cls(decider, batch)
                except LookupError as exc:
                    program = str(exc)
                except Exception as exc:  # numba could not compile it: the numpy path serves
                    program = f"numba could not compile the program ({type(exc).__name__}: {exc})"
            decider.numba = program
        return program

    @staticmethod
    def constants(decider: FrameDecider) -> tuple[float, float]:
        """``c_total, c_pair`` as the program takes them: their exact reciprocals negated
        when both have one (multiply instead of divide), else themselves."""
        c_total, c_pair = float(decider.c_total), float(decider.c_pair)
        r_total, r_pair = exact_reciprocal(c_total), exact_reciprocal(c_pair)
        if r_total is not None and r_pair is not None:
            return -r_total, -r_pair
        return c_total, c_pair

    def unsupported(self, decider: FrameDecider, truths: np.ndarray) -> str | None:
        """Why these truths go to the numpy path, or None."""
        count = truths.shape[1]
        if count == 0:
            return "no observer slot"
        if decider.reliability is not None and len(decider.reliability) < count:
            return "fewer reliabilities than observers"
        return None

    def decisions_module(self) -> Any:
        """The decision-only variant (:func:`_loop_source` with ``masses=False``: the same
        template, no mass stores; the kernels inlined), generated and compiled on first use
        (for n = 4 about 15-20 s of CPU once, then from the cache)."""
        if self._decisions_module is None:
            from petri import jit

            self._decisions_module = jit.load_module(self._source_of(False))
        return self._decisions_module

    def run(self, decider: FrameDecider, batch: BatchMachine, truths: np.ndarray,
            chunk: int, masses: bool = True) -> BatchOutput:
        """The frames of ``truths`` (see :func:`run_batch`); ``masses`` False (with the net)
        runs the decision-only variant and returns no mass arrays."""
        masses = masses or not self.with_net  # the numpy net reads the fused masses
        t = np.ascontiguousarray(truths, dtype=np.float64)
        count = t.shape[1]
        rel = np.ones(count) if decider.reliability is None else np.array(
            decider.reliability[:count], dtype=np.float64)
        chunk = max(1, int(chunk))
        outcome, path, observers, fused, bad = self._loop(decider, t, rel, chunk, masses)
        hit = np.flatnonzero(bad >= 0)
        if len(hit):
            i, o = divmod(int(bad[hit[0]]), count)
            raise ValueError(bad_truths_message(i, o, truths[i, o]))
        if not self.with_net:
            _net_columns(decider, batch, fused, outcome, path, chunk)
            return BatchOutput(outcome, path, observers, fused, "numba")
        redo = np.flatnonzero(outcome < 0)
        if len(redo):  # unusual rows (a conflict, a division by zero): the numpy machine
            # over their fused masses (the decision-only run computes those rows again)
            again = fused[redo] if masses else self._loop(decider, t[redo], rel, chunk, True)[3]
            zeros = np.zeros(1)
            for j, i in enumerate(redo.tolist()):
                cols = [again[j, e:e + 1] if e is not None else zeros for e in decider.read_index]
                o, p = batch.run_columns(cols, offset=i)
                outcome[i], path[i] = o[0], p[0]
        if not masses:
            return BatchOutput(outcome, path, None, None, "numba")
        return BatchOutput(outcome, path, observers, fused, "numba")

    def _loop(self, decider: FrameDecider, t: np.ndarray, rel: np.ndarray, chunk: int,
              masses: bool) -> tuple[np.ndarray, ...]:
        """One run of the program's loop (with the mass stores or the decision-only
        variant): ``(outcome, path, observers, fused, bad)``, bad the first bad truth of
        each chunk (flat index) or -1."""
        frames, count, _ = t.shape
        rows = frames if masses else 0  # the decision-only loop never touches its mass arrays
        empty = self.outputs.empty
        observers = empty((rows, count, self.n_obs), np.float64)
        # column-major, only the columns this observer count can make non-zero written
        stored = written(decider.kernels.supports, count)
        fused = self.outputs.columns(rows, self.n_out, stored)
        columns = np.array(stored if masses else (), dtype=np.int64)
        outcome = empty((frames,), np.int32)
        path = empty((frames,), np.int32)
        bad = np.full((frames + chunk - 1) // chunk, -1, dtype=np.int64)
        c_total, c_pair = self.constants(decider)
        module = self.module if masses else self.decisions_module()
        if frames:
            from numba import parallel_chunksize

            # the chunks go to whichever thread is free (a thread that loses its core to
            # another process does not hold up the run: the 2 cores here are shared)
            with parallel_chunksize(1):
                module.run(t, rel, c_total, c_pair, self.params, observers, fused.T,
                           outcome, path, bad, chunk, columns)  # (E, F): C order
        return outcome, path, observers, fused, bad


class Recycled:
    """Output arrays handed out again once nobody holds them (their only references are
    this pool's): a batch of a million frames writes 230 MB of masses, and fresh pages from
    the system cost about as much as the kernel itself. :meth:`empty`'s arrays are written
    whole by the kernel, so nothing of an earlier run shows; :meth:`columns`' arrays come
    back with their unwritten columns zeroed again. At most :attr:`LIMIT` bytes are kept.

    >>> pool = Recycled()
    >>> first = id(pool.empty((8,), np.float64))
    >>> id(pool.empty((8,), np.float64)) == first   # dropped at once: the same array again
    True
    >>> held = pool.empty((8,), np.float64)
    >>> pool.empty((8,), np.float64) is held         # still held by the caller: a new one
    False
    """

    #: Bytes kept for reuse at most.
    LIMIT = 512 << 20
    #: Arrays kept per shape (``decide --input`` has a few blocks in flight between threads).
    DEPTH = 4
    #: Whether :meth:`columns` can give zero pages back to the system (Linux: an anonymous
    #: private mapping reads as zeros after ``MADV_DONTNEED``); elsewhere it allocates anew.
    ZERO_PAGES = sys.platform.startswith("linux") and hasattr(mmap, "MADV_DONTNEED")

    def __init__(self) -> None:
        self._kept: dict[tuple[Any, ...], list[np.ndarray]] = {}
        self._lock = threading.Lock()  # one pipeline may run on several threads (Dask)

    def empty(self, shape: tuple[int, ...], dtype: Any) -> np.ndarray:
        """An array like ``np.empty(shape, dtype)``: a kept one nobody else holds, or new;
        its data starts at a cache line (64 bytes), so the loop can store it in whole lines.

        >>> Recycled().empty((3, 5), np.float64).__array_interface__["data"][0] % 64
        0
        """
        return self._take((shape, dtype), lambda: _aligned(shape, dtype), None)

    def columns(self, frames: int, width: int, written: Sequence[int]) -> np.ndarray:
        """A ``(frames, width)`` float64 array in column-major order whose columns not in
        ``written`` are ``0.0`` (the caller writes the others): the zero columns cost no
        store and, never touched, no memory (their pages are the system's zero page).

        >>> pool = Recycled()
        >>> a = pool.columns(4, 3, (1,))
        >>> a[:, 1] = 7.0; a[0, 2] = 5.0     # a caller writes where it should not
        >>> del a
        >>> b = pool.columns(4, 3, (1,))
        >>> b.flags.f_contiguous, b[:, 0].tolist(), b[:, 2].tolist()
        (True, [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0])
        """
        written = tuple(sorted(set(written)))
        if not (self.ZERO_PAGES and frames and width):
            return np.zeros((frames, width), order="F")

        def make() -> np.ndarray:
            buffer = mmap.mmap(-1, frames * width * 8,
                               flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
            if hasattr(mmap, "MADV_HUGEPAGE"):  # as numpy asks for its large arrays: fewer
                buffer.madvise(mmap.MADV_HUGEPAGE)  # page-table walks for the column stores
            return np.ndarray((frames, width), np.float64, buffer=buffer, order="F")

        def again(array: np.ndarray) -> None:
            # every run of unwritten columns back to zeros: whole pages to the system
            # (nothing to do where nobody touched them), the edges by hand
            page, raw = mmap.PAGESIZE, array.base
            flat = np.frombuffer(raw, np.uint8)
            skip = sorted(set(range(width)) - set(written))
            for first, last in _runs(skip):
                lo, hi = first * frames * 8, (last + 1) * frames * 8
                a, b = -(-lo // page) * page, hi // page * page
                if a < b:
                    raw.madvise(mmap.MADV_DONTNEED, a, b - a)
                    flat[lo:a] = 0
                    flat[b:hi] = 0
                else:
                    flat[lo:hi] = 0

        return self._take(("columns", frames, width, written), make, again)

    def _take(self, key: tuple[Any, ...], make: Any, again: Any) -> np.ndarray:
        """A kept array of ``key`` nobody else holds (``again(array)`` readies it), or
        ``make()``'s, kept."""
        with self._lock:
            kept = self._kept.pop(key, [])
            self._kept[key] = kept  # the most recently used shape last
            for array in kept:
                # references: the list's, ``array``, getrefcount's argument; a weak one
                # could revive it; a buffer's: the array's and getrefcount's
                if (sys.getrefcount(array) == 3 and not weakref.getweakrefcount(array)
                        and (array.base is None or sys.getrefcount(array.base) == 2)):
                    if again is not None:
                        again(array)
                    return array
            fresh = make()
            kept.append(fresh)
            if len(kept) > self.DEPTH:
                del kept[0]
            total = sum(a.nbytes for arrays in self._kept.values() for a in arrays)
            for old in list(self._kept):  # the least recently used shapes first
                if total <= self.LIMIT or old == key:
                    break
                total -= sum(a.nbytes for a in self._kept.pop(old))
            while total > self.LIMIT and len(kept) > 1:
                total -= kept.pop(0).nbytes
            return fresh


def _aligned(shape: tuple[int, ...], dtype: Any, line: int = 64) -> np.ndarray:
    """``np.empty(shape, dtype)`` starting at a multiple of ``line`` bytes."""
    dtype = np.dtype(dtype)
    size = math.prod(shape) * dtype.itemsize
    raw = np.empty(size + line, np.uint8)
    at = -raw.ctypes.data % line
    return raw[at:at + size].view(dtype).reshape(shape)


def _runs(indices: Sequence[int]) -> Iterator[tuple[int, int]]:
    """The first and last of each run of consecutive ``indices`` (sorted).

    >>> list(_runs([0, 1, 2, 5, 7, 8]))
    [(0, 2), (5, 5), (7, 8)]
    """
    start = prev = None
    for i in indices:
        if prev is not None and i == prev + 1:
            prev = i
            continue
        if start is not None:
            yield start, prev
        start = prev = i
    if start is not None:
        yield start, prev


class FrameKernel:
    """The compiled single-frame path: :class:`NumbaProgram`'s ``decide_one`` (the batch
    loop's per-frame function ``decide``, compiled without ``parallel``) on one work buffer
    made once: the constants (``c_total``, ``c_pair``, the params, the reliabilities), then
    the truths, the observer masses and the fused masses, so a call passes one array.

    One kernel serves one observer count; :meth:`decide` takes the observers as given (a
    list or tuple of ``count`` items) and returns the frame's
    ``(outcome, fired, stage, observers, fused)`` with the masses as :class:`MassView`
    (``None`` for a missing observer), or ``None`` when the frame needs the checked path:
    anything but ``None`` or n floats for an observer, a NaN (the batch path's spelling of a
    missing observer), a truth outside [0, 1] (the kernel's own check,
    :func:`dsmt.neutro.is_truth` as generated), an unusual net run.
    """

    def __init__(self, program: "NumbaProgram", decider: FrameDecider, batch: BatchMachine,
                 count: int) -> None:
        n, k, e = decider.n, program.n_obs, program.n_out
        rel = [1.0] * count if decider.reliability is None else list(decider.reliability[:count])
        head = [*program.constants(decider), *program.params.tolist(), *rel]
        self.count = count
        self.n = n
        self.n_params = len(program.params)
        at = len(head)
        self.work = np.zeros(at + count * (n + k) + e)
        self.work[:at] = head
        raw = memoryview(self.work).cast("B")
        self._store = struct.Struct(f"{count * n}d").pack_into  # the truths, in one call
        self._at = at * 8
        self._masses = raw[(at + count * n) * 8:]  # observer masses, then fused
        self.obs_elements = tuple(decider.kernels.obs_elements)
        self.out_elements = tuple(decider.kernels.out_elements)
        self._fused_at = count * k * 8
        self._unpack_obs = struct.Struct(f"{k}d").unpack_from
        self._unpack_fused = struct.Struct(f"{e}d").unpack_from
        self.call = program.module.decide_one
        self._store(self.work, self._at, *(math.nan,) * (count * n))
        self.call(self.work, count, self.n_params)  # compile (or load the cache)
        signatures = self.call.signatures
        if len(signatures) == 1:  # the compiled entry point: no argument type dispatch
            self.call = self.call.overloads[signatures[0]].entry_point
        paths = np.arange(len(batch.fired_sequences), dtype=np.int32)
        table = batch.result_of(np.zeros(len(paths), dtype=np.int32), paths)
        self.outcomes = table.outcome_labels
        self.rows = tuple((table.path_labels[p], table.stage_labels[s])
                          for p, s in zip(paths.tolist(), table.stage.tolist()))
        scope = {"nan": math.nan, "store": self._store, "work": self.work, "at": self._at,
                 "call": self.call, "n_params": self.n_params, "n_rows": len(self.rows),
                 "rows": self.rows, "raw": self._masses, "outcomes": self.outcomes,
                 "View": MassView, "keys": self.obs_elements, "unpack": self._unpack_obs,
                 "out_keys": self.out_elements, "unpack_fused": self._unpack_fused,
                 "fused_at": self._fused_at}
        exec(compile(frame_call_source(count, n, k * 8), "<FrameKernel.decide>", "exec"), scope)
        #: ``decide(observers)``: one frame (see the class docstring), the function
        #: :func:`frame_call_source` writes for this count and n.
        self.decide = scope["decide"]


def frame_call_source(count: int, n: int, obs_bytes: int) -> str:
    """The text of :meth:`FrameKernel.decide` for ``count`` observers of ``n`` truths,
    unrolled (no loop, no list per call): each observer ``None`` (stored as NaN, which the
    kernel reads as missing) or a list or tuple of n floats without NaN, else ``None`` is
    returned (the checked path); the [0, 1] check is the kernel's. Only numbers and names of
    our own go into it (the free names are :class:`FrameKernel`'s, see there).

    >>> print(frame_call_source(1, 2, 56).splitlines()[4])
            if type(v0_0) is not float or type(v0_1) is not float or v0_0 != v0_0 or v0_1 != v0_1:
    """
    names = [f"o{k}" for k in range(count)]
    lines = ["def decide(observers):", f"    {', '.join(names)}, = observers"]
    truths: list[str] = []
    for o in names:
        vs = [f"v{o[1:]}_{h}" for h in range(n)]
        truths += vs
        checks = [f"type({v}) is not float" for v in vs] + [f"{v} != {v}" for v in vs]
        lines += [f"    if (type({o}) is tuple or type({o}) is list) and len({o}) == {n}:",
                  f"        {', '.join(vs)}, = {o}",
                  f"        if {' or '.join(checks)}:",
                  "            return None",
                  f"    elif {o} is None:",
                  f"        {' = '.join(vs)} = nan",
                  "    else:",
                  "        return None"]
    views = "".join(f"None if {o} is None else View(keys, unpack, masses, {k * obs_bytes}), "
                    for k, o in enumerate(names))
    lines += [f"    store(work, at, {', '.join(truths)})",
              f"    err, code, p = call(work, {count}, n_params)",
              "    if err >= 0 or code < 0 or p >= n_rows:",
              "        return None",
              "    fired, stage = rows[p]",
              "    masses = raw.tobytes()  # the kernel's answers, kept (the buffer is reused)",
              f"    return (outcomes[code], fired, stage, ({views}),",
              "            View(out_keys, unpack_fused, masses, fused_at))"]
    return "\n".join(lines) + "\n"


class MassView(Mapping):
    """Masses keyed by element (a read-only mapping, equal to the dict of the same items)
    whose dict is made on first access: a decision's masses cost nothing until read.

    ``MassView(keys, values)``, or ``MassView(keys, unpack, data, offset)``: the values are
    ``unpack(data, offset)`` (a :class:`struct.Struct`'s ``unpack_from`` over the kernel's
    bytes), decoded on first access too.

    >>> m = MassView(("Sp", "Pa"), [0.25, 0.75])
    >>> m["Pa"], m == {"Sp": 0.25, "Pa": 0.75}, m
    (0.75, True, {'Sp': 0.25, 'Pa': 0.75})
    >>> MassView(("Sp", "Pa"), struct.Struct("2d").unpack_from, struct.pack("3d", 0, .5, .5), 8)
    {'Sp': 0.5, 'Pa': 0.5}
    """

    __slots__ = ("_keys", "_values", "_data", "_offset", "_dict")

    def __init__(self, keys: Sequence[str], values: Any, data: bytes | None = None,
                 offset: int = 0) -> None:
        self._keys = keys
        self._values = values
        self._data = data
        self._offset = offset
        self._dict: dict[str, float] | None = None

    def _items(self) -> dict[str, float]:
        d = self._dict
        if d is None:
            values = self._values
            if self._data is not None:
                values = values(self._data, self._offset)
            d = self._dict = dict(zip(self._keys, values))
        return d

    def __getitem__(self, key: str) -> float:
        return self._items()[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items())

    def __len__(self) -> int:
        return len(self._items())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, MassView):
            other = other._items()
        return self._items() == other if isinstance(other, dict) else super().__eq__(other)

    __hash__ = None  # type: ignore[assignment]  # as a dict's

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as its keys and values (a Dask worker's decisions travel so)."""
        items = self._items()
        return MassView, (tuple(items), tuple(items.values()))

    def __repr__(self) -> str:
        return repr(self._items())
