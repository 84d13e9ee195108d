"""PyBullet as the bench's `Engine`: one DIRECT (headless) client per world (reused across worlds:
`clients`), fixed-base URDF bodies,
joint groups driven by PyBullet's motors, link frames and velocities, JOINT_FIXED loop closures.

Bodies load with URDF_USE_INERTIA_FROM_FILE (PyBullet otherwise recomputes the inertias from the
collision shapes, or from a tiny default box), PyBullet's default link and joint damping zeroed, and
the default velocity motors PyBullet puts on every joint switched off (zero force), so only the
commanded motors drive a joint.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from robots.physics.engine import LinkReading
from robots.physics.pybullet import clients
from robots.physics.pybullet.quiet import pb
from robots.physics.stepping import GRAVITY


def without_collisions(urdf_path: Path, out_dir: Path) -> Path:
    """A copy of the URDF without its <collision> elements, in out_dir: for a body that touches
    nothing. Self-collision is off (no URDF_USE_SELF_COLLISION) and there is no other body, so
    the shapes never make a contact, yet PyBullet updates their bounds and pairs every step (the
    arm's container walls alone cost ~40 % of a physics step). Masses and inertias come from the
    <inertial> elements either way, so the motion is bit for bit the same."""
    tree = ET.parse(urdf_path)
    for link in tree.getroot().iter("link"):
        for shape in link.findall("collision"):
            link.remove(shape)
    out = out_dir / Path(urdf_path).name
    tree.write(out)
    return out


class PyBulletJoints:
    """A group of one body's joints; its index and gain lists are built once (the hot path is one
    call).

    Force limits are per physics step: an engine call of n sub-steps (`PyBulletEngine.advance`)
    gives each sub-step the impulse limit of the whole call's time step (maxForce x n dt), so a
    motor command's forces are sent divided by the sub-step count, and sent again when the count
    changes."""

    def __init__(self, body: PyBulletBody, names: Sequence[str]) -> None:
        self.names = tuple(names)
        self._body, self._client = body.id, body.client
        self.indices = [body.joint_index(n) for n in self.names]
        self._engine = body.engine
        self._last: tuple | None = None  # (method, args) of the last motor command, forces unscaled
        if self._engine is not None:
            self._engine.groups.append(self)

    def _forces(self, forces: Sequence[float]) -> list[float]:
        n = 1 if self._engine is None else self._engine.substeps
        return list(forces) if n == 1 else [f / n for f in forces]

    def rescale(self) -> None:
        """Send the last motor command again at the engine's new sub-step count."""
        if self._last is not None:
            method, args = self._last
            method(*args)

    def reset(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        qd = np.zeros(len(self.indices)) if qd is None else np.asarray(qd, dtype=float)
        for j, qi, qdi in zip(self.indices, np.asarray(q, dtype=float), qd, strict=True):
            pb.resetJointState(self._body, j, float(qi), float(qdi), physicsClientId=self._client)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        states = pb.getJointStates(self._body, self.indices, physicsClientId=self._client)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def efforts(self) -> np.ndarray:
        """PyBullet reports the last sub-step's motor impulse over the whole call's time step
        (n dt): times n, the force of that sub-step."""
        states = pb.getJointStates(self._body, self.indices, physicsClientId=self._client)
        n = 1 if self._engine is None else self._engine.substeps
        return np.array([s[3] for s in states]) * n

    def position_control(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        forces: Sequence[float],
        kp: Sequence[float],
        kd: Sequence[float],
    ) -> None:
        self._last = (self.position_control, (q, qd, forces, kp, kd))
        pb.setJointMotorControlArray(
            self._body,
            self.indices,
            pb.POSITION_CONTROL,
            targetPositions=q,
            targetVelocities=qd,
            forces=self._forces(forces),
            positionGains=kp,
            velocityGains=kd,
            physicsClientId=self._client,
        )

    def position_control_capped(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        forces: Sequence[float],
        kp: float,
        kd: float,
        max_velocity: Sequence[float],
    ) -> None:
        """Position control with PyBullet's per-joint speed clamp (one call per joint: not the
        hot path)."""
        self._last = (self.position_control_capped, (q, qd, forces, kp, kd, max_velocity))
        scaled = self._forces(forces)
        for k, j in enumerate(self.indices):
            pb.setJointMotorControl2(
                self._body,
                j,
                pb.POSITION_CONTROL,
                targetPosition=q[k],
                targetVelocity=qd[k],
                force=scaled[k],
                positionGain=kp,
                velocityGain=kd,
                maxVelocity=max_velocity[k],
                physicsClientId=self._client,
            )

    def velocity_control(
        self, qd: Sequence[float], forces: Sequence[float], kd: Sequence[float]
    ) -> None:
        self._last = (self.velocity_control, (qd, forces, kd))
        pb.setJointMotorControlArray(
            self._body,
            self.indices,
            pb.VELOCITY_CONTROL,
            targetVelocities=qd,
            forces=self._forces(forces),
            velocityGains=kd,
            physicsClientId=self._client,
        )

    def release(self) -> None:
        self._last = None
        for j in self.indices:
            pb.setJointMotorControl2(
                self._body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=self._client
            )


class PyBulletBody:
    def __init__(self, client: int, body: int, engine: PyBulletEngine | None = None) -> None:
        self.client, self.id, self.engine = client, body, engine
        self._joints: dict[str, int] = {}
        self._links: dict[str, int] = {pb.getBodyInfo(body, physicsClientId=client)[0].decode(): -1}
        movable = []
        for j in range(pb.getNumJoints(body, physicsClientId=client)):
            info = pb.getJointInfo(body, j, physicsClientId=client)
            self._joints[info[1].decode()] = j
            self._links[info[12].decode()] = (
                j  # a link's index is the index of the joint leading to it
            )
            if info[2] != pb.JOINT_FIXED:
                movable.append(info[1].decode())
        self.joint_names = tuple(movable)
        self.link_names = tuple(self._links)

    def joint_index(self, name: str) -> int:
        try:
            return self._joints[name]
        except KeyError:
            raise KeyError(f"no joint {name!r}; joints: {sorted(self._joints)}") from None

    def link_index(self, name: str) -> int:
        """PyBullet link index of `name`; the root link is -1."""
        try:
            return self._links[name]
        except KeyError:
            raise KeyError(f"no link {name!r}; links: {sorted(self._links)}") from None

    def joints(self, names: Sequence[str]) -> PyBulletJoints:
        return PyBulletJoints(self, names)

    def link_quaternion(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        idx = self.link_index(link)
        if idx == -1:
            pos, quat = pb.getBasePositionAndOrientation(self.id, physicsClientId=self.client)
        else:
            st = pb.getLinkState(
                self.id, idx, computeForwardKinematics=True, physicsClientId=self.client
            )
            pos, quat = st[4], st[5]
        return np.array(pos), np.array(quat)

    def link_frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        pos, quat = self.link_quaternion(link)
        return pos, np.reshape(pb.getMatrixFromQuaternion(quat.tolist()), (3, 3))

    def link_reader(self, link: str) -> Callable[[], LinkReading]:
        """PyBullet gives a link's world velocity and angular velocity at its centre of mass; the
        frame's is v_com + omega x (p_frame - p_com), written out on floats (numpy's per-call
        cost on 3-vectors was most of a read)."""
        body, idx, client = self.id, self.link_index(link), self.client
        state, matrix = pb.getLinkState, pb.getMatrixFromQuaternion

        def read() -> LinkReading:
            s = state(
                body, idx, computeLinkVelocity=1, computeForwardKinematics=1, physicsClientId=client
            )
            (cx, cy, cz), frame, quat, (vx, vy, vz), w = s[0], s[4], s[5], s[6], s[7]
            rx, ry, rz = frame[0] - cx, frame[1] - cy, frame[2] - cz
            wx, wy, wz = w
            return (
                frame,
                matrix(quat),
                (vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx),
                w,
            )

        return read

    def push(self, link: str, force: Sequence[float], torque: Sequence[float]) -> None:
        o, _ = self.link_quaternion(link)
        idx = self.link_index(link)
        pb.applyExternalForce(
            self.id, idx, list(force), list(o), pb.WORLD_FRAME, physicsClientId=self.client
        )
        pb.applyExternalTorque(
            self.id, idx, list(torque), pb.WORLD_FRAME, physicsClientId=self.client
        )

    def inertial_offset(self, link: str) -> np.ndarray:
        """The link's centre of mass in its URDF frame (PyBullet gives constraint frames relative
        to it); the inertial frame must not be rotated."""
        info = pb.getDynamicsInfo(self.id, self.link_index(link), physicsClientId=self.client)
        if any(abs(v) > 1e-12 for v in pb.getEulerFromQuaternion(info[4])):
            raise ValueError(f"link {link}: inertial frame must not be rotated (URDF rpy 0)")
        return np.array(info[3])


class PyBulletEngine:
    """One DIRECT PyBullet client: the world of one robot."""

    def __init__(
        self, physics_dt: float, *, gravity: float = GRAVITY, solver_iterations: int | None = None
    ) -> None:
        self.physics_dt = float(physics_dt)
        self.client: int | None = clients.take()  # a new or an emptied DIRECT client
        pb.setTimeStep(self.physics_dt, physicsClientId=self.client)
        pb.setGravity(0.0, 0.0, -gravity, physicsClientId=self.client)
        if solver_iterations is not None:
            pb.setPhysicsEngineParameter(
                numSolverIterations=solver_iterations, physicsClientId=self.client
            )
        self.substeps = 1  # physics steps per engine call (advance)
        self.groups: list[
            PyBulletJoints
        ] = []  # every joint group, re-commanded when `substeps` changes

    def load(self, urdf: Path, *, collisions: bool = True) -> PyBulletBody:
        if collisions:
            body = self._load(Path(urdf))
        else:
            with tempfile.TemporaryDirectory(prefix="pourbench-dyn-") as tmp:
                body = self._load(without_collisions(Path(urdf), Path(tmp)))
        out = PyBulletBody(self.client, body, self)
        for link in out.link_names:
            idx = out.link_index(link)
            pb.changeDynamics(
                body, idx, linearDamping=0.0, angularDamping=0.0, physicsClientId=self.client
            )
            if idx >= 0:
                pb.changeDynamics(body, idx, jointDamping=0.0, physicsClientId=self.client)
        out.joints(out.joint_names).release()
        return out

    def _load(self, path: Path) -> int:
        return pb.loadURDF(
            str(path),
            useFixedBase=True,
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=self.client,
        )

    def weld(
        self,
        body: PyBulletBody,
        parent: str,
        child: str,
        position: np.ndarray,
        quat_wxyz: np.ndarray,
        max_force: float,
    ) -> int:
        """child's frame (its origin, unrotated) on parent's frame at (position, quat): PyBullet
        wants both frames relative to the links' centres of mass, whose frames are unrotated
        (`inertial_offset` checks it)."""
        w, x, y, z = quat_wxyz
        cid = pb.createConstraint(
            body.id,
            body.link_index(child),
            body.id,
            body.link_index(parent),
            pb.JOINT_FIXED,
            [0, 0, 0],
            parentFramePosition=list(-body.inertial_offset(child)),
            childFramePosition=list(np.asarray(position) - body.inertial_offset(parent)),
            childFrameOrientation=[x, y, z, w],
            physicsClientId=self.client,
        )
        pb.changeConstraint(cid, maxForce=max_force, physicsClientId=self.client)
        return cid

    def advance(self, n: int) -> None:
        if n != self.substeps:
            pb.setPhysicsEngineParameter(
                fixedTimeStep=n * self.physics_dt, numSubSteps=n, physicsClientId=self.client
            )
            self.substeps = n
            for group in self.groups:  # their force limits are per physics step
                group.rescale()
        pb.stepSimulation(physicsClientId=self.client)

    @property
    def connected(self) -> bool:
        return self.client is not None and pb.isConnected(self.client)

    def close(self) -> None:
        if self.connected:
            clients.give_back(self.client)  # emptied, and kept for the next world
        self.client = None
