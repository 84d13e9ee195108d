"""Closed-form inverse kinematics, Newton forward kinematics and the actuation Jacobian of the
4-UPU.

Pose q = [ox, oy, oz, gamma] (m, m, m, rad), arrays of shape (..., 4); actuators a = [d1, d2, d3,
theta41] (the U-centre to U-centre lengths of legs 1-3 and the base angle of leg 4 about Y). Every
leg joint of the URDF tree is a closed function of the pose too (`leg_joints`), so the simulator can
be initialised exactly.
"""

from __future__ import annotations

import numpy as np

from robots.errors import (
    ForwardKinematicsError,
    JointLimitError,
    KinematicsError,
    UnreachablePoseError,
)
from robots.upu.geometry import ACTUATORS, GEOMETRY, STROKE, WORKSPACE, UpuGeometry

POSE_FIELDS = ("ox", "oy", "oz", "gamma")
_STROKE_LO = np.array([STROKE[n].lo for n in ACTUATORS])
_STROKE_HI = np.array([STROKE[n].hi for n in ACTUATORS])


def as_pose(pose: np.ndarray | list | tuple) -> np.ndarray:
    """A float array of shape (..., 4), finite, or KinematicsError naming the offending field."""
    q = np.asarray(pose, dtype=float)
    if q.ndim == 0 or q.shape[-1] != 4:
        raise KinematicsError(
            f"pose: shape {q.shape} must end in 4 (ox, oy, oz, gamma in m, m, m, rad)"
        )
    bad = ~np.isfinite(q)
    if bad.any():
        field = POSE_FIELDS[int(np.argwhere(bad)[0][-1])]
        raise KinematicsError(f"pose.{field}: must be finite (got {q[bad][0]})")
    return q


def check_in_workspace(pose: np.ndarray, tol: float = 1e-12) -> None:
    """Raise UnreachablePoseError naming the first field outside the paper's workspace, with its
    range."""
    q = as_pose(pose)
    for k, name in enumerate(POSE_FIELDS):
        lo, hi = WORKSPACE[name]
        v = q[..., k]
        out = (v < lo - tol) | (v > hi + tol)
        if np.any(out):
            raise UnreachablePoseError(
                f"pose.{name} = {v[out].flat[0]:.6g} outside the workspace [{lo:.6g}, {hi:.6g}] "
                "(SI)"
            )


