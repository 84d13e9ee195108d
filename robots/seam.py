"""The robot seam: what a bench run needs of a robot, and nothing else.

A run hands the planner's sampled motion of the carried frame (the container's bottom centre for the
arm, the ladle's tilt centre for the 4-UPU) to `joint_stream`, checks the whole stream against
`axes`, gives the drivers `setpoint_guard()` to check every cycle again, and builds the physics
world with `open_world`. A master that has only the bus (remote drives) turns actual axis positions
back into the carried frame with `carried_pose`. Both robots implement it:
`robots.arm.robot.ArmRobot` (UR5e + water-tank container) and `robots.upu.robot.UpuRobot` (4-UPU +
ladle).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Protocol

import numpy as np

from robots.axes import AxisLimits
from robots.errors import KinematicsError
from robots.physics.engine import LinkReading


class SetpointGuard(Protocol):
    """A per-cycle interlock the drivers run after their limit checks (e.g. the 4-UPU's singular
    band)."""

    def __call__(self, setpoints: np.ndarray) -> None:
        """Raise a `KinematicsError` naming why `setpoints` must not be sent (the drivers report
        it as a setpoint refusal and send nothing)."""
        ...


class RobotWorld(Protocol):
    """The robot's physics world as a `drivers.plant.JointPlant`, with observers riding on its
    clock. Bench code reads the world through this alone (never an engine's ids or calls:
    robots/physics/)."""

    observers: list
    physics_dt: float
    time: float
    steps: int

    def carried_frame(self) -> np.ndarray:
        """(4, 4) world transform of the carried frame, from the engine (the actual motion)."""
        ...

    def link_reader(self, link: str) -> Callable[[], LinkReading]:
        """A zero-argument read of a link's frame and velocities, cheap enough for every physics
        step."""
        ...

    def joint_values(self) -> dict[str, float]:
        """Every moving URDF joint's actual value (a closed-loop mechanism's passive joints too)."""
        ...

    def axis_efforts(self) -> np.ndarray:
        """(n_axes,) the force (N) or torque (N m) each axis's motor applied over the last physics
        step, in node order: in a cycle of constant target velocity, the load it holds against
        (gravity, the motion's inertia)."""
        ...

    def close(self) -> None: ...


class Robot(Protocol):
    name: str  # the scenario's `robot` value
    axes: tuple[AxisLimits, ...]  # one per drive, in node order
    root_frame: str  # URDF root link
    carried_link: str  # URDF link of the carried frame

    def joint_stream(self, t: np.ndarray, position: np.ndarray, tilt: np.ndarray) -> np.ndarray:
        """(M, n_axes) axis positions for the carried frame's samples (IK per sample);
        `StreamError` names the time and pose of the first sample that fails."""
        ...

    def carried_pose(self, q: np.ndarray) -> np.ndarray:
        """(M, 4, 4) carried frame for axis positions (M, n_axes) (forward kinematics)."""
        ...

    def urdf_joints(self, q: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
        """Every moving URDF joint's name and its values (M, J) for axis positions (M, n_axes):
        what a recording animates (a closed-loop mechanism's passive joints too)."""
        ...

    def urdf_text(self) -> str: ...

    def write_urdf(self, path: Path) -> Path: ...

    def open_world(self, q0: np.ndarray, physics_dt: float, engine: str = "pybullet") -> RobotWorld:
        """The physics world at rest at axis positions `q0`, in the named engine
        (`robots.physics.ENGINES`)."""
        ...

    def setpoint_guard(self, q0: np.ndarray) -> SetpointGuard | None:
        """The per-cycle interlock for a stream starting at `q0`, or None when the axis limits
        say it all."""
        ...


class StreamError(KinematicsError):
    """A planned sample the robot's IK cannot turn into axis positions; names its time and pose."""


def stream_error(
    exc: KinematicsError, t: np.ndarray, position: np.ndarray, tilt: np.ndarray
) -> StreamError:
    """Re-raise a kinematic failure of sample `exc.sample` (if known) with the sample's time and
    pose."""
    k = getattr(exc, "sample", None)
    if k is None:
        return StreamError(f"joint stream: {exc}")
    p = position[k]
    return StreamError(
        f"planned pose at t = {t[k]:.4f} s (x {p[0]:.4f}, y {p[1]:.4f}, z {p[2]:.4f} m, tilt "
        f"{np.degrees(tilt[k]):.3f} deg): {exc}",
        k,
    )


def check_finite(t: np.ndarray, position: np.ndarray, tilt: np.ndarray) -> None:
    """A planned sample with a NaN or infinite coordinate is no pose at all: `StreamError` naming
    its time (NaN compares False with every bound, so the range checks downstream would let it
    through)."""
    ok = np.all(np.isfinite(position), axis=1) & np.isfinite(tilt)
    bad = np.flatnonzero(~ok)
    if bad.size:
        k = int(bad[0])
        raise StreamError(
            f"planned pose at t = {t[k]:.4f} s: position {np.asarray(position[k]).tolist()} m, "
            f"tilt {float(tilt[k])} rad: every coordinate must be finite",
            k,
        )
