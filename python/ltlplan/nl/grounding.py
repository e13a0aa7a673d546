"""Grounding: finding the map regions that the phrases of a command refer to.

A :class:`RegionIndex` is built once per set of regions (it is cached).  It knows, for
each region, the phrases that name it:

* the name itself, with ``_`` as a space and digits spelled either way
  (``landmark_3``: "landmark 3", "landmark three", "third landmark"; ``first_floor``:
  "first floor", "1st floor", "floor one"; ``g1``: "g1", "g 1", "goal 1", "goal one");
* its aliases and its description (``us`` described as "unsafe zone");
* a name's head noun replaced by a synonym ("the green box", "the blue area") and, when
  unique on the map, its modifier alone ("go to the green");
* short names that are also English words ("us", "start") only where a region is expected
  (after "to", "avoid", ...), or next to another phrase naming the same region.

Phrases the index does not know are resolved by fuzzy matching and, when the optional
embedding model is installed, by sentence similarity (see :mod:`ltlplan.nl.embeddings`);
a phrase that matches several regions equally well, or none, raises
:class:`AmbiguousReferenceError` or :class:`UnknownReferenceError`, which carry the
candidate regions.
"""

from __future__ import annotations

import difflib
import heapq
import re
from collections import Counter, OrderedDict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, TypeVar

from .errors import AmbiguousReferenceError, GroundingError, UnknownReferenceError
from .lexicon import (
    ADJECTIVES,
    COMMON_WORDS,
    FILLERS,
    GENERIC_NOUNS,
    HEAD_SYNONYMS,
    NUMBER_WORDS,
    ORDINAL_WORDS,
    STRONG_HEADS,
    all_phrase_words,
)
from .normalize import CombinedSpeller, SpellCorrector, number_variants, ordinal_variants, tokenize

try:  # a fast upper bound for the fuzzy ranking (see RegionIndex.fuzzy)
    import numpy as np
    from rapidfuzz.distance.Indel import normalized_similarity as _indel_similarity
    from rapidfuzz.process import cdist as _cdist
except ImportError:  # pragma: no cover - rapidfuzz is a dependency; the bound below is exact too
    _indel_similarity = None  # type: ignore[assignment]

__all__ = [
    "AmbiguousReferenceError",
    "Grounding",
    "GroundingError",
    "Mention",
    "RegionIndex",
    "RegionInfo",
    "UnknownReferenceError",
    "coerce_regions",
    "region_index",
]

#: Letter prefixes of short names and the nouns they abbreviate (``g1`` = "goal 1").
ABBREVIATIONS: dict[str, tuple[str, ...]] = {
    "g": ("goal",),
    "r": ("room", "region"),
    "l": ("landmark", "location"),
    "lm": ("landmark",),
    "w": ("waypoint",),
    "wp": ("waypoint",),
    "p": ("point", "position"),
    "s": ("station",),
    "st": ("station",),
    "z": ("zone",),
    "a": ("area",),
    "t": ("target", "table"),
    "loc": ("location",),
    "reg": ("region",),
    "rm": ("room",),
    "o": ("obstacle",),
    "c": ("checkpoint",),
    "cp": ("checkpoint",),
    "d": ("door",),
    "k": ("kitchen",),
    "b": ("base",),
    "h": ("hall",),
    "f": ("floor",),
}

