"""The guard language: tokenise, parse to an immutable tree, check names and types, compile.

A guard is a condition over numbers: params, data places and keyed reads such as
``m(Sp&(Pa|Cy))`` (the raw text inside the parentheses is handed to the caller's binder).
The grammar, from loosest to tightest binding::

    guard      := or
    or         := and ("or" and)*
    and        := not ("and" not)*
    not        := "not" not | comparison
    comparison := sum (("<" | "<=" | ">" | ">=" | "==" | "!=") sum)*     chains allowed
    sum        := product (("+" | "-") product)*
    product    := unary (("*" | "/") unary)*
    unary      := ("-" | "+") unary | atom
    atom       := NUMBER | "true" | "false" | NAME | NAME "(" raw ")"
                | ("min" | "max") "(" guard ("," guard)* ")" | "abs" "(" guard ")"
                | "(" guard ")"

Guards are parsed, never ``eval``-ed: the tree holds only the node types below, and it is
compiled to plain Python closures, so a guard cannot reach anything but the values it names.
"""
from __future__ import annotations

import keyword
import math
import operator
import re
from collections import ChainMap
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence, Set
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Union

from petri.errors import BackendError, GuardError
from petri.model import Location

if TYPE_CHECKING:  # pragma: no cover
    from petri.binders import Binder

__all__ = ["Num", "Bool", "Name", "KeyedRead", "Apply", "Compare", "Node", "Guard", "Token", "Op",
           "OPERATORS", "FUNCTIONS", "BACKENDS", "Printer", "RESERVED", "tokenize", "parse_guard",
           "compile_guard", "walk", "default_key", "input_key", "split_keyed_read",
           "argmax_floor", "argmax_chain", "MAX_GUARD_DEPTH", "MAX_GUARD_CHARS", "MAX_CALL_ARGS"]

Locate = Callable[[int], Location]

MAX_GUARD_DEPTH = 50
"""Deepest nesting of a guard's tree (parentheses, operators, calls): deeper is a GuardError."""
MAX_GUARD_CHARS = 20_000
"""Longest guard text accepted."""
MAX_CALL_ARGS = 32
"""Most arguments of one call (``max(a, b, ...)``); nest calls for more."""


# --------------------------------------------------------------------------- the tree


@dataclass(frozen=True)
class Num:
    """A number literal (``0.3``, ``1e-12``)."""

    value: float
    pos: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True)
class Bool:
    """``true`` or ``false``."""

    value: bool
    pos: int = field(default=0, compare=False, repr=False)


@dataclass(frozen=True)
class Name:
    """A param or data-place name."""

    id: str
    pos: int = field(default=0, compare=False, repr=False)

    @property
    def text(self) -> str:
        """The name as written."""
        return self.id


@dataclass(frozen=True)
class KeyedRead:
    """``func(raw_arg)``: a value the caller resolves; ``key`` is its input key."""

    func: str
    raw_arg: str
    key: str
    pos: int = field(default=0, compare=False, repr=False)
    arg_pos: int = field(default=0, compare=False, repr=False)

    @property
    def text(self) -> str:
        """The read as written (outer blanks of the argument dropped)."""
        return f"{self.func}({self.raw_arg})"


@dataclass(frozen=True)
class Apply:
    """An entry of the operator table applied: ``a + b`` is ``Apply("+", (a, b))``, ``-a``
    ``Apply("neg", (a,))``, and so ``not a``, ``a and b and c``; with ``call``, a function
    of :data:`FUNCTIONS` such as ``max(a, b)``."""

    op: str
    args: tuple["Node", ...]
    call: bool = field(default=False, repr=False)
    pos: int = field(default=0, compare=False, repr=False)

    @property
    def entry(self) -> "Op":
        """The table entry applied."""
        return FUNCTIONS[self.op] if self.call else OPERATORS[self.op]


@dataclass(frozen=True)
class Compare:
    """A comparison chain ``a < b <= c`` (``ops`` has one fewer item than ``operands``)."""

    operands: tuple["Node", ...]
    ops: tuple[str, ...]
    pos: int = field(default=0, compare=False, repr=False)


Node = Union[Num, Bool, Name, KeyedRead, Apply, Compare]


def walk(node: Node) -> Iterator[Node]:
    """Yield ``node`` and every node below it, depth first, left to right.

    Examples
    --------
    >>> [type(n).__name__ for n in walk(parse_guard("-x < 1"))]
    ['Compare', 'Apply', 'Name', 'Num']
    """
    return (n for n, _ in _walk_depths(node))


