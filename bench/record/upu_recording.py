"""The rerun recording of a pouring run: the closed-loop 4-UPU and its ladle animated from PyBullet's joint
values (every leg joint, as bench/upu_recording.py does, so all four legs close on the platform), the planned
and the actual platform path, the pouring cup and its safety circle, the liquid surface riding on the ladle,
and the time series a reviewer reads. Every world entity sits in the URDF's root frame `base` (= O-XYZ)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun.blueprint as rrb

from bench.record.recorder import RerunRecorder
from bench.rigs.upu import UpuRun
from robots.upu.geometry import ACTUATORS
from robots.upu.urdf import URDF_PATH

UPU_PREFIX = "upu"
WORLD_FRAME = "base"   # the mechanism's fixed platform: the paper's O-XYZ
WORLD_ENTITIES = ("world/planned_path", "world/platform_actual", "world/cup", "world/safety_circle",
                  "world/liquid_surface")


def default_blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="3D scene", origin="/"),
            rrb.Vertical(
                rrb.TimeSeriesView(name="slosh angle", origin="/plots/slosh"),
                rrb.TimeSeriesView(name="acceleration", origin="/plots/acceleration"),
                rrb.TimeSeriesView(name="ladle tilt", origin="/plots/tilt"),
                rrb.TimeSeriesView(name="following errors", origin="/plots/following_error"),
                rrb.TimeSeriesView(name="platform vs IK pose", origin="/plots/tracking_error"),
                rrb.TimeSeriesView(name="loop closure", origin="/plots/loop_closure"),
            ),
            column_shares=[3, 2],
        ),
        collapse_panels=True,
    )


def _xz(points: np.ndarray, y: float = 0.0) -> np.ndarray:
    return np.column_stack([points[:, 0], np.full(len(points), y), points[:, 1]])


def log_scene(rec: RerunRecorder, run: UpuRun) -> None:
    """Cup, safety circle, planned path (static) and the actual platform origin (over time)."""
    case = run.plan.case
    for entity in WORLD_ENTITIES:
        rec.place_in_frame(entity, WORLD_FRAME)
    cup = np.vstack([case.cup.vertices, case.cup.vertices[:1]])
    rec.log_static_path("world/cup", _xz(cup), color=(150, 110, 80), radius=0.004)
    ang = np.linspace(0, 2 * np.pi, 361)
    circle = case.cup.vertices[0] + case.r * np.column_stack([np.cos(ang), np.sin(ang)])
    rec.log_static_path("world/safety_circle", _xz(circle), color=(230, 60, 60), radius=0.0015)
    rec.log_static_path("world/planned_path", run.plan.trajectory.position, color=(200, 200, 200), radius=0.003)
    rec.log_points_over_time("world/platform_actual", run.log.t, run.pose_actual[:, :3], color=(30, 120, 230),
                             radius=0.008)


def log_surface(rec: RerunRecorder, run: UpuRun) -> None:
    """The equivalent cylinder's free surface in the world, on the ladle's actual pose, coloured by height (blue
    below the still level, red above; full scale +-20 mm)."""
    liq = run.liquid
    fill = run.scenario.ladle.fill_depth
    idx = np.clip(np.searchsorted(run.log.t, liq.surface_t), 0, len(run.log.t) - 1)
    frames = run.ladle_frames[idx]
    n = liq.surface_points.shape[0]
    local = np.concatenate([np.broadcast_to(liq.surface_points, (len(idx), n, 2)),
                            (fill + liq.surface_height)[..., None]], axis=2) + liq.bottom_offset
    world = np.einsum("sij,spj->spi", frames[:, :3, :3], local) + frames[:, None, :3, 3]
    u = np.clip(liq.surface_height / 0.02, -1.0, 1.0)[..., None]
    colors = np.where(u > 0, (1 - u) * np.array([90, 170, 255]) + u * np.array([255, 60, 40]),
                      (1 + u) * np.array([90, 170, 255]) - u * np.array([20, 40, 160]))
    rec.log_point_clouds_over_time("world/liquid_surface", liq.surface_t, world, colors, radius=0.005)


def log_series(rec: RerunRecorder, run: UpuRun) -> None:
    t, traj, liq = run.log.t, run.plan.trajectory, run.liquid
    labels = {"model": "pendulum, paper l_f = 0.04 m", "ladle_mode": "pendulum at the ladle's first mode",
              "true": "plant: mean surface tilt", "centre": "plant: slope at centre"}
    for name, values in run.slosh.series().items():
        rec.log_scalars(f"plots/slosh/{name}", run.slosh.t, values, name=f"{labels[name]} [rad]")
    for axis, col in (("x", 0), ("z", 2)):
        rec.log_scalars(f"plots/acceleration/planned_{axis}", traj.t[::4], traj.acceleration[::4, col],
                        name=f"planned a_{axis}, tilt centre [m/s^2]")
        rec.log_scalars(f"plots/acceleration/actual_{axis}", liq.t, liq.accel_world[:, col],
                        name=f"actual a_{axis}, liquid bottom (PyBullet) [m/s^2]")
    rec.log_scalars("plots/tilt/planned", traj.t[::4], np.degrees(traj.tilt[::4]), name="planned [deg]")
    rec.log_scalars("plots/tilt/actual", t, np.degrees(run.pose_actual[:, 3]), name="actual [deg]")
    for k, name in enumerate(ACTUATORS):
        prismatic = name.endswith("_p")
        scale, unit = (1e3, "mm") if prismatic else (np.degrees(1.0), "deg")
        rec.log_scalars(f"plots/following_error/{name}", t, run.log.following_error[:, k] * scale,
                        name=f"{name} [{unit}]")
    rec.log_scalars("plots/tracking_error/position", t, run.position_error * 1e3, name="|position| [mm]")
    rec.log_scalars("plots/tracking_error/tilt", t, np.degrees(run.tilt_error), name="|tilt| [deg]")
    rec.log_scalars("plots/tracking_error/off_axis", t, np.degrees(run.off_axis), name="off-axis rotation [deg]")
    rec.log_scalars("plots/loop_closure/position", t, run.loop_closure[:, 0] * 1e3, name="position [mm]")
    rec.log_scalars("plots/loop_closure/rotation", t, np.degrees(run.loop_closure[:, 1]), name="rotation [deg]")


def record_upu_run(run: UpuRun, rrd_path: Path) -> Path:
    rec = RerunRecorder(rrd_path, application_id="pourbench")
    rec.log_blueprint(default_blueprint())
    rec.log_urdf(URDF_PATH, UPU_PREFIX)
    rec.log_joint_columns(UPU_PREFIX, run.log.t, run.joint_names, run.joint_values)
    log_scene(rec, run)
    log_surface(rec, run)
    log_series(rec, run)
    rec.close()
    return rrd_path
