"""The rerun recording of a pouring run: the closed-loop 4-UPU and its ladle animated from
the simulated joint values (every leg joint, so all four legs close on the platform), the planned
and the actual platform path, the pouring cup and its safety circle, the liquid surface riding on
the ladle, and the time series a reviewer reads. Every world entity sits in the URDF's root frame
`base` (= O-XYZ)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun.blueprint as rrb

from bench.record.recorder import RerunRecorder, at_start
from bench.record.surface import log_surface_mesh
from bench.record.views import scene_view, series_view
from bench.rigs.upu.run import UpuRun
from robots.upu.geometry import ACTUATORS
from robots.upu.robot import UpuRobot
from robots.upu.urdf import URDF_PATH

UPU_PREFIX = "upu"
WORLD_FRAME = "base"  # the mechanism's fixed platform: the paper's O-XYZ
WORLD_ENTITIES = (
    "world/planned_path",
    "world/platform_actual",
    "world/cup",
    "world/safety_circle",
    "world/liquid_surface",
)


VIEW_NAMES = (
    "3D scene",
    "slosh angle [rad]",
    "acceleration [m/s^2]",
    "ladle tilt [deg]",
    "following errors, legs 1-3 [mm]",
    "following error, leg-4 base [deg]",
    "platform position [mm]",
    "platform rotation [deg]",
    "spill margin [mm]",
)


def default_blueprint(run: UpuRun) -> rrb.Blueprint:
    """The whole mechanism in view (base, legs, platform, ladle and cup, from the front and
    above); one unit per panel, the legend above the data."""
    eye = rrb.EyeControls3D(
        position=[1.9, -2.6, 0.4], look_target=[0.0, 0.0, -0.45], eye_up=[0.0, 0.0, 1.0]
    )
    fe = run.log.following_error
    traj, liq = run.plan.trajectory, run.liquid
    return rrb.Blueprint(
        rrb.Horizontal(
            scene_view(eye, spacing=0.1),
            rrb.Vertical(
                series_view(VIEW_NAMES[1], "/plots/slosh", list(run.slosh.series().values())),
                series_view(
                    VIEW_NAMES[2],
                    "/plots/acceleration",
                    [traj.acceleration[:, [0, 2]], liq.accel_world[:, [0, 2]]],
                ),
                series_view(
                    VIEW_NAMES[3],
                    "/plots/tilt",
                    [np.degrees(traj.tilt), np.degrees(run.pose_actual[:, 3])],
                ),
                series_view(
                    VIEW_NAMES[4], "/plots/following_error_mm", [fe[:, :3] * 1e3], floor_span=1e-6
                ),
                series_view(
                    VIEW_NAMES[5],
                    "/plots/following_error_deg",
                    [np.degrees(fe[:, 3])],
                    floor_span=1e-6,
                ),
                series_view(
                    VIEW_NAMES[6],
                    "/plots/position_mm",
                    [run.position_error * 1e3, run.loop_closure[:, 0] * 1e3],
                    floor_span=1e-6,
                ),
                series_view(
                    VIEW_NAMES[7],
                    "/plots/rotation_deg",
                    [
                        np.degrees(run.tilt_error),
                        np.degrees(run.off_axis),
                        np.degrees(run.loop_closure[:, 1]),
                    ],
                    floor_span=1e-6,
                ),
                series_view(VIEW_NAMES[8], "/plots/spill", [liq.spill_margin * 1e3]),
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
    rec.log_static_path(
        "world/planned_path", run.plan.trajectory.position, color=(200, 200, 200), radius=0.003
    )
    rec.log_points_over_time(
        "world/platform_actual",
        *at_start(run.log.t, run.pose_actual[:, :3], start_frame(run)[:3, 3]),
        color=(30, 120, 230),
        radius=0.008,
    )


def start_frame(run: UpuRun) -> np.ndarray:
    """(4, 4) the ladle's frame in the start pose (FK of the plan's first setpoint, where the
    plant is assembled): what the recording shows at t = 0, before the first cycle's record."""
    return UpuRobot().carried_pose(run.plan.q[:1])[0]


def start_joints(run: UpuRun) -> np.ndarray:
    """(J,) every leg joint of `run.joint_names` in the start pose, closed form (as the plant
    assembles it before settling)."""
    names, values = UpuRobot().urdf_joints(run.plan.q[:1])
    at = dict(zip(names, values[0], strict=True))
    return np.array([at[n] for n in run.joint_names])


