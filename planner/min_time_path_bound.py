"""How far a whole-path plan is from the fastest possible: a hard kinematic bound and a local slosh bound.

* `kinematic_bound` (rigorous, slosh ignored, jerk ignored): the classic time-optimal path parametrisation in
  (s, x = s'^2), the form TOPP-RA solves. Only the tangential part of the frame's acceleration is kept,
  |X'| s'' + (X' . X'') / |X'| x, bounded by a_max (|a| is at least that), x <= v_max^2, the normal part
  |X' x X''| / |X'| x <= a_max, the axes' speed and acceleration (q' s'' + q'' x). Forward then backward pass with
  s'' constant per grid interval and the constraints evaluated at its start; the time is
  sum 2 ds / (sqrt x_i + sqrt x_{i+1}). Any plan under the same limits takes at least this long (to the grid's
  resolution, given by the second, coarser grid).
* `local_bound` (an estimate, said so where it is printed): the planner's own LP at the plan's converged
  schedule with the whole limits (no safety room, no budget) at N and 2N intervals, extrapolated to N -> inf as
  the polyline's slosh bound is (2 T(2N) - T(N)). It bounds every plan that shares the plan's schedule for the
  geometry (the linearisation is exact there), i.e. it measures what the discretisation and the safety budget
  cost; a plan on another schedule could in principle be faster. The slosh makes the exact problem non-convex,
  and no global bound short of a global search is known to us.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.min_time_path import Budget, PathPlan, _intervals, _shortest
from planner.min_time_segment import Limits
from planner.path_geometry import AxisMap, PathGeometry
from planner.slosh.params import SloshParams


@dataclass(frozen=True)
class KinematicBound:
    duration: float         # s, on the fine grid
    duration_coarse: float  # s, on a grid half as fine: their difference is the grid's error
    s: np.ndarray           # (n,) m
    speed: np.ndarray       # (n,) m/s: the bang-bang speed profile


def _topp(geom: PathGeometry, lim: Limits, axes: AxisMap | None, n: int,
          rest_at: np.ndarray | None = None) -> tuple[float, np.ndarray, np.ndarray]:
    s = np.linspace(0.0, geom.length, n + 1)
    if rest_at is not None and len(rest_at):   # the stops on the grid
        s = np.unique(np.concatenate([s, np.asarray(rest_at, dtype=float)]))
        n = s.size - 1
    ds = np.diff(s)
    _, d1, d2, *_ = geom.at(s)
    speed = np.linalg.norm(d1, axis=1)
    alpha = speed                                            # tangential: alpha s'' + beta x
    beta = np.einsum("ij,ij->i", d1, d2) / speed
    normal = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed
    cap = np.minimum(lim.v_max**2, lim.a_max / np.maximum(normal, 1e-12))
    if rest_at is not None:
        cap[np.searchsorted(s, np.asarray(rest_at, dtype=float))] = 0.0
    q1 = q2 = None
    if axes is not None:
        q1, q2 = axes.derivatives(s)
        cap = np.minimum(cap, np.min((axes.qd_max / np.maximum(np.abs(q1), 1e-12)) ** 2, axis=1))

    def accel_range(i: int, x: float) -> tuple[float, float]:
        lo, hi = (-lim.a_max - beta[i] * x) / alpha[i], (lim.a_max - beta[i] * x) / alpha[i]
        if q1 is not None:
            for c, e, qdd in zip(q1[i], q2[i], axes.qdd_max, strict=True):
                if abs(c) > 1e-12:
                    a, b = sorted(((-qdd - e * x) / c, (qdd - e * x) / c))
                    lo, hi = max(lo, a), min(hi, b)
        return lo, hi

    fwd = np.zeros(n + 1)
    for i in range(n):
        fwd[i + 1] = min(cap[i + 1], max(fwd[i] + 2.0 * ds[i] * accel_range(i, fwd[i])[1], 0.0))
    x = np.zeros(n + 1)
    for i in range(n - 1, -1, -1):
        x[i] = min(fwd[i], max(x[i + 1] - 2.0 * ds[i] * accel_range(i + 1, x[i + 1])[0], 0.0))
    x[0] = x[-1] = 0.0
    root = np.sqrt(np.maximum(x, 0.0))
    return float(np.sum(2.0 * ds / np.maximum(root[1:] + root[:-1], 1e-300))), s, root


def kinematic_bound(geom: PathGeometry, lim: Limits, axes: AxisMap | None = None, n: int = 4000,
                    rest_at: np.ndarray | None = None) -> KinematicBound:
    """rest_at: path coordinates where the motion must stop (a sharp corner)."""
    t, s, v = _topp(geom, lim, axes, n, rest_at)
    t_coarse, _, _ = _topp(geom, lim, axes, n // 2, rest_at)
    return KinematicBound(t, t_coarse, s, v)


@dataclass(frozen=True)
class LocalBound:
    duration: float        # s: extrapolated, 2 T(2N) - T(N)
    coarse: float          # s at N
    fine: float            # s at 2N
    n: int


def local_bound(p: SloshParams, geom: PathGeometry, lim: Limits, plan: PathPlan, axes: AxisMap | None = None,
                h_target: float = 0.02, n_max: int = 72, rel_tol: float = 5e-4) -> LocalBound:
    """The LP optimum about the plan's own schedule, no safety room, at the plan's N and at 2N (extrapolated)."""
    n = _intervals(plan.duration, h_target, n_max)
    out = []
    for k in (n, 2 * n):
        h = plan.duration / k * (1.0 + 1e-9)
        t, _, _ = _shortest(p, geom, axes, lim, Budget(), lim.phi_res, plan.nominal, 0.5 * plan.duration,
                            plan.duration, h, k, rel_tol, {}, plan.phases)
        out.append(t)
    return LocalBound(min(2.0 * out[1] - out[0], out[1]), out[0], out[1], n)
