"""Checks users need before planning, and language comparison of formulas.

* :func:`check_propositions`: every proposition of the task names a region of
  the map (with a close-match suggestion).
* :func:`is_satisfiable` / :func:`is_valid`: is the task possible at all, or
  trivially true, over the letters the map can produce.
* :func:`equivalent` / :func:`counterexample`: LTLf language equivalence via
  the product of the two DFAs, and a shortest distinguishing trace (used to
  score natural-language translations).
"""

from __future__ import annotations

import difflib
from collections import deque
from collections.abc import Iterable

from .construct import to_dfa
from .dfa import Dfa
from .formula import Formula
from .letters import MAX_ALL_SUBSETS_PROPS, as_letter, make_letters
from .parser import parse

__all__ = [
    "check_propositions",
    "counterexample",
    "equivalent",
    "is_satisfiable",
    "is_valid",
]


def _formula(f: Formula | str) -> Formula:
    if isinstance(f, str):
        return parse(f)
    if not isinstance(f, Formula):
        raise TypeError(f"expected a Formula or formula text, got {type(f).__name__}")
    return f


def check_propositions(formula: Formula | str, names: Iterable[str]) -> None:
    """Raise if the formula uses a proposition that is not a map region.

    Parameters
    ----------
    formula : Formula or str
        The task.
    names : iterable of str
        The region names the map defines.

    Raises
    ------
    ValueError
        Naming each unknown proposition, with a close match when there is one
        ("did you mean 'kitchen'?"), and listing the map's names.
    """
    f = _formula(formula)
    if isinstance(names, str):
        raise TypeError("names must be an iterable of region names, not a single string")
    known = sorted(set(names))
    unknown = sorted(f.propositions - set(known))
    if not unknown:
        return
    parts = []
    for name in unknown:
        close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        parts.append(f"{name!r} (did you mean {close[0]!r}?)" if close else repr(name))
    noun = "proposition" if len(unknown) == 1 else "propositions"
    listing = ", ".join(known) if known else "(none)"
    raise ValueError(f"unknown {noun} {', '.join(parts)} in the task {f!s}; the map's regions are: {listing}")


def is_satisfiable(formula: Formula | str, letters: Iterable[Iterable[str]] | None = None) -> bool:
    """Whether some non-empty finite trace over ``letters`` satisfies ``formula``."""
    return not to_dfa(_formula(formula), letters, warn=False).is_empty()


def is_valid(formula: Formula | str, letters: Iterable[Iterable[str]] | None = None) -> bool:
    """Whether every non-empty finite trace over ``letters`` satisfies ``formula``."""
    return to_dfa(_formula(formula), letters, warn=False).is_universal()


def _common_alphabet(
    f1: Formula, f2: Formula, props: Iterable[str] | Iterable[Iterable[str]] | None
) -> list[frozenset[str]]:
    union = set(f1.propositions | f2.propositions)
    if props is None:
        return make_letters(union, None)
    items = list(props)
    if all(isinstance(x, str) for x in items):
        union |= set(items)  # type: ignore[arg-type]
        if len(union) > MAX_ALL_SUBSETS_PROPS:
            raise ValueError(
                f"comparing over all subsets of {len(union)} propositions is too many "
                f"(limit {MAX_ALL_SUBSETS_PROPS}); pass the letters that can occur instead"
            )
        return make_letters(union, None)
    letters = [as_letter(x, f"props[{k}]") for k, x in enumerate(items)]
    allp: set[str] = set().union(*letters) if letters else set()
    return make_letters(union | allp, letters)


def counterexample(
    f1: Formula | str,
    f2: Formula | str,
    props: Iterable[str] | Iterable[Iterable[str]] | None = None,
) -> list[frozenset[str]] | None:
    """A shortest finite trace on which ``f1`` and ``f2`` disagree, or ``None``.

    Parameters
    ----------
    f1, f2 : Formula or str
        The formulas to compare.
    props : iterable of str, or iterable of sets of str, optional
        ``None``: compare over all subsets of the union of their propositions.
        A list of names: all subsets of those names (plus the formulas' own).
        A list of letters (sets of names): only traces over those letters
        (plus the empty letter), e.g. the letters a map can produce.

    Returns
    -------
    list of frozenset or None
        A non-empty trace accepted by exactly one of the formulas.
    """
    a, b = _formula(f1), _formula(f2)
    alphabet = _common_alphabet(a, b, props)
    d1 = to_dfa(a, alphabet, warn=False)
    d2 = to_dfa(b, alphabet, warn=False)
    return _product_counterexample(d1, d2, alphabet)


def _product_counterexample(d1: Dfa, d2: Dfa, alphabet: list[frozenset[str]]) -> list[frozenset[str]] | None:
    cols1 = [d1.letter_index(x) for x in alphabet]
    cols2 = [d2.letter_index(x) for x in alphabet]
    t1, t2 = d1.transitions, d2.transitions
    acc1, acc2 = d1.accepting, d2.accepting
    parent: dict[tuple[int, int], tuple[tuple[int, int] | None, int]] = {}
    queue: deque[tuple[int, int]] = deque()
    start = (d1.initial, d2.initial)

    def push(pair: tuple[int, int], prev: tuple[int, int] | None, a: int) -> bool:
        if pair in parent:
            return False
        parent[pair] = (prev, a)
        queue.append(pair)
        return (pair[0] in acc1) != (pair[1] in acc2)

    def word(pair: tuple[int, int]) -> list[frozenset[str]]:
        out = []
        cur: tuple[int, int] | None = pair
        while cur is not None:
            prev, a = parent[cur]
            out.append(alphabet[a])
            cur = prev
        return out[::-1]

    for a in range(len(alphabet)):
        pair = (t1[start[0]][cols1[a]], t2[start[1]][cols2[a]])
        if push(pair, None, a):
            return word(pair)
    while queue:
        p, q = queue.popleft()
        r1, r2 = t1[p], t2[q]
        for a in range(len(alphabet)):
            pair = (r1[cols1[a]], r2[cols2[a]])
            if push(pair, (p, q), a):
                return word(pair)
    return None


def equivalent(
    f1: Formula | str,
    f2: Formula | str,
    props: Iterable[str] | Iterable[Iterable[str]] | None = None,
) -> bool:
    """Whether ``f1`` and ``f2`` have the same LTLf language.

    Compared over all subsets of the union of their propositions, or over the
    given propositions or letters (see :func:`counterexample`).
    """
    return counterexample(f1, f2, props) is None
