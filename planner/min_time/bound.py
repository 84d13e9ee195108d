"""A slosh-aware lower bound on the motion time of any plan that stops at the polyline's corners.

The Ruckig bound (`min_time.lower_bound`) ignores the slosh. This one keeps it, and relaxes
everything else that couples the segments, so that no corner-stopping plan under the same limits can
be faster (in the model used):
  * each segment is planned alone; the slosh state it starts from is a free variable anywhere in the
    disk the corner criterion allows (amplitude <= corner_residual; the first segment starts from
    rest, as the liquid does), and it may end anywhere in the disk of the residual it must leave
    (corner_residual, phi_res on the last);
  * the disks are replaced by the regular octagons circumscribed about them (outer: a relaxation),
    |phi| <= phi_max is imposed on the grid points only (no margin for the overshoot between them),
    and the velocity may reverse (-v_max <= v <= v_max).
Each segment's time is the smallest T whose LP reaches the segment's length, by bisection. What is
not a relaxation: the jerk is piecewise constant on N equal intervals, so each T approaches the
continuous optimum from above (0.2 % at N = 32 on a 5 cm vertical segment, where the answer is
Ruckig's). Each segment is solved at N and 2N and the bound is their first-order (Richardson)
extrapolation 2 T(2N) - T(N), never below Ruckig's time. The model is eq. 19 (constant w_n); with
`schedules` the stiffness w^2(t) of a given plan (linearised eq. 18) is used instead, which bounds
plans that share that schedule only: an estimate, said so where it is printed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from planner.min_time.ltv import jerk_steps
from planner.min_time.segment import Limits, Schedule, SegmentLP, octagon_rows, segment_step
from planner.profiles.ruckig import ruckig_profile
from planner.slosh.params import SloshParams


@dataclass(frozen=True)
class SegmentBound:
    duration: float  # s: the relaxed minimum time at n intervals
    n: int
    n_check: int  # a second, finer discretisation
    duration_check: float
    ruckig: float  # s: the slosh-free bound of the same segment

    @property
    def extrapolated(self) -> float:
        """2 T(2N) - T(N): the grid's share removed to first order; what the bound reports."""
        return max(self.ruckig, 2.0 * self.duration_check - self.duration)


@dataclass(frozen=True)
class SloshBound:
    segments: tuple[SegmentBound, ...]
    model: str  # "eq19" or "schedule"

    @property
    def duration(self) -> float:
        """s: the bound (sum of the segments' extrapolated times)."""
        return float(sum(s.extrapolated for s in self.segments))

    @property
    def coarse(self) -> float:
        return float(sum(s.duration for s in self.segments))

    @property
    def fine(self) -> float:
        return float(sum(s.duration_check for s in self.segments))


def _start_responses(
    p: SloshParams, cos_th: float, duration: float, m: int, schedule: Schedule | None
) -> np.ndarray:
    """(M+1, 5, 2): the fine-grid state's response to a unit start phi and a unit start phi' (no
    jerk)."""
    h = duration / m
    if schedule is None:
        ads = np.broadcast_to(segment_step(p, cos_th, h)[0], (m, 5, 5))
    else:
        ads = jerk_steps(p, cos_th, h, schedule(duration, m))[0]
    out = np.zeros((m + 1, 5, 2))
    out[0, 3, 0] = out[0, 4, 1] = 1.0
    for k in range(m):
        out[k + 1] = ads[k] @ out[k]
    return out


def segment_responses(
    p: SloshParams,
    cos_th: float,
    duration: float,
    n: int,
    sub: int = 3,
    schedule: Schedule | None = None,
) -> np.ndarray:
    """(M+1, 5, n + 2): the fine-grid state's response to a unit jerk on each of the n intervals,
    then to a unit start phi and a unit start phi'."""
    lp = SegmentLP.build(p, cos_th, duration, n, sub, (0.0, 0.0), schedule)
    return np.concatenate(
        [lp.gain, _start_responses(p, cos_th, duration, n * sub, schedule)], axis=2
    )


