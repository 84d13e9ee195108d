"""The 4-UPU's closed-loop model, seen by the drivers as a `JointPlant` over its four actuators.

The axes are the actuators of `robots.upu.geometry.ACTUATORS` (prismatics of legs 1-3 in m, the base
revolute of leg 4 in rad); every passive joint is free and the loops are closed by welds
(robots/upu/model.py). Per-physics-step observers (the liquid plant in the ladle) ride on `step()`,
so they see the ladle's actual motion, not the plan.
"""

from __future__ import annotations

import numpy as np

from robots.physics.stepping import SteppedWorld
from robots.upu.kinematics import inverse_kinematics
from robots.upu.model import UpuSim, load

LADLE_LINK = (
    "ladle"  # URDF link at the tilt centre o_r = o, z up the ladle axis (fixed to the platform)
)


class UpuWorld(SteppedWorld):
    """A world of `engine` with the mechanism assembled at `initial_pose` [ox, oy, oz, gamma], at
    rest.

    `settle` s of physics run first with the actuators holding the IK of the pose, before the clock
    starts and before any observer rides on it: assembled exactly at the IK pose, the closed loops
    give way under the ladle's weight (0.08 mm, mostly along y, the weakly sensed direction) and
    ring for about 1.5 s; a machine on the bench is at rest in that sagged state before a run
    begins.
    """

    def __init__(
        self,
        initial_pose: np.ndarray,
        physics_dt: float = 1e-3,
        settle: float = 0.0,
        engine: str = "pybullet",
    ) -> None:
        super().__init__(physics_dt)
        self.sim: UpuSim = load(
            np.asarray(initial_pose, dtype=float), engine=engine, physics_dt=physics_dt
        )
        self.engine = self.sim.engine
        self.sim.command(inverse_kinematics(initial_pose))
        self.sim.step(int(round(settle / self._dt)))

    # --- JointPlant (clock, step and observers in SteppedWorld) -----------------------------------
    def set_joint_targets(self, position: np.ndarray, velocity: np.ndarray) -> None:
        self.sim.command(position, velocity)

    def _servo_on(self, q: np.ndarray) -> None:
        self.sim.command(q)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.sim.actuator_state()

    # --- for the recorder and the liquid plant ----------------------------------------------------
    def carried_frame(self) -> np.ndarray:
        """(4, 4) world transform of the ladle link (the tilt centre)."""
        o, rot = self.sim.link_frame(LADLE_LINK)
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = rot, o
        return out

    def link_reader(self, link: str):
        """A zero-argument read of the link's frame and velocities
        (`robots.physics.engine.LinkReading`)."""
        return self.sim.body.link_reader(link)

    def joint_values(self) -> dict[str, float]:
        """Every leg joint's value (the passive ones too): what the recording animates."""
        return self.sim.joint_values()

    def axis_efforts(self) -> np.ndarray:
        return self.sim.actuator_efforts()

    def platform_pose(self) -> tuple[np.ndarray, float]:
        return self.sim.platform_pose()

    def loop_closure_error(self) -> tuple[float, float]:
        return self.sim.loop_closure_error()
