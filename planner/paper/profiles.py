"""The paper's acceleration plans (sec. 5.2) as SegmentProfiles: piecewise (eqs. 34-37) and global
(eqs. 29-32).

A plan is a unit-time polynomial s_u(tau), tau in [0, 1], s_u: 0 -> 1. A segment of length L run in
time T has s = L s_u(t/T), v = L/T s_u', a = L/T^2 s_u''; its peak acceleration is L A_max / T^2, so
a peak a_max fixes T = sqrt(A_max L / a_max) (eq. 33) and eq. 37's a = (a_max / A_max) a_u(t/T) is
the same curve. The profiles are kept exactly as the paper states them, flaws included (see
`corrected_profiles`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import numpy as np

from planner.profiles.polynomial import Constraint, Poly, con, solve

# Eq. 35 as printed: acceleration of the unit piecewise plan, t^5 .. t^1 (no constant term).
EQ35_PRINTED = (1235.294, -3829.412, 4249.412, -1951.765, 296.471)
EQ36_AMAX_PRINTED = 14.112
# Eq. 32 as printed: corner times and path fractions of the global plan.
EQ32_TIMES = ("0.569", "0.683", "0.849")
EQ32_FRACTIONS = ("0.592", "0.655", "0.747")
ACCEL_SHARE = Fraction(
    3, 10
)  # eq. 26 / 34: acceleration ends at tau = 0.3 (translation : compound = 3 : 7)


def piecewise_constraints(accel_end: Fraction | float = ACCEL_SHARE) -> list[Constraint]:
    """Eq. 34: rest at tau = 0 (s, v, a), a(0.3) = 0, rest at tau = 1 (s = 1, v, a, j)."""
    return [
        con("s", 0, 0),
        con("v", 0, 0),
        con("a", 0, 0),
        con("a", accel_end, 0),
        con("s", 1, 1),
        con("v", 1, 0),
        con("a", 1, 0),
        con("j", 1, 0),
    ]


def global_constraints(
    times: Sequence[str | float], fractions: Sequence[str | float]
) -> list[Constraint]:
    """Eqs. 29-32: rest at both ends (and j(1) = 0), and rest (s given, v = a = 0) at every
    corner time."""
    if len(times) != len(fractions):
        raise ValueError(
            f"times ({len(times)}) and fractions ({len(fractions)}): must have the same length"
        )
    cs = [
        con("s", 0, 0),
        con("v", 0, 0),
        con("a", 0, 0),
        con("s", 1, 1),
        con("v", 1, 0),
        con("a", 1, 0),
        con("j", 1, 0),
    ]
    for t, f in zip(times, fractions, strict=True):
        cs += [con("s", t, f), con("v", t, 0), con("a", t, 0)]
    return cs


@cache
def paper_piecewise_unit() -> Poly:
    """The exact solution of eq. 34 (degree 7 in s; its s'' is eq. 35)."""
    return solve(piecewise_constraints())


@cache
def paper_global_unit() -> Poly:
    """The exact solution of eqs. 29-32 with eq. 32's printed corner times and fractions (degree
    15 in s)."""
    return solve(global_constraints(EQ32_TIMES, EQ32_FRACTIONS))


def eq35_printed_poly() -> Poly:
    """Eq. 35's printed acceleration, integrated twice from rest: the unit displacement it
    implies."""
    a = np.array([0.0, *EQ35_PRINTED[::-1]])  # ascending t^0..t^5
    s = np.concatenate([[0.0, 0.0], a / (np.arange(a.size) + 1) / (np.arange(a.size) + 2)])
    return Poly(s)


def peak_abs(p: Poly, k: int) -> float:
    """max |d^k s_u / dtau^k| on [0, 1]; A_max for k = 2."""
    lo, hi = p.extrema(k)
    return max(abs(lo), abs(hi))


def eq33_duration(a_unit_max: float, length: float, a_max: float) -> float:
    """Eq. 33: T = sqrt(A_max s / a_max)."""
    if not a_unit_max > 0.0:
        raise ValueError(f"a_unit_max = {a_unit_max}: must be > 0")
    if not length > 0.0:
        raise ValueError(f"length = {length} m: must be > 0")
    if not a_max > 0.0:
        raise ValueError(f"a_max = {a_max} m/s^2: must be > 0")
    return math.sqrt(a_unit_max * length / a_max)


def eq37_acceleration(
    t: np.ndarray,
    a_max: float,
    duration: float,
    a_unit_max: float = EQ36_AMAX_PRINTED,
    coeffs: Sequence[float] = EQ35_PRINTED,
) -> np.ndarray:
    """Eq. 37 as printed: a = (a_max / A_max) (eq. 35)(t / T)."""
    tau = np.clip(np.asarray(t, dtype=float) / duration, 0.0, 1.0)
    return a_max / a_unit_max * np.polyval([*coeffs, 0.0], tau)


@dataclass(frozen=True)
class UnitPolyProfile:
    """A SegmentProfile from a unit-time plan, optionally a slice [tau0, tau1] of it (one segment of
    a global plan).

    The slice is rescaled so that s runs from 0 to `length`: s = scale (s_u(tau) - s_u(tau0)).
    """

    unit: Poly
    length: float  # m
    duration: float  # s
    tau0: float = 0.0
    tau1: float = 1.0
    scale: float | None = None  # m per unit s_u; default length / (s_u(tau1) - s_u(tau0))

    def __post_init__(self) -> None:
        if not self.length > 0.0:
            raise ValueError(f"length = {self.length} m: must be > 0")
        if not self.duration > 0.0:
            raise ValueError(f"duration = {self.duration} s: must be > 0")
        if not 0.0 <= self.tau0 < self.tau1 <= 1.0:
            raise ValueError(
                f"tau0, tau1 = {self.tau0}, {self.tau1}: must satisfy 0 <= tau0 < tau1 <= 1"
            )

    @property
    def _k(self) -> float:
        if self.scale is not None:
            return self.scale
        return self.length / float(self.unit(self.tau1) - self.unit(self.tau0))

    def _tau(self, t: np.ndarray) -> np.ndarray:
        u = np.clip(np.asarray(t, dtype=float) / self.duration, 0.0, 1.0)
        return self.tau0 + u * (self.tau1 - self.tau0)

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        tau, k, r = self._tau(t), self._k, (self.tau1 - self.tau0) / self.duration
        s0 = float(self.unit(self.tau0))
        return k * (self.unit(tau) - s0), k * r * self.unit(tau, 1), k * r**2 * self.unit(tau, 2)

    def jerk(self, t: np.ndarray) -> np.ndarray:
        r = (self.tau1 - self.tau0) / self.duration
        return self._k * r**3 * self.unit(self._tau(t), 3)

    @property
    def peak_jerk(self) -> float:
        r = (self.tau1 - self.tau0) / self.duration
        lo, hi = self.unit.extrema(3, self.tau0, self.tau1)
        return abs(self._k) * r**3 * max(abs(lo), abs(hi))

    @property
    def peak_acceleration(self) -> float:
        r = (self.tau1 - self.tau0) / self.duration
        lo, hi = self.unit.extrema(2, self.tau0, self.tau1)
        return self._k * r**2 * max(abs(lo), abs(hi))


def piecewise_profile(length: float, a_max: float, unit: Poly | None = None) -> UnitPolyProfile:
    """One segment of the paper's piecewise plan at peak acceleration a_max, timed by eq. 33."""
    u = unit if unit is not None else paper_piecewise_unit()
    return UnitPolyProfile(u, length, eq33_duration(peak_abs(u, 2), length, a_max))