def _walk_depths(node: Node) -> Iterator[tuple[Node, int]]:
    """:func:`walk` with each node's depth (1 for ``node``); iterative, so any depth."""
    stack = [(node, 1)]
    while stack:
        n, depth = stack.pop()
        yield n, depth
        below = n.operands if isinstance(n, Compare) else n.args if isinstance(n, Apply) else ()
        stack.extend((x, depth + 1) for x in reversed(below))


# --------------------------------------------------------------------------- the operator table

BACKENDS = ("python", "numpy", "numba")
"""The backends that print guards: generated Python (:mod:`petri.codegen`), numpy
(:mod:`petri.batch`) and numba (:mod:`petri.jit`); the interpreter calls ``Op.python``."""


@dataclass(frozen=True)
class Op:
    """One guard operator or function: the single declaration of what it means.

    ``python`` is the meaning (the interpreter calls it; an exception it raises ends the run
    with a :class:`~petri.errors.RunError`). ``spell`` is its spelling per backend: a
    template over the argument texts ``{0}``, ``{1}`` (folded left to right for more
    arguments) or ``{*}`` (all), or a function ``(printer, texts) -> text``; a backend
    without one refuses the op (generated Python calls ``python``). ``leaves``: faster
    spellings when every argument is a name or a number (``{t}``: a fresh temporary).

    Examples
    --------
    >>> FUNCTIONS["abs"].arity, FUNCTIONS["abs"].python(-2.0), FUNCTIONS["abs"].spell["numpy"]
    ((1, 1), 2.0, '_np.abs({0})')
    """

    name: str
    arity: tuple[int, int | None]
    python: Callable[..., Any]
    spell: Mapping[str, Any] = field(default_factory=dict)
    args: str = "num"
    result: str = "num"
    leaves: Mapping[str, str] = field(default_factory=dict)


def _infix(op: str, numpy: str | None = None) -> dict[str, str]:
    return {"python": f"({{0}} {op} {{1}})", "numpy": f"({{0}} {numpy or op} {{1}})",
            "numba": f"({{0}} {op} {{1}})"}


def _argmax(eps: float, *xs: float) -> float:
    """``argmax(eps, x0, x1, ...)``: how many leading ``x`` lie below ``max(x0, x1, ...) -
    eps``, as a number; that is the 0-based index of the first ``x`` within ``eps`` of the
    maximum (SPEC section 5's argmax; ``max`` is the guard language's, as Python's builtin).

    >>> _argmax(1e-12, 0.2, 0.5, 0.5), _argmax(0.0, 0.4, 0.4000000000005), _argmax(1e-12, 0.4, 0.4000000000005)
    (1.0, 1.0, 0.0)
    """
    floor = max(xs) - eps
    return float(next((i for i, x in enumerate(xs) if not x < floor), len(xs)))


def _argmax_text(printer: "Printer", texts: list[str]) -> str:
    """:func:`_argmax` for the python and numpy backends from :func:`argmax_floor` and
    :func:`argmax_chain` (generated Python keeps the floor in a temporary); numba calls a
    helper instead (:func:`_argmax_call`)."""
    eps, xs = texts[0], texts[1:]
    floor = first = argmax_floor(printer, eps, xs)
    if printer.backend == "python":
        t = printer.temp()
        first, floor = f"({t} := {floor})", t
    return argmax_chain(printer, xs, first, floor)


def argmax_floor(printer: "Printer", eps: str, xs: Sequence[str]) -> str:
    """``max(x...) - eps`` in ``printer``'s backend: the floor :func:`_argmax` compares with."""
    return printer.apply(OPERATORS["-"], [printer.apply(FUNCTIONS["max"], list(xs), atomic=True),
                                          eps])


def argmax_chain(printer: "Printer", xs: Sequence[str], first: str, floor: str) -> str:
    """:func:`_argmax` given its floor (``first`` is the text of the first use, ``floor``
    of the others): python and numba stop at the first ``x`` not below the floor
    (``0.0 if not x0 < f else 1.0 if not x1 < f else ... n``); numpy, over whole columns,
    counts ``(x0 < f) * (1 + (x1 < f) * (1 + ...))``, the same number."""
    below = [printer.apply(OPERATORS["<"], [x, first if i == 0 else floor])
             for i, x in enumerate(xs)]
    if printer.backend != "numpy":
        acc = f"{float(len(xs))!r}"
        for i in reversed(range(len(xs))):
            acc = f"({float(i)!r} if not {below[i]} else {acc})"
        return acc
    acc = printer.apply(OPERATORS["*"], [below[-1], "1.0"])
    for b in reversed(below[:-1]):
        acc = printer.apply(OPERATORS["*"], [b, printer.apply(OPERATORS["+"], ["1.0", acc])])
    return acc


