"""The 4-UPU's four actuators for the drivers: three electric cylinders (legs 1-3, m) and the
leg-4 base motor (rad), with the leg strokes of `robots.upu.geometry.STROKE` as position limits."""

from __future__ import annotations

from robots.axes import AxisLimits
from robots.upu.geometry import ACTUATORS, STROKE

# Bench choices, not datasheets (the paper names no actuators): a heavy-load electric cylinder
# (roller screw) moves at up to ~0.5 m/s with ~0.5 g; the leg-4 base motor at 1 rad/s and 10
# rad/s^2. The pouring task's min-time plan, which has them as limits, asks 0.35 m/s, 3.7 m/s^2 and
# 0.66 rad/s, 7.1 rad/s^2 (~70 %); the unit profile at 0.5 m/s^2 path acceleration asked 0.19 m/s,
# 0.48 m/s^2 and 0.28 rad/s, 0.60 rad/s^2.
PRISMATIC_MAX_VELOCITY = 0.5  # m/s
PRISMATIC_MAX_ACCELERATION = 5.0  # m/s^2
REVOLUTE_MAX_VELOCITY = 1.0  # rad/s
REVOLUTE_MAX_ACCELERATION = 10.0  # rad/s^2
# Following-error windows (CiA 402 0x6065): 0.5 mm and 0.005 rad (0.29 deg); the run's errors stay
# well below.
PRISMATIC_FOLLOWING_WINDOW = 0.5e-3  # m
REVOLUTE_FOLLOWING_WINDOW = 0.005  # rad


def upu_axes() -> tuple[AxisLimits, ...]:
    """The four actuators with their strokes (STROKE) and the bench's rate limits above."""
    out = []
    for name in ACTUATORS:
        lo, hi = STROKE[name]
        if name.endswith("_p"):
            out.append(
                AxisLimits(
                    name,
                    "m",
                    lo,
                    hi,
                    PRISMATIC_MAX_VELOCITY,
                    PRISMATIC_MAX_ACCELERATION,
                    PRISMATIC_FOLLOWING_WINDOW,
                )
            )
        else:
            out.append(
                AxisLimits(
                    name,
                    "rad",
                    lo,
                    hi,
                    REVOLUTE_MAX_VELOCITY,
                    REVOLUTE_MAX_ACCELERATION,
                    REVOLUTE_FOLLOWING_WINDOW,
                )
            )
    return tuple(out)
