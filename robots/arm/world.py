"""The arm's world, seen by the drivers as a `JointPlant` (drivers/plant.py).

It owns the engine's world (headless) and the arm body; observers (the liquid plant, the level
sensors) ride on the clock so that they see the container's actual motion, not the plan.

A control cycle is ONE engine call of `steps` 1 ms sub-steps (`SteppedWorld.batched`). Linear CSP
interpolation is a constant velocity over the cycle, so the drive becomes the engine's velocity
motor (the same force-limited velocity constraint its position motor solves every sub-step) on v =
(end - start)/T + K e0: the cycle's feed-forward plus the position error at the cycle's start, e0 =
start - q, times the gain the position motor had, K = POSITION_GAIN / physics_dt (50 1/s). Only the
position correction is sampled per cycle instead of per sub-step: the error decays by 1 - 4 K dt =
0.80 per 4 ms cycle instead of (1 - K dt)^4 = 0.815.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots.arm.body import ArmBody
from robots.physics import open_engine
from robots.physics.engine import LinkReading
from robots.physics.stepping import SteppedWorld


class ArmWorld(SteppedWorld):
    """The arm at `initial_q` in a new world of `engine`, stepped at `physics_dt`, one call per
    cycle."""

    batched = True

    def __init__(
        self,
        urdf_path: Path,
        initial_q: np.ndarray,
        physics_dt: float = 1e-3,
        engine: str = "pybullet",
    ) -> None:
        super().__init__(physics_dt)
        self.engine = open_engine(engine, physics_dt)
        self.arm = ArmBody(self.engine, urdf_path, collision_shapes=False)  # it touches nothing
        self.arm.reset(initial_q)
        self.arm.set_position_targets(np.asarray(initial_q, dtype=float))
        self._state_at = -1  # the clock's step at which `_state` was read (-1: not yet)
        self._state: tuple[np.ndarray, np.ndarray] = (np.zeros(0), np.zeros(0))

    # --- JointPlant (clock, step and observers in SteppedWorld) -----------------------------------
    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        self.arm.set_position_targets(position, velocity)

    def _servo_on(self, q: np.ndarray) -> None:
        self.arm.set_position_targets(q)

    def _velocity_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        q, _ = self.joint_state()
        gain = self.arm.position_gain / self._dt
        self.arm.set_velocity_targets((end - start) / (steps * self._dt) + gain * (start - q))

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Read-only arrays, read once per advance of the clock (a driver asks before and after
        every cycle)."""
        if self._state_at != self._steps:
            q, qd = self.arm.joint_states()
            q.flags.writeable = qd.flags.writeable = False
            self._state, self._state_at = (q, qd), self._steps
        return self._state

    # --- for the recorder and the liquid plant ----------------------------------------------------
    def link_transform(self, name: str) -> np.ndarray:
        return self.arm.link_transform(name)

    def carried_frame(self) -> np.ndarray:
        """(4, 4) world transform of the container frame."""
        return self.arm.link_transform("container")

    def link_reader(self, link: str):
        """A zero-argument read of the link's frame and velocities
        (`robots.physics.engine.LinkReading`)."""
        return self.arm.body.link_reader(link)

    def joint_values(self) -> dict[str, float]:
        q, _ = self.joint_state()
        return dict(zip(self.arm.spec.joint_names, q.tolist(), strict=True))

    def axis_efforts(self) -> np.ndarray:
        return self.arm.joints.efforts()


__all__ = ["ArmWorld", "LinkReading"]
