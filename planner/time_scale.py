"""A planned motion run slower without changing its path: the time map t -> t0 + (t - t0) / s over
the motion.

For a first motion on real drives (`bench run --speed-scale s`, `[bench] speed_scale`): positions
and tilt are the same at the same fraction of the motion, velocities scale by s, accelerations by
s^2, and the rest before the motion start and the settling time after arrival keep their lengths, so
the run still shows the residual slosh. The rate of change of acceleration scales by s^3; a linear
slosh model driven by s^2 of the acceleration answers with about s^2 of the slosh for quasi-static
motions (more for motions near its resonance).
"""

from __future__ import annotations

import numpy as np

from planner.trajectory import Trajectory

#: slower only: a factor above 1 would run the plan past the limits it was made for
SPEED_SCALE_RANGE = (0.01, 1.0)


def check_speed_scale(scale: float) -> float:
    lo, hi = SPEED_SCALE_RANGE
    if not (np.isfinite(scale) and lo <= scale <= hi):
        raise ValueError(f"speed_scale = {scale!r}: must be in [{lo:g}, {hi:g}] (1: as planned)")
    return float(scale)


class _Hermite:
    """Cubic Hermite interpolation on a uniform grid `t` at query times `x`, the interval and its
    weights found once for every quantity interpolated at the same times."""

    def __init__(self, t: np.ndarray, x: np.ndarray) -> None:
        self.h = h = float(t[1] - t[0])
        self.i = np.clip(((x - t[0]) / h).astype(int), 0, len(t) - 2)
        self.u = ((x - t[self.i]) / h)[:, None]

    def value(self, y: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """Samples y (N, k) with slopes dy, at the query times."""
        u, h, i = self.u, self.h, self.i
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        return h00 * y[i] + h10 * h * dy[i] + h01 * y[i + 1] + h11 * h * dy[i + 1]

    def derivative(self, y: np.ndarray, dy: np.ndarray) -> np.ndarray:
        """The time derivative of `value` (the acceleration from velocity and acceleration
        samples: consistent with the interpolated velocity)."""
        u, h, i = self.u, self.h, self.i
        h00, h10 = (6 * u**2 - 6 * u) / h, 3 * u**2 - 4 * u + 1
        h01, h11 = (-6 * u**2 + 6 * u) / h, 3 * u**2 - 2 * u
        return h00 * y[i] + h10 * dy[i] + h01 * y[i + 1] + h11 * dy[i + 1]


def time_scaled(traj: Trajectory, scale: float) -> Trajectory:
    """`traj` at `scale` of its speed, on the same time step. scale = 1 returns `traj` itself."""
    s = check_speed_scale(scale)
    if s == 1.0:
        return traj
    dt, t0, ta = traj.dt, traj.motion_start, traj.arrival
    arrival = t0 + (ta - t0) / s
    n = int(round((traj.duration + (arrival - ta)) / dt)) + 1
    t = np.arange(n) * dt
    moving = (t >= t0) & (t <= arrival)
    tau = np.where(t < t0, t, np.where(moving, t0 + s * (t - t0), t - (arrival - ta)))
    tau = np.clip(tau, traj.t[0], traj.t[-1])
    rate = np.where(moving, s, 1.0)[:, None]
    at = _Hermite(traj.t, tau)
    tilt3 = traj.tilt[:, None], traj.tilt_rate[:, None], traj.tilt_acceleration[:, None]
    pos = at.value(traj.position, traj.velocity)
    vel = at.value(traj.velocity, traj.acceleration) * rate
    acc = at.derivative(traj.velocity, traj.acceleration) * rate**2
    tilt = at.value(tilt3[0], tilt3[1])[:, 0]
    tilt_rate = at.value(tilt3[1], tilt3[2])[:, 0] * rate[:, 0]
    tilt_acc = at.derivative(tilt3[1], tilt3[2])[:, 0] * rate[:, 0] ** 2
    seg = traj.segment[np.clip(np.rint((tau - traj.t[0]) / dt).astype(int), 0, len(traj.t) - 1)]
    return Trajectory(
        t=t,
        position=pos,
        velocity=vel,
        acceleration=acc,
        tilt=tilt,
        tilt_rate=tilt_rate,
        tilt_acceleration=tilt_acc,
        segment=seg,
        motion_start=t0,
        arrival=float(arrival),
    )
