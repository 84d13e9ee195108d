"""One run pipeline for every robot and every driver, stage by stage:

    scenario -> rig.plan() (planner: path, tilt, timing; robot: IK per sample, named errors)
             -> check_setpoint_stream (the whole stream against the robot's axes, before anything
             starts;
                with --max-travel, each axis's travel from the start against its cap)
             -> check_rig_plan() (the liquid's model on the planned motion: a plan that spills is
             refused) -> rig.open_plant() (the robot's physics world, the liquid riding on it, the
             level sensors) -> open_driver(options.driver, DriveRequest) (sim | can: local drives on
             this plant, or remote) -> run_setpoints (enable, the axes at the stream's start and
             held there (--hold), one setpoint per
                cycle, the robot's interlock on every write, quick stop)
             -> plant.finish() (plant truth on the plan's clock: the robot's record)
             -> RunResult (record, feedback levels, the driver's diagnostics and bus files)

The outputs (recording, CSV, plots, summary) are written from the result by `bench.run.outputs`.
Remote drives (`options.remote`): no plant in this process; the record is what crossed the bus.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bench.plant.spill_margin import check_rig_plan
from bench.rigs.base import Plan, rig_for
from bench.run.loop import CycleLog, run_setpoints, stream_rows
from bench.run.options import RunOptions, max_travel_caps
from bench.run.signals import hold_signals
from drivers.base import Diagnostics
from drivers.registry import DriveRequest, backend, open_driver
from drivers.start_check import check_travel
from drivers.trajectory_check import check_setpoint_stream
from robots.seam import Robot
from scenarios import Scenario


@dataclass(frozen=True)
class RunResult:
    scenario: Scenario
    options: RunOptions
    robot: Robot
    plan: Plan
    log: CycleLog  # on the driver's clock (a CAN bring-up's cycles included)
    levels: np.ndarray | None  # (M, 2) m: the level sensors as the driver delivered them, per cycle
    stream_peaks: dict[str, np.ndarray]
    record: Any | None  # the rig's record with plant truth (TankRun, UpuRun); None: remote drives
    diagnostics: Diagnostics
    planned_spill: Any = (
        None  # bench.plant.spill_margin.SpillMargin of the plan in the liquid's model
    )
    sensor_spacing: float | None = (
        None  # m between the rig's level sensors (formula 38's Bp); None: none
    )

    @property
    def bus_log(self) -> Path | None:
        return self.diagnostics.bus_log


def run_scenario(
    sc: Scenario,
    options: RunOptions | None = None,
    work_dir: Path | None = None,
    *,
    held_signals: list[int] | None = None,
    on_start: Callable[[], None] | None = None,
) -> RunResult:
    """The whole run. `work_dir`: where the bus files go (the run's staging folder). Inside
    `bench.run.signals.interrupt_on_signals`, SIGINT/SIGTERM during the loop quick-stop the
    drives and the run ends early with what was recorded; after the loop, signals are held in
    `held_signals`. `on_start` is called once the plan passed every check and the drives are
    configured, right before the motion (a refused plan or option never reaches it)."""
    options = options or RunOptions()
    rig = rig_for(sc)
    plan = rig.plan()
    robot = rig.robot
    peaks = check_setpoint_stream(plan.control_t, plan.q, robot.axes)
    if options.max_travel:
        check_travel(
            plan.control_t, plan.q, robot.axes, max_travel_caps(options.max_travel, robot.axes)
        )
    # refuses a plan whose liquid would go over the rim, in the rig's liquid model
    planned_spill = check_rig_plan(rig.spill_model(), plan.trajectory)
    # setpoint k is the pose at the END of cycle k: the drive interpolates toward it
    stream = plan.q[1:]
    rows = stream_rows(robot.axes, sc.bench.control_period, len(stream))
    plant = None if options.remote else rig.open_plant(plan, rows)
    levels = np.full((rows, 2), np.nan) if rig.has_level_sensors else None
    try:
        request = DriveRequest(
            axes=robot.axes,
            cycle_time=sc.bench.control_period,
            physics_dt=sc.bench.physics_dt,
            plant=None if plant is None else plant.world,
            levels=None if plant is None else plant.levels,
            sensor_node=rig.has_level_sensors,
            guard=robot.setpoint_guard(plan.q[0]),
            realtime=options.realtime,
            channel=options.channel,
            drives=options.drives,
            hardware=options.hardware,
            inject=options.inject,
            eds=options.eds,
            log_dir=work_dir,
            survey=options.survey,
            position_mode=options.position_mode,
            scale=options.scale,
            bus=options.bus,
        )
        driver = open_driver(options.driver, request)
        if on_start is not None:  # the plan passed its checks and the drives are up: it runs now
            on_start()

        def on_cycle(k: int, fb) -> None:
            if plant is not None:
                plant.sample(k, fb)
            if levels is not None and fb.levels is not None:
                levels[k] = fb.levels

        try:
            log = run_setpoints(
                driver,
                stream,
                realtime=options.realtime,
                on_cycle=on_cycle,
                label=sc.name,
                start_pose=plan.q[0],
                start=options.start_check,
            )
        finally:
            driver.close()
        diagnostics = driver.diagnostics()
    finally:
        if plant is not None:
            plant.close()
    got = None if levels is None else levels[: len(log.t)]
    with hold_signals(held_signals if held_signals is not None else []):
        over_bus = backend(options.driver).bus
        record = (
            None if plant is None else plant.finish(log, robot.urdf_text(), peaks, over_bus, got)
        )
    return RunResult(
        scenario=sc,
        options=options,
        robot=robot,
        plan=plan,
        log=log,
        levels=got,
        stream_peaks=peaks,
        record=record,
        diagnostics=diagnostics,
        planned_spill=planned_spill,
        sensor_spacing=rig.sensor_spacing,
    )
