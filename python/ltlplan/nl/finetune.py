"""Fine-tuning a causal or sequence-to-sequence model on (command, formula) pairs.

``ltlplan finetune DATA.jsonl --model DIR --out DIR`` calls :func:`finetune`.

* :class:`NlLtlDataset` pairs each command's prompt (the same chat messages the LLM
  front end sends, see :func:`ltlplan.nl.prompts.build_messages`, without few-shot
  examples by default) with its target ``LTL: <formula>``.  For a causal model the
  input is prompt + target and the prompt tokens are masked to ``-100`` in the labels,
  so the loss is the target's alone; for an encoder-decoder the prompt is the input and
  the target the labels.
* :class:`transformers.DataCollatorForSeq2Seq` pads inputs and pads labels with
  ``-100`` (padding is never learned).
* :class:`transformers.Trainer` runs the optimisation; the losses are recorded.

Training data: any JSONL of ``{"text", "ltl", "props"}`` lines, e.g. synthetic pairs
from :func:`ltlplan.nl.synth.generate_pairs` (``ltlplan.nl.synth.write_jsonl``).
"""

from __future__ import annotations

import inspect
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .evaluate import load_jsonl
from .prompts import SYSTEM_PROMPT, build_messages, render_prompt, uses_special_tokens

__all__ = ["FinetuneResult", "NlLtlDataset", "finetune", "format_example"]


def _prompt_text(
    tokenizer: Any, text: str, props: Sequence[str], examples: Any, seq2seq: bool, system: str | None = None
) -> str:
    msgs = build_messages(text, list(props), examples=examples, system=system or SYSTEM_PROMPT)
    return render_prompt(tokenizer, msgs, seq2seq)


def format_example(
    tokenizer: Any,
    row: dict[str, Any],
    *,
    seq2seq: bool = False,
    max_length: int = 512,
    examples: Any = (),
    system: str | None = None,
) -> dict[str, list[int]]:
    """Token ids and labels of one (command, formula) pair.

    Returns ``{"input_ids", "attention_mask", "labels"}``; for a causal model the labels
    are ``-100`` over the prompt, so only the answer is learned.
    """
    props = row.get("props") or []
    if not props:
        from .logic import parse

        props = sorted(parse(row["ltl"]).propositions)
    prompt = _prompt_text(tokenizer, str(row["text"]), props, examples, seq2seq, system)
    answer = f" {row['ltl']}" if prompt.endswith("LTL:") else f"LTL: {row['ltl']}"
    eos = tokenizer.eos_token or ""
    if seq2seq:
        enc = tokenizer(prompt, truncation=True, max_length=max_length)
        lab = tokenizer(answer.strip(), truncation=True, max_length=max_length)["input_ids"]
        return {
            "input_ids": list(enc["input_ids"]),
            "attention_mask": list(enc["attention_mask"]),
            "labels": list(lab),
        }
    p_ids = list(tokenizer(prompt, add_special_tokens=uses_special_tokens(tokenizer, seq2seq))["input_ids"])
    a_ids = list(tokenizer(answer + eos, add_special_tokens=False)["input_ids"])
    if len(p_ids) + len(a_ids) > max_length:  # keep the answer, cut the prompt's start
        p_ids = p_ids[max(0, len(p_ids) + len(a_ids) - max_length) :]
    ids = p_ids + a_ids
    return {"input_ids": ids, "attention_mask": [1] * len(ids), "labels": [-100] * len(p_ids) + a_ids}


class NlLtlDataset:
    """A torch-style dataset of tokenised (command, formula) pairs.

    Parameters
    ----------
    rows : list of dict or path
        ``{"text", "ltl", "props"}`` rows, or a JSONL file of them.
    tokenizer : PreTrainedTokenizer
        The model's tokenizer.
    seq2seq : bool
        Encoder-decoder layout (prompt in, answer as labels) instead of causal.
    max_length : int
        Truncation length in tokens.
    examples : list, optional
        Few-shot examples to put in each prompt (default none: shorter sequences).
    """

    def __init__(
        self,
        rows: Sequence[dict[str, Any]] | str | os.PathLike[str],
        tokenizer: Any,
        *,
        seq2seq: bool = False,
        max_length: int = 512,
        examples: Any = (),
        system: str | None = None,
    ) -> None:
        self.rows = load_jsonl(rows) if isinstance(rows, (str, os.PathLike)) else list(rows)
        if not self.rows:
            raise ValueError("training data: no rows")
        self.features = [
            format_example(
                tokenizer, r, seq2seq=seq2seq, max_length=max_length, examples=examples, system=system
            )
            for r in self.rows
        ]

    def __len__(self) -> int:
        return len(self.features)

    def __getitem__(self, i: int) -> dict[str, list[int]]:
        return self.features[i]


@dataclass
class FinetuneResult:
    """What :func:`finetune` did."""

    out_dir: str
    losses: list[float] = field(default_factory=list)
    steps: int = 0
    train_runtime_s: float = 0.0
    eval_loss: float | None = None
    num_examples: int = 0

    @property
    def first_loss(self) -> float:
        return self.losses[0] if self.losses else math.nan

    @property
    def final_loss(self) -> float:
        return self.losses[-1] if self.losses else math.nan


