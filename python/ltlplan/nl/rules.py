"""The offline rule translator: English task -> LTLf formula, deterministically.

Three stages, each a plain function you can call alone:

1. **Lexical** (:func:`canonicalize`): normalised tokens, with region phrases already
   replaced by region tokens (:mod:`ltlplan.nl.grounding`), are mapped onto a small
   controlled vocabulary (``GO``, ``VISIT``, ``THRU``, ``AVOID``, ``STAY``, ``UNTIL``,
   ``THEN``, ...; see :data:`ltlplan.nl.lexicon.CATEGORY_PHRASES`).  Hundreds of
   paraphrases ("head to", "make your way to", "proceed towards") become one token.
2. **Clauses** (:func:`parse_clauses`): each sentence is cut into clauses at connectives
   ("then", "before", "until", "while", "if", ...), and each clause gets its verbs,
   negation, markers ("first", "only", "always", "in this order") and arguments
   (preposition + list of regions joined by "and"/"or").
3. **Semantics** (:class:`_Composer`): clauses are read as task patterns and combined:
   a timeline of visits (``F(a & F(b ...))``) plus constraints (``G !a``, ``!a U b``,
   ``G a``, ``a U b``, ``F G a``, ``G F a``, ``G(a -> F b)``, ``G(a -> X b)``,
   ``G(a -> G !b)``, counting).

The rules are written for the language, not for a data set: see ``docs/nl.md`` for the
patterns and the reasons behind each reading.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from ..ltl.formula import TRUE, Ap, Finally, Formula, Globally, Implies, Next, Not, Until
from .errors import AmbiguousTaskError, TranslationError
from .grounding import (
    Mention,
    RegionIndex,
    ambiguous_error,
    content_words,
)
from .lexicon import (
    ADJECTIVES,
    CATEGORY_PHRASES,
    COUNT_CATEGORIES,
    FILLERS,
    GENERIC_NOUNS,
    NUMBER_WORDS,
    PHRASE_OVERRIDES,
)
from .logic import at_least, at_most, conj, disj, exactly, sequence
from .normalize import number_value

__all__ = [
    "AmbiguousTaskError",
    "Arg",
    "Clause",
    "Entry",
    "Item",
    "RuleResult",
    "Sem",
    "Tok",
    "TranslationError",
    "canonicalize",
    "clause_semantics",
    "parse_clauses",
    "split_sentences",
    "translate_rules",
]


# ---------------------------------------------------------------------------------------
# 1. lexical level
# ---------------------------------------------------------------------------------------
@dataclass
class Tok:
    """A token of the controlled language.

    ``cat`` is a category of :data:`~ltlplan.nl.lexicon.CATEGORY_PHRASES`, or ``REG``
    (a region phrase, ``mention`` set), ``HEADREF`` ("the landmark"), ``NUM``
    (``value`` set), ``WORD`` (an unknown word) or ``GENERIC`` (a generic noun such as
    "room").
    """

    cat: str
    text: str
    mention: Mention | None = None
    value: int | None = None
    verb: bool = False
    pos: int = -1
    passive: bool = False


def _build_trie() -> dict[str, list[tuple[tuple[str, ...], str]]]:
    trie: dict[str, list[tuple[tuple[str, ...], str]]] = {}
    seen: dict[tuple[str, ...], str] = {}
    for cat, phrases in CATEGORY_PHRASES.items():
        for p in phrases:
            toks = tuple(p.split())
            if toks in seen:
                continue
            seen[toks] = PHRASE_OVERRIDES.get(p, cat)
    for toks, cat in seen.items():
        trie.setdefault(toks[0], []).append((toks, cat))
    for lst in trie.values():
        lst.sort(key=lambda x: -len(x[0]))
    return trie


_TRIE = _build_trie()
_THRU_VERBS = frozenset(
    [
        "pass",
        "passes",
        "passing",
        "passed",
        "cross",
        "crosses",
        "crossing",
        "crossed",
        "traverse",
        "traverses",
        "traversing",
        "traversed",
        "use",
        "uses",
        "using",
        "used",
        "take",
        "takes",
        "taking",
        "took",
        "taken",
        "utilize",
        "utilizes",
        "utilizing",
        "cut",
        "go",
    ]
)
_VERB_CATS = frozenset({"GO", "VISIT", "AVOID", "STAY", "LEAVE", "STOP"})
_INFINITIVE_BEFORE = frozenset(
    [
        "sure",
        "need",
        "needs",
        "needed",
        "have",
        "has",
        "had",
        "want",
        "wants",
        "wanted",
        "try",
        "tries",
        "tried",
        "remember",
        "ought",
        "going",
        "supposed",
        "like",
        "told",
        "asked",
        "required",
        "expected",
        "continue",
        "continues",
        "continued",
        "proceed",
        "proceeds",
        "begin",
        "begins",
        "start",
        "starts",
        "started",
        "able",
        "allowed",
        "free",
        "permitted",
        "welcome",
        "trying",
        "plan",
        "planning",
        "decide",
        "attempt",
        "forget",
        "careful",
        "you",
        "is",
        "are",
        "be",
        "was",
        "were",
        "got",
        "get",
        "instructed",
        "tasked",
        "meant",
        "directed",
        "ordered",
        "order",
    ]
)
_COUNT_WORDS = {"once": 1, "twice": 2, "thrice": 3}
_BE_WORDS = frozenset(
    {"is", "are", "was", "were", "be", "been", "being", "gets", "get", "got", "has", "have"}
)
_BOUNDARY_AFTER_ONCE = frozenset({",", ".", ";", "!", "?", "and", "then", "or", "but", "only", "more", "in"})


def canonicalize(tokens: Sequence[str], mentions: Sequence[Mention]) -> list[Tok]:
    """Map normalised tokens (with region mentions) onto the controlled vocabulary."""
    starts = {m.start: m for m in mentions}
    out: list[Tok] = []
    n = len(tokens)
    i = 0
    next_mention = sorted(starts)
    nm_idx = 0
    while i < n:
        while nm_idx < len(next_mention) and next_mention[nm_idx] < i:
            nm_idx += 1
        limit = next_mention[nm_idx] if nm_idx < len(next_mention) else n
        if i in starts:
            m = starts[i]
            out.append(Tok("HEADREF" if m.kind == "headref" else "REG", m.phrase, m, pos=i))
            i = m.end
            continue
        t = tokens[i]
        # counts: "twice", "3 times", "once" (when not "once you ...")
        if t in _COUNT_WORDS:
            nxt = tokens[i + 1] if i + 1 < n else "."
            prev_cat = out[-1].cat if out else ""
            if (
                t != "once"
                or nxt in _BOUNDARY_AFTER_ONCE
                or prev_cat in COUNT_CATEGORIES
                or prev_cat == "ONLY"
            ):
                out.append(Tok("NUM", t, value=_COUNT_WORDS[t], pos=i))
                i += 1
                continue
        val = number_value(t) if (t.isdigit() or t in NUMBER_WORDS) else None
        if val is not None and i + 1 < n and tokens[i + 1] in ("times", "time", "visits", "occasions"):
            out.append(Tok("NUM", t, value=val, pos=i))
            i += 2
            continue
        if val is not None and out and out[-1].cat in COUNT_CATEGORIES:
            out.append(Tok("NUM", t, value=val, pos=i))
            i += 1
            if i < n and tokens[i] in ("times", "time", "visits", "occasions"):
                i += 1
            continue
        matched = False
        for toks, cat in _TRIE.get(t, ()):
            k = len(toks)
            if i + k > limit or tuple(tokens[i : i + k]) != toks:
                continue
            if cat in COUNT_CATEGORIES:
                nxt = tokens[i + k] if i + k < n else ""
                if not (nxt.isdigit() or nxt in NUMBER_WORDS or nxt in _COUNT_WORDS):
                    continue
            if cat == "TIMES" and not (out and out[-1].cat == "NUM"):
                if toks[0] == "visits":
                    cat = "VISIT"
                else:
                    continue
            if cat in ("TIMES", "FILL"):
                i += k
                matched = True
                break
            verb = cat == "THRU" and toks[0] in _THRU_VERBS
            if cat == "IMMEDIATELYAFTER":
                out.append(Tok("IMMEDIATELY", " ".join(toks), pos=i))
                out.append(Tok("AFTER", " ".join(toks), pos=i))
                i += k
                matched = True
                break
            passive = (
                (cat in ("VISIT", "GO") or verb)
                and i > 0
                and tokens[i - 1] in _BE_WORDS
                and (
                    toks[0].endswith(("ed", "en"))
                    or toks[0] in ("been", "gone", "got", "left", "passed", "crossed")
                )
            )
            out.append(Tok(cat, " ".join(toks), verb=verb, pos=i, passive=passive))
            i += k
            matched = True
            break
        if matched:
            continue
        if t in FILLERS or t in ADJECTIVES or t in ("'", "number") or t.isdigit() or t in NUMBER_WORDS:
            pass
        elif t in GENERIC_NOUNS:
            out.append(Tok("GENERIC", t, pos=i))
        else:
            out.append(Tok("WORD", t, pos=i))
        i += 1
    return _postprocess(out, tokens)


def _postprocess(toks: list[Tok], raw: Sequence[str]) -> list[Tok]:
    out: list[Tok] = []
    for k, t in enumerate(toks):
        nxt = toks[k + 1] if k + 1 < len(toks) else None
        if (
            t.cat == "TO"
            and t.text == "to"
            and nxt is not None
            and (nxt.cat in _VERB_CATS or nxt.verb or nxt.cat == "REPEAT")
        ):
            prev = out[-1] if out else None
            prev_word = raw[t.pos - 1] if t.pos > 0 else ""
            if (
                prev is None
                or (prev.cat in ("GO", "STAY", "MAY", "NOT", "NEVER") and prev_word in _INFINITIVE_BEFORE)
                or prev_word in _INFINITIVE_BEFORE
            ):
                continue  # infinitive marker: "make sure to go", "you have to visit"
            if (
                prev is not None
                and prev.cat in ("GO",)
                and prev.text in ("continue", "continues", "proceed", "proceeds")
            ):
                continue
            t = Tok("PURPOSE", "to", pos=t.pos)
        if (
            t.cat == "BY"
            and t.text == "by"
            and nxt is not None
            and not (
                nxt.cat in _VERB_CATS
                or nxt.verb
                or nxt.cat in ("FIRST", "ONLY", "NOT", "NEVER", "AVOID", "ALWAYS")
            )
        ):
            t = Tok("THRU", "by", pos=t.pos)
        out.append(t)
    return out


# ---------------------------------------------------------------------------------------
# 2. clauses
# ---------------------------------------------------------------------------------------
@dataclass
class Item:
    """A region reference inside an argument."""

    goal: Formula
    regions: tuple[str, ...]
    neg: bool = False
    allbut: bool = False
    first: bool = False
    last: bool = False
    phrase: str = ""
    count: tuple[str, int] | None = None


@dataclass
class Arg:
    """A preposition and the regions it governs (joined by ``conj``)."""

    prep: str
    items: list[Item] = field(default_factory=list)
    conj: str = "and"
    passing: bool = False
    forced_or: bool = False


@dataclass
class Clause:
    """One clause of a sentence in the controlled language."""

    links: list[str] = field(default_factory=list)
    verbs: list[str] = field(default_factory=list)
    neg: bool = False
    never: bool = False
    without: bool = False
    markers: set[str] = field(default_factory=set)
    args: list[Arg] = field(default_factory=list)
    count: tuple[str, int] | None = None
    thru_verb: bool = False
    text: list[str] = field(default_factory=list)

    @property
    def link(self) -> str:
        """The connective that introduces the clause, strongest first."""
        for cat in (
            "ONLYIF",
            "WHENEVER",
            "IF",
            "AFTER",
            "UNTIL",
            "BEFORE",
            "PURPOSE",
            "BY",
            "WHILE",
            "THEN",
            "OR",
            "NOR",
            "BUT",
            "AND",
            "COMMA",
            "IMPLICIT",
        ):
            if cat in self.links:
                return cat
        return "START"

    @property
    def has_content(self) -> bool:
        return bool(self.verbs or self.args or self.neg or self.never or self.without or self.thru_verb)

    @property
    def items(self) -> list[Item]:
        return [it for a in self.args for it in a.items]

    def describe(self) -> str:
        bits = [f"link={self.link}"]
        if self.verbs:
            bits.append("verbs=" + "+".join(self.verbs))
        for flag in ("neg", "never", "without"):
            if getattr(self, flag):
                bits.append(flag)
        if self.markers:
            bits.append("markers=" + ",".join(sorted(self.markers)))
        for a in self.args:
            names = [("!" if it.neg else "") + str(it.goal) for it in a.items]
            bits.append(f"{a.prep}({f' {a.conj} '.join(names)})")
        if self.count:
            bits.append(f"count={self.count}")
        return " ".join(bits)


_CONNECTIVES = frozenset({"THEN", "BEFORE", "AFTER", "UNTIL", "WHILE", "PURPOSE", "IF", "WHENEVER", "ONLYIF"})
_PREPS = frozenset({"TO", "LOC", "FROM", "THRU"})
_REFS = frozenset({"REG", "REF", "HEADREF"})
_MARKERS = frozenset(
    {
        "FIRST",
        "LAST",
        "ONLY",
        "ALWAYS",
        "FOREVER",
        "REPEAT",
        "INORDER",
        "ANYORDER",
        "IMMEDIATELY",
        "EVENTUALLY",
        "MAY",
        "BEFORETHAT",
        "UNTILTHEN",
    }
)
_CLAUSE_START = _VERB_CATS | {
    "NOT",
    "NEVER",
    "WITHOUT",
    "AVOID",
    "MAY",
    "ALWAYS",
    "REPEAT",
    "FIRST",
    "EVENTUALLY",
}


def split_sentences(toks: list[Tok]) -> list[list[Tok]]:
    """Cut at ``.``, ``;``, ``!`` and ``?``."""
    out: list[list[Tok]] = [[]]
    for t in toks:
        if t.cat == "PERIOD":
            if out[-1]:
                out.append([])
        else:
            out[-1].append(t)
    return [s for s in out if s]


Resolver = Callable[[str, list[str], "Clause"], Mention | None]


class _ClauseParser:
    """Cuts one sentence into clauses (see :func:`parse_clauses`)."""

    def __init__(
        self, resolve_ref: Callable[[Tok, Clause, str], Item | None], resolve_phrase: Resolver
    ) -> None:
        self.resolve_ref = resolve_ref
        self.resolve_phrase = resolve_phrase

    def parse(self, toks: list[Tok]) -> list[Clause]:
        clauses: list[Clause] = []
        cur = Clause()
        prep = "NONE"
        arg: Arg | None = None  # the argument currently open for coordination
        pending_conj: str | None = None
        pending_neg = pending_allbut = False
        pending_count: str | None = None
        passing = False
        force_or = False
        slot_words: list[str] = []
        slot_prep = "NONE"
        slot_open = False

        def flush_slot() -> None:
            nonlocal slot_words, slot_open
            words = content_words(slot_words)
            if (
                slot_open
                and slot_words
                and words
                and (slot_prep != "IMPLICIT" or any(len(w) >= 3 for w in words))
            ):
                m = self.resolve_phrase(slot_prep, slot_words, cur)
                if m is not None:
                    add_item(Tok("REG", m.phrase, m))
            slot_words = []
            slot_open = False

        def new_clause(link: str) -> None:
            nonlocal cur, prep, arg, pending_conj, pending_neg, pending_allbut, passing
            flush_slot()
            clauses.append(cur)
            cur = Clause(links=[link])
            prep = "NONE"
            passing = False
            open_slot("IMPLICIT")
            arg = None
            pending_conj = None
            pending_neg = pending_allbut = False

        def open_slot(p: str) -> None:
            nonlocal slot_open, slot_prep, slot_words
            flush_slot()
            slot_open = True
            slot_prep = p
            slot_words = []

        def add_item(t: Tok) -> None:
            nonlocal arg, pending_conj, pending_neg, pending_allbut, slot_open, slot_words, passing, force_or
            item = self.resolve_ref(t, cur, prep)
            slot_open = False
            slot_words = []
            if item is None:
                return
            item.neg = item.neg or pending_neg
            item.allbut = pending_allbut
            pending_neg = pending_allbut = False
            if arg is not None and pending_conj in ("and", "or", "nor") and arg.prep == prep:
                if not arg.forced_or and (
                    len(arg.items) == 1 or arg.conj == pending_conj or pending_conj == "nor"
                ):
                    arg.conj = "or" if pending_conj == "or" else "and"
                arg.items.append(item)
            elif arg is not None and pending_conj == "or" and arg.prep == prep:
                arg.conj = "or"
                arg.items.append(item)
            else:
                arg = Arg(prep, passing=passing, conj="or" if force_or else "and")
                arg.items.append(item)
                cur.args.append(arg)
            if force_or:
                arg.conj = "or"
                force_or = False
                arg.forced_or = True
            pending_conj = None

        k = 0
        n = len(toks)
        open_slot("IMPLICIT")
        while k < n:
            t = toks[k]
            c = t.cat
            nxt = toks[k + 1] if k + 1 < n else None
            cur.text.append(t.text)
            if slot_words and c not in _REFS and c not in ("WORD", "GENERIC", "EXCEPT", "ALLBUT"):
                flush_slot()  # the noun phrase ends here: resolve it before deciding on clauses
            if c in _REFS:
                add_item(t)
            elif c in ("AND", "BUT", "COMMA", "OR", "NOR"):
                conj_word = {"AND": "and", "BUT": "and", "COMMA": "and", "OR": "or", "NOR": "nor"}[c]
                # look past further conjunctions / NP words to decide
                j = k + 1
                while j < n and toks[j].cat in ("AND", "COMMA", "OR", "EITHER", "ALL", "BUT") and c != "BUT":
                    if toks[j].cat == "OR":
                        conj_word = "or"
                    j += 1
                after = toks[j] if j < n else None
                if (
                    c == "COMMA"
                    and after is not None
                    and after.cat in ("INORDER", "ANYORDER", "IMMEDIATELY", "FOREVER", "REPEAT")
                    and (
                        j + 1 >= n
                        or toks[j + 1].cat in ("COMMA", "AND", "THEN", "BUT", "PERIOD")
                        or toks[j + 1].cat in _CONNECTIVES
                    )
                ):
                    k += 1
                    continue
                np_next = after is not None and (
                    after.cat in _REFS
                    or (after.cat in ("EXCEPT", "ALLBUT") and j + 1 < n and toks[j + 1].cat in _REFS)
                )
                prev_ref = k > 0 and toks[k - 1].cat in _REFS
                if cur.verbs and not cur.args and after is not None and after.cat in _REFS and c != "BUT":
                    k = j  # "avoid the first and third floor": the verb still waits for its object
                    continue
                if (
                    arg is not None
                    and np_next
                    and prev_ref
                    and c != "BUT"
                    and not (after is not None and after.cat == "REF" and c == "COMMA")
                ):
                    pending_conj = conj_word if pending_conj is None or conj_word == "or" else pending_conj
                    k = j
                    continue
                if (
                    cur.has_content
                    and after is not None
                    and (after.cat in _PREPS or after.cat == "TOTHRU")
                    and not after.verb
                    and c in ("AND", "OR")
                ):
                    pending_conj = conj_word
                    prep = "TO" if after.cat == "TOTHRU" else after.cat
                    passing = after.cat == "TOTHRU"
                    k = j + 1
                    open_slot(prep)
                    continue
                if cur.has_content or cur.markers:
                    new_clause(c)
                else:
                    cur.links.append(c)
            elif c in _CONNECTIVES:
                if cur.has_content:
                    new_clause(c)
                else:
                    cur.links.append(c)
                if c == "IF" and t.text in ("only if", "but only if", "only when"):
                    cur.links.append("ONLYIF")
            elif c == "BY":
                if cur.has_content:
                    new_clause("BY")
                else:
                    cur.links.append("BY")
            elif c in ("NOT", "NEVER", "WITHOUT"):
                if cur.args or (
                    (cur.verbs and not (nxt is not None and nxt.cat in _VERB_CATS))
                    and cur.verbs[-1:] != ["MAY"]
                ):
                    new_clause("IMPLICIT")
                if c == "NOT":
                    if nxt is not None and nxt.cat in _REFS and (cur.verbs or cur.args):
                        pending_neg = True
                    else:
                        cur.neg = True
                elif c == "NEVER":
                    cur.never = True
                else:
                    cur.without = True
            elif c in _VERB_CATS or (c == "THRU" and t.verb):
                if t.passive and cur.args and not cur.verbs:
                    cur.verbs.append(c if c != "THRU" else "GO")  # "g1 is visited": the verb of g1
                    k += 1
                    continue
                if (cur.args and c != "THRU") or (
                    cur.args and c == "THRU" and cur.verbs and cur.verbs[-1] in ("STAY", "AVOID")
                ):
                    new_clause("IMPLICIT")
                if c == "THRU":
                    cur.thru_verb = True
                    prep = "THRU"
                    open_slot("THRU")
                else:
                    cur.verbs.append(c)
                    if c in ("VISIT", "AVOID", "STAY", "LEAVE", "GO"):
                        prep = "NONE" if c != "STAY" else "LOC"
                        open_slot(prep)
            elif c in _PREPS or c == "TOTHRU":
                prep = "TO" if c == "TOTHRU" else c
                passing = c == "TOTHRU"
                open_slot(prep)
            elif c == "EXCEPT":
                pending_neg = True
            elif c == "ALLBUT":
                # "all but A" names no set of places the map defines: refuse, do not guess
                raise TranslationError(f"'{t.text}' is not read as a task; name the places to visit")
            elif c == "EITHER":
                pending_conj = "or" if arg is not None else None
                force_or = True
                cur.markers.add("EITHER")
            elif c in ("ALL",):
                pass
            elif c == "NEITHER":
                cur.never = True
            elif c in _MARKERS:
                trailing = (arg is not None and k > 0 and toks[k - 1].cat in _REFS) and (
                    nxt is None
                    or nxt.cat in ("COMMA", "AND", "THEN", "BUT", "OR", "PERIOD")
                    or nxt.cat in _CONNECTIVES
                )
                if c == "LAST" and not trailing and cur.has_content:
                    new_clause("THEN")
                    cur.markers.add("LAST")
                elif c in ("FIRST", "LAST") and trailing and arg is not None:
                    if c == "LAST" and arg.conj == "and" and len(arg.items) > 1:
                        arg.items[-1].last = True
                    else:
                        cur.markers.add(c)
                elif c == "MAY" and cur.has_content:
                    new_clause("IMPLICIT")
                    cur.markers.add(c)
                elif (
                    c in ("ALWAYS", "REPEAT", "EVENTUALLY", "FIRST")
                    and cur.args
                    and nxt is not None
                    and (
                        nxt.cat in _VERB_CATS or nxt.cat in ("NOT", "NEVER", "AVOID", "MAY", "TO") or nxt.verb
                    )
                    and not trailing
                ):
                    new_clause("THEN" if c == "EVENTUALLY" else "IMPLICIT")
                    cur.markers.add(c)
                else:
                    cur.markers.add(c)
            elif c in COUNT_CATEGORIES or c in ("ORMORE", "ORFEWER"):
                if c in ("ORMORE", "ORFEWER") and cur.count is not None:
                    cur.count = ("ATLEAST" if c == "ORMORE" else "ATMOST", cur.count[1])
                else:
                    pending_count = c
            elif c == "NUM":
                mode = pending_count or ("EXACTLY" if "ONLY" in cur.markers else "ATLEAST")
                # "n or more" reads the number first; "or more/less than n" ("equal or
                # less than twice") puts the bound's direction before it
                mode = {"ORMORE": "ATLEAST", "ORFEWER": "ATMOST"}.get(mode, mode)
                v = t.value or 0
                if mode == "MORETHAN":
                    mode, v = "ATLEAST", v + 1
                elif mode == "FEWERTHAN":
                    mode, v = "ATMOST", v - 1
                if (
                    arg is not None
                    and arg.items
                    and k > 0
                    and (
                        toks[k - 1].cat in _REFS
                        or (toks[k - 1].cat in COUNT_CATEGORIES and k > 1 and toks[k - 2].cat in _REFS)
                    )
                ):
                    arg.items[-1].count = (mode, v)
                else:
                    cur.count = (mode, v)
                pending_count = None
            elif c in ("WORD", "GENERIC") and slot_open:
                slot_words.append(t.text)
            k += 1
        flush_slot()
        clauses.append(cur)
        return [cl for cl in clauses if cl.has_content or cl.markers or cl.count]


# ---------------------------------------------------------------------------------------
# 3. semantics
# ---------------------------------------------------------------------------------------
@dataclass
class Entry:
    """A stage of the visit timeline: goals to reach (in any order among themselves)."""

    goals: list[Formula]
    kind: str = "dest"  # "dest" | "way" | "from"
    first: bool = False
    last: bool = False
    stay: bool = False
    passing: bool = False
    immediate: bool = False


@dataclass
class Sem:
    """What one clause asks for."""

    kind: str  # visit | avoid | stay | stop | permit | patrol | leave | empty
    entries: list[Entry] = field(default_factory=list)
    avoid: list[Formula] = field(default_factory=list)
    stay: list[Formula] = field(default_factory=list)
    until: list[tuple[Formula, Formula]] = field(default_factory=list)
    extra: list[Formula] = field(default_factory=list)
    counts: list[Formula] = field(default_factory=list)
    cond_goal: Formula | None = None

    def goals(self) -> list[Formula]:
        return [g for e in self.entries for g in e.goals]


@dataclass
class RuleResult:
    """The rule translator's answer: the formula and how it was read."""

    formula: Formula
    mentions: list[Mention]
    clauses: list[list[Clause]]
    notes: list[str]


