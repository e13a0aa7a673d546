"""Grammar-constrained decoding: the viable-prefix automaton against a brute-force check
with the LTL parser, the logits processor on token ids, and generation with a tiny
randomly initialised model (nothing is downloaded)."""

from __future__ import annotations

import random

import pytest
import tiny_lm

from ltlplan.ltl.parser import LtlSyntaxError, _tokenize, parse
from ltlplan.nl.constrained import LtlLogitsProcessor, LtlPrefixAutomaton

NAMES = ["g1", "g12", "home", "tower", "t_2"]
CANONICAL = {"!", "&", "|", "->", "<->", "(", ")", "true", "false", "F", "G", "X", "N", "U", "R", "W", "M"}
LEXEMES = sorted(CANONICAL | set(NAMES))

#: A synthetic vocabulary: operators, name pieces, glued words, aliases the processor must
#: refuse, and junk.
VOCAB = [
    "F", "G", "X", "N", "U", "R", "W", "M", "!", "&", "|", "->", "-", ">", "<", "<-", "<->",
    "(", ")", " ", " (", "))", " F", " g", "g", "1", "2", "g1", "g12", "ho", "home", "me", "t",
    "to", "wer", "true", "rue", "false", " &", "& ", "F(", "GF", "Fg1", "GFt", "_2", "WX", "V",
    "&&", "||", "=>", "~", "0", "Q", ".", "z", " U ", "<>", "[]", " | ", "e", "x", "Ftrue", ") ",
]  # fmt: skip
EOS = len(VOCAB)


def _parses(s: str) -> bool:
    try:
        f = parse(s)
        toks = _tokenize(s, weak_x=False)
    except LtlSyntaxError:
        return False
    return f.propositions <= set(NAMES) and all(
        t.kind == "end" or t.text in CANONICAL | set(NAMES) for t in toks
    )


def _oracle_viable(prefix: str) -> bool:
    """Some continuation parses: finish the trailing word or symbol with the rest of any
    lexeme, add an operand or not, and close the open parentheses."""
    run = ""
    for c in reversed(prefix):
        if c == " " or (run and (c.isalnum() or c == "_") != (run[0].isalnum() or run[0] == "_")):
            break
        run = c + run
    tails = {""}
    for k in range(len(run)):
        tails |= {lex[len(run) - k :] for lex in LEXEMES if lex.startswith(run[k:])}
    close = ")" * max(prefix.count("(") - prefix.count(")"), 0)
    return any(_parses(prefix + t + mid + close) for t in tails for mid in ("", " true"))


def test_automaton_matches_brute_force_on_random_token_sequences() -> None:
    proc = LtlLogitsProcessor(names=NAMES, token_texts=VOCAB, eos_token_id=EOS)
    rng = random.Random(7)
    checked = eos_checked = 0
    for _seq in range(40):
        gen: list[int] = []
        prefix = ""
        for _step in range(12):
            allowed = set(proc.allowed_ids(gen))
            for tid, tok in enumerate(VOCAB):
                want = _oracle_viable(prefix + tok)
                assert (tid in allowed) == want, (prefix, tok, want)
                checked += 1
            assert (EOS in allowed) == _parses(prefix), prefix
            eos_checked += 1
            choices = sorted(allowed - {EOS})
            if not choices or rng.random() < 0.1:
                break
            # mostly stay viable, sometimes take any token (then only EOS may follow)
            tid = rng.choice(choices) if rng.random() < 0.9 else rng.randrange(len(VOCAB))
            gen.append(tid)
            prefix += VOCAB[tid]
            if not _oracle_viable(prefix):
                assert proc.state(gen) is None
                assert proc.allowed_ids(gen) == [EOS]
                break
    assert checked > 5000 and eos_checked > 100


def test_automaton_examples() -> None:
    a = LtlPrefixAutomaton(["g1", "home"])
    for s in ["F(g1 & F home) & G !g1", "GFg1", "g1 U home", "!(g1 <-> home) -> X N g1", "(true)"]:
        st = a.feed(s)
        assert st is not None and a.complete(st), s
    for s in ["F", "g1 U", "(g1", "g1 <-", "F(g1 & F ho"]:
        st = a.feed(s)
        assert st is not None and not a.complete(st), s
    for s in ["g2", "g1 g1", "F &", ")", "g1 && home", "G ~g1", "F g1 => home", "Fx", "U g1"]:
        assert a.feed(s) is None, s
    with pytest.raises(ValueError, match="names"):
        LtlPrefixAutomaton([])
    with pytest.raises(ValueError, match="bare proposition"):
        LtlPrefixAutomaton(["Kitchen"])
    with pytest.raises(ValueError, match="bare proposition"):
        LtlPrefixAutomaton(["true"])


