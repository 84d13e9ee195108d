"""A run against drives in another process (or real drives): the master side only.

This process plans, solves the IK, checks the stream and drives the bus; it has no plant. Everything it
records came off the bus: actual joint positions (TPDO 0x6064) and both liquid levels (the sensor node's TPDO),
so its slosh estimate is what the paper's experiment could measure. The plant side (`bench drives --scenario`)
writes its ground truth into a recording with the same recording id; open both files together in rerun.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench.arm_plan import ArmPlan, plan_arm
from bench.arm_world import arm_axes
from bench.drive_setup import check_channel
from bench.formula38 import phi_formula38, phi_two_point
from bench.loop import CycleLog, log_rows, run_setpoints
from bench.recorder import RerunRecorder
from bench.run_folder import staged_run_folder
from bench.run_outputs import versions
from drivers.can_driver import CanDriver
from drivers.sensor_node import SENSOR_NODE_ID
from drivers.trajectory_check import check_setpoint_stream
from robots.arm_kinematics import ArmKinematics
from robots.arm_urdf import arm_urdf
from robots.ur5e import UR5E
from scenarios import Scenario


@dataclass(frozen=True)
class MasterRun:
    scenario: Scenario
    plan: ArmPlan
    log: CycleLog
    levels: np.ndarray         # (M, 2) m, decoded from the sensor node's TPDO
    channel: str
    bus_log: Path


def run_master(sc: Scenario, channel: str, log_dir: Path, *, hardware: bool = False,
               realtime: bool = False, eds: Path | None = None) -> MasterRun:
    plan = plan_arm(sc)
    axes = arm_axes()
    check_setpoint_stream(plan.control_t, plan.q, axes)
    nodes = list(range(1, len(axes) + 1))
    check_channel(channel, nodes, hardware)
    log_path = log_dir / "bus.log"
    # generous bounds (not pacing): drives in another process, or an emulated kernel, answer late
    driver = CanDriver(axes, sc.bench.control_period, channel=channel, node_ids=nodes, sensor_id=SENSOR_NODE_ID,
                       physics_dt=sc.bench.physics_dt, log_path=log_path, realtime=realtime, boot_timeout=10.0,
                       sync_timeout=2.0, eds=eds)
    levels = np.empty((log_rows(driver, len(plan.q) - 1), 2))
    try:
        log = run_setpoints(driver, plan.q[1:], realtime=realtime, label=sc.name,
                            on_cycle=lambda k, _fb: levels.__setitem__(k, driver.read_levels()))
    finally:
        driver.close()
    return MasterRun(sc, plan, log, levels[: len(log.t)], channel, log_path)


def write_master_run(run: MasterRun, out_root: Path, recording_id: str | None) -> Path:
    from drivers.dry_run import dry_run_report

    sc, log = run.scenario, run.log
    bp = run.plan.container.sensor_spacing
    phi38 = phi_formula38(run.levels[:, 0], run.levels[:, 1], bp)
    phi2 = phi_two_point(run.levels[:, 0], run.levels[:, 1], bp)
    actual = ArmKinematics().container_pose(log.position, run.plan.container)[:, :3, 3]
    with staged_run_folder(out_root, sc.name) as (stage, stamp):
        urdf = stage / f"{sc.name}.urdf"
        urdf.write_text(arm_urdf(run.plan.container))
        rec = RerunRecorder(stage / f"{stamp}-master.rrd", "pourbench", recording_id=recording_id)
        rec.log_urdf(urdf, "arm")
        rec.log_joint_columns("arm", log.t, UR5E.joint_names, log.position)
        rec.log_scalars("plots/slosh/formula38_bus", log.t, phi38, name="formula 38 from the bus levels [rad]")
        rec.log_scalars("plots/slosh/two_point_bus", log.t, phi2, name="two-point from the bus levels [rad]")
        for k in range(2):
            rec.log_scalars(f"plots/levels/bus_dp{k + 1}", log.t, run.levels[:, k] * 1e3, name=f"dp{k + 1} bus [mm]")
        rec.close()
        for f in run.bus_log.parent.glob(run.bus_log.stem + ".*"):
            (stage / f.name).write_bytes(f.read_bytes())
        np.savetxt(stage / "joint_trajectory.csv",
                   np.column_stack([log.t, log.demand, log.position, actual, run.levels]), delimiter=",",
                   header=",".join(["t_s"] + [f"{n}_cmd_rad" for n in UR5E.joint_names]
                                   + [f"{n}_act_rad" for n in UR5E.joint_names]
                                   + ["container_x_m", "container_y_m", "container_z_m", "dp1_m", "dp2_m"]),
                   comments="", fmt="%.9g")
        moving = log.t <= run.plan.trajectory.arrival
        doc = {
            "scenario": sc.name, "scenario_sha256": sc.sha256, "driver": "can", "drives": "remote",
            "channel": run.channel, "recording": f"{stamp}-master.rrd", "recording_id": recording_id,
            "cycles": int(len(log.t)), "duration_s": float(log.t[-1]) if len(log.t) else 0.0,
            "arrival_s": run.plan.trajectory.arrival, "faults": list(log.faults),
            "peak_following_error_rad": [float(v) for v in np.abs(log.following_error).max(axis=0)],
            "final_container_error_m": float(np.linalg.norm(actual[-1] - run.plan.trajectory.position[-1])),
            "slosh_from_bus_rad": {"formula38_peak": float(np.max(np.abs(phi38[moving]))),
                                   "two_point_peak": float(np.max(np.abs(phi2[moving])))},
            "bus_log": run.bus_log.name, "dry_run": dry_run_report(stage / run.bus_log.name),
            "loop_wall_time_s": log.wall_time, "versions": versions(),
        }
        (stage / "summary.json").write_text(json.dumps(doc, indent=2) + "\n")
    return Path(out_root) / sc.name
