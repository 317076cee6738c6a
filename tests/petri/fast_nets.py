"""Nets and edge values shared by the fast-path tests (generated code, batch)."""
from __future__ import annotations

from pathlib import Path

import petri
from cli.pipeline.binder import MassBinder

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"
NETS = [ROOT / "nets" / f"{n}.yaml" for n in ("decision", "sub_p1", "sub_p2", "sub_p3")]
FIXTURE_NETS = [FIXTURES / f for f in (
    "core_root.yaml", "core_sub.yaml", "core_twice.yaml", "core_loop.yaml", "ext_cascade.yaml",
    "ext_conflict.yaml", "ext_exclusive.yaml", "ext_gaps.yaml", "ext_grow.yaml",
    "ext_keyed.yaml", "ext_pick.yaml")]

#: values that sit on the nets' thresholds, ties and zeros, besides random ones
EDGES = [0.0, 1.0, 0.25, 0.25 - 1e-12, 0.25 + 1e-12, 0.3, 0.3 - 1e-12, 0.3 + 1e-12, 0.5, 0.9]


def _machine(path: Path) -> petri.Machine:
    binder = MassBinder() if path.parent.name == "nets" else None
    # a small step bound keeps the cycling fixtures quick
    return petri.compile(petri.load(path, binder=binder), binder=binder, max_steps=60)


MACHINES = {p.name: _machine(p) for p in NETS + FIXTURE_NETS}
