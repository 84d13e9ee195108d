"""The record of a run of any robot carrying the water tank: the plan, the loop's log, the
container's actual frames, the liquid plant's record and the slosh estimates, on the plan's
clock."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.estimates.formula38 import phi_formula38
from bench.estimates.slosh_estimates import SloshEstimates
from bench.plant.liquid_rig import LiquidRecord
from bench.rigs.tank.plan import TankPlan
from bench.run.loop import CycleLog
from robots.seam import Robot
from scenarios import Scenario


@dataclass(frozen=True)
class TankRun:
    scenario: Scenario
    plan: TankPlan
    log: CycleLog
    container_actual: (
        np.ndarray
    )  # (M, 4, 4): container frame from the engine at the end of each cycle
    container_planned: np.ndarray  # (M, 3): planned container position at the same times
    axis_effort: np.ndarray  # (M, n_axes) N or N m: each motor's force over the cycle's last step
    urdf_text: str
    robot: Robot  # the robot that carried the tank: axes, URDF root and joints
    setpoint_peaks: dict[str, np.ndarray]
    liquid: LiquidRecord
    slosh: SloshEstimates
    levels_over_bus: bool = False  # the driver's levels were decoded from a bus (a sensor node)
    master_levels: np.ndarray | None = (
        None  # (M, 2) m: the levels as the driver delivered them, per cycle
    )

    @property
    def carried_frames(self) -> np.ndarray:
        """(M, 4, 4) the carried frame (the container) from the engine per cycle, as every
        robot's record has it."""
        return self.container_actual

    @property
    def bus_formula38(self) -> np.ndarray | None:
        """Formula 38 (as printed) from what crossed the bus: the master's own slosh estimate."""
        if self.master_levels is None or not self.levels_over_bus:
            return None
        return phi_formula38(
            self.master_levels[:, 0], self.master_levels[:, 1], self.plan.container.sensor_spacing
        )

    @property
    def container_error(self) -> np.ndarray:
        """(M,) m: distance of the actual container frame from the plan."""
        return np.linalg.norm(self.container_actual[:, :3, 3] - self.container_planned, axis=1)
