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
    deep_recursion,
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
#: with an LtlSyntaxError instead of exhausting Python's stack here or in the recursive
#: algorithms that later walk the formula.
MAX_NESTING = 2000


class _Parser:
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

    def parse(self) -> Formula:
        if self.peek().kind == "end":
            raise self.err(f"expected {_EXPECT_FORMULA}, got end of input (empty formula)", self.peek())
        f = self.formula()
        t = self.peek()
        if t.kind != "end":
            if t.kind == "rparen":
                raise self.err("unexpected ')' with no matching '('", t)
            raise self.err(
                f"expected a binary operator (&, |, ->, <->, U, R, W, M) or end of input, got {_describe(t)}",
                t,
            )
        return f

    def formula(self) -> Formula:
        left = self.implies()
        if self.peek().kind == "equiv":
            op = self.take()
            self.need_operand(op)
            self.deeper(op)
            right = self.formula()
            self.depth -= 1
            return Equiv(left, right)
        return left

    def implies(self) -> Formula:
        left = self.disj()
        if self.peek().kind == "implies":
            op = self.take()
            self.need_operand(op)
            self.deeper(op)
            right = self.implies()
            self.depth -= 1
            return Implies(left, right)
        return left

    def disj(self) -> Formula:
        items = [self.conj()]
        while self.peek().kind == "or":
            op = self.take()
            self.need_operand(op)
            items.append(self.conj())
        return items[0] if len(items) == 1 else Or(*items)

    def conj(self) -> Formula:
        items = [self.temporal()]
        while self.peek().kind == "and":
            op = self.take()
            self.need_operand(op)
            items.append(self.temporal())
        return items[0] if len(items) == 1 else And(*items)

    def temporal(self) -> Formula:
        left = self.unary()
        kind = self.peek().kind
        if kind in _BINARY_CTOR:
            op = self.take()
            self.need_operand(op)
            self.deeper(op)
            right = self.temporal()
            self.depth -= 1
            return _BINARY_CTOR[kind](left, right)
        return left

    def unary(self) -> Formula:
        ops: list[_Tok] = []
        while self.peek().kind in _UNARY_CTOR:
            ops.append(self.take())
        if ops:
            self.need_operand(ops[-1])
        f = self.atom()
        for op in reversed(ops):
            f = _UNARY_CTOR[op.kind](f)
        return f

    def need_operand(self, op: _Tok) -> None:
        t = self.peek()
        if t.kind in ("end", "rparen", "and", "or", "implies", "equiv") or t.kind in _BINARY_CTOR:
            raise self.err(f"expected {_EXPECT_FORMULA} after {op.text!r}, got {_describe(t)}", t)

    def atom(self) -> Formula:
        t = self.peek()
        if t.kind == "lparen":
            self.take()
            self.need_operand(t)
            self.deeper(t)
            f = self.formula()
            self.depth -= 1
            close = self.peek()
            if close.kind != "rparen":
                if close.kind == "end":
                    raise self.err(
                        f"expected ')' to close the '(' at column {t.pos + 1}, got end of input", close
                    )
                raise self.err(
                    f"expected ')' to close the '(' at column {t.pos + 1} or a binary operator, "
                    f"got {_describe(close)}",
                    close,
                )
            self.take()
            return f
        if t.kind == "const":
            self.take()
            return t.value  # type: ignore[return-value]
        if t.kind == "name":
            self.take()
            return Ap(t.value)  # type: ignore[arg-type]
        raise self.err(f"expected {_EXPECT_FORMULA}, got {_describe(t)}", t)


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
    with deep_recursion():
        return _Parser(text, toks).parse()
