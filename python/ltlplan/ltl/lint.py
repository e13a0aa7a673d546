"""All warnings for a task: the finite-trace surprises of :mod:`ltlplan.ltl.patterns`
plus the semantic checks (unsatisfiable, valid) computed on the task's DFA.
"""

from __future__ import annotations

from collections.abc import Iterable

from .construct import to_dfa
from .formula import Formula, to_string
from .letters import MAX_ALL_SUBSETS_PROPS
from .parser import parse
from .patterns import LtlfSemanticsWarning, pattern_warnings

__all__ = ["LtlfSemanticsWarning", "lint", "pattern_warnings"]


def lint(formula: Formula | str, letters: Iterable[Iterable[str]] | None = None) -> list[str]:
    """All warnings for ``formula``: finite-trace surprises, unsatisfiable, valid.

    Parameters
    ----------
    formula : Formula or str
        The task.
    letters : list of sets of str, optional
        Letters that can occur (e.g. the map's cell labels); satisfiability
        and validity are judged over them.  ``None`` means all subsets of the
        formula's propositions (the semantic checks are skipped above 16
        propositions).

    Returns
    -------
    list of str
        Human-readable warnings; empty for ordinary tasks.
    """
    f = parse(formula) if isinstance(formula, str) else formula
    out = pattern_warnings(f)
    if letters is None and len(f.propositions) > MAX_ALL_SUBSETS_PROPS:
        return out
    dfa = to_dfa(f, letters, warn=False)
    where = "" if letters is None else " over the given letters"
    if dfa.is_empty():
        out.append(f"'{to_string(f)}' is unsatisfiable{where}: no finite trace satisfies it")
    elif dfa.is_universal():
        out.append(f"'{to_string(f)}' is valid{where}: every finite trace satisfies it (the task is trivial)")
    return out
