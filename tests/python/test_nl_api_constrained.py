"""The hosted-endpoint front end with a grammar of well-formed answers, and the second
opinion through an endpoint: the grammar against the parser and the prefix automaton, the
request field it travels in, the fallback when a server refuses it, and a loopback server
that decodes with the tiny randomly initialised model (nothing is downloaded)."""

from __future__ import annotations

import random
import re

import lark
import pytest
from conftest import ChatServer

from ltlplan.ltl import parse
from ltlplan.nl import TranslationError, translate
from ltlplan.nl.constrained import LtlPrefixAutomaton, gbnf_grammar
from ltlplan.nl.opinion import second_opinion

NAMES = ["g1", "g12", "home", "tower", "t_2"]


def lark_of(gbnf: str) -> lark.Lark:
    """The GBNF grammar read by Lark (the notations agree once ``::=`` is ``:``)."""
    return lark.Lark(gbnf.replace("::=", ":"), start="root", parser="earley", lexer="dynamic")


def accepts(parser: lark.Lark, text: str) -> bool:
    try:
        parser.parse(text)
    except lark.exceptions.LarkError:
        return False
    return True


def random_formula(rng: random.Random, depth: int) -> str:
    if depth == 0 or rng.random() < 0.25:
        return rng.choice([*NAMES, "true", "false"])
    k = rng.random()
    if k < 0.35:
        return f"{rng.choice('FGXN!')} ({random_formula(rng, depth - 1)})"
    op = rng.choice(["&", "|", "->", "<->", "U", "R", "W", "M"])
    return f"({random_formula(rng, depth - 1)}) {op} ({random_formula(rng, depth - 1)})"


def test_printed_formulas_are_in_the_grammar() -> None:
    g = lark_of(gbnf_grammar(NAMES))
    rng = random.Random(3)
    for _ in range(300):
        printed = str(parse(random_formula(rng, 4)))
        assert accepts(g, "LTL: " + printed), printed


def _mutations(rng: random.Random, s: str) -> str:
    ops = [
        lambda t: t.replace(" ", "", 1),
        lambda t: t.replace(" ", "  ", 1),
        lambda t: t.replace("g1", "g7"),
        lambda t: t.replace("(", "", 1),
        lambda t: t + ")",
        lambda t: t.replace("&", "&&"),
        lambda t: t.replace("U", "UU"),
        lambda t: t.replace("F ", "F"),
        lambda t: t.replace("home", "hom"),
        lambda t: t[: rng.randrange(1, len(t) + 1)],
    ]
    for _ in range(rng.randint(1, 3)):
        s = rng.choice(ops)(s)
    return s


def test_every_answer_the_grammar_allows_parses_over_the_names() -> None:
    # the slow oracles: the LTL parser and the viable-prefix automaton
    g = lark_of(gbnf_grammar(NAMES))
    auto = LtlPrefixAutomaton(NAMES)
    rng = random.Random(11)
    accepted = rejected = 0
    for _ in range(600):
        s = _mutations(rng, str(parse(random_formula(rng, 3))))
        if accepts(g, "LTL: " + s):
            accepted += 1
            f = parse(s)
            assert f.propositions <= set(NAMES), s
            assert auto.complete(auto.feed(s)), s
        else:
            rejected += 1
    assert accepted > 50 and rejected > 50  # both sides were exercised
    for bad in ["F g7", "g1 &", "(g1", "F(g1 && home)", "kitchen", "g1 Uhome", ""]:
        assert not accepts(g, "LTL: " + bad), bad


def test_grammar_names_are_checked() -> None:
    with pytest.raises(ValueError, match="names"):
        gbnf_grammar([])
    with pytest.raises(ValueError, match="bare proposition"):
        gbnf_grammar(["Bad Name"])
    assert gbnf_grammar(["g1"], prefix="").startswith("root ::= formula")


Server = ChatServer


REGIONS = ["g1", "g2", "us"]


@pytest.mark.parametrize(
    ("field", "path"),
    [
        ("grammar", ["grammar"]),
        ("guided_grammar", ["guided_grammar"]),
        ("structured_outputs.grammar", ["structured_outputs", "grammar"]),
    ],
)
def test_the_grammar_travels_in_the_named_field(field, path) -> None:
    with Server(lambda body: (200, ["LTL: F g2"])) as srv:
        tr = translate(
            "go to g2",
            REGIONS,
            method="api",
            base_url=srv.url,
            model="m",
            constrained=True,
            grammar_field=field,
        )
    assert tr.ltl == "F g2"
    got = srv.requests[0]
    for k in path:
        got = got[k]
    assert got == gbnf_grammar(REGIONS)
    assert any("constrained by the grammar" in n for n in tr.notes)


