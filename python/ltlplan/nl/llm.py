"""Local transformers front end (``translate(..., method="llm")``).

Loads any causal or sequence-to-sequence model from a local directory or a hub name
(e.g. a local copy of ``meta-llama/Llama-3.2-1B-Instruct``, or a model fine-tuned with
:mod:`ltlplan.nl.finetune`) and runs the shared prompt / extract / validate / retry /
vote pipeline of :mod:`ltlplan.nl.prompts`.  Models are read with
``local_files_only=True`` unless the caller passes ``local_files_only=False``: nothing
is downloaded behind the user's back.

Needs the optional packages ``torch`` and ``transformers``.
"""

from __future__ import annotations

import os
from collections import OrderedDict
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

from .grounding import coerce_regions, lru_get
from .prompts import lift_names, render_prompt, run_model_pipeline, uses_special_tokens

if TYPE_CHECKING:
    from .result import Translation

__all__ = [
    "LocalModel",
    "clear_model_cache",
    "load_model",
    "translate_llm",
]


class LocalModel:
    """A tokenizer and a generative model, ready to answer chat messages.

    Parameters
    ----------
    model : str or PreTrainedModel
        A directory or hub name, or an already loaded model (then pass ``tokenizer``).
    tokenizer : PreTrainedTokenizer, optional
        Required with a loaded model.
    device : str
        ``"cpu"``, ``"cuda"``, ``"cuda:1"``, ... or ``"auto"`` (CUDA when available).
    local_files_only : bool
        Do not download (default).  Set ``False`` to let transformers fetch a hub model.
    dtype : str or torch.dtype, optional
        E.g. ``"bfloat16"`` on a GPU.
    """

    def __init__(
        self,
        model: Any,
        tokenizer: Any = None,
        device: str = "cpu",
        local_files_only: bool = True,
        dtype: Any = None,
    ) -> None:
        import torch
        from transformers import AutoConfig, AutoModelForCausalLM, AutoModelForSeq2SeqLM, AutoTokenizer

        if device == "auto":
            device = "cuda" if torch.cuda.is_available() else "cpu"
        self.device = device
        # A transformers model: loaded here, or any model object the caller passes in.
        self.model: Any
        if isinstance(model, (str, os.PathLike)):
            path = str(model)
            if local_files_only and not os.path.isdir(path):
                os.environ.setdefault("HF_HUB_OFFLINE", "1")
            try:
                config = AutoConfig.from_pretrained(path, local_files_only=local_files_only)
            except OSError as e:
                raise ValueError(
                    f"model: cannot load '{path}' without downloading ({e.__class__.__name__}); give a local "
                    "model directory, or pass local_files_only=False to allow a download"
                ) from None
            kw: dict[str, Any] = {"local_files_only": local_files_only}
            if dtype is not None:
                kw["dtype"] = getattr(torch, dtype) if isinstance(dtype, str) else dtype
            cls = (
                AutoModelForSeq2SeqLM
                if getattr(config, "is_encoder_decoder", False)
                else AutoModelForCausalLM
            )
            self.model = cls.from_pretrained(path, **kw)
            self.tokenizer = AutoTokenizer.from_pretrained(path, local_files_only=local_files_only)
            self.name = path
        else:
            if tokenizer is None:
                raise ValueError("tokenizer: required when model is an already loaded model object")
            self.model = model
            self.tokenizer = tokenizer
            self.name = getattr(getattr(model, "config", None), "_name_or_path", type(model).__name__)
        self.model.to(device)
        self.model.eval()
        self.is_seq2seq = bool(getattr(self.model.config, "is_encoder_decoder", False))
        if self.tokenizer.pad_token_id is None and self.tokenizer.eos_token is not None:
            self.tokenizer.pad_token = self.tokenizer.eos_token

    def render(self, messages: Sequence[dict[str, str]]) -> str:
        """The prompt text: the tokenizer's chat template when it has one."""
        return render_prompt(self.tokenizer, messages, self.is_seq2seq)

    def generate(
        self,
        messages: Sequence[dict[str, str]],
        n: int = 1,
        *,
        max_new_tokens: int = 64,
        temperature: float = 0.7,
        seed: int | None = 0,
        constraint_names: Sequence[str] | None = None,
    ) -> list[str]:
        """``n`` answers to the messages (greedy when ``n == 1`` or ``temperature == 0``).

        With ``constraint_names``, decoding is grammar-constrained
        (:class:`~ltlplan.nl.constrained.LtlLogitsProcessor`): the answer is the formula
        alone (the prompt ends with ``LTL:``), well formed and over those names only.
        """
        import torch

        prompt = self.render(messages)
        if constraint_names is not None and not prompt.rstrip().endswith("LTL:"):
            prompt = prompt + "LTL:"  # the answer's prefix, so that the model writes the formula
        enc = self.tokenizer(
            prompt,
            return_tensors="pt",
            add_special_tokens=uses_special_tokens(self.tokenizer, self.is_seq2seq),
        )
        enc = {k: v.to(self.device) for k, v in enc.items() if k in ("input_ids", "attention_mask")}
        sample = n > 1 and temperature > 0
        if seed is not None:
            torch.manual_seed(seed)
        gen_kw: dict[str, Any] = {
            "max_new_tokens": max_new_tokens,
            "num_return_sequences": n,
            "do_sample": sample,
            "pad_token_id": self.tokenizer.pad_token_id,
        }
        if sample:
            gen_kw["temperature"] = temperature
            gen_kw["top_p"] = 0.95
        if constraint_names is not None:
            from transformers import LogitsProcessorList

            from .constrained import LtlLogitsProcessor

            gen_kw["logits_processor"] = LogitsProcessorList(
                [
                    LtlLogitsProcessor(
                        self.tokenizer,
                        constraint_names,
                        prompt_length=1 if self.is_seq2seq else enc["input_ids"].shape[1],
                        max_new_tokens=max_new_tokens,
                    )
                ]
            )
        with torch.no_grad():
            out = self.model.generate(**enc, **gen_kw)
        start = 0 if self.is_seq2seq else enc["input_ids"].shape[1]
        # decode of one sequence of ids gives one string (a list only for a batch).
        return [cast(str, self.tokenizer.decode(seq[start:], skip_special_tokens=True)) for seq in out]