_PHRASE_WORDS = frozenset(all_phrase_words())
_FUNCTION_WORDS = _PHRASE_WORDS | FILLERS | frozenset(ORDINAL_WORDS) | frozenset(NUMBER_WORDS)
# words after which a region is expected ("to us", "avoid us")
_SLOT_WORDS = frozenset(
    [
        "to",
        "into",
        "in",
        "on",
        "at",
        "from",
        "through",
        "thru",
        "via",
        "across",
        "past",
        "avoid",
        "avoiding",
        "avoids",
        "enter",
        "entering",
        "enters",
        "visit",
        "visiting",
        "visits",
        "reach",
        "reaching",
        "reaches",
        "leave",
        "leaving",
        "exit",
        "exiting",
        "towards",
        "toward",
        "onto",
        "near",
        "within",
        "inside",
        "outside",
        "of",
        "by",
        "the",
    ]
)
_DETERMINERS = frozenset({"the", "that", "this", "a", "an", "those", "these"})
_DESCRIPTION_BREAKS = frozenset(
    [
        "with",
        "that",
        "which",
        "where",
        "who",
        "for",
        "of",
        "in",
        "on",
        "at",
        "near",
        "next",
        "by",
        "beside",
        "behind",
        "where",
        ",",
        ";",
        "(",
        "-",
        "and",
        "or",
    ]
)
_NAME_CHARS = re.compile(r"\w+")  # letters, digits and "_", as str.isalnum() or "_"
_NAMED_KIND = re.compile(r"^(.+?)\s*\(([^()]+)\)$")
#: Last words of proper place names that may be left out ("Marlow Grand Hotel" -> "Marlow Grand").
_PLACE_WORDS = frozenset(
    {
        "hotel",
        "cafe",
        "restaurant",
        "bar",
        "pub",
        "shop",
        "store",
        "market",
        "station",
        "hall",
        "museum",
        "gallery",
        "church",
        "school",
        "hospital",
        "park",
        "cinema",
        "theatre",
        "theater",
        "library",
        "bakery",
        "grocers",
        "pharmacy",
        "gym",
        "garage",
        "aquarium",
        "bank",
        "center",
        "centre",
        "lighthouse",
        "terminal",
        "plaza",
        "square",
        "tower",
        "house",
        "inn",
        "bistro",
    }
)
#: Regions :meth:`RegionIndex.fuzzy` ranks by default, and the phrases it remembers per map.
FUZZY_TOP = 5
_FUZZY_CACHE = 1024
_NEGATORS_AFTER = frozenset({"that", "which", "except", "other", "not", "but"})
#: Head nouns of kinds ("chinese restaurant", "shoe store") that name the kind alone ("the
#: restaurant"): a head several places share is ambiguous, and the user is asked which.
_KIND_HEADS = _PLACE_WORDS | frozenset(
    {
        "restaurant",
        "store",
        "shop",
        "office",
        "club",
        "studio",
        "agency",
        "garden",
        "gardens",
        "salon",
        "clinic",
        "mall",
        "depot",
        "parlor",
        "parlour",
        "court",
        "pool",
        "alley",
        "garage",
        "lot",
    }
)
#: Number words that are rarely numbers in a place phrase ("the green one").
_NOT_NUMBERS = frozenset({"one", "a", "an"})
_ID_TOKEN = re.compile(r"([a-z]+)(\d+)\Z")


def phrase_numbers(tokens: Iterable[str]) -> tuple[set[int], list[tuple[str, int]]]:
    """The numbers a place phrase states (digits, number words other than "one") and its
    identifier-like tokens (``g7`` -> ("g", 7))."""
    nums: set[int] = set()
    ids: list[tuple[str, int]] = []
    for t in tokens:
        if t.isdigit():
            nums.add(int(t))
        elif t in NUMBER_WORDS and t not in _NOT_NUMBERS:
            nums.add(NUMBER_WORDS[t])
        else:
            m = _ID_TOKEN.match(t)
            if m:
                nums.add(int(m.group(2)))
                ids.append((m.group(1), int(m.group(2))))
    return nums, ids


@dataclass(frozen=True)
class RegionInfo:
    """What the translator knows about a region: its name (an LTL proposition), a
    description and alternative names."""

    name: str
    description: str = ""
    aliases: tuple[str, ...] = ()


@dataclass(frozen=True)
class Grounding:
    """One phrase of a command resolved to a region.

    Attributes
    ----------
    phrase : str
        The words of the command (normalised).
    region : str
        The region name (proposition).
    score : float
        Confidence in ``[0, 1]``: 1 for the exact name or an alias, less for derived
        phrases, fuzzy matches and embedding similarity.
    method : str
        ``"name"``, ``"alias"``, ``"description"``, ``"derived"``, ``"fuzzy"``,
        ``"embedding"`` or ``"anaphora"``.
    """

    phrase: str
    region: str
    score: float
    method: str


def _fmt_candidates(cands: Sequence[tuple[str, float]]) -> str:
    return ", ".join(f"{n} ({s:.2f})" for n, s in cands)


def unknown_error(
    phrase: str, cands: Sequence[tuple[str, float]], names: Sequence[str]
) -> UnknownReferenceError:
    msg = f"'{phrase}' does not name a region of the map"
    if cands:
        msg += f"; closest regions: {_fmt_candidates(cands)}"
    msg += f". Regions: {', '.join(names)}. Use a region name or add an alias/description to the map."
    return UnknownReferenceError(msg, phrase, cands)


def ambiguous_error(phrase: str, cands: Sequence[tuple[str, float]]) -> AmbiguousReferenceError:
    return AmbiguousReferenceError(
        f"'{phrase}' is ambiguous: it may mean {_fmt_candidates(cands)}; name the region",
        phrase,
        cands,
    )


