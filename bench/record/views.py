"""Blueprint pieces a reviewer reads at a glance: time-series panels whose y range leaves room
above the data for the legend (so it never covers the data), and 3D views with a metric grid for
scale.

The room is sized for the picture `bench view` takes of each view: the view alone (maximized) in
its 1600x1000 window, where the plot's data area is PLOT_PX high, a legend row LEGEND_ROW_PX
(measured on rerun 0.46's screenshots). In a smaller panel the legend needs more of the height
than that; `bench view` hides the legends in its picture of the whole window.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun.blueprint as rrb

PLOT_PX = 878  # px: data area of a maximized time-series view in a 1600x1000 window
LEGEND_ROW_PX = 23  # px per legend row; the legend's box adds LEGEND_PAD_PX
LEGEND_PAD_PX = 10
BELOW = 0.05  # of the data's span added below it
GAP = 0.03  # of the data's span between the data's top and the legend's box


def legend_room(rows: int) -> float:
    """Headroom above the data, as a share of its span, that keeps `rows` legend rows (top
    right) clear of it in the maximized view."""
    share = min(0.8, (LEGEND_ROW_PX * rows + LEGEND_PAD_PX) / PLOT_PX)  # of the plot's height
    return (1.0 + BELOW) * share / (1.0 - share) + GAP


def y_range(
    series: Sequence[np.ndarray], floor_span: float = 1e-9, legend_rows: int = 1
) -> tuple[float, float]:
    """(lo, hi) around every finite value of `series`: BELOW of the span under the data, the
    legend's room above it."""
    vals = (
        np.concatenate([np.asarray(s, dtype=float).ravel() for s in series])
        if series
        else np.zeros(1)
    )
    vals = vals[np.isfinite(vals)]
    lo, hi = (float(vals.min()), float(vals.max())) if vals.size else (0.0, 1.0)
    span = max(hi - lo, floor_span)
    return lo - BELOW * span, hi + legend_room(legend_rows) * span


def series_view(
    name: str,
    origin: str,
    series: Sequence[np.ndarray],
    floor_span: float = 1e-9,
    legend_rows: int | None = None,
) -> rrb.TimeSeriesView:
    """`legend_rows`: the series the panel shows (default: one per column of `series`)."""
    if legend_rows is None:
        legend_rows = sum(1 if np.ndim(s) < 2 else int(np.shape(s)[1]) for s in series)
    lo, hi = y_range(series, floor_span, legend_rows)
    return rrb.TimeSeriesView(
        name=name,
        origin=origin,
        axis_y=rrb.ScalarAxis(range=(lo, hi), zoom_lock=False),
        plot_legend=rrb.PlotLegend(corner="RightTop", visible=True),
    )


def scene_view(eye: rrb.EyeControls3D | None, spacing: float = 0.1) -> rrb.Spatial3DView:
    """The 3D scene with a line grid every `spacing` m in the world's xy plane, for scale."""
    return rrb.Spatial3DView(
        name="3D scene",
        origin="/",
        eye_controls=eye,
        line_grid=rrb.LineGrid3D(visible=True, spacing=spacing),
    )
