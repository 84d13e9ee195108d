"""The UR5e-with-container URDF as a body of a physics engine: joint/link lookup by name, position
control, link poses.

The engine is passed in (the bench's plant owns the world). The base is fixed; inertias come from
the URDF and every default motor is off (`robots.physics.engine.Engine.load`), so only
`set_position_targets` (or `set_velocity_targets`) drives the joints. With `collision_shapes=False`
the body has no collision shapes: the same motion, cheaper.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots.arm.ur5e import UR5E, ArmSpec
from robots.arm.urdf import DEFAULT_URDF_PATH
from robots.physics.engine import Engine

PHYSICS_STEP = 1.0 / 1000.0  # s
# The engine's position motor minimises kp (q* - q) + kd (qd* - qd) as a velocity constraint solved
# each step. kp = 0.05 at 1 kHz pulls a position error in with a ~20 ms time constant; kd = 1 tracks
# the feed-forward rate.
POSITION_GAIN = 0.05
VELOCITY_GAIN = 1.0


class ArmBody:
    """One fixed-base arm body in an engine's world, driven joint by joint in position control."""

    def __init__(
        self,
        engine: Engine,
        urdf_path: str | Path = DEFAULT_URDF_PATH,
        spec: ArmSpec = UR5E,
        *,
        position_gain: float = POSITION_GAIN,
        velocity_gain: float = VELOCITY_GAIN,
        collision_shapes: bool = True,
    ) -> None:
        self.engine, self.spec = engine, spec
        self.position_gain, self.velocity_gain = position_gain, velocity_gain
        self.body = engine.load(Path(urdf_path), collisions=collision_shapes)
        missing = [n for n in spec.joint_names if n not in self.body.joint_names]
        if missing:
            raise ValueError(f"{urdf_path}: joints {missing} of {spec.name} not found")
        self.joints = self.body.joints(spec.joint_names)
        self._effort = spec.max_effort.astype(float).tolist()
        self._zeros = [0.0] * 6
        self._kp = [float(position_gain)] * 6
        self._kd = [float(velocity_gain)] * 6

    # --- state ------------------------------------------------------------------------------------
    def reset(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Teleport the joints to q (rad), rates qd (rad/s, default 0); for set-up, not during a
        run."""
        self.joints.reset(q, qd)

    def joint_states(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions (rad) and rates (rad/s), in the spec's joint order."""
        return self.joints.state()

    def link_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and orientation quaternion (x, y, z, w) of the link frame (not its
        COM)."""
        return self.body.link_quaternion(name)

    def link_transform(self, name: str) -> np.ndarray:
        """The link frame's world pose as a 4x4 matrix."""
        pos, rot = self.body.link_frame(name)
        t = np.eye(4)
        t[:3, :3], t[:3, 3] = rot, pos
        return t

    # --- control ----------------------------------------------------------------------------------
    def set_position_targets(
        self,
        q: np.ndarray,
        qd: np.ndarray | None = None,
        max_velocity: np.ndarray | float | None = None,
    ) -> None:
        """Command joint positions q (rad) with feed-forward rates qd (rad/s, default 0), within the
        datasheet torques; with `max_velocity` (rad/s) the engine also clamps each joint's speed
        (slower: per joint).

        The motor acts on the state at the start of the step: give the setpoint of the step's start
        time and the state one step later is that setpoint advanced by qd * dt. Without qd the
        position term alone lags a moving setpoint by about qd / (kp * 1000) rad.
        """
        q = np.asarray(q, dtype=float).tolist()
        qd = self._zeros if qd is None else np.asarray(qd, dtype=float).tolist()
        if max_velocity is None:
            # hot path (every cycle): one call for all joints. The datasheet speed is then the
            # drivers' job (every setpoint step is checked against it upstream).
            self.joints.position_control(q, qd, self._effort, self._kp, self._kd)
            return
        vmax = np.broadcast_to(max_velocity, (6,)).astype(float).tolist()
        self.joints.position_control_capped(
            q, qd, self._effort, self.position_gain, self.velocity_gain, vmax
        )

    def set_velocity_targets(self, qd: np.ndarray) -> None:
        """Command joint rates qd (rad/s) within the datasheet torques: the engine's velocity
        motor, the same force-limited velocity constraint as the position motor without its
        position term (for a drive whose demand moves at constant velocity over a whole control
        cycle of sub-steps)."""
        self.joints.velocity_control(np.asarray(qd, dtype=float).tolist(), self._effort, self._kd)

    def step(self, n: int = 1) -> None:
        """Advance the physics by n steps, one engine call each."""
        for _ in range(n):
            self.engine.advance(1)
