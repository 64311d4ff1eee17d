"""The baseline controllers never import MuJoCo, directly or through what they import.

Checked in a fresh interpreter where ``mujoco`` (and ``dm_control``) cannot be imported at
all: any import of them, however indirect, raises there. This test process itself has
MuJoCo loaded already (conftest), so sys.modules here would prove nothing.
"""

from __future__ import annotations

import subprocess
import sys

BASELINES = tuple(f"wbc_mujoco.controllers.{m}" for m in ("rigid_pd", "filters", "shaping", "lqr", "time_optimal"))

PROBE = """
import importlib, sys
for blocked in ("mujoco", "dm_control"):
    sys.modules[blocked] = None  # makes any import of it raise, however indirect
for name in {modules!r}:
    importlib.import_module(name)
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("mujoco", "dm_control") and sys.modules[m] is not None)
assert not loaded, loaded
print("ok")
"""


def probe(modules: tuple[str, ...]) -> subprocess.CompletedProcess[str]:
    code = PROBE.format(modules=modules)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)


def test_baselines_import_without_mujoco() -> None:
    result = probe(BASELINES)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


def test_the_probe_would_catch_an_import() -> None:
    """The same probe on a module that does import MuJoCo fails: the block is effective."""
    result = probe(("wbc_mujoco.analysis.stability",))
    assert result.returncode != 0 and "import of mujoco halted" in result.stderr