def leg_vectors(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Vectors from each base U centre to its platform U centre, shape (..., 4, 3), in O-XYZ."""
    q = np.asarray(pose, dtype=float)
    c, s = np.cos(q[..., 3:4]), np.sin(q[..., 3:4])
    px, py = geo.platform_points[:, 0], geo.platform_points[:, 1]
    base = geo.base_points
    lx = q[..., 0:1] + c * px - base[:, 0]
    ly = q[..., 1:2] + py - base[:, 1]
    lz = q[..., 2:3] - s * px - base[:, 2]
    return np.stack([lx, ly, lz], axis=-1)


def _actuators_from_legs(legs: np.ndarray) -> np.ndarray:
    d = np.sqrt(np.sum(legs[..., :3, :] ** 2, axis=-1))
    th = np.arctan2(-legs[..., 3, 0], -legs[..., 3, 2])
    return np.concatenate([d, th[..., None]], axis=-1)


def check_strokes(actuators: np.ndarray) -> None:
    """Raise JointLimitError naming the first actuator outside its stroke (one vectorised test
    when all pass)."""
    if not np.any((actuators < _STROKE_LO) | (actuators > _STROKE_HI)):
        return
    for k, name in enumerate(ACTUATORS):
        lo, hi = STROKE[name]
        v = actuators[..., k]
        out = (v < lo) | (v > hi)
        if np.any(out):
            raise JointLimitError(
                f"{name} = {v[out].flat[0]:.6g} outside its stroke [{lo:.6g}, {hi:.6g}] (SI)"
            )


def inverse_kinematics(
    pose: np.ndarray, geo: UpuGeometry = GEOMETRY, *, limits: bool = True
) -> np.ndarray:
    """Actuator values [d1, d2, d3, theta41] for each pose, shape (..., 4); closed form,
    vectorised."""
    q = as_pose(pose)
    a = _actuators_from_legs(leg_vectors(q, geo))
    if limits:
        check_strokes(a)
    return a


def leg_joints(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """Every joint of every leg, shape (..., 4, 5): [theta1 (Y), theta2 (u), d (P), theta4 (u),
    theta5 (Y)].

    The leg direction is R_y(theta1) R_x(theta2) (0, 0, -1); the platform end must carry R_y(gamma),
    so theta4 = -theta2 and theta5 = gamma - theta1.
    """
    q = as_pose(pose)
    legs = leg_vectors(q, geo)
    d = np.linalg.norm(legs, axis=-1)
    th1 = np.arctan2(-legs[..., 0], -legs[..., 2])
    th2 = np.arcsin(np.clip(legs[..., 1] / d, -1.0, 1.0))
    th5 = q[..., 3:4] - th1
    return np.stack([th1, th2, d, -th2, th5], axis=-1)


def actuation_jacobian(pose: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """d(actuators)/d(pose), shape (..., 4, 4); rows d1, d2, d3, theta41, columns ox, oy, oz,
    gamma."""
    q = as_pose(pose)
    legs = leg_vectors(q, geo)
    c, s = np.cos(q[..., 3]), np.sin(q[..., 3])
    px = geo.platform_points[:, 0]
    # d(leg)/d(gamma) for each leg: (-s px, 0, -c px)
    dl_dg = np.stack([-s[..., None] * px, np.zeros_like(legs[..., 0]), -c[..., None] * px], axis=-1)
    J = np.empty(q.shape[:-1] + (4, 4))
    d = np.linalg.norm(legs[..., :3, :], axis=-1)
    J[..., :3, :3] = legs[..., :3, :] / d[..., None]
    J[..., :3, 3] = np.sum(legs[..., :3, :] * dl_dg[..., :3, :], axis=-1) / d
    lx, lz = legs[..., 3, 0], legs[..., 3, 2]
    rho2 = lx**2 + lz**2
    J[..., 3, 0] = lz / rho2
    J[..., 3, 1] = 0.0
    J[..., 3, 2] = -lx / rho2
    J[..., 3, 3] = (lz * dl_dg[..., 3, 0] - lx * dl_dg[..., 3, 2]) / rho2
    return J


def fk_seed(actuators: np.ndarray, geo: UpuGeometry = GEOMETRY) -> np.ndarray:
    """The working-branch pose from the actuators by geometry: Newton's initial guess.

    Legs 1-2 give oy and the XZ distance rho1 of o from the AB line; legs 3-4 share one XZ
    direction, so d3 and theta41 place c in XZ; o is where the circle |o| = rho1 meets |o - c| = f.
    The two intersections are the assembly modes; they meet where G = ox sin(gamma) + oz cos(gamma)
    = 0 (the actuation singularity), and the working one has G < 0 (o to the left of the ray O->c in
    the XZ plane).
    """
    a = np.asarray(actuators, dtype=float)
    e12 = geo.M - geo.m
    e3 = (geo.K - geo.g) / 2
    oy = (a[..., 0] ** 2 - a[..., 1] ** 2) / (4 * e12)
    rho1 = np.sqrt(np.maximum(a[..., 0] ** 2 - (oy + e12) ** 2, 0.0))
    rho3 = np.sqrt(np.maximum(a[..., 2] ** 2 - (oy - e3) ** 2, 0.0))
    cx = geo.base_points[2, 0] - rho3 * np.sin(a[..., 3])
    cz = -rho3 * np.cos(a[..., 3])
    L = np.hypot(cx, cz)
    along = (rho1**2 - geo.f**2 + L**2) / (2 * L)
    h2 = rho1**2 - along**2
    if np.any(h2 < 0):
        raise ForwardKinematicsError(
            f"forward kinematics: no assembly for actuators {a[h2 < 0][0]} "
            "(legs 1-2 and 3-4 cannot meet the platform)"
        )
    h = np.sqrt(h2)
    ux, uz = cx / L, cz / L
    ox, oz = along * ux - h * uz, along * uz + h * ux
    gamma = np.arctan2((cz - oz) / geo.f, -(cx - ox) / geo.f)
    return np.stack([ox, oy, oz, gamma], axis=-1)


def forward_kinematics(
    actuators: np.ndarray,
    guess: np.ndarray | None = None,
    geo: UpuGeometry = GEOMETRY,
    *,
    tol: float = 1e-12,
    max_iter: int = 30,
) -> np.ndarray:
    """Pose for each actuator vector by Newton on the closed-form IK, from `guess` (default:
    `fk_seed`).

    Converged means every actuator residual is below `tol` (m or rad); otherwise
    ForwardKinematicsError names the worst sample and its residual. Newton keeps the assembly mode
    nearest the guess (a previous pose is a good guess when tracking).
    """
    a = np.asarray(actuators, dtype=float)
    if a.ndim == 0 or a.shape[-1] != 4 or not np.all(np.isfinite(a)):
        raise KinematicsError(
            f"actuators: shape {a.shape} must end in 4 finite values (d1, d2, d3 in m, "
            "theta41 in rad)"
        )
    seed = fk_seed(a, geo) if guess is None else as_pose(guess)
    q = np.broadcast_to(seed, a.shape).copy()
    for it in range(max_iter + 1):
        r = _actuators_from_legs(leg_vectors(q, geo)) - a
        r[..., 3] = (r[..., 3] + np.pi) % (2 * np.pi) - np.pi
        if not r.size or np.max(np.abs(r)) < tol:
            return q
        if it == max_iter or not np.all(np.isfinite(r)):
            break
        try:
            step = np.linalg.solve(actuation_jacobian(q, geo), r[..., None])[..., 0]
        except np.linalg.LinAlgError as exc:
            raise ForwardKinematicsError(
                f"forward kinematics: singular Jacobian at pose {q} ({exc})"
            ) from exc
        # cap each Newton step at 0.1 (m or rad) so a far guess walks instead of jumping to the
        # other branch
        q = q - step * np.minimum(
            1.0, 0.1 / np.maximum(np.max(np.abs(step), axis=-1, keepdims=True), 1e-300)
        )
    r = np.abs(_actuators_from_legs(leg_vectors(q, geo)) - a)
    worst = np.unravel_index(int(np.nanargmax(np.where(np.isfinite(r), r, np.inf))), r.shape)
    raise ForwardKinematicsError(
        f"forward kinematics did not converge in {max_iter} Newton steps: residual of "
        f"{ACTUATORS[worst[-1]]} at sample {worst[:-1]} is {r[worst]:.3g} > bound {tol:g}"
    )
