"""The stage's world, seen by the drivers as a `JointPlant` (drivers/plant.py): one prismatic axis.

As the arm's world: a control cycle is one engine call of 1 ms sub-steps, the CSP cycle's constant
velocity plus the position error at the cycle's start times the position motor's gain (K =
POSITION_GAIN / physics_dt) on the engine's velocity motor, within the stage's peak force.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots.physics import open_engine
from robots.physics.stepping import SteppedWorld
from robots.stage.geometry import STAGE, StageSpec

POSITION_GAIN = (
    0.05  # the engine's position motor at 1 kHz: a ~20 ms time constant on a position error
)
VELOCITY_GAIN = 1.0


class StageWorld(SteppedWorld):
    batched = True

    def __init__(
        self,
        urdf_path: Path,
        initial_q: np.ndarray,
        physics_dt: float = 1e-3,
        spec: StageSpec = STAGE,
        engine: str = "pybullet",
    ) -> None:
        super().__init__(physics_dt)
        self.spec = spec
        self.engine = open_engine(engine, physics_dt)
        self.body = self.engine.load(urdf_path, collisions=False)  # it touches nothing
        self.joints = self.body.joints((spec.joint,))
        self._force, self._kp, self._kd = [spec.max_force], [POSITION_GAIN], [VELOCITY_GAIN]
        q0 = np.asarray(initial_q, dtype=float)
        self.joints.reset(q0)
        self._servo_on(q0)

    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        self.joints.position_control(
            np.asarray(position, dtype=float).tolist(),
            np.asarray(velocity, dtype=float).tolist(),
            self._force,
            self._kp,
            self._kd,
        )

    def _servo_on(self, q: np.ndarray) -> None:
        self.set_joint_targets(q, np.zeros(1))

    def _velocity_cycle(self, start: np.ndarray, end: np.ndarray, steps: int) -> None:
        q, _ = self.joint_state()
        v = (end - start) / (steps * self._dt) + (POSITION_GAIN / self._dt) * (start - q)
        self.joints.velocity_control(np.asarray(v, dtype=float).tolist(), self._force, self._kd)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.joints.state()

    def carried_frame(self) -> np.ndarray:
        pos, rot = self.body.link_frame("container")
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = rot, pos
        return out

    def link_reader(self, link: str):
        return self.body.link_reader(link)

    def joint_values(self) -> dict[str, float]:
        return {self.spec.joint: float(self.joint_state()[0][0])}

    def axis_efforts(self) -> np.ndarray:
        return self.joints.efforts()
