"""Sinks: what a run's trajectory becomes — the JSON summary and its text table, the
provenance, the Rerun recording and the PNG figures. A sink draws a plant through its
kind's hooks (``PlantKind.figure``, ``recorder``, ``tip_positions``, ``compare_trace``):
the kind-specific drawings live in the kind's folder (``plants/<kind>/drawing.py``)."""

from __future__ import annotations

__all__: list[str] = []
