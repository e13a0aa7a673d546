"""Local transformers front end and fine-tuning, on a tiny randomly initialised Llama
model and a character-level tokenizer built here (nothing is downloaded)."""

from __future__ import annotations

from typing import Any

import pytest
import tiny_lm

torch = pytest.importorskip("torch")
transformers = pytest.importorskip("transformers")
pytest.importorskip("accelerate")

from ltlplan.ltl.parser import parse  # noqa: E402
from ltlplan.nl import TranslationError, translate  # noqa: E402
from ltlplan.nl.finetune import NlLtlDataset, finetune, format_example  # noqa: E402
from ltlplan.nl.llm import LocalModel  # noqa: E402
from ltlplan.nl.opinion import second_opinion  # noqa: E402
from ltlplan.nl.prompts import build_messages, lift_names  # noqa: E402

SYSTEM = "Translate the command to LTL."


_tokenizer = tiny_lm.tokenizer
_model = tiny_lm.model


def _untrained(seed: int) -> tuple[Any, dict[str, Any]]:
    """An untrained tiny model, and the keywords that go with it: its tokenizer, no examples,
    the test prompt."""
    tok = _tokenizer()
    return _model(len(tok), seed=seed), {"tokenizer": tok, "examples": (), "system": SYSTEM}


ROWS = [{"text": "go to g1", "ltl": "F g1", "props": ["g1", "g2"]}] * 8


def test_labels_mask_the_prompt() -> None:
    tok = _tokenizer()
    ex = format_example(tok, ROWS[0], examples=(), system=SYSTEM)
    labels, ids = ex["labels"], ex["input_ids"]
    assert len(labels) == len(ids) == len(ex["attention_mask"])
    n_prompt = labels.count(-100)
    assert n_prompt > 0 and all(v == -100 for v in labels[:n_prompt])
    assert tok.decode(labels[n_prompt:], skip_special_tokens=True) == " F g1"
    assert labels[-1] == tok.eos_token_id
    ds = NlLtlDataset(ROWS, tok, examples=(), system=SYSTEM)
    assert len(ds) == 8 and ds[0] == ex
    with pytest.raises(ValueError):
        NlLtlDataset([], tok)


def test_finetune_loss_decreases_and_model_reloads(tmp_path) -> None:
    tok = _tokenizer()
    model = _model(len(tok))
    steps = []
    res = finetune(
        ROWS,
        model,
        tmp_path / "out",
        tokenizer=tok,
        max_steps=40,
        learning_rate=1e-2,
        batch_size=4,
        device="cpu",
        seed=0,
        examples=(),
        system=SYSTEM,
        progress=lambda s, t: steps.append((s, t)),
    )
    assert res.steps == 40 and len(res.losses) == 40
    assert steps[-1] == (40, 40)
    first, last = sum(res.losses[:3]) / 3, sum(res.losses[-3:]) / 3
    assert last < 0.5 * first
    assert (tmp_path / "out" / "config.json").exists()
    # the saved model reloads from the directory and generates the learned answer
    tr = translate(
        "go to g1",
        ["g1", "g2"],
        method="llm",
        model=str(tmp_path / "out"),
        examples=(),
        system=SYSTEM,
        max_new_tokens=8,
    )
    assert tr.method == "llm" and tr.ltl == "F g1"
    assert tr.raw and tr.candidates == ["F g1"]
    lm = LocalModel(str(tmp_path / "out"))
    outs = lm.generate([{"role": "user", "content": "x"}], 3, max_new_tokens=5, temperature=1.0, seed=1)
    assert len(outs) == 3 and all(isinstance(o, str) for o in outs)


def test_untrained_model_gives_clear_error() -> None:
    model, kw = _untrained(3)
    with pytest.raises(TranslationError, match="no valid formula"):
        translate(
            "go to g1",
            ["g1"],
            method="llm",
            model=model,
            max_new_tokens=6,
            retries=1,
            constrained=False,
            **kw,
        )


