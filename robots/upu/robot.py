"""The 4-UPU pouring mechanism behind the robot seam (`robots.seam.Robot`): four actuators,
closed-form IK per planned pose, the singular band checked on the whole stream and again on every
cycle's setpoint."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from robots.axes import AxisLimits
from robots.errors import JointLimitError, KinematicsError, SingularPoseError
from robots.seam import StreamError, check_finite
from robots.upu.axes import upu_axes
from robots.upu.kinematics import forward_kinematics, inverse_kinematics, leg_joints
from robots.upu.singularity import DEFAULT_BAND, singularity_margin
from robots.upu.urdf import LEG_JOINTS, URDF_PATH
from robots.upu.world import LADLE_LINK, UpuWorld

# s the mechanism rests under gravity, holding the start pose, before the clock starts
# (robots/upu/world.py)
SETTLE = 2.0


class SingularStreamError(StreamError, SingularPoseError):
    """A planned sample inside the singular band: a stream error (time and pose named) of the
    singular kind."""


class SingularSetpointError(SingularPoseError):
    """A cycle's setpoint whose pose lies inside the singular band (or has no pose at all)."""


def check_singular_band(t: np.ndarray, pose: np.ndarray, band: float = DEFAULT_BAND) -> None:
    """The whole planned path against the singular band, before the first frame:
    SingularPoseError naming the first pose inside it (time, pose, margin)."""
    margin = singularity_margin(pose[:, 0], pose[:, 2], pose[:, 3])
    bad = np.flatnonzero(margin < band)
    if bad.size:
        k = int(bad[0])
        raise SingularStreamError(
            f"planned pose at t = {t[k]:.4f} s (ox {pose[k, 0]:.4f} m, oz {pose[k, 2]:.4f} m, "
            f"gamma {math.degrees(pose[k, 3]):.3f} deg) has singularity margin {margin[k]:.4f} "
            f"< band {band}: {bad.size} poses inside the 4-UPU singular band; nothing was sent",
            k,
        )


class SingularBandGuard:
    """Every cycle's setpoint again: its pose (forward kinematics from the last accepted one)
    must lie outside the singular band; the drivers run it after their limit checks and send
    nothing when it raises."""

    def __init__(self, start_pose: np.ndarray, band: float = DEFAULT_BAND) -> None:
        self.band = band
        self._pose = np.asarray(start_pose, dtype=float)

    def __call__(self, setpoints: np.ndarray) -> None:
        q = np.asarray(setpoints, dtype=float)
        try:
            pose = forward_kinematics(q, guess=self._pose)
        except KinematicsError as exc:
            raise SingularSetpointError(
                f"setpoint {np.round(q, 6).tolist()}: no pose ({exc})"
            ) from None
        margin = float(singularity_margin(pose[0], pose[2], pose[3]))
        if margin < self.band:
            raise SingularSetpointError(
                f"setpoint {np.round(q, 6).tolist()} is pose (ox {pose[0]:.4f} m, oz "
                f"{pose[2]:.4f} m, gamma {math.degrees(pose[3]):.3f} deg) with singularity "
                f"margin {margin:.4f} < band {self.band}: refused, nothing sent"
            )
        self._pose = pose


class UpuRobot:
    name = "upu"
    root_frame = "base"
    carried_link = LADLE_LINK

    def __init__(self, band: float = DEFAULT_BAND, settle: float = SETTLE) -> None:
        self.axes: tuple[AxisLimits, ...] = upu_axes()
        self.band = band
        self.settle = settle

    @staticmethod
    def poses(position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
        """(M, 4) platform poses [ox, oy, oz, gamma] of the tilt centre's samples."""
        return np.column_stack([position, tilt])

    def joint_stream(self, t: np.ndarray, position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
        check_finite(t, position, tilt)
        pose = self.poses(position, tilt)
        check_singular_band(t, pose, self.band)
        q = inverse_kinematics(pose, limits=False)
        out = np.flatnonzero(
            np.any(
                [(q[:, k] < a.lower) | (q[:, k] > a.upper) for k, a in enumerate(self.axes)], axis=0
            )
        )
        if out.size:
            k = int(out[0])
            try:
                inverse_kinematics(pose[k])
            except JointLimitError as exc:
                raise StreamError(
                    f"planned pose at t = {t[k]:.4f} s (ox {pose[k, 0]:.4f} m, oz {pose[k, 2]:.4f} "
                    f"m, gamma {math.degrees(pose[k, 3]):.3f} deg): {exc}",
                    k,
                ) from None
        return q

    @staticmethod
    def platform_poses(q: np.ndarray) -> np.ndarray:
        """(M, 4) platform poses for actuator rows (M, 4), each FK from the last (the assembly
        mode is kept)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        out = np.empty((len(q), 4))
        guess = None
        for k, qk in enumerate(q):
            out[k] = guess = forward_kinematics(qk, guess=guess)
        return out

    def carried_pose(self, q: np.ndarray) -> np.ndarray:
        """The ladle frame (the tilt centre, z up the ladle axis) from the actuators."""
        pose = self.platform_poses(q)
        out = np.tile(np.eye(4), (len(pose), 1, 1))
        c, s = np.cos(pose[:, 3]), np.sin(pose[:, 3])
        out[:, 0, 0], out[:, 0, 2], out[:, 2, 0], out[:, 2, 2] = c, s, -s, c
        out[:, :3, 3] = pose[:, :3]
        return out

    def urdf_joints(self, q: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
        """Every leg joint (the URDF tree's leg{i}_{r1, r2, p, r4, r5}) from the platform pose of
        each row."""
        legs = leg_joints(self.platform_poses(q))  # (M, 4, 5)
        names = tuple(f"leg{i + 1}_{jn}" for i in range(legs.shape[1]) for jn in LEG_JOINTS)
        return names, legs.reshape(len(legs), -1)

    def urdf_text(self) -> str:
        return URDF_PATH.read_text()

    def write_urdf(self, path: Path) -> Path:
        Path(path).write_text(self.urdf_text())
        return Path(path)

    def open_world(self, q0: np.ndarray, physics_dt: float, engine: str = "pybullet") -> UpuWorld:
        pose = forward_kinematics(np.asarray(q0, dtype=float))
        return UpuWorld(pose, physics_dt, settle=self.settle, engine=engine)

    def setpoint_guard(self, q0: np.ndarray) -> SingularBandGuard:
        return SingularBandGuard(forward_kinematics(np.asarray(q0, dtype=float)), self.band)