def global_profiles(
    lengths: Sequence[float], a_max: float, unit: Poly, corner_times: Sequence[float]
) -> list[UnitPolyProfile]:
    """A global plan cut at its corner times into one profile per segment; total time by eq. 33 over
    the path.

    Each slice is scaled to its segment's length, so a plan whose corner fractions do not match the
    lengths (eq. 32 as printed) is stretched per segment; `unit`'s own shape is kept.
    """
    if len(corner_times) != len(lengths) - 1:
        raise ValueError(
            f"corner_times ({len(corner_times)}): must have len(lengths) - 1 = {len(lengths) - 1}"
        )
    total = float(sum(lengths))
    big_t = eq33_duration(peak_abs(unit, 2), total, a_max)
    taus = [0.0, *map(float, corner_times), 1.0]
    return [
        UnitPolyProfile(unit, float(length), big_t * (t1 - t0), t0, t1)
        for length, t0, t1 in zip(lengths, taus[:-1], taus[1:], strict=True)
    ]


def paper_envelope(lengths: Sequence[float], accelerations: Sequence[float]) -> tuple[float, float]:
    """(a_max, j_max) the paper's piecewise plan commands on these segments: the actuator
    envelope it assumes."""
    profs = [
        piecewise_profile(float(length), float(a))
        for length, a in zip(lengths, accelerations, strict=True)
    ]
    jerk = max(peak_abs(pr.unit, 3) * pr.length / pr.duration**3 for pr in profs)
    return float(max(accelerations)), float(jerk)
