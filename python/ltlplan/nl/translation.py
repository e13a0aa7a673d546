"""``translate(text, regions)``: the entry point of the natural-language front end."""

from __future__ import annotations

import re
import time
from typing import Any

from ..ltl.checks import is_satisfiable
from ..ltl.formula import Formula
from .grammar import GrammarResult, parse_task
from .grammar import lexicon as grammar_lexicon
from .errors import AmbiguousTaskError, GroundingError, TranslationError
from .grounding import (
    Grounding,
    Mention,
    RegionIndex,
    ambiguous_error,
    content_words,
    region_index,
    unknown_error,
)
from .logic import english, equivalent
from .normalize import tokenize
from .result import Translation
from .rules import Clause, RuleResult, translate_rules

__all__ = ["METHODS", "Translation", "translate"]

_DROP = frozenset({"the", "a", "an", "that", "this"})

METHODS = ("rules", "llm", "api")


class _NeedVectors(Exception):
    """The first phrase of a command that needs the embedding model was met (see
    :func:`_rules_batched`)."""


class _PhraseResolver:
    """Resolves place phrases the region index does not know: fuzzy names, then
    sentence embeddings (when enabled), else an error with candidates."""

    def __init__(
        self, index: RegionIndex, embeddings: Any, fuzzy_threshold: float, margin: float, notes: list[str]
    ) -> None:
        self.index = index
        self.embeddings = embeddings
        self.fuzzy_threshold = fuzzy_threshold
        self.margin = margin
        self.notes = notes
        self.embedding_state = "off" if embeddings is False or embeddings is None else "not needed"
        self.deferring = False  # raise _NeedVectors instead of asking the model
        self.collect: list[str] | None = None  # the collecting pass: phrases the model would get
        self.batched = False  # this command's phrases for the model were encoded together

    def __call__(self, prep: str, words: list[str], clause: Clause) -> Mention | None:
        phrase = " ".join(words)
        key = tuple(w for w in words if w not in _DROP)
        for n in range(len(key), 0, -1):  # "the blue" when both blue_room and blue_zone exist
            for i in range(len(key) - n + 1):
                regs = self.index.ambiguous.get(key[i : i + n])
                if regs:
                    raise ambiguous_error(phrase, [(r, 0.9) for r in sorted(regs)])
        # origins ("from the pink room"), rooms left behind and implicit objects are not
        # goals: an unknown phrase there is ignored rather than reported
        lenient = prep in ("FROM", "IMPLICIT") or "LEAVE" in clause.verbs or bool(clause.items)
        fz = self.index.fuzzy(phrase)
        if fz and fz[0][1] >= self.fuzzy_threshold and (len(fz) == 1 or fz[0][1] - fz[1][1] >= 0.08):
            self.notes.append(f"'{phrase}' read as {fz[0][0]} (fuzzy match {fz[0][1]:.2f})")
            return Mention(-1, -1, (fz[0][0],), phrase, round(fz[0][1], 3), "fuzzy")
        emb = self._embedder()
        if emb is not None:
            if self.collect is not None:
                self.collect.append(phrase)
                return Mention(-1, -1, (self.index.names[0],), phrase, 0.0, "embedding")
            if (
                self.deferring
                and hasattr(emb, "prefetch")  # a grounder without batching ranks each phrase alone
                and getattr(emb, "needs_vector", lambda p, r: True)(phrase, self.index.regions)
            ):
                raise _NeedVectors  # (a phrase already encoded is ranked at once)
            ranked = emb.rank(phrase, self.index.regions)
            if ranked:
                best, score = ranked[0]
                second = ranked[1][1] if len(ranked) > 1 else -1.0
                if score >= emb.threshold and score - second >= self.margin:
                    self.notes.append(f"'{phrase}' read as {best} (embedding similarity {score:.2f})")
                    return Mention(-1, -1, (best,), phrase, round(float(score), 3), "embedding")
                if lenient:
                    self.notes.append(f"ignored the phrase '{phrase}' (no region matches it)")
                    return None
                if score >= emb.threshold:
                    close = [(r, round(float(s), 3)) for r, s in ranked[:4] if score - s < self.margin]
                    raise ambiguous_error(phrase, close)
                raise unknown_error(
                    phrase, [(r, round(float(s), 3)) for r, s in ranked[:3]], self.index.names
                )
        if lenient:
            self.notes.append(f"ignored the phrase '{phrase}' (no region matches it)")
            return None
        raise unknown_error(phrase, [(r, round(s, 3)) for r, s in fz[:3]], self.index.names)

    def _embedder(self) -> Any:
        if self.embeddings is False or self.embeddings is None:
            return None
        if self.embeddings is True or self.embeddings == "auto":
            from .embeddings import default_grounder

            g = default_grounder(required=self.embeddings is True)
            if g is None:
                self.embedding_state = "unavailable"
                return None
        else:
            g = self.embeddings
        self.embedding_state = "consulted"
        return g


