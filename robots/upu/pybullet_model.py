"""Closed-loop PyBullet model of the 4-UPU with its ladle: the URDF tree plus three rigid loop closures.

Every leg joint is a real joint of the tree (U = two revolutes, P = prismatic), so the closures of legs 2-4 are
JOINT_FIXED constraints between leg{i}_l5 and the platform, read from the MJCF welds beside the URDF
(robots/upu/loops.py), and the platform's mobility comes from the joints.
The actuators (leg1_p, leg2_p, leg3_p, leg4_r1) are position-controlled; every passive joint's default motor
is switched off. Constraint frames are given relative to each link's centre of mass, as PyBullet requires.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from robots.errors import KinematicsError
from robots.pybullet_quiet import pb
from robots.stepping import GRAVITY
from robots.upu.geometry import ACTUATORS, GEOMETRY
from robots.upu.kinematics import as_pose, leg_joints
from robots.upu.loops import LOOPS_PATH, read_loops
from robots.upu.urdf import LEG_JOINTS, URDF_PATH

PHYSICS_HZ = 1000.0


@dataclass
class UpuSim:
    """One PyBullet world holding the mechanism; close() it (or use it as a context manager)."""

    client: int
    body: int
    joints: dict[str, int]
    links: dict[str, int]
    constraints: list[int] = field(default_factory=list)
    dt: float = 1.0 / PHYSICS_HZ
    max_force: float = 2e5

    def __enter__(self) -> UpuSim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        if pb.isConnected(self.client):
            pb.disconnect(self.client)

    # --- state -------------------------------------------------------------------------------------------
    def reset(self, pose: np.ndarray) -> None:
        """Put every joint at its exact value for `pose` (closed form), at rest."""
        values = leg_joints(as_pose(pose))
        for i in range(4):
            for k, jn in enumerate(LEG_JOINTS):
                pb.resetJointState(self.body, self.joints[f"leg{i + 1}_{jn}"], float(values[i, k]), 0.0,
                                   physicsClientId=self.client)

    def link_frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of a link's URDF frame."""
        st = pb.getLinkState(self.body, self.links[link], computeForwardKinematics=True,
                             physicsClientId=self.client)
        R = np.array(pb.getMatrixFromQuaternion(st[5])).reshape(3, 3)
        return np.array(st[4]), R

    def platform_pose(self) -> tuple[np.ndarray, float]:
        """[ox, oy, oz, gamma] of the platform and its rotation off the y axis (rad, should stay ~0)."""
        o, R = self.link_frame("platform")
        gamma = float(np.arctan2(R[0, 2], R[0, 0]))
        c, s = np.cos(gamma), np.sin(gamma)
        Ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        off = float(np.arccos(np.clip((np.trace(Ry.T @ R) - 1) / 2, -1.0, 1.0)))
        return np.array([o[0], o[1], o[2], gamma]), off

    def loop_closure_error(self) -> tuple[float, float]:
        """Worst position (m) and orientation (rad) mismatch between leg{2..4}_l5 and the platform."""
        o, R = self.link_frame("platform")
        worst_p = worst_r = 0.0
        for i in (2, 3, 4):
            p, Rl = self.link_frame(f"leg{i}_l5")
            worst_p = max(worst_p, float(np.linalg.norm(p - (o + R @ GEOMETRY.platform_points[i - 1]))))
            worst_r = max(worst_r, float(np.arccos(np.clip((np.trace(R.T @ Rl) - 1) / 2, -1.0, 1.0))))
        return worst_p, worst_r

    def actuator_values(self) -> np.ndarray:
        return np.array([pb.getJointState(self.body, self.joints[a], physicsClientId=self.client)[0]
                         for a in ACTUATORS])

    def joint_values(self) -> dict[str, float]:
        return {n: pb.getJointState(self.body, j, physicsClientId=self.client)[0] for n, j in self.joints.items()}

    # --- control -----------------------------------------------------------------------------------------
    def command(self, targets: np.ndarray, rates: np.ndarray | None = None, kp: float = 0.5,
                kd: float = 1.0) -> None:
        """Position-control the four actuators (PyBullet's motor constraint, force-limited)."""
        rates = np.zeros(4) if rates is None else rates
        pb.setJointMotorControlArray(self.body, [self.joints[a] for a in ACTUATORS], pb.POSITION_CONTROL,
                                     targetPositions=[float(v) for v in targets],
                                     targetVelocities=[float(v) for v in rates],
                                     forces=[self.max_force] * 4, positionGains=[kp] * 4, velocityGains=[kd] * 4,
                                     physicsClientId=self.client)

    def release_actuators(self) -> None:
        """Switch the actuators' motors off too: the mechanism is then free in its own mobility."""
        for a in ACTUATORS:
            pb.setJointMotorControl2(self.body, self.joints[a], pb.VELOCITY_CONTROL, force=0.0,
                                     physicsClientId=self.client)

    def push(self, force=(0.0, 0.0, 0.0), torque=(0.0, 0.0, 0.0)) -> None:
        """Apply a world-frame force at the platform origin and a torque for the next step only."""
        o, _ = self.link_frame("platform")
        link = self.links["platform"]
        pb.applyExternalForce(self.body, link, list(force), list(o), pb.WORLD_FRAME, physicsClientId=self.client)
        pb.applyExternalTorque(self.body, link, list(torque), pb.WORLD_FRAME, physicsClientId=self.client)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            pb.stepSimulation(physicsClientId=self.client)

    def link_transforms(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """World (position, quaternion xyzw) of every link's URDF frame, for the recording."""
        out = {"base": (np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))}
        for name, idx in self.links.items():
            st = pb.getLinkState(self.body, idx, computeForwardKinematics=True, physicsClientId=self.client)
            out[name] = (np.array(st[4]), np.array(st[5]))
        return out