def test_untrained_model_constrained_gives_a_formula_over_the_map() -> None:
    for seed in (3, 4):
        model, kw = _untrained(seed)
        tr = translate(
            "go to g1", ["g1", "home"], method="llm", model=model, max_new_tokens=12, retries=0, **kw
        )
        assert tr.method == "llm"
        assert parse(tr.ltl).propositions <= {"g1", "home"} and tr.formula.propositions


class FixedAnswers:
    """A test double with LocalModel's generate interface: always the same answer."""

    def __init__(self, answer: str) -> None:
        self.answer = answer
        self.names: list[object] = []
        self.prompts: list[str] = []

    def generate(self, messages, n, *, max_new_tokens, temperature, seed, constraint_names=None):
        self.names.append(constraint_names)
        self.prompts.append(messages[-1]["content"])
        return [self.answer] * n


def test_names_the_parser_cannot_read_bare_are_lifted_to_placeholders() -> None:
    assert lift_names(["g1", "café", "true", "place_0"]) == {
        "g1": "g1",
        "place_1": "café",
        "place_2": "true",
        "place_0": "place_0",
    }
    msgs = build_messages("go to the café", ["g1", "café"], examples=())
    assert "Regions: g1, place_0" in msgs[-1]["content"]
    fake = FixedAnswers("LTL: F(place_0 & F g1)")
    tr = translate("go to the café, then g1", ["g1", "café"], method="llm", model=fake, examples=())
    assert fake.names == [["g1", "place_0"]]
    assert tr.formula.propositions == {"café", "g1"}
    assert tr.ltl == 'F("café" & F g1)'
    fake = FixedAnswers("LTL: F g1")
    translate("go to g1", ["g1", "café"], method="llm", model=fake, constrained=False, examples=())
    assert fake.names == [None]


@pytest.mark.parametrize(
    ("answer", "status", "agree"),
    [
        ("LTL: F(g1 & F g2)", "agree", True),
        ("LTL: !G !(g1 & F g2)", "agree", True),  # equivalent, written differently
        ("LTL: F g1 & F g2", "disagree", False),
        ("LTL: F(g2 & F g1)", "disagree", False),
        ("no idea", "model failed", None),
    ],
)
def test_second_opinion_compares_by_ltlf_equivalence(answer, status, agree) -> None:
    op = second_opinion("Go to g1, then g2.", ["g1", "g2"], FixedAnswers(answer), retries=0)
    assert op.status == status and op.agree is agree
    assert op.parser_ltl == "F(g1 & F g2)" and op.parser_error is None
    if status == "model failed":
        assert op.model is None and isinstance(op.model_error, TranslationError)
    else:
        assert op.model_error is None and op.model_ltl == answer[5:]


def test_second_opinion_when_the_parser_refuses() -> None:
    op = second_opinion("go to g1 or g2 maybe", ["g1", "g2"], FixedAnswers("LTL: F(g1 | g2)"))
    assert op.status == "parser refused" and op.agree is None
    assert isinstance(op.parser_error, TranslationError) and op.parser is None
    assert op.model_ltl == "F(g1 | g2)"
    op = second_opinion("go to g1 or g2 maybe", ["g1", "g2"], FixedAnswers("?"), retries=0)
    assert op.status == "both failed" and op.parser is None and op.model is None


def test_second_opinion_with_the_tiny_model() -> None:
    model, kw = _untrained(5)
    op = second_opinion("Go to g1, then g2.", ["g1", "g2"], model, max_new_tokens=12, retries=0, **kw)
    # a random model writes some formula over the map; it is not the parser's
    assert op.parser_ltl == "F(g1 & F g2)"
    assert op.status == "disagree" and op.agree is False
    assert parse(op.model_ltl).propositions <= {"g1", "g2"}


def test_missing_model_directory_is_not_downloaded(tmp_path) -> None:
    with pytest.raises(ValueError, match=r"without downloading|cannot load"):
        translate("go to g1", ["g1"], method="llm", model=str(tmp_path / "nope"))
    with pytest.raises(ValueError, match="model"):
        translate("go to g1", ["g1"], method="llm")
