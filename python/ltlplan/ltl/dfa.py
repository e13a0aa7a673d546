"""The :class:`Dfa` type: a complete deterministic automaton over an explicit alphabet.

Data and queries only (runs, acceptance, emptiness, shortest accepted trace),
the crossing to and from the core as arrays (:meth:`Dfa.to_core`, :meth:`Dfa.from_core`;
the ``ltlplan.dfa`` JSON is read and written there, by the core), plus
:meth:`Dfa.minimize` (:mod:`ltlplan.ltl.minimize`) and the text
writers :meth:`Dfa.to_hoa` / :meth:`Dfa.to_dot` (:mod:`ltlplan.ltl.export`).
Construction from a formula is :func:`ltlplan.ltl.to_dfa`
(:mod:`ltlplan.ltl.construct`); reading HOA is :func:`ltlplan.ltl.from_hoa`
(:mod:`ltlplan.ltl.hoa`).
"""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .. import _core
from .export import dfa_to_dot, dfa_to_hoa
from .formula import Formula, to_string
from .letters import MAX_ALL_SUBSETS_PROPS, as_letter, make_letters
from .minimize import has_incoming, minimize_table, pick_representative

__all__ = ["MAX_ALL_SUBSETS_PROPS", "Dfa", "make_letters"]


# ---------------------------------------------------------------------------
# the automaton
# ---------------------------------------------------------------------------
class Dfa:
    """A complete deterministic finite automaton over an explicit alphabet.

    Parameters
    ----------
    propositions : iterable of str
        Proposition names (stored sorted).
    letters : sequence of sets of str
        The alphabet: distinct subsets of ``propositions``.
    transitions : sequence of sequences of int
        ``transitions[state][letter_index]`` is the successor state.
    initial : int
        Initial state; the first letter of a trace is read from it.
    accepting : iterable of int
        Accepting states: a trace is accepted iff it ends in one.
    state_formulas : sequence of str or Formula, optional
        Display text of each state (the residual task).

    Notes
    -----
    ``trap`` is derived: the (unique, in a minimal DFA) non-accepting state
    whose transitions all loop, or ``None`` when there is none.
    """

    __slots__ = (
        "_accepting",
        "_all_subsets",
        "_formulas",
        "_initial",
        "_letter_index",
        "_letters",
        "_props",
        "_propset",
        "_reached_cache",
        "_trans",
        "_trap",
    )

    def __init__(
        self,
        propositions: Iterable[str],
        letters: Sequence[Iterable[str]],
        transitions: Sequence[Sequence[int]],
        initial: int,
        accepting: Iterable[int],
        state_formulas: Sequence[str | Formula] | None = None,
    ) -> None:
        props_list = list(propositions)
        for p in props_list:
            if not isinstance(p, str) or not p:
                raise ValueError(f"propositions: every name must be a non-empty string, got {p!r}")
        if len(set(props_list)) != len(props_list):
            raise ValueError("propositions: names must be distinct")
        props = tuple(sorted(props_list))
        propset = frozenset(props)
        lets: list[frozenset[str]] = []
        for k, x in enumerate(letters):
            letter = as_letter(x, f"letters[{k}]")
            extra = letter - propset
            if extra:
                raise ValueError(
                    f"letters[{k}] uses {sorted(extra)}, which are not among the propositions {list(props)}"
                )
            lets.append(letter)
        if not lets:
            raise ValueError("letters: the alphabet must not be empty")
        if len(set(lets)) != len(lets):
            raise ValueError("letters: letters must be distinct")
        n = len(transitions)
        if n == 0:
            raise ValueError("transitions: a DFA needs at least one state")
        table = []
        for q, row in enumerate(transitions):
            r = tuple(row)
            if len(r) != len(lets):
                raise ValueError(
                    f"transitions[{q}] has {len(r)} entries, expected one per letter ({len(lets)})"
                )
            for t in r:
                if type(t) is not int or not 0 <= t < n:
                    raise ValueError(f"transitions[{q}] has {t!r}, expected a state index in 0..{n - 1}")
            table.append(r)
        if type(initial) is not int or not 0 <= initial < n:
            raise ValueError(f"initial: expected a state index in 0..{n - 1}, got {initial!r}")
        acc = []
        for q in accepting:
            if type(q) is not int or not 0 <= q < n:
                raise ValueError(f"accepting: expected state indices in 0..{n - 1}, got {q!r}")
            acc.append(q)
        formulas: list[str | Formula]
        if state_formulas is None:
            formulas = [""] * n
        else:
            formulas = list(state_formulas)
            if len(formulas) != n:
                raise ValueError(f"state_formulas: expected {n} entries, got {len(formulas)}")
            for k, s in enumerate(formulas):
                if not isinstance(s, (str, Formula)):
                    raise ValueError(f"state_formulas[{k}] must be a string, got {s!r}")
        self._init(props, lets, table, initial, frozenset(acc), formulas)

    def _init(
        self,
        props: tuple[str, ...],
        letters: list[frozenset[str]],
        table: list[tuple[int, ...]],
        initial: int,
        accepting: frozenset[int],
        formulas: list[str | Formula],
    ) -> None:
        self._props = props
        self._propset = frozenset(props)
        self._letters = tuple(letters)
        self._letter_index = {x: i for i, x in enumerate(letters)}
        self._trans = tuple(table)
        self._initial = initial
        self._accepting = accepting
        self._formulas = formulas
        self._all_subsets = len(props) <= 62 and len(letters) == 1 << len(props)
        self._reached_cache: frozenset[int] | None = None
        trap = None
        for q, row in enumerate(table):
            if q not in accepting and all(t == q for t in row):
                trap = q
                break
        self._trap = trap

    @classmethod
    def _trusted(
        cls,
        props: tuple[str, ...],
        letters: list[frozenset[str]],
        rows: list[list[int]],
        initial: int,
        accepting: frozenset[int],
        formulas: list[str | Formula],
    ) -> Dfa:
        self = object.__new__(cls)
        self._init(props, letters, [tuple(r) for r in rows], initial, accepting, formulas)
        return self

    # -- basic accessors -------------------------------------------------
    @property
    def propositions(self) -> tuple[str, ...]:
        """Sorted proposition names the automaton reads."""
        return self._props

    @property
    def letters(self) -> list[frozenset[str]]:
        """The alphabet, in transition-table column order."""
        return list(self._letters)

    @property
    def num_states(self) -> int:
        """Number of states (``0 .. num_states - 1``)."""
        return len(self._trans)

    @property
    def initial(self) -> int:
        """The initial state (the trace's first letter is read from it)."""
        return self._initial

    @property
    def accepting(self) -> frozenset[int]:
        """Accepting states."""
        return self._accepting

    @property
    def trap(self) -> int | None:
        """The non-accepting sink, or ``None`` when there is none."""
        return self._trap

    @property
    def transitions(self) -> tuple[tuple[int, ...], ...]:
        """``transitions[state][letter_index]``."""
        return self._trans

    @property
    def is_all_subsets(self) -> bool:
        """True when the alphabet is every subset of :attr:`propositions`."""
        return self._all_subsets

    def is_accepting(self, state: int) -> bool:
        """Whether a trace may end in ``state``."""
        return state in self._accepting

    def state_formula(self, state: int) -> str:
        """Display text of ``state``: what is left of the task there."""
        f = self._formulas[state]
        return f if isinstance(f, str) else to_string(f)

    def state_formulas(self) -> list[str]:
        """Display text of every state."""
        return [self.state_formula(q) for q in range(self.num_states)]

    # -- running ----------------------------------------------------------
    def letter_index(self, letter: Iterable[str]) -> int:
        """Column of ``letter`` (projected onto :attr:`propositions`).

        Raises
        ------
        ValueError
            When the projected letter is not in the alphabet.
        """
        proj = as_letter(letter, "letter") & self._propset
        try:
            return self._letter_index[proj]
        except KeyError:
            shown = "{" + ", ".join(sorted(proj)) + "}"
            raise ValueError(
                f"letter {shown} (projected onto the propositions {list(self._props)}) is not in "
                f"this DFA's alphabet of {len(self._letters)} letters; build the DFA with "
                "letters=None or include this letter"
            ) from None

    def step(self, state: int, letter: Iterable[str]) -> int:
        """Successor of ``state`` on ``letter`` (a set of proposition names).

        Names outside :attr:`propositions` are ignored.
        """
        if type(state) is not int or not 0 <= state < len(self._trans):
            raise ValueError(f"state must be in 0..{len(self._trans) - 1}, got {state!r}")
        return self._trans[state][self.letter_index(letter)]

    def run(self, trace: Iterable[Iterable[str]]) -> list[int]:
        """States visited on ``trace``: the initial state, then one per letter."""
        q = self._initial
        out = [q]
        trans = self._trans
        for letter in trace:
            q = trans[q][self.letter_index(letter)]
            out.append(q)
        return out

    def accepts(self, trace: Iterable[Iterable[str]]) -> bool:
        """Whether the non-empty ``trace`` ends in an accepting state.

        Raises
        ------
        ValueError
            For an empty trace (LTLf traces are non-empty) or a letter outside
            the alphabet.
        """
        states = self.run(trace)
        if len(states) == 1:
            raise ValueError("LTLf traces are non-empty: accepts() needs at least one letter")
        return states[-1] in self._accepting

    # -- language questions ---------------------------------------------------
    def _reached(self) -> frozenset[int]:
        """States reachable by a non-empty word (cached)."""
        if self._reached_cache is None:
            trans = self._trans
            seen: set[int] = set(trans[self._initial])
            stack = list(seen)
            while stack:
                q = stack.pop()
                for t in set(trans[q]):
                    if t not in seen:
                        seen.add(t)
                        stack.append(t)
            self._reached_cache = frozenset(seen)
        return self._reached_cache

    def is_empty(self) -> bool:
        """True when no non-empty trace is accepted."""
        return not (self._reached() & self._accepting)

    def is_universal(self) -> bool:
        """True when every non-empty trace over the alphabet is accepted."""
        return self._reached() <= self._accepting

    def shortest_accepted_trace(self) -> list[frozenset[str]] | None:
        """A shortest accepted (non-empty) trace, or ``None`` if the language is empty."""
        trans = self._trans
        parent: dict[int, tuple[int | None, int]] = {}
        queue: deque[int] = deque()
        for a, t in enumerate(trans[self._initial]):
            if t not in parent:
                parent[t] = (None, a)
                queue.append(t)
        while queue:
            q = queue.popleft()
            if q in self._accepting:
                word = []
                cur: int | None = q
                while cur is not None:
                    prev, a = parent[cur]
                    word.append(self._letters[a])
                    cur = prev
                return word[::-1]
            for a, t in enumerate(trans[q]):
                if t not in parent:
                    parent[t] = (q, a)
                    queue.append(t)
        return None

    def minimize(self, method: str = "moore") -> Dfa:
        """The minimal equivalent DFA (states renumbered in BFS order).

        Parameters
        ----------
        method : {"moore", "hopcroft"}
            Partition refinement algorithm.
        """
        rows = [list(r) for r in self._trans]
        acc = [q in self._accepting for q in range(len(rows))]
        free = not has_incoming(rows, self._initial)
        new_rows, new_acc, members = minimize_table(rows, acc, self._initial, method, free)
        formulas = [self._formulas[pick_representative(m, self._formulas)] for m in members]
        return Dfa._trusted(
            self._props,
            list(self._letters),
            new_rows,
            0,
            frozenset(q for q, a in enumerate(new_acc) if a),
            formulas,
        )

    # -- interchange -----------------------------------------------------------
    # The "ltlplan.dfa" JSON format has one reader and one writer, the core's (dfaFromJson and
    # dfaToJson in cpp/src/dfa.cpp); the table crosses to and from the core as arrays.
    def to_core(self) -> _core.Dfa:
        """The core's DFA of this table (``_core.Dfa``): the same propositions, letters (in
        column order), transitions (a ``(num_states, num_letters)`` int32 array), initial
        state, accepting states, trap and state formulas; no text in between."""
        return _core.Dfa(
            list(self._props),
            [sorted(letter) for letter in self._letters],
            len(self._trans),
            self._initial,
            np.fromiter(sorted(self._accepting), dtype=np.int32, count=len(self._accepting)),
            np.array(self._trans, dtype=np.int32).reshape(len(self._trans), len(self._letters)),
            self._trap,
            self.state_formulas(),
        )

    @classmethod
    def from_core(cls, core: _core.Dfa) -> Dfa:
        """The table of a core DFA (``_core.Dfa``, e.g. read by the core from JSON or HOA),
        read as arrays: the same letters in the same column order, states and trap."""
        n = core.num_states
        formulas: list[str | Formula] = list(core.state_formulas) or [""] * n
        dfa = cls._trusted(  # the core has checked the table
            tuple(sorted(core.propositions)),
            [frozenset(letter) for letter in core.letters],
            core.transitions.tolist(),
            core.initial,
            frozenset(core.accepting),
            formulas,
        )
        dfa._trap = core.trap  # a non-accepting sink (the core checked it), or None
        return dfa

    def to_dict(self) -> dict[str, Any]:
        """The ``ltlplan.dfa`` v1 document as a dict (see :meth:`to_json`)."""
        doc: dict[str, Any] = json.loads(self.to_core().to_json_text())
        return doc

    def to_json(self, indent: int | None = None) -> str:
        """JSON text read by the C++ core (format ``ltlplan.dfa``, version 1), written by the
        core's writer.

        Keys: ``format``, ``version``, ``propositions``, ``letters`` (each a sorted list,
        distinct), ``num_states``, ``initial``, ``accepting``, ``trap`` (``null`` when none),
        ``transitions`` (``[state][letter_index]``) and ``state_formulas``.
        ``indent``: pretty-print with this indent (the document is the same).
        """
        text = self.to_core().to_json_text()
        return text if indent is None else json.dumps(json.loads(text), indent=indent)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Dfa:
        """Validate and load an ``ltlplan.dfa`` v1 document given as a dict (the core's reader,
        ``_core.Dfa.from_dict``).

        Raises
        ------
        ValueError
            Naming the offending field (``dfa.transitions[1][0]: state 9 does not exist``).
        """
        if not isinstance(data, dict):
            raise ValueError(
                f'dfa: must be a JSON object in the "ltlplan.dfa" format, got {type(data).__name__}'
            )
        return cls.from_core(_core.Dfa.from_dict(data))

    @classmethod
    def from_json(cls, text: str | bytes) -> Dfa:
        """Validate and load the text written by :meth:`to_json` (the core's reader,
        ``_core.Dfa.from_json_text``).

        Raises
        ------
        ValueError
            Naming the offending field, or where the text is not JSON.
        """
        if isinstance(text, bytes):
            text = text.decode("utf-8")
        return cls.from_core(_core.Dfa.from_json_text(text))

    def to_hoa(self) -> str:
        """Hanoi Omega-Automata v1 text (see :func:`ltlplan.ltl.export.dfa_to_hoa`)."""
        return dfa_to_hoa(self)

    def to_dot(self) -> str:
        """Graphviz text (see :func:`ltlplan.ltl.export.dfa_to_dot`)."""
        return dfa_to_dot(self)

    # -- python protocol -------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Dfa):
            return NotImplemented
        return (
            self._props == other._props
            and self._letters == other._letters
            and self._trans == other._trans
            and self._initial == other._initial
            and self._accepting == other._accepting
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Dfa(states={self.num_states}, letters={len(self._letters)}, "
            f"propositions={list(self._props)}, accepting={sorted(self._accepting)}, trap={self._trap})"
        )