def test_no_grammar_unless_asked_and_bad_field_names() -> None:
    with Server(lambda body: (200, ["LTL: F g2"])) as srv:
        translate("go to g2", REGIONS, method="api", base_url=srv.url, model="m")
        assert "grammar" not in srv.requests[0]
        with pytest.raises(ValueError, match="grammar_field"):
            translate("go to g2", REGIONS, method="api", base_url=srv.url, model="m", grammar_field="a..b")


def test_a_server_that_refuses_the_grammar_is_asked_again_without_it() -> None:
    def respond(body: dict) -> tuple[int, list[str]]:
        return (400, []) if "grammar" in body else (200, ["LTL: F kitchen", "LTL: G !us"])

    with Server(respond) as srv:
        tr = translate(
            "never go to us",
            REGIONS,
            method="api",
            base_url=srv.url,
            model="m",
            constrained=True,
            num_samples=2,
        )
    assert tr.ltl == "G !us"  # "F kitchen" names no region: dropped by validation
    assert len(srv.requests) == 2 and "grammar" in srv.requests[0] and "grammar" not in srv.requests[1]
    assert any("refused the grammar" in n for n in tr.notes)
    with Server(lambda body: (401, [])) as srv, pytest.raises(ValueError, match="HTTP 401"):
        translate("go to g2", REGIONS, method="api", base_url=srv.url, model="m", constrained=True)


class TinyModelServer(Server):
    """An endpoint serving the tiny random Llama: with a grammar in the request it decodes
    under the logits processor over the grammar's names (as a grammar-aware server does);
    without, it samples freely."""

    def __init__(self) -> None:
        torch = pytest.importorskip("torch")
        pytest.importorskip("transformers")
        import tiny_lm

        from ltlplan.nl.llm import LocalModel

        tok = tiny_lm.tokenizer()
        self.lm = LocalModel(tiny_lm.model(len(tok), seed=2), tokenizer=tok)
        self.torch = torch

        def respond(body: dict) -> tuple[int, list[str]]:
            grammar = body.get("grammar")
            names = None
            if grammar is not None:
                line = next(ln for ln in grammar.splitlines() if ln.startswith("name ::="))
                names = re.findall(r'"([^"]+)"', line)
            outs = self.lm.generate(
                body["messages"],
                body.get("n", 1),
                max_new_tokens=body["max_tokens"],
                temperature=body["temperature"],
                seed=body.get("seed", 0),
                constraint_names=names,
            )
            return 200, [("LTL: " + o) if names is not None else o for o in outs]

        super().__init__(respond)


def test_a_grammar_aware_endpoint_with_the_tiny_model() -> None:
    with TinyModelServer() as srv:
        kw = {"method": "api", "base_url": srv.url, "model": "tiny", "max_tokens": 12, "examples": []}
        tr = translate("Go to g1, then g2.", REGIONS, constrained=True, retries=0, **kw)
        assert parse(tr.ltl).propositions <= set(REGIONS)
        # the same random model without the grammar: no valid formula comes back
        with pytest.raises(TranslationError, match="no valid formula"):
            translate("Go to g1, then g2.", REGIONS, constrained=False, retries=1, **kw)


def test_second_opinion_through_an_endpoint() -> None:
    with Server(lambda body: (200, ["LTL: F(g1 & F g2)"])) as srv:
        op = second_opinion("Go to g1, then g2.", REGIONS, "m", method="api", base_url=srv.url)
    assert op.status == "agree" and op.confidence == "high" and op.method == "api"
    assert op.translation is op.parser and op.model.method == "api"
    with Server(lambda body: (200, ["LTL: F g2 & F g1"])) as srv:
        op = second_opinion("Go to g1, then g2.", REGIONS, "m", method="api", base_url=srv.url, retries=0)
    assert op.status == "disagree" and op.confidence == "conflict" and op.translation is None
    with Server(lambda body: (200, ["LTL: F(g1 | g2)"])) as srv:
        op = second_opinion("go to g1 or g2 maybe", REGIONS, "m", method="api", base_url=srv.url)
    assert op.status == "parser refused" and op.confidence == "model only" and op.translation is None
    with pytest.raises(ValueError, match="method"):
        second_opinion("go to g1", REGIONS, "m", method="rules")
