"""The cascade of a frame (SPEC section 10): the groups A, B, C, D and the names the nets use.

For a frame of n >= 2 hypotheses with pairs P (a pair (x, y): on a tie the second, y, wins):

- A = [θi ∩ (θj ∪ θk) for θi in frame order, for (θj, θk) in P with θi not in the pair] -> θi
- B = [θj ∩ θk for (θj, θk) in P],  C = [θj ∪ θk for (θj, θk) in P],  D = the singletons

For the shipped frame this is SPEC section 5 exactly. The generator (:mod:`cli.pipeline.netgen`)
writes the nets from it and ``check``'s sampler (:mod:`cli.pipeline.sampler`) draws its edge
cases from it, so both follow one definition.

>>> c = cascade()
>>> [a.element for a in c.A]
['Sp&Pa|Sp&Cy', 'Sp&Pa|Pa&Cy', 'Sp&Cy|Pa&Cy']
>>> [(b.read, b.pair) for b in c.B]
[('b_SpPa', ('Sp', 'Pa')), ('b_SpCy', ('Sp', 'Cy')), ('b_PaCy', ('Cy', 'Pa'))]
>>> c.support("Sp", ("Sp", "Pa"))
['d_Sp', 'c_SpCy']
"""
from __future__ import annotations

from dataclasses import dataclass

from cli.pipeline.frame import FrameSpec, load

__all__ = ["Member", "Cascade", "cascade"]


@dataclass(frozen=True)
class Member:
    """One element of a group: its canonical element, the data place that reads its mass,
    the hypothesis it decides for (A, D) or the pair it weighs (B, C), and a short label."""

    element: str
    read: str
    label: str
    hypothesis: str | None = None
    pair: tuple[str, str] | None = None


@dataclass(frozen=True)
class Cascade:
    """The groups of SPEC section 10 for one frame, each in argmax order."""

    spec: FrameSpec
    A: tuple[Member, ...]
    B: tuple[Member, ...]
    C: tuple[Member, ...]
    D: tuple[Member, ...]
    pair_names: dict

    @property
    def groups(self) -> dict[str, tuple[Member, ...]]:
        """``{"A": ..., "B": ..., "C": ..., "D": ...}``."""
        return {"A": self.A, "B": self.B, "C": self.C, "D": self.D}

    def union_read(self, a: str, b: str) -> str:
        """The data place reading m(a ∪ b)."""
        return f"c_{self.pair_names[frozenset((a, b))]}"

    def support(self, z: str, pair: tuple[str, str]) -> list[str]:
        """The reads summed for s(z) in sub_p2: m(z) + Σ_{l ∉ pair} m(z ∪ θl), l in frame order."""
        return [f"d_{z}"] + [self.union_read(z, l) for l in self.spec.ids if l not in pair]


def _pair_names(spec: FrameSpec) -> dict:
    """Each unordered pair's name: the two ids in frame order, joined (with ``_`` when plain
    joining would make two pairs' names equal)."""
    order = {h: i for i, h in enumerate(spec.ids)}
    pairs = [tuple(sorted(p, key=order.__getitem__)) for p in spec.pairs]
    plain = ["".join(p) for p in pairs]
    sep = "" if len(set(plain)) == len(plain) and not set(plain) & set(spec.ids) else "_"
    return {frozenset(p): sep.join(p) for p in pairs}


def cascade(spec: FrameSpec | None = None) -> Cascade:
    """The :class:`Cascade` of ``spec`` (default the shipped frame)."""
    spec = spec or load()
    frame = spec.frame
    names = _pair_names(spec)
    ordered = {p: tuple(sorted(p, key=spec.ids.index)) for p in spec.pairs}
    single_a = all(sum(1 for p in spec.pairs if h not in p) == 1 for h in spec.ids)
    A = []
    for h in spec.ids:
        for j, k in spec.pairs:
            if h in (j, k):
                continue
            a, b = ordered[(j, k)]
            element = str(frame.parse(f"{h}&({a}|{b})"))
            read = f"a_{h}" if single_a else f"a_{h}_{names[frozenset((j, k))]}"
            A.append(Member(element, read, f"{h}&({a}|{b})", hypothesis=h, pair=(j, k)))
    B, C = [], []
    for j, k in spec.pairs:
        a, b = ordered[(j, k)]
        name = names[frozenset((j, k))]
        B.append(Member(str(frame.parse(f"{a}&{b}")), f"b_{name}", f"{a}&{b}", pair=(j, k)))
        C.append(Member(str(frame.parse(f"{a}|{b}")), f"c_{name}", f"{a}|{b}", pair=(j, k)))
    D = [Member(h, f"d_{h}", h, hypothesis=h) for h in spec.ids]
    return Cascade(spec, tuple(A), tuple(B), tuple(C), tuple(D), names)
