"""The linear stage's world as a driver's plant, shared by the driver and plant contracts (the
simulator's, the plant's and the CAN driver's over `virtual`): the stage with the linear_stage
scenario's tank, its start, and a drive too weak for the contract's fast move. Light on imports:
the CAN contract's file is collected in the vcan guest too, where every import runs under TCG."""

from __future__ import annotations

import dataclasses

import numpy as np

import scenarios
from bench.rigs.tank.plan import container_geometry
from robots.stage.geometry import STAGE, StageSpec
from robots.stage.robot import StageRobot

# the stage's carriage at the linear_stage scenario's start, 0.1 m along its 0-0.5 m stroke
STAGE_START = np.array([0.1])
# A rail motor of 1 N for the following-error tests: the contract's fast move (0.1 m in 0.5 s,
# quintic, peak 2.3 m/s^2) asks 4.07 kg x 2.3 m/s^2 = 9.4 N of it, so the carriage falls behind
# (measured: 28 mm behind at the worst, beyond the stage's own 1 mm window from the 20th cycle, on
# the simulator and over CAN alike). The shipped 200 N motor tracks that move to rounding (1.1e-16
# m): no window a drive could be set to is exceeded.
WEAK_STAGE = dataclasses.replace(STAGE, max_force=1.0)


def stage_robot(spec: StageSpec = STAGE) -> StageRobot:
    """The stage with the linear_stage scenario's tank on its deck."""
    return StageRobot(container_geometry(scenarios.load("linear_stage")), spec)
