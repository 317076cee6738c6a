"""The compiled explorer behind :mod:`petri.statespace`: breadth-first search over packed markings.

One table-driven kernel serves every net (so numba compiles it once and caches the machine
code; nothing is generated per net): markings are packed into ``W`` ``uint64`` words (a bit
field per place, its width chosen by :mod:`petri.statespace`), states are stored in BFS order
in one growing array (the array *is* the queue), an open-addressing hash table maps a packed
marking to its state number, and the successors of each state are written as one CSR row
(``row[s]:row[s+1]`` in ``dst``/``via``), which gives the graph, its counts and reversibility.

The field value ``2**bits - 1`` stands for ω (Karp-Miller: a place that grows without
bound); unpacked, it is :data:`OMEGA`. With ``accelerate`` set, a new marking that strictly
covers an ancestor on its BFS-tree path, where that growth provably repeats (the grown places
have no capacity, no inhibitor arc, and no consumer of a lower priority number than the steps
that grew them), gets ω on the grown places, as in Murata's coverability tree.

The firing rule is :mod:`petri.semantics`' (one definition): its token conditions and
effects are tabulated by :func:`petri.statespace.rule_array`, which the kernel's enabling
test and :func:`fire` below only read; guards are constant for given inputs and arrive as a mask. The module is one source run two
ways: imported normally its functions are numba-compiled (``cache=True``); loaded by
:func:`plain` they stay Python (the fallback, and the reference the tests compare against).
"""
from __future__ import annotations

import numpy as np

__all__ = ["OMEGA", "STATUS", "TESTS", "fire", "explore_kernel", "reverse_kernel", "plain"]

PLAIN = globals().get("PLAIN", False)
"""True in the copy :func:`plain` loads: no numba."""

if PLAIN:
    def _jit(f):
        return f
else:
    from numba import njit as _njit

    _jit = _njit(cache=True, nogil=True)

OMEGA = np.int64(1) << np.int64(62)
"""The unpacked token count that stands for ω (more than any place can hold)."""

STATUS = {0: "complete", 1: "max-states", 2: "overflow"}
"""What ``explore_kernel``'s status code means."""

_EMPTY = -1
_NO_PRIORITY = np.int64(1) << np.int64(62)
_NEVER = np.uint64(0xFFFFFFFFFFFFFFFF)
_HEADER = 4
"""Entries before the per-transition segments in a rule array."""
TESTS = (">=", "<", "<=")
"""The token tests of :data:`petri.semantics.TOKEN_TESTS`, numbered as the rule array has them."""


@_jit
def fire(m, k, rule):
    """Fire transition ``k`` on ``m`` in place: add :func:`petri.semantics.effect` (a place
    at ω stays ω)."""
    base = _HEADER + 4 * k
    at = rule[3]
    for e in range(rule[base + 2], rule[base + 3]):
        p = rule[at + 2 * e]
        if m[p] != OMEGA:
            m[p] += rule[at + 2 * e + 1]


@_jit
def mix(a, r):
    """A 64-bit hash of row ``r`` of the packed markings ``a`` (splitmix64 steps). Rows are
    named by index, never sliced: a view in the hot loop costs reference counting."""
    h = np.uint64(0x9E3779B97F4A7C15)
    for w in range(a.shape[1]):
        z = h ^ a[r, w]
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        h = z ^ (z >> np.uint64(31))
    return h


@_jit
def unpack(a, r, word, shift, fmask, m):
    """Row ``r`` of ``a`` unpacked into the token counts ``m`` (ω as :data:`OMEGA`)."""
    for p in range(m.shape[0]):
        v = np.int64((a[r, word[p]] >> np.uint64(shift[p])) & fmask[p])
        m[p] = OMEGA if v == np.int64(fmask[p]) else v


@_jit
def pack(m, word, shift, fmask, a, r):
    """Pack ``m`` into row ``r`` of ``a``; returns the first place too big for its field,
    else -1."""
    for w in range(a.shape[1]):
        a[r, w] = 0
    for p in range(m.shape[0]):
        v = m[p]
        if v == OMEGA:
            f = fmask[p]
        else:
            if v >= np.int64(fmask[p]):
                return p
            f = np.uint64(v)
        a[r, word[p]] |= f << np.uint64(shift[p])
    return -1


@_jit
def find(table, a, r, h):
    """The slot of row ``r`` of ``a`` in ``table``: the row holding it (column 0: its state
    + 1, then the key's words), or the empty row (column 0 is 0) where it belongs."""
    n = table.shape[0] - 1
    i = np.int64(h & np.uint64(n))
    w = a.shape[1]
    while True:
        if table[i, 0] == 0:
            return i
        same = True
        for j in range(w):
            if table[i, j + 1] != a[r, j]:
                same = False
                break
        if same:
            return i
        i = (i + 1) & n


