"""Scenario -> Cartesian trajectory of the container -> joint stream of the robot carrying it
(through the robot seam): the [path] and [timing] of any robot that carries the water tank."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from planner.time_scale import time_scaled
from planner.timing_methods import plan_timing, slosh_params
from planner.trajectory import Trajectory
from robots.seam import Robot
from robots.tank.container import ContainerGeometry
from scenarios import Scenario

if TYPE_CHECKING:  # the whole-path planner is imported for curved paths only (container_motion)
    from planner.min_time.path import PathPlan


def container_geometry(sc: Scenario) -> ContainerGeometry:
    c = sc.container
    return ContainerGeometry(
        inner_radius=c.inner_radius,
        inner_height=c.inner_height,
        wall_thickness=c.wall_thickness,
        fill_depth=c.fill_depth,
        sensor_spacing=c.sensor_spacing,
    )


@dataclass(frozen=True)
class TankPlan:
    trajectory: Trajectory  # container frame, physics grid
    control_t: np.ndarray  # (M,) s: control cycle times
    q: np.ndarray  # (M, n_axes): axis setpoints at the control cycles
    container: ContainerGeometry
    timing: PathPlan | None = (
        None  # the whole-path min-time plan of a curved path, None for the polyline
    )


def container_motion(sc: Scenario, robot: Robot) -> tuple[Trajectory, PathPlan | None]:
    """The container's planned motion: the polyline timed segment by segment ([timing].method),
    or a curved path (arcs, the GA-IPSO path) timed as a whole by the min-time planner with the
    robot's axis limits."""
    if not sc.path.curved:
        return plan_timing(sc), None
    # the whole-path planner (scipy's HiGHS) is imported for curved paths only: a polyline run never
    # loads it
    from bench.planning.scenario_path import time_curve, upright_geometry
    from planner.min_time.segment import Limits

    geom = upright_geometry(sc)
    t = sc.timing
    lim = Limits(t.a_max, t.j_max, t.phi_max, t.phi_res)
    return time_curve(
        geom,
        slosh_params(sc),
        lim,
        robot,
        dt=sc.bench.physics_dt,
        duration=sc.meta.duration,
        start_delay=t.start_delay,
        field="scenario.duration",
    )


def plan_tank(sc: Scenario, robot: Robot) -> TankPlan:
    """Plan the container motion ([timing]), at [bench] speed_scale of its speed, and turn it
    into axis setpoints, one per control cycle (the robot's IK)."""
    motion, timing = container_motion(sc, robot)
    traj = time_scaled(motion, sc.bench.speed_scale)
    idx = np.arange(0, len(traj.t), sc.bench.steps_per_control)
    q = robot.joint_stream(traj.t[idx], traj.position[idx], traj.tilt[idx])
    return TankPlan(
        trajectory=traj, control_t=traj.t[idx], q=q, container=robot.container, timing=timing
    )
