"""What a driver (or a simulated drive) needs of the plant behind it. Defined here, implemented by the bench,
so `drivers` never imports `bench`."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class JointPlant(Protocol):
    """A multi-axis plant advanced in physics steps (PyBullet plus whatever rides on it)."""

    @property
    def physics_dt(self) -> float: ...

    @property
    def time(self) -> float:
        """s since the plant was built (physics steps times physics_dt)."""
        ...

    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        """Targets for the next physics step: the position at the step's start and the rate over it (so the
        step ends near position + velocity * physics_dt, as PyBullet's position motor does)."""
        ...

    def move_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        """One CSP interpolation cycle: the demand runs linearly from `start` to `end` over `steps` physics
        steps, i.e. at the constant velocity (end - start) / (steps * physics_dt). A plant may do this in one
        call (PyBullet with sub-steps); `interpolate_cycle` is the step-by-step reference."""
        ...

    def hold(self) -> None:
        """Servo every axis on its current actual position (quick stop / disable)."""
        ...

    def step(self, n: int = 1) -> None:
        """Advance n physics steps with the targets held."""
        ...

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Actual (position, velocity) of every axis."""
        ...


def interpolate_cycle(plant: JointPlant, start: np.ndarray, end: np.ndarray, steps: int) -> None:
    """`move_cycle` one physics step at a time: step k (0-based) targets the interpolated point at k/steps, the
    point at its START, with the cycle's constant velocity as feed-forward, so the cycle ends on `end`."""
    vel = (end - start) / (steps * plant.physics_dt)
    for k in range(steps):
        plant.set_joint_targets(start + (end - start) * (k / steps), vel)
        plant.step()