def _groundings(mentions: list[Mention]) -> dict[str, Grounding]:
    out: dict[str, Grounding] = {}
    for m in mentions:
        if m.phrase not in out:
            out[m.phrase] = Grounding(m.phrase, m.regions[0], float(m.score), m.method)
    return out


#: What the grammar translator does when no derivation covers the command:
#: ``"vocabulary"`` (default): use the clause rules only when every word of the command
#: is in their vocabulary (else refuse); ``"always"``: always use them; ``"never"``: refuse.
FALLBACKS = ("vocabulary", "always", "never")


def _equivalence_classes(formulas: list[Formula]) -> list[list[Formula]]:
    classes: list[list[Formula]] = []
    for f in formulas:
        for c in classes:
            try:
                same = equivalent(c[0], f)
            except ValueError:  # too many propositions to compare: count them as different
                same = False
            if same:
                c.append(f)
                break
        else:
            classes.append([f])
    return classes


def _unknown_words(toks: list[str], mentions: list[Mention]) -> list[str]:
    """Words of the command that neither translator's vocabulary knows."""
    covered = {i for m in mentions for i in range(m.start, m.end)}
    known = grammar_lexicon().words()
    return [w for w in content_words(t for i, t in enumerate(toks) if i not in covered) if w not in known]


_NEGATING_MODIFIERS = frozenset({"non", "not", "no", "other", "except", "anti", "un", "without", "outside"})
_IGNORED = re.compile(r"ignored the phrase '([^']*)'")


def _unreadable(exc: BaseException) -> TranslationError:
    """The documented refusal for a defect of the translator (not of the command)."""
    return TranslationError(
        f"the translator could not read this command ({type(exc).__name__}: {exc}); "
        "rephrase it, or give the formula with --ltl"
    )


def _grammar(toks: list[str], index: RegionIndex, mentions: list[Mention]) -> GrammarResult:
    try:
        return parse_task(toks, index, mentions)
    except (KeyError, IndexError, TypeError, AttributeError, RecursionError, StopIteration) as exc:
        raise _unreadable(exc) from exc


def _rules_batched(toks: list[str], index: RegionIndex, resolver: _PhraseResolver) -> RuleResult:
    """:func:`translate_rules` with the phrases of the command that need the embedding
    model encoded together: when the first one is met, a pass that only collects them
    (each read as a placeholder place, its notes dropped) gathers the rest, they are
    encoded in one batch, and the command is read again with their vectors cached."""
    if resolver.batched:
        return translate_rules(toks, index, resolver)
    n0 = len(resolver.notes)
    resolver.deferring = True
    try:
        return translate_rules(toks, index, resolver)
    except _NeedVectors:
        pass
    finally:
        resolver.deferring = False
    resolver.collect = []
    try:
        translate_rules(toks, index, resolver)
    except Exception:  # its outcome is dropped: the phrases met so far are collected, and
        pass  # the real pass below reads the command (and reports its errors) as always
    finally:
        phrases, resolver.collect = resolver.collect, None
        del resolver.notes[n0:]
    resolver.batched = True
    emb = resolver._embedder()
    if emb is not None and hasattr(emb, "prefetch") and len(set(phrases)) > 1:  # one phrase: alone
        emb.prefetch(phrases, index.regions)
    return translate_rules(toks, index, resolver)


