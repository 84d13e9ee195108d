"""The arm in PyBullet: names, masses, link frames equal to our FK, motors off until commanded,
and tracking of a straight container move at 1 kHz in position control with gravity and the
water's mass on the flange."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from planner.profiles.quintic import QuinticRestToRest
from robots.arm.body import PHYSICS_STEP, ArmBody
from robots.arm.kinematics import ArmKinematics
from robots.arm.ur5e import UR5E
from robots.arm.urdf import ARM_LINKS, TOOL_LINKS
from robots.physics.pybullet.engine import PyBulletEngine
from robots.tank.container import DEFAULT_CONTAINER

KIN = ArmKinematics()


class Arm:
    """The arm body with the PyBullet ids these tests read PyBullet with."""

    def __init__(self, engine: PyBulletEngine, **kwargs) -> None:
        self.arm = ArmBody(engine, **kwargs)
        self.client, self.body = engine.client, self.arm.body.id
        self.joint_index, self.link_index = self.arm.body.joint_index, self.arm.body.link_index
        self.joint_indices = self.arm.joints.indices

    def __getattr__(self, name: str):
        return getattr(self.arm, name)


@pytest.fixture()
def arm():
    engine = PyBulletEngine(PHYSICS_STEP)
    try:
        yield Arm(engine)
    finally:
        engine.close()


def _angle(r1: np.ndarray, r2: np.ndarray) -> float:
    """Rotation angle (rad) between two rotation matrices, accurate for small angles."""
    d = r1.T @ r2
    return float(np.linalg.norm([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]]) / 2)


def test_world_and_names(arm):
    assert pb.getPhysicsEngineParameters(physicsClientId=arm.client)[
        "fixedTimeStep"
    ] == pytest.approx(1e-3)
    assert [arm.joint_index(n) for n in UR5E.joint_names] == list(range(6))
    assert arm.link_index("base_link") == -1
    assert sorted(arm.link_index(n) for n in ARM_LINKS + TOOL_LINKS) == list(range(-1, 10))
    with pytest.raises(KeyError, match="no link"):
        arm.link_index("gripper")
    for name, spec in zip(UR5E.joint_names, UR5E.joints, strict=True):
        info = pb.getJointInfo(arm.body, arm.joint_index(name), physicsClientId=arm.client)
        assert (info[8], info[9], info[10], info[11]) == pytest.approx(
            (spec.lower, spec.upper, spec.max_effort, spec.max_velocity), abs=1e-9
        )


def test_masses_come_from_the_urdf(arm):
    mass = pb.getDynamicsInfo(arm.body, arm.link_index("container"), physicsClientId=arm.client)[0]
    assert mass == pytest.approx(DEFAULT_CONTAINER.total_mass, rel=1e-9)
    upper = pb.getDynamicsInfo(arm.body, arm.link_index("upper_arm"), physicsClientId=arm.client)
    assert upper[0] == pytest.approx(8.058)
    ev = np.linalg.eigvalsh(UR5E.links[1].tensor())
    assert sorted(upper[2]) == pytest.approx(
        ev, rel=1e-6
    )  # UR's tensor, not one from the collision shapes


def test_link_frames_equal_fk(arm):
    rng = np.random.default_rng(7)
    worst_p = worst_r = 0.0
    for _ in range(100):
        q = rng.uniform(KIN.lower, KIN.upper)
        arm.reset(q)
        sensors = KIN.sensor_poses(q, DEFAULT_CONTAINER)
        expected = {
            "flange": KIN.fk(q),
            "container": KIN.container_pose(q, DEFAULT_CONTAINER),
            "level_sensor_1": sensors[0],
            "level_sensor_2": sensors[1],
        }
        for name, T in expected.items():
            got = arm.link_transform(name)
            worst_p = max(worst_p, float(np.linalg.norm(got[:3, 3] - T[:3, 3])))
            worst_r = max(worst_r, _angle(got[:3, :3], T[:3, :3]))
        np.testing.assert_allclose(arm.joint_states()[0], q, atol=1e-12)
    assert worst_p < 1e-6 and worst_r < 1e-6


def test_default_motors_are_off_until_commanded(arm):
    q0 = np.array([0.0, -1.2, 1.0, -1.4, -1.57, 0.0])
    arm.reset(q0)
    arm.step(100)
    assert (
        np.abs(arm.joint_states()[0] - q0).max() > 0.01
    )  # gravity pulls the arm: nothing holds it
    arm.reset(q0)
    arm.set_position_targets(q0)
    arm.step(100)
    assert np.abs(arm.joint_states()[0] - q0).max() < 1e-4


def test_container_tracks_a_straight_line(arm):
    """0.15 m in 1.5 s, quintic rest to rest (peak 0.19 m/s, 0.38 m/s^2), upright container, elbow
    up.

    Setpoints are sampled at the physics rate and given at the start of each step (the time the
    motor acts on); the state after the step is compared with the path one step later. Measured
    (pybullet 3.2.7): 0.005 mm during the move, 0.0014 mm at rest, tilt 6e-6 rad, peak torque 34 %
    of the datasheet (shoulder). PyBullet's motor is an ideal velocity-level constraint, so this
    checks the frames, the joint path and the timing convention, not the servo dynamics of a real
    drive.
    """
    c = DEFAULT_CONTAINER
    start = np.eye(4)
    start[:3, 3] = [0.45, 0.20, 0.35]
    direction = np.array([np.cos(1.221), 0.0, np.sin(1.221)])  # the paper's first segment angle
    profile = QuinticRestToRest(0.15, 1.5)
    t = np.arange(0.0, 1.5 + PHYSICS_STEP / 2, PHYSICS_STEP)
    s, _, _ = profile.evaluate(t)
    Tc = np.repeat(start[None], len(t), axis=0)
    Tc[:, :3, 3] += s[:, None] * direction
    q = KIN.joint_path(
        KIN.flange_pose_for_container(Tc, c), np.radians([40, -130, -90, 130, 90, 50])
    )
    qd = np.gradient(q, PHYSICS_STEP, axis=0)
    assert np.abs(qd).max() < UR5E.max_velocity.min()

    arm.reset(q[0])
    err, tilt, torque = [], [], []
    for k in range(len(t) - 1):
        arm.set_position_targets(q[k], qd[k])
        arm.step()
        got = arm.link_transform("container")
        err.append(np.linalg.norm(got[:3, 3] - Tc[k + 1, :3, 3]))
        tilt.append(_angle(got[:3, :3], Tc[k + 1, :3, :3]))
        states = pb.getJointStates(arm.body, arm.joint_indices, physicsClientId=arm.client)
        torque.append([abs(st[3]) for st in states])
    rest = []
    for _ in range(400):
        arm.set_position_targets(q[-1])
        arm.step()
        rest.append(np.linalg.norm(arm.link_transform("container")[:3, 3] - Tc[-1, :3, 3]))
    assert max(err) < 0.05e-3  # m, during the move
    assert max(rest[200:]) < 0.01e-3  # m, at rest after 0.2 s
    assert max(tilt) < 1e-4  # rad
    assert np.all(np.max(torque, axis=0) < UR5E.max_effort)


def test_without_collision_shapes_the_motion_is_bit_for_bit_the_same(tmp_path):
    """The bench's world drops the collision shapes (the arm touches nothing): same masses, same
    motion."""
    from robots.arm.urdf import DEFAULT_URDF_PATH

    q0 = np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.4])
    finals = []
    for shapes in (True, False):
        engine = PyBulletEngine(PHYSICS_STEP)
        client = engine.client
        try:
            arm = Arm(engine, urdf_path=DEFAULT_URDF_PATH, collision_shapes=shapes)
            n_shapes = sum(
                len(pb.getCollisionShapeData(arm.body, link, physicsClientId=client))
                for link in range(-1, pb.getNumJoints(arm.body, physicsClientId=client))
            )
            assert (n_shapes > 0) is shapes
            arm.reset(q0)
            for k in range(200):
                arm.set_velocity_targets(0.3 * np.sin(np.arange(6) + 0.01 * k))
                arm.step()
            arm.set_velocity_targets(
                np.zeros(6)
            )  # zero rate, full torque: then a free fall with no motors
            pb.setJointMotorControlArray(
                arm.body,
                arm.joint_indices,
                pb.VELOCITY_CONTROL,
                forces=[0.0] * 6,
                physicsClientId=client,
            )
            arm.step(200)
            finals.append(np.concatenate(arm.joint_states()))
        finally:
            engine.close()
    assert np.abs(finals[0][:6] - q0).max() > 0.1  # it did move
    np.testing.assert_array_equal(finals[0], finals[1])
