"""Issue 14 item 3: ``check`` stays near linear on a long plain chain (it was cubic: the
exact invariants on dense rows, then the Karp-Miller ancestor walk of the skeleton once the
invariants gave no bounds). Above ``petri.invariants.MAX_CELLS`` the invariants are refused
in one line, and a net whose transitions never add tokens is bounded by its initial tokens."""
from __future__ import annotations

import pytest

import petri
from petri.invariants import MAX_CELLS, InvariantLimit, p_invariants


def _chain(n: int) -> str:
    places = "\n".join(f"  p{i}: {{}}" for i in range(1, n + 1))
    moves = "\n".join(f"  - {{id: t{i}, in: [p{i}], out: [p{i + 1}]}}" for i in range(n))
    return f"net: chain\nplaces:\n  p0: {{tokens: 1}}\n{places}\ntransitions:\n{moves}\n"


def test_the_invariants_of_a_net_above_the_limit_are_refused_in_one_line():
    net = petri.load(_chain(600))
    assert 601 * 600 > MAX_CELLS
    with pytest.raises(InvariantLimit, match=r"601 x 600 entries, above the limit of 250,000 "
                                             r"\(petri\.invariants\.MAX_CELLS\)"):
        p_invariants(net)


def test_check_of_a_long_chain_ends_with_every_marking_and_a_warning_for_the_invariants():
    report = petri.check(petri.load(_chain(2000)))
    assert report.stats["markings"] == 2001 and report.stats["skeleton_complete"]
    assert not report.findings
    assert [w.kind for w in report.warnings] == ["invariants"]
    assert "MAX_CELLS" in report.warnings[0].message


def test_a_chain_below_the_limit_keeps_its_one_invariant():
    (invariant,) = p_invariants(petri.load(_chain(300)))
    assert invariant == {f"p{i}": 1 for i in range(301)}
