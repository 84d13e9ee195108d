"""The outputs of a run against drives in another process (or real drives), for either robot: the
master had no plant, so everything here came off the bus. Actual axis positions (TPDO 0x6064)
animate the robot from its URDF and give the carried frame by forward kinematics; the level
sensors' TPDO, where the rig has them, give formula 38 and the two-point slope. The plant side
(`bench drives --scenario`) writes its ground truth into a recording with the same recording id;
open both files together in rerun."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.estimates.formula38 import phi_formula38, phi_two_point
from bench.record.recorder import RerunRecorder, at_start
from bench.run.summary import MasterFigures


def write_master_outputs(result, stage: Path, stamp: str) -> MasterFigures:
    """Recording, CSV of `result` (a remote `RunResult`) into `stage`; returns its summary keys."""
    sc, log, robot, plan = result.scenario, result.log, result.robot, result.plan
    urdf = robot.write_urdf(stage / f"{sc.name}.urdf")
    carried = robot.carried_pose(log.position)[:, :3, 3]
    offset = (
        float(log.t[0] - plan.control_t[1]) if len(log.t) else 0.0
    )  # the bring-up's cycles before the stream
    planned = np.column_stack(
        [
            np.interp(log.t - offset, plan.trajectory.t, plan.trajectory.position[:, k])
            for k in range(3)
        ]
    )
    rec = RerunRecorder(
        stage / f"{stamp}-master.rrd", "pourbench", recording_id=result.options.recording_id
    )
    rec.log_urdf(urdf, robot.name)
    t_rec, q_rec = at_start(log.t, log.position, plan.q[0])  # the plant starts at plan.q[0]
    rec.log_joint_columns(robot.name, t_rec, *robot.urdf_joints(q_rec))
    columns = [log.t, log.demand, log.position, carried]
    header = (
        ["t_s"]
        + [f"{a.name}_cmd_{a.unit}" for a in robot.axes]
        + [f"{a.name}_act_{a.unit}" for a in robot.axes]
        + [f"{robot.carried_link}_x_m", f"{robot.carried_link}_y_m", f"{robot.carried_link}_z_m"]
    )
    slosh, per = None, {}
    if result.levels is not None and result.sensor_spacing is not None:
        bp = result.sensor_spacing
        phi38 = phi_formula38(result.levels[:, 0], result.levels[:, 1], bp)
        phi2 = phi_two_point(result.levels[:, 0], result.levels[:, 1], bp)
        rec.log_scalars(
            "plots/slosh/formula38_bus", log.t, phi38, name="formula 38 from the bus levels [rad]"
        )
        rec.log_scalars(
            "plots/slosh/two_point_bus", log.t, phi2, name="two-point from the bus levels [rad]"
        )
        for k in range(2):
            rec.log_scalars(
                f"plots/levels/bus_dp{k + 1}",
                log.t,
                result.levels[:, k] * 1e3,
                name=f"dp{k + 1} bus [mm]",
            )
        moving = (log.t - offset) <= plan.trajectory.arrival
        slosh = {
            "formula38_peak": float(np.max(np.abs(phi38[moving]))),
            "two_point_peak": float(np.max(np.abs(phi2[moving]))),
        }
        after = ~moving
        per = {
            name: {
                "peak": float(np.max(np.abs(v[moving]))),
                "residual": float(np.max(np.abs(v[after]))) if after.any() else None,
            }
            for name, v in (("formula38", phi38), ("two_point", phi2))
        }
        columns.append(result.levels)
        header += ["dp1_m", "dp2_m"]
    rec.close()
    np.savetxt(
        stage / "joint_trajectory.csv",
        np.column_stack(columns),
        delimiter=",",
        header=",".join(header),
        comments="",
        fmt="%.9g",
    )
    return {
        "recording": f"{stamp}-master.rrd",
        "arrival_s": plan.trajectory.arrival,
        "peak_following_error": [float(v) for v in np.abs(log.following_error).max(axis=0)],
        "final_carried_frame_error_m": float(
            np.linalg.norm(carried[-1] - plan.trajectory.position[-1])
        ),
        "peak_carried_frame_error_m": float(np.max(np.linalg.norm(carried - planned, axis=1))),
        "slosh_from_bus_rad": slosh,
        "slosh_rad": per,
        "slosh_labels": {
            "formula38": "formula 38 as printed, levels from the bus",
            "two_point": "two-point slope, levels from the bus",
        },
        "review": {
            "root_frame": robot.root_frame,
            "carried_frame": robot.carried_link,
            "planned_start_position_m": [float(v) for v in plan.trajectory.position[0]],
            "planned_end_position_m": [float(v) for v in plan.trajectory.position[-1]],
            "carried_record": {
                "file": "joint_trajectory.csv",
                "columns": [f"{robot.carried_link}_{a}_m" for a in "xyz"],
            },
            "views": [],
        },
    }
