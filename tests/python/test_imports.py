"""Every module of the package imports on its own, in a fresh interpreter.

An import that only works after some other module has been imported (a cycle broken by
import order, a missing import hidden by a re-export) fails here. The import layers
themselves are checked by import-linter (.importlinter, run by scripts/test.sh).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import ltlplan

PACKAGE = Path(ltlplan.__file__).resolve().parent


def _modules() -> list[str]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts.pop()
        out.append(".".join(parts))
    return out


MODULES = _modules()


def test_the_package_has_its_modules() -> None:
    for name in (
        "ltlplan",
        "ltlplan.plan",
        "ltlplan.ltl.dfa",
        "ltlplan.ltl.construct",
        "ltlplan.control.tracking",
    ):
        assert name in MODULES


@pytest.mark.parametrize("module", MODULES)
def test_module_imports_alone_in_a_fresh_interpreter(module: str) -> None:
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(PACKAGE.parent), os.environ.get("PYTHONPATH", "")])
    )
    code = f"import importlib, sys; m = importlib.import_module({module!r}); assert m.__name__ == {module!r}"
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"import {module} failed on its own:\n{proc.stderr[-3000:]}"