def _from_obj(obj: Any) -> RegionInfo:
    if isinstance(obj, RegionInfo):
        return obj
    if isinstance(obj, str):
        return RegionInfo(obj)
    if isinstance(obj, dict):
        if "name" not in obj:
            raise ValueError(f"regions: a region given as a dict needs a 'name', got {obj!r}")
        aliases = obj.get("aliases") or ()
        if isinstance(aliases, str):
            aliases = (aliases,)
        return RegionInfo(str(obj["name"]), str(obj.get("description") or ""), tuple(str(a) for a in aliases))
    name = getattr(obj, "name", None)
    if isinstance(name, str):
        aliases = getattr(obj, "aliases", ()) or ()
        if isinstance(aliases, str):
            aliases = (aliases,)
        return RegionInfo(name, str(getattr(obj, "description", "") or ""), tuple(str(a) for a in aliases))
    raise TypeError(
        f"regions: expected a region name, a RegionSpec-like object or a dict, got {type(obj).__name__}"
    )


def coerce_regions(regions: Any) -> tuple[RegionInfo, ...]:
    """Regions from a :class:`ltlplan.Map`, a list of names, of ``RegionSpec``-like objects
    or of dicts with ``name`` (and optionally ``description``, ``aliases``).

    Raises
    ------
    ValueError
        For an empty list, duplicate names or names that are not valid propositions.
    """
    if regions is None:
        raise ValueError("regions: give the map (ltlplan.Map) or the list of region names")
    if hasattr(regions, "regions") and not isinstance(regions, (list, tuple, dict, str)):
        items = list(regions.regions)
    elif isinstance(regions, str):
        items = [s for s in regions.replace(",", " ").split() if s]
    elif isinstance(regions, dict):
        items = [
            {"name": k, **(v if isinstance(v, dict) else {"description": str(v)})} for k, v in regions.items()
        ]
    else:
        items = list(regions)
    infos = tuple(_from_obj(x) for x in items)
    if not infos:
        raise ValueError("regions: the map has no region, so a task cannot name any place")
    seen: set[str] = set()
    for r in infos:
        if not r.name or not (r.name[0].islower() or r.name[0] == "_") or not _NAME_CHARS.fullmatch(r.name):
            raise ValueError(
                f"regions: {r.name!r} is not a valid proposition (lowercase letters, digits and '_', "
                "starting with a letter)"
            )
        if r.name in seen:
            raise ValueError(f"regions: the name {r.name!r} occurs twice")
        seen.add(r.name)
    return infos


@dataclass
class Mention:
    """A span of tokens naming a region (or, for ``kind="headref"``, a definite noun such
    as "the landmark" to be resolved against earlier mentions)."""

    start: int
    end: int
    regions: tuple[str, ...]
    phrase: str
    score: float
    method: str
    kind: str = "region"
    head: str | None = None


@dataclass
class _Pattern:
    tokens: tuple[str, ...]
    region: str
    head: str | None  # head-noun class that may (or must) follow
    bare_ok: bool  # may the pattern stand without the head?
    score: float
    method: str
    weak: bool = False


