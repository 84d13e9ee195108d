"""The rerun recording of a run carrying the water tank: the robot from its URDF animated per
joint, the planned and the actual container path, the liquid surface, and the time series a
reviewer reads (tracking and following errors, planned acceleration, slosh, levels, spill
margin)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rerun.blueprint as rrb

from bench.record.recorder import RerunRecorder, at_start
from bench.record.surface import log_surface_mesh
from bench.record.views import scene_view, series_view
from bench.rigs.tank.run import TankRun


@dataclass(frozen=True)
class Camera:
    """Where the 3D view looks from: `eye` (m) from the middle of the planned path (plus `lift`
    up)."""

    eye: tuple[float, float, float]
    lift: float = 0.05


def following_scale(robot) -> tuple[float, str]:
    """How the following errors are shown: deg for revolute axes, mm for linear ones (one unit
    per robot)."""
    return (180.0 / np.pi, "deg") if robot.axes[0].unit == "rad" else (1e3, "mm")


def view_names(robot) -> tuple[str, ...]:
    return (
        "3D scene",
        "slosh angle [rad]",
        "container acceleration [m/s^2]",
        "sensor levels [mm]",
        f"following errors [{following_scale(robot)[1]}]",
        "container tracking error [mm]",
        "spill margin [mm]",
    )


def default_blueprint(run: TankRun, camera: Camera) -> rrb.Blueprint:
    """3D scene beside the plots; the camera looks at the middle of the path from the robot's
    view point. Each panel holds one unit, its y range leaves room for the legend above the data."""
    path = run.plan.trajectory.position
    target = 0.5 * (path[0] + path[-1]) + np.array([0.0, 0.0, camera.lift])
    eye = rrb.EyeControls3D(
        position=target + np.array(camera.eye), look_target=target, eye_up=[0.0, 0.0, 1.0]
    )
    traj, liq = run.plan.trajectory, run.liquid
    names = view_names(run.robot)
    scale = following_scale(run.robot)[0]
    return rrb.Blueprint(
        rrb.Horizontal(
            scene_view(eye, spacing=0.1),
            rrb.Vertical(
                series_view(
                    "slosh angle [rad]",
                    "/plots/slosh",
                    list(run.slosh.series().values()),
                    legend_rows=len(run.slosh.series()) + (run.bus_formula38 is not None),
                ),
                series_view(
                    "container acceleration [m/s^2]",
                    "/plots/acceleration",
                    [traj.acceleration[:, [0, 2]], liq.accel_world[:, [0, 2]]],
                ),
                series_view("sensor levels [mm]", "/plots/levels", [liq.levels * 1e3]),
                series_view(
                    names[4],
                    "/plots/following_error",
                    [scale * run.log.following_error],
                    floor_span=1e-6,
                ),
                series_view(
                    "container tracking error [mm]",
                    "/plots/tracking_error",
                    [run.container_error * 1e3],
                    floor_span=1e-6,
                ),
                series_view("spill margin [mm]", "/plots/spill", [liq.spill_margin * 1e3]),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def start_frame(run: TankRun) -> np.ndarray:
    """(4, 4) the container's frame in the start pose (the plan's first setpoint, where the plant
    starts): what the recording shows at t = 0, before the first cycle's record."""
    return run.robot.carried_pose(run.plan.q[:1])[0]


def log_surface(rec: RerunRecorder, run: TankRun) -> None:
    """The free surface as a mesh on the container's actual pose, coloured by height (full scale
    +-10 mm). The plant records its first snapshot at 0.04 s; it starts at rest with a surface
    parallel to the container's bottom (`LiquidRig`: zero modal state), which is logged at t = 0
    on the start pose (the first snapshot differs from it by 0.6 um on the arm, 0 on the stage)."""
    liq = run.liquid
    idx = np.clip(np.searchsorted(run.log.t, liq.surface_t), 0, len(run.log.t) - 1)
    t, height = at_start(liq.surface_t, liq.surface_height, np.zeros(len(liq.surface_points)))
    _, frames = at_start(liq.surface_t, run.container_actual[idx], start_frame(run))
    log_surface_mesh(
        rec,
        "world/liquid_surface",
        t,
        liq.surface_points,
        height,
        run.plan.container.fill_depth,
        frames,
        full_scale=0.01,
    )