def _arg_entries(cl: Clause, args: list[Arg]) -> tuple[list[Entry], list[Formula]]:
    """Visit entries of a clause's arguments (waypoints before their destination),
    plus regions to avoid (negated items) and regions to pass (``all but``)."""
    entries: list[Entry] = []
    avoid: list[Formula] = []
    inorder = "INORDER" in cl.markers
    anyorder = "ANYORDER" in cl.markers
    for a in args:
        pos = [it for it in a.items if not it.neg]
        avoid.extend(it.goal for it in a.items if it.neg)
        if not pos:
            continue
        kind = {"FROM": "from", "THRU": "way"}.get(a.prep, "dest")
        # A list that ends with "... and X last" enumerates an order ("visiting g1, g2, g3,
        # and g4 last"), unless the clause says the order is free.
        enumerated = len(pos) > 2 and pos[-1].last and not anyorder
        if a.conj == "or":
            stages = [Entry([disj(it.goal for it in pos)], kind, passing=a.passing)]
        elif inorder or enumerated:
            stages = [Entry([it.goal], kind, passing=a.passing) for it in pos]
        else:
            lasts = [it for it in pos if it.last]
            rest = [it for it in pos if not it.last]
            stages = []
            if rest:
                stages.append(Entry(list(dict.fromkeys(it.goal for it in rest)), kind, passing=a.passing))
            if lasts:
                stages.append(Entry([it.goal for it in lasts], kind, last=True))
        if kind == "from":
            entries[0:0] = stages
        elif kind == "way":
            # "go to B through A": the waypoint comes before the destination just named
            dest_idx = max((i for i, e in enumerate(entries) if e.kind == "dest"), default=None)
            if dest_idx is not None:
                entries[dest_idx:dest_idx] = stages
            else:
                entries.extend(stages)
        else:
            entries.extend(stages)
    return entries, avoid


