"""The compiled explorer behind :mod:`petri.statespace`: breadth-first search over packed markings.

One table-driven kernel serves every net, so numba compiles it once and caches it. A marking
is packed into ``uint64`` words, a bit field per place (the all-ones field is ω); states are
kept in BFS order (the array is the queue), an open-addressing hash table maps a packed
marking to its number, and each state's successors are one CSR row (``row[s]:row[s+1]`` of
``dst`` and ``via``). The rule is :mod:`petri.semantics`' as :func:`petri.statespace.rule`
tabulates it; guards, constant for given inputs, come as a mask. With ``accelerate`` a new
marking that strictly covers an ancestor on its BFS-tree path, where that growth provably
repeats (no upper test on the grown places, no consumer of a lower priority number than the
steps that grew them), gets ω there (Karp-Miller). :func:`walk` keeps its arrays, so its hot
loop counts no references; :func:`explore` grows its arrays. Loaded by :func:`plain` the
module runs as plain Python: the fallback without numba, and the tests' reference.
"""
from __future__ import annotations

import sys
from contextlib import contextmanager

import numpy as np

__all__ = ["OMEGA", "explore", "reaches_start", "plain", "without_scipy"]


@contextmanager
def without_scipy():
    """scipy hidden, unless loaded: numba imports it to check its version and, on its first
    load or compile, scipy.linalg for ``np.correlate`` (``np.dot`` imports it when used), a
    third of a second the explorer does not need."""
    hidden = next((m for m in ("scipy", "scipy.linalg") if m not in sys.modules), None)
    if hidden is None or "numba.np.arraymath" in sys.modules:
        yield
        return
    sys.modules[hidden] = None  # importing it fails at once
    try:
        yield
    finally:
        if sys.modules.get(hidden, 0) is None:
            del sys.modules[hidden]


PLAIN = globals().get("PLAIN", False)
"""True in the copy :func:`plain` loads: no numba."""

if PLAIN:
    def _jit(f):
        return f
else:
    with without_scipy():
        from numba import njit

    _jit = njit(cache=True, nogil=True)

OMEGA = np.int64(1) << np.int64(62)
"""The unpacked token count that stands for ω (more than any place can hold)."""

_SEED = np.uint64(0x9E3779B97F4A7C15)
COMPLETE, MAX_STATES, OVERFLOW, FULL = 0, 1, 2, 3
"""What :func:`walk` ends with: done, ``max_states`` reached, a field too small, arrays full."""


@_jit
def mix(h, x):
    """``h`` with the word ``x`` mixed in (a splitmix64 step): hashing a packed marking."""
    z = h ^ x
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@_jit
def rehash(states, count, size):
    """A table of ``size`` rows (a power of two; column 0 the state + 1, then its packed
    marking) holding the first ``count`` states."""
    table = np.zeros((size, states.shape[1] + 1), np.uint64)
    for s in range(count):
        h = _SEED
        for w in range(states.shape[1]):
            h = mix(h, states[s, w])
        i = np.int64(h & np.uint64(size - 1))
        while table[i, 0] != 0:
            i = (i + 1) & (size - 1)
        table[i, 0] = s + 1
        table[i, 1:] = states[s]
    return table


@_jit
def unpack(a, r, word, shift, fmask, m):
    """Row ``r`` of ``a`` unpacked into the token counts ``m`` (ω as :data:`OMEGA`)."""
    for p in range(m.shape[0]):
        v = np.int64((a[r, word[p]] >> np.uint64(shift[p])) & fmask[p])
        m[p] = OMEGA if v == np.int64(fmask[p]) else v


@_jit
def pack(m, c, word, shift, fmask, a, r):
    """Row ``c`` of ``m`` packed into row ``r`` of ``a``; the first place too big for its
    field, else -1."""
    for w in range(a.shape[1]):
        a[r, w] = 0
    for p in range(m.shape[1]):
        v = m[c, p]
        if v != OMEGA and v >= np.int64(fmask[p]):
            return p
        a[r, word[p]] |= (fmask[p] if v == OMEGA else np.uint64(v)) << np.uint64(shift[p])
    return -1


