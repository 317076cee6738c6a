"""Frames of discernment and their elements as Venn-region bitmasks (SPEC section 1).

A frame of ``n`` hypotheses has ``2**n - 1`` Venn regions; region ``r`` (an int in
``1 .. 2**n - 1``) is the part of the diagram that lies inside exactly the hypotheses whose
bits are set in ``r``.  An element of the hyper-power set D^Θ is the set of regions it covers,
stored as an int whose bit ``r - 1`` says whether region ``r`` is covered (Smarandache's
codification).  Union is OR, intersection is AND, inclusion a mask test and the DSm
cardinality a popcount.  Elements of the free model are exactly the *up-sets* of regions
(a region covered implies every larger region is covered): unions of intersections of atoms.
"""
from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from typing import Union

from dsmt.errors import ExpressionError, ParameterError, excerpt

__all__ = ["Frame", "Element", "ElementLike", "MAX_HYPOTHESES", "MAX_EXPRESSION_DEPTH"]

#: Largest frame supported: masks grow as 2**n bits.
MAX_HYPOTHESES = 12

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_TOKEN = re.compile(r"\s*(?:([A-Za-z_][A-Za-z0-9_]*)|([|∪&∩()∅])|(\S))")
#: Deepest nesting of parentheses in an element expression (deeper is an ExpressionError).
MAX_EXPRESSION_DEPTH = 100


