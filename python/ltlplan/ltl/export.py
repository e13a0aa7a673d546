"""Automaton text output: Hanoi Omega-Automata (HOA v1) and Graphviz DOT.

Writing
-------
:func:`dfa_to_hoa` writes a deterministic, state-based ``Inf(0)`` ("Buchi")
automaton whose accepting states are the DFA's accepting states, read with
*finite-word* semantics: a finite word is accepted iff it ends in an
accepting state (this is how Spot's ``autfilt --to-finite`` output is meant
too).  Labels are Boolean guards over AP indices, e.g. ``[0&!1]``.  When the
DFA's alphabet is not every subset of its propositions (map-style letters),
the guards cover exactly the alphabet's letters (other valuations have no
transition), the header says so in a comment and lists the letters in the
optional header ``ltlplan-letters:`` (one bitmask per letter, bit ``i`` for
AP ``i``) so that :func:`from_hoa` restores the alphabet.

:func:`dfa_to_dot` writes Graphviz text (one edge per state pair, labelled with
the letters' guards; :func:`dot_node` writes one state, also for the figures of
:mod:`ltlplan.plotting`).  Both read only the public attributes of a
:class:`~ltlplan.ltl.Dfa`; the reader is :func:`ltlplan.ltl.from_hoa` (the core's
HOA reader), the only one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .dfa import Dfa

__all__ = ["dfa_to_dot", "dfa_to_hoa", "dot_node", "dot_string"]


# ---------------------------------------------------------------------------
# guards
# ---------------------------------------------------------------------------
def _cubes(masks: set[int] | frozenset[int], k: int) -> list[list[tuple[int, bool]]]:
    """Cubes (conjunctions of literals over vars ``0..k-1``) whose union is
    exactly ``masks`` (a set of valuations as bitmasks).  Shannon expansion,
    skipping variables the set does not depend on."""
    memo: dict[tuple[frozenset[int], int], list[list[tuple[int, bool]]]] = {}

    def rec(s: frozenset[int], i: int) -> list[list[tuple[int, bool]]]:
        if not s:
            return []
        if len(s) == 1 << (k - i):
            return [[]]
        key = (s, i)
        hit = memo.get(key)
        if hit is not None:
            return hit
        bit = 1 << i
        s1 = frozenset(m & ~bit for m in s if m & bit)
        s0 = frozenset(m for m in s if not m & bit)
        if s1 == s0:
            out = rec(s0, i + 1)
        else:
            out = [[(i, True), *c] for c in rec(s1, i + 1)] + [[(i, False), *c] for c in rec(s0, i + 1)]
        memo[key] = out
        return out

    return rec(frozenset(masks), 0)


def _guard_text(cubes: list[list[tuple[int, bool]]], names: list[str] | None = None) -> str:
    if not cubes:
        return "f" if names is None else "false"
    if cubes == [[]]:
        return "t" if names is None else "true"
    parts = []
    for cube in cubes:
        lits = []
        for v, val in cube:
            s = str(v) if names is None else names[v]
            lits.append(s if val else "!" + s)
        parts.append(("&" if names is None else " & ").join(lits))
    return " | ".join(parts)


def _letter_mask(letter: frozenset[str], index: dict[str, int]) -> int:
    m = 0
    for p in letter:
        m |= 1 << index[p]
    return m


def _hoa_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def dfa_to_hoa(dfa: Dfa) -> str:
    """HOA v1 text of ``dfa`` (deterministic, state-based ``Inf(0)``,
    finite-word reading: accepting states are final states)."""
    props = list(dfa.propositions)
    index = {p: i for i, p in enumerate(props)}
    k = len(props)
    letters = dfa.letters
    masks = [_letter_mask(x, index) for x in letters]
    explicit = not dfa.is_all_subsets
    lines = ["HOA: v1"]
    name = dfa.state_formula(dfa.initial)
    if name:
        lines.append(f"name: {_hoa_string(name)}")
    lines.append('tool: "ltlplan"')
    lines.append(f"States: {dfa.num_states}")
    lines.append(f"Start: {dfa.initial}")
    lines.append(" ".join([f"AP: {k}", *(_hoa_string(p) for p in props)]))
    lines.append("acc-name: Buchi")
    lines.append("Acceptance: 1 Inf(0)")
    prop_line = "properties: trans-labels explicit-labels state-acc deterministic"
    if not explicit:
        prop_line += " complete"
    lines.append(prop_line)
    if explicit:
        shown = ", ".join(letter_text(x) for x in letters)
        lines.append(
            f"/* finite-word DFA over an explicit alphabet of {len(letters)} letters: {shown}; "
            "valuations outside it have no transition */"
        )
        lines.append("ltlplan-letters: " + " ".join(str(m) for m in masks))
    else:
        lines.append("/* finite-word DFA: a word is accepted iff it ends in a state marked {0} */")
    lines.append("--BODY--")
    for q in range(dfa.num_states):
        head = f"State: {q}"
        label = dfa.state_formula(q)
        if label:
            head += " " + _hoa_string(label)
        if dfa.is_accepting(q):
            head += " {0}"
        lines.append(head)
        by_target: dict[int, set[int]] = {}
        for a, t in enumerate(dfa.transitions[q]):
            by_target.setdefault(t, set()).add(masks[a])
        for t in sorted(by_target):
            lines.append(f"[{_guard_text(_cubes(by_target[t], k))}] {t}")
    lines.append("--END--")
    return "\n".join(lines) + "\n"


def dot_string(s: str) -> str:
    """``s`` as a quoted DOT string."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def dot_node(dfa: Dfa, q: int, label: str, *extra: str) -> str:
    """The DOT line of state ``q``: its label, the ``extra`` attributes, a double circle when
    accepting, filled grey when the trap."""
    attrs = [f"label={dot_string(label)}", *extra]
    if dfa.is_accepting(q):
        attrs.append("shape=doublecircle")
    if q == dfa.trap:
        attrs.append("style=filled")
        attrs.append("fillcolor=lightgray")
    return f"  {q} [{', '.join(attrs)}];"