@_jit
def walk(cur, states, table, row, dst, via, tree, word, shift, fmask, cond, cstart, eff,
         estart, dword, prio, order, guard, grow_ok, consumer_prio, accelerate, max_states):
    """Explore from state ``cur[1]`` on; ``cur`` holds the state count, the head, the edge
    count and, after :data:`OVERFLOW`, the place. Returns what it ended with."""
    n_places, n_trans, n_words = word.shape[0], prio.shape[0], states.shape[1]
    m = np.zeros(n_places, np.int64)
    anc = np.zeros(n_places, np.int64)
    m2 = np.zeros((n_trans, n_places), np.int64)
    succ = np.zeros((n_trans, n_words), np.uint64)
    hs = np.zeros(n_trans, np.uint64)
    chosen = np.zeros(n_trans, np.int64)
    count, head, n_edges = cur[0], cur[1], cur[2]
    status = COMPLETE
    while head < count and status == COMPLETE:
        if (count + n_trans > states.shape[0] or n_edges + n_trans > dst.shape[0]
                or 2 * (count + n_trans) > table.shape[0]):
            status = FULL
            break
        unpack(states, head, word, shift, fmask, m)
        n = 0
        best = OMEGA
        for j in range(n_trans):  # the enabled transitions of the lowest priority number
            k = order[j]
            if prio[k] > best:
                break
            ok, c = guard[k] != 0, cstart[k]
            while ok and c < cstart[k + 1]:  # ω passes every lower bound
                ok = cond[c, 1] <= m[cond[c, 0]] <= cond[c, 2]
                c += 1
            if ok:
                chosen[n] = k
                n += 1
                if guard[k] == 1:  # certainly fires (not MAYBE): pre-empts higher numbers
                    best = prio[k]
        for c in range(n):  # the successors' keys and hashes
            k = chosen[c]
            if not accelerate:  # every place bounded within its field: add the packed effect
                for w in range(n_words):
                    succ[c, w] = states[head, w] + dword[k, w]
            else:
                for p in range(n_places):
                    m2[c, p] = m[p]
                for e in range(estart[k], estart[k + 1]):
                    if m2[c, eff[e, 0]] != OMEGA:
                        m2[c, eff[e, 0]] += eff[e, 1]
                a, step_prio = head, prio[k]
                while a >= 0:  # Karp-Miller: the ancestors it strictly covers
                    unpack(states, a, word, shift, fmask, anc)
                    covers, strict, sound = True, False, True
                    for p in range(n_places):
                        covers = covers and m2[c, p] >= anc[p]
                        if m2[c, p] > anc[p]:
                            strict = True
                            sound = sound and (m2[c, p] == OMEGA or (
                                grow_ok[p] and consumer_prio[p] >= step_prio))
                    if covers and strict and sound:
                        for p in range(n_places):
                            if m2[c, p] > anc[p]:
                                m2[c, p] = OMEGA
                    if tree[a, 1] >= 0:
                        step_prio = max(step_prio, prio[tree[a, 1]])
                    a = tree[a, 0]
                bad = pack(m2, c, word, shift, fmask, succ, c)
                if bad >= 0:
                    cur[3] = bad
                    status = OVERFLOW
            hs[c] = _SEED
            for w in range(n_words):
                hs[c] = mix(hs[c], succ[c, w])
        mask = table.shape[0] - 1
        for c in range(n if status == COMPLETE else 0):  # look them up (written here: a call
            slot = np.int64(hs[c] & np.uint64(mask))     # would count references)
            while table[slot, 0] != 0:
                w = 0
                while w < n_words and table[slot, w + 1] == succ[c, w]:
                    w += 1
                if w == n_words:
                    break
                slot = (slot + 1) & mask
            target = np.int64(table[slot, 0]) - 1
            if target < 0:
                if count >= max_states:
                    status = MAX_STATES
                    break
                target = count
                table[slot, 0] = count + 1
                for w in range(n_words):
                    table[slot, w + 1] = states[count, w] = succ[c, w]
                if accelerate:
                    tree[count, 0], tree[count, 1] = head, chosen[c]
                count += 1
            dst[n_edges], via[n_edges] = target, chosen[c]
            n_edges += 1
        if status == COMPLETE:
            head += 1
            row[head] = n_edges
    cur[0], cur[1], cur[2] = count, head, n_edges
    return status


