"""Text normalisation for the offline translator: casing, accents, contractions, tokens, typos.

Normalisation never changes what a command means:

* accented letters are folded, not deleted (NFKD, then combining marks dropped:
  "café" -> "cafe", "Crêperie" -> "creperie"; "ß" -> "ss", "ø" -> "o");
* contractions are expanded ("don't" -> "do not"); a word that is English as written is
  never read as a contraction ("were" stays "were");
* spelling is corrected only for words that are not English words (the word list of
  the ``pyspellchecker`` package, :func:`english_words`), and never out of or into a
  polarity-bearing word (:data:`POLARITY_WORDS`: "not", "except", "avoid", "until",
  "unless", "without", "including", ...), except for a typo that is the polarity word
  with two adjacent letters swapped or one letter doubled ("aviod", "untill"), which has
  no other reading.

>>> tokenize("Don't go thru the Blue-Room, then visit g1!")
['do', 'not', 'go', 'thru', 'the', 'blue', 'room', ',', 'then', 'visit', 'g1', '!']
>>> tokenize("Visit the café")
['visit', 'the', 'cafe']
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Callable, Iterable
from functools import lru_cache

from .lexicon import NUMBER_WORDS, WORD_OF_NUMBER, WORD_OF_ORDINAL

__all__ = [
    "POLARITY_WORDS",
    "CombinedSpeller",
    "SpellCorrector",
    "damerau_levenshtein",
    "english_words",
    "fold_accents",
    "is_english_word",
    "normalize_text",
    "tokenize",
]


_CONTRACTIONS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"\bcan'?t\b"), "can not"),
    (re.compile(r"\bwon'?t\b"), "will not"),
    (re.compile(r"\bshan'?t\b"), "shall not"),
    (re.compile(r"\bain'?t\b"), "is not"),
    (
        re.compile(
            r"\b(do|does|did|is|are|was|were|should|would|could|must|need|have|has|had|may|might)n'?t\b"
        ),
        r"\1 not",
    ),
    (re.compile(r"(\w)n't\b"), r"\1 not"),
    (re.compile(r"\s+n'?t\b"), " not"),
    (re.compile(r"\b(you|we|they|i)'?ve\b"), r"\1 have"),
    (re.compile(r"'ve\b"), " have"),
    (re.compile(r"\b(you|they)'?re\b"), r"\1 are"),
    (re.compile(r"\bwe're\b"), "we are"),  # "were" is a word
    (re.compile(r"'re\b"), " are"),
    (re.compile(r"'ll\b"), " will"),
    (re.compile(r"\bi'?m\b"), "i am"),
    (re.compile(r"'d\b"), " would"),
    (re.compile(r"\blet'?s\b"), "let us"),
    (re.compile(r"\b(it|that|there|here|what|who|where|this)'s\b"), r"\1 is"),
    (re.compile(r"\b(it|that|there)s\b(?=\s+(?:not|no|a|an|the|ok|okay|fine|allowed)\b)"), r"\1 is"),
    (re.compile(r"'s\b"), ""),
    (re.compile(r"\s+'s\b"), ""),
    (re.compile(r"'"), " "),
]

_SYMBOLS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(r"->|=>|-->"), " then "),
    (re.compile(r"&&?|\+"), " and "),
    (re.compile(r"(?<=[a-z0-9])\s*/\s*(?=[a-z0-9])"), " or "),
    (re.compile(r"#\s*(?=\d)"), " number "),
    (re.compile(r"(?<=[a-z0-9])[_-]+(?=[a-z0-9])"), " "),
    (re.compile(r"[_\"“”()\[\]{}<>*]"), " "),
    (re.compile(r"\.\.+"), " . "),
]

_TOKEN = re.compile(r"\d+(?:st|nd|rd|th)\b|[a-z]+\d+[a-z]*|\d+|[a-z]+|[.,;:!?]|--")
_SPLIT_ALNUM = re.compile(r"([a-z]{3,})(\d+)\Z")
_NUMERIC_ORDINAL = re.compile(r"(\d+)(?:st|nd|rd|th)\Z")

# Letters that NFKD does not decompose into a base letter and a combining mark.
_FOLD_EXTRA = str.maketrans(
    {"ø": "o", "æ": "ae", "œ": "oe", "ł": "l", "đ": "d", "ð": "d", "þ": "th", "ı": "i", "ħ": "h", "ŧ": "t"}
)

_NO_APOSTROPHE = {
    "dont": "do not",
    "doesnt": "does not",
    "didnt": "did not",
    "isnt": "is not",
    "arent": "are not",
    "wasnt": "was not",
    "werent": "were not",
    "shouldnt": "should not",
    "wouldnt": "would not",
    "couldnt": "could not",
    "havent": "have not",
    "hasnt": "has not",
    "hadnt": "had not",
    "mustnt": "must not",
    "neednt": "need not",
    "youve": "you have",
    "youre": "you are",
    "weve": "we have",
    "theyre": "they are",
    "ive": "i have",
    "cant": "can not",
    "wont": "will not",
    "thats": "that is",
    "theres": "there is",
    "whats": "what is",
    "lets": "let us",
    # frequent short typos the speller leaves alone (it skips words under 4 letters)
    "teh": "the",
    "hte": "the",
    "adn": "and",
    "nad": "and",
    "ot": "to",
    "thn": "then",
    "thne": "then",
    "tehn": "then",
    "nto": "into",
    "pls": "please",
    "plz": "please",
    "u": "you",
    "ur": "your",
    "b4": "before",
}

#: Words whose presence, absence or replacement changes the polarity or scope of a task.
#: The speller never changes one of them, and changes a misspelling into one only when the
#: misspelling is the word with two adjacent letters swapped or one letter doubled.
POLARITY_WORDS: frozenset[str] = frozenset(
    """
    not no nor never neither none nothing nowhere nobody without except excepting exception
    excluding exclude excludes excluded include includes included including inclusive but
    avoid avoids avoided avoiding avoidance forbid forbids forbidden forbidding prohibit
    prohibits prohibited prohibiting disallow disallowed ban banned allow allows allowed
    allowing permit permits permitted may must cannot can unless until till before after
    once whenever while only always ever forever ever again first last leave leaves leaving
    left stay stays staying remain remains remaining stop stops stopping keep keeps keeping
    away outside inside off limits instead other else otherwise either
    """.split()  # noqa: SIM905
)


def normalize_text(text: str) -> str:
    """Lower-case, expand contractions and spell symbols as words.

    Parameters
    ----------
    text : str
        A command in English.

    Returns
    -------
    str
        The normalised text, tokens separated by single spaces.
    """
    return " ".join(tokenize(text))


def fold_accents(text: str) -> str:
    """Case-folded text with accents folded to their base letters, never deleted.

    >>> fold_accents("Café Señora Straße Ørsted")
    'cafe senora strasse orsted'
    """
    s = unicodedata.normalize("NFKD", text.casefold())
    s = "".join(c for c in s if not unicodedata.combining(c))
    return unicodedata.normalize("NFKC", s.translate(_FOLD_EXTRA))


@lru_cache(maxsize=1)
def english_words() -> frozenset[str]:
    """The English word list (``pyspellchecker``'s dictionary, about 160,000 words).

    Loaded on first use (about 0.3 s). Without the package the list is empty, and then
    :class:`SpellCorrector` corrects nothing (a word it cannot check is left alone).
    """
    try:
        from spellchecker import SpellChecker
    except ImportError:
        import warnings

        warnings.warn(
            "pyspellchecker is not installed: spelling correction is off (pip install pyspellchecker)",
            RuntimeWarning,
            stacklevel=2,
        )
        return frozenset()
    return frozenset(SpellChecker(language="en").word_frequency.dictionary)


def is_english_word(word: str) -> bool:
    """Whether ``word`` (lower case) is in :func:`english_words`."""
    return word in english_words()


def _leave_alone(word: str) -> bool:
    # a polarity word, an English word, or no word list to tell (then nothing is corrected)
    words = english_words()
    return word in POLARITY_WORDS or not words or word in words


def _safe_polarity_edit(word: str, target: str) -> bool:
    """``word`` is ``target`` with two adjacent letters swapped, or one letter doubled."""
    if len(word) == len(target):
        diff = [i for i in range(len(word)) if word[i] != target[i]]
        return (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and word[diff[0]] == target[diff[1]]
            and word[diff[1]] == target[diff[0]]
        )
    if len(word) == len(target) + 1:
        for i in range(1, len(word)):
            if word[i] == word[i - 1] and word[:i] + word[i + 1 :] == target:
                return True
    return False


def _correction_allowed(word: str, target: str) -> bool:
    if word in POLARITY_WORDS:
        return False
    if target in POLARITY_WORDS:
        return _safe_polarity_edit(word, target)
    return True


def tokenize(text: str) -> list[str]:
    """Split a command into normalised tokens.

    Folds case and accents (``Café`` -> ``cafe``), expands contractions (``don't`` ->
    ``do not``, ``do n't`` -> ``do not``, ``you've`` -> ``you have``), spells ``&`` and
    ``->``, splits names such as ``landmark3`` into ``landmark 3`` (short ones such as
    ``g1`` stay whole), turns ordinals into words (``1st`` -> ``first``), drops a repeated
    function word ("go to to") and keeps punctuation as tokens.
    """
    if not isinstance(text, str):
        raise TypeError(f"expected a string, got {type(text).__name__}")
    return list(_tokenize_cached(text))


@lru_cache(maxsize=4096)
def _tokenize_cached(text: str) -> tuple[str, ...]:
    s = fold_accents(text).lower()
    s = s.replace("\u2019", "'").replace("\u2018", "'").replace("`", "'").replace("\u00b4", "'")
    for pat, rep in _CONTRACTIONS:
        s = pat.sub(rep, s)
    for pat, rep in _SYMBOLS:
        s = pat.sub(rep, s)
    out: list[str] = []
    for tok in _TOKEN.findall(s):
        m = _NUMERIC_ORDINAL.match(tok)
        if m:
            val = int(m.group(1))
            out.append(WORD_OF_ORDINAL.get(val, m.group(1)))
            continue
        m = _SPLIT_ALNUM.match(tok)
        if m:
            out.extend((m.group(1), m.group(2)))
            continue
        exp = _NO_APOSTROPHE.get(tok)
        if exp:
            out.extend(exp.split())
            continue
        out.append(tok)
    # stuttered function words ("go to to", "or or")
    dedup: list[str] = []
    for tok in out:
        if dedup and tok == dedup[-1] and tok in ("to", "the", "or", "and", "a", "an", ",", "."):
            continue
        dedup.append(tok)
    return tuple(dedup)


def damerau_levenshtein(a: str, b: str) -> int:
    """Optimal-string-alignment edit distance (insert, delete, substitute, transpose)."""
    if a == b:
        return 0
    la, lb = len(a), len(b)
    if not la:
        return lb
    if not lb:
        return la
    prev2: list[int] | None = None
    prev = list(range(lb + 1))
    for i in range(1, la + 1):
        cur = [i] + [0] * lb
        ca = a[i - 1]
        for j in range(1, lb + 1):
            cost = 0 if ca == b[j - 1] else 1
            v = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if prev2 is not None and i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == b[j - 1]:
                v = min(v, prev2[j - 2] + 1)
            cur[j] = v
        prev2, prev = prev, cur
    return prev[lb]


def _deletes(word: str, depth: int) -> set[str]:
    out = {word}
    frontier = {word}
    for _ in range(depth):
        nxt = set()
        for w in frontier:
            for i in range(len(w)):
                nxt.add(w[:i] + w[i + 1 :])
        out |= nxt
        frontier = nxt
    return out


def _correct_tokens(
    correct: Callable[[str], str | None], tokens: list[str]
) -> tuple[list[str], list[tuple[str, str]]]:
    """Every token through ``correct``: the new tokens and the ``(was, now)`` changes."""
    out: list[str] = []
    changes: list[tuple[str, str]] = []
    for t in tokens:
        c = correct(t)
        if c is not None and c != t:
            changes.append((t, c))
            out.append(c)
        else:
            out.append(t)
    return out, changes


class SpellCorrector:
    """Corrects misspelt words to the nearest word of a vocabulary (symmetric-delete index).

    Parameters
    ----------
    vocabulary : iterable of str
        Words a misspelling may be corrected to, in priority order of groups: earlier
        groups win ties (see ``priority``).
    known : iterable of str
        Words that are correct as written and never changed (vocabulary words are known too).
    priority : dict of str to int, optional
        Lower value wins a tie between candidates at the same distance (region words
        before keywords, for instance).

    Notes
    -----
    Words of 4-6 letters are corrected at edit distance 1, longer words at distance 2;
    words of 3 letters or fewer, numbers, known words and English words
    (:func:`english_words`) are left alone, and polarity-bearing words are neither
    corrected nor corrected into, except as :data:`POLARITY_WORDS` says.
    """

    def __init__(
        self,
        vocabulary: Iterable[str],
        known: Iterable[str] = (),
        priority: dict[str, int] | None = None,
    ) -> None:
        self.vocabulary = frozenset(w for w in vocabulary if w.isalpha() and len(w) >= 3)
        self.known = frozenset(known) | self.vocabulary
        self.priority = dict(priority or {})
        self._index: dict[str, set[str]] = {}
        for w in self.vocabulary:
            for d in _deletes(w, 2 if len(w) >= 6 else 1):
                self._index.setdefault(d, set()).add(w)
        self._cache: dict[str, str | None] = {}

    def _candidates(self, word: str) -> list[tuple[int, str]]:
        max_d = 2 if len(word) >= 7 else 1
        cands: set[str] = set()
        for d in _deletes(word, max_d):
            cands |= self._index.get(d, set())
        out = []
        for c in cands:
            dist = damerau_levenshtein(word, c)
            if dist <= max_d and not (dist == 2 and len(c) < 6):
                out.append((dist, c))
        return out

    def blocked(self, word: str) -> bool:
        """Whether ``word`` is a misspelling of a polarity word that may not be corrected
        into it ("nver" for "never"): then it is corrected into nothing else either."""
        if not word.isalpha() or len(word) < 4:
            return False
        return any(
            c in POLARITY_WORDS and not _correction_allowed(word, c) for _d, c in self._candidates(word)
        )

    def best(self, word: str) -> tuple[int, int, int, str] | None:
        """``(distance, priority, length difference, candidate)`` of the best correction."""
        if not word.isalpha() or len(word) < 4 or word in POLARITY_WORDS:
            return None
        best: tuple[int, int, int, str] | None = None
        for dist, c in self._candidates(word):
            if c in POLARITY_WORDS and not _correction_allowed(word, c):
                return None  # a polarity word it may not become: it becomes nothing else
            key = (dist, self.priority.get(c, 9), abs(len(c) - len(word)), c)
            if best is None or key < best:
                best = key
        return best

    def correct(self, word: str) -> str | None:
        """The correction of ``word``, or ``None`` when it is known, an English word, a
        polarity word or too far from every word."""
        return _cached_correction(word, self.known, self._cache, self._nearest)

    def _nearest(self, word: str) -> str | None:
        b = self.best(word)
        return b[3] if b else None

    def correct_tokens(self, tokens: list[str]) -> tuple[list[str], list[tuple[str, str]]]:
        """Correct every token; returns the new tokens and the ``(was, now)`` changes."""
        return _correct_tokens(self.correct, tokens)


def _cached_correction(
    word: str,
    known: frozenset[str],
    cache: dict[str, str | None],
    nearest: Callable[[str], str | None],
) -> str | None:
    """The correction of ``word`` found by ``nearest``, memoised in ``cache``; ``None`` for a
    known word, a non-word, a short word, or one to be left alone."""
    if word in known or not word.isalpha() or len(word) < 4:
        return None
    if word in cache:
        return cache[word]
    res = None if _leave_alone(word) else nearest(word)
    cache[word] = res
    return res


class CombinedSpeller:
    """Several :class:`SpellCorrector` objects consulted together (the nearest candidate
    wins; on a tie the earlier corrector wins).  Lets a large shared keyword corrector be
    built once and a small per-map corrector for region words be built per map."""

    def __init__(self, *parts: SpellCorrector) -> None:
        self.parts = parts
        self.known = frozenset().union(*(p.known for p in parts))
        self._cache: dict[str, str | None] = {}

    def correct(self, word: str) -> str | None:
        """As :meth:`SpellCorrector.correct`, over all the parts (nearest wins, then the
        earlier part)."""
        return _cached_correction(word, self.known, self._cache, self._nearest)

    def _nearest(self, word: str) -> str | None:
        if any(p.blocked(word) for p in self.parts):
            return None
        best: tuple[tuple[int, int, int, int, str], str] | None = None
        for k, p in enumerate(self.parts):
            b = p.best(word)
            if b is not None:
                key = (b[0], k, b[1], b[2], b[3])
                if best is None or key < best[0]:
                    best = (key, b[3])
        return best[1] if best else None

    def correct_tokens(self, tokens: list[str]) -> tuple[list[str], list[tuple[str, str]]]:
        """As :meth:`SpellCorrector.correct_tokens`, over all the parts."""
        return _correct_tokens(self.correct, tokens)


def number_value(token: str) -> int | None:
    """``3``, ``three`` -> 3; ``once`` -> 1, ``twice`` -> 2, ``thrice`` -> 3; else ``None``."""
    if token.isdigit():
        return int(token)
    if token in NUMBER_WORDS:
        return NUMBER_WORDS[token]
    return {"once": 1, "twice": 2, "thrice": 3}.get(token)


def number_variants(value: int) -> list[str]:
    """Spellings of a number inside a region name: ``3`` -> ``["3", "three"]``."""
    out = [str(value)]
    if value in WORD_OF_NUMBER:
        out.append(WORD_OF_NUMBER[value])
    return out


def ordinal_variants(value: int) -> list[str]:
    """``1`` -> ``["first"]`` (the tokenizer already turns ``1st`` into ``first``)."""
    return [WORD_OF_ORDINAL[value]] if value in WORD_OF_ORDINAL else []