def reach(
    p: SloshParams,
    cos_th: float,
    duration: float,
    n: int,
    lim: Limits,
    start_radius: float,
    end_radius: float,
    sub: int = 3,
    schedule: Schedule | None = None,
) -> float:
    """The farthest distance reachable in `duration` under the relaxed constraints (nan if none is
    feasible).

    Variables: the n jerks and the start slosh state (phi0, phi0'); the response is linear in all
    of them."""
    g = segment_responses(p, cos_th, duration, n, sub, schedule)
    knots = g[::sub]
    rows = octagon_rows(p)
    a_ub = np.vstack(
        [
            g[1:, 3],
            -g[1:, 3],
            knots[1:, 2],
            -knots[1:, 2],
            knots[1:, 1],
            -knots[1:, 1],
            rows @ g[-1, 3:],
            -(rows @ g[-1, 3:]),
        ]
    )
    b_ub = np.concatenate(
        [
            np.full(2 * (g.shape[0] - 1), lim.phi_max),
            np.repeat([lim.a_max, lim.a_max, lim.v_max, lim.v_max], n),
            np.full(8, end_radius),
        ]
    )
    a_eq = g[-1, 1:3]
    b_eq = np.zeros(2)
    bounds = [(-lim.j_max, lim.j_max)] * n
    if start_radius > 0.0:
        start = np.zeros((8, n + 2))
        start[:4, n:], start[4:, n:] = rows, -rows
        a_ub, b_ub = np.vstack([a_ub, start]), np.concatenate([b_ub, np.full(8, start_radius)])
        bounds += [(-lim.phi_max, lim.phi_max), (None, None)]
    else:
        bounds += [(0.0, 0.0), (0.0, 0.0)]
    res = linprog(
        -g[-1, 0], A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs"
    )
    return float(-res.fun) if res.status == 0 else math.nan


def segment_bound(
    p: SloshParams,
    length: float,
    th: float,
    lim: Limits,
    start_radius: float,
    end_radius: float,
    n: int,
    rel_tol: float = 1e-3,
    schedule: Schedule | None = None,
) -> float:
    """The smallest T (to rel_tol) whose relaxed LP reaches `length`: bisection from Ruckig's
    time up."""
    cos_th = math.cos(th)
    lo = ruckig_profile(length, lim.a_max, lim.j_max, lim.v_max).duration * (1.0 - 1e-9)

    def ok(t: float) -> bool:
        d = reach(p, cos_th, t, n, lim, start_radius, end_radius, schedule=schedule)
        return not math.isnan(d) and d >= length

    bracket = feasible_bracket(ok, lo, rel_tol)
    if bracket is None:
        raise RuntimeError(
            f"segment of {length} m at {th:.3f} rad: nothing reaches it within {LIMIT_S:g} s"
        )
    return bracket[1]


LIMIT_S = 60.0  # s: a duration search gives up beyond this


def feasible_bracket(ok, lo: float, rel_tol: float) -> tuple[float, float] | None:
    """(last infeasible, first feasible) duration to rel_tol for a monotone test `ok`, searched
    from `lo` up ((lo, lo) if lo already is); None if nothing up to LIMIT_S is."""
    if ok(lo):
        return lo, lo
    hi = 1.5 * lo
    while not ok(hi):
        lo, hi = hi, 1.5 * hi
        if hi > LIMIT_S:
            return None
    while hi / lo - 1.0 > rel_tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return lo, hi


def slosh_lower_bound(
    p: SloshParams,
    lengths: Sequence[float],
    angles: Sequence[float],
    lim: Limits,
    corner_residual: float | None = None,
    n: int = 48,
    schedules: Sequence[Schedule] | None = None,
) -> SloshBound:
    """The relaxed bound of the whole path: the sum of the segments' relaxed minimum times (at n
    and 2n, extrapolated)."""
    corner = lim.phi_max if corner_residual is None else corner_residual
    out = []
    for i, (length, th) in enumerate(zip(lengths, angles, strict=True)):
        start = 0.0 if i == 0 else corner
        end = lim.phi_res if i == len(lengths) - 1 else corner
        sched = None if schedules is None else schedules[i]
        t1 = segment_bound(p, float(length), float(th), lim, start, end, n, schedule=sched)
        t2 = segment_bound(p, float(length), float(th), lim, start, end, 2 * n, schedule=sched)
        rk = ruckig_profile(float(length), lim.a_max, lim.j_max, lim.v_max).duration
        out.append(SegmentBound(t1, n, 2 * n, t2, rk))
    return SloshBound(tuple(out), "eq19" if schedules is None else "schedule")
