"""4-UPU kinematics: IK/FK round trip, Jacobian against finite differences, joint chain closes,
named errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robots.errors import (
    ForwardKinematicsError,
    JointLimitError,
    KinematicsError,
    UnreachablePoseError,
)
from robots.upu.geometry import GEOMETRY, WORKSPACE
from robots.upu.kinematics import (
    actuation_jacobian,
    check_in_workspace,
    fk_seed,
    forward_kinematics,
    inverse_kinematics,
    leg_joints,
    leg_vectors,
)

LO = np.array([WORKSPACE[k].lo for k in WORKSPACE.fields])
HI = np.array([WORKSPACE[k].hi for k in WORKSPACE.fields])


def random_poses(n: int, seed: int = 0) -> np.ndarray:
    return LO + (HI - LO) * np.random.default_rng(seed).random((n, 4))


def corners() -> np.ndarray:
    return np.array(np.meshgrid(*zip(LO, HI, strict=True), indexing="ij")).reshape(4, -1).T


def test_ik_then_fk_returns_the_pose() -> None:
    q = np.vstack([random_poses(20000), corners()])
    back = forward_kinematics(inverse_kinematics(q))
    assert np.max(np.abs(back - q)) < 1e-9


def test_fk_from_a_far_guess_still_finds_the_working_branch() -> None:
    q = random_poses(2000, seed=1)
    back = forward_kinematics(inverse_kinematics(q), guess=WORKSPACE.centre)
    assert np.max(np.abs(back - q)) < 1e-9


@settings(max_examples=60, deadline=None)
@given(st.tuples(*[st.floats(float(lo), float(hi)) for lo, hi in zip(LO, HI, strict=True)]))
def test_fk_seed_is_the_exact_working_branch(pose: tuple[float, ...]) -> None:
    q = np.array(pose)
    assert np.max(np.abs(fk_seed(inverse_kinematics(q)) - q)) < 1e-9


def test_jacobian_equals_central_differences() -> None:
    q = np.vstack([random_poses(300, seed=2), corners()])
    h = 1e-6
    fd = np.stack(
        [
            (
                inverse_kinematics(q + h * e, limits=False)
                - inverse_kinematics(q - h * e, limits=False)
            )
            / (2 * h)
            for e in np.eye(4)
        ],
        axis=-1,
    )
    assert np.max(np.abs(actuation_jacobian(q) - fd)) < 1e-6


def _rot(axis: str, t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return {
        "x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
    }[axis]


def test_leg_joint_chains_reach_the_platform_with_its_orientation() -> None:
    for q in random_poses(50, seed=3):
        joints = leg_joints(q)
        for i in range(4):
            t1, t2, d, t4, t5 = joints[i]
            R12 = _rot("y", t1) @ _rot("x", t2)
            tip = GEOMETRY.base_points[i] + R12 @ np.array([0.0, 0.0, -d])
            assert np.allclose(tip - GEOMETRY.base_points[i], leg_vectors(q)[i], atol=1e-12)
            assert np.allclose(R12 @ _rot("x", t4) @ _rot("y", t5), _rot("y", q[3]), atol=1e-12)


def test_bad_input_raises_named_errors() -> None:
    with pytest.raises(KinematicsError, match="pose.oz: must be finite"):
        inverse_kinematics([-0.1, 0.0, np.nan, 0.0])
    with pytest.raises(KinematicsError, match="must end in 4"):
        inverse_kinematics([0.0, 0.0, 0.0])
    with pytest.raises(
        UnreachablePoseError, match=r"pose.gamma = 1.22173 outside the workspace \[-0.48"
    ):
        check_in_workspace([-0.1, 0.0, -0.6, np.radians(70)])
    with pytest.raises(JointLimitError, match=r"leg1_p = .* outside its stroke \[0.38, 0.89\]"):
        inverse_kinematics([-0.1, 0.0, -1.2, 0.0])
    check_in_workspace(random_poses(100))


def test_fk_fails_with_a_named_error_when_legs_cannot_meet() -> None:
    a = inverse_kinematics(WORKSPACE.centre)
    with pytest.raises(ForwardKinematicsError, match="no assembly"):
        forward_kinematics(a * np.array([1.0, 1.0, 3.0, 1.0]))
    with pytest.raises(ForwardKinematicsError, match="did not converge"):
        forward_kinematics(a, max_iter=0, guess=WORKSPACE.centre + 0.01)
