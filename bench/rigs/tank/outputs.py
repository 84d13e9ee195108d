"""The tank rigs' `RunOutputs`: the rerun recording, the joint CSV, the plots and the summary
keys of a finished run of any robot carrying the water tank, written into the run's staging
folder (`bench.run.outputs` adds the keys every run has and summary.json)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.estimates.slosh_estimates import slosh_labels
from bench.rigs.tank.recording import Camera, record_tank_run, view_names
from bench.rigs.tank.run import TankRun
from bench.run.summary import RigFigures


def write_joint_csv(path: Path, run: TankRun) -> None:
    axes = run.robot.axes
    header = (
        ["t_s"]
        + [f"{a.name}_cmd_{a.unit}" for a in axes]
        + [f"{a.name}_act_{a.unit}" for a in axes]
        + ["container_x_m", "container_y_m", "container_z_m"]
    )
    data = np.column_stack(
        [run.log.t, run.log.demand, run.log.position, run.container_actual[:, :3, 3]]
    )
    np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")


def summary(run: TankRun, wall_time: float) -> RigFigures:
    sc = run.scenario
    slosh = run.slosh.peaks(run.plan.trajectory.arrival)
    return {
        "motion_start_s": run.plan.trajectory.motion_start,
        "arrival_s": run.plan.trajectory.arrival,
        "peak_container_error_m": float(run.container_error.max()),
        "final_container_error_m": float(run.container_error[-1]),
        **axis_peaks(run),
        "slosh_rad": slosh,
        "slosh_labels": slosh_labels(sc),
        "peak_phi_model_rad": slosh["model"]["peak"],
        "peak_phi_formula38_rad": slosh["formula38"]["peak"],
        "peak_phi_true_rad": slosh["true"]["peak"],
        "residual_phi_true_rad": slosh["true"]["residual"],
        "timing_method": sc.timing.method,
        "motion_time_s": run.plan.trajectory.arrival - run.plan.trajectory.motion_start,
        "min_time_plan": _min_time_plan(run),
        "peak_slosh_time_s": float(run.slosh.t[int(np.argmax(np.abs(run.slosh.true)))]),
        "review": {
            "root_frame": run.robot.root_frame,
            "carried_frame": run.robot.carried_link,
            "planned_start_position_m": [float(v) for v in run.plan.trajectory.position[0]],
            "planned_end_position_m": [float(v) for v in run.plan.trajectory.position[-1]],
            "carried_record": {
                "file": "joint_trajectory.csv",
                "columns": ["container_x_m", "container_y_m", "container_z_m"],
            },
            "views": list(view_names(run.robot)),
        },
        "sensor_rate_hz": sc.bench.sensor_rate,
        "slosh_from_bus_rad": _bus_slosh(run),
        "liquid_model_invalid": run.liquid.invalid_reason or None,
    }


def _min_time_plan(run: TankRun) -> dict | None:
    """The whole-path plan's figures (a curved path), or None: the planner's summary is loaded
    only then."""
    if run.plan.timing is None:
        return None
    from bench.record.timing_summary import min_time_summary

    return min_time_summary(run.plan.timing)


def axis_peaks(run: TankRun) -> dict[str, list[float]]:
    """Per axis: peak following error, setpoint velocity and acceleration, keyed with the axes'
    unit (rad for revolute axes, m for linear ones; a robot with both would need one key per
    unit, none has)."""
    units = {a.unit for a in run.robot.axes}
    if len(units) != 1:
        raise ValueError(
            f"axes of {run.robot.name} mix units {sorted(units)}: one key per unit is not written"
        )
    u = units.pop()
    log = run.log
    return {
        f"peak_following_error_{u}": [float(v) for v in np.abs(log.following_error).max(axis=0)],
        f"peak_setpoint_velocity_{u}_s": [float(v) for v in run.setpoint_peaks["peak_velocity"]],
        f"peak_setpoint_acceleration_{u}_s2": [
            float(v) for v in run.setpoint_peaks["peak_acceleration"]
        ],
    }


def _bus_slosh(run: TankRun) -> dict[str, float] | None:
    """Formula 38 from the levels the CAN master decoded: what the master alone would report."""
    phi = run.bus_formula38
    if phi is None:
        return None
    moving = run.log.t <= run.plan.trajectory.arrival
    return {
        "formula38_peak": float(np.max(np.abs(phi[moving]))) if moving.any() else 0.0,
        "formula38_residual": float(np.max(np.abs(phi[~moving]))) if (~moving).any() else 0.0,
    }


class TankOutputs:
    def __init__(self, camera: Camera) -> None:
        self.camera = camera  # the robot's view of its tank in the recording's 3D scene

    def summary(self, run: TankRun, wall_time: float) -> dict:
        return summary(run, wall_time)

    def write_files(self, run: TankRun, stage: Path, stamp: str, plots: bool = True) -> None:
        """Recording, CSV and (with `plots`: matplotlib is imported only then) plots of `run`
        into `stage`."""
        (stage / f"{run.scenario.name}.urdf").write_text(run.urdf_text)
        record_tank_run(
            run, stage / f"{stamp}.rrd", stage / f"{run.scenario.name}.urdf", self.camera
        )
        write_joint_csv(stage / "joint_trajectory.csv", run)
        if plots:
            from bench.rigs.tank.plots import plot_acceleration, plot_container_tracking, plot_slosh

            plot_container_tracking(run, stage / "container_tracking.png")
            plot_slosh(run, stage / "slosh_phi.png")
            plot_acceleration(run, stage / "acceleration.png")
