"""The examples in README.md, docs/cli.md and docs/python_api.md run as written."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

import ltlplan
from ltlplan.cli import main

FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.DOTALL | re.MULTILINE)


def _blocks(doc: str, lang: str) -> list[str]:
    text = (ROOT / doc).read_text(encoding="utf-8")
    return [body for tag, body in FENCE.findall(text) if tag == lang]


def _commands(doc: str) -> list[str]:
    out = []
    for block in _blocks(doc, "bash"):
        for line in block.splitlines():
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if line.startswith(("bash scripts/", ".venv/bin/ltlplan-run", "ltlplan-run")):
                continue  # set-up scripts and the C++ executable are tested elsewhere
            out.append(line.replace(".venv/bin/ltlplan ", "ltlplan ").replace(".venv/bin/python ", "python "))
    return out


@pytest.fixture()
def workdir(tmp_path, monkeypatch) -> Path:
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _run_command(line: str, cwd: Path) -> int:
    if line.startswith("ltlplan "):
        argv = shlex.split(line)[1:]
        if argv[0] == "demo":
            argv += ["--trials", "1", "--no-figures"]  # the full demo is tested in test_cli_demo.py
        return main(argv)
    line = re.sub(r"^python ", shlex.quote(sys.executable) + " ", line)
    env_path = str(Path(ltlplan.__file__).resolve().parents[1])  # the ltlplan under test
    proc = subprocess.run(
        ["bash", "-c", line],
        cwd=cwd,
        env={"PATH": "/usr/bin:/bin", "PYTHONPATH": env_path, "MPLBACKEND": "Agg"},
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.returncode


def _expected_status(line: str) -> int:
    # the baseline cannot express the choice task: exit status 1, as the docs say
    return 1 if "--high-level none" in line and "g1 | g2" in line else 0


@pytest.mark.parametrize(("doc", "at_least"), [("README.md", 5), ("docs/cli.md", 5), ("docs/viewer.md", 2)])
def test_shell_examples_run(doc, at_least, workdir, capsys) -> None:
    commands = _commands(doc)
    assert len(commands) >= at_least
    for line in commands:
        rc = _run_command(line, workdir)
        err = capsys.readouterr().err
        assert rc == _expected_status(line), f"{doc}: {line}\n{err}"
    # the files the examples say they write
    if doc != "docs/viewer.md":
        assert (workdir / "out.png").stat().st_size > 10_000
    pages = [
        argv[k + 1]
        for argv in map(shlex.split, commands)
        for k, a in enumerate(argv[:-1])
        if a in ("--html", "-o", "--out") and argv[k + 1].endswith(".html")
    ]
    for name in pages:
        text = (workdir / name).read_text(encoding="utf-8")
        assert text.startswith("<!DOCTYPE html>") and "window.ltlplanViewer" in text, name
    if doc != "README.md":
        assert pages, "the viewer examples write pages"


def test_cli_doc_mentions_every_subcommand() -> None:
    text = (ROOT / "docs" / "cli.md").read_text()
    from ltlplan.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    for name in sub.choices:
        assert f"## {name}" in text, name


@pytest.mark.parametrize("doc", ["README.md", "docs/python_api.md", "docs/viewer.md"])
def test_python_examples_run(doc, workdir, capsys) -> None:
    blocks = _blocks(doc, "python")
    assert blocks
    namespace: dict = {"__name__": "__docs__"}
    for code in blocks:
        exec(compile(code, f"{doc} example", "exec"), namespace)
    capsys.readouterr()


def test_readme_gallery_images_exist() -> None:
    text = (ROOT / "README.md").read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert len(images) >= 8
    for rel in images:
        p = ROOT / rel
        assert p.exists(), rel
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    total = sum(p.stat().st_size for p in (ROOT / "docs" / "gallery").glob("*.png"))
    assert total < 600_000  # commit-sized


def test_cli_doc_lists_every_plan_option() -> None:
    text = (ROOT / "docs" / "cli.md").read_text()
    section = text[text.index("## plan") : text.index("## verify")]
    table = "\n".join(line for line in section.splitlines() if line.startswith("|"))
    from ltlplan.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    plan_parser = sub.choices["plan"]
    for action in plan_parser._actions:
        flags = [o for o in action.option_strings if o.startswith("--") and o != "--help"]
        if flags:
            assert any(re.search(re.escape(f) + r"[` ]", table) for f in flags), flags
