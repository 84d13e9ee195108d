"""The stage's one axis for the drivers: the carriage's stroke, speed, acceleration and following
window."""

from __future__ import annotations

from robots.axes import AxisLimits
from robots.stage.geometry import STAGE, StageSpec


def stage_axes(spec: StageSpec = STAGE) -> tuple[AxisLimits, ...]:
    return (
        AxisLimits(
            spec.joint,
            "m",
            spec.lower,
            spec.upper,
            spec.max_velocity,
            spec.max_acceleration,
            spec.following_error_window,
        ),
    )