#: Loaded models kept by :func:`load_model` (least recently used out): a model is large.
MODEL_CACHE_SIZE = 2
_CACHE: OrderedDict[tuple[str, str, bool, str], LocalModel] = OrderedDict()


def load_model(
    model: str | os.PathLike[str], device: str = "cpu", local_files_only: bool = True, dtype: Any = None
) -> LocalModel:
    """A :class:`LocalModel`, cached per (path, device, dtype); at most
    :data:`MODEL_CACHE_SIZE` stay loaded (least recently used out)."""
    key = (str(model), device, local_files_only, str(dtype))
    return lru_get(
        _CACHE,
        key,
        MODEL_CACHE_SIZE,
        lambda: LocalModel(model, device=device, local_files_only=local_files_only, dtype=dtype),
    )


def clear_model_cache() -> None:
    """Unload the models :func:`load_model` keeps."""
    _CACHE.clear()


def translate_llm(
    text: str,
    regions: Any,
    *,
    model: Any = None,
    tokenizer: Any = None,
    device: str = "cpu",
    num_samples: int = 1,
    max_new_tokens: int = 64,
    temperature: float = 0.7,
    seed: int | None = 0,
    retries: int = 2,
    local_files_only: bool = True,
    dtype: Any = None,
    examples: Sequence[tuple[str, str, list[str]]] | None = None,
    system: str | None = None,
    constrained: bool = True,
) -> Translation:
    """Translate with a local transformers model (see :func:`ltlplan.nl.translate`).

    Parameters
    ----------
    model : str, LocalModel or PreTrainedModel
        Model directory or hub name (``$LTLPLAN_LLM_MODEL`` when omitted), a
        :class:`LocalModel`, or a loaded model (with ``tokenizer``).  Any other object
        with LocalModel's ``generate(messages, n, *, max_new_tokens, temperature, seed,
        constraint_names)`` method is used as it is.
    constrained : bool
        Grammar-constrained decoding (default): every answer is a well-formed formula
        over the map's names as the prompt shows them (:func:`~ltlplan.nl.prompts.lift_names`),
        cut to fit ``max_new_tokens`` (see :mod:`ltlplan.nl.constrained`).  ``False``
        samples freely and relies on extraction, validation and retries.
    num_samples : int
        Answers to sample; more than one enables voting by LTLf equivalence.
    retries : int
        Extra attempts (with the error fed back) when no answer is a valid formula.
    """
    if model is None:
        model = os.environ.get("LTLPLAN_LLM_MODEL")
        if not model:
            raise ValueError(
                "model: give a local model directory (or set LTLPLAN_LLM_MODEL) for method='llm'"
            )
    lm: LocalModel  # or any object with its generate() (``model`` is not checked further)
    if isinstance(model, LocalModel):
        lm = model
    elif isinstance(model, (str, os.PathLike)):
        lm = load_model(model, device=device, local_files_only=local_files_only, dtype=dtype)
    elif _is_transformers_model(model):
        lm = LocalModel(model, tokenizer=tokenizer, device=device)
    elif callable(getattr(model, "generate", None)):
        lm = model
    else:
        raise ValueError(
            f"model: expected a model directory, a LocalModel or a transformers model, got {model!r}"
        )
    names = list(lift_names([r.name for r in coerce_regions(regions)])) if constrained else None
    calls = [0]

    def gen(messages: list[dict[str, str]], n: int) -> list[str]:
        calls[0] += 1
        s = None if seed is None else seed + calls[0] - 1
        return lm.generate(
            messages,
            n,
            max_new_tokens=max_new_tokens,
            temperature=temperature,
            seed=s,
            constraint_names=names,
        )

    return run_model_pipeline(
        text,
        regions,
        gen,
        method="llm",
        num_samples=num_samples,
        retries=retries,
        examples=examples,
        system=system,
    )


def _is_transformers_model(model: Any) -> bool:
    try:
        from transformers import PreTrainedModel
    except ImportError:  # pragma: no cover - transformers is optional
        return False
    return isinstance(model, PreTrainedModel)
