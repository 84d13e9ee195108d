"""The UR5e-with-container URDF in a PyBullet client: joint/link lookup by name, position control, link poses.

The client is passed in (the bench's plant owns the world); by default this configures it as the bench runs:
gravity 9.81 m/s^2 along -z, a 1 ms physics step. The base is fixed. Inertias are taken from the URDF
(URDF_USE_INERTIA_FROM_FILE; PyBullet otherwise recomputes them from the collision shapes), PyBullet's default
link damping is zeroed, and the default velocity motors PyBullet puts on every joint are switched off (zero
force), so only `set_position_targets` (or `set_velocity_targets`) drives the joints. With
`collision_shapes=False` the body has no collision shapes: the same motion, cheaper (`without_collisions`).
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from robots.arm.ur5e import UR5E, ArmSpec
from robots.arm.urdf import DEFAULT_URDF_PATH
from robots.pybullet_quiet import pb
from robots.stepping import GRAVITY

PHYSICS_STEP = 1.0 / 1000.0  # s
# PyBullet's POSITION_CONTROL minimises kp (q* - q) + kd (qd* - qd) as a velocity constraint solved each step.
# kp = 0.05 at 1 kHz pulls a position error in with a ~20 ms time constant; kd = 1 tracks the feed-forward rate.
POSITION_GAIN = 0.05
VELOCITY_GAIN = 1.0


def without_collisions(urdf_path: Path, out_dir: Path) -> str:
    """A copy of the URDF without its <collision> elements, in out_dir: for a world in which the arm touches
    nothing. Self-collision is off (no URDF_USE_SELF_COLLISION) and there is no other body, so the shapes never
    make a contact, yet PyBullet updates their bounds and pairs every step: the container's walls alone cost
    ~40 % of a physics step. Masses and inertias come from the <inertial> elements either way
    (URDF_USE_INERTIA_FROM_FILE), so the motion is bit for bit the same (tests/test_arm_pybullet.py)."""
    tree = ET.parse(urdf_path)
    for link in tree.getroot().iter("link"):
        for shape in link.findall("collision"):
            link.remove(shape)
    out = out_dir / urdf_path.name
    tree.write(out)
    return str(out)


class PyBulletArm:
    """One fixed-base arm body in a PyBullet client, driven joint by joint in POSITION_CONTROL."""

    def __init__(self, client: int, urdf_path: str | Path = DEFAULT_URDF_PATH, spec: ArmSpec = UR5E, *,
                 base_pose: tuple[tuple[float, float, float], tuple[float, float, float, float]] = (
                     (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)),
                 configure_world: bool = True, position_gain: float = POSITION_GAIN,
                 velocity_gain: float = VELOCITY_GAIN, collision_shapes: bool = True) -> None:
        self.client, self.spec = client, spec
        self.position_gain, self.velocity_gain = position_gain, velocity_gain
        if configure_world:
            pb.setGravity(0.0, 0.0, -GRAVITY, physicsClientId=client)
            pb.setTimeStep(PHYSICS_STEP, physicsClientId=client)
        if collision_shapes:
            self.body = self._load(str(urdf_path), base_pose)
        else:
            with tempfile.TemporaryDirectory(prefix="pourbench-dyn-") as tmp:
                self.body = self._load(without_collisions(Path(urdf_path), Path(tmp)), base_pose)
        self._joints: dict[str, int] = {}
        self._links: dict[str, int] = {pb.getBodyInfo(self.body, physicsClientId=client)[0].decode(): -1}
        for j in range(pb.getNumJoints(self.body, physicsClientId=client)):
            info = pb.getJointInfo(self.body, j, physicsClientId=client)
            self._joints[info[1].decode()] = j
            self._links[info[12].decode()] = j  # a link's index is the index of the joint leading to it
        missing = [n for n in spec.joint_names if n not in self._joints]
        if missing:
            raise ValueError(f"{urdf_path}: joints {missing} of {spec.name} not found")
        self.joint_indices = [self._joints[n] for n in spec.joint_names]
        self._effort = spec.max_effort.astype(float).tolist()
        self._zeros = [0.0] * 6
        self._kp = [float(position_gain)] * 6
        self._kd = [float(velocity_gain)] * 6
        for link in self._links.values():
            pb.changeDynamics(self.body, link, linearDamping=0.0, angularDamping=0.0, physicsClientId=client)
        pb.setJointMotorControlArray(self.body, self.joint_indices, pb.VELOCITY_CONTROL,
                                     targetVelocities=[0.0] * 6, forces=[0.0] * 6, physicsClientId=client)

    def _load(self, path: str, base_pose) -> int:
        return pb.loadURDF(path, base_pose[0], base_pose[1], useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                           physicsClientId=self.client)

    # --- lookup ---------------------------------------------------------------------------------------------
    def joint_index(self, name: str) -> int:
        try:
            return self._joints[name]
        except KeyError:
            raise KeyError(f"no joint {name!r}; joints: {sorted(self._joints)}") from None

    def link_index(self, name: str) -> int:
        """PyBullet link index of `name`; the base link is -1."""
        try:
            return self._links[name]
        except KeyError:
            raise KeyError(f"no link {name!r}; links: {sorted(self._links)}") from None

    # --- state ----------------------------------------------------------------------------------------------
    def reset(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Teleport the joints to q (rad), rates qd (rad/s, default 0); for set-up, not during a run."""
        qd = np.zeros(6) if qd is None else np.asarray(qd, dtype=float)
        for j, qi, qdi in zip(self.joint_indices, np.asarray(q, dtype=float), qd, strict=True):
            pb.resetJointState(self.body, j, float(qi), float(qdi), physicsClientId=self.client)

    def joint_states(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions (rad) and rates (rad/s), in the spec's joint order."""
        states = pb.getJointStates(self.body, self.joint_indices, physicsClientId=self.client)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def link_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and orientation quaternion (x, y, z, w) of the link frame (not its COM)."""
        link = self.link_index(name)
        if link == -1:
            pos, quat = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        else:
            state = pb.getLinkState(self.body, link, computeForwardKinematics=True, physicsClientId=self.client)
            pos, quat = state[4], state[5]
        return np.array(pos), np.array(quat)

    def link_transform(self, name: str) -> np.ndarray:
        """The link frame's world pose as a 4x4 matrix."""
        pos, quat = self.link_pose(name)
        t = np.eye(4)
        t[:3, :3] = np.reshape(pb.getMatrixFromQuaternion(quat.tolist()), (3, 3))
        t[:3, 3] = pos
        return t

    # --- control --------------------------------------------------------------------------------------------
    def set_position_targets(self, q: np.ndarray, qd: np.ndarray | None = None,
                             max_velocity: np.ndarray | float | None = None) -> None:
        """Command joint positions q (rad) with feed-forward rates qd (rad/s, default 0), within the datasheet
        torques; with `max_velocity` (rad/s) PyBullet also clamps each joint's speed (slower: one call per joint).

        PyBullet's motor acts on the state at the start of the step: give the setpoint of the step's start time
        and the state one step later is that setpoint advanced by qd * dt. Without qd the position term alone
        lags a moving setpoint by about qd / (kp * 1000) rad.
        """
        q = np.asarray(q, dtype=float).tolist()
        qd = self._zeros if qd is None else np.asarray(qd, dtype=float).tolist()
        if max_velocity is None:
            # hot path (every physics step): one call for all joints. The array form has no maxVelocity; the
            # datasheet speed is then the drivers' job (every setpoint step is checked against it upstream).
            pb.setJointMotorControlArray(self.body, self.joint_indices, pb.POSITION_CONTROL, targetPositions=q,
                                         targetVelocities=qd, forces=self._effort, positionGains=self._kp,
                                         velocityGains=self._kd, physicsClientId=self.client)
            return
        vmax = np.broadcast_to(max_velocity, (6,)).astype(float).tolist()
        for k, j in enumerate(self.joint_indices):
            pb.setJointMotorControl2(self.body, j, pb.POSITION_CONTROL, targetPosition=q[k],
                                     targetVelocity=qd[k], force=self._effort[k],
                                     positionGain=self.position_gain, velocityGain=self.velocity_gain,
                                     maxVelocity=vmax[k], physicsClientId=self.client)

    def set_velocity_targets(self, qd: np.ndarray) -> None:
        """Command joint rates qd (rad/s) within the datasheet torques: PyBullet's velocity motor, the same
        force-limited velocity constraint as the position motor without its position term (for a drive whose
        demand moves at constant velocity over a whole control cycle of sub-steps)."""
        pb.setJointMotorControlArray(self.body, self.joint_indices, pb.VELOCITY_CONTROL,
                                     targetVelocities=np.asarray(qd, dtype=float).tolist(), forces=self._effort,
                                     velocityGains=self._kd, physicsClientId=self.client)

    def step(self, n: int = 1) -> None:
        """Advance the physics by n steps."""
        for _ in range(n):
            pb.stepSimulation(physicsClientId=self.client)
