"""Compile a net into numba source: ``net(v, p) -> (outcome code, path code)`` per row.

The numba backend of the batch path, printed like :mod:`petri.codegen` from the checked guard
tree and identifiers of our own. Only a :func:`~petri.codegen.cascade` compiles: the function
walks its places in topological order, evaluating at the token's place the guards of each
priority level once; the path code is the trie node. Anything unusual (a conflict, the step
bound, no outcome, a division by zero) returns ``(-1, -1)`` and the row is re-run on the
single-run path, which gives its result or its :class:`~petri.errors.RunError`.

numba is imported only when a function is loaded, from ``<sha256>.py`` in :func:`cache_dir`,
so numba's ``cache=True`` keeps the machine code beside it across processes.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import stat
import sys
import tempfile
import threading
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from petri.codegen import cascade, outcome_table
from petri.engine import Machine, compile as compile_net
from petri.errors import BackendError, RunError
from petri.guards import Apply, Node, Printer, argmax_chain, argmax_floor, walk
from petri.model import FlatNet, Net

__all__ = ["JitSource", "JitNet", "net_source", "load_module", "cache_dir", "available",
           "HEADER", "DECORATOR", "INLINE", "MAX_PATHS", "SENTINEL"]

MAX_PATHS = 1 << 16
"""Nets with more possible fired sequences are not compiled."""
SENTINEL = -1
"""The outcome and path code of a row to re-run on the reference path."""
HEADER = "import math\nimport numpy as np\nfrom numba import njit, prange\n\n"
"""The imports every generated module starts with."""
DECORATOR = "@njit(cache=True, error_model='numpy', nogil=True)"
"""The decorator of the generated scalar functions."""
INLINE = DECORATOR[:-1] + ", inline='always')"
"""The decorator of small helpers (inlined by numba at each call: fast, costs compile time)."""

_modules: dict[str, ModuleType] = {}
_lock = threading.Lock()


def available() -> bool:
    """Whether numba can be imported (the numba backend is usable)."""
    try:
        import numba  # noqa: F401
    except Exception:  # pragma: no cover - depends on the environment
        return False
    return True


def cache_dir() -> Path:
    """The folder of the generated modules: ``$XDG_CACHE_HOME/dsmt-grasp/jit`` (default
    ``~/.cache``, made with mode 0700). What is imported from it is trusted, so when it is not
    writable, or it or its parent is not the current user's own or others can write to it,
    this process's own fresh temporary folder (mode 0700) instead.
    """
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    root = Path(base) / "dsmt-grasp" / "jit"
    try:
        root.mkdir(mode=0o700, parents=True, exist_ok=True)
        for folder in (root.parent, root):
            _check_private(folder)
        probe = root / f".probe-{os.getpid()}"
        probe.write_text("")
        probe.unlink()
        return root
    except OSError:
        return _private_dir()


_private: Path | None = None


def _private_dir() -> Path:
    """This process's own temporary folder (mode 0700), made on first use."""
    global _private
    if _private is None or not _private.is_dir():
        _private = Path(tempfile.mkdtemp(prefix="dsmt-grasp-jit-"))
    return _private


def _check_private(folder: Path) -> None:
    """Raise ``OSError`` unless ``folder`` is a folder of the current user that neither its
    group nor others can write to."""
    info = folder.stat()
    if not stat.S_ISDIR(info.st_mode):
        raise OSError(f"{folder}: not a folder")
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        raise OSError(f"{folder}: owned by uid {info.st_uid}, not by the current user")
    if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise OSError(f"{folder}: writable by group or others (mode {info.st_mode & 0o777:o})")


