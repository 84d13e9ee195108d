"""ZV and ZVD input shapers tuned to the slosh mode, and a shaped SegmentProfile.

A shaper is impulses (A_i, t_i) with sum A_i = 1; convolving a motion with it cancels the residual
vibration of a mode (w_n, zeta) (ZV), and also its first derivative in w_n (ZVD, robust to frequency
error), at the cost of T_d / 2 (ZV) or T_d (ZVD) more time. A convex combination of shifted copies:
peak |a| and |j| do not grow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.trajectory import SegmentProfile

SHAPERS = ("zv", "zvd")


@dataclass(frozen=True)
class Shaper:
    amplitudes: tuple[float, ...]
    times: tuple[float, ...]  # s

    @property
    def duration(self) -> float:
        return self.times[-1]


def shaper(kind: str, omega_n: float, zeta: float) -> Shaper:
    """ZV: [1, K]/(1+K) at [0, T_d/2]; ZVD: [1, 2K, K^2]/(1+K)^2 at [0, T_d/2, T_d]; K =
    exp(-zeta pi/sqrt(1-z^2))."""
    if kind not in SHAPERS:
        raise ValueError(f"kind = {kind!r}: must be one of {SHAPERS}")
    if not omega_n > 0.0:
        raise ValueError(f"omega_n = {omega_n} rad/s: must be > 0")
    if not 0.0 <= zeta < 1.0:
        raise ValueError(f"zeta = {zeta}: must be in [0, 1)")
    root = math.sqrt(1.0 - zeta**2)
    k = math.exp(-zeta * math.pi / root)
    half = math.pi / (omega_n * root)
    if kind == "zv":
        return Shaper((1 / (1 + k), k / (1 + k)), (0.0, half))
    d = (1 + k) ** 2
    return Shaper((1 / d, 2 * k / d, k * k / d), (0.0, half, 2 * half))


@dataclass(frozen=True)
class ShapedProfile:
    """base convolved with a shaper: s(t) = sum A_i s_base(t - t_i), the base clamped to rest
    outside [0, T]."""

    base: SegmentProfile
    shaper: Shaper

    @property
    def length(self) -> float:
        return self.base.length

    @property
    def duration(self) -> float:
        return self.base.duration + self.shaper.duration

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        s = np.zeros_like(t)
        v = np.zeros_like(t)
        a = np.zeros_like(t)
        for amp, ti in zip(self.shaper.amplitudes, self.shaper.times, strict=True):
            x = t - ti
            inside = (x > 0.0) & (x < self.base.duration)
            si, vi, ai = self.base.evaluate(x)
            s += amp * np.where(x <= 0.0, 0.0, si)
            v += amp * np.where(inside, vi, 0.0)
            a += amp * np.where(inside, ai, 0.0)
        return s, v, a


def shaped_factory(make, kind: str, omega_n: float, zeta: float):
    """make(length, a) for the search method: the base family, shaped."""
    sh = shaper(kind, omega_n, zeta)

    def shaped(length: float, a: float) -> ShapedProfile:
        return ShapedProfile(make(length, a), sh)

    return shaped
