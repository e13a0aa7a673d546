"""LTLf tasks: parsing, finite-trace semantics, DFA construction, checks.

Pure Python (standard library; numpy only speeds up minimisation) but for the
interchange formats, which have one reader each, the compiled core's (the DFA
JSON reader and writer, the HOA reader: :meth:`Dfa.from_json`, :meth:`Dfa.to_json`,
:func:`from_hoa`; the table crosses as arrays, :meth:`Dfa.to_core` /
:meth:`Dfa.from_core`)::

    >>> from ltlplan.ltl import parse, to_dfa, to_english
    >>> f = parse("F(g1 & F g2) & G !us")
    >>> dfa = to_dfa(f, letters=[set(), {"g1"}, {"g2"}, {"us"}])
    >>> dfa.num_states, dfa.accepts([{"g1"}, set(), {"g2"}])
    (4, True)
    >>> to_english(f)
    'visit g1, then g2; never enter us'

Modules, lowest first: ``formula`` (hash-consed formulas, printer), ``parser``,
``normal`` (normal forms), ``semantics`` (the direct evaluator), ``letters``
(alphabets), ``minimize`` (table minimisation), ``export`` (HOA / DOT writers),
``dfa`` (the :class:`Dfa` type), ``patterns`` (syntactic warnings),
``construct`` (:func:`to_dfa`), ``hoa`` (:func:`from_hoa`, the core's HOA reader), ``lint``, ``checks``,
``english``.  Each imports only modules before it.

Semantics: LTLf over finite non-empty traces; ``X`` is strong next, ``N``
(``WX``) weak next.  See ``docs/ltl.md``.
"""

from __future__ import annotations

from .checks import check_propositions, counterexample, equivalent, is_satisfiable, is_valid
from .construct import to_dfa
from .dfa import Dfa
from .english import to_english
from .formula import (
    FALSE,
    TRUE,
    And,
    Ap,
    Equiv,
    Finally,
    Formula,
    Globally,
    Implies,
    Next,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakNext,
    WeakUntil,
    to_spot,
    to_string,
)
from .hoa import HoaError, from_hoa
from .letters import make_letters
from .lint import lint
from .normal import nnf
from .parser import LtlSyntaxError, parse
from .patterns import LtlfSemanticsWarning
from .semantics import holds

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "Ap",
    "Dfa",
    "Equiv",
    "Finally",
    "Formula",
    "Globally",
    "HoaError",
    "Implies",
    "LtlSyntaxError",
    "LtlfSemanticsWarning",
    "Next",
    "Not",
    "Or",
    "Release",
    "StrongRelease",
    "Until",
    "WeakNext",
    "WeakUntil",
    "check_propositions",
    "counterexample",
    "equivalent",
    "from_hoa",
    "holds",
    "is_satisfiable",
    "is_valid",
    "lint",
    "make_letters",
    "nnf",
    "parse",
    "to_dfa",
    "to_english",
    "to_spot",
    "to_string",
]
