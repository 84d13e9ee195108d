"""The arm's six axes for the drivers: UR5e datasheet positions and speeds, and the bench's
acceleration and following-window choices (UR publishes neither)."""

from __future__ import annotations

from robots.arm.ur5e import UR5E, ArmSpec
from robots.axes import AxisLimits

# Not datasheet values: UR publishes no joint acceleration limit. 15 rad/s^2 is below the PolyScope
# default ceiling for joint moves and far above what the slosh-limited plans ask; the window is 0.02
# rad (1.15 deg).
ARM_MAX_ACCELERATION = 15.0  # rad/s^2
ARM_FOLLOWING_WINDOW = 0.02  # rad


def arm_axes(
    spec: ArmSpec = UR5E, following_error_window: float = ARM_FOLLOWING_WINDOW
) -> tuple[AxisLimits, ...]:
    return tuple(
        AxisLimits(
            j.name,
            "rad",
            j.lower,
            j.upper,
            j.max_velocity,
            ARM_MAX_ACCELERATION,
            following_error_window,
        )
        for j in spec.joints
    )