def letter_text(x: frozenset[str]) -> str:
    return "{" + ", ".join(sorted(x)) + "}"


def dfa_to_dot(dfa: Dfa) -> str:
    """Graphviz ``digraph`` of ``dfa``.

    Accepting states are double circles, the trap is grey and labelled
    ``trap``; edges are labelled by guards over proposition names (for an
    explicit alphabet: by the letters, the largest group of a state shown as
    ``else``).
    """
    props = list(dfa.propositions)
    index = {p: i for i, p in enumerate(props)}
    letters = dfa.letters
    lines = [
        "digraph dfa {",
        "  rankdir=LR;",
        '  node [shape=circle, fontname="Helvetica"];',
        '  edge [fontname="Helvetica"];',
        '  __start [shape=point, label=""];',
        f"  __start -> {dfa.initial};",
    ]
    for q in range(dfa.num_states):
        text = str(q)
        if q == dfa.trap:
            text += " (trap)"
        formula = dfa.state_formula(q)
        if formula:
            text += "\n" + formula
        lines.append(dot_node(dfa, q, text))
    for q in range(dfa.num_states):
        by_target: dict[int, list[int]] = {}
        for a, t in enumerate(dfa.transitions[q]):
            by_target.setdefault(t, []).append(a)
        biggest = max(by_target, key=lambda t: len(by_target[t]))
        for t in sorted(by_target):
            group = by_target[t]
            if dfa.is_all_subsets:
                masks = {_letter_mask(letters[a], index) for a in group}
                label = _guard_text(_cubes(masks, len(props)), props)
            elif len(by_target) > 1 and t == biggest and len(group) > 2:
                label = "else"
            else:
                label = ", ".join(letter_text(letters[a]) for a in group)
            lines.append(f"  {q} -> {t} [label={dot_string(label)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"