def still_surface(points: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """(P,) elevation above the still level at `points` (P, 2) of a vessel at rest in `frame`:
    level in the world, the plane -(f_x x + f_y y) / f_z with f = R^T e_z. The ladle's liquid
    starts at rest in equilibrium at the start tilt (`LadleLiquid`); its first snapshot (0.04 s)
    is this plane to 3.4 um, where the modal state alone is 2.2 mm off (measured on pouring)."""
    f = frame[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    return -(f[0] * points[:, 0] + f[1] * points[:, 1]) / f[2]


def log_surface(rec: RerunRecorder, run: UpuRun) -> None:
    """The equivalent cylinder's free surface as a mesh on the ladle's actual pose, coloured by
    height (full scale +-20 mm); at t = 0 the still surface on the start pose."""
    liq = run.liquid
    idx = np.clip(np.searchsorted(run.log.t, liq.surface_t), 0, len(run.log.t) - 1)
    start = start_frame(run)
    t, height = at_start(
        liq.surface_t, liq.surface_height, still_surface(liq.surface_points, start)
    )
    _, frames = at_start(liq.surface_t, run.ladle_frames[idx], start)
    log_surface_mesh(
        rec,
        "world/liquid_surface",
        t,
        liq.surface_points,
        height,
        run.scenario.ladle.fill_depth,
        frames,
        offset=liq.bottom_offset,
        full_scale=0.02,
    )


def log_series(rec: RerunRecorder, run: UpuRun) -> None:
    t, traj, liq = run.log.t, run.plan.trajectory, run.liquid
    labels = {
        "model": "eq. 19, paper l_f 40 mm (plan)",
        "ladle_mode": "eq. 19, ladle mode (plan)",
        "true": "plant: mean tilt",
        "centre": "plant: centre slope",
    }
    for name, values in run.slosh.series().items():
        rec.log_scalars(f"plots/slosh/{name}", run.slosh.t, values, name=f"{labels[name]} [rad]")
    for axis, col in (("x", 0), ("z", 2)):
        rec.log_scalars(
            f"plots/acceleration/planned_{axis}",
            traj.t[::4],
            traj.acceleration[::4, col],
            name=f"planned a_{axis}, tilt centre [m/s^2]",
        )
        rec.log_scalars(
            f"plots/acceleration/actual_{axis}",
            liq.t,
            liq.accel_world[:, col],
            name=f"actual a_{axis}, liquid bottom (simulated) [m/s^2]",
        )
    rec.log_scalars(
        "plots/tilt/planned", traj.t[::4], np.degrees(traj.tilt[::4]), name="planned [deg]"
    )
    rec.log_scalars("plots/tilt/actual", t, np.degrees(run.pose_actual[:, 3]), name="actual [deg]")
    for k, name in enumerate(ACTUATORS):
        prismatic = name.endswith("_p")
        scale, unit = (1e3, "mm") if prismatic else (np.degrees(1.0), "deg")
        rec.log_scalars(
            f"plots/following_error_{unit}/{name}",
            t,
            run.log.following_error[:, k] * scale,
            name=f"{name} [{unit}]",
        )
    rec.log_scalars(
        "plots/position_mm/ik_pose", t, run.position_error * 1e3, name="|platform - IK pose| [mm]"
    )
    rec.log_scalars(
        "plots/position_mm/loop_closure",
        t,
        run.loop_closure[:, 0] * 1e3,
        name="worst loop closure [mm]",
    )
    rec.log_scalars(
        "plots/rotation_deg/tilt", t, np.degrees(run.tilt_error), name="|tilt - IK tilt| [deg]"
    )
    rec.log_scalars(
        "plots/rotation_deg/off_axis", t, np.degrees(run.off_axis), name="off-axis rotation [deg]"
    )
    rec.log_scalars(
        "plots/rotation_deg/loop_closure",
        t,
        np.degrees(run.loop_closure[:, 1]),
        name="worst loop closure [deg]",
    )
    rec.log_scalars(
        "plots/spill/margin",
        liq.t,
        liq.spill_margin * 1e3,
        name="lowest freeboard along the wall to the rim (plant) [mm]",
    )


def record_upu_run(run: UpuRun, rrd_path: Path) -> Path:
    rec = RerunRecorder(rrd_path, application_id="pourbench")
    rec.log_blueprint(default_blueprint(run))
    rec.log_urdf(URDF_PATH, UPU_PREFIX)
    t, joints = at_start(run.log.t, run.joint_values, start_joints(run))
    rec.log_joint_columns(UPU_PREFIX, t, run.joint_names, joints)
    log_scene(rec, run)
    log_surface(rec, run)
    log_series(rec, run)
    rec.close()
    return rrd_path
