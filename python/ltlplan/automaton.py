"""The task's DFA handed to the core: the LTL package's table crosses as arrays, not as text.

A leaf of the package (numpy and the core only; an :class:`ltlplan.ltl.Dfa` is read through
its public attributes). :func:`core_dfa` builds the core's ``Dfa`` directly from the table: the
transitions as a ``(num_states, num_letters)`` integer array, the accepting states, the trap,
the letters and the state formulas. The ``"ltlplan.dfa"`` JSON format stays the format of DFA
files; the core reads it (``_core.Dfa.from_json_text`` for text, ``_core.Dfa.from_dict`` for a
parsed document).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core

if TYPE_CHECKING:
    from .ltl import Dfa

__all__ = ["core_dfa"]


def core_dfa(table: Dfa) -> _core.Dfa:
    """The core's DFA of an :class:`ltlplan.ltl.Dfa`: the same propositions, letters (in
    column order), transitions, initial state, accepting states, trap and state formulas.

    Raises ValueError (naming the field) where the core refuses the table.
    """
    return _core.Dfa(
        list(table.propositions),
        [sorted(letter) for letter in table.letters],
        table.num_states,
        table.initial,
        np.fromiter(sorted(table.accepting), dtype=np.int32, count=len(table.accepting)),
        np.array(table.transitions, dtype=np.int32).reshape(table.num_states, len(table.letters)),
        table.trap,
        table.state_formulas(),
    )
