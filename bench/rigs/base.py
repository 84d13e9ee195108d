"""The two interfaces the run pipeline needs of a robot's rig, and the registry of rigs by
`scenario.robot`.

A `Rig` plans the scenario for its robot (the planner stage and the robot's IK) and opens its
`Plant` (the robot's physics world with the liquid riding on it and the level sensors, if any). The
plant samples the world once per cycle and finally turns the loop's log into the robot's record
(`TankRun`, `UpuRun`). `RunOutputs` writes a finished record into a run folder. The arm
(`bench.rigs.tank.rig`) and the 4-UPU (`bench.rigs.upu.rig`) each implement all three.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from drivers.base import Feedback
from drivers.plant import LevelSource
from planner.trajectory import Trajectory
from robots.seam import Robot, RobotWorld
from scenarios import Scenario


class Plan(Protocol):
    trajectory: Trajectory  # the carried frame's motion on the physics grid
    control_t: np.ndarray  # (M,) s: control cycle times
    q: np.ndarray  # (M, n_axes): the joint stream, setpoint k+1 is the pose at the end of cycle k


class Plant(Protocol):
    world: RobotWorld
    levels: (
        LevelSource | None
    )  # the level sensors' latest reading (None: the rig has no level sensors)

    def sample(self, k: int, fb: Feedback) -> None:
        """Record cycle k from the world (called by the loop after every cycle, ramps included)."""
        ...

    def finish(self, result_log: Any, diagnostics: Any, options: Any) -> Any:
        """The robot's record of the run (plant truth on the plan's clock)."""
        ...

    def write_truth(self, run_dir: Path, recording_id: str | None) -> Path | None:
        """The plant's own recording (a plant process of a remote run); None if nothing ran."""
        ...

    def close(self) -> None: ...


class Rig(Protocol):
    robot: Robot
    scenario: Scenario
    has_level_sensors: bool

    def plan(self) -> Plan: ...

    def spill_model(self) -> tuple[Any, Any, Any]:
        """(vessel, liquid plant, plant origin in the carried frame or None): the liquid's model
        a plan is refused with before anything starts (`spill_margin.check_rig_plan`), and any
        motion is judged in (the timing table's rows too)."""
        ...

    def open_plant(self, plan: Plan, rows: int) -> Plant:
        """The plant at the plan's start, with room for `rows` per-cycle samples."""
        ...


class RunOutputs(Protocol):
    def summary(self, record: Any, wall_time: float) -> dict:
        """The rig's summary keys of `record` (the verdict reads them before any file is
        written)."""
        ...

    def write_files(self, record: Any, stage: Path, stamp: str, plots: bool = True) -> None:
        """The recording `STAMP.rrd`, the URDF it shows, the CSV and (with `plots`) the plots of
        `record` into `stage`."""
        ...


#: scenario.robot -> module with `rig(scenario) -> Rig` and `outputs() -> RunOutputs`
RIGS = {
    "arm": "bench.rigs.arm.rig",
    "upu": "bench.rigs.upu.rig",
    "stage": "bench.rigs.stage.rig",
}


def rig_module(robot: str):
    if robot not in RIGS:
        raise ValueError(f"scenario.robot = {robot!r}: must be one of {sorted(RIGS)}")
    return importlib.import_module(RIGS[robot])


def rig_for(sc: Scenario) -> Rig:
    return rig_module(sc.meta.robot).rig(sc)
