"""The rerun recording of an arm run: the arm from its URDF animated per joint, the planned and the actual
container path, and the time series a reviewer reads (tracking and following errors, planned acceleration)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun.blueprint as rrb

from bench.record.recorder import RerunRecorder
from bench.rigs.arm import ArmRun
from robots.arm.ur5e import UR5E

ARM_PREFIX = "arm"
WORLD_FRAME = "base_link"   # the arm's base link is the world frame of the bench


VIEW_NAMES = ("3D scene", "slosh angle", "container acceleration", "sensor levels", "following errors",
              "container tracking error")


def default_blueprint(look_at: np.ndarray | None = None) -> rrb.Blueprint:
    """3D scene beside the plots; the camera looks at `look_at` (the middle of the path) from the front, above."""
    eye = None
    if look_at is not None:
        target = np.asarray(look_at, dtype=float)
        eye = rrb.EyeControls3D(position=target + np.array([0.55, -0.75, 0.35]), look_target=target,
                                eye_up=[0.0, 0.0, 1.0])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="3D scene", origin="/", eye_controls=eye),
            rrb.Vertical(
                rrb.TimeSeriesView(name="slosh angle", origin="/plots/slosh"),
                rrb.TimeSeriesView(name="container acceleration", origin="/plots/acceleration"),
                rrb.TimeSeriesView(name="sensor levels", origin="/plots/levels"),
                rrb.TimeSeriesView(name="following errors", origin="/plots/following_error"),
                rrb.TimeSeriesView(name="container tracking error", origin="/plots/tracking_error"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def log_surface(rec: RerunRecorder, run: ArmRun) -> None:
    """The free surface as a point cloud in the world, riding on the container's actual pose, coloured by height
    (blue below the still level, red above; full scale +-10 mm)."""
    liq, fill = run.liquid, run.plan.container.fill_depth
    idx = np.clip(np.searchsorted(run.log.t, liq.surface_t), 0, len(run.log.t) - 1)
    poses = run.container_actual[idx]                                   # (S, 4, 4)
    n_pts = liq.surface_points.shape[0]
    local = np.concatenate([np.broadcast_to(liq.surface_points, (len(idx), n_pts, 2)),
                            (fill + liq.surface_height)[..., None]], axis=2)   # (S, P, 3)
    world = np.einsum("sij,spj->spi", poses[:, :3, :3], local) + poses[:, None, :3, 3]
    u = np.clip(liq.surface_height / 0.01, -1.0, 1.0)[..., None]
    colors = np.where(u > 0, (1 - u) * np.array([90, 170, 255]) + u * np.array([255, 60, 40]),
                      (1 + u) * np.array([90, 170, 255]) - u * np.array([20, 40, 160]))
    rec.log_point_clouds_over_time("world/liquid_surface", liq.surface_t, world, colors, radius=0.003)


def record_arm_run(run: ArmRun, rrd_path: Path, urdf_path: Path) -> Path:
    rec = RerunRecorder(rrd_path, application_id="pourbench")
    path = run.plan.trajectory.position
    rec.log_blueprint(default_blueprint(0.5 * (path[0] + path[-1]) + np.array([0.0, 0.0, 0.05])))
    rec.log_urdf(urdf_path, ARM_PREFIX)
    t = run.log.t
    rec.log_joint_columns(ARM_PREFIX, t, UR5E.joint_names, run.log.position)
    traj = run.plan.trajectory
    for entity in ("world/planned_path", "world/container_actual", "world/liquid_surface"):
        rec.place_in_frame(entity, WORLD_FRAME)
    rec.log_static_path("world/planned_path", traj.position, color=(200, 200, 200), radius=0.002)
    rec.log_points_over_time("world/container_actual", t, run.container_actual[:, :3, 3], color=(30, 120, 230),
                             radius=0.008)
    acc = traj.acceleration
    liq = run.liquid
    for axis, col in (("x", 0), ("z", 2)):
        rec.log_scalars(f"plots/acceleration/planned_{axis}", traj.t[::4], acc[::4, col],
                        name=f"planned a_{axis} [m/s^2]")
        rec.log_scalars(f"plots/acceleration/actual_{axis}", liq.t, liq.accel_world[:, col],
                        name=f"actual a_{axis} (PyBullet) [m/s^2]")
    labels = {"model": "pendulum model (planned motion)", "formula38": "formula 38 as printed",
              "two_point": "two-point (dp2-dp1)/Bp", "true": "plant: mean surface tilt",
              "centre": "plant: slope at centre"}
    for name, values in run.slosh.series().items():
        rec.log_scalars(f"plots/slosh/{name}", run.slosh.t, values, name=f"{labels[name]} [rad]")
    if run.bus_formula38 is not None:
        rec.log_scalars("plots/slosh/formula38_bus", t, run.bus_formula38,
                        name="formula 38 from the CAN master's decoded levels [rad]")
    for k in range(2):
        rec.log_scalars(f"plots/levels/dp{k + 1}", liq.t, liq.levels[:, k] * 1e3, name=f"dp{k + 1} [mm]")
    log_surface(rec, run)
    rec.log_scalars("plots/tracking_error/container", t, run.container_error * 1e3, name="|error| [mm]")
    for k, name in enumerate(UR5E.joint_names):
        rec.log_scalars(f"plots/following_error/{name}", t, np.degrees(run.log.following_error[:, k]),
                        name=f"{name} [deg]")
    rec.close()
    return rrd_path
