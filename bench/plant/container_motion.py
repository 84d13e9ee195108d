"""The container's actual motion, read from the world every physics step (or cycle), for the liquid
plant.

The world's link reader (`robots.physics.engine.LinkReading`) gives the container frame's position,
rotation, velocity and angular velocity. Accelerations are velocity differences over a window of
`window` physics steps. Why a window: a CSP drive that interpolates linearly within its cycle moves
at constant velocity inside the cycle and steps the velocity at the cycle boundary, so the one-step
difference is a train of spikes (4x the mean at a 4 ms cycle). Averaged over one control cycle the
acceleration is the smooth mean the liquid responds to: the window delays it by (window - 1)/2 steps
(1.5 ms at 1 kHz) and attenuates a 6 Hz slosh mode's input by sinc(6 Hz x 4 ms) = 0.9996.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robots.physics.engine import LinkReading


@dataclass
class ContainerKinematics:
    position: np.ndarray  # (3,) m, world
    rotation: np.ndarray  # (3, 3) world_from_container
    velocity: np.ndarray  # (3,) m/s, world, of the container frame's origin
    omega: np.ndarray  # (3,) rad/s, world
    acceleration: np.ndarray  # (3,) m/s^2, world, mean over the window
    alpha: np.ndarray  # (3,) rad/s^2, world, mean over the window


class ContainerMotion:
    """Reads one link every `dt` and differences its velocities over `window` reads."""

    def __init__(self, read: Callable[[], LinkReading], dt: float, window: int = 1) -> None:
        if window < 1:
            raise ValueError(f"window = {window}: must be >= 1 read")
        self.read, self.dt = read, float(dt)
        p, rot, v, w = self._read()
        self._history: deque[tuple[np.ndarray, np.ndarray]] = deque(
            [(v, w)] * (window + 1), maxlen=window + 1
        )
        self._span = window * self.dt
        self.state = ContainerKinematics(p, rot, v, w, np.zeros(3), np.zeros(3))

    def _read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        frame, rot, v, w = self.read()
        return np.array(frame), np.array(rot).reshape(3, 3), np.array(v), np.array(w)

    def update(self, span: float | None = None) -> ContainerKinematics:
        """Call once every `dt` (after the physics step that ends it). With window 1, `span` (s)
        is the time since the last read when reads are not evenly spaced (one read per control
        cycle or hold)."""
        p, rot, v, w = self._read()
        self._history.append((v, w))
        v0, w0 = self._history[0]
        dt = self._span if span is None else span
        self.state = ContainerKinematics(p, rot, v, w, (v - v0) / dt, (w - w0) / dt)
        return self.state


class CycleMotion:
    """The container frame read once per control cycle, on Python floats (the arm's liquid rig).

    Same quantities as `ContainerMotion` with window 1 and the same formulas (v = v_com + omega x r,
    the acceleration as the velocity difference over the span since the last read), and the plant's
    inputs in the container frame (bench/plant/liquid/base.py `container_inputs`): numpy's per-call
    cost on 3-vectors was most of the rig's time. `state` builds the numpy `ContainerKinematics` on
    demand.
    """

    def __init__(self, read: Callable[[], LinkReading]) -> None:
        self.read = read
        self._read()
        self.acceleration = self.alpha = (0.0, 0.0, 0.0)

    def _read(self) -> None:
        # rotation: row-major world_from_container, 9 floats
        self.position, self.rotation, self.velocity, self.omega = self.read()

    def update(self, span: float) -> None:
        """Read now; `span` (s) is the time since the last read."""
        v0, w0 = self.velocity, self.omega
        self._read()
        self.acceleration = tuple((a - b) / span for a, b in zip(self.velocity, v0, strict=True))
        self.alpha = tuple((a - b) / span for a, b in zip(self.omega, w0, strict=True))

    def inputs(self, g: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(specific force, omega, alpha) in the container frame: R^T (a + g e_z), R^T omega, R^T
        alpha."""
        r = self.rotation
        ax, ay, az = self.acceleration
        az += g

        def turn(x: float, y: float, z: float) -> tuple[float, float, float]:
            return (
                r[0] * x + r[3] * y + r[6] * z,
                r[1] * x + r[4] * y + r[7] * z,
                r[2] * x + r[5] * y + r[8] * z,
            )

        return turn(ax, ay, az), turn(*self.omega), turn(*self.alpha)

    def pose_into(self, out: np.ndarray) -> None:
        """Write the container frame's 4x4 world pose into `out` (its last row untouched)."""
        out[:3, :3] = np.reshape(self.rotation, (3, 3))
        out[:3, 3] = self.position

    @property
    def state(self) -> ContainerKinematics:
        return ContainerKinematics(
            np.array(self.position),
            np.reshape(self.rotation, (3, 3)),
            np.array(self.velocity),
            np.array(self.omega),
            np.array(self.acceleration),
            np.array(self.alpha),
        )
