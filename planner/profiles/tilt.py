"""The tilt as a function of the path parameter (sec. 5.2.2), timed by the same profile as the
translation.

The paper fits the ladle angle against the path (its Figs. 9-10) with a polynomial and lets the
translation's timing carry it: eta(t) = f(s(t)), so eta' = f'(s) v and eta'' = f''(s) v^2 + f'(s) a.
The tilt then starts and stops with the translation, and where the path is at rest so is the ladle.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial

from planner.trajectory import SegmentProfile, Trajectory


@dataclass(frozen=True)
class TiltProfile:
    poly: Polynomial  # tilt (rad) as a function of path length s (m), domain-scaled

    @classmethod
    def fit(cls, s: Sequence[float], tilt: Sequence[float], degree: int = 5) -> TiltProfile:
        """Least-squares polynomial of `degree` through (s, tilt) samples (in a scaled variable:
        well conditioned)."""
        s_arr, t_arr = np.asarray(s, dtype=float), np.asarray(tilt, dtype=float)
        if s_arr.shape != t_arr.shape or s_arr.ndim != 1:
            raise ValueError(f"s {s_arr.shape} and tilt {t_arr.shape}: must be equal 1-D")
        if not (0 <= degree < s_arr.size):
            raise ValueError(
                f"degree = {degree}: must be in [0, {s_arr.size - 1}] (one less than the samples)"
            )
        return cls(Polynomial.fit(s_arr, t_arr, degree))

    def along(
        self, s: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(tilt, rate, acceleration) for path position, speed and acceleration samples (chain
        rule)."""
        d1, d2 = self.poly.deriv(1), self.poly.deriv(2)
        return self.poly(s), d1(s) * v, d2(s) * v**2 + d1(s) * a


def path_parameter(
    t: np.ndarray, profiles: Sequence[SegmentProfile], start_delay: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Arc length, speed and path acceleration along a polyline timed segment by segment (as
    polyline_trajectory)."""
    s = np.zeros_like(t, dtype=float)
    v = np.zeros_like(s)
    a = np.zeros_like(s)
    t0 = start_delay
    for prof in profiles:
        si, vi, ai = prof.evaluate(np.clip(t - t0, 0.0, prof.duration))
        active = (t >= t0) & (t < t0 + prof.duration)
        s += si
        v += np.where(active, vi, 0.0)
        a += np.where(active, ai, 0.0)
        t0 += prof.duration
    return s, v, a


def with_tilt(
    traj: Trajectory, tilt: TiltProfile, profiles: Sequence[SegmentProfile]
) -> Trajectory:
    """The trajectory with its tilt (about +y) set from the path parameter."""
    s, v, a = path_parameter(traj.t, profiles, traj.motion_start)
    eta, rate, acc = tilt.along(s, v, a)
    return dataclasses.replace(traj, tilt=eta, tilt_rate=rate, tilt_acceleration=acc)
