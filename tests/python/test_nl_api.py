"""The hosted-endpoint front end against a small OpenAI-compatible server on loopback."""

from __future__ import annotations

import pytest
from conftest import ChatServer

from ltlplan.nl import TranslationError, translate
from ltlplan.nl.api import ChatEndpoint
from ltlplan.nl.logic import equivalent, parse
from ltlplan.nl.prompts import build_messages, extract_formula, validate_formula, vote


def _Server(replies: list[list[str]], status: int = 200) -> ChatServer:
    """A loopback endpoint answering with the scripted replies in turn (each cut to the
    request's ``n``; ``F nothing`` when they run out), or with ``status`` when not 200."""
    pending = list(replies)

    def respond(body: dict) -> tuple[int, list[str]]:
        if status != 200:
            return status, []
        texts = pending.pop(0) if pending else ["LTL: F nothing"]
        return 200, texts[: body.get("n", 1)]

    return ChatServer(respond)


REGIONS = ["g1", "g2", "g3", "us"]


def test_single_answer_and_key_from_env(monkeypatch) -> None:
    monkeypatch.setenv("TEST_NL_KEY", "sekret")
    with _Server([["Sure! LTL: F(g1 & F g2) & G !us"]]) as srv:
        tr = translate(
            "go to g1 then g2, never us",
            REGIONS,
            method="api",
            base_url=srv.url,
            model="tiny",
            api_key_env="TEST_NL_KEY",
        )
    assert tr.method == "api" and tr.ltl == "F(g1 & F g2) & G !us"
    req = srv.requests[0]
    assert req["model"] == "tiny" and req["messages"][0]["role"] == "system"
    assert "g1, g2, g3, us" in req["messages"][-1]["content"]
    assert srv.headers[0]["Authorization"] == "Bearer sekret"


def test_voting_by_equivalence() -> None:
    answers = ["LTL: F g1 & G !us", "LTL: G !us & F g1", "LTL: F g2", "garbage", "LTL: F(g1) && G(!us)"]
    with _Server([answers]) as srv:
        tr = translate(
            "reach g1 avoiding us", REGIONS, method="api", base_url=srv.url, model="m", num_samples=5
        )
    assert equivalent(tr.formula, parse("F g1 & G !us"))
    assert len(tr.candidates) == 4  # "garbage" is not a formula
    assert srv.requests[0]["n"] == 5 and srv.requests[0]["temperature"] > 0


def test_retry_after_invalid_answer() -> None:
    with _Server([["LTL: F kitchen"], ["LTL: F g3"]]) as srv:
        tr = translate("go to g3", REGIONS, method="api", base_url=srv.url, model="m", retries=1)
    assert tr.ltl == "F g3"
    assert len(srv.requests) == 2
    assert "not valid" in srv.requests[1]["messages"][-1]["content"]
    assert "kitchen" in srv.requests[1]["messages"][-1]["content"]


def test_no_valid_answer_raises() -> None:
    with (
        _Server([["LTL: F (("], ["I do not know"]]) as srv,
        pytest.raises(TranslationError, match="no valid"),
    ):
        translate("go to g3", REGIONS, method="api", base_url=srv.url, model="m", retries=1)


def test_http_errors_are_value_errors() -> None:
    with _Server([], status=401) as srv, pytest.raises(ValueError, match="HTTP 401"):
        translate("go to g3", REGIONS, method="api", base_url=srv.url, model="m", retries=0)
    with pytest.raises(ValueError, match="base_url"):
        ChatEndpoint("localhost:8000", "m")
    with pytest.raises(ValueError, match="base_url"):
        translate("go to g3", REGIONS, method="api", model="m")


def test_extract_and_validate() -> None:
    assert extract_formula("LTL: F(g1 & F g2).") == "F(g1 & F g2)"
    assert extract_formula("Here you go:\n```\nG !us\n```") == "G !us"
    assert extract_formula("The answer is `F g1`") == "F g1"
    assert extract_formula("**LTL:** F g2") == "F g2"
    assert extract_formula("") is None
    assert str(validate_formula("F g1", REGIONS)) == "F g1"
    with pytest.raises(ValueError, match="kitchen"):
        validate_formula("F kitchen", REGIONS)
    msgs = build_messages("go to g1", REGIONS)
    assert msgs[0]["role"] == "system" and msgs[-1]["role"] == "user" and len(msgs) == 12
    assert build_messages("go to g1", REGIONS, examples=[])[1]["content"].endswith("go to g1")


def test_vote_ties_go_to_the_first_class() -> None:
    fs = [parse("F g1"), parse("F g2"), parse("F g2 | F g2"), parse("F g1")]
    best, classes = vote(fs)
    assert len(classes) == 2
    assert str(best) == "F g1"
