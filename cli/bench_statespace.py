"""``dsmt-grasp bench --statespace``: how fast the compiled explorer walks a state space.

Explores Ciardo's Kanban net (``docs/examples/nets/kanban.yaml``, N cards per cell; N = 4:
454,475 states, 3,979,850 edges) with :func:`petri.statespace.statespace` and reports
``states_per_s`` (states over CPU seconds of the exploration, after one warm-up run so numba's
compile or cache load is not counted; ``seconds`` is the CPU time, ``wall_seconds`` the wall
time). Where pm4py is installed (it is optional, never a dependency), its reachability graph
of the same net, read from our PNML export, is timed in the same run on a smaller N (its
explorer is about a thousand times slower) and reported as ``pm4py_states_per_s``.
"""
from __future__ import annotations

import re
import time
from pathlib import Path
from typing import Any

__all__ = ["KANBAN", "kanban_text", "run"]

KANBAN = Path(__file__).resolve().parents[1] / "docs" / "examples" / "nets" / "kanban.yaml"
"""The Kanban net (N = 4 as written)."""


def kanban_text(n: int) -> str:
    """The Kanban net with ``n`` cards per cell."""
    return re.sub(r"tokens: 4", f"tokens: {int(n)}", KANBAN.read_text(encoding="utf-8"))


def run(n: int = 4, *, pm4py_n: int = 2) -> dict[str, Any]:
    """Explore Kanban(``n``) and, where pm4py is installed, time pm4py on Kanban(``pm4py_n``)."""
    import petri

    net = petri.load(kanban_text(n))
    petri.statespace(net, max_states=10)  # warm-up: numba's compile or cache load
    wall, cpu = time.perf_counter(), time.process_time()
    space = petri.statespace(net)
    cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
    figures: dict[str, Any] = {
        "net": f"kanban N={n}", "states": space.states, "edges": space.edges,
        "seconds": round(cpu, 4), "wall_seconds": round(wall, 4),
        "states_per_s": round(space.states / max(cpu, 1e-9)),
        "edges_per_s": round(space.edges / max(cpu, 1e-9)),
    }
    peer = _pm4py(pm4py_n)
    if peer is not None:
        figures.update(peer)
        figures["speedup_over_pm4py"] = round(figures["states_per_s"] / max(peer["pm4py_states_per_s"], 1e-9), 1)
    return figures


def _pm4py(n: int) -> dict[str, Any] | None:
    try:
        import pm4py  # noqa: F401 - optional peer
        from pm4py.objects.petri_net.importer import importer as pnml_importer
        from pm4py.objects.petri_net.utils import reachability_graph
    except ImportError:
        return None
    import os
    import tempfile

    import petri

    text = petri.to_pnml(petri.load(kanban_text(n)))
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "kanban.pnml")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text)
        pnet, initial, _ = pnml_importer.apply(path)
        cpu = time.process_time()
        graph = reachability_graph.construct_reachability_graph(pnet, initial)
        cpu = time.process_time() - cpu
    states = len(graph.states)
    return {"pm4py_net": f"kanban N={n}", "pm4py_states": states,
            "pm4py_states_per_s": round(states / max(cpu, 1e-9))}
