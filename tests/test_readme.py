"""The README is the landing page: short, its links resolve, and its Python example runs.

The docs site is checked by ``make docs`` (``mkdocs build --strict``: broken links fail);
the README is outside the site, so its links are checked here.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest
from conftest import ROOT

README = ROOT / "README.md"
LINK = re.compile(r"\]\(([^)\s]+)\)")


def _blocks(text: str, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", text, flags=re.S | re.M)


def test_the_readme_is_a_landing_page_of_at_most_300_lines() -> None:
    assert len(README.read_text().splitlines()) <= 300


def test_every_relative_link_of_the_readme_resolves() -> None:
    targets = [t for t in LINK.findall(README.read_text()) if "://" not in t]
    assert targets, "the README links into docs/"
    missing = [t for t in targets if not (ROOT / t.split("#", 1)[0]).exists()]
    assert not missing, f"README links to missing files: {missing}"


def test_the_readme_keeps_the_two_commands_and_the_convergence_rule() -> None:
    text = README.read_text()
    assert re.search(r"^make run\b", text, flags=re.M) and re.search(r"^make test\b", text, flags=re.M)
    assert "0.5 %" in text and "docs/numerics.md" in text


@pytest.mark.slow
def test_the_readme_python_example_runs(tmp_path) -> None:
    (example,) = _blocks(README.read_text(), "python")
    script = tmp_path / "example.py"
    script.write_text(example)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, str(script)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    verdict, settling, peak = done.stdout.splitlines()[0].rsplit(maxsplit=2)
    # the Fig. 9 satellite with a softer x gain still settles (the paper's "< 5 s"), on a bounded force
    assert verdict in {"asymptotically stable", "marginal"}
    assert 0.0 < float(settling) < 5.0 and float(peak) > 0.0


def test_the_getting_started_page_shows_the_same_example() -> None:
    page = (ROOT / "docs" / "getting_started.md").read_text()
    assert _blocks(page, "python") == _blocks(README.read_text(), "python")


def test_the_readme_spacecraft_file_is_a_scenario_with_both_panels(tmp_path) -> None:
    from wbc_mujoco.config.scenario import load_scenario

    (toml,) = _blocks(README.read_text(), "toml")
    path = tmp_path / "sat120.toml"
    path.write_text(toml)
    scenario = load_scenario(path)
    assert sorted(a.side for a in scenario.plant.appendages) == ["left", "right"]
    assert scenario.plant.bus.mass_kg == 120.0
