"""How far a whole-path plan is from the fastest possible, locally: the local slosh bound (the hard
bound is `planner.min_time.kinematic_bound`).

`local_bound` is an estimate, said so where it is printed: the planner's own LP at the plan's
converged schedule with the whole limits (no safety room, no budget) at N and 2N intervals,
extrapolated to N -> inf as the polyline's slosh bound is (2 T(2N) - T(N)). It bounds every plan
that shares the plan's schedule for the geometry (the linearisation is exact there), i.e. it
measures what the discretisation and the safety budget cost; a plan on another schedule could in
principle be faster. The slosh makes the exact problem non-convex, and no global bound short of a
global search is known to us.
"""

from __future__ import annotations

from dataclasses import dataclass

from planner.curves.geometry import AxisMap, PathGeometry
from planner.min_time.kinematic_bound import KinematicBound, kinematic_bound
from planner.min_time.path import Budget, PathPlan, intervals, shortest
from planner.min_time.segment import Limits
from planner.slosh.params import SloshParams

__all__ = ["KinematicBound", "LocalBound", "kinematic_bound", "local_bound"]


@dataclass(frozen=True)
class LocalBound:
    duration: float  # s: extrapolated, 2 T(2N) - T(N)
    coarse: float  # s at N
    fine: float  # s at 2N
    n: int


def local_bound(
    p: SloshParams,
    geom: PathGeometry,
    lim: Limits,
    plan: PathPlan,
    axes: AxisMap | None = None,
    h_target: float = 0.02,
    n_max: int = 72,
    rel_tol: float = 5e-4,
) -> LocalBound:
    """The LP optimum about the plan's own schedule, no safety room, at the plan's N and at 2N
    (extrapolated)."""
    n = intervals(plan.duration, h_target, n_max)
    out = []
    for k in (n, 2 * n):
        h = plan.duration / k * (1.0 + 1e-9)
        t, _, _ = shortest(
            p,
            geom,
            axes,
            lim,
            Budget(),
            lim.phi_res,
            plan.nominal,
            0.5 * plan.duration,
            plan.duration,
            h,
            k,
            rel_tol,
            {},
            plan.phases,
        )
        out.append(t)
    return LocalBound(min(2.0 * out[1] - out[0], out[1]), out[0], out[1], n)