def clause_semantics(cl: Clause) -> Sem:
    """Read one clause as a task pattern (see the module docstring)."""
    verbs = cl.verbs
    negated = cl.neg or cl.never or cl.without
    markers = cl.markers
    items = cl.items
    if not items and not cl.count:
        if "STOP" in verbs:
            return Sem("stop")
        if "STAY" in verbs or ("LEAVE" in verbs and negated):
            return Sem("stay")
        return Sem("empty")
    if "AVOID" in verbs and not negated:
        allbut = [it for it in items if it.allbut]
        sem = Sem("avoid")
        thru_args = [a for a in cl.args if a.prep == "THRU"]
        to_args = [
            a for a in cl.args if a.prep in ("TO", "LOC") and any(v == "GO" or v == "VISIT" for v in verbs)
        ]
        if allbut:
            sem.kind = "visit"
            sem.entries = [Entry([disj(it.goal for it in allbut)], "way")]
            return sem
        if thru_args and to_args:
            # "avoid going to B through A": do not pass A on the way to B
            target = disj(it.goal for a in to_args for it in a.items if not it.neg)
            for a in thru_args:
                for it in a.items:
                    sem.until.append((it.goal, target))
            sem.entries = [Entry([target])]
            return sem
        sem.avoid = [it.goal for it in items if not it.neg]
        return sem
    if "STAY" in verbs and not negated:
        sem = Sem("stay")
        stay_items = [it for it in items if not it.neg]
        sem.stay = (
            [disj(it.goal for it in stay_items)]
            if any(a.conj == "or" for a in cl.args)
            else [it.goal for it in stay_items]
        )
        sem.avoid = [it.goal for it in items if it.neg]
        return sem
    if "LEAVE" in verbs:
        if negated:
            return Sem("stay", stay=[it.goal for it in items if not it.neg])
        to = [a for a in cl.args if a.prep in ("TO",)]
        if to:
            entries, avoid = _arg_entries(cl, to)
            return Sem("visit", entries=entries, avoid=avoid)
        return Sem("leave")
    if negated:
        sem = Sem("avoid")
        thru = [a for a in cl.args if a.prep == "THRU"]
        dest = [a for a in cl.args if a.prep in ("TO",)]
        if (thru or cl.thru_verb) and dest:
            # "do not go through A towards B": avoid A, still reach B
            first_thru = min(cl.args.index(a) for a in thru) if thru else 0
            dest_after = [a for a in dest if cl.args.index(a) > first_thru]
            if dest_after:
                sem.avoid = [it.goal for a in cl.args if a not in dest_after for it in a.items if not it.neg]
                entries, _ = _arg_entries(cl, dest_after)
                sem.entries = entries
                return sem
        sem.avoid = [it.goal for it in items if not it.neg]
        return sem
    # positive clause: visits (or stays, with "only in"/"always be in")
    stay_args = []
    if (
        "ONLY" in markers
        and any(a.prep in ("LOC", "FROM") for a in cl.args)
        and ("GO" in verbs or "VISIT" in verbs or cl.args[0].prep == "FROM")
    ):
        stay_args = [a for a in cl.args if a.prep in ("LOC", "FROM")]
    elif "ALWAYS" in markers and not verbs and not cl.thru_verb and all(a.prep == "LOC" for a in cl.args):
        stay_args = list(cl.args)
    visit_args = [a for a in cl.args if a not in stay_args]
    entries, avoid = _arg_entries(cl, visit_args)
    sem = Sem("visit", entries=entries, avoid=avoid)
    if stay_args:
        sem.stay = [it.goal for a in stay_args for it in a.items if not it.neg]
        if not entries:
            sem.kind = "stay"
    counted = [
        (it, count)
        for a in visit_args
        for it in a.items
        if not it.neg and (count := it.count or cl.count)
    ]
    if counted and entries:
        fns = {"ATLEAST": at_least, "ATMOST": at_most, "EXACTLY": exactly}
        drop = []
        for it, (mode, n) in counted:
            if mode not in fns:
                raise TranslationError(f"could not read the count of visits of {it.goal} in the command")
            if n <= 0 and mode != "ATMOST":
                raise TranslationError(
                    f"a count of visits must be at least 1 (got {n} for {it.goal}); "
                    "to forbid a place say 'never go to' it"
                )
            sem.counts.append(fns[mode](it.goal, n))
            if mode == "ATMOST":
                drop.append(it.goal)
        for e in sem.entries:
            e.goals = [g for g in e.goals if g not in drop]
        sem.entries = [e for e in sem.entries if e.goals]
    if "REPEAT" in markers and sem.kind == "visit":
        sem.kind = "patrol"
    if "MAY" in markers and sem.kind == "visit":
        sem.kind = "permit"
    return sem


