"""The `Trajectory` the planner hands to the bench: a sampled Cartesian motion of the carried frame.

Sampled on a uniform grid (the physics step) because every consumer (IK per cycle, the limit check,
the slosh models) walks it in time order; `at(t)` interpolates linearly between samples for off-grid
queries. Positions in m (world frame), tilt in rad about the world y axis, time in s.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np


class SegmentProfile(Protocol):
    """Rest-to-rest timing of one straight segment: distance along it as a function of time."""

    @property
    def length(self) -> float: ...

    @property
    def duration(self) -> float: ...

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, v, a) in m, m/s, m/s^2 at times t in [0, duration] (clamped outside)."""
        ...


@dataclass(frozen=True)
class Trajectory:
    t: np.ndarray  # (N,) s, uniform
    position: np.ndarray  # (N, 3) m
    velocity: np.ndarray  # (N, 3) m/s
    acceleration: np.ndarray  # (N, 3) m/s^2
    tilt: np.ndarray  # (N,) rad about world y
    tilt_rate: np.ndarray  # (N,) rad/s
    tilt_acceleration: np.ndarray  # (N,) rad/s^2
    segment: np.ndarray  # (N,) int: index of the segment in motion, -1 at rest
    motion_start: float  # s
    arrival: float  # s: when the carried frame comes to rest at the goal

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration at time t (linear interpolation; clamped to the
        ends)."""
        x = float(np.clip(t, self.t[0], self.t[-1]))
        cols = [
            np.array([np.interp(x, self.t, arr[:, k]) for k in range(3)])
            for arr in (self.position, self.velocity, self.acceleration)
        ]
        return cols[0], cols[1], cols[2]


def xz_direction(angle: float) -> np.ndarray:
    """Unit vector in the world XZ plane at `angle` from +X toward +Z (the paper's theta_a)."""
    return np.array([np.cos(angle), 0.0, np.sin(angle)])


def polyline_trajectory(
    start: Sequence[float],
    angles: Sequence[float],
    profiles: Sequence[SegmentProfile],
    dt: float,
    duration: float,
    start_delay: float = 0.0,
) -> Trajectory:
    """Straight segments one after the other, each timed rest to rest by its profile, then rest
    to the end."""
    if len(angles) != len(profiles):
        raise ValueError(
            f"angles ({len(angles)}) and profiles ({len(profiles)}) must have the same length"
        )
    if dt <= 0.0:
        raise ValueError(f"dt = {dt}: must be > 0")
    motion = start_delay + sum(p.duration for p in profiles)
    if duration < motion - 1e-12:
        raise ValueError(
            f"duration = {duration:g} s: must be >= start delay + motion = {motion:g} s"
        )
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    pos = np.tile(np.asarray(start, dtype=float), (n, 1))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    seg = np.full(n, -1, dtype=int)
    t0 = start_delay
    for i, (angle, prof) in enumerate(zip(angles, profiles, strict=True)):
        u = xz_direction(angle)
        local = np.clip(t - t0, 0.0, prof.duration)
        s, v, a = prof.evaluate(local)
        active = (t >= t0) & (t < t0 + prof.duration)
        pos += s[:, None] * u
        vel += np.where(active, v, 0.0)[:, None] * u
        acc += np.where(active, a, 0.0)[:, None] * u
        seg[active] = i
        t0 += prof.duration
    zeros = np.zeros(n)
    return Trajectory(
        t=t,
        position=pos,
        velocity=vel,
        acceleration=acc,
        tilt=zeros,
        tilt_rate=zeros.copy(),
        tilt_acceleration=zeros.copy(),
        segment=seg,
        motion_start=start_delay,
        arrival=motion,
    )