def test_processor_masks_scores_per_row() -> None:
    torch = pytest.importorskip("torch")
    proc = LtlLogitsProcessor(names=NAMES, token_texts=VOCAB, eos_token_id=EOS, prompt_length=2)
    ids = torch.tensor([[5, 5, VOCAB.index("F")], [5, 5, VOCAB.index("g1")]])
    scores = torch.zeros(2, len(VOCAB) + 3)
    out = proc(ids, scores.clone())
    row0 = {i for i in range(out.shape[1]) if out[0, i] > float("-inf")}
    row1 = {i for i in range(out.shape[1]) if out[1, i] > float("-inf")}
    assert VOCAB.index(" g") in row0 and VOCAB.index("&") not in row0 and EOS not in row0
    assert VOCAB.index(" &") in row1 and EOS in row1 and VOCAB.index("home") not in row1
    assert all(i < len(VOCAB) + 1 for i in row0 | row1)  # padded vocabulary ids never allowed


torch_mod = pytest.importorskip("torch")
pytest.importorskip("transformers")


def _tiny_outputs(constrained: bool, seed: int) -> list[str]:
    from ltlplan.nl.llm import LocalModel

    tok = tiny_lm.tokenizer()
    lm = LocalModel(tiny_lm.model(len(tok), seed=seed), tokenizer=tok)
    msgs = [{"role": "user", "content": "Regions: g1, home\nCommand: go home"}]
    names = ["g1", "home"] if constrained else None
    return lm.generate(msgs, 4, max_new_tokens=24, temperature=1.0, seed=seed, constraint_names=names)


def test_tiny_model_constrained_outputs_parse_and_use_only_map_names() -> None:
    seen_unconstrained_bad = 0
    for seed in range(3):
        outs = _tiny_outputs(True, seed)
        assert len(outs) == 4
        a = LtlPrefixAutomaton(["g1", "home"])
        for o in outs:
            # the budget (24 one-character tokens) closes every formula in time
            assert a.complete(a.feed(o)), o
            assert parse(o).propositions <= {"g1", "home"}
        assert _tiny_outputs(True, seed) == outs  # seeded and deterministic
        for o in _tiny_outputs(False, seed):
            if not _parses_over(o, {"g1", "home"}):
                seen_unconstrained_bad += 1
    assert seen_unconstrained_bad >= 6


def _parses_over(s: str, names: set[str]) -> bool:
    try:
        return parse(s).propositions <= names
    except LtlSyntaxError:
        return False


def test_budget_estimate_is_the_shortest_completion() -> None:
    names = {"ab", "b"}
    alphabet = "ab ()!&|-<>Ftruels"  # enough for shortest completions

    def parses(s: str) -> bool:
        try:
            f = parse(s)
            toks = _tokenize(s, weak_x=False)
        except LtlSyntaxError:
            return False
        return f.propositions <= names and all(t.kind == "end" or t.text in CANONICAL | names for t in toks)

    def viable(s: str) -> bool:  # brute force, with completions up to 4 characters
        return shortest(s, 4) is not None

    def shortest(prefix: str, limit: int) -> int | None:
        level = [prefix]
        for n in range(limit + 1):
            if any(parses(s) for s in level):
                return n
            level = [s + c for s in level for c in alphabet]
        return None

    a = LtlPrefixAutomaton(names)
    prefixes = ["", "b", "(", "((", "F", "FG", "G F", "a", "F(a", "b -", "b <", "b <-", "!", "(b", "t", "fa"]
    prefixes += ["b U", "b W", "b R(", "X(", "b&", "(b | (", "F b"]
    for p in prefixes:
        st = a.feed(p)
        assert st is not None and viable(p), p
        assert a.min_rest(st) == shortest(p, 4), p
    assert a.feed("bW") is None and not viable("bW")  # one word, the name bW


def test_tiny_seq2seq_model_constrained_outputs_parse() -> None:
    from transformers import T5Config, T5ForConditionalGeneration

    from ltlplan.nl.llm import LocalModel

    tok = tiny_lm.tokenizer()
    torch_mod.manual_seed(0)
    cfg = T5Config(
        vocab_size=len(tok),
        d_model=32,
        d_kv=8,
        d_ff=64,
        num_layers=1,
        num_heads=4,
        decoder_start_token_id=0,
        pad_token_id=0,
        eos_token_id=2,
    )
    lm = LocalModel(T5ForConditionalGeneration(cfg), tokenizer=tok)
    assert lm.is_seq2seq
    msgs = [{"role": "user", "content": "Regions: g1, home\nCommand: go home"}]
    outs = lm.generate(msgs, 4, max_new_tokens=20, temperature=1.0, seed=0, constraint_names=["g1", "home"])
    assert len(outs) == 4
    for o in outs:
        assert parse(o).propositions <= {"g1", "home"}, o
