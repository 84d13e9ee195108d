"""Forward and analytic inverse kinematics of a UR-family 6R arm (UR5e by default), plain numpy,
vectorised.

FK is the product of standard DH transforms, T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i) (UR's "DH
parameters for calculations of kinematics and dynamics" page); `fk` returns the flange pose (DH
frame 6) in the base frame.

IK is the closed-form solution for arms with three parallel middle axes and a non-spherical wrist:
K. P. Hawkins, "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10 Arms", Georgia Tech,
2013, the approach of ROS-Industrial's ur_kinematics package. A generic pose has eight solutions,
indexed ``4 * shoulder + 2 * wrist + elbow`` (each bit 0 for the "+" root, 1 for the "-" root): q1
from the wrist-centre p05, q5 from the flange z axis, q6 from the flange x/y axes, then q2, q3, q4
from the planar 3R chain.

Singularities (det J = a2 a3 s3 s5 rho, rho the horizontal distance of the wrist centre p05 from the
plane through joint 1's axis and parallel to joint 2's axis):
- wrist: |sin q5| small, joints 4 and 6 align;
- elbow: |sin q3| small, arm stretched or folded (the reach boundary);
- shoulder: rho small, the wrist centre lies on the cylinder of radius d4 around joint 1 where q1's
  two roots meet.
"""

from __future__ import annotations

import math

import numpy as np

from robots.arm.ur5e import UR5E, ArmSpec
from robots.errors import JointLimitError, KinematicsError, SingularPoseError, UnreachablePoseError
from robots.tank.container import ContainerGeometry

TWO_PI = 2.0 * math.pi
_ALPHAS_UR = (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0)
_ROOT_SLACK = 1e-9  # |cos| up to 1 + this is rounded to 1 (a pose on the boundary, not past it)


def wrap_to_pi(q: np.ndarray) -> np.ndarray:
    """Angles mapped into [-pi, pi)."""
    return (np.asarray(q) + math.pi) % TWO_PI - math.pi


def dh_transform(theta: np.ndarray, a: float, d: float, alpha: float) -> np.ndarray:
    """Standard DH transform Rz(theta) Tz(d) Tx(a) Rx(alpha) for theta of any shape -> (..., 4,
    4)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = math.cos(alpha), math.sin(alpha)
    t = np.zeros(theta.shape + (4, 4))
    t[..., 0, 0], t[..., 0, 1], t[..., 0, 2], t[..., 0, 3] = ct, -st * ca, st * sa, a * ct
    t[..., 1, 0], t[..., 1, 1], t[..., 1, 2], t[..., 1, 3] = st, ct * ca, -ct * sa, a * st
    t[..., 2, 1], t[..., 2, 2], t[..., 2, 3] = sa, ca, d
    t[..., 3, 3] = 1.0
    return t


def rigid_inverse(t: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms (..., 4, 4), using R^T instead of a general matrix inverse."""
    inv = np.zeros_like(t)
    rt = np.swapaxes(t[..., :3, :3], -1, -2)
    inv[..., :3, :3] = rt
    inv[..., :3, 3] = -np.einsum("...ij,...j->...i", rt, t[..., :3, 3])
    inv[..., 3, 3] = 1.0
    return inv


