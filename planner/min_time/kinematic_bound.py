"""A hard lower bound on the time of a whole-path plan: the kinematic bound (slosh and jerk
ignored).

The classic time-optimal path parametrisation in (s, x = s'^2), the form TOPP-RA solves. Only the
tangential part of the frame's acceleration is kept, |X'| s'' + (X' . X'') / |X'| x, bounded by
a_max (|a| is at least that), x <= v_max^2, the normal part |X' x X''| / |X'| x <= a_max, the axes'
speed and acceleration (q' s'' + q'' x). Forward then backward pass with s'' constant per grid
interval and the constraints evaluated at its start; the time is sum 2 ds / (sqrt x_i +
sqrt x_{i+1}). Any plan under the same limits takes at least this long (to the grid's resolution,
given by the second, coarser grid).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.curves.geometry import AxisMap, PathGeometry
from planner.min_time.segment import Limits


@dataclass(frozen=True)
class KinematicBound:
    duration: float  # s, on the fine grid
    duration_coarse: float  # s, on a grid half as fine: their difference is the grid's error
    s: np.ndarray  # (n,) m
    speed: np.ndarray  # (n,) m/s: the bang-bang speed profile


def _topp(
    geom: PathGeometry, lim: Limits, axes: AxisMap | None, n: int, rest_at: np.ndarray | None = None
) -> tuple[float, np.ndarray, np.ndarray]:
    s = np.linspace(0.0, geom.length, n + 1)
    if rest_at is not None and len(rest_at):  # the stops on the grid
        s = np.unique(np.concatenate([s, np.asarray(rest_at, dtype=float)]))
        n = s.size - 1
    ds = np.diff(s)
    _, d1, d2, *_ = geom.at(s)
    speed = np.linalg.norm(d1, axis=1)
    alpha = speed  # tangential: alpha s'' + beta x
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


def kinematic_bound(
    geom: PathGeometry,
    lim: Limits,
    axes: AxisMap | None = None,
    n: int = 4000,
    rest_at: np.ndarray | None = None,
) -> KinematicBound:
    """rest_at: path coordinates where the motion must stop (a sharp corner)."""
    t, s, v = _topp(geom, lim, axes, n, rest_at)
    t_coarse, _, _ = _topp(geom, lim, axes, n // 2, rest_at)
    return KinematicBound(t, t_coarse, s, v)
