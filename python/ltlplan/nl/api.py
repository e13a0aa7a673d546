"""Hosted model front end (``translate(..., method="api")``).

Talks to any OpenAI-compatible chat-completions endpoint (what vLLM, Ollama, llama.cpp's
server and NVIDIA's API platform serve) with the standard library only: ``POST
{base_url}/chat/completions`` with ``{"model", "messages", "n", "temperature",
"max_tokens"}``.  The API key is read from an environment variable, never passed in
code.  Prompt, extraction, validation, retries and voting are those of
:mod:`ltlplan.nl.prompts`.

An endpoint cannot take a logits processor, so two ways keep its answers within the map:

* ``constrained=True`` sends a grammar of the answers (``LTL: `` + an LTLf formula over
  the map's names as the prompt shows them, :func:`~ltlplan.nl.constrained.gbnf_grammar`)
  in the request field ``grammar_field`` names: ``"grammar"`` (llama.cpp's server, the
  default), ``"guided_grammar"`` (vLLM up to 0.10) or ``"structured_outputs.grammar"``
  (a dotted path: a nested object, newer vLLM).  A server that answers the grammar with
  HTTP 400 or 422 is asked again without it, and the translation's notes say so;
* always, each answer is parsed and checked against the map's names, and a bad answer
  is sent back with the error (``retries`` times).

>>> translate("go to g1 then g2", ["g1", "g2"], method="api",           # doctest: +SKIP
...           base_url="http://localhost:8000/v1", model="meta-llama/Llama-3.1-8B-Instruct")
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from .prompts import run_model_pipeline

if TYPE_CHECKING:
    from .result import Translation

__all__ = ["ChatEndpoint", "EndpointError", "translate_api"]

DEFAULT_KEY_ENV = "LTLPLAN_API_KEY"


class EndpointError(ValueError):
    """The endpoint answered with an HTTP error (``.status``) or could not be reached
    (``.status`` is ``None``)."""

    def __init__(self, message: str, status: int | None = None) -> None:
        super().__init__(message)
        self.status = status


def _set_path(body: dict[str, Any], path: str, value: Any) -> None:
    """``body["a"]["b"] = value`` for the path ``"a.b"``."""
    keys = path.split(".")
    d = body
    for k in keys[:-1]:
        nxt = d.get(k)
        if not isinstance(nxt, dict):
            nxt = {}
            d[k] = nxt
        d = nxt
    d[keys[-1]] = value


class ChatEndpoint:
    """An OpenAI-compatible chat-completions endpoint.

    Parameters
    ----------
    base_url : str
        E.g. ``http://localhost:8000/v1`` (vLLM), ``http://localhost:11434/v1`` (Ollama),
        ``https://integrate.api.nvidia.com/v1``.  ``/chat/completions`` is appended.
    model : str
        Model name as the server knows it.
    api_key_env : str
        Environment variable holding the key (sent as ``Authorization: Bearer``); a
        missing variable sends no key (local servers need none).
    timeout_s : float
        Per-request timeout.
    """

    def __init__(
        self,
        base_url: str,
        model: str,
        api_key_env: str = DEFAULT_KEY_ENV,
        timeout_s: float = 60.0,
        extra_body: dict[str, Any] | None = None,
    ) -> None:
        if not base_url or not isinstance(base_url, str):
            raise ValueError("base_url: give the endpoint, e.g. http://localhost:8000/v1")
        if not base_url.startswith(("http://", "https://")):
            raise ValueError(f"base_url: must start with http:// or https://, got {base_url!r}")
        if not model:
            raise ValueError("model: give the model name the server serves")
        self.url = base_url.rstrip("/") + (
            "" if base_url.rstrip("/").endswith("/chat/completions") else "/chat/completions"
        )
        self.model = model
        self.api_key_env = api_key_env
        self.timeout_s = timeout_s
        self.extra_body = dict(extra_body or {})

    def _post(self, body: dict[str, Any]) -> dict[str, Any]:
        data = json.dumps(body).encode("utf-8")
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        key = os.environ.get(self.api_key_env) if self.api_key_env else None
        if key:
            headers["Authorization"] = f"Bearer {key}"
        req = urllib.request.Request(self.url, data=data, headers=headers, method="POST")
        try:
            with urllib.request.urlopen(req, timeout=self.timeout_s) as resp:
                payload = resp.read().decode("utf-8")
        except urllib.error.HTTPError as e:
            detail = e.read().decode("utf-8", "replace")[:300] if e.fp is not None else ""
            hint = f" (set {self.api_key_env})" if e.code in (401, 403) else ""
            raise EndpointError(
                f"endpoint {self.url} answered HTTP {e.code}{hint}: {detail}", e.code
            ) from None
        except urllib.error.URLError as e:
            raise EndpointError(f"cannot reach endpoint {self.url}: {e.reason}") from None
        except TimeoutError:
            raise EndpointError(f"endpoint {self.url} did not answer within {self.timeout_s} s") from None
        try:
            out = json.loads(payload)
        except json.JSONDecodeError:
            raise ValueError(f"endpoint {self.url} did not return JSON: {payload[:200]!r}") from None
        if not isinstance(out, dict):
            raise ValueError(f"endpoint {self.url} returned {type(out).__name__}, expected a JSON object")
        return out

    def complete(
        self,
        messages: Sequence[dict[str, str]],
        n: int = 1,
        *,
        temperature: float = 0.7,
        max_tokens: int = 64,
        seed: int | None = None,
        grammar: str | None = None,
        grammar_field: str = "grammar",
    ) -> list[str]:
        """``n`` answers; servers that return fewer choices than asked are called again.
        With ``grammar``, the request carries it in the field ``grammar_field`` (a dotted
        path for a nested object)."""
        answers: list[str] = []
        calls = 0
        while len(answers) < n and calls < n:
            body: dict[str, Any] = {
                "model": self.model,
                "messages": list(messages),
                "n": n - len(answers),
                "temperature": temperature if n > 1 else 0.0,
                "max_tokens": max_tokens,
                **self.extra_body,
            }
            if seed is not None:
                body["seed"] = seed + calls
            if grammar is not None:
                _set_path(body, grammar_field, grammar)
            out = self._post(body)
            calls += 1
            choices = out.get("choices")
            if not isinstance(choices, list) or not choices:
                err = out.get("error")
                raise ValueError(f"endpoint {self.url} returned no choices" + (f": {err}" if err else ""))
            for ch in choices:
                msg = ch.get("message") if isinstance(ch, dict) else None
                content = msg.get("content") if isinstance(msg, dict) else None
                if content is None and isinstance(ch, dict):
                    content = ch.get("text")
                answers.append(str(content or ""))
        return answers[:n]


def translate_api(
    text: str,
    regions: Any,
    *,
    base_url: str | None = None,
    model: str | None = None,
    api_key_env: str = DEFAULT_KEY_ENV,
    num_samples: int = 1,
    temperature: float = 0.7,
    max_tokens: int = 64,
    max_new_tokens: int | None = None,
    seed: int | None = 0,
    retries: int = 2,
    timeout_s: float = 60.0,
    examples: Sequence[tuple[str, str, list[str]]] | None = None,
    endpoint: ChatEndpoint | None = None,
    system: str | None = None,
    constrained: bool = False,
    grammar_field: str = "grammar",
) -> Translation:
    """Translate with a hosted model (see :func:`ltlplan.nl.translate`).

    ``base_url`` and ``model`` default to ``$LTLPLAN_API_BASE_URL`` and
    ``$LTLPLAN_API_MODEL``; the key is read from ``$LTLPLAN_API_KEY`` (or the variable
    named by ``api_key_env``).  ``constrained=True`` sends the grammar of well-formed
    answers over the map's names in the request field ``grammar_field`` (see the module
    docstring); answers are validated and retried either way.
    """
    if endpoint is None:
        base_url = base_url or os.environ.get("LTLPLAN_API_BASE_URL")
        model = model or os.environ.get("LTLPLAN_API_MODEL")
        if not base_url:
            raise ValueError("base_url: give the endpoint (or set LTLPLAN_API_BASE_URL) for method='api'")
        if not model:
            raise ValueError("model: give the served model name (or set LTLPLAN_API_MODEL) for method='api'")
        endpoint = ChatEndpoint(base_url, model, api_key_env=api_key_env, timeout_s=timeout_s)
    if (
        not isinstance(grammar_field, str)
        or not grammar_field
        or any(not k for k in grammar_field.split("."))
    ):
        raise ValueError(f"grammar_field: a request field name such as 'grammar', got {grammar_field!r}")
    limit = max_new_tokens if max_new_tokens is not None else max_tokens
    grammar: str | None = None
    if constrained:
        from .constrained import gbnf_grammar
        from .grounding import coerce_regions
        from .prompts import lift_names

        grammar = gbnf_grammar(lift_names([r.name for r in coerce_regions(regions)]))
    notes: list[str] = []

    def gen(messages: list[dict[str, str]], n: int) -> list[str]:
        nonlocal grammar
        try:
            return endpoint.complete(
                messages,
                n,
                temperature=temperature,
                max_tokens=limit,
                seed=seed,
                grammar=grammar,
                grammar_field=grammar_field,
            )
        except EndpointError as e:
            if grammar is None or e.status not in (400, 422):
                raise
            grammar = None  # the server does not take the grammar: validate and retry instead
            notes.append(
                f"the endpoint refused the grammar field '{grammar_field}' (HTTP {e.status}); "
                "its answers were validated against the map instead"
            )
            return endpoint.complete(messages, n, temperature=temperature, max_tokens=limit, seed=seed)

    tr = run_model_pipeline(
        text,
        regions,
        gen,
        method="api",
        num_samples=num_samples,
        retries=retries,
        examples=examples,
        system=system,
    )
    tr.notes.extend(notes)
    if grammar is not None:
        tr.notes.append(f"decoding constrained by the grammar sent as '{grammar_field}'")
    return tr
