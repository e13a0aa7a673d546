"""The grammar translator: English task -> typed meaning -> LTLf, compositionally.

Four steps, each small:

1. **Lexicon** (``grammar_lexicon.txt``, data): after the map's region phrases are found
   (:meth:`ltlplan.nl.grounding.RegionIndex.find_mentions`), the remaining words are
   matched, longest phrase first, to grammar terminals (``GO``, ``VISIT``, ``AVOID``,
   ``UNTIL``, ``ATMOST``, ...).  A word the lexicon does not know is kept as ``UNK``:
   no derivation can use it, so the command is refused rather than half read.
2. **Chart parser**: an Earley parser (Lark) over the terminals, with every derivation
   kept (``ambiguity="explicit"``), so attachment and scope ambiguities are seen.
3. **Typed meaning** (:class:`Act`, :class:`Sub`, :class:`Task`): places are events
   when reached ("reach X", "visit X") and states while occupied ("be in X", "avoid X");
   subordinate clauses ("until", "before", "once", "whenever", "if", "unless", "as long
   as ... not", "without", "while") combine a state or an event with the main clause.
4. **LTLf**: the task's stages of visits (:func:`ltlplan.nl.logic.sequence`) and its
   constraints.  The readings are the conventions of ``docs/nl.md``.

:func:`parse_task` returns every distinct formula the derivations give; the caller
(:func:`ltlplan.nl.translation.translate`) answers only when they are all equivalent.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from importlib import resources
from typing import TYPE_CHECKING, Any, cast

from ..ltl.formula import Ap, Finally, Formula, Globally, Implies, Next, Not, Until, WeakUntil
from .grounding import Mention, RegionIndex
from .lexicon import verb_forms
from .logic import at_least, at_most, conj, disj, exactly, sequence
from .normalize import number_value

if TYPE_CHECKING:
    from lark import Lark, Token, Tree
    from lark.lexer import Lexer

# A modifier of a verb phrase: ``(flag,)``, ``("each", n)`` or ``("count", mode, n)``.
Mod = tuple[str] | tuple[str, int] | tuple[str, str, int]

__all__ = [
    "GrammarResult",
    "Lexicon",
    "Reject",
    "lexicon",
    "parse_task",
    "prepare",
    "terminals",
]


class Reject(Exception):
    """A derivation whose meaning is not a task (e.g. "go to A until B"); it is dropped."""


# ---------------------------------------------------------------------------------------
# 1. lexicon
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Lexicon:
    """Phrase (tuple of words) -> terminals; ``()`` for words without meaning."""

    phrases: dict[tuple[str, ...], tuple[str, ...]]
    first: dict[str, int]  # first word -> longest phrase length starting with it
    vocabulary: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:  # built once: the lexicon is data, read at load
        object.__setattr__(self, "vocabulary", frozenset(w for p in self.phrases for w in p))

    def words(self) -> frozenset[str]:
        """Every word of every phrase (the same set on each call)."""
        return self.vocabulary


def _expand(phrase: str) -> list[str]:
    words = phrase.split()
    opts = [verb_forms(w[1:]) if w.startswith("~") else (w,) for w in words]
    return [" ".join(c) for c in itertools.product(*opts)]


def parse_lexicon(text: str) -> Lexicon:
    """Read the lexicon format (``TERMINALS = phrase | phrase``; ``~verb`` inflects)."""
    phrases: dict[tuple[str, ...], tuple[str, ...]] = {}
    for ln, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip() if not raw.lstrip().startswith("#") else ""
        if not line:
            continue
        if "=" not in line:
            raise ValueError(f"grammar lexicon line {ln}: expected 'TERMINALS = phrase | ...'")
        lhs, rhs = line.split("=", 1)
        terms = tuple(lhs.split())
        value = () if terms == ("DROP",) else terms
        for alt in rhs.split("|"):
            alt = alt.strip()
            if not alt:
                continue
            for ph in _expand(alt):
                key = tuple(ph.split())
                phrases.setdefault(key, value)  # the first entry of a phrase wins
    first: dict[str, int] = {}
    for k in phrases:
        first[k[0]] = max(first.get(k[0], 0), len(k))
    return Lexicon(phrases, first)


@lru_cache(maxsize=1)
def lexicon() -> Lexicon:
    """The lexicon shipped with the package (``grammar_lexicon.txt``)."""
    text = resources.files(__package__).joinpath("grammar_lexicon.txt").read_text(encoding="utf-8")
    return parse_lexicon(text)


@dataclass
class Terminal:
    kind: str  # grammar terminal, "REG", "NUM" or "UNK"
    words: tuple[str, ...]
    region: str | None = None
    value: int | None = None
    mention: Mention | None = None


def terminals(
    tokens: Sequence[str], mentions: Sequence[Mention], lex: Lexicon | None = None
) -> list[Terminal]:
    """The terminal sequence of a command: region mentions, lexicon phrases, numbers,
    and ``UNK`` for words the lexicon does not know."""
    lex = lex or lexicon()
    by_start = {m.start: m for m in mentions}
    out: list[Terminal] = []
    i, n = 0, len(tokens)
    last_region: str | None = None  # "there", "it": the latest destination
    fallback_region: str | None = None  # else the first place named
    last_is_sub = False  # the latest destination is named in a subordinate clause
    last_main: str | None = None  # the latest destination of a main clause
    last_list: list[str] = []  # "them": the latest list of destinations joined by "and"
    while i < n:
        m = by_start.get(i)
        if m is not None:
            reg = _mention_region(m, out)
            if reg is None:
                out.append(Terminal("UNK", tuple(tokens[m.start : m.end])))
            else:
                out.append(Terminal("REG", tuple(tokens[m.start : m.end]), region=reg, mention=m))
                if _goal_like(out):
                    last_region = reg
                    last_is_sub = _in_subordinate(out)
                    if not last_is_sub:
                        last_main = reg
                    last_list = [reg]
                elif (
                    len(out) >= 3
                    and out[-2].kind in ("AND", "COMMA")
                    and out[-3].kind == "REG"
                    and last_list
                    and out[-3].region == last_list[-1]
                ):
                    last_list.append(reg)
                elif last_region is None:
                    fallback_region = fallback_region or reg
            i = m.end
            continue
        hit = None
        for k in range(min(lex.first.get(tokens[i], 0), n - i), 0, -1):
            if any(j in by_start for j in range(i + 1, i + k)):
                continue  # a phrase may not swallow the start of a region mention
            key = tuple(tokens[i : i + k])
            if key in lex.phrases:
                hit = (key, lex.phrases[key])
                break
        if hit is not None:
            key, terms = hit
            if key in (("also",), ("in", "addition"), ("additionally",)) and (not out or out[-1].kind == "PERIOD"):
                terms = ("ALSO",)  # "Also, go to B.": in any order with what came before
            for t in terms:
                if t == "THEM":  # the latest list of destinations ("go to A and B and keep visiting them")
                    if len(last_list) < 2:
                        out.append(Terminal("UNK", key))
                    else:
                        for j, r in enumerate(last_list):
                            if j:
                                out.append(Terminal("AND" if j == len(last_list) - 1 else "COMMA", ()))
                            out.append(Terminal("REG", key if j == 0 else (), region=r))
                elif t == "THERE":
                    ref = last_region or fallback_region
                    if last_is_sub and last_main is not None and last_main != last_region:
                        # "go to A, but only after visiting B, and stay there": A or B?
                        ref = None
                    if ref is None:
                        out.append(Terminal("UNK", key))
                    else:
                        out.append(Terminal("REG", key, region=ref))
                elif t.startswith("NUM") and t[3:].isdigit():
                    out.append(Terminal("NUM", key, value=int(t[3:])))
                else:
                    out.append(Terminal(t, key))
            i += len(key)
            continue
        v = number_value(tokens[i]) if tokens[i] not in ("once",) else None
        if v is not None:
            out.append(Terminal("NUM", (tokens[i],), value=v))
        else:
            out.append(Terminal("UNK", (tokens[i],)))
        i += 1
    out = _relative_clauses(_task_objects(out))
    # "it" as the subject ("until it reaches A", "it must go to A"): the robot, not a place
    _subject_pronoun(out)
    # "until you arrive", "once you arrive": the arrival is at the latest destination
    # named before it ("until": or the latest of the command)
    for k in range(len(out) - 1, 0, -1):
        if (
            out[k].kind == "VISIT"
            and out[k - 1].kind in ("UNTIL", "AFTER", "ONCE", "WHEN")
            and (k + 1 == len(out) or out[k + 1].kind in ("COMMA", "PERIOD"))
        ):
            before = _latest_destination(out[:k])
            ref = before if before is not None else (last_region if out[k - 1].kind == "UNTIL" else None)
            if ref is not None:
                out.insert(k + 1, Terminal("REG", (), region=ref))
                if out[k - 1].kind == "WHEN":  # "go to A and when you arrive, ...": that arrival
                    out[k - 1] = Terminal("AFTER", out[k - 1].words)
    return out


_THING_PRONOUNS = frozenset({("it",), ("them",), ("this",), ("that",), ("these",), ("those",), ("one",)})
_CLAUSE_END = frozenset({"COMMA", "PERIOD", "AND", "THEN", "FINALLY", "BUT"})


def _is_thing(t: Terminal) -> bool:
    """A word of a task's object that is not a place: unknown words ("the box") and
    pronouns read as a thing ("bring it to B")."""
    return t.mention is None and (t.kind == "UNK" or (t.kind in ("REG", "THEM") and t.words in _THING_PRONOUNS))


_TASK_NEGATORS = frozenset({"NOT", "NEVER", "FORBID", "WITHOUT", "STOP", "NEITHER", "NOR", "AVOID"})


def _negated(terms: list[Terminal], k: int) -> bool:
    """Whether a negation governs the verb at ``k`` (in its clause, before it)."""
    for t in reversed(terms[:k]):
        if t.kind in _TASK_NEGATORS:
            return True
        if t.kind in _CLAUSE_START:
            return False
    return False


def _task_objects(terms: list[Terminal]) -> list[Terminal]:
    """Verbs of tasks on things ("pick up", "grab", "fetch", "deliver", "bring"; "take" and
    "get" when a thing follows): the thing is not a place, the place is the one the
    preposition after it names, and doing the task there is visiting it.  "pick up the
    box in / from / at A" and "deliver the box to / at A" are "visit A"; "bring the box
    from A to B" is "go from A to B"; "bring it back" is "come back".  A task on a thing
    with no place ("go to A, pick up the cup, then go to B") is done where the robot is
    and adds no place; the clause is dropped with the connective before it.  A task verb
    left in any other shape stays and is refused."""
    out = list(terms)
    k = 0
    while k < len(out):
        t = out[k]
        if (
            t.kind == "GO"
            and len(t.words) == 1
            and t.words[0] in _GO_COME
            and (k == 0 or out[k - 1].kind in _CLAUSE_START or out[k - 1].kind == "MUST")
        ):
            # "go clean the bedroom", "go and get the mail from A": the verb of the task
            # says the motion
            skip = 2 if k + 2 < len(out) and out[k + 1].kind == "AND" else 1
            v = out[k + skip] if k + skip < len(out) else None
            if v is not None and (
                v.kind in ("TASK", "FETCH", "DELIVER")
                or (v.kind == "GO" and v.words[:1] and v.words[0] in _TAKE_GET and k + skip + 1 < len(out)
                    and _is_thing(out[k + skip + 1]))
            ):
                del out[k : k + skip]
                continue
        if t.kind in ("TASK", "FETCH", "DELIVER") and _negated(out, k):
            k += 1  # "never pick up the cup in A", "do not clean A": not "never enter A"
            continue
        if t.kind == "TASK":  # "clean the bedroom", "inspect A": a visit of the place
            out[k] = Terminal("VISIT", t.words)
            k += 1
            continue
        verb = t.kind in ("FETCH", "DELIVER") or (
            t.kind == "GO" and t.words[:1] and t.words[0] in _TAKE_GET and len(t.words) == 1
        )
        if not verb:
            k += 1
            continue
        j = k + 1
        while j < len(out) and _is_thing(out[j]) and out[j].words != ("back",):
            j += 1
        if j == k + 1 and t.kind == "GO":  # no thing: "take A to B" is a route, "get to A" a visit
            k += 1
            continue
        kind = "DELIVER" if t.kind == "GO" and t.words[0] in verb_forms("take") else t.kind
        nxt = out[j] if j < len(out) else None
        after = out[j + 1] if j + 1 < len(out) else None
        place = after is not None and after.kind == "REG" and after.mention is not None
        if nxt is not None and nxt.words == ("back",) and nxt.kind == "UNK" and kind == "DELIVER":
            out[k : j + 1] = [Terminal("GO", t.words), Terminal("BACK", ("back",))]
            k += 2
        elif nxt is not None and place and nxt.kind == "FROM" and kind == "DELIVER":
            out[k:j] = [Terminal("GO", t.words)]  # "bring the box from A to B"
            k += 1
        elif nxt is not None and place and (nxt.kind in ("IN", "FROM") or (nxt.kind == "TO" and kind == "DELIVER")):
            out[k : j + 1] = [Terminal("VISIT", t.words)]
            k += 1
        elif t.kind != "GO" and j > k + 1 and (nxt is None or nxt.kind in _CLAUSE_END):
            # no place: the task is done where the robot is
            start = k
            if start and out[start - 1].kind in ("COMMA", "AND", "THEN"):
                start -= 1
                if start and out[start - 1].kind == "COMMA":
                    start -= 1
            elif nxt is not None and nxt.kind in ("COMMA", "AND"):
                j += 1  # "pick up the cup and go to B"
            del out[start:j]
            k = start
        else:
            k = j
    return out


def _relative_clauses(terms: list[Terminal]) -> list[Terminal]:
    """A relative clause that only describes a place ("the kitchen where the fridge is",
    "the garage where the car is parked") is dropped: it holds words the lexicon does not
    know and nothing else but "be" and prepositions, and it ends the clause.  One with a
    place, a verb, a negation or a time word in it is left (and refused)."""
    out = list(terms)
    k = 1
    while k < len(out):
        if out[k].kind == "REL" and out[k - 1].kind == "REG" and out[k - 1].mention is not None:
            j = k + 1
            while j < len(out) and out[j].kind in ("UNK", "BE", "IN", "FROM"):
                j += 1
            if any(t.kind == "UNK" for t in out[k + 1 : j]) and (j == len(out) or out[j].kind in _CLAUSE_END):
                del out[k:j]
                continue
        k += 1
    return out


def _latest_destination(out: list[Terminal]) -> str | None:
    for k in range(len(out) - 1, -1, -1):
        if out[k].kind == "REG" and out[k].mention is not None and _goal_like(out[: k + 1]):
            return out[k].region
    return None


_GO_COME = frozenset(("go", "come"))
_TAKE_GET = frozenset(verb_forms("take") + verb_forms("get") + verb_forms("bring"))
_SUBJECT_AFTER = frozenset({"MUST", "MAY", "NOT", "NEVER", "ALWAYS", "EVENTUALLY"})
_VERBS = frozenset({"GO", "VISIT", "AVOID", "STAY", "LEAVE", "KEEP", "STOP", "PATROL", "BE", "FORBID"})
_CLAUSE_START = frozenset({"PERIOD", "COMMA", "AND", "THEN", "BUT", "UNTIL", "BEFORE", "AFTER", "ONCE",
                           "WHEN", "WHENEVER", "IF", "UNLESS", "ASLONGAS", "WHILE", "FINALLY", "FIRST"})


def _subject_pronoun(out: list[Terminal]) -> None:
    """Drop "it" where it is a clause's subject (the robot) rather than a place: at the
    start of a clause and followed by a verb or a modal and then a verb ("it must visit
    A", "until it reaches A").  "It must be avoided" keeps "it" (a passive's subject)."""
    k = 0
    while k < len(out):
        t = out[k]
        # after a fronted subordinate clause without a comma ("after you reach A it must
        # avoid B") the subject follows the clause's place, and a modal must follow it
        fronted = (
            k > 0 and out[k - 1].kind == "REG" and _in_subordinate(out[:k])
            and k + 1 < len(out) and out[k + 1].kind in _SUBJECT_AFTER
        )
        if t.kind in ("REG", "UNK") and t.mention is None and t.words == ("it",) and (
            k == 0 or out[k - 1].kind in _CLAUSE_START or fronted
        ):
            j = k + 1
            while j < len(out) and out[j].kind in _SUBJECT_AFTER:
                j += 1
            if j < len(out) and out[j].kind in _VERBS and out[j].kind != "BE":
                del out[k]
                continue
        k += 1


_RUN_ON_VERBS = frozenset({"GO", "VISIT", "AVOID", "STAY", "LEAVE", "KEEP"})
_RUN_ON_START = frozenset({"GO", "VISIT", "STAY", "KEEP", "PATROL"})


def _run_on(terms: list[Terminal]) -> list[Terminal]:
    """An imperative run on without punctuation ("go to A then go to B dont go to C", "go
    to A go to B", "go to A stay there"): after the object of a motion verb, "do not" /
    "never" + a verb, "avoid", a motion verb or a modal + a verb starts a new clause (a
    comma is put in, and a comma joins clauses as "and" does).  A subject ("A must not be entered") is not
    an object, and "A, then B" lists are left alone."""
    out: list[Terminal] = []
    for k, t in enumerate(terms):
        if k >= 2 and terms[k - 1].kind == "REG" and terms[k - 1].mention is not None:
            j = k - 1  # back over a list of places to the word before it
            while j >= 2 and terms[j - 1].kind in ("AND", "COMMA", "OR") and terms[j - 2].kind == "REG":
                j -= 2
            obj = j >= 1 and terms[j - 1].kind in _GOAL_BEFORE
            neg_verb = t.kind in ("NOT", "NEVER") and k + 1 < len(terms) and terms[k + 1].kind in _RUN_ON_VERBS
            # "go to A go to B", "go to A stay there": a new imperative run on without "and"
            # (not a gerund, "go to B using A", except "going / passing through A": the way to B)
            new_verb = (
                t.kind in _RUN_ON_START
                and not (
                    t.words
                    and t.words[0].endswith("ing")
                    and not (t.kind == "GO" and k + 1 < len(terms) and terms[k + 1].kind == "THRU")
                    and not (t.kind == "VISIT" and t.words[1:2] in (("through",), ("by",)))
                )
                and not (t.kind == "GO" and k + 1 < len(terms) and terms[k + 1].kind == "BACK")
            ) or (t.kind == "MUST" and k + 1 < len(terms) and terms[k + 1].kind in _RUN_ON_VERBS)
            if obj and (neg_verb or new_verb or t.kind == "AVOID"):
                out.append(Terminal("COMMA", ()))
        out.append(t)
    return out


def _comma_sequence(terms: list[Terminal]) -> list[Terminal]:
    """"Go to A, B, then C": places listed with commas only and closed by "then" are a
    sequence (the commas read as "then"), when they are the destinations of a motion verb
    or the sentence's start ("A, B, then C")."""
    out = list(terms)
    k = 0
    while k < len(out):
        if out[k].kind != "REG" or (k and out[k - 1].kind not in ("GO", "TO", "VISIT", "PERIOD")):
            k += 1
            continue
        j = k
        while j + 2 < len(out) and out[j + 1].kind == "COMMA" and out[j + 2].kind == "REG":
            j += 2
        nxt = j + 1
        if nxt < len(out) and out[nxt].kind == "COMMA":
            nxt += 1
        if j > k and nxt < len(out) and out[nxt].kind in ("THEN", "FINALLY"):
            for i in range(k + 1, j, 2):
                out[i] = Terminal("THEN", out[i].words)
        k = j + 1
    return out


_SUBORDINATORS = frozenset(
    {"UNTIL", "BEFORE", "AFTER", "ONCE", "WHEN", "WHENEVER", "IF", "UNLESS", "ASLONGAS", "WHILE", "WITHOUT", "BY"}
)
_CLAUSE_BOUNDARY = frozenset({"COMMA", "PERIOD", "AND", "THEN", "BUT", "FINALLY"})


def _in_subordinate(out: list[Terminal]) -> bool:
    """Whether the region just appended is inside a subordinate clause ("after visiting A")."""
    for t in reversed(out[:-1]):
        if t.kind in _CLAUSE_BOUNDARY:
            return False
        if t.kind in _SUBORDINATORS:
            return True
    return False


_GOAL_BEFORE = frozenset({"TO", "VISIT", "GO", "IN", "THRU", "BACK"})
_NEGATORS = frozenset({"NOT", "NEVER", "AVOID", "WITHOUT", "FORBIDDEN", "FORBID"})


def _goal_like(out: list[Terminal]) -> bool:
    """Whether the region just appended is a destination (an anaphor's antecedent): the
    object of a motion verb that no negation or avoidance governs."""
    if len(out) < 2 or out[-2].kind not in _GOAL_BEFORE:
        return False
    return not any(t.kind in _NEGATORS for t in out[-5:-1])


def _mention_region(m: Mention, previous: list[Terminal]) -> str | None:
    if len(m.regions) == 1:
        return m.regions[0]
    if m.kind == "headref":  # "the landmark": the latest mention of one of its regions
        for t in reversed(previous):
            if t.kind == "REG" and t.region in m.regions:
                return t.region
    return None


# ---------------------------------------------------------------------------------------
# 2. grammar
# ---------------------------------------------------------------------------------------
GRAMMAR = r"""
start: sent (PERIOD+ sent)* PERIOD*
sent: lead? clause link*
    | lead? bare bare_link*
lead: (THEN | FINALLY | AND | BUT | FIRST | ALSO) COMMA?
bare: TO? np mods
bare_link: conn_then clause      -> l_then
    | conn_then EVENTUALLY? TO? np mods -> l_ellip
    | conn_and EVENTUALLY TO? np mods -> l_ellip
    | COMMA? AND? ONLYTHEN clause  -> l_only_then
    | COMMA? AND? ONLYTHEN TO? np  -> l_only_then
    | conn_and clause            -> l_and
link: conn_and clause            -> l_and
    | COMMA? BUT? (NOT | NEVER) (TO | THRU)? np -> l_not
    | conn_and np (THEN | FINALLY) -> l_ellip_after
    | conn_then clause           -> l_then
    | conn_then EVENTUALLY? TO? np mods -> l_ellip
    | conn_and EVENTUALLY TO? np mods -> l_ellip
    | conn_then TO? np mods COMMA? sub -> l_ellip_sub
    | conn_and np ell_mod+       -> l_ellip_and
    | conn_and TO np mods        -> l_ellip_to
    | conn_and ALWAYS? IMMEDIATELY AFTER ev -> l_imm_always
    | conn_and ONLY IMMEDIATELY AFTER ev -> l_imm_only
    | conn_and (NEVER | NOT)? vverb np OTHERWISE -> l_otherwise
    | COMMA? SOIS np                           -> l_so
    | COMMA? BUT? NOT BEFORE ev                -> l_notbefore
    | COMMA? BUT? NOT UNTIL ev                 -> l_notbefore
    | COMMA? (AND | BUT)? vverb? ONLY num EVERY (COMMA? INORDER)? -> l_each
    | COMMA? AND? ONLYTHEN clause                -> l_only_then
    | COMMA? AND? ONLYTHEN TO? np                -> l_only_then
    | COMMA? (AND | BUT)? vverb? EVERY ONLY? num (COMMA? INORDER)? -> l_each
ell_mod: count | LAST -> m_last | FIRST -> m_first
conn_and: COMMA | AND | BUT | COMMA AND | COMMA BUT | AND BUT | COMMA? AND ALSO
conn_then: COMMA? AND? (THEN | FINALLY) COMMA? | COMMA? BUT THEN COMMA? | COMMA? AND? FOLLOWED

clause: core
      | sub COMMA? THEN? core                   -> fronted
      | core COMMA? sub                         -> trailing
      | core COMMA? sub COMMA? AND? ONLYTHEN    -> only_then

core: (premod COMMA?)* MUST? premod* act      -> c_act
    | MAY act                                   -> c_may
    | np pmod* BOTH? BE BOTH? pmod* pred mods   -> c_pass
    | vverb np ONTHEWAY? pmod* BE pmod* pred mods -> c_gerund
    | EVERY? vnoun np MUST? ALWAYS? EVENTUALLY? BE (IMMEDIATELY | EVENTUALLY)? FOLLOWED vnoun? np -> c_every
    | EVERY? vnoun np MUST? ALWAYS? BE FOLLOWED IMMEDIATELY BY vnoun? np -> c_every
    | IMMEDIATELY AFTER np COMES np             -> c_comes
    | NOT vnoun np BE pred                      -> c_no_visit
    | np COMES ONLY IMMEDIATELY AFTER np        -> c_comes_only
    | np COMES AFTER np                         -> c_comes_after
    | np COMES mod+                             -> c_comes_mod

premod: ALWAYS | EVENTUALLY | REPEAT | IMMEDIATELY | FIRST | ONLY
pmod: MUST | NOT | NEVER | ALWAYS | MAY
pred: AVOID -> p_avoid
    | LEAVE -> p_leave
    | FORBIDDEN -> p_avoid
    | VISIT -> p_visit
    | ALLOWED -> p_allow

act: posact
   | NEVER np mods                              -> a_never_np
   | FORBID posact                              -> a_forbid
   | NEITHER vverb REG NOR REG mods             -> a_neither
   | (NEVER | NOT) vverb REG NOR REG mods       -> a_neither
   | NOT posact                                 -> a_not
   | NEVER posact                               -> a_not
   | NOT EVER posact                            -> a_not

posact: vverb np mods                           -> a_visit
      | vverb np TO np mods                     -> a_route
      | GO mod TO np mods                       -> a_visit_adv
      | vverb np TO vverb np mods               -> a_route
      | vverb np ONTHEWAY TO np mods            -> a_route
      | GO FROM np TO np mods                   -> a_route
      | KEEP PATROL np mods                     -> a_patrol
      | BE IN np mods                           -> a_be
      | MAKE count vnoun np mods                -> a_make
      | MAKE num vnoun np mods                  -> a_make_n
      | ROUNDTRIP np mods                       -> a_roundtrip
      | vverb np ONLY? THRU np mods             -> a_route_after
      | vverb THRU np TO np mods                -> a_route
      | GO BACK mods                            -> a_return
      | AVOID np mods                           -> a_avoid
      | STAY IN? np mods                        -> a_stay
      | STAY mods                               -> a_stay_here
      | LEAVE np mods                           -> a_leave
      | LEAVE mods                              -> a_leave_here
      | KEEP vverb np mods                      -> a_patrol
      | PATROL np mods                          -> a_patrol
      | STOP vverb np mods                      -> a_stop
      | STOP PATROL np mods                     -> a_stop

vverb: GO TO | GO | VISIT | GO IN | GO BACK TO | GO THRU | VISIT TO | GO TO VISIT
vnoun: VISIT TO? | GO TO

mods: mod*
mod: count
   | COMMA? INORDER COMMA?                      -> m_inorder
   | COMMA? ANYORDER COMMA?                     -> m_anyorder
   | FIRST                                      -> m_first
   | LAST                                       -> m_last
   | ALWAYS                                     -> m_always
   | IMMEDIATELY AFTER?                         -> m_immediately
   | FINALLY                                    -> m_later
   | REPEAT                                     -> m_repeat
   | EVENTUALLY                                 -> m_eventually
   | THEN                                       -> m_later
   | ONTHEWAY                                   -> m_ontheway
   | EITHER                                     -> m_either
   | COMMA? vverb? EVERY ONLY? num              -> m_each
   | COMMA? vverb? ONLY num EVERY               -> m_each
   | AFTER                                      -> m_later

count: ATMOST num                               -> c_atmost
     | ATLEAST num                              -> c_atleast
     | EXACTLY num                              -> c_exactly
     | ONLY num                                 -> c_exactly
     | num ORMORE                               -> c_atleast
     | num ORFEWER                              -> c_atmost
     | num_times                                -> c_plain
     | num_times ATMOST                         -> c_atmost
     | num_times ATLEAST                        -> c_atleast
     | num_times EXACTLY NOMORENOLESS?          -> c_exactly
     | EXACTLY num NOMORENOLESS                 -> c_exactly
     | num_times NOMORENOLESS                   -> c_exactly
     | MORETHAN num                             -> c_more
     | FEWERTHAN num                            -> c_fewer
num: NUM TIMES? | ONCE
num_times: NUM TIMES | ONCE

sub: UNTIL ev                                   -> s_until
   | ASLONGAS NOT ev                            -> s_aslong
   | BEFORE ev                                  -> s_before
   | BEFORE EVER ev                             -> s_before_ever
   | NOT BEFORE ev                              -> s_notbefore
   | BUT NOT BEFORE ev                          -> s_notbefore
   | BUT? NOT UNTIL ev                          -> s_notbefore
   | AFTER ev                                   -> s_after
   | AFTER ev (conn_then np)+                   -> s_after_seq
   | ONLY AFTER ev                              -> s_only_after
   | BUT ONLY AFTER ev                          -> s_only_after
   | BUT? ONLY (ONCE | WHEN) ev                 -> s_only_after
   | ASLONGAS ev_core FIRST                     -> s_only_after
   | ONCE ev                                    -> s_after
   | IMMEDIATELY AFTER ev                       -> s_imm_after
   | ONLY IMMEDIATELY AFTER ev                  -> s_only_imm_after
   | IMMEDIATELY AFTER EVERY vnoun np           -> s_imm_whenever
   | WHENEVER ev                                -> s_whenever
   | AFTER EVERY vnoun np                       -> s_after_every
   | IF ev                                      -> s_if
   | UNLESS ev                                  -> s_unless
   | WITHOUT posact                             -> s_without
   | BY posact                                  -> s_by
   | WHILE act                                  -> s_while
   | AVOID np                                   -> s_avoiding
   | ONTHEWAY                                   -> s_ontheway
   | WHEN ev                                    -> s_if
   | WHEN posact                                -> s_when_while
   | ASLONGAS AVOID np                          -> s_avoiding
   | ONTHEWAY TO np                             -> s_ontheway_to
   | FROM ev                                    -> s_after
   | ASLONGAS NEVER posact                      -> s_while_never

ev: ev_core (FIRST | BEFORE | ONTHEWAY)?
ev_core: MUST? FIRST? vverb np
  | np BE? VISIT
  | np
  | BE? IN np
  | BE np

np: REG                                         -> np_one
  | START                                       -> np_start
  | REG (COMMA REG)* COMMA? AND REG             -> np_and
  | REG (COMMA REG)+                            -> np_and
  | BOTH REG COMMA? AND REG                     -> np_and
  | BOTH REG (COMMA REG)* COMMA? AND REG        -> np_and
  | REG (COMMA REG)* COMMA? OR REG              -> np_or
  | REG REG+ AND REG                            -> np_and
  | REG AND REG (AND REG)+                      -> np_and
  | REG REG+ OR REG                             -> np_or
  | EITHER REG (COMMA REG)* COMMA? OR REG       -> np_or
  | REG (OR REG)+                               -> np_or
  | EITHER REG (COMMA REG)+                     -> np_or
  | EITHER REG (COMMA REG)* COMMA? AND REG      -> np_or
  | NEITHER REG NOR REG                         -> np_nor
  | REG (COMMA REG)* COMMA? AND REG COMMA? OR REG -> np_mixed
  | REG (COMMA REG)* COMMA? OR REG COMMA? AND REG -> np_mixed

%declare GO TO THRU VISIT AVOID STAY IN LEAVE KEEP STOP PATROL NOT NEVER THEN FINALLY FIRST LAST
%declare UNTIL BEFORE AFTER ONCE WHENEVER IF UNLESS ASLONGAS WHILE WITHOUT MAY MUST BE ALWAYS
%declare REPEAT FORBIDDEN EVERY FOLLOWED IMMEDIATELY ATMOST ATLEAST EXACTLY ONLY MORETHAN
%declare FEWERTHAN ORMORE ORFEWER TIMES AND OR EITHER NEITHER NOR BOTH COMMA PERIOD BUT INORDER
%declare ANYORDER BACK ONLYTHEN REG NUM EVER WHEN EVENTUALLY ALSO ALLOWED START FROM BY FORBID
%declare CORRECTION MAKE ROUNDTRIP OTHERWISE COMES ONTHEWAY SOIS NOMORENOLESS
"""

_DECLARED = frozenset(
    re.findall(r"[A-Z]+", " ".join(ln for ln in GRAMMAR.splitlines() if ln.startswith("%declare")))
)


@lru_cache(maxsize=1)
def _parser() -> Lark:
    from lark import Lark

    return Lark(GRAMMAR, parser="earley", lexer=_token_lexer(), ambiguity="explicit", start="start")


def _token_lexer() -> type[Lexer]:
    from lark import Token
    from lark.lexer import Lexer

    class TokenLexer(Lexer):
        """Feeds the terminal sequence to Lark (``parse`` is given the list)."""

        def __init__(self, lexer_conf: object) -> None:
            pass

        # Lark hands a custom lexer the input given to ``parse``: here the terminals.
        def lex(self, data: Any, parser_state: Any = None) -> Iterator[Token]:
            for k, t in enumerate(data):
                yield Token(t.kind, str(k))

    return TokenLexer


# ---------------------------------------------------------------------------------------
# 3. meaning
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class NP:
    """Places joined by ``and`` / ``or`` / ``nor``."""

    op: str
    items: tuple[Formula, ...]

    def any(self) -> Formula:
        return disj(self.items)


@dataclass
class Act:
    """A verb phrase: what the robot does with places, before subordinate clauses."""

    kind: str  # visit, avoid, stay, leave, patrol, stop, return
    np: NP | None
    neg: bool = False
    mods: tuple[Mod, ...] = ()
    via: NP | None = None  # waypoint of "go to B through A"
    via_first: bool = True
    through: bool = False  # "go through A": a place on the way
    prohibit: bool = False  # "you are not allowed to": forbids, implies no later visit
    again: bool = False  # "return to A": a visit after an earlier one


@dataclass
class Sub:
    kind: str  # until, before, notbefore, after, imm_after, whenever, if, unless, without, while
    place: Formula | None = None
    act: Act | None = None
    state: bool = False  # "you are in X" (a state) rather than "you reach X" (an event)
    seq: list[Formula] | None = None  # "after visiting A and then B"
    immediate: bool = False  # "immediately after every visit to A"
    group: list[Formula] | None = None  # "once you have visited A and B": both, any order
    every_after: bool = False  # "after each visit to A", "following every visit to A"


@dataclass
class Task:
    """Stages of visits (each a list of goals, any order within a stage) and constraints."""

    stages: list[list[Formula]] = field(default_factory=list)
    immediate: list[bool] = field(default_factory=list)
    cons: list[Formula] = field(default_factory=list)
    avoid: list[Formula] = field(default_factory=list)  # places to avoid from now on
    stay: Formula | None = None  # stay in this place (from now on)
    stay_here: bool = False  # "and stay (there)": stay at the latest goal
    first: bool = False
    last: bool = False
    permits: list[tuple[Formula, Formula | None]] = field(default_factory=list)  # (place, from when)
    back: bool = False
    waypoint: bool = False  # "..., travelling through A": on the way to the goal before it
    anchor: Formula | None = None  # "avoid A until you reach B": B, where a "then" goes on
    resp: tuple[Formula, Formula] | None = None  # (a, b) of "b right after a": for "only then"
    counted: bool = False  # a count of visits ("A twice"): its place in a sequence is not kept
    once: Formula | None = None  # the place of "visit A exactly once" (the whole task)
    noreturn: tuple[Formula, Formula] | None = None  # "never return to A before B": (A, B)
    stay_until: tuple[Formula, Formula] | None = None  # "stay in A until B" (the whole task)


# modifiers a speaker may say twice with one meaning ("go straight to B right after",
# "always avoid A at all times", "eventually reach A at some point")
_REPEATABLE = frozenset({"immediately", "always", "eventually"})


def _mods(mods: tuple[Mod, ...]) -> tuple[set[str], tuple[str, int] | None, int | None]:
    flags: set[str] = set()
    mods = tuple(m for m in mods if m[0] not in ("later", "either", "ontheway"))  # "afterwards", "either"
    count = None
    each = None
    for m in mods:
        if m[0] == "count" and len(m) == 3:
            if count is not None:
                raise Reject("two counts")
            count = (m[1], m[2])
        elif m[0] == "each" and len(m) == 2:
            each = m[1]
        else:
            if m[0] in flags and m[0] not in _REPEATABLE:
                raise Reject("repeated modifier")
            flags.add(m[0])
    return flags, count, each


def _count_formula(a: Formula, mode: str, n: int) -> Formula:
    if mode == "atleast":
        return at_least(a, n)
    if mode == "atmost":
        return at_most(a, n)
    return exactly(a, n)


def _strictly_ordered(items: Sequence[Formula]) -> Formula:
    parts: list[Formula] = []
    for a, b in itertools.pairwise(items):
        parts.append(Until(Not(b), a))
        parts.append(Until(Not(a), Until(a, Until(Not(a), b))))
    parts.append(Finally(items[-1]))
    return conj(parts)


def act_task(act: Act, ctx: _Ctx) -> Task:
    """The task an act gives on its own (no subordinate clause)."""
    if act.neg and act.again:
        raise Reject("'never return to A': no re-entry, not no entry")
    if act.neg and ("ontheway",) in act.mods:
        raise Reject("'on the way' under a negation")  # "never return to A on the way to B"
    flags, count, each = _mods(act.mods)
    if "only" in flags:  # "only move inside A ...": read only with a clause it restricts
        raise Reject("'only' without a clause")
    t = Task(first="first" in flags, last="last" in flags)
    np = act.np
    if "eventually" in flags:
        if act.kind == "stay" and not act.neg and np is not None and not count and not each:
            # "eventually stay in A (forever)": reach-and-stay
            if (np.op == "and" and len(np.items) > 1) or flags - {"eventually", "always"}:
                raise Reject("eventually stay in several")
            return Task(stages=[[np.any()]], immediate=[False], stay_here=True)
        if act.kind != "visit" or act.neg:
            raise Reject("eventually + non-visit")
        flags.discard("eventually")
    if act.kind == "roundtrip":
        if act.neg or count or each or flags or np is None or np.op == "nor":
            raise Reject("modified round trip")
        goal = [np.any()] if np.op == "or" else list(np.items)
        t.stages = [goal, [ctx.start()]]
        t.immediate = [False, False]
        t.back = True
        return t
    if act.kind == "return":
        if act.neg or count or flags - {"first", "last", "immediately"}:
            raise Reject("modified return")
        t.stages.append([ctx.start()])
        t.immediate.append("immediately" in flags)
        t.back = True
        return t
    if act.kind in ("visit",) and not act.neg:
        assert np is not None
        if np.op == "nor":  # "visit neither A nor B"
            if flags or count or each:
                raise Reject("modified neither")
            t.avoid.extend(np.items)
            return t
        if "always" in flags and "repeat" not in flags:
            raise Reject("'always' with a visit: patrol or filler?")
        if "repeat" in flags:
            if count or each:
                raise Reject("repeat with a count")
            goals = [np.any()] if np.op == "or" else list(np.items)
            t.cons.extend(Globally(Finally(g)) for g in goals)
            return t
        if each is not None:
            if each != 1 or np.op != "and" or len(np.items) < 2 or "inorder" not in flags:
                raise Reject("'each' reading")
            t.cons.append(_strictly_ordered(np.items))
            return t
        if count is not None and count[0] == "more":  # "more than once"
            count = ("atleast", count[1] + 1)
        if count is not None and count[0] == "atleast" and count[1] == 1:
            count = None  # "at least once", "once": a plain visit, which keeps its place in a sequence
        if count is not None:
            mode, n = count
            if np.op == "or" or (np.op == "and" and len(np.items) > 1 and "inorder" in flags):
                raise Reject("count of a choice")
            for g in np.items:
                t.cons.append(_count_formula(g, mode, n))
            t.counted = True
            if mode == "exactly" and n == 1 and len(np.items) == 1 and not flags:
                t.once = np.items[0]
            return t
        if "last" in flags and len(np.items) > 1 and np.op == "and":
            raise Reject("'last' after a list")
        if np.op == "or":
            stages = [[np.any()]]
        elif "inorder" in flags:
            stages = [[g] for g in np.items]
        else:
            stages = [list(np.items)]
        if act.via is not None:
            via = [[act.via.any()]] if act.via.op == "or" else [[g] for g in act.via.items]
            stages = via + stages if act.via_first else stages + via
        t.stages = stages
        t.immediate = [False] * len(stages)
        t.waypoint = act.through and act.via is None and not flags and len(stages) == 1
        if "immediately" in flags:
            t.immediate[0] = True
        return t
    if act.kind == "visit" and act.neg and act.via is not None:
        # "do not go through A to B": the negation scopes over the way, B is still the goal
        if flags or count or each or np is None or np.op == "nor":
            raise Reject("modified negated route")
        t.stages = [[np.any()] if np.op == "or" else list(np.items)]
        t.immediate = [False]
        t.avoid.extend(act.via.items)
        return t
    if (act.kind == "visit" and act.neg) or (act.kind == "avoid" and not act.neg):
        assert np is not None
        if flags - {"always", "first"} or each:
            raise Reject("modified avoidance")
        if count is not None:
            mode, n = count
            if act.kind == "visit" and mode == "more":  # "do not visit A more than twice"
                t.cons.extend(at_most(g, n) for g in np.items)
                return t
            raise Reject("negated count")
        t.avoid.extend(np.items)
        return t
    if (act.kind == "stay" and not act.neg) or (act.kind == "leave" and act.neg):
        if count or each or flags - {"always"}:
            raise Reject("modified stay")
        if np is None:
            t.stay_here = True
        elif np.op == "and" and len(np.items) > 1:
            raise Reject("stay in several places")
        else:
            t.stay = np.any()
        return t
    if (act.kind == "patrol" and not act.neg) or (act.kind == "stop" and act.neg):
        assert np is not None
        if count or each or flags - {"always", "repeat"}:
            raise Reject("modified patrol")
        goals = [np.any()] if np.op == "or" else list(np.items)
        t.cons.extend(Globally(Finally(g)) for g in goals)
        return t
    raise Reject(f"no task reading of {act.kind} (negated={act.neg})")


def _reach_stay(t: Task) -> bool:
    """Whether a task is only "reach A and stay there"."""
    return (
        t.stay_here
        and len(t.stages) == 1
        and len(t.stages[0]) == 1
        and not (t.cons or t.avoid or t.permits or t.first or t.last or t.back)
        and t.stay is None
    )


def _single(t: Task) -> Formula:
    goals = [g for s in t.stages for g in s]
    if len(goals) != 1 or t.cons or t.avoid:
        raise Reject("not one goal")
    return goals[0]


def attach(sub: Sub, act: Act, ctx: _Ctx) -> Task:
    """The task of an act under a subordinate clause (fronted or trailing)."""
    k = sub.kind
    if act.neg and act.again and act.kind == "visit" and act.np is not None and not act.mods:
        # "never return to A on the way to B", "do not go back to A before reaching B"
        b: Formula | None = None
        if k == "before" and sub.group is None and not sub.state:
            b = sub.place
        elif k == "while" and sub.act is not None and sub.act.kind == "visit" and not sub.act.neg:
            b_np = sub.act.np
            if b_np is not None and b_np.op == "and" and len(b_np.items) == 1 and not sub.act.mods:
                b = b_np.items[0]
        if b is not None and act.np.op == "and" and len(act.np.items) == 1 and act.np.items[0] != b:
            a = act.np.items[0]
            return Task(cons=[_no_return(a, b)], noreturn=(a, b))
    if k == "ontheway":  # "go to B; on the way, avoid A": A is avoided throughout
        base = act_task(act, ctx)
        if base.stages or base.stay is not None or base.stay_here or not base.avoid:
            raise Reject("'on the way' with a goal")
        return base
    if k == "by":  # "enter B by going through A": the means come first
        assert sub.act is not None
        side = act_task(sub.act, ctx)
        main = act_task(act, ctx)
        if sub.act.kind != "visit" or sub.act.neg or side.cons or side.avoid or not main.stages:
            raise Reject("by + non-visit")
        main.stages = [list(s) for s in side.stages] + main.stages
        main.immediate = [False] * len(side.stages) + main.immediate
        return main
    if k in ("without", "while"):
        assert sub.act is not None
        leaving = sub.act.kind == "leave" and not sub.act.neg and k == "without"
        if k == "without" and ("first",) in sub.act.mods:
            # "go to B without visiting A first": A not before B
            side_np = sub.act.np
            main = act_task(act, ctx)
            if (
                sub.act.kind != "visit"
                or sub.act.neg
                or side_np is None
                or side_np.op == "nor"
                or len(sub.act.mods) != 1
                or len(main.stages) != 1
                or len(main.stages[0]) != 1
                or main.cons
                or main.avoid
            ):
                raise Reject("'without ... first' without one goal")
            g = main.stages[0][0]
            main.cons = [Until(Not(b), g) for b in side_np.items]
            return main
        if k == "without" and ("always",) in sub.act.mods:  # "without entering A at any point"
            sub.act.mods = tuple(m for m in sub.act.mods if m != ("always",))
        side = Task() if leaving else act_task(sub.act, ctx)
        if k == "without":
            if sub.act.kind == "leave" and not sub.act.neg and sub.act.np is not None:
                side = Task(stay=sub.act.np.any())  # "without leaving A": stay in A
            elif sub.act.kind != "visit" or sub.act.neg or side.cons:
                raise Reject("without + non-visit")
            elif not side.stages:
                raise Reject("without + no place")
            else:
                side = Task(avoid=[g for s in side.stages for g in s])
        main = act_task(act, ctx)
        if side.stages or side.stay_here:  # "avoid A while going to B": B is a goal
            if main.stages or main.stay_here or side.stay_here:
                raise Reject("two goals in one clause")
            return _combine(side, main, then=False, ctx=ctx)
        return _combine(main, side, then=False, ctx=ctx)
    flags, count, each = _mods(act.mods)
    if sub.group is not None:  # "once you have visited A and B, go to C"; "A before B and C"
        base = act_task(act, ctx)
        if not (act.kind == "visit" and not act.neg and base.stages and not base.cons):
            raise Reject("several places")
        if k == "after":
            base.stages = [list(sub.group), *base.stages]
            base.immediate = [False, *base.immediate]
        else:
            base.stages = [*base.stages, list(sub.group)]
            base.immediate = [*base.immediate, False]
        return base
    p = sub.place
    assert p is not None
    if "only" in flags:  # "only enter B after visiting A"
        imm = k == "imm_after" or (k == "after" and "immediately" in flags)
        if k not in ("after", "imm_after"):
            raise Reject("'only' with this clause")
        drop = {("only",), ("immediately",)} if imm else {("only",)}
        kept = tuple(m for m in act.mods if m not in drop)
        act = Act(act.kind, act.np, act.neg, kept, act.via, act.via_first)
        # "only go to B right after A": B comes only right after A
        return attach(Sub("only_imm_after" if imm else "only_after", place=p, state=sub.state), act, ctx)
    if "always" in flags and k in ("after", "imm_after") and act.kind == "visit" and not act.neg:
        # "always go to B after you visit A", "never fail to go to B after A": a response;
        # "always go to B right after A": an immediate one
        imm = k == "imm_after" or "immediately" in flags
        rest = tuple(m for m in act.mods if m not in (("always",), ("immediately",)))
        g = _single(act_task(Act("visit", act.np, False, rest), ctx))
        return Task(cons=[Globally(Implies(p, Next(g) if imm else Finally(g)))], resp=(p, g) if imm else None)
    base = act_task(act, ctx)
    goal_kind = (
        act.kind == "visit" and not act.neg and not count and not each and not (flags & {"always", "repeat"})
    )
    avoid_kind = bool(base.avoid) and not base.stages and not base.cons
    stay_kind = base.stay is not None or base.stay_here
    if k in ("until", "aslong"):
        if avoid_kind:
            f = Until(Not(disj(base.avoid)), p)
            if act.kind == "visit" and k == "until" and not act.prohibit:
                # "do not visit B until A" (trailing or fronted): B is visited, after A;
                # "as long as you have not visited A" and "you are not allowed to" only forbid
                f = conj([f] + [Finally(g) for g in base.avoid])
            return Task(cons=[f], anchor=p)
        if stay_kind:
            s = base.stay if base.stay is not None else ctx.here()
            return Task(cons=[Until(s, p)], anchor=p, stay_until=(s, p))
        raise Reject("until with a visit")
    if k == "before":
        if base.once is not None and not sub.state and base.once != p:
            # "visit A exactly once before going to B": one entry into A before B
            return Task(stages=[[base.once], [p]], immediate=[False, False], cons=[_no_return(base.once, p)])
        if goal_kind:
            base.stages = [*base.stages, [p]]
            base.immediate = [*base.immediate, False]
            return base
        if avoid_kind:
            f = Until(Not(disj(base.avoid)), p)
            if act.kind == "visit":
                f = conj([f] + [Finally(g) for g in base.avoid])
            return Task(cons=[f])
        raise Reject("before")
    if k == "before_ever":  # "visit A before you ever enter B": B not before A
        if goal_kind:
            g = _single(base)
            return Task(cons=[Until(Not(p), g)])
        raise Reject("before ever")
    if k == "only_imm_after":  # "enter B only directly after A": B comes only right after A
        if goal_kind:
            g = _single(base)
            return Task(cons=[Globally(Implies(Next(g), p))], resp=(p, g))
        raise Reject("only right after")
    if k in ("only_after", "notbefore") and _reach_stay(base):
        # "eventually stay in B forever, but only after visiting A": B not before A
        g = base.stages[0][0]
        if g == p:
            raise Reject("'A, but not before A'")
        base.cons = [*base.cons, Until(Not(g), p)]
        return base
    if k == "only_after":  # "go to B, but only after you have visited A"
        if goal_kind:
            goals = [g for s in base.stages for g in s]
            return Task(
                stages=[[p], *base.stages],
                immediate=[False, *base.immediate],
                cons=[Until(Not(g), p) for g in goals],
            )
        raise Reject("only after")
    if k == "notbefore":
        if goal_kind:
            goals = [g for s in base.stages for g in s]
            return Task(cons=[conj([Until(Not(g), p) for g in goals] + [Finally(g) for g in goals])])
        raise Reject("not before")
    if sub.seq is not None:
        if not goal_kind or k != "after":
            raise Reject("after a sequence")
        base.stages = [[q] for q in sub.seq] + base.stages
        base.immediate = [False] * len(sub.seq) + base.immediate
        return base
    if k in ("after", "imm_after"):
        if goal_kind and any(p in s for s in base.stages):
            raise Reject("visit A after visiting A")
        if goal_kind:
            imm = k == "imm_after" or "immediately" in flags
            if imm and len(base.stages) != 1:
                raise Reject("immediately after several")
            base.stages = [[p], *base.stages]
            base.immediate = [False, imm, *base.immediate[1:]]
            return base
        if avoid_kind and k == "after":
            return Task(cons=[Globally(Implies(p, Globally(Not(g)))) for g in base.avoid])
        if stay_kind and k == "after":
            s = base.stay if base.stay is not None else p
            if s == p and sub.state:  # "once you are in A, do not leave it": a condition
                return Task(cons=[Globally(Implies(p, Globally(p)))])
            if s == p:
                return Task(stages=[[p]], immediate=[False], stay_here=True)
            return Task(cons=[Globally(Implies(p, Globally(s)))])
        raise Reject("after")
    if k in ("whenever", "if"):
        if goal_kind:
            g = _single(base)
            imm = "immediately" in flags or sub.immediate
            nxt = Next(g) if imm else Finally(g)
            return Task(cons=[Globally(Implies(p, nxt))], resp=(p, g) if imm else None)
        if stay_kind and (base.stay is None or base.stay == p) and sub.state:
            return Task(cons=[Globally(Implies(p, Globally(p)))])
        if avoid_kind and (k == "if" or sub.every_after) and not sub.state:
            return Task(cons=[Globally(Implies(p, Globally(Not(g)))) for g in base.avoid])
        raise Reject("condition")
    if k == "unless":
        if avoid_kind and not sub.state:
            return Task(cons=[WeakUntil(Not(disj(base.avoid)), p)])
        if base.stay is not None and not sub.state:  # "stay in A unless you reach B"
            return Task(cons=[WeakUntil(base.stay, p)])
        raise Reject("unless")
    raise Reject(k)


def _no_return(a: Formula, b: Formula) -> Formula:
    """One entry into ``a`` at most before ``b``, and ``b``: no return to ``a`` before ``b``."""
    return Until(Not(a), Until(a, Until(Not(a), b)))


def _combine(t1: Task, t2: Task, then: bool, ctx: _Ctx) -> Task:
    """``t1`` and then ``t2`` (clauses joined by "and", "then", commas or sentences)."""
    if t1.noreturn is not None or t2.noreturn is not None:
        # "visit A, then B, and never return to A on the way to B": read only with a
        # sequence that visits A before B; until one is met the clause is carried along
        if t1.noreturn is not None and t2.noreturn is not None:
            raise Reject("two 'never return' clauses")
        nr = t1.noreturn or t2.noreturn
        assert nr is not None
        other = t1 if t2.noreturn is not None else t2
        left: tuple[Formula, Formula] | None = nr
        if other.stages:
            a, b = nr
            goals = [st[0] for st in other.stages if len(st) == 1]
            if len(goals) != len(other.stages) or a not in goals or b not in goals or goals.index(a) > goals.index(b):
                raise Reject("'never return to A before B' without a visit to A before B")
            left = None
        out = _combine(replace(t1, noreturn=None), replace(t2, noreturn=None), then, ctx)
        out.noreturn = left
        return out
    if t2.stay_until is not None and t1.stages:
        s, p = t2.stay_until
        last = t1.stages[-1]
        if len(last) == 1 and last[0] == s:
            # "go to A and stay there until B": A is held from its entry until B
            if len(t1.stages) != 1 or t1.cons or t1.avoid or t1.stay is not None or t1.stay_here or t1.permits:
                raise Reject("'stay there until' after a sequence")
            return Task(cons=[Finally(conj([s, Until(s, p)]))], anchor=p)
        if then:  # "go to C, then stay in A until B": from C on
            raise Reject("'then stay in A until B' after a goal")
    if (
        then
        and t1.once is not None
        and len(t2.stages) == 1
        and t2.stages[0] != [t1.once]
        and len(t2.stages[0]) == 1
        and not (t2.counted or t2.cons or t2.avoid or t2.stay is not None or t2.stay_here or t2.permits)
        and not (t2.first or t2.last or t2.back or any(t2.immediate) or t2.waypoint)
    ):
        # "visit A exactly once, then B": one entry into A before B, as in "A, then B,
        # each only once" (the count is of the visits before the next place)
        a, b = t1.once, t2.stages[0][0]
        return Task(stages=[[a], [b]], immediate=[False, False], cons=[_no_return(a, b)])
    if then and (t1.counted or t2.counted) and (t1.stages or t2.stages or (t1.counted and t2.counted)):
        raise Reject("'then' with a count of visits: the order of the counted visits is not kept")
    out = Task(
        stages=[list(s) for s in t1.stages],
        immediate=list(t1.immediate),
        cons=list(t1.cons),
        avoid=list(t1.avoid),
        stay=t1.stay,
        stay_here=t1.stay_here,
        permits=t1.permits
        + [
            (
                g,
                c
                if c is not None or not (then and t1.stages and len(t1.stages[-1]) == 1)
                else t1.stages[-1][0],
            )
            for g, c in t2.permits
        ],
        back=t1.back or t2.back,
    )
    if (
        not then
        and t1.stages
        and len(t2.stages) > 1
        and t2.stages[-1] == t1.stages[-1]
        and not (t2.cons or t2.avoid or t2.stay is not None or t2.stay_here)
    ):
        # "go to B, but only go through A to get there": the route to the same goal
        out.stages = out.stages[:-1] + [list(x) for x in t2.stages]
        out.immediate = out.immediate[:-1] + list(t2.immediate)
        return out
    if out.stay is not None or out.stay_here:
        if t2.stages:  # "stay in A and go to B": A holds throughout
            if out.stay_here or out.stay is None:
                raise Reject("stay here, then more")
            out.cons.append(Globally(out.stay))
            out.stay = None
        elif t2.stay is not None or t2.stay_here:
            raise Reject("two stays")
    out.resp = t2.resp or t1.resp
    if t2.last and t2.stages:  # "C has to be visited last"
        late = {g for s in t2.stages for g in s}
        out.stages = [[g for g in s if g not in late] for s in out.stages]
        out.immediate = [imm for s, imm in zip(out.stages, out.immediate, strict=True) if s]
        out.stages = [s for s in out.stages if s]
    if then and t1.anchor is not None and not t1.stages and t2.stages:
        # "avoid A until you reach B, then go to C": C after B
        out.stages = [[t1.anchor]]
        out.immediate = [False]
    if t2.waypoint and not then and out.stages and not t2.cons and not t2.avoid:
        # "go to B and make sure to go through A", "move to B, travelling through A"
        out.stages = out.stages[:-1] + [list(s) for s in t2.stages] + out.stages[-1:]
        out.immediate = [*out.immediate[:-1], False, *out.immediate[-1:]]
        return out
    if t2.first and t2.avoid and not t2.stages:
        # "visit A, and keep out of B before that": B not before A; "reach A, then B;
        # never reach B first": B not before the goal before it
        goals = [st[0] for st in t1.stages if len(st) == 1]
        if len(goals) != len(t1.stages) or not goals:
            raise Reject("'before that' without one goal per stage")
        for g in t2.avoid:
            anchor = goals[-1] if goals[-1] != g else (goals[-2] if len(goals) > 1 else None)
            if anchor is None or anchor == g:
                raise Reject("'first' with nothing before")
            out.cons.append(Until(Not(g), anchor))
        out.cons += t2.cons
        return out
    if t2.first and out.stages:  # "..., but go to A first"
        out.stages = [list(s) for s in t2.stages] + out.stages
        out.immediate = list(t2.immediate) + out.immediate
    else:
        out.stages += [list(s) for s in t2.stages]
        out.immediate += list(t2.immediate)
    out.cons += t2.cons
    if t2.avoid:
        if then and t1.stages and not t2.stages:  # "go to A, then avoid B": from A on
            last = t1.stages[-1]
            if len(last) != 1:
                raise Reject("scoped avoidance after several")
            out.cons += [Globally(Implies(last[0], Globally(Not(g)))) for g in t2.avoid]
        else:
            out.avoid += t2.avoid
    if t2.stay is not None or t2.stay_here:
        if t1.stages:
            last = out.stages[-1] if out.stages else []
            stay = t2.stay
            if t2.stay_here or (len(last) == 1 and last[0] == stay):
                if len(last) != 1:
                    raise Reject("stay after several goals")
                out.stay_here = True
            elif stay is None:  # not reached: without stay_here, t2 has a place to stay in
                raise Reject("stay with no place")
            elif then:  # "go to A, then stay in B"
                out.stages.append([stay])
                out.immediate.append(False)
                out.stay_here = True
            else:  # "go to A and remain within B", "go to A while staying in B"
                out.cons.append(Globally(stay))
        elif out.stages:
            raise Reject("stay")
        else:
            out.stay, out.stay_here = t2.stay, t2.stay_here
    return out


def _parallel(t1: Task, t2: Task) -> Task:
    """``t1`` and ``t2`` in any order ("and also")."""
    for t in (t1, t2):
        if t.stay is not None or t.stay_here or t.first or t.last or t.anchor is not None:
            raise Reject("'and also' with a stay")
    if t1.stages and t2.stages and (len(t1.stages) > 1 or len(t2.stages) > 1):
        raise Reject("'and also' between sequences")
    stages = [t1.stages[0] + t2.stages[0]] if t1.stages and t2.stages else (t1.stages or t2.stages)
    return Task(
        stages=[list(s) for s in stages],
        immediate=[False] * len(stages),
        cons=t1.cons + t2.cons,
        avoid=t1.avoid + t2.avoid,
        permits=t1.permits + t2.permits,
        back=t1.back or t2.back,
    )


def task_formula(t: Task, ctx: _Ctx) -> Formula:
    if t.noreturn is not None:
        raise Reject("'never return to A' before any visit to A")
    parts: list[Formula] = []
    if t.stay_here and not t.stages:
        raise Reject("stay where?")
    if t.stages:
        parts.append(sequence(t.stages, stay_last=t.stay_here, immediate=t.immediate))
    if t.stay is not None:
        parts.append(Globally(t.stay))
    parts += t.cons
    parts += [Globally(Not(g)) for g in t.avoid]
    if not parts:
        raise Reject("no requirement")
    return conj(parts)


# ---------------------------------------------------------------------------------------
# derivation -> meaning
# ---------------------------------------------------------------------------------------
class _Ctx:
    def __init__(self, terms: list[Terminal], start_region: str | None) -> None:
        self.terms = terms
        self.start_region = start_region
        self._here: Formula | None = None

    def start(self) -> Formula:
        if self.start_region is None:
            raise NoStartRegion()
        return Ap(self.start_region)

    def here(self) -> Formula:
        raise Reject("stay with no place")


class NoStartRegion(Reject):
    pass


def _tok(ctx: _Ctx, tok: Token | Tree[Token]) -> Terminal:
    # A token's value is its position in the terminal sequence (see _token_lexer).
    return ctx.terms[int(cast("Token", tok))]


def _region(ctx: _Ctx, tok: Token | Tree[Token]) -> str:
    """The region a ``REG`` terminal names."""
    region = _tok(ctx, tok).region
    if region is None:
        raise Reject("a place with no region")
    return region


def _tree(child: Token | Tree[Token]) -> Tree[Token]:
    """A child the grammar makes a subtree (Lark types every child as a token or a tree)."""
    return cast("Tree[Token]", child)


def _leaf(child: Token | Tree[Token]) -> Token:
    """A child the grammar makes a terminal."""
    return cast("Token", child)


def _children(tree: Tree[Token]) -> tuple[list[Tree[Token]], list[Token]]:
    from lark import Token, Tree

    return [c for c in tree.children if isinstance(c, Tree)], [
        c for c in tree.children if isinstance(c, Token)
    ]


def _np(tree: Tree[Token], ctx: _Ctx) -> NP:
    if tree.data == "np_start":
        return NP("and", (ctx.start(),))
    if tree.data == "np_mixed":  # "A and B or C": which binds first is not said
        raise AmbiguousPhrase(" ".join(w for c in tree.children for w in _tok(ctx, c).words))
    regs = tuple(Ap(_region(ctx, c)) for c in tree.children if getattr(c, "type", None) == "REG")
    if len(set(regs)) != len(regs):
        raise Reject("repeated place in a list")
    op = {"np_one": "and", "np_and": "and", "np_or": "or", "np_nor": "nor"}[tree.data]
    return NP(op, regs)


def _num(tree: Tree[Token], ctx: _Ctx) -> int:
    for c in tree.children:
        if getattr(c, "type", None) == "NUM":
            return int(_tok(ctx, c).value or 0)
        if getattr(c, "type", None) == "ONCE":
            return 1
    raise Reject("number")


def _mods_of(tree: Tree[Token], ctx: _Ctx) -> tuple[Mod, ...]:
    out: list[Mod] = []
    for child in tree.children:
        m = _tree(child)
        if m.data == "m_each":
            num = _tree(next(c for c in m.children if getattr(c, "data", None) == "num"))
            out.append(("each", _num(num, ctx)))
            continue
        if m.data == "mod":  # a count
            c = _tree(m.children[0])
            n = 0
            single = False
            for ch in c.children:
                if getattr(ch, "data", None) in ("num", "num_times"):
                    n = _num(_tree(ch), ctx)
                    single = single or any(
                        "single" in _tok(ctx, t).words for t in _tree(ch).children if getattr(t, "type", None)
                    )
            mode = {
                "c_atmost": "atmost",
                "c_atleast": "atleast",
                "c_exactly": "exactly",
                "c_plain": "atleast",
                "c_more": "more",
                "c_fewer": "fewer",
            }[c.data]
            if c.data == "c_plain" and single:
                # "a single time" says the count ("one time", "once" are plain visits)
                mode = "exactly"
            if mode == "more":
                out.append(("count", "more", n))
                continue
            if mode == "fewer":
                mode, n = "atmost", n - 1
            if n <= 0:  # "at least zero times", "at most 0 times", "fewer than once"
                raise ZeroCount(n)
            out.append(("count", mode, n))
            continue
        out.append((m.data[2:],))
    return tuple(out)


class SeveralPlaces(Reject):
    """An event clause naming several places ("once you have visited A and B")."""

    def __init__(self, np: NP) -> None:
        super().__init__("several places in a condition")
        self.np = np


class AmbiguousPhrase(Exception):
    """A phrase whose grouping English leaves open ("g1 and g2 or g3")."""


class ZeroCount(Exception):
    """A count of visits below one ("visit A zero times")."""


def _posact(tree: Tree[Token], ctx: _Ctx, neg: bool = False) -> Act:
    from lark import Tree

    sub, _toks = _children(tree)
    nps = [_np(c, ctx) for c in sub if c.data.startswith("np_")]
    mods = next((_mods_of(c, ctx) for c in sub if c.data == "mods"), ())
    d = tree.data
    back = any(t.type == "BACK" for c in sub if c.data == "vverb" for t in _children(c)[1])
    if d == "a_visit":
        vv = next(c for c in sub if c.data == "vverb")
        through = any(
            t.type == "THRU" or (t.type == "VISIT" and _tok(ctx, t).words[1:2] in (("through",), ("by",)))
            for t in _children(vv)[1]
        )  # "going through A", "passing through A", "passing by A": a place on the way
        act = Act("visit", nps[0], neg, mods, through=through)
        act.again = back
        return act
    if d == "a_visit_adv":  # "go first to A", "go then to B"
        adv = _mods_of(Tree("mods", [c for c in sub if c.data != "mods" and not c.data.startswith("np_")]), ctx)
        return Act("visit", nps[0], neg, adv + mods)
    if d == "a_route_after":  # go to B through A
        return Act("visit", nps[0], neg, mods, via=nps[1], via_first=True)
    if d == "a_route":  # go through A to B, go via A to B, go from A to B
        act = Act("visit", nps[1], neg, mods, via=nps[0], via_first=True)
        act.again = back
        return act
    if d == "a_roundtrip":  # "make a round trip to A": there and back
        return Act("roundtrip", nps[0], neg, mods)
    if d == "a_make":  # "make at least two visits to A"
        count = next(c for c in sub if c.data in ("count",) or c.data.startswith("c_"))
        extra = _mods_of(Tree("mods", [Tree("mod", [count])]), ctx)
        return Act("visit", nps[0], neg, extra + mods)
    if d == "a_make_n":  # "make two visits to A": as "visit A twice"
        n = _num(next(c for c in sub if c.data == "num"), ctx)
        if n <= 0:
            raise ZeroCount(n)
        return Act("visit", nps[0], neg, ((("count", "atleast", n),) if n > 1 else ()) + mods)
    if d == "a_be":  # "be in A at the next step" (an entry), "always be in A" (a state)
        if any(m == ("immediately",) for m in mods):
            return Act("visit", nps[0], neg, mods)
        return Act("stay", nps[0], neg, mods)
    if d == "a_return":
        return Act("return", None, neg, mods)
    if d == "a_avoid":
        return Act("avoid", nps[0], neg, mods)
    if d == "a_stay":
        return Act("stay", nps[0], neg, mods)
    if d == "a_stay_here":
        return Act("stay", None, neg, mods)
    if d == "a_leave":
        return Act("leave", nps[0], neg, mods)
    if d == "a_leave_here":
        return Act("leave", None, neg, mods)
    if d == "a_patrol":
        return Act("patrol", nps[0], neg, mods)
    if d == "a_stop":
        return Act("stop", nps[0], neg, mods)
    raise Reject(d)


def _act(tree: Tree[Token], ctx: _Ctx) -> Act:
    from lark import Tree

    if tree.data == "a_never_np":  # "after A, never B"
        sub, _ = _children(tree)
        mods = next((_mods_of(c, ctx) for c in sub if c.data == "mods"), ())
        return Act("visit", _np(sub[0], ctx), True, mods)
    if tree.data == "a_neither":  # "neither enter A nor B"
        regs = tuple(Ap(_region(ctx, c)) for c in tree.children if getattr(c, "type", None) == "REG")
        mods = next((_mods_of(c, ctx) for c in tree.children if isinstance(c, Tree) and c.data == "mods"), ())
        return Act("visit", NP("and", regs), True, mods)
    if tree.data == "a_forbid":  # "you are not allowed to enter A": a prohibition only
        act = _posact(next(c for c in tree.children if isinstance(c, Tree)), ctx, neg=True)
        act.prohibit = True
        return act
    if tree.data == "a_not":
        inner = next(c for c in tree.children if isinstance(c, Tree))
        return _posact(inner, ctx, neg=True)
    inner = next(c for c in tree.children if isinstance(c, Tree))
    return _posact(inner, ctx)


def _ev(tree: Tree[Token], ctx: _Ctx) -> tuple[Formula, bool]:
    tree = _tree(next(c for c in tree.children if getattr(c, "data", None) == "ev_core"))
    sub, toks = _children(tree)
    nps = [_np(c, ctx) for c in sub if c.data.startswith("np_")]
    np = nps[0]
    if np.op == "nor":
        raise Reject("neither in a condition")
    if np.op == "and" and len(np.items) > 1:
        raise SeveralPlaces(np)
    types = [t.type for t in toks]
    state = "IN" in types or (bool(types) and types[0] == "BE" and "VISIT" not in types)
    return np.any(), state


def _first_token(tree: Tree[Token]) -> Token | None:
    """The leftmost terminal of a derivation."""
    for c in tree.children:
        if hasattr(c, "type"):
            return cast("Token", c)
        t = _first_token(c)
        if t is not None:
            return t
    return None


def _sub(tree: Tree[Token], ctx: _Ctx) -> Sub:
    kind = tree.data[2:]
    sub, _ = _children(tree)
    if kind in ("without", "by"):
        return Sub(kind, act=_posact(sub[0], ctx))
    if kind == "ontheway":
        return Sub("ontheway")
    if kind == "ontheway_to":  # "on your way to B, avoid A": while going to B
        return Sub("while", act=Act("visit", _np(sub[0], ctx)))
    if kind == "while_never":  # "go to B as long as you never enter A"
        return Sub("while", act=_posact(sub[0], ctx, neg=True))
    if kind == "avoiding":  # "go to B, avoiding A"
        return Sub("while", act=Act("avoid", _np(sub[0], ctx)))
    if kind == "when_while":  # "when going to B": while; "when you have visited B" is no "while"
        first = _first_token(sub[0])
        if first is None or not _tok(ctx, first).words or not _tok(ctx, first).words[0].endswith("ing"):
            raise Reject("when + a finite verb is not 'while'")
        return Sub("while", act=_posact(sub[0], ctx))
    if kind == "while":
        if sub[0].data in ("act", "a_not", "a_never_np", "a_forbid"):
            return Sub(kind, act=_act(sub[0], ctx))
        return Sub(kind, act=_posact(sub[0], ctx))
    ev = [c for c in sub if c.data == "ev"]
    if not ev and any(c.data == "ev_core" for c in sub):  # "as long as you have been to A first"
        from lark import Tree

        ev = [Tree("ev", [next(c for c in sub if c.data == "ev_core")])]
    if kind == "after_every":  # "after each visit to A": whenever A, from then on
        p = _np(next(c for c in sub if c.data.startswith("np_")), ctx).any()
        return Sub("whenever", place=p, every_after=True)
    if kind == "imm_whenever":
        p = _np(next(c for c in sub if c.data.startswith("np_")), ctx).any()
        return Sub("whenever", place=p, immediate=True)
    if kind == "after_seq":
        p, state = _ev(ev[0], ctx)
        rest = [_np(c, ctx) for c in sub if c.data.startswith("np_")]
        if state or any(n.op == "nor" or (n.op == "and" and len(n.items) > 1) for n in rest):
            raise Reject("after a sequence of states")
        return Sub("after", place=p, seq=[p] + [n.any() for n in rest])
    if ev:
        try:
            p, state = _ev(ev[0], ctx)
        except SeveralPlaces as sp:
            if kind not in ("after", "before"):
                raise
            return Sub(kind, place=None, group=list(sp.np.items))
    else:  # after every visit to X
        p, state = _np(next(c for c in sub if c.data.startswith("np_")), ctx).any(), False
        kind = "whenever"
    return Sub(kind, place=p, state=state)


def _core(tree: Tree[Token], ctx: _Ctx) -> tuple[str, Act | Task]:
    """('act', Act) | ('task', Task)."""
    sub, toks = _children(tree)
    d = tree.data
    if d == "c_act":
        act = _act(next(c for c in sub if c.data != "premod"), ctx)
        names = {
            "ALWAYS": "always",
            "EVENTUALLY": "eventually",
            "REPEAT": "repeat",
            "IMMEDIATELY": "immediately",
            "FIRST": "first",
            "ONLY": "only",
        }
        pre = tuple((names[_leaf(c.children[0]).type],) for c in sub if c.data == "premod")
        act.mods = act.mods + pre
        return "act", act
    if d == "c_may":
        act = _act(sub[0], ctx)
        if act.np is None:
            raise Reject("permission without a place")
        _flags, count, _each = _mods(act.mods)
        if count is not None and not act.neg:
            # "you may visit A at most once / only once": the permission is bounded, so
            # the bound is the rule (nothing is required)
            mode, n = count
            if mode not in ("atmost", "exactly") or act.kind != "visit" or act.np.op != "and":
                raise Reject("a permission with a lower bound")
            rest = tuple(m for m in act.mods if m[0] != "count")
            return "act", Act("visit", act.np, False, (*rest, ("count", "atmost", n)))
        return "task", Task(permits=[(g, None) for g in act.np.items])
    if d == "c_gerund":  # "going through A is forbidden": the verb is a gerund
        vv = next(c for c in sub if c.data == "vverb")
        first = next((t for t in vv.children if hasattr(t, "type")), None)
        if first is None or not _tok(ctx, first).words or not _tok(ctx, first).words[0].endswith("ing"):
            raise Reject("a finite verb is not a gerund subject")
    if d in ("c_pass", "c_gerund"):
        np = _np(next(c for c in sub if c.data.startswith("np_")), ctx)
        pmods = [_leaf(c.children[0]).type for c in sub if c.data == "pmod"]
        pred = next(c for c in sub if c.data in ("p_avoid", "p_visit", "p_allow", "p_leave"))
        mods = next((_mods_of(c, ctx) for c in sub if c.data == "mods"), ())
        if pred.data == "p_allow":  # "using A on the way is allowed"
            if pmods:
                raise Reject("modal permission")
            return "task", Task(permits=[(g, None) for g in np.items])
        if "MAY" in pmods:
            if pred.data != "p_visit" or len(pmods) > 1:
                raise Reject("modal permission")
            if np.op == "nor":  # "neither A nor B may be visited"
                return "act", Act("visit", NP("and", np.items), True, mods)
            _flags, count, _each = _mods(mods)
            if count is not None:
                # "A may be visited at most twice": the bound is the rule, as in "you may
                # visit A at most twice"
                mode, n = count
                if mode not in ("atmost", "exactly") or np.op != "and":
                    raise Reject("a permission with a lower bound")
                rest = tuple(m for m in mods if m[0] != "count")
                return "act", Act("visit", np, False, (*rest, ("count", "atmost", n)))
            return "task", Task(permits=[(g, None) for g in np.items])
        neg = sum(1 for m in pmods if m in ("NOT", "NEVER")) % 2 == 1
        if sum(1 for m in pmods if m in ("NOT", "NEVER")) > 1:
            raise Reject("double negation")
        if "ALWAYS" in pmods:
            mods = (*mods, ("always",))
        if pred.data == "p_avoid":
            if neg:
                raise Reject("not avoided")
            return "act", Act("avoid", np, False, mods)
        if pred.data == "p_leave":  # "A must never be left": stay in A
            if not neg:
                raise Reject("'must be left'")
            return "act", Act("leave", np, True, mods)
        return "act", Act("visit", np, neg, mods)
    if d == "c_every":
        nps = [_np(c, ctx) for c in sub if c.data.startswith("np_")]
        a, b = nps[0], nps[1]
        if (len(a.items) != 1 and a.op != "or") or b.op == "nor":
            raise Reject("every visit to several")
        imm = any(t.type == "IMMEDIATELY" for t in toks)
        if imm and b.op == "and" and len(b.items) > 1:
            raise Reject("immediately followed by several")
        goals = list(b.items) if b.op == "and" else [b.any()]
        return "task", Task(cons=[Globally(Implies(a.any(), Next(g) if imm else Finally(g))) for g in goals])
    if d == "c_no_visit":  # "no visit to A is allowed"
        pred = next(c for c in sub if c.data.startswith("p_"))
        if pred.data != "p_allow":
            raise Reject("'no visit ... is' + a predicate other than allowed")
        np = _np(next(c for c in sub if c.data.startswith("np_")), ctx)
        return "act", Act("visit", np, True)
    if d == "c_comes_after":  # "B comes after A"
        b, a = (_np(c, ctx) for c in sub if c.data.startswith("np_"))
        if b.op == "nor" or a.op == "nor":
            raise Reject("comes after with neither")
        return "act", Act("visit", b, False, (), via=a, via_first=True)
    if d == "c_comes_mod":  # "A comes first", "B comes last"
        from lark import Tree

        np = _np(next(c for c in sub if c.data.startswith("np_")), ctx)
        mods = _mods_of(Tree("mods", [c for c in sub if not c.data.startswith("np_")]), ctx)
        if not mods or any(m[0] == "count" for m in mods):
            raise Reject("comes + a count")
        return "act", Act("visit", np, False, mods)
    if d in ("c_comes", "c_comes_only"):  # "right after A comes B", "B comes only right after A"
        nps = [_np(c, ctx) for c in sub if c.data.startswith("np_")]
        if any(len(n.items) != 1 for n in nps):
            raise Reject("comes after several")
        if d == "c_comes":
            pa, pb = nps[0].items[0], nps[1].items[0]
            return "task", Task(cons=[Globally(Implies(pa, Next(pb)))], resp=(pa, pb))
        pb, pa = nps[0].items[0], nps[1].items[0]
        return "task", Task(cons=[Globally(Implies(Next(pb), pa))], resp=(pa, pb))
    raise Reject(d)


def _pair(t: Task) -> tuple[Formula | None, Formula]:
    """(a, b) of a clause about "b right after a" (``a`` None: only the goal b is known)."""
    if len(t.stages) == 2 and t.immediate[1] and all(len(x) == 1 for x in t.stages) and not t.cons:
        return t.stages[0][0], t.stages[1][0]
    if t.resp is not None:
        return t.resp
    if len(t.stages) == 1 and len(t.stages[0]) == 1:
        return None, t.stages[0][0]
    raise Reject("no goal to refer to")


def _immediate_links(task: Task, kind: str, p: Formula | None, b2: Formula | None) -> Task:
    """'..., and always / only directly after A', '..., never enter B otherwise'."""
    a, b = _pair(task)
    out = Task(cons=list(task.cons), avoid=list(task.avoid), permits=list(task.permits))
    if len(task.stages) == 2 and a is not None and task.immediate[1]:  # "b right after a" as a rule
        out.cons.append(Globally(Implies(a, Next(b))))
    elif task.stages:
        raise Reject("goals with an 'only right after' rule")
    if kind == "always":
        assert p is not None
        out.cons.append(Globally(Implies(p, Next(b))))
        out.resp = (p, b)
    elif kind == "only":
        assert p is not None
        out.cons.append(Globally(Implies(Next(b), p)))
        out.resp = (p, b)
    else:  # otherwise
        if a is None or b2 != b:
            raise Reject("'otherwise' without a rule for the same place")
        out.cons.append(Globally(Implies(Next(b), a)))
    return out


def _clause(tree: Tree[Token], ctx: _Ctx) -> Task:
    sub, _toks = _children(tree)
    d = tree.data
    if d == "clause":  # _core gives ("act", Act) or ("task", Task)
        _kind, val = _core(sub[0], ctx)
        return act_task(val, ctx) if isinstance(val, Act) else val
    cores = [c for c in sub if c.data.startswith("c_")]
    subs = [c for c in sub if c.data.startswith("s_")]
    _kind, val = _core(cores[0], ctx)
    if isinstance(val, Task) and val.permits and not (val.stages or val.cons or val.avoid):
        # "if you reached B you may go to A": a permission from B on
        s = _sub(subs[0], ctx)
        if s.kind == "only_after" and s.place is not None:
            # "you may enter B only after you have visited A": B is forbidden before A and
            # nothing is required
            return Task(cons=[WeakUntil(Not(g), s.place) for g, _ in val.permits])
        if s.kind == "only_imm_after" and s.place is not None:
            # "you may enter B only right after A": B comes only right after A
            gs = [g for g, _ in val.permits]
            if len(gs) != 1:
                raise Reject("only right after, several places")
            return Task(cons=[Globally(Implies(Next(gs[0]), s.place))], resp=(s.place, gs[0]))
        when = s.place if s.kind in ("after", "if", "whenever") else None
        return Task(permits=[(g, when) for g, _ in val.permits])
    if not isinstance(val, Act):
        raise Reject("subordinate clause on a non-act")
    s = _sub(subs[0], ctx)
    if d == "only_then":  # "visit B right after A, and only then"
        if (
            not (s.kind == "imm_after" or (s.kind == "whenever" and s.immediate))
            or val.kind != "visit"
            or val.neg
            or val.np is None
            or len(val.np.items) != 1
            or s.place is None
        ):
            raise Reject("only then")
        a, b = s.place, val.np.items[0]
        return Task(cons=[Globally(conj([Implies(a, Next(b)), Implies(Next(b), a)]))])
    return attach(s, val, ctx)


def _sent(tree: Tree[Token], ctx: _Ctx) -> tuple[Task, bool | None]:
    """The sentence's task, and whether it opens with "then" (``None``: with "also")."""
    from lark import Tree

    lead_then: bool | None = False
    lead_first = False  # "Go to A. Before that, go to B.": this sentence's goals come first
    prev_trailing = False
    prev_condition = False
    started_bare = False
    task: Task | None = None
    for c in tree.children:
        if not isinstance(c, Tree):
            continue
        if c.data == "lead":
            lead = _children(c)[1]
            lead_then = any(t.type in ("THEN", "FINALLY") for t in lead)
            if any(t.type == "ALSO" for t in lead):
                lead_then = None  # "Also, go to B.": in any order with what came before
            lead_first = any(t.type == "FIRST" for t in lead)
        elif c.data == "clause" or c.data in ("fronted", "trailing", "only_then"):
            task = _clause(c, ctx)
        elif c.data in ("l_and", "l_then"):
            cl = next(x for x in _children(c)[0] if x.data not in ("conn_and", "conn_then"))
            conn = _tree(c.children[0])
            if prev_condition and all(getattr(t, "type", None) == "COMMA" for t in conn.children):
                # "visit A; if you enter B, go to C": the condition belongs to what follows
                raise Reject("a trailing condition before a comma and a clause")
            if (
                started_bare
                and c.data == "l_and"
                and not (cl.data == "clause" and _tree(cl.children[0]).data == "c_act")
            ):
                raise Reject("'A and B is ...': the list is the subject")  # "g1 and g2 are off limits"
            t2 = _clause(cl, ctx)
            assert task is not None
            conn = _tree(c.children[0])
            if any(getattr(t, "type", None) == "ALSO" for t in conn.children):
                task = _parallel(task, t2)  # "reach A, and also reach B": in any order
            else:
                task = _combine(task, t2, then=c.data == "l_then", ctx=ctx)
        elif c.data == "bare":  # "Kitchen, then the office."
            started_bare = True
            kids = _children(c)[0]
            task = act_task(Act("visit", _np(kids[0], ctx), False, _mods_of(kids[1], ctx)), ctx)
        elif c.data in ("l_imm_always", "l_imm_only", "l_otherwise"):
            assert task is not None
            kids = [x for x in _children(c)[0] if x.data != "conn_and"]
            if c.data == "l_otherwise":
                np = _np(next(x for x in kids if x.data.startswith("np_")), ctx)
                if len(np.items) != 1:
                    raise Reject("otherwise with several")
                task = _immediate_links(task, "otherwise", None, np.items[0])
            else:
                p, _state = _ev(next(x for x in kids if x.data == "ev"), ctx)
                task = _immediate_links(task, "always" if c.data == "l_imm_always" else "only", p, None)
        elif c.data == "l_only_then":  # "visit A first, and only then B": B not before A
            assert task is not None
            then_cl = next((x for x in _children(c)[0] if not x.data.startswith("np_")), None)
            npt = next((x for x in _children(c)[0] if x.data.startswith("np_")), None)
            if then_cl is not None:
                t2 = _clause(then_cl, ctx)
            elif npt is not None:
                t2 = act_task(Act("visit", _np(npt, ctx), False), ctx)
            else:
                raise Reject("'and only then' with no goal")
            goals1 = [g for st in task.stages for g in st]
            if len(task.stages) != 1 or len(goals1) != 1 or task.cons or task.avoid or task.stay is not None:
                raise Reject("'and only then' after more than one goal")
            if len(t2.stages) != 1 or t2.cons or t2.avoid or t2.first or t2.last:
                raise Reject("'and only then' before more than a visit")
            a = goals1[0]
            bs = list(t2.stages[0])
            task = _combine(task, t2, then=True, ctx=ctx)
            task.cons = task.cons + [Until(Not(b), a) for b in bs]
        elif c.data == "l_notbefore":  # "go to A and stay there, but not before B"
            assert task is not None
            p, _state = _ev(next(x for x in _children(c)[0] if x.data == "ev"), ctx)
            if len(task.stages) != 1 or task.first or task.last:
                # "go to A and then C, but not before B": A, C or both?
                raise Reject("'but not before' without exactly one goal stage")
            goals = list(task.stages[0])
            if p in goals:
                raise Reject("'A, but not before A'")
            task.cons = task.cons + [Until(Not(g), p) for g in goals]
        elif c.data == "l_so":  # "A is off limits, and so is B": the same predicate for B
            assert task is not None
            np = _np(_children(c)[0][0], ctx)
            if np.op != "and":
                raise Reject("'and so is' with a choice")
            if task.avoid and not (task.stages or task.cons or task.stay is not None or task.stay_here):
                task.avoid = task.avoid + [g for g in np.items if g not in task.avoid]
            elif len(task.stages) == 1 and not (task.cons or task.avoid or task.stay is not None or task.stay_here):
                task.stages = [task.stages[0] + list(np.items)]
            else:
                raise Reject("'and so is' after more than one avoidance or goal")
        elif c.data == "l_each":  # "A, then B, visiting each only once": strictly ordered
            assert task is not None
            n = _num(next(x for x in _children(c)[0] if x.data == "num"), ctx)
            if (
                n != 1
                or len(task.stages) < 2
                or any(len(st) != 1 for st in task.stages)
                or any(task.immediate)
                or task.cons
                or task.avoid
                or task.stay is not None
                or task.stay_here
                or task.permits
                or task.back
            ):
                raise Reject("'each only once' without a sequence of single places")
            goals = [st[0] for st in task.stages]
            if len(set(goals)) != len(goals):
                raise Reject("a place twice in a strict order")
            task = Task(cons=[_strictly_ordered(goals)])
        elif c.data == "l_ellip_after":  # "A has to be visited first and B afterwards"
            assert task is not None
            np = _np(next(x for x in _children(c)[0] if x.data.startswith("np_")), ctx)
            task = _combine(task, act_task(Act("visit", np, False), ctx), then=True, ctx=ctx)
        elif c.data == "l_not":  # "visit A and B but not C"
            assert task is not None
            np = _np(_children(c)[0][0], ctx)
            task = _combine(task, act_task(Act("visit", np, True), ctx), then=False, ctx=ctx)
        elif c.data == "l_ellip_sub":  # "visit A and then B while never entering C"
            kids = [x for x in _children(c)[0] if x.data != "conn_then"]
            s = _sub(kids[-1], ctx)
            if s.kind not in ("while", "without") or s.act is None:
                raise Reject("subordinate clause after an ellipsis")
            assert task is not None
            np = _np(kids[0], ctx)
            task = _combine(
                task, act_task(Act("visit", np, False, _mods_of(kids[1], ctx)), ctx), then=True, ctx=ctx
            )
            side = act_task(s.act, ctx)
            if side.stages or side.stay_here:
                raise Reject("while + visit after an ellipsis")
            task = _combine(task, side, then=False, ctx=ctx)
        elif c.data in ("l_ellip", "l_ellip_and", "l_ellip_to"):
            if prev_trailing:  # "go to A after B and then C": the ellipsis continues the clause
                raise Reject("ellipsis after a subordinate clause")
            kids = [x for x in _children(c)[0] if x.data not in ("conn_then", "conn_and")]
            np = _np(kids[0], ctx)
            if c.data in ("l_ellip", "l_ellip_to"):
                mods = _mods_of(kids[1], ctx) if len(kids) > 1 else ()
            else:
                mods = _mods_of(
                    Tree("mods", [Tree("mod", k.children) if k.data == "ell_mod" else k for k in kids[1:]]),
                    ctx,
                )
            assert task is not None
            task = _combine(
                task, act_task(Act("visit", np, False, mods), ctx), then=c.data != "l_ellip_and", ctx=ctx
            )
        last_clause = (
            c
            if getattr(c, "data", None) in ("trailing",)
            else next((x for x in getattr(c, "children", ()) if getattr(x, "data", None) == "trailing"), None)
        )
        prev_condition = last_clause is not None and any(
            getattr(x, "data", None) in ("s_if", "s_whenever") for x in last_clause.children
        )
        prev_trailing = getattr(c, "data", None) == "trailing" or (
            getattr(c, "data", None) in ("l_and", "l_then")
            and any(getattr(x, "data", None) == "trailing" for x in c.children)
        )
    assert task is not None
    if lead_first:
        task.first = True
    return task, lead_then


def meaning(tree: Tree[Token], ctx: _Ctx) -> Formula:
    from lark import Tree

    task: Task | None = None
    for c in tree.children:
        if not isinstance(c, Tree):
            continue
        t, lead_then = _sent(c, ctx)
        if task is None:
            task = t
        elif lead_then is None:
            task = _parallel(task, t)
        else:
            task = _combine(task, t, then=lead_then, ctx=ctx)
    assert task is not None
    for g, when in task.permits:  # a permission ends a prohibition: "... from B on you may enter A"
        if when is not None and g in task.avoid:
            task.avoid = [a for a in task.avoid if a != g]
            task.cons.append(Until(Not(g), when))
    if task.permits and not (task.stages or task.cons or task.avoid or task.stay is not None):
        raise Reject("only permissions")
    return task_formula(task, ctx)


# ---------------------------------------------------------------------------------------
# all derivations
# ---------------------------------------------------------------------------------------
def _expand_tree(tree: Tree[Token], limit: int) -> Iterator[Tree[Token]]:
    """Every derivation in a tree with ``_ambig`` nodes (lazily, at most ``limit``)."""
    from lark import Tree

    def gen(t: Token | Tree[Token]) -> Iterator[Token | Tree[Token]]:
        if not isinstance(t, Tree):
            yield t
            return
        if t.data == "_ambig":
            for c in t.children:
                yield from gen(c)
            return
        options = [list(itertools.islice(gen(c), limit)) for c in t.children]
        for combo in itertools.islice(itertools.product(*options), limit):
            yield Tree(t.data, list(combo))

    for d in itertools.islice(gen(tree), limit):
        yield _tree(d)  # a tree gives trees: ``_ambig`` nodes hold alternative subtrees


@lru_cache(maxsize=4096)
def _derivations(kinds: tuple[str, ...]) -> tuple[Tree[Token], ...] | None:
    """The derivations of a terminal sequence (``None``: no parse).  They depend only on
    the terminals' kinds (tokens carry their position), so commands of the same shape
    share them."""
    from lark.exceptions import LarkError

    class _K:
        __slots__ = ("kind",)

        def __init__(self, kind: str) -> None:
            self.kind = kind

    try:
        tree = _parser().parse([_K(k) for k in kinds])
    except LarkError:
        return None
    return tuple(_expand_tree(tree, MAX_DERIVATIONS))


@dataclass
class GrammarResult:
    """What the grammar made of a command.

    ``formulas``: the distinct formulas of the derivations that give a task (empty when
    none does); ``unknown``: words the lexicon does not know; ``mentions``: the region
    mentions used; ``parsed``: whether any derivation covered the whole command;
    ``zero_count``: a count below one was given.
    """

    formulas: list[Formula]
    unknown: list[str]
    mentions: list[Mention]
    parsed: bool
    zero_count: bool = False
    no_start: bool = False
    ambiguous_phrases: list[str] = field(default_factory=list)


MAX_DERIVATIONS = 48


def _every_time(terms: list[Terminal]) -> list[Terminal]:
    out: list[Terminal] = []
    start = 0
    for end in [k for k, t in enumerate(terms) if t.kind == "PERIOD"] + [len(terms)]:
        sent = terms[start:end]
        tail = len(sent)
        while tail and sent[tail - 1].kind == "COMMA":
            tail -= 1
        if tail >= 2 and sent[tail - 1].kind == "WHENEVER" and sent[tail - 1].words[-1:] == ("time",):
            subs = [
                k for k, t in enumerate(sent[: tail - 1]) if t.kind in _SUBORDINATORS or t.kind == "WHENEVER"
            ]
            if (
                len(subs) == 1
                and sent[subs[0]].kind in ("AFTER", "WHEN", "ONCE", "IF")
                and (subs[0] == 0 or sent[subs[0] - 1].kind not in ("IMMEDIATELY", "ONLY"))
            ):
                k = subs[0]
                sent = [*sent[:k], Terminal("WHENEVER", sent[k].words), *sent[k + 1 : tail - 1]]
                while sent and sent[-1].kind == "COMMA":
                    sent = sent[:-1]
        out += sent
        if end < len(terms):
            out.append(terms[end])
        start = end + 1
    return out


def prepare(terms: list[Terminal]) -> list[Terminal]:
    """The terminal sequence the chart parser reads: punctuation that carries nothing
    dropped, comma lists closed by "then" read as sequences, run-on clauses separated,
    inverted modals put back in order."""
    while terms and terms[0].kind in ("COMMA", "PERIOD"):
        terms = terms[1:]
    # "to" repeated inside a list ("go to A or to B") and commas at the end add nothing
    terms = [
        t
        for k, t in enumerate(terms)
        if not (
            t.kind == "TO"
            and 0 < k < len(terms) - 1
            and terms[k - 1].kind == "OR"
            and terms[k + 1].kind == "REG"
        )
    ]
    # a sentence-final "though" ("..., not before B though") marks contrast, not a clause
    terms = [
        t
        for k, t in enumerate(terms)
        if not (
            t.kind == "BUT" and t.words == ("though",) and (k + 1 == len(terms) or terms[k + 1].kind == "PERIOD")
        )
    ]
    while terms and terms[-1].kind == "COMMA":
        terms = terms[:-1]
    terms = _comma_sequence(terms)
    terms = _run_on(terms)
    # "you can only enter B after A": the "only" bounds the clause after the verb, as in
    # "you can enter B only after A"
    for k in range(len(terms) - 2):
        if terms[k].kind == "MAY" and terms[k + 1].kind == "ONLY" and terms[k + 2].kind in _VERBS:
            j = k + 2
            stop = _CLAUSE_BOUNDARY | {"AFTER", "ONCE", "WHEN"}
            while j < len(terms) and terms[j].kind not in stop:
                j += 1
            if j < len(terms) and terms[j].kind in ("AFTER", "ONCE", "WHEN"):
                if terms[j - 1].kind == "IMMEDIATELY":  # "you can only enter B right after A"
                    j -= 1
                only = terms[k + 1]
                terms = terms[: k + 1] + terms[k + 2 : j] + [only] + terms[j:]
            break
    # "as soon as you reach A, go to B, every time" / "go to B after you visit A each time":
    # a sentence-final "every time" makes the one subordinate clause of the sentence a
    # "whenever" clause
    terms = _every_time(terms)
    # "at no point should you enter A": the negation inverted before the modal
    for k in range(len(terms) - 1):
        if terms[k].kind == "NEVER" and terms[k + 1].kind == "MUST" and (k == 0 or terms[k - 1].kind in _CLAUSE_START):
            terms[k], terms[k + 1] = terms[k + 1], terms[k]
    # "and you should then go to B": the "then" joins the clauses
    for k in range(len(terms) - 1):
        if terms[k].kind == "MUST" and terms[k + 1].kind in ("THEN", "FINALLY"):
            terms[k], terms[k + 1] = terms[k + 1], terms[k]
    # a comma before a full stop adds nothing ("Go to A, please.")
    terms = [t for k, t in enumerate(terms) if not (t.kind == "COMMA" and k + 1 < len(terms) and terms[k + 1].kind == "PERIOD")]
    # a comma after a comma or a full stop adds nothing ("go to A; on the way, avoid B")
    terms = [
        t
        for k, t in enumerate(terms)
        if not (t.kind == "COMMA" and k and terms[k - 1].kind in ("COMMA", "PERIOD"))
    ]
    return terms


def parse_task(
    tokens: Sequence[str], index: RegionIndex, mentions: Sequence[Mention] | None = None
) -> GrammarResult:
    """Parse normalised, spell-corrected tokens with the grammar (see the module doc)."""
    ments = list(mentions) if mentions is not None else index.find_mentions(tokens)
    terms = terminals(tokens, ments)
    used = [t.mention for t in terms if t.kind == "REG" and t.mention is not None]
    unknown = [" ".join(t.words) for t in terms if t.kind == "UNK"]
    # trailing/leading punctuation and empty lexical items carry nothing
    while any(t.kind == "CORRECTION" for t in terms):
        # a self-repair ("go to A and stay there until... no wait, go to B") retracts the
        # clause it interrupts: from the last connective before it
        k = next(i for i, t in enumerate(terms) if t.kind == "CORRECTION")
        j = k
        while j > 0 and terms[j - 1].kind in ("COMMA", "PERIOD"):
            j -= 1
        while j > 0 and terms[j - 1].kind not in ("AND", "COMMA", "PERIOD", "THEN", "BUT"):
            j -= 1
        rest = terms[k + 1 :]
        while rest and rest[0].kind in ("COMMA", "PERIOD"):
            rest = rest[1:]
        terms = terms[:j] + rest
        used = [t.mention for t in terms if t.kind == "REG" and t.mention is not None]
    terms = prepare(terms)
    if unknown or not terms or any(t.kind not in _DECLARED for t in terms):
        return GrammarResult([], unknown, used, False)
    derivations = _derivations(tuple(t.kind for t in terms))
    if derivations is None:
        return GrammarResult([], [], used, False)
    ctx = _Ctx(terms, _start_region(index))
    out: list[Formula] = []
    zero = no_start = False
    ambiguous: list[str] = []
    for d in derivations:
        try:
            f = meaning(d, ctx)
        except (AssertionError, AttributeError, IndexError, KeyError, StopIteration, TypeError, ValueError):
            continue  # a derivation the meaning rules do not cover: no reading from it
        except NoStartRegion:
            no_start = True
            continue
        except Reject:
            continue
        except ZeroCount:
            zero = True
            continue
        except AmbiguousPhrase as e:
            ambiguous.append(str(e))
            continue
        if f not in out:
            out.append(f)
    return GrammarResult(out, [], used, True, zero, no_start, sorted(set(ambiguous)))


_START_NAMES = ("start", "start_region", "start_area", "start_zone", "home", "home_base", "base", "origin")


def _start_region(index: RegionIndex) -> str | None:
    names = set(index.names)
    for n in _START_NAMES:
        if n in names:
            return n
    for r in index.regions:
        words = set(re.findall(r"[a-z]+", (r.description or "").lower()))
        if "start" in words or "starting" in words or any(a.lower() in ("start", "home") for a in r.aliases):
            return r.name
    return None
