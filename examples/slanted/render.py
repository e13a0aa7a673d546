"""Plan the slanted floor's example task, drive and verify it, and draw the figure (headless).

    python examples/slanted/render.py [OUT.png]

Default output: examples/slanted/slanted.png next to this script.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from _render import render_task  # noqa: E402  (examples/_render.py, shared by the examples)


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else HERE / "slanted.png"
    return render_task(HERE / "slanted.json", "tour", out)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
