"""Labels that do not collide: each goes to the first of eight offsets around its point
whose box overlaps no label already placed and no drawn point of the lines to avoid (or,
if none is free, to the offset that collides least).

Greedy and in display coordinates (pixels), after the figure's layout is fixed: good
enough for a dozen fix names on a procedure chart, which is what it is for.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

OFFSETS_PT = ((4, 4), (4, -11), (-4, 4), (-4, -11), (0, 9), (0, -15), (10, -3), (-10, -3))
"""Candidate offsets (points) of a label's anchor from its point, in order of preference:
above right, below right, above left, below left, above, below, right, left."""


@dataclass
class Label:
    text: str
    x: float
    y: float
    style: dict[str, Any] = field(default_factory=dict)


def place_labels(ax: Any, labels: Sequence[Label], avoid: Sequence[Any] = ()) -> list[Any]:
    """Annotate ``labels`` on ``ax``, each at the first offset that collides with nothing.

        ``avoid``: (N, 2) arrays of data points (tracks, legs) the labels should not cover.
        Returns the annotations. When every offset collides, the one that collides least (other
    labels first, then the lines) is used.
    """
    fig = ax.figure
    if not hasattr(fig.canvas, "get_renderer"):  # a bare Figure(): give it an Agg canvas
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    fig.draw_without_rendering()  # fix the layout, so display coordinates are final
    renderer = fig.canvas.get_renderer()
    to_display = ax.transData.transform
    obstacles = [_dense(to_display(np.asarray(a, float).reshape(-1, 2))) for a in avoid if len(a)]
    points = np.vstack(obstacles) if obstacles else np.empty((0, 2))
    taken: list[Any] = []
    out = []
    for label in labels:
        best: tuple[float, Any] | None = None
        for dx, dy in OFFSETS_PT:
            ha = "right" if dx < 0 else ("center" if dx == 0 else "left")
            note = ax.annotate(
                label.text, (label.x, label.y), xytext=(dx, dy), textcoords="offset points",
                ha=ha, **label.style,
            )  # fmt: skip
            cost = _cost(note.get_window_extent(renderer).expanded(1.05, 1.1), taken, points)
            if best is None or cost < best[0]:
                if best is not None:
                    best[1].remove()
                best = (cost, note)
            else:
                note.remove()
            if cost == 0:
                break
        assert best is not None
        taken.append(best[1].get_window_extent(renderer))
        out.append(best[1])
    return out


def _dense(line: np.ndarray, step_px: float = 3.0) -> np.ndarray:
    """The polyline ``line`` (display coordinates) sampled every ``step_px`` pixels."""
    if len(line) < 2:
        return line
    parts = [line[:1]]
    for a, b in itertools.pairwise(line):
        n = max(1, int(np.hypot(*(b - a)) / step_px))
        parts.append(a + (b - a) * (np.arange(1, n + 1)[:, None] / n))
    return np.vstack(parts)


def _cost(box: Any, taken: list[Any], points: np.ndarray) -> float:
    """How badly a label's box collides: a label overlapped costs more than a line covered."""
    labels = sum(box.overlaps(other) for other in taken)
    if points.size == 0:
        return float(1000 * labels)
    inside = (
        (points[:, 0] >= box.x0) & (points[:, 0] <= box.x1)
        & (points[:, 1] >= box.y0) & (points[:, 1] <= box.y1)
    )  # fmt: skip
    return float(1000 * labels + inside.sum())


def place_labels_3d(
    ax: Any,
    labels: Sequence[tuple[str, float, float, float]],
    avoid: Sequence[Any] = (),
    **style: Any,
) -> list[Any]:
    """:func:`place_labels` on a 3D Axes: each (text, x, y, z) and each (N, 3) array of
    ``avoid`` is projected with the Axes' view (set the view and limits first)."""
    from mpl_toolkits.mplot3d import proj3d

    fig = ax.figure
    if not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    fig.draw_without_rendering()  # the projection is final once the layout is

    def flat(x: Any, y: Any, z: Any) -> np.ndarray:
        px, py, _ = proj3d.proj_transform(
            np.asarray(x, float), np.asarray(y, float), np.asarray(z, float), ax.get_proj()
        )
        return np.column_stack([px, py])

    points = [flat(*np.asarray(a, float).reshape(-1, 3).T) for a in avoid if len(a)]
    flat_labels = []
    for text, x, y, z in labels:
        ((px, py),) = flat([x], [y], [z])
        flat_labels.append(Label(text, float(px), float(py), dict(style)))
    return place_labels(ax, flat_labels, points)
