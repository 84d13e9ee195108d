"""Scenario -> GA-IPSO (or PSO) path of the ladle -> timing -> joint stream of the 4-UPU (the
robot seam)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.planning.path_case import case_and_params
from bench.planning.scenario_path import tilted_geometry, time_curve
from bench.rigs.upu.ladle_slosh import ladle_mode_params
from planner.min_time.path import PathPlan
from planner.min_time.segment import Limits
from planner.path.curve import Path
from planner.path.layout import PathCase
from planner.path.plan import plan
from planner.path.timing import PathCurve, time_path
from planner.time_scale import time_scaled
from planner.trajectory import Trajectory
from robots.upu.robot import UpuRobot
from scenarios import Scenario


@dataclass(frozen=True)
class UpuPlan:
    case: PathCase
    path: Path  # the planner's output (xz, tilt against s)
    path_cpu_s: float  # s of CPU time for the swarm
    path_iterations: int
    path_smoothing_m: float  # largest distance of the timed curve from a path sample
    trajectory: Trajectory  # platform origin (tilt centre), physics grid
    control_t: np.ndarray  # (M,) s
    pose: np.ndarray  # (M, 4) [ox, oy, oz, gamma] at the control cycles
    q: np.ndarray  # (M, 4) actuator setpoints (IK of pose)
    timing: PathPlan | None = (
        None  # the min-time plan ([ladle] timing = "min_time"), None for a unit profile
    )


def plan_upu(sc: Scenario, robot: UpuRobot | None = None) -> UpuPlan:
    """Plan the path (the scenario's [path_plan]), time it ([ladle], at [bench] speed_scale of
    its speed) and take the IK at every control cycle (the robot seam: the whole stream checked
    against the strokes and the singular band)."""
    if sc.path_plan is None or sc.ladle is None:
        raise ValueError(f"{sc.file}: scenario.robot = 'upu' needs [path_plan] and [ladle]")
    robot = robot or UpuRobot()
    case, params, method, seed, predicate = case_and_params(sc.path_plan)
    res = plan(case, params, method, seed, predicate=predicate)
    lm = sc.ladle
    timing = None
    if lm.timing == "min_time":
        lim = Limits(lm.a_max, lm.j_max, lm.phi_max, lm.phi_res)
        traj, timing = time_curve(
            tilted_geometry(res.path, lm.tilt_degree),
            ladle_mode_params(lm.inner_radius_equivalent, lm.fill_depth),
            lim,
            robot,
            dt=sc.bench.physics_dt,
            duration=sc.meta.duration,
            start_delay=lm.start_delay,
            field="scenario.duration",
        )
    else:
        traj = time_path(
            res.path,
            peak_acceleration=lm.peak_path_acceleration,
            dt=sc.bench.physics_dt,
            duration=sc.meta.duration,
            start_delay=lm.start_delay,
            method=lm.timing,
            tilt_degree=lm.tilt_degree,
        )
    traj = time_scaled(traj, sc.bench.speed_scale)
    idx = np.arange(0, len(traj.t), sc.bench.steps_per_control)
    pose = np.column_stack([traj.position[idx], traj.tilt[idx]])
    return UpuPlan(
        case=case,
        path=res.path,
        path_cpu_s=res.cpu_time,
        path_iterations=res.swarm.iterations,
        path_smoothing_m=PathCurve.from_path(res.path, lm.tilt_degree).max_deviation,
        trajectory=traj,
        timing=timing,
        control_t=traj.t[idx],
        pose=pose,
        q=robot.joint_stream(traj.t[idx], traj.position[idx], traj.tilt[idx]),
    )
