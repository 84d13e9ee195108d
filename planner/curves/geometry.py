"""A carried frame's path as the whole-path timing planner sees it: X(s), its tilt gamma(s), and the
robot's axes along it, each with its first two derivatives in the path coordinate s.

Why one object: the min-time planner (`min_time_path`) and its bounds need the same geometry at
arbitrary s (on a guessed schedule, also a little beyond the ends), and the finished plan must
become the bench's `Trajectory` by the same chain rule (p' = X'(s) v, p'' = X''(s) v^2 + X'(s) a;
the tilt the same way), so that what was planned is what is streamed.

The plane XZ of the path is embedded in 3D as (x, y0, z) + origin; the tilt is about +y (the bench's
`Trajectory.tilt`). `AxisMap` samples the robot's IK along the path once (the robot seam's
`joint_stream`) and differentiates it in s by an interpolating quintic spline: q'(s), q''(s) for the
actuator limits
  q_dot = q'(s) v,   q_ddot = q'(s) a + q''(s) v^2.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import make_interp_spline

from planner.curves.plane import PlaneCurve
from planner.trajectory import SegmentProfile, Trajectory

CURVATURE_SAMPLES = 8001
TiltFn = Callable[
    [np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]
]  # s -> (gamma, gamma', gamma'')


@dataclass(frozen=True)
class PathGeometry:
    curve: PlaneCurve  # xz(s), with X' and X''
    origin: np.ndarray  # (3,) m: where the curve's (0, 0) sits in the world (y taken from here)
    tilt: TiltFn | None = None  # None: the carried frame stays upright
    name: str = "path"

    @property
    def length(self) -> float:
        return float(self.curve.length)

    def at(self, s: np.ndarray) -> tuple[np.ndarray, ...]:
        """(X, X', X'') each (n, 2) and (gamma, gamma', gamma'') each (n,) at path coordinates s."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        x, d1, d2 = self.curve.geometry(s)
        if self.tilt is None:
            z = np.zeros(s.size)
            return x, d1, d2, z, z.copy(), z.copy()
        g, g1, g2 = self.tilt(np.clip(s, 0.0, self.length))
        outside = (s < 0.0) | (
            s > self.length
        )  # beyond the ends the tilt is held (as the curve's tangent is)
        return (
            x,
            d1,
            d2,
            np.asarray(g, float),
            np.where(outside, 0.0, g1),
            np.where(outside, 0.0, g2),
        )

    @functools.cached_property
    def curvature_grid(self) -> tuple[np.ndarray, np.ndarray]:
        """(s, kappa) on CURVATURE_SAMPLES points of the path, once: the planner's speed cap
        looks it up in every LP it builds."""
        grid = np.linspace(0.0, self.length, CURVATURE_SAMPLES)
        return grid, self.curvature(grid)

    def curvature(self, s: np.ndarray) -> np.ndarray:
        """|X' x X''| / |X'|^3 (1/m)."""
        _, d1, d2, *_ = self.at(s)
        return np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3

    def embed(self, xz: np.ndarray) -> np.ndarray:
        """World points (n, 3) of curve points (n, 2)."""
        return _vec(xz) + self.origin

    def motion(self, s: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, ...]:
        """(position, velocity, acceleration) (n, 3) and (tilt, rate, acceleration) (n,) by the
        chain rule."""
        x, d1, d2, g, g1, g2 = self.at(s)
        vel = d1 * v[:, None]
        acc = d2 * (v**2)[:, None] + d1 * a[:, None]
        return self.embed(x), _vec(vel), _vec(acc), g, g1 * v, g2 * v**2 + g1 * a

    def trajectory(
        self, profile: SegmentProfile, dt: float, duration: float, start_delay: float = 0.0
    ) -> Trajectory:
        """The carried frame's `Trajectory` on a grid of step dt from 0 to `duration` (rest
        before and after)."""
        if not dt > 0.0:
            raise ValueError(f"dt = {dt}: must be > 0 s")
        arrival = start_delay + profile.duration
        if duration < arrival - 1e-12:
            raise ValueError(
                f"duration = {duration:g} s: the plan needs start delay + motion = {arrival:.3f} s"
            )
        n = int(round(duration / dt)) + 1
        t = np.arange(n) * dt
        s, v, a = profile.evaluate(np.clip(t - start_delay, 0.0, profile.duration))
        moving = (t >= start_delay) & (t < arrival)
        v, a = np.where(moving, v, 0.0), np.where(moving, a, 0.0)
        s = np.clip(s, 0.0, self.length)
        pos, vel, acc, g, gd, gdd = self.motion(s, v, a)
        return Trajectory(
            t=t,
            position=pos,
            velocity=vel,
            acceleration=acc,
            tilt=g,
            tilt_rate=gd,
            tilt_acceleration=gdd,
            segment=np.where(moving, 0, -1),
            motion_start=start_delay,
            arrival=arrival,
        )


@dataclass(frozen=True)
class AxisMap:
    """q(s) of every axis along the path and its s-derivatives, with the axes' speed and
    acceleration limits."""

    names: tuple[str, ...]
    s: np.ndarray  # (n,) m: the sampled path coordinates
    q: np.ndarray  # (n, k) axis positions
    qd_max: np.ndarray  # (k,) unit/s
    qdd_max: np.ndarray  # (k,) unit/s^2
    spline: object  # s -> q, quintic interpolating spline

    @classmethod
    def of_robot(cls, robot, geom: PathGeometry, samples: int = 301) -> AxisMap:
        """The robot's IK (its `joint_stream`, limits and interlocks included) at `samples` path
        points."""
        s = np.linspace(0.0, geom.length, samples)
        x, _, _, g, _, _ = geom.at(s)
        q = np.asarray(robot.joint_stream(s, geom.embed(x), g), dtype=float)
        axes = robot.axes
        return cls(
            tuple(a.name for a in axes),
            s,
            q,
            np.array([a.max_velocity for a in axes], float),
            np.array([a.max_acceleration for a in axes], float),
            make_interp_spline(s, q, k=5),
        )

    def derivatives(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q'(s), q''(s)) each (n, k); held at the ends' values beyond [0, L]."""
        c = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), self.s[0], self.s[-1])
        return self.spline(c, 1), self.spline(c, 2)

    def rates(self, s: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Axis speeds and accelerations (n, k) along a motion s(t), v(t), a(t) (chain rule)."""
        d1, d2 = self.derivatives(s)
        return d1 * v[:, None], d1 * a[:, None] + d2 * (v**2)[:, None]

    def usage(self, s: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[float, float]:
        """(max |q_dot| / qd_max, max |q_ddot| / qdd_max) over the motion and the axes."""
        qd, qdd = self.rates(s, v, a)
        return float(np.max(np.abs(qd) / self.qd_max)), float(np.max(np.abs(qdd) / self.qdd_max))


def straight_geometry(length: float, angle: float, origin=(0.0, 0.0, 0.0)) -> PathGeometry:
    """One straight segment at theta_a from +x toward +z: the whole-path planner's degenerate
    case."""
    from planner.curves.plane import Polyline

    return PathGeometry(Polyline.build([length], [angle]), np.asarray(origin, float), name="line")


def _vec(xz: np.ndarray) -> np.ndarray:
    """(n, 3) world vectors of (n, 2) vectors in the path's XZ plane."""
    xz = np.atleast_2d(xz)
    return np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]])
