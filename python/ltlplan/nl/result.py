"""The result of an English-to-LTL translation, shared by every front end.

A leaf of :mod:`ltlplan.nl` (it imports only the LTL formula type and the grounding result), so
the rule translator, the model front ends and their prompts all return it without importing
one another.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..ltl.formula import Formula
from .grounding import Grounding

__all__ = ["Translation"]


@dataclass
class Translation:
    """The result of :func:`translate`.

    Attributes
    ----------
    text : str
        The command as given.
    ltl : str
        The formula in Spot syntax (``F(g1 & F g2) & G !us``).
    formula : Formula
        The parsed formula.
    groundings : dict of str to Grounding
        Each region phrase of the command and the region it was resolved to, with a
        score (see :class:`~ltlplan.nl.grounding.Grounding`).
    english : str
        The formula read back in English, for the user to check.
    method : str
        ``"rules"``, ``"llm"`` or ``"api"``.
    latency_s : float
        Wall time of the translation.
    notes : list of str
        Spelling corrections, ignored phrases and other remarks.
    candidates : list of str
        For model methods: the valid formulas proposed by the samples (before voting).
    raw : list of str
        For model methods: the raw model outputs.
    embeddings : str
        Whether the sentence-embedding model took part: ``"used"`` (a phrase of the answer
        was grounded by it), ``"consulted"`` (it was asked about a phrase, but the answer
        uses none of its groundings), ``"not needed"`` (allowed, but every phrase was
        grounded lexically; not loaded for this command), ``"unavailable"``
        (``embeddings="auto"`` and the optional packages are missing: the answer may differ
        where they are installed), ``"off"`` (``embeddings=False``, and model methods).
    """

    text: str
    ltl: str
    formula: Formula
    groundings: dict[str, Grounding]
    english: str
    method: str
    latency_s: float = 0.0
    notes: list[str] = field(default_factory=list)
    candidates: list[str] = field(default_factory=list)
    raw: list[str] = field(default_factory=list)
    embeddings: str = "off"

    @property
    def propositions(self) -> list[str]:
        """The region names the formula uses (sorted)."""
        return sorted(self.formula.propositions)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable view."""
        return {
            "text": self.text,
            "ltl": self.ltl,
            "english": self.english,
            "method": self.method,
            "groundings": {
                k: {"region": g.region, "score": g.score, "method": g.method}
                for k, g in self.groundings.items()
            },
            "latency_s": self.latency_s,
            "notes": list(self.notes),
            "candidates": list(self.candidates),
            "embeddings": self.embeddings,
        }

    def __str__(self) -> str:
        return self.ltl
