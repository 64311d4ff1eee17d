"""A planar ``[[spacecraft.appendages]]`` table given by its physical data, made a lattice.

A table with any of ``lattice_fit.PHYSICAL_KEYS`` is a panel by physical data: its springs
are fitted (``lattice_fit.fit_lattice``) and it becomes the ``AppendageParams`` of that
lattice; the fit is kept (``fit_of``) so that ``wbc-mujoco modes`` can print it and write it
to its JSON. Spring fields beside physical data are refused by name: nothing a user typed is
silently replaced.
"""

from __future__ import annotations

from typing import Any, Final

from wbc_mujoco.config.schema import construct, fields, unknown_keys
from wbc_mujoco.errors import ParameterError, Problems
from wbc_mujoco.plants.appendages.lattice_fit import PHYSICAL_KEYS, SPRING_KEYS, LatticeFit, PanelData, fit_lattice
from wbc_mujoco.plants.planar.params import AppendageParams, BusParams

__all__ = ["fit_of", "is_physical", "physical_appendage"]

_FITS: Final[dict[AppendageParams, LatticeFit]] = {}


def is_physical(raw: dict[str, Any]) -> bool:
    """Whether a panel table gives physical data rather than springs."""
    return any(key in raw for key in PHYSICAL_KEYS)


def physical_appendage(raw: dict[str, Any], where: str, bus: BusParams | None) -> AppendageParams:
    """The fitted lattice of a panel table given by physical data (problems under ``where``)."""
    problems = Problems()
    allowed = ["side", "segments", *PHYSICAL_KEYS]
    for err in unknown_keys(raw, allowed, where):
        problems.add(err)
    for key in SPRING_KEYS:
        if key in raw:
            problems.add(
                ParameterError(
                    f"{where}.{key}", raw[key], "cannot be given with the panel's physical data (it is fitted)"
                )
            )
    problems.raise_if_any()
    data = construct(PanelData, {k: v for k, v in raw.items() if k != "side"}, where, fields(PanelData))
    if bus is None:
        bus = BusParams()
    try:
        fit = fit_lattice(data, bus.bar_height_m)
    except ParameterError as err:
        raise err.within(where) from None
    app = construct(AppendageParams, {"side": raw.get("side"), **fit.springs()}, where, fields(AppendageParams))
    _FITS[app] = fit
    return app


def fit_of(app: AppendageParams) -> LatticeFit | None:
    """The fit a panel came from, or None (springs typed, or varied since)."""
    return _FITS.get(app)
