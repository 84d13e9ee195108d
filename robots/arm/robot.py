"""The UR5e carrying the sensorised water-tank container, behind the robot seam
(`robots.seam.Robot`).

The planned motion is the container frame's (its inner bottom centre); the joint stream is the
analytic IK of the flange pose that puts the container there, on one branch from `ik_seed`, so the
six axes never jump.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from robots.arm.axes import arm_axes
from robots.arm.kinematics import ArmKinematics
from robots.arm.urdf import arm_urdf, write_arm_urdf
from robots.arm.world import ArmWorld
from robots.axes import AxisLimits
from robots.errors import KinematicsError
from robots.seam import check_finite, stream_error
from robots.tank.container import ContainerGeometry


def container_poses(position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
    """(M, 4, 4) container frames at `position`, tilted by `tilt` about world y (0: upright, its
    x, the sensor diameter, along world x)."""
    n = len(position)
    T = np.tile(np.eye(4), (n, 1, 1))
    c, s = np.cos(tilt), np.sin(tilt)
    T[:, 0, 0], T[:, 0, 2], T[:, 2, 0], T[:, 2, 2] = c, s, -s, c
    T[:, :3, 3] = position
    return T


class ArmRobot:
    name = "arm"
    root_frame = "base_link"
    carried_link = "container"

    def __init__(self, container: ContainerGeometry, ik_seed: np.ndarray) -> None:
        self.container = container
        self.ik_seed = np.asarray(ik_seed, dtype=float)
        self.kinematics = ArmKinematics()
        self.axes: tuple[AxisLimits, ...] = arm_axes()

    def joint_stream(self, t: np.ndarray, position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
        check_finite(t, position, tilt)
        flange = self.kinematics.flange_pose_for_container(
            container_poses(position, tilt), self.container
        )
        try:
            return self.kinematics.joint_path(flange, self.ik_seed)
        except KinematicsError as exc:
            raise stream_error(exc, t, position, tilt) from None

    def carried_pose(self, q: np.ndarray) -> np.ndarray:
        """(M, 4, 4) for axis rows (M, 6); one row (6,) gives (1, 4, 4), as every robot's."""
        return self.kinematics.container_pose(
            np.atleast_2d(np.asarray(q, dtype=float)), self.container
        )

    def urdf_joints(self, q: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
        return tuple(a.name for a in self.axes), np.asarray(q, dtype=float)

    def urdf_text(self) -> str:
        return arm_urdf(self.container)

    def write_urdf(self, path: Path) -> Path:
        return Path(write_arm_urdf(path, self.container))

    def open_world(self, q0: np.ndarray, physics_dt: float, engine: str = "pybullet") -> ArmWorld:
        with tempfile.TemporaryDirectory(prefix="pourbench-") as tmp:
            urdf = self.write_urdf(Path(tmp) / "arm.urdf")
            return ArmWorld(urdf, q0, physics_dt, engine=engine)

    def setpoint_guard(self, q0: np.ndarray) -> None:
        """The arm's axis limits say it all: no interlock beyond them."""
        return None
