"""Parser for Spot-style LTLf syntax.

Grammar (loosest binding first)::

    formula  := implies ('<->' formula)?            right-associative
    implies  := or ('->' implies)?                  right-associative
    or       := and ('|' and)*                      n-ary
    and      := temporal ('&' temporal)*            n-ary
    temporal := unary (('U'|'R'|'W'|'M') temporal)? right-associative
    unary    := ('!'|'F'|'G'|'X'|'X[!]'|'N'|'WX') unary | atom
    atom     := '(' formula ')' | 'true' | 'false' | '1' | '0' | name

Aliases: ``&&`` and ``/\\`` for ``&``; ``||`` and ``\\/`` for ``|``; ``~``
for ``!``; ``=>`` for ``->``; ``<=>`` for ``<->``; ``[]`` for ``G``; ``<>``
for ``F``; ``V`` for ``R``.  Names are lowercase identifiers (``g1``,
``blue_room``) or double-quoted strings (``"blue room"``).  As in Spot, a word
made of unary operator letters glued to a name is split: ``GFa`` is
``G F a``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .formula import (
    FALSE,
    TRUE,
    And,
    Ap,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Next,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakNext,
    WeakUntil,
)

__all__ = ["LtlSyntaxError", "parse"]


class LtlSyntaxError(ValueError):
    """A formula could not be parsed.

    Attributes
    ----------
    text : str
        The formula text.
    column : int
        1-based column of the offending character.
    reason : str
        The message without the caret picture.
    """

    def __init__(self, reason: str, text: str, column: int) -> None:
        self.reason = reason
        self.text = text
        self.column = column
        line = text.replace("\n", " ").replace("\t", " ")
        super().__init__(f"{reason} at column {column}\n  {line}\n  {' ' * (column - 1)}^")


@dataclass(frozen=True)
class _Tok:
    kind: str  # see _SYMBOLS values, plus 'name', 'const', 'end'
    text: str
    pos: int  # 0-based offset
    value: object = None


# Longest match first.
_SYMBOLS: list[tuple[str, str]] = [
    ("<-->", "equiv"),
    ("<->", "equiv"),
    ("<=>", "equiv"),
    ("-->", "implies"),
    ("->", "implies"),
    ("=>", "implies"),
    ("&&", "and"),
    ("/\\", "and"),
    ("&", "and"),
    ("||", "or"),
    ("\\/", "or"),
    ("|", "or"),
    ("!", "not"),
    ("~", "not"),
    ("[]", "G"),
    ("<>", "F"),
    ("(", "lparen"),
    (")", "rparen"),
]

_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_UNARY_WORDS = {"F": "F", "G": "G", "X": "X", "N": "N", "WX": "N"}
_BINARY_WORDS = {"U": "U", "R": "R", "V": "R", "W": "W", "M": "M"}
_SPLIT = re.compile(r"([FGXN]+)([a-z_][A-Za-z0-9_]*)?\Z")
_DIGITS = re.compile(r"[0-9]+")
_STRONG_BRACKET = re.compile(r"\s*\[\s*!\s*\]")

_EXPECT_FORMULA = "a formula (a proposition, true, false, '(' or a unary operator)"


def _describe(tok: _Tok) -> str:
    if tok.kind == "end":
        return "end of input"
    return repr(tok.text)


class _Lexer:
    """Turns formula text into tokens (see :func:`_tokenize`)."""

    def __init__(self, text: str, weak_x: bool) -> None:
        self.text = text
        self.weak_x = weak_x
        self.toks: list[_Tok] = []

    def err(self, reason: str, pos: int) -> LtlSyntaxError:
        return LtlSyntaxError(reason, self.text, pos + 1)

    def run(self) -> list[_Tok]:
        text = self.text
        n = len(text)
        i = 0
        while i < n:
            c = text[i]
            if c.isspace():
                i += 1
            elif c == '"':
                i = self._quoted(i)
            elif c.isdigit():
                i = self._number(i)
            elif c.isalpha() or c == "_":
                i = self._word(i)
            else:
                for sym, kind in _SYMBOLS:
                    if text.startswith(sym, i):
                        self.toks.append(_Tok(kind, sym, i))
                        i += len(sym)
                        break
                else:
                    if c == "[":
                        raise self.err("unexpected '[': write '[]' for G (always)", i)
                    raise self.err(f"unexpected character {c!r}", i)
        self.toks.append(_Tok("end", "", n))
        return self.toks

    def _number(self, i: int) -> int:
        text = self.text
        m = _DIGITS.match(text, i)
        assert m is not None
        word, end = m.group(), m.end()
        if end < len(text) and (text[end].isalpha() or text[end] == "_"):
            w = _WORD.match(text, end)
            assert w is not None
            raise self.err(
                f'proposition names cannot start with a digit; quote the name, e.g. "{text[i : w.end()]}"',
                i,
            )
        if word == "1":
            self.toks.append(_Tok("const", word, i, TRUE))
        elif word == "0":
            self.toks.append(_Tok("const", word, i, FALSE))
        else:
            raise self.err(f"unexpected number {word!r}: only 1 (true) and 0 (false) are allowed", i)
        return end

    def _quoted(self, start: int) -> int:
        text = self.text
        i = start + 1
        out: list[str] = []
        while i < len(text):
            c = text[i]
            if c == "\\" and i + 1 < len(text):
                out.append(text[i + 1])
                i += 2
                continue
            if c == '"':
                name = "".join(out)
                if not name:
                    raise self.err("empty quoted proposition name", start)
                self.toks.append(_Tok("name", text[start : i + 1], start, name))
                return i + 1
            out.append(c)
            i += 1
        raise self.err("unterminated quoted name: expected a closing '\"'", start)

    def _word(self, pos: int) -> int:
        m = _WORD.match(self.text, pos)
        assert m is not None
        word, end = m.group(), m.end()
        toks = self.toks
        if word in ("true", "false"):
            toks.append(_Tok("const", word, pos, TRUE if word == "true" else FALSE))
        elif word == "X" and _STRONG_BRACKET.match(self.text, end):
            br = _STRONG_BRACKET.match(self.text, end)
            assert br is not None
            toks.append(_Tok("X!", "X[!]", pos))
            end = br.end()
        elif word == "X" and self.text.startswith("[", end) and not self.text.startswith("[]", end):
            raise self.err(
                "expected 'X[!]' (strong next); bounded forms such as X[2] are not supported",
                pos,
            )
        elif word in _UNARY_WORDS:
            kind = _UNARY_WORDS[word]
            if kind == "X" and self.weak_x:
                kind = "N"
            toks.append(_Tok(kind, word, pos))
        elif word in _BINARY_WORDS:
            toks.append(_Tok(_BINARY_WORDS[word], word, pos))
        elif word[0].islower() or word[0] == "_":
            toks.append(_Tok("name", word, pos, word))
        else:
            sm = _SPLIT.match(word)
            if not sm:
                raise self.err(
                    f"proposition names must start with a lowercase letter or '_', got {word!r}; "
                    f'write {word.lower()!r} or quote it as "{word}"',
                    pos,
                )
            for k, ch in enumerate(sm.group(1)):
                kind = "N" if (ch == "X" and self.weak_x) else ch
                toks.append(_Tok(kind, ch, pos + k))
            if sm.group(2):
                npos = pos + len(sm.group(1))
                toks.append(_Tok("name", sm.group(2), npos, sm.group(2)))
        return end


def _tokenize(text: str, weak_x: bool) -> list[_Tok]:
    return _Lexer(text, weak_x).run()


_BINARY_CTOR = {"U": Until, "R": Release, "W": WeakUntil, "M": StrongRelease}
_UNARY_CTOR = {"not": Not, "F": Finally, "G": Globally, "X": Next, "X!": Next, "N": WeakNext}


#: The deepest nesting a formula may have: parentheses plus right-associative chains
#: (``a U b U c ...``, ``a -> b -> ...``, ``a <-> b <-> ...``). Deeper input is refused
#: with an LtlSyntaxError. The parser itself keeps its state on explicit stacks (it does not
#: recurse per level, so it needs no raised recursion limit); the limit keeps the formulas it
#: returns within what the rest of the package walks comfortably.
MAX_NESTING = 2000

# Binding levels of the binary operators, loosest first; <->, -> and U/R/W/M associate to
# the right, | and & are n-ary.
_LEVEL = {"equiv": 0, "implies": 1, "or": 2, "and": 3, "U": 4, "R": 4, "W": 4, "M": 4}
_RIGHT_ASSOC = frozenset({0, 1, 4})  # the levels that nest (count towards MAX_NESTING)


def _combine(operands: list[Formula], ops: list[str]) -> Formula:
    """The formula of a flat sequence ``operands[0] ops[0] operands[1] ...`` (one parenthesis
    group, operators by kind), grouped by the operators' levels, loosest first. Recurses once
    per level present (five at most), never per operator."""
    if not ops:
        return operands[0]
    level = min(_LEVEL[kind] for kind in ops)
    parts: list[Formula] = []
    joins: list[str] = []
    start = 0
    for k, kind in enumerate(ops):
        if _LEVEL[kind] == level:
            parts.append(_combine(operands[start : k + 1], ops[start:k]))
            joins.append(kind)
            start = k + 1
    parts.append(_combine(operands[start:], ops[start:]))
    if level == 2:
        return Or(*parts)
    if level == 3:
        return And(*parts)
    f = parts[-1]
    for part, kind in zip(reversed(parts[:-1]), reversed(joins), strict=True):
        f = (
            Equiv(part, f)
            if kind == "equiv"
            else Implies(part, f)
            if kind == "implies"
            else _BINARY_CTOR[kind](part, f)
        )
    return f


class _Group:
    """One parenthesis group being read: its operands and operators so far, the levels of
    its right-associative operators whose right side is still open, and the ``(`` with the
    unary operators before it (none for the whole formula)."""

    __slots__ = ("open_levels", "operands", "ops", "paren", "prefix")

    def __init__(self, paren: _Tok | None = None, prefix: list[_Tok] | None = None) -> None:
        self.paren = paren
        self.prefix: list[_Tok] = prefix or []
        self.operands: list[Formula] = []
        self.ops: list[str] = []
        self.open_levels: list[int] = []


class _Parser:
    """Operator-precedence parser over explicit stacks (one :class:`_Group` per open
    parenthesis); errors are detected at the same tokens, with the same messages, as a
    recursive-descent parser of the grammar above."""

    def __init__(self, text: str, toks: list[_Tok]) -> None:
        self.text = text
        self.toks = toks
        self.i = 0
        self.depth = 0

    def deeper(self, tok: _Tok) -> None:
        self.depth += 1
        if self.depth > MAX_NESTING:
            raise self.err(
                f"the formula is nested more than {MAX_NESTING} levels deep "
                "(parentheses or chained U/R/W/M/->/<->); split it into smaller parts",
                tok,
            )

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def take(self) -> _Tok:
        t = self.toks[self.i]
        self.i += 1
        return t

    def err(self, reason: str, tok: _Tok) -> LtlSyntaxError:
        return LtlSyntaxError(reason, self.text, tok.pos + 1)

    def need_operand(self, op: _Tok) -> None:
        t = self.peek()
        if t.kind in ("end", "rparen", "and", "or", "implies", "equiv") or t.kind in _BINARY_CTOR:
            raise self.err(f"expected {_EXPECT_FORMULA} after {op.text!r}, got {_describe(t)}", t)

    def parse(self) -> Formula:
        if self.peek().kind == "end":
            raise self.err(f"expected {_EXPECT_FORMULA}, got end of input (empty formula)", self.peek())
        groups = [_Group()]
        while True:
            # an operand: unary operators, then a name, a constant or a parenthesis group
            ops: list[_Tok] = []
            while self.peek().kind in _UNARY_CTOR:
                ops.append(self.take())
            if ops:
                self.need_operand(ops[-1])
            t = self.peek()
            if t.kind == "lparen":
                self.take()
                self.need_operand(t)
                self.deeper(t)
                groups.append(_Group(paren=t, prefix=ops))
                continue
            if t.kind == "const":
                self.take()
                f: Formula = t.value  # type: ignore[assignment]
            elif t.kind == "name":
                self.take()
                f = Ap(t.value)  # type: ignore[arg-type]
            else:
                raise self.err(f"expected {_EXPECT_FORMULA}, got {_describe(t)}", t)
            f = _apply(ops, f)
            # after an operand: a binary operator, or the end of one or more groups
            while True:
                g = groups[-1]
                g.operands.append(f)
                t = self.peek()
                if t.kind in _LEVEL:
                    break
                self.depth -= len(g.open_levels)
                if g.paren is None:
                    if t.kind == "end":
                        return _combine(g.operands, g.ops)
                    if t.kind == "rparen":
                        raise self.err("unexpected ')' with no matching '('", t)
                    raise self.err(
                        "expected a binary operator (&, |, ->, <->, U, R, W, M) or end of input, "
                        f"got {_describe(t)}",
                        t,
                    )
                self.depth -= 1
                if t.kind != "rparen":
                    at = g.paren.pos + 1
                    if t.kind == "end":
                        raise self.err(f"expected ')' to close the '(' at column {at}, got end of input", t)
                    raise self.err(
                        f"expected ')' to close the '(' at column {at} or a binary operator, "
                        f"got {_describe(t)}",
                        t,
                    )
                self.take()
                groups.pop()
                f = _apply(g.prefix, _combine(g.operands, g.ops))
            op = self.take()
            level = _LEVEL[op.kind]
            while g.open_levels and g.open_levels[-1] > level:
                g.open_levels.pop()
                self.depth -= 1
            self.need_operand(op)
            if level in _RIGHT_ASSOC:
                self.deeper(op)
                g.open_levels.append(level)
            g.ops.append(op.kind)


def _apply(ops: list[_Tok], f: Formula) -> Formula:
    """Unary operators ``ops`` (as written, outermost first) applied to ``f``."""
    for op in reversed(ops):
        f = _UNARY_CTOR[op.kind](f)
    return f


def parse(text: str, dialect: str = "ltlplan") -> Formula:
    """Parse an LTLf formula written in Spot-style syntax.

    Parameters
    ----------
    text : str
        The formula, e.g. ``"F(g1 & F g2) & G !us"``.
    dialect : {"ltlplan", "spot"}
        How to read a bare ``X``.  ``"ltlplan"`` (default): ``X`` is strong
        next, as in the LTLf literature and ltlf2dfa.  ``"spot"``: ``X`` is
        weak next, as in Spot's ``from_ltlf`` and Lydia.  In both dialects
        ``X[!]`` is strong next and ``N`` / ``WX`` are weak next.

    Returns
    -------
    Formula
        The formula, structured as written (hash-consed).

    Raises
    ------
    LtlSyntaxError
        With the column of the problem and what was expected.
    """
    if isinstance(text, Formula):
        return text
    if not isinstance(text, str):
        raise TypeError(f"parse() expects a string, got {type(text).__name__}")
    if dialect not in ("ltlplan", "spot"):
        raise ValueError(f"dialect must be 'ltlplan' or 'spot', got {dialect!r}")
    toks = _tokenize(text, weak_x=dialect == "spot")
    return _Parser(text, toks).parse()
