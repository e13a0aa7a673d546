"""The task's DFA handed to the core: the LTL package's table crosses as arrays, not as text.

A leaf of the package: :func:`core_dfa` is :meth:`ltlplan.ltl.Dfa.to_core`, which builds the
core's ``Dfa`` directly from the table (the transitions as a ``(num_states, num_letters)``
integer array, the accepting states, the trap, the letters and the state formulas);
:meth:`ltlplan.ltl.Dfa.from_core` is the way back. The ``"ltlplan.dfa"`` JSON format stays the
format of DFA files; the core reads and writes it (``_core.Dfa.from_json_text``,
``_core.Dfa.from_dict``, ``_core.Dfa.to_json_text``), for the LTL package too.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import _core

if TYPE_CHECKING:
    from .ltl import Dfa

__all__ = ["core_dfa"]


def core_dfa(table: Dfa) -> _core.Dfa:
    """The core's DFA of an :class:`ltlplan.ltl.Dfa`: the same propositions, letters (in
    column order), transitions, initial state, accepting states, trap and state formulas.

    Raises ValueError (naming the field) where the core refuses the table.
    """
    return table.to_core()
