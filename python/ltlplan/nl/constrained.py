"""Grammar-constrained decoding: a logits processor that lets a model write only
well-formed LTLf over the map's propositions.

At every decoding step :class:`LtlLogitsProcessor` masks each next token whose text
would make the decoded answer stop being a *viable prefix*: a string that some
continuation turns into a formula :func:`ltlplan.ltl.parse` reads, naming only the
given propositions.  The end-of-sequence token is allowed only when the answer so far is
a complete formula.

The language is the canonical part of the parser's syntax::

    unary   F G X N !          binary  U R W M & | -> <->
    atoms   true false name    groups  ( ... )         spaces

Operator words glued to a name (``GFa``, ``Fg1``) are read as the parser reads them
(``G F a``, ``F g1``).  Aliases (``&&``, ``||``, ``~``, ``=>``, ``<>``, ``[]``, ``V``,
``WX``, ``1``, ``0``), quoted names and other whitespace than the space are not offered.

The viability check is a small incremental automaton (:class:`LtlPrefixAutomaton`):
a state is (expecting an operand or an operator, parenthesis depth, the word or
symbol in progress), with name prefixes from the proposition set.  Each vocabulary
token's text is decoded once per tokenizer and stored in a character trie; the allowed
tokens of a state are found by walking the trie from that state (dead branches are cut
at their first character) and cached per state, so after the first visit of a state a
step costs one dictionary look-up per sequence.
"""

from __future__ import annotations

import re
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from typing import Any

__all__ = ["LtlLogitsProcessor", "LtlPrefixAutomaton", "VocabularyTrie", "gbnf_grammar", "token_strings"]

_NAME = re.compile(r"[a-z_][A-Za-z0-9_]*\Z")
_WORD_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")
_SYMBOL_CHARS = frozenset(" !&|-<>()")
ALPHABET = _WORD_CHARS | _SYMBOL_CHARS
_UNARY = frozenset("FGXN")
_BINARY = frozenset(("U", "R", "W", "M"))
_CONSTS = ("true", "false")

State = tuple[bool, int, str]  # (expecting an operand, parenthesis depth, partial word/symbol)


