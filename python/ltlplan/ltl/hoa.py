"""Hanoi Omega-Automata (HOA v1) input: :func:`from_hoa`.

The writers (:func:`dfa_to_hoa`, :func:`dfa_to_dot`) live in
:mod:`ltlplan.ltl.export` and are re-exported here.

Reading
-------
:func:`from_hoa` reads a deterministic automaton (one initial state, no
alternation) with acceptance ``t``, ``f`` or ``Inf(k)`` (``acc-name: Buchi``)
and implicit or explicit labels, aliases (``@a``) and state labels.  The
finite-word reading is: with state-based marks, a word is accepted iff it
ends in a marked state; with transition-based marks, iff the *last*
transition taken is marked (converted to state-based acceptance by splitting
states).  Automata produced for LTLf by Spot through the ``alive`` encoding
(``ltlfilt --from-ltlf | ltl2tgba -D``) are read as omega-automata and
converted (``alive=...``); ``autfilt --to-finite`` output needs no special
handling.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from .dfa import Dfa
from .export import dfa_to_dot, dfa_to_hoa, letter_text
from .letters import MAX_ALL_SUBSETS_PROPS, letter_key, make_letters

__all__ = ["HoaError", "dfa_to_dot", "dfa_to_hoa", "from_hoa"]


class HoaError(ValueError):
    """Malformed or unsupported HOA input (a :class:`ValueError`)."""


# ---------------------------------------------------------------------------
# HOA reader
# ---------------------------------------------------------------------------
@dataclass
class _Tok:
    kind: str  # header, ident, int, str, alias, punct, body, end, abort, eof
    text: str
    line: int
    col: int
    value: object = None


_TOKEN_RE = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<body>--BODY--)
  | (?P<end>--END--)
  | (?P<abort>--ABORT--)
  | (?P<header>[A-Za-z_][A-Za-z0-9_-]*:)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_-]*)
  | (?P<int>[0-9]+)
  | (?P<alias>@[A-Za-z0-9_-]+)
  | (?P<punct>[\[\]{}()!&|])
    """,
    re.VERBOSE,
)


