"""``ltlplan finetune``: fine-tune a causal language model on English->LTL pairs."""

from __future__ import annotations

import argparse
from typing import Any

from .common import EXIT_OK, flag, say
from .progress import CountBar


def add_parser(sub: Any) -> None:
    """Add ``finetune`` to the subcommands ``sub``."""
    p = sub.add_parser("finetune", help="fine-tune a causal LM on English->LTL pairs")
    p.add_argument("data", help="JSONL with text, ltl, props")
    p.add_argument("--model", required=True, help="base model directory")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--epochs", type=float, default=3.0)
    flag(p, "learning_rate", type=float, default=5e-5)
    flag(p, "batch_size", type=int, default=8)
    flag(p, "max_steps", type=int, default=-1)
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan finetune``."""
    from ..nl import finetune

    with CountBar("finetune") as bar:
        result = finetune.finetune(
            args.data,
            args.model,
            args.out,
            epochs=args.epochs,
            learning_rate=args.learning_rate,
            batch_size=args.batch_size,
            max_steps=args.max_steps,
            seed=args.seed,
            progress=bar,
        )
    eval_loss = f", eval loss {result.eval_loss:.4f}" if result.eval_loss is not None else ""
    say(
        f"fine-tuned on {result.num_examples} examples for {result.steps} steps "
        f"in {result.train_runtime_s:.1f} s; "
        f"loss {result.first_loss:.4f} -> {result.final_loss:.4f}{eval_loss}"
    )
    say(f"model saved to {result.out_dir}")
    return EXIT_OK