def finetune(
    data_path: str | os.PathLike[str] | Sequence[dict[str, Any]],
    model: Any,
    out_dir: str | os.PathLike[str],
    *,
    epochs: float = 3.0,
    learning_rate: float = 5e-5,
    batch_size: int = 8,
    max_steps: int = -1,
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
    tokenizer: Any = None,
    max_length: int = 512,
    gradient_accumulation_steps: int = 1,
    warmup_ratio: float = 0.0,
    weight_decay: float = 0.0,
    logging_steps: int = 1,
    eval_path: str | os.PathLike[str] | None = None,
    device: str = "auto",
    local_files_only: bool = True,
    bf16: bool = False,
    examples: Any = (),
    system: str | None = None,
) -> FinetuneResult:
    """Fine-tune ``model`` on the pairs in ``data_path`` and save it to ``out_dir``.

    Parameters
    ----------
    data_path : path or list of dict
        JSONL of ``{"text", "ltl", "props"}`` lines (or the rows).
    model : str or PreTrainedModel
        Model directory / hub name (read with ``local_files_only``), or a loaded model
        (then pass ``tokenizer``).
    out_dir : path
        Where the fine-tuned model and tokenizer are saved (reload with
        ``translate(..., method="llm", model=out_dir)``).
    epochs, learning_rate, batch_size, max_steps, seed
        Training hyperparameters (``max_steps > 0`` overrides ``epochs``).
    progress : callable, optional
        ``progress(step, total_steps)`` after each optimisation step.
    device : str
        ``"auto"`` (GPU when available), ``"cpu"`` or ``"cuda"``.
    examples, system
        Few-shot examples and system prompt of the training prompts; use the same at
        inference (``translate(..., method="llm", examples=..., system=...)``).

    Returns
    -------
    FinetuneResult
        With the training losses (one per ``logging_steps``).
    """
    import torch
    from transformers import (
        AutoConfig,
        AutoModelForCausalLM,
        AutoModelForSeq2SeqLM,
        AutoTokenizer,
        DataCollatorForSeq2Seq,
        Trainer,
        TrainerCallback,
        TrainingArguments,
    )

    if batch_size < 1:
        raise ValueError(f"batch_size must be >= 1, got {batch_size}")
    if learning_rate <= 0:
        raise ValueError(f"learning_rate must be > 0, got {learning_rate}")
    if isinstance(model, (str, os.PathLike)):
        path = str(model)
        try:
            config = AutoConfig.from_pretrained(path, local_files_only=local_files_only)
        except OSError:
            raise ValueError(f"model: cannot load '{path}' (give a local model directory)") from None
        cls = AutoModelForSeq2SeqLM if getattr(config, "is_encoder_decoder", False) else AutoModelForCausalLM
        mdl = cls.from_pretrained(path, local_files_only=local_files_only)
        tok = tokenizer or AutoTokenizer.from_pretrained(path, local_files_only=local_files_only)
    else:
        if tokenizer is None:
            raise ValueError("tokenizer: required when model is an already loaded model object")
        mdl, tok = model, tokenizer
    if tok.pad_token_id is None:
        tok.pad_token = tok.eos_token
    seq2seq = bool(getattr(mdl.config, "is_encoder_decoder", False))
    train = NlLtlDataset(
        data_path, tok, seq2seq=seq2seq, max_length=max_length, examples=examples, system=system
    )
    evald = (
        NlLtlDataset(eval_path, tok, seq2seq=seq2seq, max_length=max_length, examples=examples, system=system)
        if eval_path
        else None
    )
    use_cpu = device == "cpu" or (device == "auto" and not torch.cuda.is_available())
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    kw: dict[str, Any] = dict(
        output_dir=str(out / "checkpoints"),
        num_train_epochs=epochs,
        max_steps=max_steps,
        learning_rate=learning_rate,
        per_device_train_batch_size=batch_size,
        per_device_eval_batch_size=batch_size,
        gradient_accumulation_steps=gradient_accumulation_steps,
        weight_decay=weight_decay,
        logging_steps=logging_steps,
        save_strategy="no",
        report_to=[],
        seed=seed,
        data_seed=seed,
        bf16=bf16,
        disable_tqdm=True,
        dataloader_pin_memory=not use_cpu,
        remove_unused_columns=False,
    )
    # keyword names moved between transformers releases
    params = inspect.signature(TrainingArguments.__init__).parameters
    if "warmup_ratio" in params:
        kw["warmup_ratio"] = warmup_ratio
    elif warmup_ratio:
        kw["warmup_steps"] = warmup_ratio  # a float below 1 is a ratio in transformers >= 5
    kw["eval_strategy" if "eval_strategy" in params else "evaluation_strategy"] = "no"
    kw["use_cpu" if "use_cpu" in params else "no_cuda"] = use_cpu
    args = TrainingArguments(**kw)
    losses: list[float] = []

    class _Record(TrainerCallback):
        def on_log(
            self, args: Any, state: Any, control: Any, logs: dict[str, float] | None = None, **kw: Any
        ) -> None:
            if logs and "loss" in logs:
                losses.append(float(logs["loss"]))

        def on_step_end(self, args: Any, state: Any, control: Any, **kw: Any) -> None:
            if progress is not None:
                progress(int(state.global_step), int(state.max_steps))

    collator = DataCollatorForSeq2Seq(tok, model=mdl, label_pad_token_id=-100, padding=True)
    trainer = Trainer(
        model=mdl,
        args=args,
        train_dataset=train,
        eval_dataset=evald,
        data_collator=collator,
        callbacks=[_Record()],
    )
    try:  # the losses are returned; do not also print them
        from transformers import PrinterCallback

        trainer.remove_callback(PrinterCallback)
    except ImportError:  # pragma: no cover
        pass
    t0 = time.perf_counter()
    state = trainer.train()
    runtime = time.perf_counter() - t0
    eval_loss = None
    if evald is not None:
        eval_loss = float(trainer.evaluate()["eval_loss"])
    trainer.save_model(str(out))
    tok.save_pretrained(str(out))
    return FinetuneResult(str(out), losses, int(state.global_step), runtime, eval_loss, len(train))