def _argmax_call(printer: "Printer", texts: list[str]) -> str:
    """numba: a call of the helper ``{p}_argmax<k>(eps, x0, ..., x<k-1>)`` that
    :mod:`petri.jit` emits once per arity (spelled inline, the floor's ``max`` chain would be
    repeated once per argument: an n = 4 cascade then takes numba minutes to compile)."""
    return f"{printer.prefix}_argmax{len(texts) - 1}({', '.join(texts)})"


def _fold(cmp: str) -> dict[str, str]:
    """Builtin max/min semantics, folded: the first wins ties, NaN as the builtin."""
    return {"python": f"({{1}} if {{1}} {cmp} ({{t}} := {{0}}) else {{t}})"}


OPERATORS: Mapping[str, Op] = {
    "+": Op("+", (2, 2), operator.add, _infix("+")),
    "-": Op("-", (2, 2), operator.sub, _infix("-")),
    "*": Op("*", (2, 2), operator.mul, _infix("*")),
    "/": Op("/", (2, 2), operator.truediv, {"python": "({0} / {1})",
                                            "numpy": "_div({0}, {1}, bad)",
                                            "numba": "{p}_div({0}, {1}, bad)"}),
    "neg": Op("neg", (1, 1), operator.neg, {b: "(-{0})" for b in BACKENDS}),
    "pos": Op("pos", (1, 1), operator.pos, {b: "{0}" for b in BACKENDS}),
    **{c: Op(c, (2, 2), f, _infix(c), result="bool") for c, f in (
        ("<", operator.lt), ("<=", operator.le), (">", operator.gt), (">=", operator.ge),
        ("==", operator.eq), ("!=", operator.ne))},
    "and": Op("and", (1, None), lambda *xs: all(xs), _infix("and", "&"), "bool", "bool"),
    "or": Op("or", (1, None), lambda *xs: any(xs), _infix("or", "|"), "bool", "bool"),
    "not": Op("not", (1, 1), operator.not_, {"python": "(not {0})", "numpy": "_np.logical_not({0})",
                                             "numba": "(not {0})"}, "bool", "bool"),
}
"""The operators of the guard language (``neg`` and ``pos``: unary minus and plus), each
declared once."""

FUNCTIONS: dict[str, Op] = {
    "min": Op("min", (1, None), min, {"python": "min({*})",
                                      "numpy": "_np.where({1} < {0}, {1}, {0})",
                                      "numba": "{p}_mn({0}, {1})"}, leaves=_fold("<")),
    "max": Op("max", (1, None), max, {"python": "max({*})",
                                      "numpy": "_np.where({1} > {0}, {1}, {0})",
                                      "numba": "{p}_mx({0}, {1})"}, leaves=_fold(">")),
    "abs": Op("abs", (1, 1), abs, {"python": "abs({0})", "numpy": "_np.abs({0})",
                                   "numba": "abs({0})"}),
    "argmax": Op("argmax", (2, None), _argmax, {"python": _argmax_text, "numpy": _argmax_text,
                                                 "numba": _argmax_call}),
}
"""The guard functions by name. Adding one is one entry here (docs/internals.md)."""
_KEYWORDS = frozenset({"and", "or", "not", "true", "false"})

RESERVED: Set[str] = ChainMap(FUNCTIONS, dict.fromkeys(_KEYWORDS)).keys()
"""Words that cannot name a param or a data place: the keywords and the functions (a live
view: a function added to :data:`FUNCTIONS` is reserved)."""


# --------------------------------------------------------------------------- tokens


@dataclass(frozen=True)
class Token:
    """One token: ``kind`` is NUM, NAME, WORD (keyword), CALL, KEYED, OP or END."""

    kind: str
    text: str
    pos: int
    arg: str = ""
    arg_pos: int = 0


_TOKEN = re.compile(r"(?P<BLANK>[ \t\r\n]+)|(?P<NUM>(?:[0-9]+\.?[0-9]*|\.[0-9]+)"
                    r"(?:[eE][+-]?[0-9]+)?)|(?P<NAME>[A-Za-z_][A-Za-z0-9_]*)"
                    r"|(?P<OP><=|>=|==|!=|[-+*/<>(),])")
_GAP = re.compile(r"[ \t]*")
_BAD = {
    "=>": "'=>' is not an operator; did you mean '>='?",
    "=<": "'=<' is not an operator; did you mean '<='?",
    "**": "the power operator '**' is not part of the guard language; use '*'",
    "//": "'//' is not part of the guard language; use '/'",
    "&&": "'&&' is not part of the guard language; use 'and'",
    "||": "'||' is not part of the guard language; use 'or'",
    "=": "'=' is not a comparison; use '=='",
    "!": "'!' is not part of the guard language; use 'not' or '!='",
    "'": "strings are not allowed in guards",
    '"': "strings are not allowed in guards",
    "[": "lists and subscripts are not allowed in guards",
    "]": "lists and subscripts are not allowed in guards",
    "{": "braces are not allowed in guards",
    "}": "braces are not allowed in guards",
    ".": "attribute access is not allowed in guards",
    ":": "':' is not part of the guard language (no lambdas, slices or dicts)",
    "%": "'%' is not part of the guard language",
    "&": "'&' is only allowed inside a keyed read such as m(A&B); use 'and'",
    "|": "'|' is only allowed inside a keyed read such as m(A|B); use 'or'",
}
"""What to say about a pair or a character that is not in the language."""


