"""What the appendage models derived from what was typed, for ``wbc-mujoco modes`` (and its
JSON): one record per panel given by its physical data."""

from __future__ import annotations

from typing import Any

from wbc_mujoco.plants.appendages.planar_panels import fit_of
from wbc_mujoco.plants.planar.params import SpacecraftParams

__all__ = ["appendage_fits"]


def appendage_fits(params: Any) -> list[dict[str, Any]]:
    """[{panel, text, given, fitted, segments_fitted}] for each fitted panel of params."""
    if not isinstance(params, SpacecraftParams):
        return []
    out = []
    for app in params.appendages:
        fit = fit_of(app)
        if fit is not None:
            out.append({"panel": app.side, "text": fit.text(), **fit.as_dict()})
    return out
