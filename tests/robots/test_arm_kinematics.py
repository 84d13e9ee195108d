"""UR5e FK / analytic IK: round trips, branch count, seeding, named errors, joint paths,
singularity criteria."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robots.arm.kinematics import ArmKinematics, wrap_to_pi
from robots.arm.ur5e import UR5E
from robots.errors import JointLimitError, KinematicsError, SingularPoseError, UnreachablePoseError
from robots.tank.container import DEFAULT_CONTAINER

KIN = ArmKinematics()
GENERIC_Q = np.array(
    [
        [0.3, -1.2, 1.4, -1.0, 1.2, 0.5],
        [-2.0, -2.2, -0.8, 0.4, -1.9, 2.9],
        [1.1, -0.6, 0.9, 2.2, 0.7, -1.3],
    ]
)


def regular_configurations(n: int, seed: int = 0) -> np.ndarray:
    """Random q within the limits, at least 0.1 (|sin q3|, |sin q5|) and 0.05 m (shoulder) from
    singularities."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(KIN.lower, KIN.upper, size=(4 * n, 6))
    rho = KIN.shoulder_margin(KIN.fk(q))
    keep = (np.abs(np.sin(q[:, 4])) > 0.1) & (np.abs(np.sin(q[:, 2])) > 0.1) & (rho > 0.05)
    q = q[keep][:n]
    assert len(q) == n
    return q


def test_every_valid_solution_reproduces_the_pose():
    q = regular_configurations(2000)
    T = KIN.fk(q)
    sols, valid = KIN.ik_all(T)
    assert sols.shape == (2000, 8, 6) and valid.shape == (2000, 8)
    assert np.all(valid.sum(axis=1) >= 2)
    err = np.abs(KIN.fk(np.where(valid[..., None], sols, 0.0)) - T[:, None]).max(axis=(-1, -2))
    assert np.max(err[valid]) < 1e-9
    assert np.all(np.isnan(sols[~valid]))
    # the configuration that made the pose is one of the solutions (modulo whole turns)
    diff = np.abs(wrap_to_pi(sols - q[:, None])).max(axis=-1)
    assert np.all(np.nanmin(diff, axis=1) < 1e-9)


def test_generic_pose_has_eight_distinct_solutions():
    sols, valid = KIN.ik_all(KIN.fk(GENERIC_Q))
    assert valid.all()
    for s in sols:
        d = np.abs(wrap_to_pi(s[:, None] - s[None])).max(axis=-1)
        assert np.all(d[~np.eye(8, dtype=bool)] > 1e-3)


def test_ik_seeded_with_the_original_returns_it_exactly():
    q = regular_configurations(300, seed=1)
    for qi, Ti in zip(q, KIN.fk(q), strict=True):
        np.testing.assert_allclose(
            KIN.ik(Ti, qi), qi, atol=1e-9
        )  # whole turns included: q may be beyond pi


def test_ik_picks_the_solution_nearest_the_seed():
    q = GENERIC_Q[0]
    sols, _ = KIN.ik_all(KIN.fk(q))
    for s in sols:
        got = KIN.ik(KIN.fk(q), s + 0.05)
        np.testing.assert_allclose(wrap_to_pi(got - s), 0.0, atol=1e-9)


def test_fk_is_ur_home_pose():
    # all joints at zero: arm stretched along -x of the base, flange axis along -y (UR's DH zero
    # pose)
    T = KIN.fk(np.zeros(6))
    np.testing.assert_allclose(
        T[:3, 3], [-0.425 - 0.3922, -0.1333 - 0.0996, 0.1625 - 0.0997], atol=1e-12
    )
    np.testing.assert_allclose(T[:3, 2], [0.0, -1.0, 0.0], atol=1e-12)


def test_jacobian_matches_finite_differences_and_the_singularity_factors():
    q = regular_configurations(50, seed=2)
    J = KIN.jacobian(q)
    h = 1e-6
    for k in range(6):
        dq = np.zeros(6)
        dq[k] = h
        dp = (KIN.fk(q + dq)[:, :3, 3] - KIN.fk(q - dq)[:, :3, 3]) / (2 * h)
        np.testing.assert_allclose(J[:, :3, k], dp, atol=1e-8)
    rho = KIN.shoulder_margin(KIN.fk(q))
    expected = np.abs(KIN.a2 * KIN.a3 * np.sin(q[:, 2]) * np.sin(q[:, 4]) * rho)
    np.testing.assert_allclose(np.abs(np.linalg.det(J)), expected, rtol=1e-9)


def test_out_of_reach_raises_unreachable():
    T = np.eye(4)
    T[:3, 3] = [1.2, 0.3, 0.4]  # beyond the stretched arm
    with pytest.raises(UnreachablePoseError, match="out of reach"):
        KIN.ik(T, np.zeros(6))
    T[:3, 3] = [0.0, 0.05, 0.5]  # wrist centre inside the d4 cylinder around joint 1
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    with pytest.raises(UnreachablePoseError):
        KIN.ik(T, np.zeros(6))