@dataclass(frozen=True)
class _Ctx:
    """How to turn an offset of the guard text into a location, for error messages."""

    locate: Locate | None

    def error(self, message: str, pos: int) -> GuardError:
        if self.locate is not None:
            return GuardError.at(message, self.locate(pos))
        return GuardError(message, file="<guard>", line=1, column=pos + 1)


def tokenize(text: str, *, locate: Locate | None = None) -> list[Token]:
    """Split a guard into tokens, each with its offset; raise GuardError on anything else.

    A name directly followed by ``(`` that is not a function or a keyword is a keyed read:
    the balanced raw text up to the matching ``)`` is its argument.

    Examples
    --------
    >>> [t.kind for t in tokenize("m(Sp&(Pa|Cy)) >= 0.5")]
    ['KEYED', 'OP', 'NUM', 'END']
    >>> tokenize("m(Sp&(Pa|Cy))")[0].arg
    'Sp&(Pa|Cy)'
    """
    ctx = _Ctx(locate)
    out: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        m = _TOKEN.match(text, i)
        bad = _BAD.get(text[i:i + 2]) or (_BAD.get(text[i]) if m is None else None)
        if bad or m is None:
            raise ctx.error(bad or f"unexpected character {text[i]!r}: expected a number, a "
                            "name, an operator (+ - * / < <= > >= == !=) or parentheses", i)
        kind, word, j = m.lastgroup, m.group(), m.end()
        if kind == "NUM" and j < n and (text[j].isalnum() or text[j] in "_."):
            raise ctx.error(f"malformed number {text[i:j + 1]!r}: expected digits, '.', 'e'", i)
        if kind == "NUM" and not math.isfinite(float(word)):
            raise ctx.error(f"number {word!r} is too large: expected a finite number", i)
        if kind == "NAME":
            if keyword.iskeyword(word) and word not in _KEYWORDS:  # True, None, lambda, ...
                raise ctx.error(
                    f"{word!r} is not part of the guard language; expected names, numbers, "
                    f"'and', 'or', 'not', 'true', 'false', {', '.join(FUNCTIONS)}", i)
            k = _GAP.match(text, j).end()  # type: ignore[union-attr]
            if word in _KEYWORDS:
                kind = "WORD"
            elif word in FUNCTIONS:
                kind = "CALL"
            elif k < n and text[k] == "(":
                close = _matching_paren(text, k)
                if close < 0:
                    raise ctx.error(f"unclosed '(' of the keyed read {word}(...): expected ')'", k)
                raw = text[k + 1 : close]
                if not raw.strip():
                    raise ctx.error(f"empty keyed read {word}(): expected an argument", k)
                arg_pos = k + 1 + len(raw) - len(raw.lstrip())
                out.append(Token("KEYED", word, i, raw.strip(), arg_pos))
                i = close + 1
                continue
        if kind != "BLANK":
            out.append(Token(kind, word, i))
        i = j
    out.append(Token("END", "", n))
    return out


def _matching_paren(text: str, start: int) -> int:
    depth = 0
    for j in range(start, len(text)):
        depth += (text[j] == "(") - (text[j] == ")")
        if depth == 0:
            return j
    return -1


# --------------------------------------------------------------------------- parser

_GRAMMAR = ((("or",), "chain"), (("and",), "chain"), (("not",), "prefix"),
            (("<", "<=", ">", ">=", "==", "!="), "compare"), (("+", "-"), "left"),
            (("*", "/"), "left"), (("-", "+"), "prefix"))
"""The grammar of the module docstring, loosest level first: an n-ary ``and``/``or``, a
prefix operator (``not``, signs), a comparison chain, a left-associative binary operator."""
_PREFIX = {"not": "not", "-": "neg", "+": "pos"}


def _describe(tok: Token) -> str:
    return "the end of the guard" if tok.kind == "END" else repr(tok.text)


