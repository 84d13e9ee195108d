"""Corrected plans with the paper's intent, for where the printed ones are physically wrong.

Piecewise (eq. 34): its degree-7 solution has a second sign change of s'' at tau = 0.93, so the
velocity turns negative and s overshoots to 1.0118 before coming back: the ladle passes the corner
and backs up. Adding one condition, s''''(1) = 0 (a smoother stop), gives a degree-8 plan with the
same a(0.3) = 0, a single sign change, v >= 0, s in [0, 1] and a smaller A_max (13.07 vs 14.11).
Global (eqs. 29-32): the printed corner fractions (0.592, 0.655, 0.747) are not the stated segment
lengths' (0.582, 0.661, 0.751), and with the printed corner times the degree-15 polynomial swings to
s = -3785. Kept: one polynomial, rest at each corner. Changed: the fractions come from the lengths
and the corner times are chosen (Nelder-Mead) to minimise A_max subject to v >= 0.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import numpy as np

from planner.paper.profiles import ACCEL_SHARE, global_constraints, piecewise_constraints
from planner.profiles.polynomial import Poly, con, solve

#: the paper's sec. 5.2.1 water-tank segments (m)
WATER_TANK_LENGTHS = (0.103, 0.014, 0.016, 0.044)
# Corner times found by `optimise_corner_times` for the water-tank lengths (0.103, 0.014, 0.016,
# 0.044 m).
WATER_TANK_CORNER_TIMES = (0.3131, 0.5350, 0.7625)


@cache
def corrected_piecewise_unit() -> Poly:
    """Eq. 34 plus s''''(1) = 0: degree 8, monotone, A_max = 13.07."""
    return solve([*piecewise_constraints(ACCEL_SHARE), con(4, 1, 0)])


def corner_fractions(lengths: Sequence[float]) -> list[float]:
    """Path fraction at each corner: cumulative length / total."""
    arr = np.asarray(lengths, dtype=float)
    if arr.ndim != 1 or arr.size < 1 or np.any(arr <= 0.0):
        raise ValueError(f"lengths = {list(lengths)}: must be a non-empty list of lengths > 0 m")
    return list(np.cumsum(arr)[:-1] / arr.sum())


def global_unit(lengths: Sequence[float], corner_times: Sequence[float]) -> Poly:
    """Eqs. 29-32 with the corner fractions of `lengths` at `corner_times` (rounded to 1e-6 for
    exactness)."""
    fr = [f"{f:.9f}" for f in corner_fractions(lengths)]
    return solve(global_constraints([f"{t:.6f}" for t in corner_times], fr))


def _a_max_monotone(p: Poly, grid: np.ndarray) -> float:
    v = p(grid, 1)
    return float(np.max(np.abs(p(grid, 2))) + 1e4 * max(0.0, -float(v.min())))


def optimise_corner_times(
    lengths: Sequence[float], start: Sequence[float] | None = None
) -> tuple[float, ...]:
    """Corner times minimising the global plan's A_max with v >= 0 (a penalty), Nelder-Mead from
    `start`.

    Default start: times in proportion to sqrt(length), the rest-to-rest time at equal peak
    acceleration.
    """
    lengths = list(lengths)
    if len(lengths) < 2:  # one segment: no corner to place
        return ()
    if start is None:
        r = np.sqrt(np.asarray(lengths, dtype=float))
        start = list(np.cumsum(r)[:-1] / r.sum())
    grid = np.linspace(0.0, 1.0, 2001)

    def cost(x: np.ndarray) -> float:
        if not (np.all(np.diff(x) > 1e-3) and 1e-3 < x[0] and x[-1] < 1 - 1e-3):
            return 1e12
        return _a_max_monotone(global_unit(lengths, x), grid)

    from scipy.optimize import minimize  # 0.27 s to import: only this study needs it

    res = minimize(
        cost,
        np.asarray(start, dtype=float),
        method="Nelder-Mead",
        options={"xatol": 1e-4, "fatol": 1e-3, "maxfev": 600},
    )
    return tuple(round(float(x), 4) for x in res.x)


@cache
def water_tank_global_unit() -> Poly:
    return global_unit(WATER_TANK_LENGTHS, WATER_TANK_CORNER_TIMES)
