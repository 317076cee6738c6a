"""The pictures in docs/img/ are what the code draws now (issue 13, item 2): each is committed
with its DOT source, and the DOT the code makes today must equal it. Compared as DOT text, not
pixels (Graphviz versions differ in pixels). When this fails, run ``make docs-images``."""
from __future__ import annotations

from pathlib import Path

import pytest

from cli.report.docs_images import PICTURES, draw

IMG = Path(__file__).resolve().parents[2] / "docs" / "img"
DOCS = IMG.parent


@pytest.mark.parametrize("name", sorted(PICTURES))
def test_the_committed_picture_is_what_the_code_draws(name):
    committed = IMG / f"{name}.dot"
    assert committed.is_file() and (IMG / f"{name}.png").is_file(), \
        f"docs/img/{name}.dot/.png missing: run make docs-images"
    assert draw(name).source == committed.read_text(encoding="utf-8"), \
        f"docs/img/{name} is stale: run make docs-images and commit docs/img/"


def test_every_picture_the_docs_show_is_generated():
    shown = {line.split("](", 1)[1].split(")", 1)[0].rsplit("/", 1)[-1]
             for page in [*DOCS.glob("*.md"), DOCS.parent / "README.md"]
             for line in page.read_text(encoding="utf-8").splitlines() if "](" in line and "img/" in line}
    assert shown and shown <= {f"{name}.png" for name in PICTURES}


def test_both_trace_pages_tell_the_same_story_about_read_arcs():
    reading = (DOCS / "reading-traces.md").read_text(encoding="utf-8")
    tools = (DOCS / "engine-tools.md").read_text(encoding="utf-8")
    for page in (reading, tools):
        assert "--read-arcs" in page and "collapsed" in page
    assert "returns a `Skeleton`" in tools