class _Composer:
    """Combines clause meanings into one formula (state across sentences)."""

    def __init__(self) -> None:
        self.timeline: list[Entry] = []
        self.constraints: list[Formula] = []
        self.avoid: list[Formula] = []  # global avoidance, may be rescoped by permissions
        self.stay: list[Formula] = []
        self.permissions: list[tuple[Formula, Formula]] = []
        self.notes: list[str] = []

    # -- helpers ------------------------------------------------------------------------
    def last_dest(self, entries: list[Entry]) -> Formula | None:
        for e in reversed(entries):
            if e.kind == "dest" and len(e.goals) == 1:
                return e.goals[0]
        for e in reversed(self.timeline):
            if len(e.goals) == 1:
                return e.goals[0]
        return None

    def permit(self, regions: list[Formula], cond: Formula | None) -> None:
        for a in regions:
            if cond is None or a is cond:
                continue
            self.permissions.append((a, cond))

    # -- sentences -----------------------------------------------------------------------
    def add_sentence(self, clauses: list[Clause]) -> None:
        sems = [clause_semantics(c) for c in clauses]
        avoid_before = list(self.avoid)
        n = len(clauses)
        # OR-groups of alternatives
        group = list(range(n))
        for k in range(1, n):
            if clauses[k].link == "OR":
                group[k] = group[k - 1]
        members: dict[int, list[int]] = {}
        for k in range(n):
            members.setdefault(group[k], []).append(k)
        # conditionals: pair each condition with its main clause
        cond_of: dict[int, int] = {}  # main -> cond
        is_cond: set[int] = set()
        for k in range(n):
            if clauses[k].link in ("AFTER", "IF", "WHENEVER", "ONLYIF") and sems[k].kind in (
                "visit",
                "stay",
                "patrol",
                "empty",
                "avoid",
            ):
                if sems[k].kind == "empty" and not clauses[k].items:
                    is_cond.add(k)
                    continue
                # "if A, B" / "..., and once A, B": the condition leads its main clause;
                # "B after A" / "B whenever A": it follows it
                leads = k == 0 or any(
                    x in clauses[k].links for x in ("AND", "BUT", "COMMA", "THEN", "IMPLICIT")
                )
                fwd = (
                    leads
                    and k + 1 < n
                    and clauses[k + 1].link not in ("AFTER", "IF", "WHENEVER", "UNTIL", "BEFORE", "ONLYIF")
                )
                if clauses[k].link == "ONLYIF":
                    fwd = False
                if fwd:
                    cond_of[k + 1] = k
                    is_cond.add(k)
                elif k > 0 and (k - 1) not in is_cond:
                    cond_of[k - 1] = k
                    is_cond.add(k)
                    # "go to C after visiting A and then B": the condition goes on
                    j = k + 1
                    while j < n and clauses[j].link == "THEN" and sems[j].kind == "visit":
                        sems[k].entries.extend(sems[j].entries)
                        is_cond.add(j)
                        j += 1
        entries: list[Entry] = []
        tail: list[Entry] = []
        first_scoped: list[Formula] = []
        done: set[int] = set()
        order = [k for k in range(n) if k not in is_cond]
        for k in order:
            if k in done:
                continue
            cl, sem = clauses[k], sems[k]
            link = cl.link
            grp = members[group[k]]
            if len(grp) > 1 and k == grp[0] and self._or_group(clauses, sems, grp, entries, cond_of):
                done.update(grp)
                continue
            if k in cond_of:
                c = cond_of[k]
                self._conditional(
                    clauses[c], sems[c], cl, sem, entries, grp if k == grp[0] else [k], clauses, sems
                )
                if k == grp[0]:
                    done.update(grp)
                continue
            prev = sems[k - 1] if k > 0 else None
            prev_cl = clauses[k - 1] if k > 0 else None
            if (
                link in ("UNTIL", "BEFORE")
                and prev is not None
                and prev.kind in ("avoid", "stay")
                and (k - 1) not in is_cond
            ):
                target = disj(sem.goals()) if sem.goals() else None
                if target is not None:
                    for a in prev.avoid:
                        self._drop(self.avoid, a)
                        self.constraints.append(Until(Not(a), target))
                    for s in prev.stay:
                        self._drop(self.stay, s)
                        self.constraints.append(Until(s, target))
                    if prev_cl is not None and "FIRST" in prev_cl.markers:
                        for a in prev.avoid:
                            self._drop(first_scoped, a)
                    entries.extend(sem.entries)
                    self._constraints_of(sem)
                    continue
            if link in ("PURPOSE", "BEFORE") and not entries and k == order[0] and sem.kind == "visit":
                tail.extend(sem.entries)
                self.avoid.extend(sem.avoid)
                continue
            self._clause(cl, sem, link, entries, first_scoped)
        # "do not go through A first": A may not come before the sentence's destination
        if first_scoped:
            target = self.last_dest(entries)
            for a in first_scoped:
                if target is not None:
                    self._drop(self.avoid, a)
                    self.constraints.append(Until(Not(a), target))
        # "go to or through B ... avoiding A": B is a point on the way, and what the
        # sentence forbids applies to the route up to it
        passing = [e for e in entries if e.passing and len(e.goals) == 1]
        if passing:
            target = passing[-1].goals[0]
            for a in [a for a in self.avoid if a not in avoid_before]:
                self._drop(self.avoid, a)
                self.constraints.append(Until(Not(a), target))
        entries.extend(tail)
        firsts = [e for e in entries if e.first]
        lasts = [e for e in entries if e.last and not e.first]
        middle = [e for e in entries if e not in firsts and e not in lasts]
        self.timeline.extend(firsts + middle + lasts)

    def _drop(self, lst: list[Formula], f: Formula) -> None:
        while f in lst:
            lst.remove(f)

    def _constraints_of(self, sem: Sem) -> None:
        self.avoid.extend(sem.avoid)
        self.constraints.extend(sem.extra)
        self.constraints.extend(sem.counts)
        for a, b in sem.until:
            self.constraints.append(Until(Not(a), b))

    def _clause(
        self, cl: Clause, sem: Sem, link: str, entries: list[Entry], first_scoped: list[Formula]
    ) -> None:
        kind = sem.kind
        if ("BEFORETHAT" in cl.markers or "UNTILTHEN" in cl.markers) and kind in ("avoid", "stay"):
            # "do not enter A until then / before that": until the destination just named
            target = self.last_dest(entries)
            if target is not None:
                for a in sem.avoid:
                    self.constraints.append(Until(Not(a), target))
                for st in sem.stay:
                    self.constraints.append(Until(st, target))
                return
        if "BEFORETHAT" in cl.markers and kind == "visit" and sem.entries:
            # "go to B, but before that go to A"
            new = [replace(e, goals=list(e.goals)) for e in sem.entries]
            dest_idx = max((i for i, e in enumerate(entries) if e.kind == "dest"), default=None)
            if dest_idx is not None:
                entries[dest_idx:dest_idx] = new
            elif self.timeline:
                self.timeline[-1:-1] = new
            else:
                entries.extend(new)
            self._constraints_of(sem)
            return
        if kind == "visit" or (kind == "avoid" and sem.entries):
            new = [
                replace(
                    e,
                    goals=list(e.goals),
                    first=e.first or "FIRST" in cl.markers,
                    last=e.last or "LAST" in cl.markers,
                )
                for e in sem.entries
            ]
            waypoint_only = bool(new) and all(e.kind == "way" for e in new)
            dest_idx = max((i for i, e in enumerate(entries) if e.kind == "dest"), default=None)
            if dest_idx is not None and (
                link == "BY" or (waypoint_only and link in ("AND", "BUT", "COMMA", "WHILE", "IMPLICIT"))
            ):
                entries[dest_idx:dest_idx] = new
            else:
                entries.extend(new)
            if kind == "avoid" and "FIRST" in cl.markers:
                first_scoped.extend(sem.avoid)
            self._constraints_of(sem)
            if sem.stay:
                self.stay.extend(sem.stay)
            return
        if kind == "avoid":
            if "FIRST" in cl.markers:
                first_scoped.extend(sem.avoid)
            self.avoid.extend(sem.avoid)
            self._constraints_of(Sem("x", until=sem.until, counts=sem.counts))
            return
        if kind == "stay":
            last = self.last_dest(entries)
            for s in sem.stay:
                if (
                    last is not None
                    and s is last
                    and link in ("AND", "THEN", "COMMA", "IMPLICIT", "BUT", "START")
                ):
                    self._mark_stay(entries, s)
                elif (
                    ("FOREVER" in cl.markers or "EVENTUALLY" in cl.markers)
                    and link in ("AND", "THEN", "COMMA", "IMPLICIT")
                    and last is not None
                ) or "EVENTUALLY" in cl.markers:
                    entries.append(Entry([s], stay=True))
                else:
                    self.stay.append(s)
            self.avoid.extend(sem.avoid)
            return
        if kind == "permit":
            self.permit(sem.goals(), self.last_dest(entries))
            return
        if kind == "patrol":
            for g in sem.goals():
                self.constraints.append(Globally(Finally(g)))
            self.avoid.extend(sem.avoid)
            return

    def _mark_stay(self, entries: list[Entry], s: Formula) -> None:
        for e in reversed(entries):
            if s in e.goals:
                e.stay = True
                return
        for e in reversed(self.timeline):
            if s in e.goals:
                e.stay = True
                return

    def _or_group(
        self,
        clauses: list[Clause],
        sems: list[Sem],
        grp: list[int],
        entries: list[Entry],
        cond_of: dict[int, int],
    ) -> bool:
        """Alternatives joined by "or".  With a do-nothing alternative ("or stay there",
        "or be done") the others are permissions; otherwise visits become a choice."""
        last = self.last_dest(entries)
        cond = None
        if grp[0] in cond_of:
            cs = sems[cond_of[grp[0]]]
            cond = disj(cs.goals()) if cs.goals() else None
        anchor = cond if cond is not None else last
        optional = any(
            sems[k].kind in ("stop",)
            or (
                sems[k].kind == "stay"
                and (not sems[k].stay or any(s is anchor or s is last for s in sems[k].stay))
            )
            for k in grp
        )
        may = any("MAY" in clauses[k].markers for k in grp)
        if optional or may:
            regions = [g for k in grp if sems[k].kind in ("visit", "permit") for g in sems[k].goals()]
            self.permit(regions, anchor)
            return True
        if all(
            sems[k].kind == "visit" and len(sems[k].entries) == 1 and len(sems[k].entries[0].goals) == 1
            for k in grp
        ):
            goal = disj(sems[k].entries[0].goals[0] for k in grp)
            if grp[0] in cond_of:
                return False
            entries.append(Entry([goal]))
            for k in grp:
                self._constraints_of(sems[k])
            return True
        if all(sems[k].kind == "visit" for k in grp) and grp[0] not in cond_of:
            alts = [sequence([e.goals for e in sems[k].entries]) for k in grp]
            self.constraints.append(disj(alts))
            return True
        return False

    def _conditional(
        self,
        ccl: Clause,
        csem: Sem,
        mcl: Clause,
        msem: Sem,
        entries: list[Entry],
        grp: list[int],
        clauses: list[Clause],
        sems: list[Sem],
    ) -> None:
        link = ccl.link
        cgoals = csem.goals() or csem.stay
        cond = disj(cgoals) if cgoals else None
        if cond is None:
            self._clause(mcl, msem, mcl.link, entries, [])
            return
        immediately = "IMMEDIATELY" in mcl.markers or "IMMEDIATELY" in ccl.markers
        alts = [sems[k] for k in grp] if len(grp) > 1 else [msem]
        may = "MAY" in mcl.markers or any("MAY" in clauses[k].markers for k in grp)
        optional = len(alts) > 1 and any(s.kind in ("stop", "stay") for s in alts)
        if msem.kind == "permit" or may or optional:
            regions = [g for s in alts if s.kind in ("visit", "permit") for g in s.goals()]
            self.permit(regions, cond)
            return
        if msem.kind == "stop":
            entries.extend(csem.entries)
            return
        if msem.kind == "avoid":
            for a in msem.avoid:
                self.constraints.append(Globally(Implies(cond, Globally(Not(a)))))
            entries.extend(msem.entries)
            return
        if msem.kind == "stay":
            if msem.stay:
                for s in msem.stay:
                    self.constraints.append(Globally(Implies(cond, Globally(s))))
            else:  # "if you are in A, do not leave": the condition is kept
                for g in cgoals:
                    self.constraints.append(Globally(Implies(g, Globally(g))))
            return
        if msem.kind in ("visit", "patrol"):
            if link in ("AFTER", "ONLYIF"):
                entries.extend(csem.entries)
                new = [replace(e, goals=list(e.goals), first=False) for e in msem.entries]
                if immediately and new:
                    new[0].immediate = True
                entries.extend(new)
                self._constraints_of(msem)
                if "ONLY" in mcl.markers or "ONLY" in ccl.markers:
                    for g in msem.goals():
                        self.constraints.append(Until(Not(g), cond))
                return
            stages = [e.goals for e in msem.entries]
            if not stages:
                return
            if immediately and len(stages) == 1 and len(stages[0]) == 1:
                consequent = Next(stages[0][0])
            else:
                consequent = sequence(stages)
            self.constraints.append(Globally(Implies(cond, consequent)))
            self.avoid.extend(msem.avoid)
            return
        self._clause(mcl, msem, mcl.link, entries, [])

    # -- result ----------------------------------------------------------------------------
    def formula(self) -> Formula:
        for a, cond in self.permissions:
            # a permission requires and forbids nothing; after a prohibition it ends it
            if a in self.avoid:
                self._drop(self.avoid, a)
                self.constraints.append(Until(Not(a), cond))
        stages: list[list[Formula]] = []
        immediate: list[bool] = []
        stay_last = False
        for e in self.timeline:
            goals = list(dict.fromkeys(e.goals))
            if stages and stages[-1] == goals and not e.immediate:
                stay_last = stay_last or e.stay
                continue
            stages.append(goals)
            immediate.append(e.immediate)
            stay_last = e.stay
        parts: list[Formula] = []
        if stages:
            seq = sequence(stages, stay_last=stay_last, immediate=immediate)
            # "avoid a until b" already requires b: do not repeat F b
            if not (
                len(stages) == 1
                and len(stages[0]) == 1
                and not stay_last
                and any(c.op == Until(TRUE, TRUE).op and c.args[1] is stages[0][0] for c in self.constraints)
            ):
                parts.append(seq)
        for s in dict.fromkeys(self.stay):
            parts.append(Globally(s))
        for a in dict.fromkeys(self.avoid):
            parts.append(Globally(Not(a)))
        parts.extend(dict.fromkeys(self.constraints))
        return conj(parts)


