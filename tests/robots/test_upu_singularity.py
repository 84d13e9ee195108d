"""4-UPU singularity: the closed forms are the screw-theory objects; sign changes; the paper's
eq. 7 reading."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from robots.errors import KinematicsError
from robots.upu.geometry import GEOMETRY, WORKSPACE
from robots.upu.kinematics import actuation_jacobian, leg_vectors
from robots.upu.paper_eq7 import eq7_determinant, eq7_factors, eq8_i_squared, paper_efg, psi_of_pose
from robots.upu.screws import (
    constraint_rank,
    constraint_wrenches,
    free_twists,
    full_screw_system,
    joint_screws,
    motion_basis,
    reciprocal,
    screw_actuation_jacobian,
)
from robots.upu.singularity import (
    DEFAULT_BAND,
    actuation_sine,
    constraint_sine,
    in_singular_band,
    singularity_function,
    singularity_margin,
)

LO = np.array([WORKSPACE[k].lo for k in WORKSPACE.fields])
HI = np.array([WORKSPACE[k].hi for k in WORKSPACE.fields])


def grid(n: int = 15) -> np.ndarray:
    axes = [np.linspace(lo, hi, n) for lo, hi in zip(LO, HI, strict=True)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)


def wide_poses(n: int = 400, seed: int = 0) -> np.ndarray:
    """Poses well beyond the workspace too, so the identities are tested where they vanish."""
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-0.6, 0.4, n),
            rng.uniform(-0.1, 0.1, n),
            rng.uniform(-1.2, -0.05, n),
            rng.uniform(-np.pi, np.pi, n),
        ]
    )


def test_constraint_couples_are_reciprocal_to_every_leg_joint() -> None:
    q = wide_poses()
    assert np.max(np.abs(reciprocal(constraint_wrenches(q)[..., None, :], joint_screws(q)))) < 1e-12


def test_screw_jacobian_equals_the_kinematic_one() -> None:
    q = wide_poses()
    assert np.max(np.abs(screw_actuation_jacobian(q) - actuation_jacobian(q))) < 1e-10


def test_actuation_determinant_is_the_closed_form() -> None:
    q = wide_poses()
    d = np.linalg.norm(leg_vectors(q), axis=-1)
    G = q[:, 0] * np.sin(q[:, 3]) + q[:, 2] * np.cos(q[:, 3])
    pred = -2 * (GEOMETRY.M - GEOMETRY.m) * GEOMETRY.f * G / (d[:, 0] * d[:, 1] * d[:, 2])
    assert np.allclose(np.linalg.det(actuation_jacobian(q)), pred, rtol=1e-9, atol=1e-12)


def test_four_prismatic_actuators_would_be_singular_everywhere() -> None:
    """Legs 3-4 sense the same (oy, XZ length) as legs 1-2: why the paper's 4th actuator is a
    rotation."""
    q = wide_poses(100)
    legs = leg_vectors(q)
    s = legs / np.linalg.norm(legs, axis=-1, keepdims=True)
    wrenches = np.concatenate([s, np.cross(GEOMETRY.base_points + legs, s)], axis=-1)
    J = np.einsum(
        "nij,njk->nik",
        np.concatenate([wrenches[..., 3:], wrenches[..., :3]], axis=-1),
        motion_basis(q),
    )
    assert np.all(np.linalg.matrix_rank(J, tol=1e-9) == 3)


def test_constraint_system_has_rank_two_and_leaves_3t1r_in_the_workspace() -> None:
    q = grid(9)
    assert np.all(constraint_rank(q) == 2)
    free = free_twists(q[123])  # (omega, v): the free motions are v_x, v_y, v_z and omega_y
    proj = free @ free.T
    assert np.allclose(proj, np.diag([0, 1, 0, 1, 1, 1]), atol=1e-12)
    assert np.all(np.abs(np.linalg.det(full_screw_system(q))) > 1e-3)


def test_workspace_is_clear_of_both_singular_sets() -> None:
    q = grid(21)
    ox, oz, g = q[:, 0], q[:, 2], q[:, 3]
    assert np.all(singularity_function(ox, oz, g) > 0)
    assert singularity_margin(ox, oz, g).min() > 0.34
    assert not in_singular_band(ox, oz, g).any()
    assert actuation_sine(ox, oz, g).min() > 0.5 and constraint_sine(ox, oz, g).min() > 0.34


def test_actuation_singularity_sign_change() -> None:
    ox, oz = -0.1, -0.6
    root = brentq(lambda g: float(actuation_sine(ox, oz, g)), -1.6, -1.2)
    assert root == pytest.approx(np.arctan2(-oz, ox) - np.pi, abs=1e-9)  # G = 0
    lo, hi = root - 1e-3, root + 1e-3
    assert singularity_function(ox, oz, lo) * singularity_function(ox, oz, hi) < 0
    dets = [np.linalg.det(actuation_jacobian([ox, 0.0, oz, g])) for g in (lo, hi)]
    assert dets[0] * dets[1] < 0
    assert singularity_margin(ox, oz, root) < 1e-9 and in_singular_band(ox, oz, root)


def test_constraint_singularity_sign_change_and_rank_drop() -> None:
    ox, g = -0.1, 0.5
    root = brentq(lambda z: float(constraint_sine(ox, z, g)), -0.3, -0.01)
    f, N = GEOMETRY.f, GEOMETRY.N
    assert root == pytest.approx(f * ox * np.sin(g) / (N - f * np.cos(g)), abs=1e-9)
    lo, hi = root - 1e-3, root + 1e-3
    assert singularity_function(ox, lo, g) * singularity_function(ox, hi, g) < 0
    assert constraint_rank([ox, 0.0, root, g]) == 1
    assert constraint_rank([ox, 0.0, lo, g]) == 2
    assert abs(np.linalg.det(full_screw_system([ox, 0.0, root, g]))) < 1e-9
    assert singularity_margin(ox, root, g) < 1e-9


def test_api_broadcasts_and_names_bad_input() -> None:
    s = singularity_function(np.array([-0.1, -0.12])[:, None], -0.6, np.array([0.0, 0.3, 0.6]))
    assert s.shape == (2, 3) and isinstance(in_singular_band(-0.1, -0.6, 0.0), np.ndarray)
    assert 0 < DEFAULT_BAND < 1
    with pytest.raises(KinematicsError, match="gamma: must be finite"):
        singularity_margin(-0.1, -0.6, np.nan)
    with pytest.raises(KinematicsError, match=r"band = 0.*\(0, 1\]"):
        in_singular_band(-0.1, -0.6, 0.0, band=0.0)


def test_paper_eq7_with_the_pose_angle_psi_is_the_model_determinant() -> None:
    q = grid(9)
    ox, oz, g = q[:, 0], q[:, 2], q[:, 3]
    q0 = q.copy()
    q0[:, 1] = 0.0
    printed = eq7_determinant(ox, oz, g, psi_of_pose(ox, oz, g))
    assert np.allclose(printed, -np.linalg.det(actuation_jacobian(q0)), rtol=1e-9)


def test_paper_eq7_factors_do_not_vanish_in_the_workspace_with_n_equal_f() -> None:
    q = grid(21)
    ox, oz, g = q[:, 0], q[:, 2], q[:, 3]
    E, F, G, H = eq7_factors(ox, oz, g)
    Fl, El = leg_vectors(np.column_stack([ox, 0 * ox, oz, g]))[:, 2, [0, 2]].T
    assert np.allclose(E, El) and np.allclose(F, Fl) and np.allclose(H, E**2 + F**2)
    assert E.max() < -0.1 and F.min() > 0.16 and G.max() < -0.24
    assert np.all(paper_efg(ox, oz, g) > 0)
    assert np.all(eq8_i_squared(ox, oz) < 0)