class Frame:
    """A frame of discernment Θ of ``n >= 1`` named hypotheses, in a fixed order.

    The order matters: canonical spellings list atoms in frame order (SPEC section 1).

    Examples
    --------
    >>> frame = Frame(("Sp", "Pa", "Cy"))
    >>> len(frame), frame.names
    (3, ('Sp', 'Pa', 'Cy'))
    >>> str(frame.parse("Sp&(Pa|Cy)"))
    'Sp&Pa|Sp&Cy'
    >>> frame.parse("Cy|Pa") == frame.parse("Pa|Cy")
    True
    """

    __slots__ = ("_names", "_index", "_atoms", "_up", "_full", "_cache")

    def __init__(self, hypotheses: Iterable[str]) -> None:
        if isinstance(hypotheses, str):
            raise ParameterError(
                f"a frame takes a sequence of hypothesis names such as ('Sp', 'Pa', 'Cy'), not "
                f"the string {excerpt(hypotheses)} (which would be one hypothesis per "
                f"character); write Frame(({excerpt(hypotheses)},)) for a single hypothesis")
        if not isinstance(hypotheses, Iterable):
            raise ParameterError(
                "a frame takes a sequence of hypothesis names such as ('Sp', 'Pa', 'Cy'); got "
                f"{'None' if hypotheses is None else type(hypotheses).__name__}")
        names = tuple(hypotheses)
        if not names:
            raise ParameterError("a frame needs at least one hypothesis; got none")
        if len(names) > MAX_HYPOTHESES:
            raise ParameterError(
                f"a frame has at most {MAX_HYPOTHESES} hypotheses; got {len(names)}")
        for name in names:
            if not isinstance(name, str) or not _NAME.match(name):
                raise ParameterError(
                    f"hypothesis name {excerpt(name)} is not valid; expected letters, digits or '_', "
                    "not starting with a digit")
        if len(set(names)) != len(names):
            dup = next(x for x in names if names.count(x) > 1)
            raise ParameterError(f"hypothesis {excerpt(dup)} appears twice in the frame {names}")
        n = len(names)
        regions = range(1, 1 << n)
        self._names = names
        self._index = {name: i for i, name in enumerate(names)}
        self._atoms = tuple(
            sum(1 << (r - 1) for r in regions if r >> h & 1) for h in range(n))
        self._up = (0,) + tuple(
            sum(1 << (s - 1) for s in regions if s & r == r) for r in regions)
        self._full = (1 << ((1 << n) - 1)) - 1
        self._cache: dict[int, str] = {}

    # -- identity -------------------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        """The hypothesis names, in frame order."""
        return self._names

    @property
    def n(self) -> int:
        """The number of hypotheses."""
        return len(self._names)

    def __len__(self) -> int:
        return len(self._names)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Frame):
            return NotImplemented
        return self._names == other._names

    def __hash__(self) -> int:
        return hash(("Frame", self._names))

    def __repr__(self) -> str:
        return f"Frame({self._names!r})"

    def __str__(self) -> str:
        return ",".join(self._names)

    # -- regions and masks -----------------------------------------------------------------
    @property
    def full_mask(self) -> int:
        """The mask of every region (the total ignorance Θ)."""
        return self._full

    def atom_mask(self, index: int) -> int:
        """The mask of hypothesis number ``index`` (0-based)."""
        return self._atoms[index]

    def up_mask(self, region: int) -> int:
        """The mask of all regions that contain ``region`` (its up-closure)."""
        return self._up[region]

    def up_closure(self, mask: int) -> int:
        """The smallest up-set of regions containing ``mask``."""
        out = 0
        for r in _bits(mask):
            out |= self._up[r]
        return out

    def minimal_regions(self, mask: int) -> tuple[int, ...]:
        """The minimal regions of an up-set ``mask``, in canonical order (SPEC section 1)."""
        # r is minimal unless some r minus one hypothesis h is in the mask: shifting the mask
        # left by 2**h moves the bit of that smaller region onto r's (n big-int operations,
        # not one loop per region); regions without h are masked off, which also drops carries.
        covered = 0
        for h, atom in enumerate(self._atoms):
            covered |= (mask << (1 << h)) & atom
        return tuple(sorted(_bits(mask & ~covered), key=_region_key))

    def is_up_set(self, mask: int) -> bool:
        """Whether ``mask`` is an element of the free model (an up-set of regions)."""
        return 0 <= mask <= self._full and all(self._up[r] & ~mask == 0 for r in _bits(mask))

    def element(self, value: "ElementLike") -> "Element":
        """Coerce an :class:`Element` of this frame or an expression text to an Element."""
        if isinstance(value, Element):
            if value.frame != self:
                raise ExpressionError(
                    f"element {value} belongs to frame {value.frame}, not to frame {self}")
            return value
        if isinstance(value, str):
            return self.parse(value)
        raise ExpressionError(
            f"expected an element expression (str) or Element; got {type(value).__name__}")

    def from_mask(self, mask: int) -> "Element":
        """The element covering the regions of ``mask``; it must be an up-set of regions."""
        if not isinstance(mask, int) or not self.is_up_set(mask):
            raise ExpressionError(
                f"mask {excerpt(mask)} is not an element of the free model of frame {self} "
                "(expected an up-set of Venn regions)")
        return Element._make(self, mask)

    # -- named elements ---------------------------------------------------------------------
    @property
    def atoms(self) -> tuple["Element", ...]:
        """The singletons θ1 .. θn, in frame order."""
        return tuple(Element._make(self, m) for m in self._atoms)

    @property
    def theta(self) -> "Element":
        """The total ignorance θ1 ∪ ... ∪ θn."""
        return Element._make(self, self._full)

    @property
    def empty(self) -> "Element":
        """The empty element ∅."""
        return Element._make(self, 0)

    def hyperpower(self) -> tuple["Element", ...]:
        """All elements of D^Θ (free model), ∅ first, in canonical order; n <= 5.

        >>> len(Frame(("A", "B", "C")).hyperpower())
        19
        """
        from dsmt.lattice import hyperpower

        return hyperpower(self)

    # -- text ------------------------------------------------------------------------------
    def parse(self, text: str) -> "Element":
        """Parse an element expression: names, ``|``/``∪``, ``&``/``∩``, parentheses.

        ``&`` binds tighter than ``|``.  Errors name the column and the valid hypotheses.

        >>> f = Frame(("Sp", "Pa", "Cy"))
        >>> str(f.parse("(Sp|Pa)&(Sp|Cy)")), str(f.parse("Sp ∪ Pa ∪ Cy"))
        ('Sp|Pa&Cy', 'Sp|Pa|Cy')
        """
        if not isinstance(text, str):
            raise ExpressionError(f"expected an element expression (str); got {type(text).__name__}")
        return Element._make(self, _Parser(self, text).parse())

    def spell(self, mask: int) -> str:
        """The canonical spelling (minimal DNF) of an up-set ``mask``; ``∅`` for the empty one."""
        text = self._cache.get(mask)
        if text is None:
            if mask == 0:
                text = "∅"
            else:
                text = "|".join(
                    "&".join(self._names[h] for h in range(self.n) if r >> h & 1)
                    for r in self.minimal_regions(mask))
            if len(self._cache) < 65536:
                self._cache[mask] = text
        return text

    def sort_key(self, mask: int) -> tuple:
        """The canonical listing order of elements: pure levels first, then mixed ones.

        Elements whose minimal intersections all have the same size come first, by that size,
        then by number of terms and the terms; so for n = 3 the list starts with the paper's
        order Sp, Pa, Cy, Sp|Pa, Sp|Cy, Pa|Cy, Sp|Pa|Cy, Sp&Pa, ... (Table 4).
        """
        if mask == 0:
            return (-1,)
        terms = tuple(_region_key(r) for r in self.minimal_regions(mask))
        sizes = [t[0] for t in terms]
        return (int(min(sizes) != max(sizes)), max(sizes), len(terms), terms)


