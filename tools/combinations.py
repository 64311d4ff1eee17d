"""Write docs/combinations.md: the combination matrix (tests/matrix.py), flown now.

    MUJOCO_GL=disable python tools/combinations.py

``tests/test_matrix.py`` fails when the page is stale.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import matrix  # noqa: E402

from wbc_mujoco.io import atomic_write  # noqa: E402


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        text = matrix.render(matrix.run_matrix(Path(tmp)))
    path = atomic_write(ROOT / "docs" / "combinations.md", lambda p: p.write_text(text, encoding="utf-8"))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
