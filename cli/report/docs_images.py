"""The pictures in ``docs/img/``, drawn by the code they document (``make docs-images``).

Each picture is committed twice: as PNG (for the pages) and as its DOT source (``.dot``),
which ``tests/report/test_docs_images.py`` compares with what the code draws now, so a change
to the renderer or the nets that leaves a stale picture fails the suite (DOT text, not pixels:
Graphviz versions differ in their pixels).

Run ``python -m cli.report.docs_images [FOLDER]`` (default ``docs/img``); the PNGs need
Graphviz's ``dot``, the DOT files do not.
"""
from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["PICTURES", "draw", "write_all"]

#: The traced frame of the README's and reading-traces.md's picture (SPEC section 5: cylinder
#: through ``sub_p1``) and the frame where the gate holds (Table 4).
TRACE_AT = 4.08
HOLD_AT = 3.14


def _trace_at(t: float) -> Any:
    from cli.pipeline import Pipeline
    from cli.report.simulate import simulate
    from petri.render import render_trace

    pipeline = Pipeline()
    result = simulate(pipeline, t_end=max(t, 0.01), trace_at=t)
    decided = result.traced
    return render_trace(pipeline.net, decided.trace, values=pipeline.bind(decided.fused))


def _net(name: str, **options: Any) -> Callable[[], Any]:
    def draw_net() -> Any:
        from cli.netref import load_net
        from petri.render import render_net

        return render_net(load_net(name), **options)
    return draw_net


#: File stem -> a function drawing it (a ``graphviz.Digraph``).
PICTURES: dict[str, Callable[[], Any]] = {
    "trace-4.08s": lambda: _trace_at(TRACE_AT),
    "trace-3.14s": lambda: _trace_at(HOLD_AT),
    "decision-overview": _net("decision", collapse=True),
    "sub_p2": _net("sub_p2"),
}


def draw(name: str) -> Any:
    """The picture ``name`` (a key of :data:`PICTURES`) as a ``graphviz.Digraph``."""
    return PICTURES[name]()


def write_all(folder: str | Path = "docs/img", png: bool = True) -> list[Path]:
    """Write every picture's ``.dot`` (and, with ``png``, ``.png``) into ``folder``."""
    from cli.atomic import atomic_write_bytes, atomic_write_text

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in PICTURES:
        graph = draw(name)
        atomic_write_text(out / f"{name}.dot", graph.source)
        written.append(out / f"{name}.dot")
        if png:
            atomic_write_bytes(out / f"{name}.png", graph.pipe(format="png"))
            written.append(out / f"{name}.png")
    return written


if __name__ == "__main__":  # pragma: no cover - the make target
    for path in write_all(sys.argv[1] if len(sys.argv) > 1 else "docs/img"):
        print(f"wrote {path}")