ElementLike = Union["Element", str]


class Element:
    """An element of the hyper-power set of a frame: an immutable up-set of Venn regions.

    Operators work in the free model: ``|`` union, ``&`` intersection, ``<=`` inclusion.
    ``str()`` is the canonical spelling (SPEC section 1).

    Examples
    --------
    >>> f = Frame(("Sp", "Pa", "Cy"))
    >>> sp, pa, cy = f.atoms
    >>> str(sp & (pa | cy)), str(sp | pa & cy)
    ('Sp&Pa|Sp&Cy', 'Sp|Pa&Cy')
    >>> (sp & pa) <= sp, sp.cardinality, (sp & pa & cy).cardinality
    (True, 4, 1)
    """

    __slots__ = ("_frame", "_mask")

    def __init__(self, frame: Frame, text: str) -> None:
        other = frame.parse(text)
        self._frame = frame
        self._mask = other._mask

    @classmethod
    def _make(cls, frame: Frame, mask: int) -> "Element":
        obj = object.__new__(cls)
        obj._frame = frame
        obj._mask = mask
        return obj

    @property
    def frame(self) -> Frame:
        """The frame this element belongs to."""
        return self._frame

    @property
    def mask(self) -> int:
        """The Venn-region bitmask (bit ``r - 1`` for region ``r``)."""
        return self._mask

    @property
    def is_empty(self) -> bool:
        """Whether this is ∅."""
        return self._mask == 0

    @property
    def cardinality(self) -> int:
        """The DSm cardinality on the free model: the number of Venn regions covered."""
        return self._mask.bit_count()

    def terms(self) -> tuple[tuple[str, ...], ...]:
        """The minimal intersections (the canonical DNF), each as hypothesis names."""
        f = self._frame
        return tuple(
            tuple(f.names[h] for h in range(f.n) if r >> h & 1)
            for r in f.minimal_regions(self._mask))

    def _other(self, other: object) -> int:
        if not isinstance(other, Element):
            raise TypeError(f"expected an Element; got {type(other).__name__}")
        if other._frame != self._frame:
            raise ExpressionError(
                f"elements of different frames: {self._frame} and {other._frame}")
        return other._mask

    def __or__(self, other: "Element") -> "Element":
        return Element._make(self._frame, self._mask | self._other(other))

    def __and__(self, other: "Element") -> "Element":
        return Element._make(self._frame, self._mask & self._other(other))

    def __le__(self, other: "Element") -> bool:
        return self._mask & ~self._other(other) == 0

    def __lt__(self, other: "Element") -> bool:
        return self <= other and self._mask != other._mask

    def __ge__(self, other: "Element") -> bool:
        return other <= self

    def __gt__(self, other: "Element") -> bool:
        return other < self

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Element):
            return NotImplemented
        return self._mask == other._mask and self._frame == other._frame

    def __hash__(self) -> int:
        return hash((self._frame, self._mask))

    def __str__(self) -> str:
        return self._frame.spell(self._mask)

    def __repr__(self) -> str:
        return f"Element({str(self)!r})"