def _hoa_tokens(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    i = 0
    n = len(text)
    line, line_start = 1, 0

    def where(pos: int) -> tuple[int, int]:
        return line, pos - line_start + 1

    while i < n:
        c = text[i]
        if text.startswith("/*", i):
            depth = 0
            j = i
            while j < n:
                if text.startswith("/*", j):
                    depth += 1
                    j += 2
                elif text.startswith("*/", j):
                    depth -= 1
                    j += 2
                    if depth == 0:
                        break
                else:
                    j += 1
            if depth:
                ln, col = where(i)
                raise HoaError(f"HOA line {ln}, column {col}: unterminated comment '/*'")
            chunk = text[i:j]
            nl = chunk.count("\n")
            if nl:
                line += nl
                line_start = i + chunk.rfind("\n") + 1
            i = j
            continue
        if c == '"':
            ln, col = where(i)  # where the string starts (it may span lines)
            j = i + 1
            out = []
            while j < n and text[j] != '"':
                if text[j] == "\\" and j + 1 < n:
                    out.append(text[j + 1])
                    j += 2
                else:
                    if text[j] == "\n":
                        line += 1
                        line_start = j + 1
                    out.append(text[j])
                    j += 1
            if j >= n:
                raise HoaError(f"HOA line {ln}, column {col}: unterminated string")
            toks.append(_Tok("str", text[i : j + 1], ln, col, "".join(out)))
            i = j + 1
            continue
        m = _TOKEN_RE.match(text, i)
        if not m:
            ln, col = where(i)
            raise HoaError(f"HOA line {ln}, column {col}: unexpected character {c!r}")
        kind = m.lastgroup
        s = m.group()
        if kind == "ws":
            nl = s.count("\n")
            if nl:
                line += nl
                line_start = i + s.rfind("\n") + 1
        else:
            ln, col = where(i)
            value: object = int(s) if kind == "int" else None
            toks.append(_Tok(kind or "", s, ln, col, value))
        i = m.end()
    toks.append(_Tok("eof", "", line, n - line_start + 1))
    return toks


# label expressions: ('t',), ('f',), ('ap', i), ('not', e), ('and', a, b), ('or', a, b)
_Label = tuple[Any, ...]


@dataclass
class _Edge:
    label: _Label | None
    dest: int
    marks: frozenset[int]


@dataclass
class _State:
    label: _Label | None
    name: str
    marks: frozenset[int]
    edges: list[_Edge] = field(default_factory=list)
    line: int = 0


class _HoaParser:
    def __init__(self, text: str) -> None:
        self.toks = _hoa_tokens(text)
        self.i = 0
        self.aliases: dict[str, _Label] = {}
        self.num_ap: int | None = None

    def peek(self) -> _Tok:
        return self.toks[self.i]

    def take(self) -> _Tok:
        t = self.toks[self.i]
        self.i += 1
        return t

    def err(self, msg: str, tok: _Tok | None = None) -> HoaError:
        tok = tok or self.peek()
        return HoaError(f"HOA line {tok.line}, column {tok.col}: {msg}")

    def expect_int(self, what: str) -> int:
        t = self.peek()
        if t.kind != "int":
            raise self.err(f"expected {what} (an integer), got {t.text or 'end of input'!r}")
        self.take()
        return t.value  # type: ignore[return-value]

    # -- labels -------------------------------------------------------------------
    def label_or(self) -> _Label:
        e = self.label_and()
        while self.peek().text == "|":
            self.take()
            e = ("or", e, self.label_and())
        return e

    def label_and(self) -> _Label:
        e = self.label_not()
        while self.peek().text == "&":
            self.take()
            e = ("and", e, self.label_not())
        return e

    def label_not(self) -> _Label:
        if self.peek().text == "!":
            self.take()
            return ("not", self.label_not())
        t = self.peek()
        if t.text == "(":
            self.take()
            e = self.label_or()
            if self.peek().text != ")":
                raise self.err("expected ')' in label")
            self.take()
            return e
        if t.kind == "ident" and t.text in ("t", "f"):
            self.take()
            return (t.text,)
        if t.kind == "int":
            self.take()
            if self.num_ap is None or t.value >= self.num_ap:  # type: ignore[operator]
                declared = 0 if self.num_ap is None else self.num_ap
                raise self.err(
                    f"label uses AP index {t.value}, but the header declares {declared} atomic "
                    f"proposition(s) (AP: {declared} ...)",
                    t,
                )
            return ("ap", t.value)
        if t.kind == "alias":
            self.take()
            if t.text not in self.aliases:
                raise self.err(f"undefined alias {t.text}", t)
            return self.aliases[t.text]
        raise self.err(
            f"expected a label expression (t, f, an AP index, an @alias, '!' or '('), got {t.text!r}"
        )

    def bracket_label(self) -> _Label:
        self.take()  # '['
        e = self.label_or()
        if self.peek().text != "]":
            raise self.err("expected ']' to close the label")
        self.take()
        return e

    def marks(self) -> frozenset[int]:
        if self.peek().text != "{":
            return frozenset()
        self.take()
        out = set()
        while self.peek().kind == "int":
            out.add(self.take().value)
        if self.peek().text != "}":
            raise self.err("expected '}' to close the acceptance marks")
        self.take()
        return frozenset(out)  # type: ignore[arg-type]

    # -- document -----------------------------------------------------------------
    def header_values(self) -> list[_Tok]:
        vals = []
        while self.peek().kind not in ("header", "body", "eof", "end", "abort"):
            vals.append(self.take())
        return vals

    def parse(self) -> dict[str, Any]:
        first = self.peek()
        if first.kind != "header" or first.text != "HOA:":
            raise self.err("missing header: HOA text must start with 'HOA: v1'", first)
        self.take()
        version = self.header_values()
        if not version or not version[0].text.startswith("v1"):
            raise self.err(
                f"unsupported HOA version {version[0].text if version else ''!r}; expected v1", first
            )
        info: dict[str, Any] = {
            "states": None,
            "start": [],
            "ap": None,
            "acceptance": None,
            "letters": None,
            "properties": set(),
            "name": None,
        }
        while self.peek().kind == "header":
            h = self.take()
            name = h.text[:-1]
            if name == "Alias":
                t = self.peek()
                if t.kind != "alias":
                    raise self.err("expected an @name after 'Alias:'")
                self.take()
                self.aliases[t.text] = self.label_or()
                continue
            if name == "AP":
                vals = self.header_values()
                if not vals or vals[0].kind != "int":
                    raise self.err("'AP:' must start with the number of propositions", h)
                count = vals[0].value
                names = [v.value for v in vals[1:] if v.kind == "str"]
                if len(names) != len(vals) - 1 or len(names) != count:
                    raise self.err(f"'AP: {count}' must be followed by exactly {count} quoted names", h)
                if len(set(names)) != len(names):
                    raise self.err("'AP:' lists the same proposition twice", h)
                if info["ap"] is not None:
                    raise self.err("'AP:' given twice", h)
                info["ap"] = names
                self.num_ap = count
                continue
            vals = self.header_values()
            if name == "States":
                if len(vals) != 1 or vals[0].kind != "int":
                    raise self.err("'States:' expects one integer", h)
                info["states"] = vals[0].value
            elif name == "Start":
                if len(vals) != 1 or vals[0].kind != "int":
                    if any(v.text == "&" for v in vals):
                        raise self.err("alternating automata (Start: conjunction) are not supported", h)
                    raise self.err("'Start:' expects one state number", h)
                info["start"].append(vals[0].value)
            elif name == "Acceptance":
                info["acceptance"] = (h, vals)
            elif name == "properties":
                info["properties"].update(v.text for v in vals)
            elif name == "name":
                if vals and vals[0].kind == "str":
                    info["name"] = vals[0].value
            elif name == "ltlplan-letters":
                if not all(v.kind == "int" for v in vals):
                    raise self.err("'ltlplan-letters:' expects bitmask integers", h)
                info["letters"] = [v.value for v in vals]
            # other headers (tool, acc-name, controllable-AP, ...) are ignored
        t = self.peek()
        if t.kind != "body":
            raise self.err(f"expected a header or '--BODY--', got {t.text or 'end of input'!r}")
        self.take()
        if info["ap"] is None:
            info["ap"] = []
            self.num_ap = 0
        states: dict[int, _State] = {}
        while self.peek().kind == "header" and self.peek().text == "State:":
            h = self.take()
            label = self.bracket_label() if self.peek().text == "[" else None
            q = self.expect_int("a state number after 'State:'")
            sname = ""
            if self.peek().kind == "str":
                sname = self.take().value  # type: ignore[assignment]
            marks = self.marks()
            if q in states:
                raise self.err(f"state {q} is defined twice", h)
            st = _State(label, sname, marks, line=h.line)
            states[q] = st
            while self.peek().text == "[" or self.peek().kind == "int":
                elabel = self.bracket_label() if self.peek().text == "[" else None
                dest_tok = self.peek()
                dest = self.expect_int("a destination state")
                if self.peek().text == "&":
                    raise self.err("alternating automata (conjunctive destinations) are not supported")
                emarks = self.marks()
                if elabel is not None and label is not None:
                    raise self.err("an edge has a label although its state has a state label", dest_tok)
                st.edges.append(_Edge(elabel, dest, emarks))
        t = self.peek()
        if t.kind == "abort":
            raise self.err("the automaton was aborted (--ABORT--)")
        if t.kind != "end":
            raise self.err(f"expected 'State:' or '--END--', got {t.text or 'end of input'!r}")
        self.take()
        rest = self.peek()
        if rest.kind != "eof":
            if rest.kind == "header" and rest.text == "HOA:":
                raise self.err("several automata in one text; pass one automaton", rest)
            raise self.err(f"unexpected text after '--END--': {rest.text!r}", rest)
        info["body"] = states
        return info


def _eval(label: _Label, mask: int) -> bool:
    op = label[0]
    if op == "ap":
        return bool(mask >> label[1] & 1)
    if op == "t":
        return True
    if op == "f":
        return False
    if op == "not":
        return not _eval(label[1], mask)
    if op == "and":
        return _eval(label[1], mask) and _eval(label[2], mask)
    return _eval(label[1], mask) or _eval(label[2], mask)


def _acceptance(info: dict[str, Any]) -> tuple[str, int]:
    """('all', -1) / ('none', -1) / ('inf', k)."""
    if info["acceptance"] is None:
        raise HoaError("HOA: missing 'Acceptance:' header")
    h, vals = info["acceptance"]
    if not vals or vals[0].kind != "int":
        raise HoaError(f"HOA line {h.line}: 'Acceptance:' must start with the number of sets")
    count = vals[0].value
    cond = "".join(v.text for v in vals[1:])
    if cond == "t":
        return ("all", -1)
    if cond == "f":
        return ("none", -1)
    text = f"{count} {cond}"
    m = re.fullmatch(r"Inf\((\d+)\)", cond)
    if m and int(m.group(1)) < count:
        return ("inf", int(m.group(1)))
    raise HoaError(
        f"HOA line {h.line}: unsupported acceptance condition 'Acceptance: {text}'; only t, f and "
        "Inf(k) (acc-name: Buchi) can be read as finite-word acceptance"
    )


def from_hoa(
    text: str,
    letters: Iterable[Iterable[str]] | None = None,
    *,
    alive: str | None = "auto",
    minimize: bool = True,
) -> Dfa:
    """Read a deterministic automaton in HOA v1 format as a finite-word DFA.

    Parameters
    ----------
    text : str
        One HOA automaton (``HOA: v1`` ... ``--END--``).
    letters : list of sets of str, optional
        Restrict the alphabet to these letters (projected onto the automaton's
        propositions, empty letter added).  Default: the letters listed in an
        ``ltlplan-letters:`` header (written by :func:`dfa_to_hoa`), else all
        subsets of the propositions (at most 16).
    alive : str or None
        Name of the proposition that encodes "the trace has not ended yet"
        (Spot's ``ltlfilt --from-ltlf`` encoding).  ``"auto"`` (default) uses
        ``"alive"`` when the automaton has an AP of that name.  With it the
        automaton is read over infinite words: a finite word is accepted iff,
        read with ``alive`` true, it reaches a state from which the
        ``!alive`` continuation is accepted (the acceptance condition is then
        the usual omega one).  ``None`` disables this.
    minimize : bool
        Minimise the result (default).

    Returns
    -------
    Dfa

    Raises
    ------
    HoaError
        (a :class:`ValueError`) for malformed or unsupported input: missing
        ``HOA: v1``, undeclared AP index or alias, several or no initial
        states, alternation, nondeterminism, unsupported acceptance, ...
    """
    if not isinstance(text, str):
        raise TypeError(f"from_hoa() expects HOA text, got {type(text).__name__}")
    info = _HoaParser(text).parse()
    aps: list[str] = info["ap"]
    body: dict[int, _State] = info["body"]
    n = info["states"]
    if n is None:
        n = max([*body, *(e.dest for s in body.values() for e in s.edges), -1]) + 1
    for q, st in body.items():
        if q >= n:
            raise HoaError(f"HOA line {st.line}: state {q} is out of range (States: {n})")
        for e in st.edges:
            if e.dest >= n:
                raise HoaError(
                    f"HOA line {st.line}: state {q} has an edge to {e.dest}, out of range (States: {n})"
                )
    starts = info["start"]
    if not starts:
        raise HoaError("HOA: no 'Start:' header; ltlplan needs exactly one initial state")
    if len(starts) > 1:
        raise HoaError(
            f"HOA: {len(starts)} initial states; only deterministic automata (one Start:) are supported"
        )
    start = starts[0]
    if start >= n:
        raise HoaError(f"HOA: Start: {start} is out of range (States: {n})")
    kind, acc_set = _acceptance(info)

    alive_name: str | None
    if alive == "auto":
        alive_name = "alive" if "alive" in aps else None
    else:
        alive_name = alive
        if alive_name is not None and alive_name not in aps:
            raise HoaError(f"alive={alive_name!r} is not an atomic proposition of the automaton (AP: {aps})")
    ap_index = {p: i for i, p in enumerate(aps)}
    props = sorted(p for p in aps if p != alive_name)

    # alphabet
    if letters is not None:
        alphabet = make_letters(props, letters)
    elif info["letters"] is not None:
        alphabet = []
        for m in info["letters"]:
            if m >> len(aps):
                raise HoaError(f"HOA: 'ltlplan-letters:' mask {m} uses AP indices beyond AP: {len(aps)}")
            alphabet.append(frozenset(aps[i] for i in range(len(aps)) if m >> i & 1))
        if alive_name is not None:
            alphabet = [x - {alive_name} for x in alphabet]
        alphabet = sorted(set(alphabet) | {frozenset()}, key=letter_key)
    else:
        if len(props) > MAX_ALL_SUBSETS_PROPS:
            raise HoaError(
                f"the automaton has {len(props)} propositions; all 2^{len(props)} letters is too many, "
                "pass letters=[...]"
            )
        alphabet = make_letters(props)
    alive_bit = 1 << ap_index[alive_name] if alive_name is not None else 0
    masks = [sum(1 << ap_index[p] for p in x) | alive_bit for x in alphabet]

    def edges_of(q: int) -> list[tuple[_Label, _Edge]]:
        st = body.get(q)
        if st is None:
            return []
        out = []
        if st.label is not None:
            return [(st.label, e) for e in st.edges]
        labelled = [e.label is not None for e in st.edges]
        if all(labelled):
            return [(e.label, e) for e in st.edges]  # type: ignore[misc]
        if any(labelled):
            raise HoaError(f"HOA line {st.line}: state {q} mixes labelled and unlabelled edges")
        # implicit labels: edge i <-> valuation i
        if len(st.edges) != 1 << len(aps):
            raise HoaError(
                f"HOA line {st.line}: state {q} uses implicit labels with {len(st.edges)} edges; "
                f"expected 2^{len(aps)} = {1 << len(aps)}"
            )
        for i, e in enumerate(st.edges):
            out.append((("mask", i), e))
        return out

    def matches(label: _Label, mask: int) -> bool:
        if label[0] == "mask":
            return bool(label[1] == mask)
        return _eval(label, mask)

    def state_marked(q: int) -> bool:
        if kind == "all":
            return True
        if kind == "none":
            return False
        st = body.get(q)
        return st is not None and acc_set in st.marks

    # successor table over the alphabet: (dest, marked) or None
    succ: dict[int, list[tuple[int, bool] | None]] = {}

    def successors(q: int) -> list[tuple[int, bool] | None]:
        hit = succ.get(q)
        if hit is not None:
            return hit
        es = edges_of(q)
        row: list[tuple[int, bool] | None] = []
        for a, mask in enumerate(masks):
            found: tuple[int, bool] | None = None
            for label, e in es:
                if matches(label, mask):
                    cand = (e.dest, acc_set in e.marks if kind == "inf" else False)
                    if found is not None and found != cand:
                        raise HoaError(
                            f"HOA: state {q} is nondeterministic: letter {letter_text(alphabet[a])} "
                            f"leads to {found[0]} and to {cand[0]}; only deterministic automata are "
                            "supported (determinise first, e.g. with Spot's autfilt -D)"
                        )
                    found = cand
            row.append(found)
        succ[q] = row
        return row

    transition_based = kind == "inf" and any(e.marks for st in body.values() for e in st.edges)
    final: dict[int, bool] = {}
    if alive_name is not None:
        final = _alive_final(body, n, kind, acc_set, edges_of, matches, state_marked)

    # Build the DFA over (state, last-transition-marked) pairs.
    trap = -1
    index: dict[tuple[int, bool], int] = {}
    order: list[tuple[int, bool]] = []
    rows: list[list[int]] = []
    acc: list[bool] = []
    names: list[str] = []

    def node(key: tuple[int, bool]) -> int:
        j = index.get(key)
        if j is None:
            j = index[key] = len(order)
            order.append(key)
        return j

    node((start, False))
    head = 0
    while head < len(order):
        q, last = order[head]
        head += 1
        if q == -1:
            rows.append([0] * len(masks))  # filled below
            acc.append(False)
            names.append("false")
            continue
        row = []
        for item in successors(q):
            if item is None:
                if trap < 0:
                    trap = node((-1, False))
                row.append(trap)
            else:
                dest, marked = item
                row.append(node((dest, marked and transition_based)))
        rows.append(row)
        if alive_name is not None:
            acc.append(final[q])
        elif transition_based:
            acc.append(last or state_marked(q))
        else:
            acc.append(state_marked(q))
        st_q = body.get(q)
        names.append(st_q.name if st_q is not None else "")
    if trap >= 0:
        rows[trap] = [trap] * len(masks)
    dfa = Dfa._trusted(
        tuple(props),
        alphabet,
        rows,
        0,
        frozenset(i for i, a in enumerate(acc) if a),
        names,  # type: ignore[arg-type]
    )
    return dfa.minimize() if minimize else dfa


def _alive_final(body, n, kind, acc_set, edges_of, matches, state_marked) -> dict[int, bool]:  # type: ignore[no-untyped-def]
    """For the alive encoding: can the infinite ``!alive`` continuation from
    each state be accepted?  The continuation's other propositions are free in
    ``from_ltlf`` formulas, so the all-false valuation (mask 0) is used.
    Returns ``{state: bool}`` for every state."""
    graph: dict[int, list[tuple[int, bool]]] = {q: [] for q in range(n)}
    for q in range(n):
        for label, e in edges_of(q):
            if matches(label, 0):
                marked = kind == "all" or (kind == "inf" and (acc_set in e.marks or state_marked(q)))
                graph[q].append((e.dest, marked))
    # Tarjan's SCCs (iterative)
    index_of: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    comp: dict[int, int] = {}
    counter = 0
    ncomp = 0
    for root in range(n):
        if root in index_of:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index_of[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack.add(v)
            recurse = False
            succs = graph[v]
            while i < len(succs):
                w = succs[i][0]
                i += 1
                if w not in index_of:
                    work.append((v, i))
                    work.append((w, 0))
                    recurse = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index_of[w])
            if recurse:
                continue
            if low[v] == index_of[v]:
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp[w] = ncomp
                    if w == v:
                        break
                ncomp += 1
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
    good = [False] * ncomp
    for q in range(n):
        for dest, marked in graph[q]:
            if marked and comp[dest] == comp[q]:
                good[comp[q]] = True
    # states that can reach a good component
    rev: dict[int, list[int]] = {q: [] for q in range(n)}
    for q in range(n):
        for dest, _ in graph[q]:
            rev[dest].append(q)
    ok = {q for q in range(n) if good[comp[q]]}
    todo = list(ok)
    while todo:
        q = todo.pop()
        for p in rev[q]:
            if p not in ok:
                ok.add(p)
                todo.append(p)
    return {q: q in ok for q in range(n)}
