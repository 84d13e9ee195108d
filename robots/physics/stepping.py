"""What every bench world shares as a `JointPlant`: one fixed-step clock on an engine, and the
observers (the liquid plant, the level sensors) that must see the actual motion.

Observers are called after every advance of the clock and read `world.steps` to know how far it
went. A world whose `batched` is True advances a whole cycle (or hold) in ONE engine call with
sub-steps of `physics_dt` each (the Python per physics step, not the physics, was the bench's cost),
so its observers see one call per cycle; otherwise each physics step is its own call.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from robots.physics.engine import Engine

#: m/s^2 along -z of every bench world (the arm's, the 4-UPU's) and of the liquid plants riding on
#: them. The planner's pendulum uses the paper's g (`planner.slosh.params.G`), an input of the paper
#: with the same value.
GRAVITY = 9.81


class SteppedWorld:
    """Subclasses set `engine` and implement `set_joint_targets`, `joint_state` and
    `_servo_on(q)`; batched ones also `_velocity_cycle`."""

    engine: Engine
    batched: bool = False

    def __init__(self, physics_dt: float) -> None:
        self._dt = float(physics_dt)
        self._steps = 0
        self.observers: list[Callable[[SteppedWorld], None]] = []

    @property
    def physics_dt(self) -> float:
        return self._dt

    @property
    def steps(self) -> int:
        """Physics steps since the world was built."""
        return self._steps

    @property
    def time(self) -> float:
        return self._steps * self._dt

    def step(self, n: int = 1) -> None:
        if n < 1:
            raise ValueError(f"n = {n}: must be >= 1 physics step")
        if not self.batched:
            for _ in range(n):
                self._advance(1)
            return
        self._advance(n)

    def _advance(self, n: int) -> None:
        """n physics steps of physics_dt in one engine call, then every observer once."""
        self.engine.advance(n)
        self._steps += n
        for observe in self.observers:
            observe(self)

    def move_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        if not self.batched:
            interpolate_cycle(self, start, end, steps)
            return
        self._velocity_cycle(start, end, steps)
        self._advance(steps)

    def hold(self) -> None:
        q, _ = self.joint_state()
        self._servo_on(q)

    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        raise NotImplementedError

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def _servo_on(self, q: np.ndarray) -> None:
        raise NotImplementedError

    def _velocity_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        """Command the whole cycle at once (batched worlds): the motors' targets constant over
        its sub-steps."""
        raise NotImplementedError

    def close(self) -> None:
        self.engine.close()


class _Steppable(Protocol):
    physics_dt: float

    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None: ...

    def step(self, n: int = 1) -> None: ...


def interpolate_cycle(plant: _Steppable, start: np.ndarray, end: np.ndarray, steps: int) -> None:
    """`move_cycle` one physics step at a time: step k (0-based) targets the interpolated point
    at k/steps, the point at its START, with the cycle's constant velocity as feed-forward, so
    the cycle ends on `end`."""
    vel = (end - start) / (steps * plant.physics_dt)
    for k in range(steps):
        plant.set_joint_targets(start + (end - start) * (k / steps), vel)
        plant.step()