def _bits(mask: int) -> Iterator[int]:
    """The regions (1-based) whose bits are set in ``mask``."""
    while mask:
        low = mask & -mask
        yield low.bit_length()
        mask ^= low


def _region_key(r: int) -> tuple[int, tuple[int, ...]]:
    """Order of intersections: by size, then by the atoms' frame positions."""
    positions = tuple(h for h in range(r.bit_length()) if r >> h & 1)
    return (len(positions), positions)


class _Parser:
    """Recursive descent over ``expr := term ('|' term)*``, ``term := atom ('&' atom)*``.

    Tokenising is one left-to-right pass (linear in the text's length); parentheses nest at
    most :data:`MAX_EXPRESSION_DEPTH` deep, so no text can exhaust Python's stack.
    """

    def __init__(self, frame: Frame, text: str) -> None:
        self.frame = frame
        self.text = text
        self.tokens: list[tuple[str, int]] = []   # (token, 1-based column)
        self.depth = 0
        pos, end = 0, len(text)
        while pos < end:
            m = _TOKEN.match(text, pos)
            if m is None:          # only white space is left
                break
            if m.group(3) is not None:
                self.fail(f"unexpected character {excerpt(m.group(3))}", m.start(3) + 1)
            tok = m.group(1) or m.group(2)
            self.tokens.append((tok, m.start(1) + 1 if m.group(1) else m.start(2) + 1))
            pos = m.end()
        self.i = 0

    def fail(self, what: str, column: int) -> None:
        raise ExpressionError(
            f"{what} at column {column} in element expression {excerpt(self.text)}; expected "
            f"hypotheses of the frame ({', '.join(self.frame.names)}) joined by '|' or '&' "
            "with parentheses")

    def peek(self) -> str | None:
        return self.tokens[self.i][0] if self.i < len(self.tokens) else None

    def column(self) -> int:
        return self.tokens[self.i][1] if self.i < len(self.tokens) else len(self.text) + 1

    def parse(self) -> int:
        if not self.tokens:
            self.fail("empty expression", 1)
        mask = self.expr()
        if self.i < len(self.tokens):
            self.fail(f"unexpected {excerpt(self.peek())}", self.column())
        return mask

    def expr(self) -> int:
        mask = self.term()
        while self.peek() in ("|", "∪"):
            self.i += 1
            mask |= self.term()
        return mask

    def term(self) -> int:
        mask = self.atom()
        while self.peek() in ("&", "∩"):
            self.i += 1
            mask &= self.atom()
        return mask

    def atom(self) -> int:
        tok, col = self.peek(), self.column()
        if tok is None:
            self.fail("expression ends early", col)
        self.i += 1
        if tok == "(":
            self.depth += 1
            if self.depth > MAX_EXPRESSION_DEPTH:
                self.fail(f"parentheses nested more than {MAX_EXPRESSION_DEPTH} deep", col)
            mask = self.expr()
            self.depth -= 1
            if self.peek() != ")":
                self.fail("missing ')'", self.column())
            self.i += 1
            return mask
        if tok == "∅":
            return 0
        index = self.frame._index.get(tok)
        if index is None:
            if tok in "|∪&∩)":
                self.fail(f"unexpected {tok!r}", col)
            self.fail(f"unknown hypothesis {excerpt(tok)}", col)
        return self.frame.atom_mask(index)
