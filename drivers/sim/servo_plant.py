"""An ideal multi-axis servo plant: each axis a critically damped second-order loop on its target.

For dry runs of a command stream without a physics model, and for the driver contract tests. Exact
discretisation (matrix exponential of the closed loop, zero-order hold on target and feed-forward),
so the following behaviour does not depend on the step.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from robots.physics.stepping import interpolate_cycle


class ServoPlant:
    def __init__(
        self,
        n_axes: int,
        physics_dt: float = 1e-3,
        bandwidth_hz: float = 30.0,
        initial: np.ndarray | None = None,
    ) -> None:
        if n_axes < 1:
            raise ValueError(f"n_axes = {n_axes}: must be >= 1")
        if not physics_dt > 0 or not bandwidth_hz > 0:
            raise ValueError(
                f"physics_dt = {physics_dt} s and bandwidth_hz = {bandwidth_hz}: must be > 0"
            )
        self._dt = float(physics_dt)
        w = 2.0 * np.pi * bandwidth_hz
        # state [q, qd]; input [q_ref, v_ref]: qdd = w^2 (q_ref - q) + 2 w (v_ref - qd)
        a = np.array([[0.0, 1.0], [-w * w, -2.0 * w]])
        b = np.array([[0.0, 0.0], [w * w, 2.0 * w]])
        m = np.zeros((4, 4))
        m[:2, :2], m[:2, 2:] = a, b
        e = expm(m * self._dt)
        self._ad, self._bd = e[:2, :2], e[:2, 2:]
        self.q = np.zeros(n_axes) if initial is None else np.asarray(initial, dtype=float).copy()
        self.qd = np.zeros(n_axes)
        self._ref = np.vstack([self.q, np.zeros(n_axes)])
        self._steps = 0

    @property
    def physics_dt(self) -> float:
        return self._dt

    @property
    def time(self) -> float:
        return self._steps * self._dt

    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        self._ref = np.vstack(
            [np.asarray(position, dtype=float), np.asarray(velocity, dtype=float)]
        )

    def hold(self) -> None:
        self._ref = np.vstack([self.q, np.zeros_like(self.q)])

    def move_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        interpolate_cycle(self, start, end, steps)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            x = np.vstack([self.q, self.qd])
            x = self._ad @ x + self._bd @ self._ref
            self.q, self.qd = x[0].copy(), x[1].copy()
            self._steps += 1

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.q.copy(), self.qd.copy()