def test_wrist_singular_pose_raises_singular():
    q = GENERIC_Q[0].copy()
    q[4] = 0.0
    with pytest.raises(SingularPoseError, match="singularity"):
        KIN.ik(KIN.fk(q), q)


def test_shoulder_singular_pose_raises_singular_and_is_singular():
    # move the wrist centre p05 onto the cylinder of radius d4 around joint 1, keeping the
    # orientation
    T = KIN.fk(GENERIC_Q[0])
    p05 = T[:3, 3] - KIN.d6 * T[:3, 2]
    u = p05[:2] / np.linalg.norm(p05[:2])
    T[:3, 3] = np.array([*(KIN.d4 * u), p05[2]]) + KIN.d6 * T[:3, 2]
    sols, valid = KIN.ik_all(T)
    assert valid.any()
    assert np.abs(np.linalg.det(KIN.jacobian(sols[valid]))).max() < 1e-9  # truly singular there
    with pytest.raises(SingularPoseError):
        KIN.ik(T, GENERIC_Q[0])


def test_every_solution_outside_the_limits_raises_joint_limit():
    narrow = dataclasses.replace(UR5E.joints[0], lower=-0.1, upper=0.1)
    kin = ArmKinematics(dataclasses.replace(UR5E, joints=(narrow, *UR5E.joints[1:])))
    T = KIN.fk(GENERIC_Q[0])
    sols, valid = kin.ik_all(T)
    assert np.all(np.abs(wrap_to_pi(sols[valid, 0])) > 0.1)  # precondition: no shoulder root fits
    KIN.ik(T, np.zeros(6))  # reachable and regular with the datasheet limits
    with pytest.raises(JointLimitError, match="joint limit"):
        kin.ik(T, np.zeros(6))


def _line(T0: np.ndarray, direction, length: float, n: int) -> np.ndarray:
    Ts = np.repeat(T0[None], n, axis=0)
    Ts[:, :3, 3] += np.linspace(0.0, length, n)[:, None] * np.asarray(direction)
    return Ts


def test_joint_path_follows_a_line_on_one_branch_continuously():
    q0 = GENERIC_Q[0]
    Ts = _line(KIN.fk(q0), [0.0, 0.1, 0.05], 1.0, 400)  # 0.11 m
    q = KIN.joint_path(Ts, q0)
    np.testing.assert_allclose(q[0], q0, atol=1e-9)
    np.testing.assert_allclose(KIN.fk(q), Ts, atol=1e-9)
    assert np.abs(np.diff(q, axis=0)).max() < 0.01


def test_joint_path_unwraps_across_pi():
    q0 = np.array([3.1, -1.2, 1.4, -1.0, 1.2, 3.1])
    T0 = KIN.fk(q0)
    Ts = np.repeat(T0[None], 200, axis=0)
    for k, a in enumerate(
        np.linspace(0.0, 0.2, 200)
    ):  # turn the flange about its own z: q6 crosses pi
        c, s = np.cos(a), np.sin(a)
        Ts[k, :3, :3] = T0[:3, :3] @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    q = KIN.joint_path(Ts, q0)
    assert q[-1, 5] > np.pi  # kept going instead of jumping to -pi
    assert np.abs(np.diff(q, axis=0)).max() < 0.01


def test_joint_path_refuses_a_wrist_singularity_on_the_way():
    qs = np.repeat(GENERIC_Q[:1], 101, axis=0)
    qs[:, 4] = np.linspace(0.3, -0.3, 101)  # q5 passes through 0
    with pytest.raises(SingularPoseError, match="path sample"):
        KIN.joint_path(KIN.fk(qs), qs[0])


def test_joint_path_refuses_a_jump():
    q0 = GENERIC_Q[0]
    Ts = _line(KIN.fk(q0), [0.0, 0.1, 0.05], 1.0, 3)  # 5.5 cm between samples
    with pytest.raises(KinematicsError, match="jumps"):
        KIN.joint_path(Ts, q0, max_step=0.05)


def test_container_and_sensor_frames_follow_the_flange():
    c = DEFAULT_CONTAINER
    q = GENERIC_Q
    F, C, S = KIN.fk(q), KIN.container_pose(q, c), KIN.sensor_poses(q, c)
    np.testing.assert_allclose(
        C[:, :3, 3], F[:, :3, 3] + c.wall_thickness * F[:, :3, 2], atol=1e-12
    )
    np.testing.assert_allclose(C[:, :3, :3], F[:, :3, :3], atol=1e-12)
    for k, sign in ((0, -1.0), (1, 1.0)):
        np.testing.assert_allclose(
            S[:, k, :3, 3], C[:, :3, 3] + sign * c.sensor_spacing / 2 * C[:, :3, 0], atol=1e-12
        )
    np.testing.assert_allclose(KIN.flange_pose_for_container(C, c), F, atol=1e-12)