@_jit
def _doubled(a):
    """``a`` with as many zero rows again."""
    return np.concatenate((a, np.zeros_like(a)))


@_jit
def explore(m0, word, shift, fmask, n_words, guard, accelerate, max_states, cond, cstart, eff,
            estart, prio, order, grow_ok, consumer_prio):
    """The graph from ``m0``: ``(status, place that overflowed or -1, states, row, dst, via)``."""
    dword = np.zeros((prio.shape[0], n_words), np.uint64)  # each effect as words to add
    for k in range(prio.shape[0]):  # (two's complement: a valid firing borrows from no field)
        for e in range(estart[k], estart[k + 1]):
            dword[k, word[eff[e, 0]]] += np.uint64(eff[e, 1]) << np.uint64(shift[eff[e, 0]])
    states = np.zeros((1024, n_words), np.uint64)
    tree = np.full((1024 if accelerate else 1, 2), -1, np.int32)
    row = np.zeros(1025, np.int64)
    dst = np.zeros(4096, np.int32)
    via = np.zeros(4096, np.int32)
    cur = np.array([1, 0, 0, -1], np.int64)
    cur[3] = pack(m0.reshape(1, m0.shape[0]), 0, word, shift, fmask, states, 0)
    cur[0] = 1 if cur[3] < 0 else 0
    table = rehash(states, cur[0], 2048)
    status = FULL if cur[3] < 0 else OVERFLOW
    while status == FULL:
        status = walk(cur, states, table, row, dst, via, tree, word, shift, fmask, cond, cstart,
                      eff, estart, dword, prio, order, guard, grow_ok, consumer_prio, accelerate,
                      max_states)
        need, size = cur[0] + prio.shape[0], table.shape[0]
        while status == FULL and states.shape[0] < need:
            states, row = _doubled(states), _doubled(row)
            tree = _doubled(tree) if accelerate else tree
        while status == FULL and dst.shape[0] < cur[2] + prio.shape[0]:
            dst, via = _doubled(dst), _doubled(via)
        while status == FULL and size < 2 * need:
            size *= 2
        if size > table.shape[0]:
            table = rehash(states, cur[0], size)
    count, head, n_edges = cur[0], cur[1], cur[2]
    return (status, cur[3] if status == OVERFLOW else -1, states[:count], row[:head + 1],
            dst[:n_edges], via[:n_edges])


@_jit
def reaches_start(row, dst, count):
    """Whether state 0 is reachable from every state (the reversed graph from 0 reaches all)."""
    start = np.zeros(count + 1, np.int64)  # the reversed graph, by a counting sort of dst
    for e in range(dst.shape[0]):
        start[dst[e] + 1] += 1
    start = np.cumsum(start)
    src = np.zeros(dst.shape[0], np.int32)
    fill = start[:count].copy()
    for s in range(row.shape[0] - 1):
        for e in range(row[s], row[s + 1]):
            src[fill[dst[e]]] = s
            fill[dst[e]] += 1
    seen = np.zeros(count, np.bool_)
    queue = np.zeros(count, np.int32)
    seen[0], n, h = True, 1, 0
    while h < n:
        for e in range(start[queue[h]], start[queue[h] + 1]):
            if not seen[src[e]]:
                seen[src[e]] = True
                queue[n] = src[e]
                n += 1
        h += 1
    return n == count


def plain():
    """This module loaded a second time without numba: the same functions as plain Python."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("petri._statespace_plain", __file__)
    module = importlib.util.module_from_spec(spec)
    module.PLAIN = True
    spec.loader.exec_module(module)
    return module
