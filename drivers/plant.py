"""What a driver (or a simulated drive) needs of the plant behind it. Defined here, implemented
by the bench, so `drivers` never imports `bench`. `interpolate_cycle`, the step-by-step reference
of `move_cycle`, lives with the worlds in `robots/physics/stepping.py`."""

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
        """Targets for the next physics step: the position at the step's start and the rate over
        it (so the step ends near position + velocity * physics_dt, as PyBullet's position motor
        does)."""
        ...

    def move_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        """One CSP interpolation cycle: the demand runs linearly from `start` to `end` over
        `steps` physics steps, i.e. at the constant velocity (end - start) / (steps *
        physics_dt). A plant may do this in one call (PyBullet with sub-steps);
        `interpolate_cycle` is the step-by-step reference."""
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


class LevelSource(Protocol):
    """What the level sensors measure; the bench implements it (levels in m, both sides of the
    vessel)."""

    def levels(self) -> tuple[float, float]: ...
