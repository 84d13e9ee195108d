"""The arm's rig: the UR5e carrying the water tank (`bench.rigs.tank`), on the IK branch of the
scenario's seed, seen from the front and above."""

from __future__ import annotations

import numpy as np

from bench.rigs.tank.plan import container_geometry
from bench.rigs.tank.recording import Camera
from bench.rigs.tank.rig import TankRig
from robots.arm.robot import ArmRobot
from scenarios import Scenario

SHIPPED_SCENARIO = "water_tank"  # the scenario a log of this robot is reviewed against by default
CAMERA = Camera(eye=(0.55, -0.75, 0.35))


def arm_robot(sc: Scenario) -> ArmRobot:
    """The UR5e with the scenario's container, on the IK branch of its seed."""
    return ArmRobot(container_geometry(sc), np.asarray(sc.arm.ik_seed))


class ArmRig(TankRig):
    def __init__(self, sc: Scenario) -> None:
        super().__init__(sc, arm_robot(sc))


def rig(sc: Scenario) -> ArmRig:
    return ArmRig(sc)


def outputs():
    """The tank's `RunOutputs` with the arm's view (imported on use: rerun and matplotlib)."""
    from bench.rigs.tank.outputs import TankOutputs

    return TankOutputs(CAMERA)