class LtlPrefixAutomaton:
    """Viable prefixes of LTLf formulas over a set of proposition names.

    Parameters
    ----------
    names : iterable of str
        The propositions (lowercase identifiers: ``[a-z_][A-Za-z0-9_]*``, not ``true`` or
        ``false``).

    Raises
    ------
    ValueError
        For no names, or a name the parser would not read as a bare proposition.
    """

    start: State = (True, 0, "")

    def __init__(self, names: Iterable[str]) -> None:
        self.names = frozenset(names)
        if not self.names:
            raise ValueError("names: give at least one proposition name")
        for n in sorted(self.names):
            if not isinstance(n, str) or not _NAME.match(n) or n in _CONSTS:
                raise ValueError(
                    f"names: {n!r} is not a bare proposition name ([a-z_][A-Za-z0-9_]*, not true/false); "
                    "give it a placeholder name"
                )
        self._atoms = self.names | frozenset(_CONSTS)
        self._name_prefixes = {n[:k] for n in self.names for k in range(len(n) + 1)}
        self._atom_prefixes = {n[:k] for n in self._atoms for k in range(len(n) + 1)}
        self._steps: dict[tuple[State, str], State | None] = {}
        self._rest: dict[State, int] = {}
        self._shortest_name = min(len(n) for n in self.names)
        self._shortest_atom = min(self._shortest_name, 4)

    # -- words -------------------------------------------------------------------------
    @staticmethod
    def _unary_run(w: str) -> int:
        k = 0
        while k < len(w) and w[k] in _UNARY:
            k += 1
        return k

    def _word_prefix_ok(self, w: str, operand: bool) -> bool:
        if not operand:
            return w in _BINARY
        if w in self._atom_prefixes:
            return True
        k = self._unary_run(w)
        return k > 0 and w[k:] in self._name_prefixes

    def _word_end(self, w: str, operand: bool) -> bool | None:
        """The expectation after the complete word ``w`` (True: an operand), or None."""
        if not operand:
            return True if w in _BINARY else None
        if w in self._atoms:
            return False
        k = self._unary_run(w)
        if k == len(w):
            return True
        if k > 0 and w[k:] in self.names:
            return False
        return None

    # -- characters --------------------------------------------------------------------
    def step(self, state: State | None, c: str) -> State | None:
        """The state after character ``c``, or None when the prefix is no longer viable."""
        if state is None:
            return None
        key = (state, c)
        try:
            return self._steps[key]
        except KeyError:
            pass
        out = self._step(state, c)
        self._steps[key] = out
        return out

    def _step(self, state: State, c: str) -> State | None:
        operand, depth, p = state
        if p:
            if p[0] in _WORD_CHARS:
                if c in _WORD_CHARS:
                    w = p + c
                    return (operand, depth, w) if self._word_prefix_ok(w, operand) else None
                nxt = self._word_end(p, operand)
                if nxt is None:
                    return None
                operand = nxt
            else:  # '-', '<' or '<-'
                s = p + c
                if s in ("->", "<->"):
                    return (True, depth, "")
                if s == "<-":
                    return (operand, depth, s)
                return None
        if c == " ":
            return (operand, depth, "")
        if c in _WORD_CHARS:
            return (operand, depth, c) if self._word_prefix_ok(c, operand) else None
        if operand:
            if c == "!":
                return (True, depth, "")
            if c == "(":
                return (True, depth + 1, "")
            return None
        if c in "&|":
            return (True, depth, "")
        if c == ")":
            return (False, depth - 1, "") if depth > 0 else None
        if c in "-<":
            return (False, depth, c)
        return None

    def min_rest(self, state: State) -> int:
        """The fewest characters that turn the prefix that led to ``state`` into a whole
        formula (used to finish within a token budget)."""
        hit = self._rest.get(state)
        if hit is not None:
            return hit
        operand, depth, p = state
        atom = self._shortest_atom
        if not p:
            cost = atom if operand else 0
        elif p[0] not in _WORD_CHARS:
            cost = {"-": 1, "<": 2, "<-": 1}[p] + atom
        else:
            end = self._word_end(p, operand)
            k = self._unary_run(p) if operand else 0
            best = 10**9
            if end is False:
                best = 0
            elif end is True:  # a unary chain takes a glued name (Fg1); a binary word needs a space
                best = min(1 + atom, self._shortest_name) if operand else 1 + atom
            if operand:
                for w in self._atoms:
                    if len(w) > len(p) and w.startswith(p):
                        best = min(best, len(w) - len(p))
                if k > 0:
                    rest = p[k:]
                    for n in self.names:
                        if len(n) > len(rest) and n.startswith(rest):
                            best = min(best, len(n) - len(rest))
            cost = best
        cost += depth
        self._rest[state] = cost
        return cost

    def feed(self, text: str, state: State | None = None) -> State | None:
        """The state after ``text`` (from ``state``, default the start)."""
        s: State | None = self.start if state is None else state
        for c in text:
            s = self.step(s, c)
            if s is None:
                return None
        return s

    def viable(self, text: str) -> bool:
        """Whether ``text`` is a viable prefix."""
        return self.feed(text) is not None

    def complete(self, state: State | None) -> bool:
        """Whether the prefix that led to ``state`` is a whole formula."""
        if state is None:
            return False
        operand, depth, p = state
        if p:
            if p[0] not in _WORD_CHARS:
                return False
            nxt = self._word_end(p, operand)
            if nxt is None:
                return False
            operand = nxt
        return not operand and depth == 0


def token_strings(tokenizer: Any) -> list[str | None]:
    """Each vocabulary token's text as it appears inside a decoded answer (leading spaces
    kept), ``None`` for special tokens.  Decoded once per tokenizer (cached)."""
    key = id(tokenizer)
    hit = _STRINGS.get(key)
    if hit is not None and hit[0] is tokenizer:
        return hit[1]
    n = len(tokenizer)
    anchor = tokenizer.encode("a", add_special_tokens=False)[-1:] if n else []
    kw = {"skip_special_tokens": False, "clean_up_tokenization_spaces": False}
    base = tokenizer.decode(anchor, **kw) if anchor else ""
    decoded = tokenizer.batch_decode([[*anchor, i] for i in range(n)], **kw)
    special = set(getattr(tokenizer, "all_special_ids", []) or [])
    out: list[str | None] = []
    for i, s in enumerate(decoded):
        if i in special:
            out.append(None)
        elif anchor and s.startswith(base):
            out.append(s[len(base) :])
        else:
            out.append(tokenizer.decode([i], **kw))
    _STRINGS[key] = (tokenizer, out)
    return out


_STRINGS: dict[int, tuple[Any, list[str | None]]] = {}


