"""A scenario's curved path as the whole-path planner's `PathGeometry` (arm: arcs or the GA-IPSO
path; ladle: the GA-IPSO path with its tilt), and the timing of it by `min_time_path` (the same
call for both robots)."""

from __future__ import annotations

import functools

import numpy as np

from planner.curves.geometry import AxisMap, PathGeometry
from planner.curves.plane import ArcPolyline, SplineCurve
from planner.min_time.path import PathPlan
from planner.min_time.phases import plan_curve
from planner.min_time.segment import Limits
from planner.path.curve import Path
from planner.path.timing import PathCurve
from planner.slosh.params import SloshParams
from planner.trajectory import Trajectory
from scenarios import Scenario


@functools.lru_cache(maxsize=8)
def _planned_path(path_plan) -> Path:
    """The [path_plan] section's GA-IPSO path (a frozen section: one plan per process for equal
    inputs)."""
    from bench.planning.path_case import case_and_params
    from planner.path.plan import plan

    case, params, method, seed, predicate = case_and_params(path_plan)
    return plan(case, params, method, seed, predicate=predicate).path


def planned_path(sc: Scenario) -> Path:
    if sc.path_plan is None:
        raise ValueError(f"{sc.file}: [path_plan]: missing section")
    return _planned_path(sc.path_plan)


def tilted_geometry(path: Path, tilt_degree: int, name: str = "ladle path") -> PathGeometry:
    """The ladle's tilt centre along a planned path (mechanism frame XZ) with the paper's
    gamma(s) polynomial."""
    curve = PathCurve.from_path(path, tilt_degree)
    poly = curve.tilt.poly
    d1, d2 = poly.deriv(1), poly.deriv(2)
    return PathGeometry(
        SplineCurve(curve.spline, curve.length, np.zeros(2)),
        np.zeros(3),
        lambda s: (poly(s), d1(s), d2(s)),
        name=name,
    )


def upright_geometry(sc: Scenario) -> PathGeometry | None:
    """The container's curved path in the robot's base frame, upright; None for the sharp
    polyline."""
    path = sc.path
    start = np.asarray(path.start, dtype=float)
    if path.source == "path_plan":
        curve = PathCurve.from_path(planned_path(sc), 5)
        shift = start[[0, 2]] - np.asarray(curve.spline(0.0), dtype=float).reshape(2)
        return PathGeometry(
            SplineCurve(curve.spline, curve.length, shift),
            np.array([0.0, start[1], 0.0]),
            name="GA-IPSO path (arm)",
        )
    if path.corner_arcs > 0.0:
        curve = ArcPolyline.build(
            path.segment_lengths, path.segment_angles, path.corner_arcs, start[[0, 2]]
        )
        return PathGeometry(curve, np.array([0.0, start[1], 0.0]), name="polyline with arcs")
    return None


def time_curve(
    geom: PathGeometry,
    params: SloshParams,
    lim: Limits,
    robot,
    *,
    dt: float,
    duration: float,
    start_delay: float,
    field: str,
) -> tuple[Trajectory, PathPlan]:
    """The min-time plan along `geom` (the robot's axes included) as the carried frame's Trajectory.

    field: the scenario key that sets the duration, named when the plan does not fit in it."""
    plan = plan_curve(params, geom, lim, AxisMap.of_robot(robot, geom))
    need = start_delay + plan.duration
    if need > duration + 1e-9:
        raise ValueError(
            f"{field} = {duration:g} s: the min-time plan needs start delay + motion = {need:.3f} s"
        )
    return geom.trajectory(plan.profile, dt, duration, start_delay), plan