class _Parser:
    """Recursive descent over :data:`_GRAMMAR`, then the atoms."""

    def __init__(self, ctx: _Ctx, tokens: list[Token]) -> None:
        self.ctx = ctx
        self.toks = tokens
        self.i = 0
        self.level = 0

    @property
    def tok(self) -> Token:
        return self.toks[self.i]

    def next(self) -> Token:
        t = self.toks[self.i]
        self.i += 1
        return t

    def at(self, *texts: str) -> bool:
        """Whether the next token is one of the operators or keywords ``texts``."""
        return self.tok.kind in ("OP", "WORD") and self.tok.text in texts

    def expect(self, op: str, what: str) -> Token:
        if not self.at(op):
            raise self.ctx.error(f"expected {op!r} {what} but found {_describe(self.tok)}",
                                 self.tok.pos)
        return self.next()

    def parse(self) -> Node:
        if self.tok.kind == "END":
            raise self.ctx.error("empty guard: expected a condition such as 'x > 0.5'", 0)
        node = self.expr()
        if self.tok.kind != "END":
            raise self.ctx.error(
                f"unexpected {_describe(self.tok)} after a complete expression: "
                "expected an operator, 'and', 'or' or the end of the guard", self.tok.pos)
        return node

    def nested(self, pos: int, build: Callable[[], Node]) -> Node:
        """``build()`` one level deeper; refuse past MAX_GUARD_DEPTH."""
        self.level += 1
        if self.level > MAX_GUARD_DEPTH:
            raise self.ctx.error(
                f"guard nested too deeply: expected at most {MAX_GUARD_DEPTH} levels of "
                "parentheses, 'not', signs and calls", pos)
        node = build()
        self.level -= 1
        return node

    def expr(self, i: int = 0) -> Node:
        """An expression of grammar level ``i`` (0: a whole guard)."""
        if i == len(_GRAMMAR):
            return self.atom()
        texts, kind = _GRAMMAR[i]
        first = self.tok
        if kind == "prefix":
            if not self.at(*texts):
                return self.expr(i + 1)
            self.next()
            return self.nested(first.pos, lambda: Apply(_PREFIX[first.text], (self.expr(i),),
                                                        pos=first.pos))
        items, ops = [self.expr(i + 1)], []
        while self.at(*texts):  # iterative: a chain of any length
            ops.append(self.next())
            items.append(self.expr(i + 1))
        if not ops:
            return items[0]
        if kind == "compare":
            return Compare(tuple(items), tuple(op.text for op in ops), first.pos)
        if kind == "chain":
            return Apply(ops[0].text, tuple(items), pos=first.pos)
        node = items[0]
        for op, right in zip(ops, items[1:]):
            node = Apply(op.text, (node, right), pos=op.pos)
        return node

    def atom(self) -> Node:
        tok = self.tok
        if tok.kind in ("NUM", "NAME", "KEYED") or tok.text in ("true", "false"):
            self.next()
        if tok.kind == "NUM":
            return Num(float(tok.text), tok.pos)
        if tok.kind == "WORD" and tok.text in ("true", "false"):
            return Bool(tok.text == "true", tok.pos)
        if tok.kind == "NAME":
            return Name(tok.text, tok.pos)
        if tok.kind == "KEYED":
            return KeyedRead(tok.text, tok.arg, default_key(tok.text, tok.arg), tok.pos,
                             tok.arg_pos)
        if tok.kind == "CALL":
            return self.nested(tok.pos, self.call)
        if self.at("("):
            return self.nested(self.next().pos, self.parenthesised)
        raise self.ctx.error(f"expected an operand (a number, a name, a keyed read, a call or "
                             f"'(') but found {_describe(tok)}", tok.pos)

    def parenthesised(self) -> Node:
        node = self.expr()
        self.expect(")", "to close '('")
        return node

    def call(self) -> Node:
        func = self.next()
        self.expect("(", f"after {func.text!r}")
        args = [self.expr()]
        while self.at(","):
            self.next()
            args.append(self.expr())
        self.expect(")", f"to close the call of {func.text!r}")
        least, most = FUNCTIONS[func.text].arity
        if len(args) > MAX_CALL_ARGS and (most is None or most > MAX_CALL_ARGS):
            raise self.ctx.error(
                f"{func.text}() has {len(args)} arguments; expected at most {MAX_CALL_ARGS} "
                f"(nest calls for more: {func.text}({func.text}(a, b, ...), {func.text}(c, ...)))",
                func.pos)
        if len(args) < least or (most is not None and len(args) > most):
            want = f"exactly {least}" if least == most else f"at least {least}"
            raise self.ctx.error(f"{func.text}() takes {want} argument(s), got {len(args)}",
                                 func.pos)
        return Apply(func.text, tuple(args), True, func.pos)