class VocabularyTrie:
    """A character trie over the token texts made only of formula characters."""

    def __init__(self, strings: Sequence[str | None]) -> None:
        self.children: list[dict[str, int]] = [{}]
        self.ends: list[list[int]] = [[]]
        self.max_close = 0
        self.max_len = 0
        for tid, s in enumerate(strings):
            if not s or any(c not in ALPHABET for c in s):
                continue
            self.max_close = max(self.max_close, s.count(")"))
            self.max_len = max(self.max_len, len(s))
            node = 0
            for c in s:
                nxt = self.children[node].get(c)
                if nxt is None:
                    nxt = len(self.children)
                    self.children[node][c] = nxt
                    self.children.append({})
                    self.ends.append([])
                node = nxt
            self.ends[node].append(tid)

    def allowed(self, automaton: LtlPrefixAutomaton, state: State) -> list[tuple[int, State]]:
        """The tokens whose text keeps ``state`` viable, with the state each leads to."""
        out: list[tuple[int, State]] = []
        stack = [(0, state)]
        children, ends, step = self.children, self.ends, automaton.step
        while stack:
            node, s = stack.pop()
            for c, child in children[node].items():
                t = step(s, c)
                if t is None:
                    continue
                if ends[child]:
                    out.extend((tid, t) for tid in ends[child])
                if children[child]:
                    stack.append((child, t))
        return out


#: Tries of the last few tokenizers (least recently used out): one per loaded model.
_TRIES: OrderedDict[int, tuple[Any, VocabularyTrie]] = OrderedDict()
_TRIES_KEPT = 4


def _trie_for(tokenizer: Any, strings: Sequence[str | None]) -> VocabularyTrie:
    hit = _TRIES.get(id(tokenizer))
    if hit is not None and hit[0] is tokenizer:
        _TRIES.move_to_end(id(tokenizer))
        return hit[1]
    trie = VocabularyTrie(strings)
    _TRIES[id(tokenizer)] = (tokenizer, trie)
    while len(_TRIES) > _TRIES_KEPT:
        _TRIES.popitem(last=False)
    return trie


def gbnf_grammar(names: Iterable[str], prefix: str = "LTL: ") -> str:
    """A context-free grammar (GBNF, the ``root ::= ...`` notation that llama.cpp's server
    and vLLM's xgrammar backend read) of answers ``prefix`` + an LTLf formula over
    ``names``, for endpoints that constrain decoding by a grammar instead of a logits
    processor.

    Its language is a part of :class:`LtlPrefixAutomaton`'s complete formulas (so of what
    :func:`ltlplan.ltl.parse` reads): the operators of the parser's canonical syntax,
    single optional spaces around symbols, a space after a letter operator (``F g1``,
    ``a U b``; ``F(`` may be glued), and only the given names.

    Raises
    ------
    ValueError
        For no names, or a name the parser would not read as a bare proposition.
    """
    automaton = LtlPrefixAutomaton(names)  # validates the names
    alts = " | ".join(f'"{n}"' for n in sorted(automaton.names))
    pre = f'"{prefix}" ' if prefix else ""
    return (
        "\n".join(
            [
                f"root ::= {pre}formula",
                "formula ::= unit (binop unit)*",
                'unit ::= "!" " "? unit | unop " " unit | unop " "? group | atom',
                'atom ::= name | "true" | "false" | group',
                'group ::= "(" " "? formula " "? ")"',
                'unop ::= "F" | "G" | "X" | "N"',
                'binop ::= " "? ("&" | "|" | "->" | "<->") " "? | " " ("U" | "R" | "W" | "M") " "',
                f"name ::= {alts}",
            ]
        )
        + "\n"
    )


def _processor_base() -> type:
    try:
        from transformers import LogitsProcessor

        return LogitsProcessor
    except ImportError:  # pragma: no cover - transformers is optional
        return object


