"""The 4-UPU's `RunOutputs`: the rerun recording, the actuator CSV, the plots and the pouring
run's summary keys, written into the run's staging folder (`bench.run.outputs` adds the keys
every run has and summary.json)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from bench.record.timing_summary import min_time_summary
from bench.rigs.upu.ladle_slosh import ladle_mode_params
from bench.rigs.upu.recording import VIEW_NAMES, record_upu_run
from bench.rigs.upu.run import UpuRun
from bench.run.summary import RigFigures
from planner.slosh.params import cylinder_omega, paper_params
from robots.physics.stepping import GRAVITY
from robots.upu.geometry import ACTUATORS
from robots.upu.urdf import URDF_PATH


def free_slosh_omega(t: np.ndarray, phi: np.ndarray, after: float) -> float | None:
    """rad/s from the mean spacing of upward zero crossings of phi(t) after `after` (None: fewer
    than 3, or a run stopped before `after`)."""
    keep = t > after
    if np.count_nonzero(keep) < 3:
        return None
    t, y = t[keep], phi[keep] - np.mean(phi[keep])
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    if len(up) < 3:
        return None
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return float(2 * np.pi / np.mean(np.diff(crossings)))


def write_actuator_csv(path: Path, run: UpuRun) -> None:
    units = ["m" if a.endswith("_p") else "rad" for a in ACTUATORS]
    header = (
        ["t_s"]
        + [f"{a}_cmd_{u}" for a, u in zip(ACTUATORS, units, strict=True)]
        + [f"{a}_act_{u}" for a, u in zip(ACTUATORS, units, strict=True)]
        + [
            "ox_m",
            "oy_m",
            "oz_m",
            "gamma_rad",
            "ik_ox_m",
            "ik_oy_m",
            "ik_oz_m",
            "ik_gamma_rad",
            "loop_closure_m",
        ]
    )
    data = np.column_stack(
        [
            run.log.t,
            run.log.demand,
            run.log.position,
            run.pose_actual,
            run.pose_demand,
            run.loop_closure[:, 0],
        ]
    )
    np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")


def summary(run: UpuRun, wall_time: float) -> RigFigures:
    sc, log, traj, lm = run.scenario, run.log, run.plan.trajectory, run.scenario.ladle
    slosh = run.slosh.peaks(traj.arrival)
    goal = np.array([traj.position[-1, 0], traj.position[-1, 2], traj.tilt[-1]])
    final = run.pose_actual[-1, [0, 2, 3]]
    g_end = GRAVITY * math.cos(float(run.liquid.tilt[-1]))
    w_meas = free_slosh_omega(run.slosh.t, run.slosh.true, traj.arrival + 0.2)
    w_pred = cylinder_omega(lm.inner_radius_equivalent, lm.fill_depth, g_end)
    paper, own = paper_params(), ladle_mode_params(lm.inner_radius_equivalent, lm.fill_depth)
    ferr = np.abs(log.following_error).max(axis=0)
    return {
        "robot": "upu",
        "motion_start_s": traj.motion_start,
        "arrival_s": traj.arrival,
        "timing_method": lm.timing,
        "motion_time_s": traj.arrival - traj.motion_start,
        "peak_path_acceleration_m_s2": (
            lm.peak_path_acceleration
            if run.plan.timing is None
            else float(
                np.max(
                    np.abs(
                        run.plan.timing.profile.evaluate(
                            np.linspace(0.0, run.plan.timing.duration, 2001)
                        )[2]
                    )
                )
            )
        ),
        "min_time_plan": min_time_summary(run.plan.timing),
        "path": {
            "method": sc.path_plan.method,
            "seed": sc.path_plan.seed,
            "length_m": run.plan.path.length,
            "iterations": run.plan.path_iterations,
            "cpu_time_s": run.plan.path_cpu_s,
            "tilt_range_rad": [float(run.plan.path.tilt.min()), float(run.plan.path.tilt.max())],
            "min_clearance_beyond_r_m": float(np.min(run.plan.path.clearance)),
            "timed_curve_max_deviation_m": run.plan.path_smoothing_m,
        },
        "peak_platform_error_m": float(run.position_error.max()),
        "peak_container_error_m": float(
            run.position_error.max()
        ),  # the carried frame: the ladle's tilt centre
        "peak_platform_tilt_error_rad": float(run.tilt_error.max()),
        "peak_off_axis_rotation_rad": float(run.off_axis.max()),
        "final_goal_error_m": float(np.linalg.norm(final[:2] - goal[:2])),
        "final_goal_tilt_error_rad": float(abs(final[2] - goal[2])),
        "peak_loop_closure_m": float(run.loop_closure[:, 0].max()),
        "peak_loop_closure_rad": float(run.loop_closure[:, 1].max()),
        "axes": list(ACTUATORS),
        "peak_following_error": [float(v) for v in ferr],
        "peak_setpoint_velocity": [float(v) for v in run.setpoint_peaks["peak_velocity"]],
        "peak_setpoint_acceleration": [float(v) for v in run.setpoint_peaks["peak_acceleration"]],
        "slosh_rad": slosh,
        "slosh_labels": {
            "model": "pendulum eq. 19, planned motion, the paper's l_f = 40 mm",
            "ladle_mode": f"pendulum eq. 19, planned motion, the ladle's first mode (l_f = "
            f"{own.length * 1e3:.0f} mm)",
            "true": "plant truth: mean surface tilt to the horizontal",
            "centre": "plant: surface slope at the centre, to the horizontal",
        },
        "peak_slosh_time_s": float(run.slosh.t[int(np.argmax(np.abs(run.slosh.true)))]),
        "review": {
            "root_frame": "base",
            "carried_frame": "ladle",
            "planned_start_position_m": [float(v) for v in traj.position[0]],
            "planned_end_position_m": [float(v) for v in traj.position[-1]],
            "carried_record": {  # the platform's origin o is the ladle frame's (the tilt centre)
                "file": "actuator_trajectory.csv",
                "columns": ["ox_m", "oy_m", "oz_m"],
            },
            "views": list(VIEW_NAMES),
        },
        "peak_phi_model_rad": slosh["model"]["peak"],
        "peak_phi_true_rad": slosh["true"]["peak"],
        "residual_phi_true_rad": slosh["true"]["residual"],
        "liquid": {
            "equivalent_radius_m": lm.inner_radius_equivalent,
            "fill_depth_m": lm.fill_depth,
            "g_eff_at_goal_m_s2": g_end,
            "free_slosh_omega_measured_rad_s": w_meas,
            "first_mode_omega_at_goal_rad_s": w_pred,
            "first_mode_omega_upright_rad_s": cylinder_omega(
                lm.inner_radius_equivalent, lm.fill_depth, GRAVITY
            ),
            "paper_omega_n_rad_s": paper.omega_n,
            "paper_l_f_m": paper.length,
            "ladle_mode_l_f_m": own.length,
        },
    }


class UpuOutputs:
    def summary(self, run: UpuRun, wall_time: float) -> dict:
        return summary(run, wall_time)

    def write_files(self, run: UpuRun, stage: Path, stamp: str, plots: bool = True) -> None:
        """Recording, CSV and (with `plots`) plots of `run` into `stage`."""
        shutil.copyfile(URDF_PATH, stage / URDF_PATH.name)
        record_upu_run(run, stage / f"{stamp}.rrd")
        write_actuator_csv(stage / "actuator_trajectory.csv", run)
        if plots:
            from bench.rigs.upu.plots import plot_acceleration, plot_path_xz, plot_slosh, plot_tilt

            plot_path_xz(run, stage / "path_xz.png")
            plot_slosh(run, stage / "slosh_phi.png")
            plot_tilt(run, stage / "tilt.png")
            plot_acceleration(run, stage / "acceleration.png")


OUTPUTS = UpuOutputs()