def _resolved_phrases(
    toks: list[str], index: RegionIndex, resolver: _PhraseResolver, mentions: list[Mention]
) -> list[Mention]:
    """Mentions (with positions) of the phrases the resolver grounded by fuzzy match or
    embeddings while the clause rules read the command."""
    try:
        res = _rules_batched(toks, index, resolver)
    except (GroundingError, TranslationError):
        raise
    except (ValueError, KeyError, IndexError, TypeError, AttributeError, RecursionError):
        return []
    covered = {i for m in mentions for i in range(m.start, m.end)}
    out: list[Mention] = []
    known = grammar_lexicon().words()
    for m in mentions:  # "the bread shop": an unknown modifier of a known place phrase
        i = m.start
        while i > 0 and toks[i - 1] not in known and toks[i - 1].isalpha() and i - 1 not in covered:
            i -= 1
        if i == m.start or m.kind != "region":
            continue
        try:
            hit = resolver("TO", toks[i : m.end], Clause())
        except GroundingError:
            hit = None
        # string similarity cannot judge a modifier ("non yellow room" is close to "yellow
        # room"): only the embedding model may vouch, and never across a negating word
        if (
            hit is not None
            and hit.method == "embedding"
            and hit.regions == m.regions
            and not set(toks[i : m.start]) & _NEGATING_MODIFIERS
        ):
            out.append(Mention(i, m.end, m.regions, " ".join(toks[i : m.end]), hit.score, hit.method))
            covered.update(range(i, m.start))
    for m in res.mentions:
        if m.method not in ("fuzzy", "embedding"):
            continue
        words = m.phrase.split()
        n = len(words)
        for i in range(len(toks) - n + 1):
            if toks[i : i + n] == words and not covered & set(range(i, i + n)):
                out.append(Mention(i, i + n, m.regions, m.phrase, m.score, m.method))
                covered.update(range(i, i + n))
                break
    return out


def _refuse(unknown: list[str], mentions: list[Mention], index: RegionIndex) -> None:
    if not mentions and not unknown:
        raise TranslationError(
            "no region of the map is mentioned in the command; regions: " + ", ".join(index.names)
        )
    raise AmbiguousTaskError(
        "could not read the command as a task"
        + (f" (words not understood: {', '.join(unknown)})" if unknown else "")
        + "; try phrasing it as e.g. 'go to A, then B, and avoid C', or give the formula with --ltl",
        unused=unknown,
    )


def _rules_fallback(toks: list[str], index: RegionIndex, resolver: _PhraseResolver) -> RuleResult:
    try:
        return _rules_batched(toks, index, resolver)
    except (GroundingError, TranslationError):
        raise
    except (ValueError, KeyError, IndexError, TypeError, AttributeError, RecursionError) as exc:
        raise _unreadable(exc) from exc


def translate_with_rules(
    text: str,
    regions: Any,
    *,
    embeddings: Any = "auto",
    fuzzy_threshold: float = 0.82,
    margin: float = 0.05,
    spell: bool = True,
    fallback: str = "never",
) -> Translation:
    """The offline translator (``method="rules"``); see :func:`translate`."""
    if fallback not in FALLBACKS:
        raise ValueError(f"fallback must be one of {', '.join(FALLBACKS)}, got {fallback!r}")
    t0 = time.perf_counter()
    index = region_index(regions)
    notes: list[str] = []
    toks = tokenize(text)
    if spell and index.speller is not None:
        toks, changes = index.speller.correct_tokens(toks)
        notes.extend(f"read '{a}' as '{b}'" for a, b in changes)
    resolver = _PhraseResolver(index, embeddings, fuzzy_threshold, margin, notes)
    mentions = index.find_mentions(toks)
    g = _grammar(toks, index, mentions)
    if not g.formulas and g.unknown:
        # place phrases the index does not know: fuzzy names, then embeddings (loaded only
        # now), through the clause rules' resolver; read again with them as places
        extra = _resolved_phrases(toks, index, resolver, mentions)
        if extra:
            spans = [set(range(e.start, e.end)) for e in extra]
            kept = [m for m in mentions if not any(set(range(m.start, m.end)) & sp for sp in spans)]
            mentions = sorted(kept + extra, key=lambda m: m.start)
            g = _grammar(toks, index, mentions)
    if g.formulas:
        classes = _equivalence_classes(g.formulas)
        if len(classes) > 1:
            cands = [(str(c[0]), english(c[0])) for c in classes]
            raise AmbiguousTaskError(
                "the command has readings that mean different things: "
                + "; ".join(f"[{k + 1}] {f} ({e})" for k, (f, e) in enumerate(cands))
                + " -- rephrase it, or give the formula with --ltl",
                candidates=cands,
            )
        f = classes[0][0]
        if not is_satisfiable(f):
            # "visit A; it is off limits": no run can do what the command asks
            raise AmbiguousTaskError(
                f"the command contradicts itself (read as {f}, which no run satisfies); "
                "rephrase it, or give the formula with --ltl",
                candidates=[(str(f), english(f))],
            )
        used = [m for m in g.mentions]
        method_note = "read by the grammar"
    else:
        if g.ambiguous_phrases:
            raise AmbiguousTaskError(
                "the grouping of '" + "', '".join(g.ambiguous_phrases) + "' is ambiguous "
                "(say 'both A and B, or C' / 'A, and B or C'), or give the formula with --ltl"
            )
        if g.zero_count:
            raise TranslationError(
                "a count of visits must be at least 1; to forbid a place say 'never go to' it"
            )
        if g.no_start:
            raise TranslationError(
                "the command asks to come back, but no region of the map is the start "
                "(name one 'start' or 'home', or describe it as the start)"
            )
        unknown = _unknown_words(toks, mentions)
        if fallback == "never":
            try:  # place phrases the index does not know are still reported as such
                _rules_fallback(toks, index, resolver)
            except GroundingError:
                raise
            except TranslationError:
                pass
            _refuse(unknown or g.unknown, mentions, index)
        # the clause rules also resolve place phrases the index does not know (fuzzy
        # names, embeddings) or report them (UnknownReferenceError)
        res = _rules_fallback(toks, index, resolver)
        if fallback == "vocabulary":
            # words are accounted for when a place phrase was resolved, or reported as ignored
            resolved = {
                w for m in res.mentions if m.method in ("fuzzy", "embedding") for w in m.phrase.split()
            }
            for note in res.notes + notes:
                resolved.update(w for p in _IGNORED.findall(note) for w in p.split())
            left = [w for w in unknown if w not in resolved]
            if left:
                _refuse(left, mentions, index)
        notes.extend(res.notes)
        f = res.formula
        used = res.mentions
        method_note = "read by the clause rules (the grammar found no reading)"
    notes.append(method_note)
    groundings = _groundings(used)
    return Translation(
        text=text,
        ltl=str(f),
        formula=f,
        groundings=groundings,
        english=english(f),
        method="rules",
        latency_s=time.perf_counter() - t0,
        notes=notes,
        embeddings="used"
        if any(g.method == "embedding" for g in groundings.values())
        else resolver.embedding_state,
    )