class LtlLogitsProcessor(_processor_base()):  # type: ignore[misc]
    """A ``transformers`` logits processor that allows only viable LTLf prefixes.

    Parameters
    ----------
    tokenizer : PreTrainedTokenizer, optional
        Gives the token texts (decoded once per tokenizer) and the EOS id.  Or pass
        ``token_texts`` and ``eos_token_id``.
    names : sequence of str
        The propositions the model may write (the names the prompt shows).
    prompt_length : int
        Tokens of ``input_ids`` before the answer (the prompt for a causal model, 1 for
        the decoder start token of a sequence-to-sequence model).
    max_new_tokens : int, optional
        The generation budget.  When given, a token is allowed only if the formula can
        still be finished in the tokens left (counting one character per token, which
        every vocabulary with single-character tokens for the characters needed allows),
        so an answer cut off by the budget is still a whole formula.
    token_texts : sequence of str or None, optional
        Each token id's text (``None``: never allowed).
    eos_token_id : int or sequence of int, optional
        Allowed once the answer is a complete formula (and, after it, to pad).
    """

    def __init__(
        self,
        tokenizer: Any = None,
        names: Sequence[str] = (),
        prompt_length: int = 0,
        *,
        max_new_tokens: int | None = None,
        token_texts: Sequence[str | None] | None = None,
        eos_token_id: int | Sequence[int] | None = None,
    ) -> None:
        if prompt_length < 0:
            raise ValueError(f"prompt_length must be >= 0, got {prompt_length}")
        if max_new_tokens is not None and max_new_tokens < 1:
            raise ValueError(f"max_new_tokens must be at least 1, got {max_new_tokens}")
        self.automaton = LtlPrefixAutomaton(names)
        if token_texts is None:
            if tokenizer is None:
                raise ValueError("tokenizer: give a tokenizer or token_texts")
            token_texts = token_strings(tokenizer)
            self.trie = _trie_for(tokenizer, token_texts)
        else:
            self.trie = VocabularyTrie(token_texts)
        if eos_token_id is None and tokenizer is not None:
            eos_token_id = tokenizer.eos_token_id
        if eos_token_id is None:
            raise ValueError("eos_token_id: the tokenizer has no end-of-sequence token")
        self.eos = [eos_token_id] if isinstance(eos_token_id, int) else list(eos_token_id)
        self.texts = list(token_texts)
        self.prompt_length = prompt_length
        self.max_new_tokens = max_new_tokens
        self._longest_atom = max(len(n) for n in self.automaton.names | {"false"})
        self._states: dict[tuple[int, ...], State | None] = {(): self.automaton.start}
        self._next: dict[State, list[tuple[int, State]]] = {}
        self._masks: dict[tuple[Any, ...], Any] = {}

    def state(self, generated: Sequence[int]) -> State | None:
        """The automaton state after the generated token ids (None: not viable)."""
        key = tuple(generated)
        hit = self._states.get(key, ...)
        if hit is not ...:
            return hit
        prev = self.state(key[:-1])
        tid = key[-1]
        text = self.texts[tid] if 0 <= tid < len(self.texts) else None
        s = None if prev is None or not text else self.automaton.feed(text, prev)
        self._states[key] = s
        return s

    def _key(self, generated: Sequence[int]) -> tuple[Any, ...]:
        if any(t in self.eos for t in generated):
            return ("done",)
        s = self.state(generated)
        if s is None:
            return ("dead",)
        left = None if self.max_new_tokens is None else self.max_new_tokens - len(generated)
        if left is not None and left > s[1] + self.trie.max_len + self._longest_atom + 3:
            left = None  # far from the budget: no token can be cut by it
        return (s, left)

    def _allowed(self, key: tuple[Any, ...]) -> list[int]:
        if key[0] in ("done", "dead"):
            return sorted(self.eos)
        s, left = key
        a = self.automaton
        d = min(s[1], self.trie.max_close)  # the depth matters only up to the most ')' one token holds
        nxt = self._next.get((s[0], d, s[2]))
        if nxt is None:
            nxt = self.trie.allowed(a, (s[0], d, s[2]))
            self._next[(s[0], d, s[2])] = nxt
        if left is None:
            ids = [tid for tid, _ in nxt]
        else:
            extra = s[1] - d
            ids = [tid for tid, t in nxt if a.min_rest((t[0], t[1] + extra, t[2])) <= left - 1]
        if a.complete(s) or not ids:
            ids += self.eos
        return sorted(set(ids))

    def allowed_ids(self, generated: Sequence[int]) -> list[int]:
        """The token ids allowed after ``generated`` (sorted)."""
        return self._allowed(self._key(generated))

    def __call__(self, input_ids: Any, scores: Any) -> Any:
        import numpy as np
        import torch

        size = scores.shape[-1]
        rows = input_ids[:, self.prompt_length :].tolist()
        for b, gen in enumerate(rows):
            key = (*self._key(gen), size)
            m = self._masks.get(key)
            if m is None:
                keep = np.ones(size, dtype=bool)
                keep[[i for i in self._allowed(key[:-1]) if i < size]] = False
                m = torch.from_numpy(keep).to(scores.device)
                self._masks[key] = m
            scores[b].masked_fill_(m, float("-inf"))
        return scores
