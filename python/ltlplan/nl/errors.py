"""The errors of the English translator: one tree under :class:`TranslationError`.

::

    ValueError
    └── TranslationError           no task can be read, or a model gave no valid formula
        ├── AmbiguousTaskError     readings that mean different things, or unused words
        └── GroundingError         a place phrase fits no region, or several
            ├── UnknownReferenceError
            └── AmbiguousReferenceError

``except TranslationError`` catches every refusal of :func:`ltlplan.nl.translate`; they
are all ``ValueError`` subclasses, so ``except ValueError`` callers keep working.  Bad
arguments (an unknown ``method``, malformed regions) are plain ``ValueError``; a hosted
endpoint that cannot be reached raises :class:`ltlplan.nl.api.EndpointError`.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "AmbiguousReferenceError",
    "AmbiguousTaskError",
    "GroundingError",
    "TranslationError",
    "UnknownReferenceError",
]


class TranslationError(ValueError):
    """The command could not be read as a task (no place, or no pattern recognised)."""


class AmbiguousTaskError(TranslationError):
    """The command has several readings that mean different things, or words the
    translator could not place: it refuses rather than guess.

    Attributes
    ----------
    candidates : list of (str, str)
        The candidate formulas (Spot syntax) with their English readings, most likely
        first; empty when no reading used every word.
    unused : list of str
        Content words no reading used.
    """

    def __init__(
        self,
        message: str,
        candidates: Sequence[tuple[str, str]] = (),
        unused: Sequence[str] = (),
    ) -> None:
        super().__init__(message)
        self.candidates = list(candidates)
        self.unused = list(unused)


class GroundingError(TranslationError):
    """A phrase of the command could not be resolved to exactly one region.

    Attributes
    ----------
    phrase : str
        The phrase.
    candidates : list of (str, float)
        Regions it may mean, best first, with scores.
    """

    def __init__(self, message: str, phrase: str, candidates: Sequence[tuple[str, float]] = ()) -> None:
        super().__init__(message)
        self.phrase = phrase
        self.candidates = list(candidates)


class UnknownReferenceError(GroundingError):
    """The command refers to a place that is not a region of the map."""


class AmbiguousReferenceError(GroundingError):
    """The command refers to a place that several regions match about equally well."""
