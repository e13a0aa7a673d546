"""A second opinion: the grammar parser and a model (local or hosted) translate the same command,
and their agreement is the confidence signal.

Above both front ends in the layers of :mod:`ltlplan.nl`: it calls
:func:`ltlplan.nl.translation.translate`, :func:`ltlplan.nl.llm.translate_llm` and
:func:`ltlplan.nl.api.translate_api`, and none of them imports it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..ltl.checks import equivalent
from .api import translate_api
from .grounding import coerce_regions
from .llm import translate_llm
from .errors import TranslationError
from .translation import translate

if TYPE_CHECKING:
    pass

__all__ = ["CONFIDENCE", "SecondOpinion", "second_opinion"]

#: ``SecondOpinion.confidence`` by status.
CONFIDENCE = {
    "agree": "high",
    "disagree": "conflict",
    "parser refused": "model only",
    "model failed": "parser only",
    "both failed": "none",
}


@dataclass
class SecondOpinion:
    """The grammar parser's answer next to a model's, and whether they agree.

    Attributes
    ----------
    status : str
        ``"agree"`` (both answered, LTLf-equivalent), ``"disagree"`` (both answered, not
        equivalent), ``"parser refused"`` (the parser raised, the model answered),
        ``"model failed"`` (the model gave no valid formula, the parser answered) or
        ``"both failed"``.
    agree : bool or None
        Equivalence of the two formulas (:func:`ltlplan.ltl.checks.equivalent`, over the
        map's propositions); ``None`` unless both answered.
    parser, model : Translation or None
        The two translations.
    parser_error, model_error : Exception or None
        What each raised (for the parser, an :class:`AmbiguousTaskError` carries the
        candidate readings).
    method : str
        The model's front end, ``"llm"`` or ``"api"``.
    """

    text: str
    status: str
    agree: bool | None
    parser: Any
    model: Any
    parser_error: Exception | None
    model_error: Exception | None
    method: str = "llm"

    @property
    def parser_ltl(self) -> str | None:
        return None if self.parser is None else self.parser.ltl

    @property
    def model_ltl(self) -> str | None:
        return None if self.model is None else self.model.ltl

    @property
    def confidence(self) -> str:
        """The confidence signal: ``"high"`` (two independent readers agree),
        ``"conflict"`` (they disagree: the user decides), ``"parser only"`` / ``"model
        only"`` (one answered) or ``"none"``."""
        return CONFIDENCE[self.status]

    @property
    def translation(self) -> Any:
        """The answer to act on without asking: the parser's when the two agree or only
        the parser answered; ``None`` on a conflict, a refusal by the parser (the model
        alone is not trusted) or when both failed."""
        return self.parser if self.status in ("agree", "model failed") else None


def second_opinion(
    text: str, regions: Any, model: Any = None, *, method: str = "llm", **kw: Any
) -> SecondOpinion:
    """Translate ``text`` with the grammar parser and with a model, and compare.

    Agreement (LTLf equivalence of the two answers) is a confidence signal: an answer
    both give is more trustworthy than either alone; a disagreement or a refusal is for
    the user to settle.  ``method="llm"`` (default) asks a local model (``kw`` go to
    :func:`translate_llm`: ``tokenizer``, ``num_samples``, ``constrained``, ...);
    ``method="api"`` a hosted endpoint (``model`` is the served model's name; ``kw`` go
    to :func:`ltlplan.nl.api.translate_api`: ``base_url``, ``endpoint``, ``constrained``,
    ``grammar_field``, ...).  ``parser_kwargs`` (a dict) go to the parser.

    Raises
    ------
    ValueError
        For bad arguments (no model, bad regions, an unknown ``method``), as the two
        translators raise them.
    """

    if method not in ("llm", "api"):
        raise ValueError(f"method: 'llm' or 'api' for the second opinion, got {method!r}")
    parser_kwargs = dict(kw.pop("parser_kwargs", None) or {})
    names = [r.name for r in coerce_regions(regions)]
    parser = model_tr = None
    perr: Exception | None = None
    merr: Exception | None = None
    try:
        parser = translate(text, regions, method="rules", **parser_kwargs)
    except TranslationError as e:  # AmbiguousTaskError and the grounding errors included
        perr = e
    try:
        if method == "llm":
            model_tr = translate_llm(text, regions, model=model, **kw)
        else:
            model_tr = translate_api(text, regions, model=model, **kw)
    except TranslationError as e:
        merr = e
    agree: bool | None = None
    if parser is not None and model_tr is not None:
        agree = equivalent(parser.formula, model_tr.formula, props=names)
        status = "agree" if agree else "disagree"
    elif model_tr is not None:
        status = "parser refused"
    elif parser is not None:
        status = "model failed"
    else:
        status = "both failed"
    return SecondOpinion(text, status, agree, parser, model_tr, perr, merr, method)
