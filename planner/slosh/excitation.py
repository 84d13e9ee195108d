"""What drives the pendulum: the container's translation (a_x, a_z) and tilt (eta, eta', eta''),
sampled on a grid.

Angles in the XZ plane count from +x toward +z (the paper's theta_a sense); the bench's
`Trajectory.tilt` is about +y, which turns +z toward +x, so eta = -tilt.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.trajectory import Trajectory


@dataclass(frozen=True)
class Excitation:
    t: np.ndarray  # (N,) s, uniform
    ax: np.ndarray  # (N,) m/s^2, horizontal acceleration of the tilt centre
    az: np.ndarray  # (N,) m/s^2, vertical (+z up)
    eta: np.ndarray  # (N,) rad
    eta_dot: np.ndarray  # (N,) rad/s
    eta_ddot: np.ndarray  # (N,) rad/s^2

    def __post_init__(self) -> None:
        n = self.t.shape[0]
        if n < 2:
            raise ValueError(f"t has {n} samples: need >= 2")
        for name in ("ax", "az", "eta", "eta_dot", "eta_ddot"):
            if getattr(self, name).shape != (n,):
                raise ValueError(
                    f"{name} has shape {getattr(self, name).shape}: must be ({n},) like t"
                )
        steps = np.diff(self.t)
        if not (steps.min() > 0.0 and np.ptp(steps) <= 1e-9 * max(1.0, steps.mean())):
            raise ValueError("t: must be strictly increasing with a uniform step")

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    @classmethod
    def translation(cls, t: np.ndarray, ax: np.ndarray, az: np.ndarray | None = None) -> Excitation:
        """Pure translation: no tilt."""
        t = np.asarray(t, dtype=float)
        z = np.zeros_like(t)
        return cls(
            t,
            np.asarray(ax, dtype=float),
            z.copy() if az is None else np.asarray(az, dtype=float),
            z.copy(),
            z.copy(),
            z.copy(),
        )

    @classmethod
    def along_path(
        cls, t: np.ndarray, path_acc: np.ndarray, theta_a: np.ndarray | float
    ) -> Excitation:
        """Acceleration a_f along a direction theta_a (per sample or constant): a_x = a_f cos,
        a_z = a_f sin."""
        a = np.asarray(path_acc, dtype=float)
        th = np.broadcast_to(np.asarray(theta_a, dtype=float), a.shape)
        return cls.translation(t, a * np.cos(th), a * np.sin(th))

    @classmethod
    def from_trajectory(cls, traj: Trajectory) -> Excitation:
        """The bench's sampled trajectory as pendulum input (tilt about +y, so eta = -tilt)."""
        return cls(
            traj.t,
            traj.acceleration[:, 0].copy(),
            traj.acceleration[:, 2].copy(),
            -traj.tilt,
            -traj.tilt_rate,
            -traj.tilt_acceleration,
        )
