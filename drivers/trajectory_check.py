"""The whole-trajectory check that runs before the first setpoint goes out.

Position, velocity and acceleration of every axis are checked on the setpoint grid (finite
differences of the setpoints, which is what the drives will see); a violation names the axis, the
time and the limit.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from drivers.base import AxisLimits, SetpointError


class TrajectoryLimitError(SetpointError):
    """A planned setpoint stream that would violate an axis limit somewhere."""


def check_setpoint_stream(
    t: np.ndarray, q: np.ndarray, axes: Sequence[AxisLimits], *, margin: float = 1e-9
) -> dict[str, np.ndarray]:
    """Raise TrajectoryLimitError at the first violation; return each axis's peak |v| and |a| on
    success."""
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    if q.ndim != 2 or q.shape != (len(t), len(axes)):
        raise ValueError(f"setpoints have shape {q.shape}: must be ({len(t)}, {len(axes)})")
    if len(t) < 3 or np.any(np.diff(t) <= 0):
        raise ValueError("setpoint times must be strictly increasing, at least 3 samples")
    if not np.all(np.isfinite(q)):
        k, j = np.argwhere(~np.isfinite(q))[0]
        raise TrajectoryLimitError(
            f"axis {axes[j].name}: setpoint at t = {t[k]:.4f} s is not finite"
        )
    dt = np.diff(t)
    v = np.diff(q, axis=0) / dt[:, None]
    a = np.diff(v, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    for j, ax in enumerate(axes):
        checks = (
            (
                q[:, j] < ax.lower - margin,
                q[:, j],
                t,
                f"lower position limit {ax.lower:.6g} {ax.unit}",
            ),
            (
                q[:, j] > ax.upper + margin,
                q[:, j],
                t,
                f"upper position limit {ax.upper:.6g} {ax.unit}",
            ),
            (
                np.abs(v[:, j]) > ax.max_velocity * (1 + 1e-9),
                v[:, j],
                t[1:],
                f"velocity limit {ax.max_velocity:.6g} {ax.unit}/s",
            ),
            (
                np.abs(a[:, j]) > ax.max_acceleration * (1 + 1e-9),
                a[:, j],
                t[1:-1],
                f"acceleration limit {ax.max_acceleration:.6g} {ax.unit}/s^2",
            ),
        )
        for bad, values, times, what in checks:
            if np.any(bad):
                k = int(np.argmax(bad))
                raise TrajectoryLimitError(
                    f"axis {ax.name}: {values[k]:.6g} at t = {times[k]:.4f} s exceeds the {what}"
                )
    return {
        "peak_velocity": np.max(np.abs(v), axis=0),
        "peak_acceleration": np.max(np.abs(a), axis=0),
    }
