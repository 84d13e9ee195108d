"""A planned `Path` (xz and tilt against arc length) timed into the platform origin's `Trajectory`.

The arc length s(t) runs rest to rest along the WHOLE smooth path under one monotone unit profile
(the corrected piecewise plan or a quintic) scaled to a peak path acceleration: the GA-IPSO path has
no corners, so there is no reason to stop on it. Positions follow by the chain rule from a cubic
spline of xz(s): p' = x'(s) v, p'' = x''(s) v^2 + x'(s) a, and the tilt from the paper's polynomial
gamma(s) (sec. 5.2.2) the same way (`TiltProfile.along`). The mechanism's XZ plane is embedded in 3D
as (ox, 0, oz); the platform origin is the ladle's tilt centre o_r.

Why a smoothing spline, not an interpolating one: the path's 1 mm samples carry sub-mm kinks (the
distance observer's pushes, the resampling), which an interpolating cubic turns into curvatures of
50 1/m, i.e. 1.3 m/s^2 spikes at 0.19 m/s. A quintic smoothing spline within `SMOOTH_TOL` rms of the
samples (ends pinned by weight) has curvature < 3 1/m where the ladle moves; its largest departure
from the samples is reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline, make_splprep

from planner.paper.corrected import corrected_piecewise_unit
from planner.paper.profiles import piecewise_profile
from planner.path.curve import Path
from planner.profiles.quintic import QuinticRestToRest
from planner.profiles.tilt import TiltProfile
from planner.trajectory import SegmentProfile, Trajectory

TIMINGS = ("paper_piecewise_corrected", "quintic")
SMOOTH_TOL = 1e-4  # m rms: a tenth of the path's 1 mm grid
END_WEIGHT = 1e3  # start and goal: met to < 1 nm


def arc_profile(length: float, peak_acceleration: float, method: str) -> SegmentProfile:
    """Rest-to-rest s(t) over `length` whose peak |s''| is `peak_acceleration`."""
    if method == "quintic":
        return QuinticRestToRest.from_peak_acceleration(length, peak_acceleration)
    if method == "paper_piecewise_corrected":
        return piecewise_profile(length, peak_acceleration, corrected_piecewise_unit())
    raise ValueError(f"timing = {method!r}: must be one of {', '.join(TIMINGS)}")


@dataclass(frozen=True)
class PathCurve:
    """xz(s) as a quintic smoothing B-spline of the path samples, and gamma(s) as the paper's
    polynomial."""

    spline: BSpline  # s (m) -> (2,) xz (m)
    tilt: TiltProfile
    length: float  # m: the path's arc length, the domain of s
    max_deviation: float  # m: largest distance of the spline from a path sample

    @classmethod
    def from_path(cls, path: Path, tilt_degree: int = 5, tol: float = SMOOTH_TOL) -> PathCurve:
        s = np.asarray(path.s, dtype=float)
        xz = np.asarray(path.xz, dtype=float)
        if s.ndim != 1 or s.size < 6 or np.any(np.diff(s) <= 0):
            raise ValueError("path.s: must be strictly increasing with at least 6 samples")
        w = np.ones(s.size)
        w[[0, -1]] = END_WEIGHT
        spline, _ = make_splprep(xz.T, u=s, w=w, k=5, s=s.size * tol**2)
        dev = float(np.max(np.linalg.norm(spline(s).T - xz, axis=1)))
        return cls(
            spline, TiltProfile.fit(s, path.tilt, min(tilt_degree, s.size - 1)), float(s[-1]), dev
        )

    def along(self, s: np.ndarray, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, ...]:
        """(position, velocity, acceleration) (N, 3) and (tilt, rate, acceleration) (N,) by the
        chain rule."""
        x, d1, d2 = (self.spline(s, k).T for k in range(3))
        xz_v = d1 * v[:, None]
        xz_a = d2 * (v**2)[:, None] + d1 * a[:, None]

        def embed(m: np.ndarray) -> np.ndarray:
            return np.column_stack([m[:, 0], np.zeros(len(m)), m[:, 1]])

        g, gd, gdd = self.tilt.along(s, v, a)
        return embed(x), embed(xz_v), embed(xz_a), g, gd, gdd


def time_path(
    path: Path,
    *,
    peak_acceleration: float,
    dt: float,
    duration: float,
    start_delay: float = 0.0,
    method: str = "paper_piecewise_corrected",
    tilt_degree: int = 5,
) -> Trajectory:
    """The platform origin's trajectory on a grid of step `dt` from 0 to `duration` (rest before
    and after)."""
    if dt <= 0.0:
        raise ValueError(f"dt = {dt}: must be > 0 s")
    curve = PathCurve.from_path(path, tilt_degree)
    prof = arc_profile(curve.length, peak_acceleration, method)
    arrival = start_delay + prof.duration
    if duration < arrival - 1e-12:
        raise ValueError(
            f"duration = {duration:g} s: the {method} timing at {peak_acceleration:g} m/s^2 needs "
            f"start delay + motion = {arrival:.3f} s"
        )
    n = int(round(duration / dt)) + 1
    t = np.arange(n) * dt
    local = np.clip(t - start_delay, 0.0, prof.duration)
    s, v, a = prof.evaluate(local)
    moving = (t >= start_delay) & (t < arrival)
    v, a = np.where(moving, v, 0.0), np.where(moving, a, 0.0)
    s = np.clip(
        s, 0.0, curve.length
    )  # the profile ends on L to rounding; the spline must not extrapolate
    pos, vel, acc, g, gd, gdd = curve.along(s, v, a)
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