@dataclass
class RegionIndex:
    """Everything the translator needs to recognise the regions of one map.

    Build it with :func:`region_index` (cached); :meth:`find_mentions` finds region
    phrases in a token list.
    """

    regions: tuple[RegionInfo, ...]
    patterns: dict[str, list[_Pattern]] = field(default_factory=dict)
    heads: dict[str, set[str]] = field(default_factory=dict)
    display: dict[str, list[str]] = field(default_factory=dict)
    words: set[str] = field(default_factory=set)
    speller: CombinedSpeller | None = None
    ambiguous: dict[tuple[str, ...], set[str]] = field(default_factory=dict)
    numbers: dict[str, set[int]] = field(default_factory=dict)
    #: per region, the identifiers its phrases spell: ``("g", 7)`` for the token ``g7``,
    #: ``("room", 7)`` for "room 7" / "room seven" (a word, then a number right after it)
    identifiers: dict[str, set[tuple[str, int]]] = field(default_factory=dict)
    _forms: list[tuple[str, str, Counter[str]]] | None = field(default=None, repr=False)
    _fuzzy_cache: dict[tuple[str, int | None], tuple[tuple[str, float], ...]] = field(
        default_factory=dict, repr=False
    )

    @property
    def names(self) -> list[str]:
        return [r.name for r in self.regions]

    # -- construction ------------------------------------------------------------------
    def _add(self, p: _Pattern) -> None:
        if not p.tokens:
            return
        lst = self.patterns.setdefault(p.tokens[0], [])
        for q in lst:
            if q.tokens == p.tokens and q.region == p.region and q.head == p.head:
                if p.score > q.score:
                    q.score, q.method, q.bare_ok = p.score, p.method, p.bare_ok or q.bare_ok
                return
        lst.append(p)
        self.words.update(p.tokens)

    def _add_phrase(self, region: str, toks: list[str], score: float, method: str) -> None:
        """Add a name-like phrase and the variants derived from it."""
        if not toks:
            return
        self.display.setdefault(region, []).append(" ".join(toks))
        nums = self.numbers.setdefault(region, set())
        idents = self.identifiers.setdefault(region, set())
        for i, t in enumerate(toks):
            if t.isdigit() or t in NUMBER_WORDS:
                n = int(t) if t.isdigit() else NUMBER_WORDS[t]
                nums.add(n)
                if i > 0 and toks[i - 1].isalpha():  # "room 7", "goal seven"
                    idents.add((toks[i - 1], n))
            elif t in ORDINAL_WORDS:
                nums.add(ORDINAL_WORDS[t])
            else:
                m = _ID_TOKEN.match(t)
                if m:
                    nums.add(int(m.group(2)))
                    idents.add((m.group(1), int(m.group(2))))
        # expand digits / number words inside the phrase
        variants: list[list[str]] = [[]]
        for t in toks:
            alts = [t]
            if t.isdigit():
                alts = number_variants(int(t))
            elif t in NUMBER_WORDS:
                alts = [t, str(NUMBER_WORDS[t])]
            variants = [[*v, a] for v in variants for a in alts][:16]
        last = toks[-1]
        head_class = last if len(toks) >= 2 and last in HEAD_SYNONYMS else None
        for v in variants:
            self._add(_Pattern(tuple(v), region, None, True, score, method))
            if head_class:
                mod = tuple(v[:-1])
                bare = bool(mod) and all(
                    w not in _FUNCTION_WORDS and not w.isdigit() and w not in ORDINAL_WORDS for w in mod
                )
                self._add(_Pattern(mod, region, head_class, bare, score * 0.97, "derived"))
        if head_class:
            self.heads.setdefault(head_class, set()).add(region)
            mod = tuple(toks[:-1])
            # "first floor" -> "floor 1", "floor one"; "landmark" prefix handled below
            if len(mod) == 1 and mod[0] in ORDINAL_WORDS:
                n = ORDINAL_WORDS[mod[0]]
                for h in HEAD_SYNONYMS[head_class]:
                    for num in number_variants(n):
                        self._add(_Pattern((h, num), region, None, True, score * 0.95, "derived"))
                        self._add(_Pattern((h, "number", num), region, None, True, score * 0.95, "derived"))
        # "landmark 3" -> "third landmark", "landmark number 3", "lm3"
        if len(toks) == 2 and (toks[1].isdigit() or toks[1] in NUMBER_WORDS):
            n = int(toks[1]) if toks[1].isdigit() else NUMBER_WORDS[toks[1]]
            head = toks[0]
            self.heads.setdefault(head, set()).add(region)
            syns = HEAD_SYNONYMS.get(head, (head,))
            for h in dict.fromkeys((head, *syns)):
                for num in number_variants(n):
                    self._add(_Pattern((h, num), region, None, True, score * 0.95, "derived"))
                    self._add(_Pattern((h, "number", num), region, None, True, score * 0.95, "derived"))
                for o in ordinal_variants(n):
                    self._add(_Pattern((o, h), region, None, True, score * 0.95, "derived"))

    def _add_region(self, r: RegionInfo) -> None:
        name_toks = tokenize(r.name)
        self._add_phrase(r.name, name_toks, 1.0, "name")
        # a name that is one short token of letters+digits: g1 -> g 1, goal 1, goal one
        if len(name_toks) == 1:
            t = name_toks[0]
            i = len(t)
            while i > 0 and t[i - 1].isdigit():
                i -= 1
            prefix, digits = t[:i], t[i:]
            if prefix and digits:
                self._add_phrase(r.name, [prefix, digits], 0.98, "name")
                for noun in ABBREVIATIONS.get(prefix, ()):
                    self._add_phrase(r.name, [noun, digits], 0.95, "derived")
        # names that are also function words ("us", "start", "in") are weak: see find_mentions
        if len(name_toks) == 1 and (
            name_toks[0] in _FUNCTION_WORDS or (len(name_toks[0]) <= 2 and name_toks[0].isalpha())
        ):
            for p in self.patterns.get(name_toks[0], []):
                if p.region == r.name and p.tokens == tuple(name_toks):
                    p.weak = True
        for a in r.aliases:
            self._add_phrase(r.name, tokenize(a), 1.0, "alias")
        if r.description:
            self._add_named_kind(r)
            d = [t for t in tokenize(r.description) if t not in (".", ",", ";", "!", "?")]
            while d and d[0] in _DETERMINERS:
                d = d[1:]
            if 0 < len(d) <= 6:
                self._add_phrase(r.name, d, 0.95, "description")
            # its leading noun phrase: "medical center with an emergency room" -> "medical center"
            for k, w in enumerate(d):
                if w in _DESCRIPTION_BREAKS:
                    if 0 < k <= 4 and k < len(d):
                        self._add_phrase(r.name, d[:k], 0.9, "description")
                    break

    def _add_named_kind(self, r: RegionInfo) -> None:
        """A description "Proper Name (kind)", as maps of towns give them: the proper name,
        the name without its last word when that word is generic ("Marlow Grand" for
        "Marlow Grand Hotel"), its first word when it is distinctive ("Plover"), and the
        kind ("the bakery"; a kind shared by several places is ambiguous when used)."""
        m = _NAMED_KIND.match(r.description.strip())
        if m is None:
            return
        proper = [t for t in tokenize(m.group(1)) if t.isalnum()]
        kind = [t for t in tokenize(m.group(2)) if t.isalnum()]
        while proper and proper[0] in _DETERMINERS:
            proper = proper[1:]
        if proper:
            self._add_phrase(r.name, proper, 0.97, "description")
            # the name as written, abbreviation dots included ("St. Odran's Church")
            raw = [t for t in tokenize(m.group(1)) if t.isalnum() or t == "."]
            while raw and raw[0] in _DETERMINERS:
                raw = raw[1:]
            if raw != proper and raw and raw[-1] != ".":
                self._add_phrase(r.name, raw, 0.97, "description")
            if len(proper) >= 2 and (
                proper[-1] in kind or proper[-1] in GENERIC_NOUNS or proper[-1] in _PLACE_WORDS
            ):
                self._add_phrase(r.name, proper[:-1], 0.9, "description")
            # a generic first word left out: "Hotel Juniper" -> "Juniper"
            # (only when the rest is a name: not "A" of "Dock A", not "5" of "Hotel 5")
            rest = proper[1:]
            if (
                rest
                and (proper[0] in kind or proper[0] in _PLACE_WORDS)
                and any(len(w) > 2 and w.isalpha() and w not in _FUNCTION_WORDS for w in rest)
            ):
                self._add_phrase(r.name, rest, 0.9, "description")
            # a leading part of a longer name: "Paper Moon" for "Paper Moon Books"
            for k in range(2, len(proper)):
                if proper[k - 1] not in _FUNCTION_WORDS and proper[k - 1] not in _DESCRIPTION_BREAKS:
                    self._add_phrase(r.name, proper[:k], 0.88, "description")
            if len(proper) >= 2 and proper[0] not in _FUNCTION_WORDS and proper[0] not in GENERIC_NOUNS:
                self._add(_Pattern((proper[0],), r.name, None, True, 0.85, "description"))
            # a place word ending the name is a kind too ("Harrow Fresh Market": "the market")
            if len(proper) >= 2 and proper[-1] in _KIND_HEADS and proper[-1] not in HEAD_SYNONYMS:
                self._add(_Pattern((proper[-1],), r.name, None, True, 0.8, "kind"))
        if kind:
            self._add_phrase(r.name, kind, 0.9, "kind")
            # the head of a kind names it alone: "the restaurant" for a Thai restaurant
            if len(kind) >= 2 and kind[-1] in _KIND_HEADS and kind[-1] not in HEAD_SYNONYMS:
                self._add(_Pattern((kind[-1],), r.name, None, True, 0.8, "kind"))

    def _finish(self) -> None:
        # A bare modifier ("green") shared by several regions is not a name of either.
        by_tokens: dict[tuple[str, ...], set[str]] = {}
        for lst in self.patterns.values():
            for p in lst:
                if p.head is not None and p.bare_ok:
                    by_tokens.setdefault(p.tokens, set()).add(p.region)
        for toks, regs in by_tokens.items():
            if len(regs) > 1:
                self.ambiguous[toks] = set(regs)
                for p in self.patterns[toks[0]]:
                    if p.tokens == toks and p.head is not None:
                        p.bare_ok = False
        for h, syns in HEAD_SYNONYMS.items():
            if h in self.heads:
                self.words.update(syns)
        region_words = {w for w in self.words if w.isalpha()}
        self.speller = CombinedSpeller(SpellCorrector(region_words), _keyword_speller())

    # -- matching --------------------------------------------------------------------------
    def _match_at(self, toks: Sequence[str], i: int) -> list[tuple[int, _Pattern, float, bool]]:
        """Candidate matches at position ``i``: (end, pattern, score, head_consumed)."""
        out: list[tuple[int, _Pattern, float, bool]] = []
        if i >= len(toks):  # a list cut off at the end of the text ("go to g1 first,")
            return out
        for p in self.patterns.get(toks[i], ()):
            n = len(p.tokens)
            if tuple(toks[i : i + n]) != p.tokens:
                continue
            j = i + n
            consumed = False
            score = p.score
            if p.head is not None:
                syns = HEAD_SYNONYMS[p.head]
                k = j
                while (
                    k < len(toks)
                    and k - j < 2
                    and (
                        toks[k] in syns
                        or (toks[k] in ADJECTIVES and k + 1 < len(toks) and toks[k + 1] in syns)
                    )
                ):
                    k += 1
                if k > j:
                    consumed = True
                    if p.head not in toks[j:k] and not any(t.rstrip("s") == p.head for t in toks[j:k]):
                        score *= 0.97
                    j = k
                elif not p.bare_ok:
                    continue
                else:
                    score *= 0.9
            out.append((j, p, score, consumed))
        return out

    def find_mentions(self, toks: Sequence[str]) -> list[Mention]:
        """Find region phrases in normalised tokens (longest match first).

        Raises
        ------
        AmbiguousReferenceError
            When the longest phrase at some position names several regions.
        """
        mentions: list[Mention] = []
        i = 0
        n = len(toks)
        while i < n:
            cands = self._match_at(toks, i)
            # head sharing: "the red or blue room", "first and third floor"
            if not cands:
                cands = self._shared_head(toks, i)
            if not cands:
                i += 1
                continue
            end = max(c[0] for c in cands)
            best = [c for c in cands if c[0] == end]
            top = max(c[2] for c in best)
            best = [c for c in best if c[2] >= top - 1e-9]
            regs = sorted({c[1].region for c in best})
            pat = best[0][1]
            if pat.weak and not self._weak_ok(toks, i, end, pat.region, mentions):
                i += 1
                continue
            phrase = " ".join(toks[i:end])
            if len(regs) > 1:
                # a kind next to the name of one of its places: "the Andaz hotel", "the hotel Andaz"
                prev = mentions[-1] if mentions and mentions[-1].end == i else None
                if prev is not None and len(prev.regions) == 1 and prev.regions[0] in regs:
                    mentions[-1] = Mention(
                        prev.start, end, prev.regions, f"{prev.phrase} {phrase}", prev.score, prev.method
                    )
                    i = end
                    continue
                nxt = self._match_at(toks, end)
                if nxt:
                    nend = max(c[0] for c in nxt)
                    nbest = [c for c in nxt if c[0] == nend]
                    ntop = max(c[2] for c in nbest)
                    nregs = {c[1].region for c in nbest if c[2] >= ntop - 1e-9}
                    if len(nregs) == 1 and next(iter(nregs)) in regs and not nbest[0][1].weak:
                        npat = nbest[0][1]
                        mentions.append(
                            Mention(
                                i, nend, tuple(nregs), " ".join(toks[i:nend]), round(ntop, 3), npat.method
                            )
                        )
                        i = nend
                        continue
                # an unknown word before a shared kind word ("the noodle shop"): the longer
                # phrase is for fuzzy matching or the embedding model to resolve, not "shop"
                if (
                    pat.method == "kind"
                    and len(pat.tokens) == 1
                    and i > 0
                    and (not mentions or mentions[-1].end < i)
                    and toks[i - 1].isalpha()
                    and toks[i - 1] not in _FUNCTION_WORDS
                    and toks[i - 1] not in ADJECTIVES
                    and toks[i - 1] not in GENERIC_NOUNS
                ):
                    i = end
                    continue
                raise ambiguous_error(phrase, [(r, top) for r in regs])
            mentions.append(Mention(i, end, (regs[0],), phrase, round(top, 3), pat.method))
            i = end
        # merge adjacent mentions of the same region ("the unsafe zone us")
        merged: list[Mention] = []
        for m in mentions:
            if merged and merged[-1].end == m.start and merged[-1].regions == m.regions:
                prev = merged[-1]
                merged[-1] = Mention(
                    prev.start,
                    m.end,
                    prev.regions,
                    prev.phrase + " " + m.phrase,
                    max(prev.score, m.score),
                    prev.method if prev.score >= m.score else m.method,
                )
            else:
                merged.append(m)
        return self._head_refs(toks, merged)

    def _shared_head(self, toks: Sequence[str], i: int) -> list[tuple[int, _Pattern, float, bool]]:
        out = []
        for p in self.patterns.get(toks[i], ()):
            if p.head is None or p.bare_ok:
                continue
            n = len(p.tokens)
            if tuple(toks[i : i + n]) != p.tokens:
                continue
            j = i + n
            if j < len(toks) and toks[j] in ("and", "or", ",", "nor"):
                k = j + 1
                if k < len(toks) and toks[k] in ("the", "a"):
                    k += 1
                for _end, q, _score, consumed in self._match_at(toks, k):
                    if q.head == p.head and consumed:
                        out.append((j, p, p.score * 0.95, False))
                        break
        return out

    def _weak_ok(self, toks: Sequence[str], i: int, end: int, region: str, mentions: list[Mention]) -> bool:
        if i > 0 and toks[i - 1] in _SLOT_WORDS:
            return True
        if mentions and mentions[-1].end == i and mentions[-1].regions == (region,):
            return True
        return any(p[1].region == region for p in (self._match_at(toks, end) if end < len(toks) else ()))

    def _head_refs(self, toks: Sequence[str], mentions: list[Mention]) -> list[Mention]:
        """Definite head nouns ("the landmark") that stand for an earlier mention."""
        covered: set[int] = set()
        for m in mentions:
            covered.update(range(m.start, m.end))
        extra = []
        for i, t in enumerate(toks):
            if i in covered or i == 0 or toks[i - 1] not in ("the", "that", "this", "said"):
                continue
            head = t[:-1] if t.endswith("s") and t[:-1] in self.heads else t
            if head not in self.heads or head not in STRONG_HEADS:
                continue
            if i + 1 < len(toks) and toks[i + 1] in _NEGATORS_AFTER:
                continue
            regs = tuple(sorted(self.heads[head]))
            extra.append(Mention(i - 1, i + 1, regs, f"{toks[i - 1]} {t}", 0.9, "anaphora", "headref", head))
        if not extra:
            return mentions
        return sorted(mentions + extra, key=lambda m: m.start)

    # -- phrases the index does not know ------------------------------------------------
    def compatible(self, phrase: str | Sequence[str]) -> set[str] | None:
        """The regions a phrase that states a number or an identifier can mean, or ``None``
        when the phrase states neither.

        "g7", "room 12" or "the 3 tower" name a particular place: a region qualifies only
        when it carries every number of the phrase (in its name, aliases or description)
        and, for an identifier such as ``g7``, an identifier with the same number whose
        word the letters abbreviate: the token ``g7`` or ``goal7``, or "goal 7" / "goal
        seven" (the number right after the word).  A number and an initial found apart
        do not make an identifier: "g7" is not ``seven_oaks_golf``.  So "visit g7" on a
        map with g1-g3 names no region, however similar the strings or their embeddings
        are.
        """
        toks = phrase.split() if isinstance(phrase, str) else list(phrase)
        nums, ids = phrase_numbers(toks)
        if not nums:
            return None
        out = set()
        for r in self.regions:
            have = self.numbers.get(r.name, set())
            if not nums <= have:
                continue
            idents = self.identifiers.get(r.name, set())
            if all(
                any(m == n and (w.startswith(p) or w in ABBREVIATIONS.get(p, ())) for w, m in idents)
                for p, n in ids
            ):
                out.add(r.name)
        return out

    def fuzzy(self, phrase: str, top: int | None = FUZZY_TOP) -> list[tuple[str, float]]:
        """Regions ranked by string similarity of ``phrase`` to their names, aliases and
        descriptions (``difflib`` ratio, best form per region), best ``top`` first (all with
        ``top=None``); only the :meth:`compatible` ones when the phrase states a number.

        On a map with hundreds of phrase forms the exact ratio is computed only where an
        upper bound on it (the longest-common-subsequence similarity of ``rapidfuzz``, or
        difflib's ``quick_ratio`` without it) could still reach the ``top`` best, so the
        ranking is the same as the full one.
        """
        key = (phrase, top)
        hit = self._fuzzy_cache.get(key)
        if hit is not None:
            return list(hit)
        allowed = self.compatible(phrase)
        if self._forms is None:
            self._forms = [
                (f, region, Counter(f)) for region, fs in self.display.items() for f in dict.fromkeys(fs)
            ]
        bounds: list[tuple[float, str, str]] = []
        if _indel_similarity is not None:
            # 2 * LCS / (len a + len b) >= difflib's ratio: its matching blocks are a common subsequence
            sims = _cdist(
                [phrase], [f for f, _r, _c in self._forms], scorer=_indel_similarity, dtype=np.float64
            )[0]
            bounds = [
                (float(b), f, region)
                for b, (f, region, _fc) in zip(sims, self._forms, strict=True)
                if allowed is None or region in allowed
            ]
        else:  # difflib's own quick_ratio bound: letters in common
            pc = Counter(phrase)
            lp = len(phrase)
            for f, region, fc in self._forms:
                total = lp + len(f)
                if total and (allowed is None or region in allowed):
                    bounds.append((2.0 * sum((pc & fc).values()) / total, f, region))
        bounds.sort(key=lambda b: -b[0])
        best: dict[str, float] = {}
        kth = -1.0  # the top-th best exact score so far
        for bound, f, region in bounds:
            if top is not None and kth > bound + 1e-6:  # (a tolerance for rounding)
                break  # no form left can enter the top
            s = difflib.SequenceMatcher(None, phrase, f).ratio()
            if s > best.get(region, 0.0):
                best[region] = s
                if top is not None and len(best) >= top:
                    kth = heapq.nlargest(top, best.values())[-1]
        ranked = sorted(best.items(), key=lambda kv: (-kv[1], kv[0]))
        if top is not None:
            ranked = ranked[:top]
        if len(self._fuzzy_cache) >= _FUZZY_CACHE:
            self._fuzzy_cache.pop(next(iter(self._fuzzy_cache)))
        self._fuzzy_cache[key] = tuple(ranked)
        return ranked


