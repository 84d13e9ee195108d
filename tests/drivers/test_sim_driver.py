"""The simulator driver held to the driver contract, on the ideal servo plant."""

from __future__ import annotations

import numpy as np
import pytest

from drivers.base import AxisLimits
from drivers.sim.driver import SimDriver
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.contract import DriverContract

AXES = (
    AxisLimits(
        "rot", "rad", -3.0, 3.0, max_velocity=3.0, max_acceleration=30.0, following_error_window=0.5
    ),
    AxisLimits(
        "lin", "m", -0.2, 0.5, max_velocity=0.5, max_acceleration=5.0, following_error_window=0.5
    ),
)


class TestSimDriverOnServoPlant(DriverContract):
    tracking_tolerance = 2e-3

    def make_driver(self, following_error_window: float = 0.5) -> SimDriver:
        axes = [
            AxisLimits(
                a.name,
                a.unit,
                a.lower,
                a.upper,
                a.max_velocity,
                a.max_acceleration,
                following_error_window,
            )
            for a in AXES
        ]
        return SimDriver(ServoPlant(2, 1e-3, initial=np.array([0.1, 0.05])), axes, cycle_time=0.004)


def test_interpolates_linearly_within_a_cycle() -> None:
    """The plant sees the cycle's setpoint approached in equal physics-step increments (CSP
    interpolation), each target being the point at the start of its step."""
    seen: list[np.ndarray] = []

    class Spy(ServoPlant):
        def set_joint_targets(self, position, velocity):
            seen.append(np.array(position))
            super().set_joint_targets(position, velocity)

    d = SimDriver(Spy(2, 1e-3), AXES, cycle_time=0.004)
    d.enable()
    d.write(np.array([0.004, 0.002]))
    d.sync()
    assert np.allclose(np.array(seen), np.outer([0.0, 0.25, 0.5, 0.75], [0.004, 0.002]), atol=1e-15)


def test_cycle_must_be_whole_physics_steps() -> None:
    with pytest.raises(ValueError, match="whole number of physics steps"):
        SimDriver(ServoPlant(2, 1e-3), AXES, cycle_time=0.0045)
