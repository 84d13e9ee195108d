"""The linear stage carrying the water tank, behind the robot seam (`robots.seam.Robot`).

Its one axis is the carriage's position along the rail (world x); the container frame rides on the
deck, upright. A planned container motion must therefore be a translation along x at the deck's
height: a sample off the rail's line or tilted is a `StreamError` naming its time and pose, never a
silently projected motion.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from robots.axes import AxisLimits
from robots.seam import StreamError, check_finite
from robots.stage.axes import stage_axes
from robots.stage.geometry import STAGE, StageSpec
from robots.stage.urdf import stage_urdf, write_stage_urdf
from robots.stage.world import StageWorld
from robots.tank.container import ContainerGeometry

OFF_LINE_TOLERANCE = (
    1e-9  # m, rad: how far a sample may be off the rail's line (rounding, not motion)
)


class StageRobot:
    name = "stage"
    root_frame = "base_link"
    carried_link = "container"

    def __init__(self, container: ContainerGeometry, spec: StageSpec = STAGE) -> None:
        self.container, self.spec = container, spec
        self.axes: tuple[AxisLimits, ...] = stage_axes(spec)
        mount = container.flange_to_container()
        self._deck_to_container = mount
        self.line = np.array(
            [0.0, mount[1, 3], spec.deck_height + mount[2, 3]]
        )  # container frame at q = 0

    def joint_stream(self, t: np.ndarray, position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
        position, tilt = np.asarray(position, dtype=float), np.asarray(tilt, dtype=float)
        check_finite(t, position, tilt)
        off = np.max(np.abs(position[:, 1:] - self.line[1:]), axis=1)
        bad = np.flatnonzero((off > OFF_LINE_TOLERANCE) | (np.abs(tilt) > OFF_LINE_TOLERANCE))
        if bad.size:
            k = int(bad[0])
            p = position[k]
            raise StreamError(
                f"planned pose at t = {t[k]:.4f} s (x {p[0]:.4f}, y {p[1]:.4f}, z {p[2]:.4f} m, "
                f"tilt {np.degrees(tilt[k]):.3f} deg): the stage moves the container along x only, "
                f"upright at y = {self.line[1]:.4f} m, z = {self.line[2]:.4f} m",
                k,
            )
        q = position[:, :1] - self.line[0]
        a = self.axes[0]
        out = np.flatnonzero((q[:, 0] < a.lower) | (q[:, 0] > a.upper))
        if out.size:
            k = int(out[0])
            raise StreamError(
                f"planned pose at t = {t[k]:.4f} s (x {position[k, 0]:.4f} m): carriage position "
                f"{q[k, 0]:.4f} m is outside the stroke [{a.lower:g}, {a.upper:g}] m",
                k,
            )
        return q

    def carried_pose(self, q: np.ndarray) -> np.ndarray:
        q = np.atleast_2d(np.asarray(q, dtype=float))
        return self.spec.deck(q[:, 0]) @ self._deck_to_container

    def urdf_joints(self, q: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
        return (self.spec.joint,), np.atleast_2d(np.asarray(q, dtype=float))

    def urdf_text(self) -> str:
        return stage_urdf(self.container, self.spec)

    def write_urdf(self, path: Path) -> Path:
        return write_stage_urdf(path, self.container, self.spec)

    def open_world(self, q0: np.ndarray, physics_dt: float, engine: str = "pybullet") -> StageWorld:
        with tempfile.TemporaryDirectory(prefix="pourbench-") as tmp:
            urdf = self.write_urdf(Path(tmp) / "stage.urdf")
            return StageWorld(urdf, q0, physics_dt, self.spec, engine=engine)

    def setpoint_guard(self, q0: np.ndarray) -> None:
        """The stroke and the rates say it all: no interlock beyond them."""
        return None