@lru_cache(maxsize=1)
def _keyword_speller() -> SpellCorrector:
    # Targets: words that start a keyword phrase.  Generic nouns and words found only
    # inside phrases are known but never targets ("moon" must become neither "room" nor
    # the "soon" of "as soon as").
    from .lexicon import iter_phrases

    heads = {toks[0] for _cat, toks in iter_phrases()}
    vocab = heads | set(NUMBER_WORDS) | set(ORDINAL_WORDS)
    known = COMMON_WORDS | FILLERS | ADJECTIVES | GENERIC_NOUNS
    return SpellCorrector(vocab, known)


_K = TypeVar("_K")
_V = TypeVar("_V")


def lru_get(cache: OrderedDict[_K, _V], key: _K, size: int, make: Callable[[], _V]) -> _V:
    """``cache[key]``, made by ``make()`` on a miss; the cache keeps the ``size`` most
    recently used entries (the least recently used one goes out first)."""
    value = cache.get(key)
    if value is None:
        value = make()
        cache[key] = value
        while len(cache) > size:
            cache.popitem(last=False)
    else:
        cache.move_to_end(key)
    return value


#: Region indices kept (least recently used out), one per set of regions.
INDEX_CACHE_SIZE = 64
_INDICES: OrderedDict[tuple[Any, ...], RegionIndex] = OrderedDict()
# The last regions object given (a tuple of RegionInfo only) and its index; empty before the first.
_LAST: list[tuple[tuple[RegionInfo, ...], RegionIndex]] = []


