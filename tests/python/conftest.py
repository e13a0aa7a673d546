from __future__ import annotations

import json
import os
import shutil
import sys
import threading
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

SEQUENTIAL_LTL = "F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)"
CHOICE_LTL = "F((g1 | g2) & F(g3 & F g4))"

# The paper's tasks as hand-written DFA tables (the "ltlplan.dfa" format).
SEQUENTIAL_DFA = {
    "format": "ltlplan.dfa",
    "version": 1,
    "propositions": ["g1", "g2", "g3", "g4", "us"],
    "letters": [[], ["g1"], ["g2"], ["g3"], ["g4"], ["us"]],
    "num_states": 6,
    "initial": 0,
    "accepting": [4],
    "trap": 5,
    "transitions": [
        [0, 1, 0, 0, 0, 0],
        [1, 1, 2, 1, 1, 5],
        [2, 2, 2, 3, 2, 5],
        [3, 3, 3, 3, 4, 5],
        [4, 4, 4, 4, 4, 5],
        [5, 5, 5, 5, 5, 5],
    ],
}
CHOICE_DFA = {
    "format": "ltlplan.dfa",
    "version": 1,
    "propositions": ["g1", "g2", "g3", "g4"],
    "letters": [[], ["g1"], ["g2"], ["g3"], ["g4"]],
    "num_states": 4,
    "initial": 0,
    "accepting": [3],
    "trap": None,
    "transitions": [[0, 1, 1, 0, 0], [1, 1, 1, 2, 1], [2, 2, 2, 2, 3], [3, 3, 3, 3, 3]],
}


def load_script(path: Path) -> Any:
    """A script of the project (a benchmark or data generator, not a package module) loaded
    as a module named after its file."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def rect_map(
    name: str,
    obstacles: Any = (),
    regions: Any = (),
    radius: float = 0.0,
    start: Any = (0.5, 0.5),
    size: float = 5.0,
) -> Any:
    """A size x size map whose obstacles and regions are given as (name, (x0, y0, x1, y1))."""
    import ltlplan

    return ltlplan.Map.from_dict(
        {
            "schema_version": 1,
            "name": name,
            "workspace": {"rect": [0.0, 0.0, size, size]},
            "start": list(start),
            "robot_radius": radius,
            "regions": [{"name": n, "rect": list(r)} for n, r in regions],
            "obstacles": [{"name": n, "rect": list(r)} for n, r in obstacles],
        }
    )


@pytest.fixture(scope="session")
def paper_map_path() -> Path:
    return EXAMPLES / "paper.json"


@pytest.fixture(scope="session")
def paper_map(paper_map_path):
    import ltlplan

    return ltlplan.Map.from_json(paper_map_path)


def _find_executable(name: str) -> str | None:
    env = os.environ.get("LTLPLAN_RUN")
    if env and name == "ltlplan-run":
        return env
    here = Path(sys.executable).parent / name
    if here.exists():
        return str(here)
    found = shutil.which(name)
    if found:
        return found
    dev = ROOT / "build" / "dev" / name
    return str(dev) if dev.exists() else None


@pytest.fixture(scope="session")
def ltlplan_run() -> str:
    exe = _find_executable("ltlplan-run")
    if exe is None:
        pytest.fail("the ltlplan-run executable is not built/installed (pip install . installs it)")
    return exe


class ChatServer:
    """A loopback OpenAI-compatible endpoint for the hosted-endpoint tests. Each POST to
    ``/v1/chat/completions`` is answered by ``respond(body)`` -> ``(status, texts)`` (one choice
    per text; an error object for a status other than 200); other paths get 404. Records the
    request bodies (``requests``) and headers (``headers``); ``url`` is the base URL to pass as
    ``base_url``. A context manager: the server runs inside the ``with`` block."""

    def __init__(self, respond: Callable[[dict[str, Any]], tuple[int, list[str]]]) -> None:
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.requests.append(body)
                outer.headers.append(dict(self.headers))
                if self.path != "/v1/chat/completions":
                    self.send_response(404)
                    self.end_headers()
                    return
                status, texts = respond(body)
                payload = (
                    {
                        "choices": [
                            {"index": i, "message": {"role": "assistant", "content": t}}
                            for i, t in enumerate(texts)
                        ]
                    }
                    if status == 200
                    else {"error": f"status {status}"}
                )
                data = json.dumps(payload).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, *args: object) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self) -> ChatServer:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
