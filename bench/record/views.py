"""Blueprint pieces a reviewer reads at a glance: time-series panels whose y range leaves the top
third free for the legend (so it never covers the data), and 3D views with a metric grid for
scale."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import rerun.blueprint as rrb

LEGEND_ROOM = (
    1.3  # of the data's span added above it: the legend (up to 5 short rows) sits there, top right
)


def y_range(series: Sequence[np.ndarray], floor_span: float = 1e-9) -> tuple[float, float]:
    """(lo, hi) around every finite value of `series`, with LEGEND_ROOM of headroom above and 5 %
    below."""
    vals = (
        np.concatenate([np.asarray(s, dtype=float).ravel() for s in series])
        if series
        else np.zeros(1)
    )
    vals = vals[np.isfinite(vals)]
    lo, hi = (float(vals.min()), float(vals.max())) if vals.size else (0.0, 1.0)
    span = max(hi - lo, floor_span)
    return lo - 0.05 * span, hi + LEGEND_ROOM * span


def series_view(
    name: str, origin: str, series: Sequence[np.ndarray], floor_span: float = 1e-9
) -> rrb.TimeSeriesView:
    lo, hi = y_range(series, floor_span)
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