def _index_cached(regions: tuple[RegionInfo, ...]) -> RegionIndex:
    key = tuple((r.name, r.description, r.aliases) for r in regions)

    def build() -> RegionIndex:
        idx = RegionIndex(regions)
        for r in regions:
            idx._add_region(r)
        idx._finish()
        return idx

    return lru_get(_INDICES, key, INDEX_CACHE_SIZE, build)


def _cheap_key(regions: Any) -> tuple[Any, ...] | None:
    """The cache key of a list of names or region dicts without building RegionInfo
    objects (None when the input needs the full check of :func:`coerce_regions`)."""
    if not isinstance(regions, list) or not regions:
        return None
    key = []
    for x in regions:
        if isinstance(x, str):
            key.append((x, "", ()))
        elif isinstance(x, dict) and isinstance(x.get("name"), str):
            aliases = x.get("aliases") or ()
            if isinstance(aliases, str):
                aliases = (aliases,)
            elif not all(isinstance(a, str) for a in aliases):
                return None
            desc = x.get("description") or ""
            if not isinstance(desc, str):
                return None
            key.append((x["name"], desc, tuple(aliases)))
        else:
            return None
    return tuple(key)


def region_index(regions: Any) -> RegionIndex:
    """The (cached) :class:`RegionIndex` of a map or a list of regions.

    Indices are kept per set of regions (names, descriptions, aliases), at most
    :data:`INDEX_CACHE_SIZE`; a list of names or dicts already seen is looked up without
    being checked again.
    """
    if _LAST and _LAST[0][0] is regions:
        return _LAST[0][1]
    key = _cheap_key(regions)
    if key is not None:
        idx = _INDICES.get(key)
        if idx is not None:
            _INDICES.move_to_end(key)
            return idx
    infos = (
        regions
        if isinstance(regions, tuple) and all(isinstance(r, RegionInfo) for r in regions)
        else coerce_regions(regions)
    )
    idx = _index_cached(infos)
    if infos is regions:  # a tuple of RegionInfo: immutable, so its identity is its content
        _LAST[:] = [(infos, idx)]
    return idx


def content_words(words: Iterable[str]) -> list[str]:
    """The words of a phrase that could identify a place (not fillers, not generic nouns)."""
    return [
        w
        for w in words
        if w not in _FUNCTION_WORDS
        and w not in GENERIC_NOUNS
        and w not in ADJECTIVES
        and w not in _DETERMINERS
        and not w.isdigit()
        and w.isalnum()
    ]