def _inertial_offset(client: int, body: int, link: int) -> np.ndarray:
    info = pb.getDynamicsInfo(body, link, physicsClientId=client)
    if any(abs(v) > 1e-12 for v in pb.getEulerFromQuaternion(info[4])):
        raise KinematicsError(f"link {link}: inertial frame must not be rotated (URDF rpy 0)")
    return np.array(info[3])


def load(pose: np.ndarray, *, gravity: bool = True, solver_iterations: int = 100) -> UpuSim:
    """A DIRECT PyBullet world at 1 kHz with the mechanism assembled at `pose` and its loops closed."""
    q = as_pose(pose)
    client = pb.connect(pb.DIRECT)
    pb.setTimeStep(1.0 / PHYSICS_HZ, physicsClientId=client)
    pb.setGravity(0, 0, -GRAVITY if gravity else 0.0, physicsClientId=client)
    pb.setPhysicsEngineParameter(numSolverIterations=solver_iterations, physicsClientId=client)
    # without URDF_USE_INERTIA_FROM_FILE PyBullet replaces every inertia by that of a tiny default box
    body = pb.loadURDF(str(URDF_PATH), useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                       physicsClientId=client)
    joints, links = {}, {}
    for j in range(pb.getNumJoints(body, physicsClientId=client)):
        info = pb.getJointInfo(body, j, physicsClientId=client)
        joints[info[1].decode()] = j
        links[info[12].decode()] = j
        pb.setJointMotorControl2(body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
        pb.changeDynamics(body, j, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                          physicsClientId=client)
    joints = {n: j for n, j in joints.items() if n.startswith("leg")}
    sim = UpuSim(client, body, joints, links)
    sim.reset(q)
    for cl in read_loops(LOOPS_PATH, set(links)):
        # body2's frame (its origin, unrotated) on body1's frame at relpose; PyBullet wants both relative to
        # the links' centres of mass, whose frames are unrotated (_inertial_offset checks it)
        first, second = links[cl.body1], links[cl.body2]
        w, x, y, z = cl.quat_wxyz
        cid = pb.createConstraint(body, second, body, first, pb.JOINT_FIXED, [0, 0, 0],
                                  parentFramePosition=list(-_inertial_offset(client, body, second)),
                                  childFramePosition=list(cl.pos - _inertial_offset(client, body, first)),
                                  childFrameOrientation=[x, y, z, w], physicsClientId=client)
        pb.changeConstraint(cid, maxForce=1e7, physicsClientId=client)
        sim.constraints.append(cid)
    return sim