class ArmKinematics:
    """FK, all-solution IK, seeded IK and continuous joint paths, with named reach/singularity/limit
    errors.

    Tolerances: `wrist_tol` and `elbow_tol` bound |sin q5| and |sin q3|; `shoulder_tol` (m) bounds
    rho. A solution inside any band is refused by `ik` and `joint_path` as singular: joint rates
    blow up there.
    """

    def __init__(
        self,
        spec: ArmSpec = UR5E,
        *,
        wrist_tol: float = 0.02,
        elbow_tol: float = 0.02,
        shoulder_tol: float = 0.005,
    ) -> None:
        dh = spec.dh
        structural = (dh[0].a, dh[1].d, dh[2].d, dh[3].a, dh[4].a, dh[5].a)
        if any(v != 0.0 for v in structural) or any(
            not math.isclose(r.alpha, al, abs_tol=1e-12)
            for r, al in zip(dh, _ALPHAS_UR, strict=True)
        ):
            raise ValueError(
                f"{spec.name}: the analytic IK needs UR's DH structure "
                "(a1 = d2 = d3 = a4 = a5 = a6 = 0, alpha = [pi/2, 0, 0, pi/2, -pi/2, 0])"
            )
        self.spec = spec
        self.d1, self.a2, self.a3 = dh[0].d, dh[1].a, dh[2].a
        self.d4, self.d5, self.d6 = dh[3].d, dh[4].d, dh[5].d
        self.lower, self.upper = spec.lower, spec.upper
        self.wrist_tol, self.elbow_tol, self.shoulder_tol = wrist_tol, elbow_tol, shoulder_tol

    # --- forward ----------------------------------------------------------------------------------
    def fk_frames(self, q: np.ndarray) -> np.ndarray:
        """DH frames 0..6 in the base frame for q (..., 6) -> (..., 7, 4, 4); frame 6 is the
        flange."""
        q = np.asarray(q, dtype=float)
        frames = np.empty(q.shape[:-1] + (7, 4, 4))
        frames[..., 0, :, :] = np.eye(4)
        for i, row in enumerate(self.spec.dh):
            frames[..., i + 1, :, :] = frames[..., i, :, :] @ dh_transform(
                q[..., i], row.a, row.d, row.alpha
            )
        return frames

    def fk(self, q: np.ndarray) -> np.ndarray:
        """Flange pose in the base frame for q (..., 6) -> (..., 4, 4)."""
        return self.fk_frames(q)[..., 6, :, :]

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """Geometric Jacobian of the flange origin, rows (v; w) in the base frame, q (..., 6) ->
        (..., 6, 6)."""
        f = self.fk_frames(q)
        z = f[..., :6, :3, 2]
        r = f[..., 6:7, :3, 3] - f[..., :6, :3, 3]
        return np.swapaxes(np.concatenate([np.cross(z, r), z], axis=-1), -1, -2)

    def shoulder_margin(self, T: np.ndarray) -> np.ndarray:
        """rho (m): horizontal distance of the wrist centre from where q1's two roots meet; 0 is
        singular."""
        p05 = T[..., :3, 3] - self.d6 * T[..., :3, 2]
        return np.sqrt(np.maximum(p05[..., 0] ** 2 + p05[..., 1] ** 2 - self.d4**2, 0.0))

    # --- inverse ----------------------------------------------------------------------------------
    def ik_all(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All eight analytic solutions for flange poses T (..., 4, 4) -> (q (..., 8, 6) in [-pi,
        pi), valid (..., 8)).

        Invalid solutions (no real root) are NaN. Limits and singularity bands are not applied here.
        """
        T = np.asarray(T, dtype=float)
        batch = T.shape[:-2]
        T = T.reshape(-1, 4, 4)
        n = T.shape[0]
        d4, d6, a2, a3 = self.d4, self.d6, self.a2, self.a3
        rot, p = T[:, :3, :3], T[:, :3, 3]

        # q1: the wrist centre p05 lies d4 off the arm plane
        p05 = p - d6 * rot[:, :, 2]
        r = np.hypot(p05[:, 0], p05[:, 1])
        c = np.divide(d4, r, out=np.full(n, np.inf), where=r > 0)
        ok_shoulder = c <= 1.0 + _ROOT_SLACK
        phi = np.arccos(np.clip(c, -1.0, 1.0))
        psi = np.arctan2(p05[:, 1], p05[:, 0]) + math.pi / 2
        q1 = np.stack([psi + phi, psi - phi], axis=1)  # (n, 2)
        s1, c1 = np.sin(q1), np.cos(q1)

        # q5: the flange z axis seen from the arm plane; always has a root once q1 has one
        c5 = (p[:, None, 0] * s1 - p[:, None, 1] * c1 - d4) / d6
        a5 = np.arccos(np.clip(c5, -1.0, 1.0))
        q5 = np.stack([a5, -a5], axis=2)  # (n, 2, 2)
        sign5 = np.where(q5 >= 0.0, 1.0, -1.0)

        # q6 from the base x/y axes seen in the flange frame (rows of R06); arbitrary where sin q5 =
        # 0
        y6 = (-rot[:, None, 0, 1] * s1 + rot[:, None, 1, 1] * c1)[:, :, None] * sign5
        x6 = (rot[:, None, 0, 0] * s1 - rot[:, None, 1, 0] * c1)[:, :, None] * sign5
        q6 = np.arctan2(y6, x6)  # (n, 2, 2)

        # planar 3R: T14 = T01^-1 T06 (T45 T56)^-1
        dh = self.spec.dh
        t01 = dh_transform(q1, dh[0].a, dh[0].d, dh[0].alpha)
        t46 = dh_transform(q5, dh[4].a, dh[4].d, dh[4].alpha) @ dh_transform(
            q6, dh[5].a, dh[5].d, dh[5].alpha
        )
        t14 = (rigid_inverse(t01) @ T[:, None])[:, :, None] @ rigid_inverse(t46)  # (n, 2, 2, 4, 4)
        x, y = t14[..., 0, 3], t14[..., 1, 3]
        c3 = (x * x + y * y - a2 * a2 - a3 * a3) / (2.0 * a2 * a3)
        ok_elbow = np.abs(c3) <= 1.0 + _ROOT_SLACK
        a3r = np.arccos(np.clip(c3, -1.0, 1.0))
        q3 = np.stack([a3r, -a3r], axis=3)  # (n, 2, 2, 2)
        q2 = np.arctan2(y, x)[..., None] - np.arctan2(a3 * np.sin(q3), a2 + a3 * np.cos(q3))
        q234 = np.arctan2(t14[..., 1, 0], t14[..., 0, 0])[..., None]
        q4 = q234 - q2 - q3

        shape = (n, 2, 2, 2)
        sol = np.stack(
            [
                np.broadcast_to(q1[:, :, None, None], shape),
                q2,
                q3,
                q4,
                np.broadcast_to(q5[..., None], shape),
                np.broadcast_to(q6[..., None], shape),
            ],
            axis=-1,
        )
        valid = np.broadcast_to((ok_shoulder[:, None, None] & ok_elbow)[..., None], shape)
        sol = np.where(valid[..., None], wrap_to_pi(sol), np.nan)
        return sol.reshape(batch + (8, 6)), valid.reshape(batch + (8,))

    def nearest_equivalent(self, q: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """q shifted by whole turns to lie nearest ref, then into the limits if a turn can; and
        that it fits."""
        q = q + TWO_PI * np.round((ref - q) / TWO_PI)
        q = np.where(q > self.upper, q - TWO_PI, q)
        q = np.where(q < self.lower, q + TWO_PI, q)
        return q, np.all((q >= self.lower) & (q <= self.upper), axis=-1)

    def _bands(
        self, q: np.ndarray, rho: np.ndarray | float
    ) -> list[tuple[str, np.ndarray, float, str]]:
        """(name, margin, tolerance, unit) of each singularity band for solutions q (..., 6),
        pose margins rho."""
        return [
            ("wrist |sin q5|", np.abs(np.sin(q[..., 4])), self.wrist_tol, ""),
            ("elbow |sin q3|", np.abs(np.sin(q[..., 2])), self.elbow_tol, ""),
            (
                "shoulder rho",
                np.broadcast_to(np.asarray(rho, dtype=float), q.shape[:-1]),
                self.shoulder_tol,
                " m",
            ),
        ]

    def _singular(self, q: np.ndarray, rho: np.ndarray | float) -> np.ndarray:
        """Which solutions (..., 6) lie inside any singularity band."""
        return np.any([margin < tol for _, margin, tol, _ in self._bands(q, rho)], axis=0)

    def singular_bands(self, q: np.ndarray, rho: float) -> list[str]:
        """The singularity bands one solution q (6,) lies in, given its pose's shoulder margin
        rho (m)."""
        return [
            f"{name} = {float(m):.3g}{unit} < {tol}{unit}"
            for name, m, tol, unit in self._bands(q, rho)
            if m < tol
        ]

    def ik(self, T: np.ndarray, seed: np.ndarray) -> np.ndarray:
        """The solution for one flange pose T (4, 4) nearest `seed` (6,), whole turns allowed,
        limits respected.

        Raises UnreachablePoseError (no real solution), JointLimitError (every solution outside the
        joint limits) or SingularPoseError (the nearest solution lies inside a singularity band:
        rather than swap silently to a far branch, the caller chooses, with another seed).
        """
        return self._ik_with_branch(T, seed)[0]

    def _ik_with_branch(self, T: np.ndarray, seed: np.ndarray) -> tuple[np.ndarray, int]:
        T = np.asarray(T, dtype=float)
        seed = np.asarray(seed, dtype=float)
        q, valid = self.ik_all(T)
        where = f"flange position {np.round(T[:3, 3], 4).tolist()} m"
        if not valid.any():
            raise UnreachablePoseError(
                f"{where} is out of reach of {self.spec.name}: wrist centre closer than d4 = "
                f"{self.d4} m to the base axis or beyond the stretched arm (|a2| + |a3| = "
                f"{abs(self.a2) + abs(self.a3):.4f} m)"
            )
        shifted, fits = self.nearest_equivalent(np.where(valid[:, None], q, 0.0), seed)
        ok = valid & fits
        if not ok.any():
            raise JointLimitError(
                f"{where}: every solution violates a joint limit (lower "
                f"{np.round(self.lower, 4).tolist()}, upper {np.round(self.upper, 4).tolist()} rad)"
            )
        best = int(np.argmin(np.where(ok, np.linalg.norm(shifted - seed, axis=-1), np.inf)))
        bands = self.singular_bands(shifted[best], self.shoulder_margin(T))
        if bands:
            raise SingularPoseError(
                f"{where}: the solution nearest the seed, branch {best}, lies in a "
                f"singularity band: {'; '.join(bands)}"
            )
        return shifted[best], best

    def joint_path(self, Ts: np.ndarray, seed: np.ndarray, max_step: float = 0.1) -> np.ndarray:
        """Joint path (N, 6) through flange poses Ts (N, 4, 4) on the IK branch nearest `seed`,
        unwrapped.

        Raises when the branch is lost (unreachable or singular sample), leaves the limits, or any
        joint moves more than `max_step` rad between consecutive samples (sample the path more
        densely, or it crosses a branch).
        """
        Ts = np.asarray(Ts, dtype=float)
        q0, branch = self._ik_with_branch(Ts[0], seed)
        q_all, valid = self.ik_all(Ts)
        q, valid = q_all[:, branch], valid[:, branch]
        if not valid.all():
            k = int(np.argmin(valid))
            raise UnreachablePoseError(
                f"path sample {k}: IK branch {branch} has no solution (out of reach)", k
            )
        rho = self.shoulder_margin(Ts)
        singular = self._singular(q, rho)
        if singular.any():
            k = int(np.argmax(singular))
            raise SingularPoseError(
                f"path sample {k}: IK branch {branch} enters a singularity band: "
                f"{'; '.join(self.singular_bands(q[k], rho[k]))}",
                k,
            )
        q = np.unwrap(np.concatenate([q0[None], q[1:]]), axis=0)
        step = np.abs(np.diff(q, axis=0))
        if step.size and step.max() > max_step:
            k, j = np.unravel_index(int(np.argmax(step)), step.shape)
            raise KinematicsError(
                f"path sample {k + 1}: {self.spec.joint_names[j]} jumps {step[k, j]:.4f} rad "
                f"> max_step = {max_step} rad",
                int(k) + 1,
            )
        outside = (q < self.lower) | (q > self.upper)
        if outside.any():
            k, j = np.argwhere(outside)[0]
            raise JointLimitError(
                f"path sample {k}: {self.spec.joint_names[j]} = {q[k, j]:.4f} rad is outside "
                f"[{self.lower[j]:.4f}, {self.upper[j]:.4f}] rad",
                int(k),
            )
        return q

    # --- the container on the flange --------------------------------------------------------------
    def container_pose(self, q: np.ndarray, container: ContainerGeometry) -> np.ndarray:
        """Container frame (centre of the inner bottom) in the base frame, q (..., 6) -> (..., 4,
        4)."""
        return self.fk(q) @ container.flange_to_container()

    def sensor_poses(self, q: np.ndarray, container: ContainerGeometry) -> np.ndarray:
        """level_sensor_1 and level_sensor_2 in the base frame, q (..., 6) -> (..., 2, 4, 4)."""
        c = self.container_pose(q, container)[..., None, :, :]
        return c @ np.stack([container.container_to_sensor(1), container.container_to_sensor(2)])

    @staticmethod
    def flange_pose_for_container(
        T_container: np.ndarray, container: ContainerGeometry
    ) -> np.ndarray:
        """Flange poses that put the container frame at T_container (..., 4, 4)."""
        return np.asarray(T_container) @ rigid_inverse(container.flange_to_container())