def parse_guard(text: str, *, locate: Locate | None = None) -> Node:
    """Parse guard text into its tree (no name check); raise GuardError on bad syntax.

    Examples
    --------
    >>> parse_guard("x >= t_B - eps")
    Compare(operands=(Name(id='x'), Apply(op='-', args=(Name(id='t_B'), Name(id='eps')))), ops=('>=',))
    """
    ctx = _Ctx(locate)
    if len(text) > MAX_GUARD_CHARS:
        raise ctx.error(f"guard too long: {len(text)} characters, expected at most "
                        f"{MAX_GUARD_CHARS}", 0)
    try:
        tree = _Parser(ctx, tokenize(text, locate=locate)).parse()
    except RecursionError:  # a caller already deep in its stack: still one clear error
        raise ctx.error(f"guard nested too deeply: expected at most {MAX_GUARD_DEPTH} levels",
                        0) from None
    for node, depth in _walk_depths(tree):  # long ``a + b + ...`` chains nest to the left
        if depth > MAX_GUARD_DEPTH:
            raise ctx.error(f"guard nested too deeply: expected at most {MAX_GUARD_DEPTH} levels "
                            "(split long sums or products with min/max or parentheses)",
                            getattr(node, "pos", 0))
    return tree


# --------------------------------------------------------------------------- checking


def default_key(func: str, arg: str) -> str:
    """The input key of a keyed read when no binder resolves it: blanks removed.

    >>> default_key("m", " Sp | Pa ")
    'm(Sp|Pa)'
    """
    return f"{func}({''.join(arg.split())})"


def input_key(binder: "Binder | None", func: str, arg: str) -> str:
    """The input key of the keyed read ``func(arg)``: the binder's spelling when it knows
    ``func`` (its ``ValueError`` passes through), else :func:`default_key`."""
    if binder is not None and func in binder.functions:
        return binder.key(func, arg)
    return default_key(func, arg)


def split_keyed_read(text: str) -> tuple[str, str] | None:
    """Split ``"m(Sp&Pa)"`` into ``("m", "Sp&Pa")``; ``None`` when it is not one keyed read.

    >>> split_keyed_read("m( Sp&(Pa|Cy) )")
    ('m', 'Sp&(Pa|Cy)')
    >>> split_keyed_read("m(a) + 1") is None
    True
    """
    try:
        toks = tokenize(text)
    except GuardError:
        return None
    return (toks[0].text, toks[0].arg) if len(toks) == 2 and toks[0].kind == "KEYED" else None


def _check(ctx: _Ctx, node: Node, names: Collection[str], functions: Collection[str],
           binder: "Binder | None") -> tuple[Node, str]:
    """Check names and types; return the node (keyed reads re-keyed) and 'num' or 'bool'."""

    def need(child: Node, want: str, what: str) -> Node:
        new, got = _check(ctx, child, names, functions, binder)
        if got != want:
            kind = "a number" if want == "num" else "a condition (a comparison, 'and', 'or', 'not')"
            raise ctx.error(f"{what} needs {kind}", getattr(child, "pos", 0))
        return new

    match node:
        case Num():
            return node, "num"
        case Bool():
            return node, "bool"
        case Name(id=name, pos=pos):
            if name not in names:
                valid = ", ".join(sorted(names)) or "none declared"
                raise ctx.error(f"unknown name {name!r} in guard: expected a param or data "
                                f"place ({valid})", pos)
            return node, "num"
        case KeyedRead(func=func, raw_arg=arg, pos=pos, arg_pos=arg_pos):
            known = set(functions) | (set(binder.functions) if binder is not None else set())
            if func not in known:
                valid = ", ".join(sorted(known | set(FUNCTIONS)))
                raise ctx.error(f"unknown function {func!r} in guard: expected one of {valid}", pos)
            try:
                key = input_key(binder, func, arg)
            except ValueError as exc:
                raise ctx.error(f"invalid keyed read {func}({arg}): {exc}", arg_pos) from None
            return KeyedRead(func, arg, key, pos, arg_pos), "num"
        case Compare(operands=xs, ops=ops, pos=pos):
            return Compare(tuple(need(x, "num", "a comparison") for x in xs), ops, pos), "bool"
        case Apply(op=name, args=xs, call=call, pos=pos):
            op = node.entry
            what = f"{name}()" if call else {"neg": "unary '-'", "pos": "unary '+'"}.get(
                name, repr(name))
            return Apply(name, tuple(need(x, op.args, what) for x in xs), call, pos), op.result
    raise TypeError(f"not a guard node: {node!r}")  # pragma: no cover


# --------------------------------------------------------------------------- compiling


def _pairs(chain: Compare) -> Apply:
    """What a chain ``a < b <= c`` means: ``a < b and b <= c`` (operands are pure)."""
    xs = chain.operands
    return Apply("and", tuple(Apply(op, (a, b), pos=chain.pos)
                              for op, a, b in zip(chain.ops, xs, xs[1:])), pos=chain.pos)


