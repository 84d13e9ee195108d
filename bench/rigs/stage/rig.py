"""The linear stage's rig: the one-axis shake table carrying the water tank (`bench.rigs.tank`),
its [path] a straight move along the rail, seen from the side."""

from __future__ import annotations

from bench.rigs.tank.plan import container_geometry
from bench.rigs.tank.recording import Camera
from bench.rigs.tank.rig import TankRig
from robots.stage.robot import StageRobot
from scenarios import Scenario

SHIPPED_SCENARIO = "linear_stage"  # the scenario a log of this robot is reviewed against by default
CAMERA = Camera(eye=(0.0, -0.9, 0.3), lift=0.0)


class StageRig(TankRig):
    def __init__(self, sc: Scenario) -> None:
        super().__init__(sc, StageRobot(container_geometry(sc)))


def rig(sc: Scenario) -> StageRig:
    return StageRig(sc)


def outputs():
    """The tank's `RunOutputs` with the stage's view (imported on use: rerun and matplotlib)."""
    from bench.rigs.tank.outputs import TankOutputs

    return TankOutputs(CAMERA)
