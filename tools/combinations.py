"""Write docs/combinations.md (the combination matrix, tests/matrix.py) and
docs/appendage_combinations.md (the appendage models', tests/appendage_matrix.py), flown now.

    MUJOCO_GL=disable python tools/combinations.py

``tests/test_matrix.py`` and ``tests/test_appendage_matrix.py`` fail when a page is stale.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import appendage_matrix as am  # noqa: E402
import matrix  # noqa: E402

from wbc_mujoco.io import atomic_write  # noqa: E402


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        pages = {
            "combinations.md": matrix.render(matrix.run_matrix(Path(tmp) / "kinds")),
            "appendage_combinations.md": am.render(am.run_appendage_matrix(Path(tmp) / "appendages")),
        }
    for name, text in pages.items():
        path = atomic_write(ROOT / "docs" / name, lambda p, text=text: p.write_text(text, encoding="utf-8"))
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