def log_lip(rec: RerunRecorder, run: TankRun, idx_of) -> None:
    """The rim point nearest the surface at each sensor sample (where a spill would start), in
    the world."""
    from bench.plant.spill_margin import Vessel

    liq = run.liquid
    vessel = Vessel.of_container(run.plan.container)
    rims = np.array([vessel.rim_point(a) for a in liq.spill_azimuth])
    frames = run.container_actual[idx_of(liq.t)]
    world = np.einsum("sij,sj->si", frames[:, :3, :3], rims) + frames[:, :3, 3]
    rec.log_points_over_time(
        "world/lowest_rim_point", liq.t, world, color=(255, 200, 0), radius=0.006
    )


def record_tank_run(run: TankRun, rrd_path: Path, urdf_path: Path, camera: Camera) -> Path:
    robot = run.robot
    rec = RerunRecorder(rrd_path, application_id="pourbench")
    rec.log_blueprint(default_blueprint(run, camera))
    rec.log_urdf(urdf_path, robot.name)
    t = run.log.t
    t0, position = at_start(t, run.log.position, run.plan.q[0])
    names, joints = robot.urdf_joints(position)
    rec.log_joint_columns(robot.name, t0, names, joints)
    traj = run.plan.trajectory
    for entity in (
        "world/planned_path",
        "world/container_actual",
        "world/liquid_surface",
        "world/lowest_rim_point",
    ):
        rec.place_in_frame(entity, robot.root_frame)  # the robot's base link is the world frame
    rec.log_static_path("world/planned_path", traj.position, color=(200, 200, 200), radius=0.002)
    rec.log_points_over_time(
        "world/container_actual",
        *at_start(t, run.container_actual[:, :3, 3], start_frame(run)[:3, 3]),
        color=(30, 120, 230),
        radius=0.008,
    )
    acc = traj.acceleration
    liq = run.liquid
    for axis, col in (("x", 0), ("z", 2)):
        rec.log_scalars(
            f"plots/acceleration/planned_{axis}",
            traj.t[::4],
            acc[::4, col],
            name=f"planned a_{axis} [m/s^2]",
        )
        rec.log_scalars(
            f"plots/acceleration/actual_{axis}",
            liq.t,
            liq.accel_world[:, col],
            name=f"actual a_{axis} (simulated) [m/s^2]",
        )
    labels = {
        "model": "pendulum eq. 19 (plan)",
        "formula38": "formula 38 (sensors)",
        "two_point": "two-point (sensors)",
        "true": "plant: mean tilt",
        "centre": "plant: centre slope",
    }
    for name, values in run.slosh.series().items():
        rec.log_scalars(f"plots/slosh/{name}", run.slosh.t, values, name=f"{labels[name]} [rad]")
    if run.bus_formula38 is not None:
        rec.log_scalars(
            "plots/slosh/formula38_bus",
            t,
            run.bus_formula38,
            name="formula 38 from the CAN master's decoded levels [rad]",
        )
    for k in range(2):
        rec.log_scalars(
            f"plots/levels/dp{k + 1}", liq.t, liq.levels[:, k] * 1e3, name=f"dp{k + 1} [mm]"
        )
    log_surface(rec, run)
    rec.log_scalars(
        "plots/tracking_error/container", t, run.container_error * 1e3, name="|error| [mm]"
    )
    rec.log_scalars(
        "plots/spill/margin",
        liq.t,
        liq.spill_margin * 1e3,
        name="lowest freeboard along the wall (plant) [mm]",
    )
    log_lip(rec, run, idx_of=lambda ts: np.clip(np.searchsorted(t, ts), 0, len(t) - 1))
    scale, unit = following_scale(robot)
    for k, axis in enumerate(robot.axes):
        rec.log_scalars(
            f"plots/following_error/{axis.name}",
            t,
            scale * run.log.following_error[:, k],
            name=f"{axis.name} [{unit}]",
        )
    rec.close()
    return rrd_path