def load_module(source: str) -> ModuleType:
    """Import ``source`` from ``<cache_dir>/<sha256>.py`` (written once), cached per hash."""
    digest = hashlib.sha256(source.encode()).hexdigest()
    with _lock:
        module = _modules.get(digest)
        if module is not None:
            return module
        path = cache_dir() / f"{digest}.py"
        if not path.exists() or path.read_text() != source:
            tmp = path.with_name(f".{digest}.{os.getpid()}.tmp")
            tmp.write_text(source)
            os.replace(tmp, path)
        name = f"_dsmt_grasp_jit_{digest[:24]}"
        spec = importlib.util.spec_from_file_location(name, path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
        _modules[digest] = module
        return module


class NumbaPrinter(Printer):
    """Guard trees as numba expressions (the table's ``numba`` column; ``{p}``: the prefix)."""

    backend = "numba"

    def __init__(self, prefix: str) -> None:
        super().__init__(prefix=prefix)
        self.shared: dict[str, str] | None = None

    def wrap(self, text: str) -> str:
        """While :attr:`shared` is a dict (the guards of one place), each distinct ``argmax``
        call becomes a local computed once before them (but for calls with a division, whose
        check keeps its guard)."""
        if (self.shared is None or not text.startswith(f"{self.prefix}_argmax")
                or f"{self.prefix}_div(" in text):
            return text
        return self.shared.setdefault(text, f"a{len(self.shared)}")


def _argmax_helper(em: NumbaPrinter, k: int) -> str:
    """``<prefix>_argmax<k>(e, x0, ..., x<k-1>)``, the target of ``argmax``'s numba spelling,
    from the :func:`~petri.guards.argmax_floor` and :func:`~petri.guards.argmax_chain` the
    other backends spell inline (the floor computed once)."""
    xs = [f"x{i}" for i in range(k)]
    return (f"{DECORATOR}\ndef {em.prefix}_argmax{k}(e, {', '.join(xs)}):\n"
            f"    f = {argmax_floor(em, 'e', xs)}\n"
            f"    return {argmax_chain(em, xs, 'f', 'f')}\n")


def _has_division(tree: Node | None) -> bool:
    return tree is not None and any(isinstance(n, Apply) and n.op == "/" and not n.call
                                    for n in walk(tree))


@dataclass(frozen=True)
class JitSource:
    """``source`` defines ``<name>(v, p)`` and its helpers ``<name>_*`` (prepend
    :data:`HEADER`); ``outcomes[code]`` is an outcome label, ``paths[code]`` the fired
    transition indices; ``inputs`` and ``params`` the orders of ``v`` and ``p``."""

    name: str
    source: str
    outcomes: tuple[str, ...]
    paths: tuple[tuple[int, ...], ...]
    inputs: tuple[str, ...]
    params: tuple[str, ...]


def net_source(machine: Machine) -> JitSource | None:
    """The numba source of ``machine`` as ``net(v, p)``; ``None`` unless it is a
    :func:`~petri.codegen.cascade` with at most :data:`MAX_PATHS` fired sequences."""
    name = "net"
    tables = machine.codegen_tables()
    plan = cascade(tables, MAX_PATHS) if machine.net.outcome_places else None
    if plan is None:
        return None
    outcomes, outcome_of = outcome_table([machine.net.places[p].outcome for p in machine.places])
    em = NumbaPrinter(prefix=name)
    bad = f"return ({SENTINEL}, {SENTINEL})"
    body = [f"def {name}(v, p):", *(f"    v{i} = v[{i}]" for i in range(tables.n_inputs)),
            *(f"    p{j} = p[{j}]" for j in range(tables.n_params))]
    if any(_has_division(t.guard) for t in tables.transitions):
        body.append("    bad = np.zeros(1, np.uint8)")
    body += [f"    place = {plan.start}", "    node = 0", "    n = 0"]
    for p in plan.order:
        body += [f"    if place == {p}:", "        k = -1"]
        em.shared, start = {}, len(body)
        for depth, level in enumerate(plan.levels[p]):
            ind = "        " if depth == 0 else "            "
            if depth:
                body.append("        if k < 0:")
            for pos, t in enumerate(level):
                guard = em.guard(t)
                if _has_division(t.guard):
                    body += [f"{ind}g = {guard}", f"{ind}if bad[0] != 0:", f"{ind}    {bad}"]
                    guard = "g"
                body.append(f"{ind}if {guard}:")
                if pos and tables.choice == "first":
                    body += [f"{ind}    if k < 0:", f"{ind}        k = {int(t.k)}"]
                    continue
                if pos:
                    body += [f"{ind}    if k >= 0:", f"{ind}        {bad}"]
                body.append(f"{ind}    k = {int(t.k)}")
        body[start:start] = [f"        {local} = {call}" for call, local in em.shared.items()]
        em.shared = None
        nodes = plan.nodes_at[p]
        for pos, t in enumerate(t for level in plan.levels[p] for t in level):
            to = t.outputs[0][0] if t.outputs else len(tables.initial)
            step = (plan.next[nodes[0] * plan.n_transitions + t.k] if len(nodes) == 1
                    else f"{name}_T[node * {plan.n_transitions} + {int(t.k)}]")
            body += [f"        {'if' if pos == 0 else 'elif'} k == {int(t.k)}:",
                     f"            place = {int(to)}", f"            node = {step}",
                     "            n += 1"]
    body += [f"    if n > {int(tables.max_steps)}:", f"        {bad}"]
    ends = [(place, code) for place, code in enumerate(outcome_of) if code >= 0]
    for pos, (place, code) in enumerate(ends):
        body += [f"    {'if' if pos == 0 else 'elif'} place == {int(place)}:",
                 f"        return ({int(code)}, node)"]
    body.append(f"    {bad}")
    helpers = [
        f"{INLINE}\ndef {name}_mx(a, b):\n    return b if b > a else a\n",
        f"{INLINE}\ndef {name}_mn(a, b):\n    return b if b < a else a\n",
        f"{INLINE}\ndef {name}_div(a, b, bad):\n    if b == 0.0:\n        bad[0] = 1\n"
        "        return 0.0\n    return a / b\n",
    ]
    arities = {len(n.args) - 1 for t in tables.transitions if t.guard is not None
               for n in walk(t.guard) if isinstance(n, Apply) and n.call and n.op == "argmax"}
    helpers += [_argmax_helper(em, k) for k in sorted(arities)]
    if any(len(plan.nodes_at[p]) > 1 for p in plan.order):
        helpers.append(f"{name}_T = np.array({list(plan.next)!r}, dtype=np.int64)\n")
    source = "\n".join(helpers) + f"\n{DECORATOR}\n" + "\n".join(body) + "\n"
    return JitSource(name, source, outcomes, plan.paths, machine.inputs, tuple(machine.params))


_ROWS = f"""
{DECORATOR}
def run_rows(values, p, outcome, path):
    for i in range(values.shape[0]):
        outcome[i], path[i] = net(values[i], p)
"""


class JitNet:
    """A net compiled with numba: ``run(values)`` -> outcome and path codes per row (rows it
    cannot decide re-run by :func:`petri.batch.rerun`); a net not a cascade is a BackendError."""

    def __init__(self, net: Machine | Net | FlatNet) -> None:
        self.machine = net if isinstance(net, Machine) else compile_net(net)
        src = net_source(self.machine)
        if src is None:
            raise BackendError(
                "the numba backend runs acyclic state machines with outcome places only (one "
                f"token, each place visited once); net {self.machine.net.name!r} is not one; "
                "use petri.batch.BatchMachine")
        self.outcomes = src.outcomes
        self.paths = src.paths
        self.module = load_module(HEADER + src.source + _ROWS)

    def run(self, values: Any, params: Mapping[str, Any] | None = None, *,
            errors: dict[int, RunError] | None = None):
        """``(outcome codes, path codes)`` of every row of ``values`` ``(N, inputs)``."""
        import numpy as np

        from petri.batch import rerun

        v = np.ascontiguousarray(values, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != len(self.machine.inputs):
            raise ValueError(f"values must have shape (rows, {len(self.machine.inputs)}); "
                             f"got {v.shape}")
        bound = self.machine.bind(params)
        p = np.array(list(bound.params.values()), dtype=np.float64)
        outcome = np.empty(len(v), dtype=np.int32)
        path = np.empty(len(v), dtype=np.int32)
        if len(v):
            self.module.run_rows(v, p, outcome, path)
        index = {f: i for i, f in enumerate(self.paths)}
        rerun(bound, np.flatnonzero(outcome < 0), v.__getitem__, outcome, path, self.outcomes,
              index.__getitem__, errors)
        return outcome, path