Env = Mapping[str, float]
Fn = Callable[[Env], float]


def _closure(node: Node, lookup: Callable[[Node], str]) -> Fn:
    """The interpreter: a checked tree as nested closures calling each op's ``python``
    (``and``/``or`` short-circuit); ``lookup`` gives a leaf's env key."""
    match node:
        case Num(value=v) | Bool(value=v):
            return lambda env, v=v: v
        case Name() | KeyedRead():
            k = lookup(node)
            return lambda env, k=k: env[k]
        case Compare():
            return _closure(_pairs(node), lookup)
        case Apply(op="and", call=False, args=xs):
            fs = tuple(_closure(x, lookup) for x in xs)
            return lambda env: all(f(env) for f in fs)
        case Apply(op="or", call=False, args=xs):
            fs = tuple(_closure(x, lookup) for x in xs)
            return lambda env: any(f(env) for f in fs)
    op = node.entry  # type: ignore[union-attr]
    fs = tuple(_closure(x, lookup) for x in node.args)  # type: ignore[union-attr]
    fn = op.python
    if len(fs) == 1 and op.arity[1] is None:  # a variadic op of one argument is that argument
        return fs[0]
    if len(fs) == 1:
        f = fs[0]
        return lambda env: fn(f(env))
    if len(fs) == 2:
        fa, fb = fs
        return lambda env: fn(fa(env), fb(env))
    return lambda env: fn(*[f(env) for f in fs])


class Printer:
    """Prints checked guard trees as source for one backend, from the table alone.

    A backend printer (generated Python in :mod:`petri.codegen`, numpy in :mod:`petri.batch`,
    numba in :mod:`petri.jit`) sets :attr:`backend` and may override :meth:`number`,
    :meth:`value`, :meth:`wrap` (numpy computes each sub-expression once) or :meth:`unknown`.
    Leaves are looked up in :attr:`table` (operand text -> ``("v", i)``: input ``i``, or
    ``("p", j)``: param ``j``, baked in from ``params`` if given). An op without a spelling
    for the backend is refused with :class:`~petri.errors.BackendError`, never guessed
    (SymPy's printers do the same).

    Examples
    --------
    >>> p = Printer()
    >>> p.table = {"a": ("v", 0), "b": ("v", 1), "c": ("p", 0)}
    >>> p.expr(parse_guard("max(a, b) > -c and not a / b == 1"))
    '(((v1 if v1 > (t0 := v0) else t0) > (-p0)) and (not ((v0 / v1) == 1.0)))'
    """

    backend = "python"

    def __init__(self, prefix: str = "", params: Sequence[float] | None = None) -> None:
        self.prefix = prefix
        self.params = params
        self.temps = 0
        self.consts: list[float] = []
        self.table: Mapping[str, tuple[str, int]] = {}

    def number(self, value: float) -> str:
        """A number literal; a non-finite one is the constant ``k0, k1, ...`` of :attr:`consts`."""
        value = float(value)
        if math.isfinite(value):
            return repr(value)
        self.consts.append(value)
        return f"k{len(self.consts) - 1}"

    def value(self, i: int) -> str:
        """Input value ``i``."""
        return f"v{int(i)}"

    def leaf(self, node: Name | KeyedRead) -> str:
        """A name or keyed read, from :attr:`table`."""
        kind, i = self.table[node.text]
        if kind == "v":
            return self.value(i)
        return self.number(self.params[i]) if self.params is not None else f"p{int(i)}"

    def guard(self, t: Any) -> str:
        """The guard of transition table ``t`` (its ``guard`` tree over its ``leaf`` table)."""
        self.table = t.leaf
        return "True" if t.guard is None else self.expr(t.guard)

    def temp(self) -> str:
        self.temps += 1
        return f"t{self.temps - 1}"

    def wrap(self, text: str) -> str:
        """Hook: what to write for a computed sub-expression (default: itself)."""
        return text

    def unknown(self, op: Op, texts: list[str]) -> str:
        """Hook: an op without a spelling for this backend; the default refuses."""
        raise BackendError(f"the {self.backend} backend cannot express {op.name!r} "
                           f"(not in its column of the operator table)")

    def expr(self, node: Node) -> str:
        match node:
            case Num(value=v):
                return self.number(v)
            case Bool(value=v):
                return "True" if v else "False"
            case Name() | KeyedRead():
                return self.leaf(node)
            case Compare(operands=xs, ops=ops) if self.backend == "python" and len(ops) > 1:
                texts = [self.expr(x) for x in xs]  # Python's own chain: each operand once
                pairs = " ".join(x for pair in zip(texts, ops) for x in pair)
                return f"({pairs} {texts[-1]})"
            case Compare():
                return self.expr(_pairs(node))
        op, args = node.entry, node.args  # type: ignore[union-attr]
        atomic = all(isinstance(x, (Name, KeyedRead, Num)) for x in args)
        return self.apply(op, [self.expr(x) for x in args], atomic)

    def apply(self, op: Op, texts: list[str], atomic: bool = False) -> str:
        """``op`` applied to argument texts, as its template for this backend says."""
        if len(texts) == 1 and op.arity[1] is None:  # a variadic op of one argument
            return texts[0]
        tpl = (atomic and op.leaves.get(self.backend)) or op.spell.get(self.backend)
        if tpl is None:
            return self.unknown(op, texts)
        if callable(tpl):  # a spelling built from other entries, for any number of arguments
            return self.wrap(tpl(self, list(texts)))
        if "{*}" in tpl:
            return self.wrap(tpl.replace("{*}", ", ".join(texts)))
        fill = lambda *xs: tpl.format(  # noqa: E731
            *xs, t=self.temp() if "{t}" in tpl else "", p=self.prefix)
        if "{1}" not in tpl or len(texts) == 2:
            return self.wrap(fill(*texts))
        acc = texts[0]
        for x in texts[1:]:
            acc = self.wrap(fill(acc, x))
        return acc


