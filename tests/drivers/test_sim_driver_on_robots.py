"""The simulator driver held to the driver contract on the robots' PyBullet worlds (the plants a
run uses), built through the robot seam: the UR5e with the water tank, the closed-loop 4-UPU and
the linear stage."""

from __future__ import annotations

import numpy as np

import scenarios
from bench.rigs.arm.rig import arm_robot
from drivers.base import AxisLimits
from drivers.sim.driver import SimDriver
from robots.stage.geometry import STAGE
from robots.stage.robot import StageRobot
from robots.upu.robot import UpuRobot
from tests.drivers.contract import DriverContract
from tests.drivers.stage_plant import STAGE_START, WEAK_STAGE, stage_robot

# a 4-UPU pose well inside the workspace and outside the singular band (the pouring path's start)
UPU_START = np.array([-0.14, 0.0, -0.69, np.radians(20.0)])


def _with_window(axes, window: float) -> list[AxisLimits]:
    return [
        AxisLimits(a.name, a.unit, a.lower, a.upper, a.max_velocity, a.max_acceleration, window)
        for a in axes
    ]


class TestSimDriverOnTheArm(DriverContract):
    tracking_tolerance = 2e-3
    tight_window = (
        1e-7  # PyBullet's velocity motor tracks the arm to ~1e-6 rad on the contract's fast move
    )
    robot = arm_robot(scenarios.load("water_tank"))
    q0 = robot.joint_stream(np.zeros(1), np.array([[0.5, 0.0, 0.3]]), np.zeros(1))[0]

    def make_driver(self, following_error_window: float = 0.5) -> SimDriver:
        world = self.robot.open_world(self.q0, 1e-3)
        driver = SimDriver(world, _with_window(self.robot.axes, following_error_window), 0.004)
        driver.close = world.close  # the world belongs to the test: closing the driver releases it
        return driver


class TestSimDriverOnThe4Upu(DriverContract):
    """The contract's moves are made in the platform's pose (x and z), turned into the legs by
    the IK: the actuators of a closed-loop mechanism cannot be moved one by one."""

    tracking_tolerance = 2e-3
    tight_window = 1e-7  # the closed loops track the legs to ~1e-6 m on the contract's fast move
    robot = UpuRobot(settle=0.5)

    def make_driver(self, following_error_window: float = 0.5) -> SimDriver:
        from robots.upu.kinematics import inverse_kinematics

        world = self.robot.open_world(inverse_kinematics(UPU_START), 1e-3)
        driver = SimDriver(
            world,
            _with_window(self.robot.axes, following_error_window),
            0.004,
            guard=self.robot.setpoint_guard(inverse_kinematics(UPU_START)),
        )
        driver.close = world.close
        return driver

    @staticmethod
    def _small_delta(driver, start: np.ndarray, fraction: float = 0.05) -> np.ndarray:
        from robots.upu.kinematics import forward_kinematics, inverse_kinematics

        pose = forward_kinematics(start)
        return inverse_kinematics(pose + np.array([0.4, 0.0, 0.2, 0.0]) * fraction) - start


class TestSimDriverOnTheStage(DriverContract):
    """One prismatic axis, the carriage along the rail; the tank's 2.07 kg on the 2 kg carriage."""

    # the horizontal rail loads nothing and the 200 N motor makes every cycle's velocity in full:
    # the smooth move is tracked to rounding (measured 8.3e-17 m)
    tracking_tolerance = 1e-12
    tight_window = (
        STAGE.following_error_window
    )  # the stage's own 1 mm, exceeded by the 1 N drive (WEAK_STAGE)
    robot = stage_robot()

    def make_driver(
        self, following_error_window: float = 0.5, robot: StageRobot | None = None
    ) -> SimDriver:
        robot = robot or self.robot
        world = robot.open_world(STAGE_START, 1e-3)
        driver = SimDriver(world, _with_window(robot.axes, following_error_window), 0.004)
        driver.close = world.close
        return driver

    def make_lagging_driver(self) -> SimDriver:
        return self.make_driver(self.tight_window, stage_robot(WEAK_STAGE))