def _ap(name: str) -> Formula:
    return Ap(name)


def parse_clauses(text: str, regions: Any) -> list[list[Clause]]:
    """The clauses the rule translator reads in ``text``, sentence by sentence (for
    inspecting how a command was understood: ``[c.describe() for c in sentence]``)."""
    from .grounding import region_index
    from .normalize import tokenize

    index = region_index(regions)
    toks = tokenize(text)
    if index.speller is not None:
        toks, _ = index.speller.correct_tokens(toks)
    return translate_rules(toks, index).clauses


def translate_rules(
    tokens: Sequence[str],
    index: RegionIndex,
    resolve_phrase: Resolver | None = None,
) -> RuleResult:
    """Translate normalised, spell-corrected tokens into a formula.

    Parameters
    ----------
    tokens : sequence of str
        Output of :func:`ltlplan.nl.normalize.tokenize` (after spelling correction).
    index : RegionIndex
        The map's regions.
    resolve_phrase : callable, optional
        ``resolve_phrase(prep, words, clause) -> Mention | None`` for phrases in a place
        slot that name no known region ("the bakery"): return a mention, ``None`` to
        ignore the phrase, or raise :class:`~ltlplan.nl.grounding.GroundingError`.

    Raises
    ------
    GroundingError
        For ambiguous or unknown references.
    TranslationError
        When no task can be read from the text.
    """
    mentions = index.find_mentions(tokens)
    toks = canonicalize(tokens, mentions)
    history: list[tuple[Item, str]] = []  # (item, role) for anaphora
    resolved: list[Mention] = []

    def resolve_ref(t: Tok, cl: Clause, prep: str) -> Item | None:
        role = (
            "avoid"
            if ("AVOID" in cl.verbs or cl.neg or cl.never or cl.without)
            else ("way" if prep in ("THRU", "FROM") else "pos")
        )
        if t.cat == "REG" and t.mention is not None:
            name = t.mention.regions[0]
            item = Item(_ap(name), (name,), phrase=t.mention.phrase)
            resolved.append(t.mention)
        elif t.cat == "HEADREF" and t.mention is not None:
            cands = set(t.mention.regions)
            for it, _r in reversed(history):
                if set(it.regions) & cands:
                    item = Item(it.goal, it.regions, neg=False, phrase=t.text)
                    break
            else:
                if len(cands) == 1:
                    (name,) = tuple(cands)
                    item = Item(_ap(name), (name,), phrase=t.text)
                else:
                    raise ambiguous_error(t.text, [(r, t.mention.score) for r in sorted(cands)])
            resolved.append(Mention(t.mention.start, t.mention.end, item.regions, t.text, 0.9, "anaphora"))
        else:  # REF: the latest destination, else the latest place passed
            cand = [it for it, r in history if r == "pos"] or [it for it, r in history if r == "way"]
            if not cand:
                return None
            it = cand[-1]
            item = Item(it.goal, it.regions, neg=it.neg, phrase=t.text)
        history.append((item, role))
        return item

    def default_resolver(prep: str, words: list[str], cl: Clause) -> Mention | None:
        return None

    parser = _ClauseParser(resolve_ref, resolve_phrase or default_resolver)
    composer = _Composer()
    all_clauses: list[list[Clause]] = []
    for sent in split_sentences(toks):
        clauses = parser.parse(sent)
        all_clauses.append(clauses)
        composer.add_sentence(clauses)
    formula = composer.formula()
    if formula is TRUE:
        if not resolved:
            raise TranslationError(
                "no region of the map is mentioned in the command; regions: " + ", ".join(index.names)
            )
        raise TranslationError(
            "could not read a task from the command (regions found: "
            + ", ".join(sorted({r for m in resolved for r in m.regions}))
            + "); try phrasing it as e.g. 'go to A, then B, and avoid C'"
        )
    return RuleResult(formula, resolved, all_clauses, composer.notes)