#: Longer commands are refused: robot tasks are sentences, not documents.
MAX_COMMAND_CHARS = 2000


def translate(text: str, regions: Any, *, method: str = "rules", **kwargs: Any) -> Translation:
    """Translate an English task into an LTLf formula over the map's regions.

    Parameters
    ----------
    text : str
        The command, e.g. ``"Go to g1 or g2 first, then to g3, and finally to g4."``.
    regions : Map, list of str, list of RegionSpec-like objects or dicts
        The map (``ltlplan.Map``) or its regions: names, or objects/dicts with ``name``,
        ``description`` and ``aliases``.
    method : {"rules", "llm", "api"}
        ``"rules"`` (default): the offline, deterministic translator.  ``"llm"``: a local
        transformers model (keywords ``model``, ``device``, ``num_samples``,
        ``max_new_tokens``, ``temperature``, ``seed``, ``local_files_only``...; see
        :func:`ltlplan.nl.llm.translate_llm`).  ``"api"``: an OpenAI-compatible
        chat-completions endpoint (``base_url``, ``model``, ``api_key_env``...; see
        :func:`ltlplan.nl.api.translate_api`).
    **kwargs
        For ``"rules"``: ``embeddings`` (``"auto"``: use the sentence-embedding model
        when installed; ``True``: require it; ``False``: names only, or a grounder
        object), ``fuzzy_threshold``, ``margin``, ``spell``, ``fallback`` (what to do when
        the grammar finds no reading: ``"never"``, the default, refuses; ``"vocabulary"``
        uses the older clause rules when every word is in their vocabulary; ``"always"``
        uses them whenever the grammar fails).

    Returns
    -------
    Translation

    Raises
    ------
    Every refusal is a :class:`~ltlplan.nl.errors.TranslationError` (a ``ValueError``):

    AmbiguousReferenceError, UnknownReferenceError
        (``GroundingError`` subclasses) when a place phrase matches several regions or
        none; ``.candidates`` lists the regions it may mean.
    AmbiguousTaskError
        (a ``TranslationError``) when the command has readings that mean different
        things (``.candidates``: formulas with English readings) or words no reading
        uses (``.unused``).
    TranslationError
        itself when no task can be read from the text, or a model gives no
        valid formula.
    """
    if not isinstance(text, str) or not text.strip():
        raise TranslationError("the command is empty: write a task such as 'go to g1, then g2'")
    if len(text) > MAX_COMMAND_CHARS:
        raise TranslationError(
            f"the command is {len(text)} characters long; the translator reads at most {MAX_COMMAND_CHARS} "
            "(split the task, or give the formula with --ltl)"
        )
    if method == "rules":
        return translate_with_rules(text, regions, **kwargs)
    if method == "llm":
        from .llm import translate_llm

        return translate_llm(text, regions, **kwargs)
    if method == "api":
        from .api import translate_api

        return translate_api(text, regions, **kwargs)
    raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
