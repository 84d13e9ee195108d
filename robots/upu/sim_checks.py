"""What the closed-loop model must show in its engine: it tracks the IK along a path, and its
mobility is 3T1R.

Both return plain numbers (SI) so the tests, the benchmark and the recording print the same
quantities.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from robots.upu.demo_path import demo_path
from robots.upu.kinematics import actuation_jacobian, inverse_kinematics
from robots.upu.model import PHYSICS_HZ, UpuSim, load


@dataclass(frozen=True)
class Tracking:
    """Worst deviations along a tracked path (m, rad)."""

    steps: int
    position: float  # |platform origin - IK pose|
    gamma: float  # |platform tilt - IK tilt|
    off_axis: float  # platform rotation about any axis but y
    loop_position: float  # worst loop-closure position mismatch
    loop_rotation: float  # worst loop-closure orientation mismatch


def track_path(
    duration: float = 10.0,
    path: Callable = demo_path,
    sim: UpuSim | None = None,
    every: int = 1,
    on_step: Callable[[UpuSim, float], None] | None = None,
) -> Tracking:
    """Drive the actuators along IK(path) at 1 kHz (targets and feed-forward rates), measure
    every `every` steps."""
    n = int(round(duration * PHYSICS_HZ))
    t = np.arange(1, n + 1) / PHYSICS_HZ
    q, qd = path(t, duration)
    a = inverse_kinematics(q)
    ad = np.einsum("nij,nj->ni", actuation_jacobian(q), qd)
    own = sim is None
    sim = load(path(np.array([0.0]), duration)[0][0]) if sim is None else sim
    worst = np.zeros(5)
    try:
        for k in range(n):
            sim.command(a[k], ad[k])
            sim.step()
            if k % every == 0 or k == n - 1:
                p, off = sim.platform_pose()
                lp, lr = sim.loop_closure_error()
                now = [np.linalg.norm(p[:3] - q[k, :3]), abs(p[3] - q[k, 3]), off, lp, lr]
                worst = np.maximum(worst, now)
            if on_step is not None:
                on_step(sim, float(t[k]))
    finally:
        if own:
            sim.close()
    return Tracking(n, *map(float, worst))


PUSHES = {
    "force_x": ((1, 0, 0), (0, 0, 0)),
    "force_y": ((0, 1, 0), (0, 0, 0)),
    "force_z": ((0, 0, 1), (0, 0, 0)),
    "torque_x": ((0, 0, 0), (1, 0, 0)),
    "torque_y": ((0, 0, 0), (0, 1, 0)),
    "torque_z": ((0, 0, 0), (0, 0, 1)),
}


def _rotation_vector(R: np.ndarray) -> np.ndarray:
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return angle * w / (2 * np.sin(angle))


def mobility_probe(
    pose: np.ndarray,
    force: float = 200.0,
    torque: float = 200.0,
    steps: int = 200,
    actuated: bool = False,
) -> dict[str, np.ndarray]:
    """Push the platform with each unit force and torque for `steps` ms, gravity off, actuators
    released (or holding, if `actuated`); return per push the platform's [dx, dy, dz, rx, ry, rz]
    (m, rad)."""
    out = {}
    for name, (f, tau) in PUSHES.items():
        with load(pose, gravity=False) as sim:
            if actuated:
                a = inverse_kinematics(pose)
            else:
                sim.release_actuators()
            o0, R0 = sim.link_frame("platform")
            for _ in range(steps):
                if actuated:
                    sim.command(a)
                sim.push(np.array(f) * force, np.array(tau) * torque)
                sim.step()
            o1, R1 = sim.link_frame("platform")
            out[name] = np.concatenate([o1 - o0, _rotation_vector(R1 @ R0.T)])
    return out
