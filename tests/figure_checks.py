"""Checks of a drawn matplotlib figure's layout, shared by the figure tests."""

from __future__ import annotations

from matplotlib.figure import Figure
from matplotlib.transforms import Bbox


def assert_panels_apart(fig: Figure) -> None:
    """Every panel (an axes with its twins: its title, tick labels, axis labels and legend)
    and the figure's title lie inside the figure, and no two of them overlap."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    panels: dict[tuple[float, ...], list[Bbox]] = {}
    for ax in fig.axes:  # a twin shares its parent's position
        panels.setdefault(tuple(ax.get_position().bounds), []).append(ax.get_tightbbox(renderer))
    boxes = [Bbox.union(b) for b in panels.values()]
    boxes += [text.get_window_extent(renderer) for text in fig.texts]  # the title
    page = fig.bbox.padded(0.5)  # half a pixel of rounding
    for box in boxes:
        assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0 and box.y1 <= page.y1, box
    for i, box in enumerate(boxes):
        for other in boxes[:i]:
            assert not box.overlaps(other), (box, other)
