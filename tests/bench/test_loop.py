"""The bench loop streams one setpoint per cycle and, on a drive fault, quick-stops and ends
early."""

from __future__ import annotations

import numpy as np

from bench.run.loop import run_setpoints
from drivers.base import AxisLimits
from drivers.sim.driver import SimDriver
from drivers.sim.servo_plant import ServoPlant


def _driver(window: float) -> SimDriver:
    ax = [AxisLimits("a", "rad", -2.0, 2.0, 5.0, 50.0, window)]
    return SimDriver(ServoPlant(1, 1e-3), ax, cycle_time=0.004)


def test_streams_every_cycle_and_records_feedback() -> None:
    q = np.linspace(0, 0.4, 251)[1:, None]
    log = run_setpoints(_driver(0.5), q)
    assert len(log.t) == 250 and np.allclose(np.diff(log.t), 0.004)
    assert np.allclose(log.demand, q) and not log.faults
    assert abs(log.position[-1, 0] - 0.4) < 2e-3


def test_a_fault_quick_stops_and_ends_the_run() -> None:
    q = np.linspace(0, 1.0, 251)[1:, None]  # 1 rad/s: the servo lags more than 1e-4 rad
    log = run_setpoints(_driver(1e-4), q)
    assert log.faults and "axis a: following error" in log.faults[0]
    assert len(log.t) < 250
