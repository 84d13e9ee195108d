"""The whole-stream check names the axis, the time and the limit of the first violation."""

from __future__ import annotations

import numpy as np
import pytest

from drivers.base import AxisLimits
from drivers.trajectory_check import TrajectoryLimitError, check_setpoint_stream

AX = (
    AxisLimits(
        "j1", "rad", -1.0, 1.0, max_velocity=2.0, max_acceleration=10.0, following_error_window=0.1
    ),
    AxisLimits(
        "j2", "m", 0.0, 0.5, max_velocity=0.5, max_acceleration=4.0, following_error_window=0.01
    ),
)
T = np.arange(0, 1.0 + 1e-12, 0.004)


def _smooth(amplitude: float, offset: float) -> np.ndarray:
    return offset + amplitude * (1 - np.cos(2 * np.pi * T)) / 2


def test_a_stream_within_limits_passes_and_reports_its_peaks() -> None:
    q = np.column_stack([_smooth(0.2, 0.0), _smooth(0.05, 0.1)])
    peaks = check_setpoint_stream(T, q, AX)
    assert peaks["peak_velocity"][0] == pytest.approx(0.2 * np.pi, rel=1e-3)  # A/2 * 2 pi
    assert peaks["peak_acceleration"][0] == pytest.approx(0.2 * 2 * np.pi**2, rel=1e-3)


@pytest.mark.parametrize(
    ("q2", "limit", "t_first"),
    [
        # 0.46 + 0.05 (1 - cos 2 pi t)/2 > 0.5 first for cos(2 pi t) < -0.6
        (_smooth(0.05, 0.46), "upper position limit 0.5 m", np.arccos(-0.6) / (2 * np.pi)),
        # v = 0.2 pi sin(2 pi t) / 2 * 2 > 0.5 m/s first for sin(2 pi t) > 0.5 / (0.2 pi)
        (_smooth(0.2, 0.1), "velocity limit 0.5 m/s", np.arcsin(0.5 / (0.2 * np.pi)) / (2 * np.pi)),
    ],
)
def test_violations_name_axis_time_and_limit(q2: np.ndarray, limit: str, t_first: float) -> None:
    q = np.column_stack([_smooth(0.2, 0.0), q2])
    with pytest.raises(TrajectoryLimitError) as exc:
        check_setpoint_stream(T, q, AX)
    msg = str(exc.value)
    assert msg.startswith("axis j2: ") and msg.endswith(f"exceeds the {limit}")
    t_reported = float(msg.split(" at t = ")[1].split(" s ")[0])
    # the first sample past the analytic crossing (a difference quotient is reported at its pair's
    # end)
    assert t_first <= t_reported + 1e-9 and t_reported - t_first <= 2 * 0.004


def test_acceleration_violation() -> None:
    q = np.column_stack([_smooth(0.6, -0.3), _smooth(0.01, 0.1)])  # a = 0.6 * 2 pi^2 = 11.8 > 10
    with pytest.raises(
        TrajectoryLimitError, match="axis j1: .* exceeds the acceleration limit 10 rad/s"
    ):
        check_setpoint_stream(T, q, AX)
