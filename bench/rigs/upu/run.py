"""The record of a 4-UPU run: the plan, the loop's log, the platform's actual pose and loop
closure, every leg joint for the recording, the ladle's liquid record and its slosh figures, on
the plan's clock."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.rigs.upu.ladle_liquid import LadleLiquidRecord
from bench.rigs.upu.ladle_slosh import LadleSlosh
from bench.rigs.upu.plan import UpuPlan
from bench.run.loop import CycleLog
from scenarios import Scenario


@dataclass(frozen=True)
class UpuRun:
    scenario: Scenario
    plan: UpuPlan
    log: CycleLog
    pose_actual: (
        np.ndarray
    )  # (M, 4) platform [ox, oy, oz, gamma] from the engine at the end of each cycle
    off_axis: np.ndarray  # (M,) rad: platform rotation about any axis but y
    loop_closure: np.ndarray  # (M, 2) worst loop mismatch: position m, rotation rad
    ladle_frames: np.ndarray  # (M, 4, 4) the ladle link's world transform
    axis_effort: np.ndarray  # (M, 4) N: each leg's motor force over the cycle's last step
    joint_values: np.ndarray  # (M, J) every tree joint, for the recording
    joint_names: tuple[str, ...]
    setpoint_peaks: dict[str, np.ndarray]
    liquid: LadleLiquidRecord
    slosh: LadleSlosh
    levels_over_bus: bool = (
        False  # the ladle has no level sensors: nothing of its liquid crosses a bus
    )

    @property
    def carried_frames(self) -> np.ndarray:
        """(M, 4, 4) the carried frame (the ladle) from the engine per cycle, as every robot's
        record has it."""
        return self.ladle_frames

    @property
    def pose_demand(self) -> np.ndarray:
        """(M, 4): the pose whose IK each cycle's setpoint is (the planned pose at the cycle's
        end)."""
        return self.plan.pose[1 : len(self.log.t) + 1]

    @property
    def position_error(self) -> np.ndarray:
        return np.linalg.norm(self.pose_actual[:, :3] - self.pose_demand[:, :3], axis=1)

    @property
    def tilt_error(self) -> np.ndarray:
        return np.abs(self.pose_actual[:, 3] - self.pose_demand[:, 3])
