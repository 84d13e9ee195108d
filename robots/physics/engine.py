"""What a robot world needs of a physics engine, and nothing else: load a URDF body, drive groups of
its joints, read its links, weld two links (a closed loop), advance the clock. The robot worlds
(robots/arm/world.py, robots/upu/world.py, ...) are written against these protocols; an engine
folder implements them.

Motor gains are the engine's own: `position_control(kp, kd)` is the engine's position motor with
those gains (PyBullet: the velocity constraint kp (q* - q) / dt + kd (qd* - qd) solved each step
under the force limit).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Protocol

import numpy as np

#: a link's reading: frame origin (3), rotation world_from_link row-major (9), the frame origin's
#: velocity (3) and the angular velocity (3), all world, as Python floats (one read per cycle on the
#: hot path)
LinkReading = tuple[Sequence[float], Sequence[float], Sequence[float], Sequence[float]]


class Joints(Protocol):
    """A fixed group of a body's joints, in the group's order."""

    names: tuple[str, ...]

    def reset(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Teleport the joints (set-up only, never during a run)."""
        ...

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Actual (position, velocity)."""
        ...

    def efforts(self) -> np.ndarray:
        """The joint torques / forces the motors applied over the last step."""
        ...

    def position_control(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        forces: Sequence[float],
        kp: Sequence[float],
        kd: Sequence[float],
    ) -> None: ...

    def velocity_control(
        self, qd: Sequence[float], forces: Sequence[float], kd: Sequence[float]
    ) -> None: ...

    def release(self) -> None:
        """Motors off: the joints are free."""
        ...


class Body(Protocol):
    """One fixed-base URDF body: links and joints by their URDF names."""

    joint_names: tuple[str, ...]  # every movable joint
    link_names: tuple[str, ...]  # the root link first

    def joints(self, names: Sequence[str]) -> Joints: ...

    def link_frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (3,) and rotation (3, 3) of the link's URDF frame."""
        ...

    def link_quaternion(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (3,) and orientation quaternion (x, y, z, w) of the link's URDF frame."""
        ...

    def link_reader(self, link: str) -> Callable[[], LinkReading]: ...

    def push(self, link: str, force: Sequence[float], torque: Sequence[float]) -> None:
        """A world-frame force at the link frame's origin and a torque, for the next step only."""
        ...


class Engine(Protocol):
    physics_dt: float

    def load(self, urdf: Path, *, collisions: bool = True) -> Body:
        """The URDF as a fixed-base body: inertias from the file, no link or joint damping, every
        default motor off. `collisions=False` drops the collision shapes (a body that touches
        nothing)."""
        ...

    def weld(
        self,
        body: Body,
        parent: str,
        child: str,
        position: np.ndarray,
        quat_wxyz: np.ndarray,
        max_force: float,
    ) -> None:
        """Hold `child`'s frame at `position`, `quat_wxyz` in `parent`'s frame (a rigid loop
        closure)."""
        ...

    def advance(self, n: int) -> None:
        """n physics steps of physics_dt, in one call where the engine can."""
        ...

    def close(self) -> None:
        """Release the world (twice is safe)."""
        ...
