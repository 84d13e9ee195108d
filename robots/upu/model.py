"""Closed-loop model of the 4-UPU with its ladle: the URDF tree plus three rigid loop closures, in
an engine.

Every leg joint is a real joint of the tree (U = two revolutes, P = prismatic), so the closures of
legs 2-4 are welds between leg{i}_l5 and the platform, read from the MJCF welds beside the URDF
(robots/upu/loops.py), and the platform's mobility comes from the joints. The actuators (leg1_p,
leg2_p, leg3_p, leg4_r1) are position-controlled; every passive joint's default motor is off.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robots.physics import open_engine
from robots.physics.engine import Body, Engine
from robots.physics.stepping import GRAVITY
from robots.upu.geometry import ACTUATORS, GEOMETRY
from robots.upu.kinematics import as_pose, leg_joints
from robots.upu.loops import LOOPS_PATH, read_loops
from robots.upu.urdf import LEG_JOINTS, URDF_PATH

PHYSICS_HZ = 1000.0
WELD_MAX_FORCE = 1e7  # N: the closures hold against anything the actuators (2e5 N) can push


@dataclass
class UpuSim:
    """One world holding the mechanism; close() it (or use it as a context manager)."""

    engine: Engine
    body: Body
    joints: dict[str, object]  # leg joint name -> its one-joint group
    links: tuple[str, ...]
    dt: float = 1.0 / PHYSICS_HZ
    max_force: float = 2e5
    welds: list = field(default_factory=list)  # the engine's handle of each loop closure
    _actuators: object = field(init=False, repr=False)
    _legs: object = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._actuators = self.body.joints(ACTUATORS)
        self._legs = self.body.joints(tuple(self.joints))

    def __enter__(self) -> UpuSim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.engine.close()

    # --- state ------------------------------------------------------------------------------------
    def reset(self, pose: np.ndarray) -> None:
        """Put every joint at its exact value for `pose` (closed form), at rest."""
        values = leg_joints(as_pose(pose))
        for i in range(4):
            for k, jn in enumerate(LEG_JOINTS):
                self.joints[f"leg{i + 1}_{jn}"].reset(np.array([values[i, k]]))

    def link_frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of a link's URDF frame."""
        return self.body.link_frame(link)

    def platform_pose(self) -> tuple[np.ndarray, float]:
        """[ox, oy, oz, gamma] of the platform and its rotation off the y axis (rad, should stay
        ~0)."""
        o, R = self.link_frame("platform")
        gamma = float(np.arctan2(R[0, 2], R[0, 0]))
        c, s = np.cos(gamma), np.sin(gamma)
        Ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        off = float(np.arccos(np.clip((np.trace(Ry.T @ R) - 1) / 2, -1.0, 1.0)))
        return np.array([o[0], o[1], o[2], gamma]), off

    def loop_closure_error(self) -> tuple[float, float]:
        """Worst position (m) and orientation (rad) mismatch between leg{2..4}_l5 and the
        platform."""
        o, R = self.link_frame("platform")
        worst_p = worst_r = 0.0
        for i in (2, 3, 4):
            p, Rl = self.link_frame(f"leg{i}_l5")
            worst_p = max(
                worst_p, float(np.linalg.norm(p - (o + R @ GEOMETRY.platform_points[i - 1])))
            )
            worst_r = max(
                worst_r, float(np.arccos(np.clip((np.trace(R.T @ Rl) - 1) / 2, -1.0, 1.0)))
            )
        return worst_p, worst_r

    def actuator_values(self) -> np.ndarray:
        return self._actuators.state()[0]

    def actuator_state(self) -> tuple[np.ndarray, np.ndarray]:
        return self._actuators.state()

    def actuator_efforts(self) -> np.ndarray:
        """(4,) N: each leg's motor force over the last physics step."""
        return self._actuators.efforts()

    def joint_values(self) -> dict[str, float]:
        return dict(zip(self._legs.names, self._legs.state()[0].tolist(), strict=True))

    # --- control ----------------------------------------------------------------------------------
    def command(
        self, targets: np.ndarray, rates: np.ndarray | None = None, kp: float = 0.5, kd: float = 1.0
    ) -> None:
        """Position-control the four actuators (the engine's motor, force-limited)."""
        rates = np.zeros(4) if rates is None else rates
        self._actuators.position_control(
            [float(v) for v in targets],
            [float(v) for v in rates],
            [self.max_force] * 4,
            [kp] * 4,
            [kd] * 4,
        )

    def release_actuators(self) -> None:
        """Switch the actuators' motors off too: the mechanism is then free in its own mobility."""
        self._actuators.release()

    def push(self, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)) -> None:
        """Apply a world-frame force at the platform origin and a torque for the next step only."""
        self.body.push("platform", force, torque)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            self.engine.advance(1)


def load(
    pose: np.ndarray,
    *,
    gravity: bool = True,
    solver_iterations: int = 100,
    engine: str = "pybullet",
    physics_dt: float = 1.0 / PHYSICS_HZ,
) -> UpuSim:
    """A world stepped at `physics_dt` (1 kHz) with the mechanism assembled at `pose` and its
    loops closed."""
    q = as_pose(pose)
    world = open_engine(
        engine, physics_dt, gravity=GRAVITY if gravity else 0.0, solver_iterations=solver_iterations
    )
    body = world.load(URDF_PATH)
    joints = {n: body.joints((n,)) for n in body.joint_names if n.startswith("leg")}
    sim = UpuSim(world, body, joints, body.link_names, dt=float(physics_dt))
    sim.reset(q)
    for cl in read_loops(LOOPS_PATH, set(body.link_names)):
        sim.welds.append(world.weld(body, cl.body1, cl.body2, cl.pos, cl.quat_wxyz, WELD_MAX_FORCE))
    return sim
