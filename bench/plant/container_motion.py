"""The container's actual motion, read from PyBullet every physics step, for the liquid plant.

PyBullet gives the link's world velocity and angular velocity (of its centre of mass); the container frame's
velocity is v_com + omega x (p_frame - p_com). Accelerations are velocity differences over a window of
`window` physics steps. Why a window: a CSP drive that interpolates linearly within its cycle moves at constant
velocity inside the cycle and steps the velocity at the cycle boundary, so the one-step difference is a train
of spikes (4x the mean at a 4 ms cycle). Averaged over one control cycle the acceleration is the smooth mean
the liquid responds to: the window delays it by (window - 1)/2 steps (1.5 ms at 1 kHz) and attenuates a 6 Hz
slosh mode's input by sinc(6 Hz x 4 ms) = 0.9996.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from robots.pybullet_quiet import pb


@dataclass
class ContainerKinematics:
    position: np.ndarray       # (3,) m, world
    rotation: np.ndarray       # (3, 3) world_from_container
    velocity: np.ndarray       # (3,) m/s, world, of the container frame's origin
    omega: np.ndarray          # (3,) rad/s, world
    acceleration: np.ndarray   # (3,) m/s^2, world, mean over the window
    alpha: np.ndarray          # (3,) rad/s^2, world, mean over the window


class ContainerMotion:
    """Reads one link of one body every `dt` and differences its velocities over `window` reads."""

    def __init__(self, client: int, body: int, link: int, dt: float, window: int = 1) -> None:
        if window < 1:
            raise ValueError(f"window = {window}: must be >= 1 read")
        self.client, self.body, self.link, self.dt = client, body, link, float(dt)
        p, rot, v, w = self._read()
        self._history: deque[tuple[np.ndarray, np.ndarray]] = deque([(v, w)] * (window + 1), maxlen=window + 1)
        self._span = window * self.dt
        self.state = ContainerKinematics(p, rot, v, w, np.zeros(3), np.zeros(3))

    def _read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        s = pb.getLinkState(self.body, self.link, computeLinkVelocity=1, computeForwardKinematics=1,
                            physicsClientId=self.client)
        (cx, cy, cz), frame, quat, (vx, vy, vz), w = s[0], s[4], s[5], s[6], s[7]
        rot = np.array(pb.getMatrixFromQuaternion(quat)).reshape(3, 3)
        rx, ry, rz = frame[0] - cx, frame[1] - cy, frame[2] - cz
        wx, wy, wz = w
        # v_com + omega x r written out on floats: numpy's per-call cost on 3-vectors is most of a read
        v = np.array([vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx])
        return np.array(frame), rot, v, np.array(w)

    def update(self, span: float | None = None) -> ContainerKinematics:
        """Call once every `dt` (after the physics step that ends it). With window 1, `span` (s) is the time
        since the last read when reads are not evenly spaced (one read per control cycle or hold)."""
        p, rot, v, w = self._read()
        self._history.append((v, w))
        v0, w0 = self._history[0]
        dt = self._span if span is None else span
        self.state = ContainerKinematics(p, rot, v, w, (v - v0) / dt, (w - w0) / dt)
        return self.state


class CycleMotion:
    """The container frame read once per control cycle, on Python floats (the arm's liquid rig).

    Same quantities as `ContainerMotion` with window 1 and the same formulas (v = v_com + omega x r, the
    acceleration as the velocity difference over the span since the last read), and the plant's inputs in the
    container frame (bench/liquid/base.py `container_inputs`): numpy's per-call cost on 3-vectors was most of
    the rig's time. `state` builds the numpy `ContainerKinematics` on demand.
    """

    def __init__(self, client: int, body: int, link: int) -> None:
        self.client, self.body, self.link = client, body, link
        self._read()
        self.acceleration = self.alpha = (0.0, 0.0, 0.0)

    def _read(self) -> None:
        s = pb.getLinkState(self.body, self.link, computeLinkVelocity=1, computeForwardKinematics=1,
                            physicsClientId=self.client)
        (cx, cy, cz), frame, quat, (vx, vy, vz), w = s[0], s[4], s[5], s[6], s[7]
        rx, ry, rz = frame[0] - cx, frame[1] - cy, frame[2] - cz
        wx, wy, wz = w
        self.position, self.omega = frame, w
        self.rotation = pb.getMatrixFromQuaternion(quat)      # row-major world_from_container, 9 floats
        self.velocity = (vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, vz + wx * ry - wy * rx)

    def update(self, span: float) -> None:
        """Read now; `span` (s) is the time since the last read."""
        v0, w0 = self.velocity, self.omega
        self._read()
        self.acceleration = tuple((a - b) / span for a, b in zip(self.velocity, v0, strict=True))
        self.alpha = tuple((a - b) / span for a, b in zip(self.omega, w0, strict=True))

    def inputs(self, g: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(specific force, omega, alpha) in the container frame: R^T (a + g e_z), R^T omega, R^T alpha."""
        r = self.rotation
        ax, ay, az = self.acceleration
        az += g

        def turn(x: float, y: float, z: float) -> tuple[float, float, float]:
            return (r[0] * x + r[3] * y + r[6] * z, r[1] * x + r[4] * y + r[7] * z, r[2] * x + r[5] * y + r[8] * z)

        return turn(ax, ay, az), turn(*self.omega), turn(*self.alpha)

    def pose_into(self, out: np.ndarray) -> None:
        """Write the container frame's 4x4 world pose into `out` (its last row untouched)."""
        out[:3, :3] = np.reshape(self.rotation, (3, 3))
        out[:3, 3] = self.position

    @property
    def state(self) -> ContainerKinematics:
        return ContainerKinematics(np.array(self.position), np.reshape(self.rotation, (3, 3)),
                                   np.array(self.velocity), np.array(self.omega), np.array(self.acceleration),
                                   np.array(self.alpha))
