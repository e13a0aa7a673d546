"""The typed API: the checked-in stubs of the compiled core match the extension, and the
package ships its typing marker and stubs."""

from __future__ import annotations

import difflib
import os
import subprocess
import sys
from pathlib import Path

import pytest

import ltlplan

ROOT = Path(__file__).resolve().parents[2]
CHECKED_IN = ROOT / "python" / "ltlplan" / "_core.pyi"
PACKAGE = Path(ltlplan.__file__).resolve().parent


def test_package_ships_py_typed_and_core_stubs() -> None:
    # In CI the package is the installed wheel, so this checks what the wheel contains.
    assert (PACKAGE / "py.typed").is_file(), f"{PACKAGE} has no py.typed"
    shipped = PACKAGE / "_core.pyi"
    assert shipped.is_file(), f"{PACKAGE} has no _core.pyi"
    assert shipped.read_text() == CHECKED_IN.read_text()


def test_core_stubs_match_the_extension(tmp_path: Path) -> None:
    pytest.importorskip("pybind11_stubgen")
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(PACKAGE.parent), os.environ.get("PYTHONPATH", "")])
    )
    proc = subprocess.run(
        [sys.executable, "-m", "pybind11_stubgen", "ltlplan._core", "--exit-code", "-o", str(tmp_path)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fresh = (tmp_path / "ltlplan" / "_core.pyi").read_text()
    old = CHECKED_IN.read_text()
    if fresh != old:
        diff = "".join(
            difflib.unified_diff(
                old.splitlines(keepends=True),
                fresh.splitlines(keepends=True),
                "python/ltlplan/_core.pyi (checked in)",
                "generated from the extension",
                n=1,
            )
        )
        pytest.fail(
            "python/ltlplan/_core.pyi is out of date with the compiled core; run "
            f"`bash scripts/gen_stubs.sh` and commit the result:\n{diff[:4000]}"
        )


def test_stubs_describe_the_public_core_types() -> None:
    text = CHECKED_IN.read_text()
    public = [n for n in dir(ltlplan._core) if not n.startswith("_")]
    assert public
    for name in public:
        assert name in text, f"{name} is missing from the stubs"
    for name in ("class Map", "class Decomposition", "class Dfa", "def decompose(", "def search_product("):
        assert name in text, name
