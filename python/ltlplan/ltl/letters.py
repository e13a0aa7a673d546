"""Alphabets: the letters (sets of proposition names) an automaton reads.

A letter is a ``frozenset`` of proposition names; an alphabet is a list of
distinct letters sorted by size, then by sorted names, with the empty letter
first (:func:`make_letters`).  Shared by DFA construction, the :class:`Dfa`
type and :func:`~ltlplan.ltl.from_hoa` (the letters it hands the core's HOA reader).
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["MAX_ALL_SUBSETS_PROPS", "Letter", "as_letter", "letter_key", "make_letters"]

#: Above this many propositions ``letters=None`` (all subsets) is refused.
MAX_ALL_SUBSETS_PROPS = 16

Letter = frozenset  # a letter is a frozenset of proposition names


# ---------------------------------------------------------------------------
# alphabets
# ---------------------------------------------------------------------------
def letter_key(letter: frozenset[str]) -> tuple[int, tuple[str, ...]]:
    return (len(letter), tuple(sorted(letter)))


def as_letter(x: object, what: str) -> frozenset[str]:
    if isinstance(x, (str, bytes)):
        raise ValueError(
            f"{what} must be a set of proposition names, got the string {x!r}; "
            f"write {{{x!r}}} for a letter holding only {x!r}"
        )
    if isinstance(x, dict):
        raise ValueError(f"{what} must be a set of proposition names, got a dict")
    try:
        items: frozenset[object] = frozenset(x)  # type: ignore[call-overload]
    except TypeError:
        raise ValueError(f"{what} must be a set of proposition names, got {x!r}") from None
    for name in items:
        if not isinstance(name, str):
            raise ValueError(f"{what} contains {name!r}; proposition names must be strings")
    return items  # type: ignore[return-value]  # every item checked to be a str


def make_letters(
    propositions: Iterable[str], letters: Iterable[Iterable[str]] | None = None
) -> list[frozenset[str]]:
    """Build the alphabet used by :func:`to_dfa`.

    Parameters
    ----------
    propositions : iterable of str
        The propositions the automaton distinguishes.
    letters : list of sets of str, optional
        Letters that can occur (e.g. one per cell label of a map).  Each is
        projected onto ``propositions``; duplicates are removed and the empty
        letter is always included.  ``None`` means every subset of
        ``propositions`` (refused above 16 propositions).

    Returns
    -------
    list of frozenset
        Distinct letters sorted by size, then by sorted names; the empty letter
        comes first.
    """
    props = tuple(sorted(set(propositions)))
    if letters is None:
        if len(props) > MAX_ALL_SUBSETS_PROPS:
            raise ValueError(
                f"letters=None means all 2^{len(props)} subsets of the {len(props)} propositions "
                f"({', '.join(props)}), more than the limit of {MAX_ALL_SUBSETS_PROPS} propositions; "
                "pass letters=[...] with the letters that can occur (e.g. the map's cell labels)"
            )
        out = []
        for mask in range(1 << len(props)):
            out.append(frozenset(p for i, p in enumerate(props) if mask >> i & 1))
        out.sort(key=letter_key)
        return out
    if isinstance(letters, (str, bytes)):
        raise ValueError("letters must be a list of sets of proposition names, got a string")
    propset = frozenset(props)
    uniq: set[frozenset[str]] = {frozenset()}
    for k, x in enumerate(letters):
        uniq.add(as_letter(x, f"letters[{k}]") & propset)
    return sorted(uniq, key=letter_key)
