"""Natural language to LTLf: an offline rule translator, grounding, model front ends.

>>> from ltlplan.nl import translate
>>> translate("Go to g1 or g2 first, then to g3, and finally to g4.", ["g1", "g2", "g3", "g4"]).ltl
'F((g1 | g2) & F(g3 & F g4))'
"""

from __future__ import annotations

from .errors import (
    AmbiguousReferenceError,
    AmbiguousTaskError,
    GroundingError,
    TranslationError,
    UnknownReferenceError,
)
from .grounding import Grounding, RegionInfo, coerce_regions
from .translation import METHODS, Translation, translate

__all__ = [
    "METHODS",
    "AmbiguousReferenceError",
    "AmbiguousTaskError",
    "Grounding",
    "GroundingError",
    "RegionInfo",
    "Translation",
    "TranslationError",
    "UnknownReferenceError",
    "coerce_regions",
    "translate",
]
