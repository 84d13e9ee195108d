"""Screw theory of the 4-UPU: joint twists, the legs' constraint and actuation wrenches, both
singularities.

Twists are t = (omega, v_O) and wrenches w = (f, tau_O), both about the fixed origin O; their
reciprocal product w . t = f . v_O + tau . omega is the power. A UPU leg with S_i1 // S_i5 // Y and
S_i2 // S_i4 = u_i spans rotations about Y and u_i only, so the one wrench reciprocal to its five
joints is a pure couple along n_i = Y x u_i (the direction of the leg's XZ projection): it forbids
platform rotation about n_i. Legs 1-2 share n, legs 3-4 share n, so the constraint system has rank 2
and the platform keeps (v, omega_y): 3T1R. It drops to rank 1 (a constraint singularity: the
platform gains a rotation) when the two XZ directions are parallel. The actuation wrench of a
prismatic is the force along the leg; of leg 4's base revolute, the force along u_4 through d
(reciprocal to the leg's four passive joints).
"""

from __future__ import annotations

import numpy as np

from robots.upu.geometry import GEOMETRY, UpuGeometry
from robots.upu.kinematics import as_pose, leg_joints, leg_vectors

Y = np.array([0.0, 1.0, 0.0])


def reciprocal(w: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Reciprocal product (power) of wrenches (f, tau) and twists (omega, v), broadcasting over
    leading axes."""
    return np.sum(w[..., :3] * t[..., 3:] + w[..., 3:] * t[..., :3], axis=-1)


def _line(direction: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Zero-pitch screw (unit twist of a revolute, or unit force) on the line through point."""
    return np.concatenate([direction, np.cross(point, direction)], axis=-1)


def platform_points_world(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """a, b, c, d in O-XYZ, shape (..., 4, 3)."""
    return geo.base_points + leg_vectors(pose, geo)


def joint_screws(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Unit twists of the five joints of every leg, shape (..., 4, 5, 6), from the leg's own
    joint values."""
    q = as_pose(pose)
    j = leg_joints(q, geo)
    t1 = j[..., 0]
    u = np.stack([np.cos(t1), np.zeros_like(t1), -np.sin(t1)], axis=-1)  # R_y(theta1) x
    legs = leg_vectors(q, geo)
    s = legs / np.linalg.norm(legs, axis=-1, keepdims=True)
    base = np.broadcast_to(geo.base_points, legs.shape)
    tip = base + legs
    yy = np.broadcast_to(Y, legs.shape)
    prism = np.concatenate([np.zeros_like(s), s], axis=-1)
    return np.stack(
        [_line(yy, base), _line(u, base), prism, _line(u, tip), _line(yy, tip)], axis=-2
    )


def constraint_wrenches(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Unit constraint couple of every leg, shape (..., 4, 6): (0, n_i), n_i the leg's XZ
    direction."""
    legs = leg_vectors(as_pose(pose), geo)
    n = legs * np.array([1.0, 0.0, 1.0])
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    return np.concatenate([np.zeros_like(n), n], axis=-1)


def actuation_wrenches(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Actuation wrench of every actuator, shape (..., 4, 6), each scaled so that w . t is the
    actuator rate."""
    q = as_pose(pose)
    legs = leg_vectors(q, geo)
    tips = geo.base_points + legs
    s = legs[..., :3, :] / np.linalg.norm(legs[..., :3, :], axis=-1, keepdims=True)
    w_p = _line(s, tips[..., :3, :])
    screws = joint_screws(q, geo)
    u4 = screws[..., 3, 1, :3]
    w_r = _line(u4, tips[..., 3, :])
    w_r = w_r / reciprocal(w_r, screws[..., 3, 0, :])[..., None]  # unit power on the actuated joint
    return np.concatenate([w_p, w_r[..., None, :]], axis=-2)


def motion_basis(pose: np.ndarray) -> np.ndarray:
    """Platform twist per unit pose rate, shape (..., 6, 4): columns d/d(ox, oy, oz, gamma)."""
    q = as_pose(pose)
    B = np.zeros(q.shape[:-1] + (6, 4))
    B[..., 3, 0] = B[..., 4, 1] = B[..., 5, 2] = 1.0
    B[..., 1, 3] = 1.0
    o = q[..., :3]
    B[..., 3:, 3] = np.cross(o, np.broadcast_to(Y, o.shape))  # v_O = o_dot - omega x o
    return B


def screw_actuation_jacobian(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Actuator rates per unit pose rate from the wrenches, shape (..., 4, 4); equals
    actuation_jacobian."""
    columns = np.swapaxes(motion_basis(pose), -1, -2)  # (..., 4, 6): one twist per pose coordinate
    return reciprocal(actuation_wrenches(pose, geo)[..., :, None, :], columns[..., None, :, :])


def constraint_singular_values(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Singular values of the 4 x 6 constraint-wrench matrix, shape (..., 4), descending."""
    return np.linalg.svd(constraint_wrenches(pose, geo), compute_uv=False)


def constraint_rank(pose: np.ndarray, geo: UpuGeometry = GEOMETRY, tol: float = 1e-9) -> np.ndarray:
    """Rank of the legs' constraint-wrench system: 2 for 3T1R, 1 on the constraint singular set."""
    return np.sum(constraint_singular_values(pose, geo) > tol, axis=-1)


def full_screw_system(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """6 x 6 system [actuation wrenches; couples of legs 1 and 3]: singular under either kind of
    singularity."""
    W = constraint_wrenches(pose, geo)
    return np.concatenate([actuation_wrenches(pose, geo), W[..., [0, 2], :]], axis=-2)


def free_twists(pose: np.ndarray, geo: UpuGeometry = GEOMETRY, tol: float = 1e-9) -> np.ndarray:
    """Orthonormal basis of the twists reciprocal to every constraint wrench, shape (..., 6, k),
    k = 6 - rank."""
    W = constraint_wrenches(pose, geo)
    Wswap = np.concatenate(
        [W[..., 3:], W[..., :3]], axis=-1
    )  # so that Wswap @ t is the reciprocal product
    _, sv, vt = np.linalg.svd(Wswap)
    rank = int(np.sum(sv > tol))
    return np.swapaxes(vt[..., rank:, :], -1, -2)