@dataclass(frozen=True)
class Guard:
    """A checked guard: its text as written, its tree, and where it was written.

    Examples
    --------
    >>> g = compile_guard("m(Sp | Cy) + x > max(t, 0.1)", names={"x", "t"}, functions={"m"})
    >>> g.operands()
    ('m(Sp | Cy)', 'x', 't')
    >>> g.evaluate({"m(Sp|Cy)": 0.2, "x": 0.3, "t": 0.4})
    True
    """

    text: str
    tree: Node
    loc: Location | None = field(default=None, compare=False, repr=False)

    @cached_property
    def _leaves(self) -> tuple[Name | KeyedRead, ...]:
        return tuple(n for n in walk(self.tree) if isinstance(n, (Name, KeyedRead)))

    def operands(self) -> tuple[str, ...]:
        """The names and keyed reads the guard reads, as written, in first-use order."""
        return tuple(dict.fromkeys(n.text for n in self._leaves))

    def names(self) -> tuple[str, ...]:
        """The param and data-place names the guard reads."""
        return tuple(dict.fromkeys(n.id for n in self._leaves if isinstance(n, Name)))

    def keyed_reads(self) -> tuple[KeyedRead, ...]:
        """The keyed reads of the guard, first use of each written text."""
        seen: dict[str, KeyedRead] = {}
        for n in self._leaves:
            if isinstance(n, KeyedRead):
                seen.setdefault(n.text, n)
        return tuple(seen.values())

    def compile(self, lookup: Mapping[str, str] | None = None) -> Callable[[Env], bool]:
        """A closure ``f(env) -> bool``.

        ``lookup`` maps each operand text (see :meth:`operands`) to its key in ``env``;
        without it a name is its own key and a keyed read uses its input key.
        """
        if lookup is None:
            return _closure(self.tree, lambda n: n.key if isinstance(n, KeyedRead) else n.text)
        table = dict(lookup)
        return _closure(self.tree, lambda n: table[n.text])

    @cached_property
    def _default_fn(self) -> Callable[[Env], bool]:
        return self.compile()

    def evaluate(self, env: Env) -> bool:
        """Evaluate with names and input keys looked up in ``env`` directly."""
        return bool(self._default_fn(env))


def compile_guard(text: str, *, names: Collection[str] = (), functions: Collection[str] = (),
                  binder: "Binder | None" = None, locate: Locate | None = None,
                  loc: Location | None = None) -> Guard:
    """Parse and check a guard; return a :class:`Guard`.

    ``names``: the params and data places it may read; ``functions``: the keyed-read
    functions it may use besides those of ``binder``, which resolves its keyed reads to input
    keys (its ``ValueError`` becomes a GuardError at the argument); ``locate`` turns an offset
    of ``text`` into a file location for messages; ``loc`` is kept on the Guard.

    Examples
    --------
    >>> compile_guard("b > t_B and not false", names={"b", "t_B"}).evaluate({"b": 0.5, "t_B": 0.3})
    True
    >>> compile_guard("y > 1", names={"x"})
    Traceback (most recent call last):
    ...
    petri.errors.GuardError: <guard>:1:1: unknown name 'y' in guard: expected a param or data place (x)
    """
    ctx = _Ctx(locate)
    checked, kind = _check(ctx, parse_guard(text, locate=locate), frozenset(names),
                           frozenset(functions), binder)
    if kind != "bool":
        raise ctx.error("a guard must be a condition (a comparison, 'and', 'or', 'not', true, "
                        "false), not a number", 0)
    return Guard(text, checked, loc)