@_jit
def store(table, slot, state, a, r):
    """Put row ``r`` of ``a`` into ``table`` at ``slot`` as state ``state``."""
    table[slot, 0] = np.uint64(state + 1)
    for j in range(a.shape[1]):
        table[slot, j + 1] = a[r, j]


@_jit
def rehash(states, count, size):
    """A table of ``size`` rows (a power of two) holding the first ``count`` states."""
    table = np.zeros((size, states.shape[1] + 1), np.uint64)
    for s in range(count):
        store(table, find(table, states, s, mix(states, s)), s, states, s)
    return table


@_jit
def explore_kernel(m0, word, shift, fmask, nwords, rule, prio, order, guard_ok,
                   grow_ok, consumer_prio, accelerate, max_states, dword):
    n_places = m0.shape[0]
    n_trans = prio.shape[0]
    cond_at = rule[2]
    eff_at = rule[3]
    size = 1024
    states = np.zeros((size, nwords), np.uint64)
    tree = size if accelerate else 1  # the BFS tree is only walked to accelerate
    parent = np.full(tree, -1, np.int32)
    parent_t = np.full(tree, -1, np.int32)
    table = np.zeros((2 * size, nwords + 1), np.uint64)
    row = np.zeros(size + 1, np.int64)
    edge_size = 4096
    dst = np.zeros(edge_size, np.int32)
    via = np.zeros(edge_size, np.int32)
    bounds = np.zeros(n_places, np.int64)
    fired = np.zeros(n_trans, np.bool_)
    m = np.zeros(n_places, np.int64)
    anc = np.zeros(n_places, np.int64)
    chosen = np.zeros(n_trans, np.int64)
    succ = np.zeros((n_trans, nwords), np.uint64)
    m2buf = np.zeros((n_trans, n_places), np.int64)
    hs = np.zeros(n_trans, np.uint64)
    deadlocks = 0
    n_edges = 0
    status = 0
    bad_place = -1
    conflict = -1

    over = pack(m0, word, shift, fmask, succ, 0)
    if over >= 0:
        return (2, over, states[:0], row[:1], dst[:0], via[:0], bounds, fired, 0, 0, -1)
    for w in range(nwords):
        states[0, w] = succ[0, w]
    store(table, find(table, succ, 0, mix(succ, 0)), 0, succ, 0)
    for p in range(n_places):
        bounds[p] = m0[p]
    count = 1
    head = 0
    while head < count:
        unpack(states, head, word, shift, fmask, m)
        fast = not accelerate
        if fast:
            for p in range(n_places):
                if m[p] == OMEGA:
                    fast = False
                    break
        n_chosen = 0
        best = _NO_PRIORITY
        for j in range(n_trans):
            k = order[j]
            if prio[k] > best:
                break
            g = guard_ok[k]
            if g == 0:
                continue
            # Token conditions of petri.semantics.conditions, tabulated as (place, test,
            # bound) with the tests numbered as in TESTS: >=, <, <=. ω passes >= and fails
            # < and <= (no ω place has those). Written here, not called: the hot loop.
            ok = True
            for cc in range(rule[_HEADER + 4 * k], rule[_HEADER + 4 * k + 1]):
                v = m[rule[cond_at + 3 * cc]]
                test = rule[cond_at + 3 * cc + 1]
                bound = rule[cond_at + 3 * cc + 2]
                if test == 0:
                    if v < bound:
                        ok = False
                        break
                elif test == 1:
                    if v >= bound:
                        ok = False
                        break
                elif v > bound:
                    ok = False
                    break
            if ok:
                chosen[n_chosen] = k
                n_chosen += 1
                if g == 1:  # certainly fires: nothing of a higher number can
                    best = prio[k]
        if n_chosen == 0:
            deadlocks += 1
        elif n_chosen > 1 and conflict < 0:
            conflict = head
        for c in range(n_chosen):  # the successors: keys, then their hashes
            k = chosen[c]
            over = -1
            if fast:
                # No ω here and no acceleration, so every place is bounded (P-invariants,
                # capacities) within its field: add k's packed effect, nothing can overflow.
                for w in range(nwords):
                    succ[c, w] = states[head, w] + dword[k, w]
            else:
                m2 = m2buf[c]
                m2[:] = m
                fire(m2, k, rule)
                if accelerate:
                    a = head
                    step_prio = prio[k]
                    while a >= 0:
                        unpack(states, a, word, shift, fmask, anc)
                        covers = True
                        strict = False
                        for p in range(n_places):
                            if m2[p] < anc[p]:
                                covers = False
                                break
                            if m2[p] > anc[p]:
                                strict = True
                        if covers and strict:
                            sound = True
                            for p in range(n_places):
                                if m2[p] > anc[p] and m2[p] != OMEGA and (
                                        not grow_ok[p] or consumer_prio[p] < step_prio):
                                    sound = False
                                    break
                            if sound:
                                for p in range(n_places):
                                    if m2[p] > anc[p]:
                                        m2[p] = OMEGA
                        if parent_t[a] >= 0 and prio[parent_t[a]] > step_prio:
                            step_prio = prio[parent_t[a]]
                        a = parent[a]
                over = pack(m2, word, shift, fmask, succ, c)
            if over >= 0:
                status = 2
                bad_place = over
                break
            hs[c] = mix(succ, c)
        if status != 0:
            break
        sink = np.uint64(0)
        mask = np.uint64(table.shape[0] - 1)
        for c in range(n_chosen):  # touch their slots: the misses overlap
            sink += table[np.int64(hs[c] & mask), 0]
        if sink == _NEVER:
            status = 3
        for c in range(n_chosen):
            k = chosen[c]
            h = hs[c]
            slot = find(table, succ, c, h)
            target = np.int64(table[slot, 0]) - 1
            if target == _EMPTY:
                if count >= max_states:
                    status = 1
                    break
                if count == size:
                    size *= 2
                    grown = np.zeros((size, nwords), np.uint64)
                    grown[:count] = states[:count]
                    states = grown
                    if accelerate:
                        g1 = np.full(size, -1, np.int32)
                        g1[:count] = parent[:count]
                        parent = g1
                        g2 = np.full(size, -1, np.int32)
                        g2[:count] = parent_t[:count]
                        parent_t = g2
                    g3 = np.zeros(size + 1, np.int64)
                    g3[:count + 1] = row[:count + 1]
                    row = g3
                target = count
                for w in range(nwords):
                    states[count, w] = succ[c, w]
                if accelerate:
                    parent[count] = head
                    parent_t[count] = k
                if fast:
                    for e in range(rule[_HEADER + 4 * k + 2], rule[_HEADER + 4 * k + 3]):
                        p = rule[eff_at + 2 * e]
                        if m[p] + rule[eff_at + 2 * e + 1] > bounds[p]:
                            bounds[p] = m[p] + rule[eff_at + 2 * e + 1]
                else:
                    for p in range(n_places):
                        if m2buf[c, p] > bounds[p]:
                            bounds[p] = m2buf[c, p]
                count += 1
                if 2 * count > table.shape[0]:
                    table = rehash(states, count, 2 * table.shape[0])
                else:
                    store(table, slot, target, succ, c)
            if n_edges == edge_size:
                edge_size *= 2
                d2 = np.zeros(edge_size, np.int32)
                d2[:n_edges] = dst[:n_edges]
                dst = d2
                v2 = np.zeros(edge_size, np.int32)
                v2[:n_edges] = via[:n_edges]
                via = v2
            dst[n_edges] = np.int32(target)
            via[n_edges] = k
            n_edges += 1
            fired[k] = True
        if status != 0:
            break
        head += 1
        row[head] = n_edges
    return (status, bad_place, states[:count], row[:head + 1], dst[:n_edges],
            via[:n_edges], bounds, fired, deadlocks, head, conflict)

@_jit
def reverse_kernel(row, dst, count):
    """Whether state 0 is reachable from every state (the reverse graph from 0 reaches all)."""
    indeg = np.zeros(count + 1, np.int64)
    for e in range(dst.shape[0]):
        indeg[dst[e] + 1] += 1
    for s in range(count):
        indeg[s + 1] += indeg[s]
    src = np.zeros(dst.shape[0], np.int64)
    fill = indeg[:count].copy()
    for s in range(count):
        for e in range(row[s], row[s + 1]):
            d = dst[e]
            src[fill[d]] = s
            fill[d] += 1
    seen = np.zeros(count, np.bool_)
    queue = np.zeros(count, np.int64)
    seen[0] = True
    n = 1
    h = 0
    while h < n:
        s = queue[h]
        h += 1
        for e in range(indeg[s], indeg[s + 1]):
            u = src[e]
            if not seen[u]:
                seen[u] = True
                queue[n] = u
                n += 1
    return n == count



def plain():
    """This module loaded a second time without numba: the same functions as plain Python."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("petri._statespace_plain", __file__)
    module = importlib.util.module_from_spec(spec)
    module.PLAIN = True
    spec.loader.exec_module(module)
    return module
