"""The `JointPlant` contract (what a driver or a simulated drive needs of the plant), one class
subclassed for the ideal servo plant and the robots' PyBullet worlds (arm, 4-UPU, linear stage):
the clock counts physics steps, a CSP cycle ends on its target, a held plant stays where it is."""

from __future__ import annotations

import numpy as np
import pytest

import scenarios
from bench.rigs.arm.rig import arm_robot
from drivers.sim.servo_plant import ServoPlant
from robots.upu.kinematics import forward_kinematics, inverse_kinematics
from robots.upu.robot import UpuRobot
from tests.drivers.stage_plant import STAGE_START, stage_robot
from tests.drivers.test_sim_driver_on_robots import UPU_START


class PlantContract:
    #: how close the end of a slow cycle train comes to its target (the plant's own servo)
    reach_tolerance: float = 1e-4

    def make_plant(self):
        raise NotImplementedError

    def delta(self, q0: np.ndarray) -> np.ndarray:
        return np.full_like(q0, 0.01)

    @pytest.fixture
    def plant(self):
        p = self.make_plant()
        yield p
        if hasattr(p, "close"):
            p.close()

    def test_the_clock_counts_physics_steps(self, plant) -> None:
        t0 = plant.time
        plant.step(3)
        assert plant.time == pytest.approx(t0 + 3 * plant.physics_dt, abs=1e-12)

    def test_cycles_toward_a_target_end_on_it(self, plant) -> None:
        q0, _ = plant.joint_state()
        q0 = np.array(q0, dtype=float)
        target = q0 + self.delta(q0)
        n = 100  # 0.4 s of 4 ms cycles, a smooth ramp
        for k in range(1, n + 1):
            u = k / n
            s = u**3 * (10 - 15 * u + 6 * u * u)
            prev = q0 + (u - 1 / n) ** 3 * (10 - 15 * (u - 1 / n) + 6 * (u - 1 / n) ** 2) * (
                target - q0
            )
            plant.move_cycle(prev, q0 + s * (target - q0), 4)
        for _ in range(50):
            plant.move_cycle(target, target, 4)
        q, qd = plant.joint_state()
        assert np.max(np.abs(np.asarray(q) - target)) < self.reach_tolerance
        assert np.max(np.abs(qd)) < 1e-2

    def test_a_held_plant_stays_put(self, plant) -> None:
        plant.hold()
        q0, _ = plant.joint_state()
        q0 = np.array(q0, dtype=float)
        plant.step(200)
        q, _ = plant.joint_state()
        assert np.max(np.abs(np.asarray(q) - q0)) < self.reach_tolerance


class TestServoPlant(PlantContract):
    def make_plant(self):
        return ServoPlant(3, 1e-3, initial=np.array([0.1, -0.2, 0.3]))


class TestArmWorld(PlantContract):
    def make_plant(self):
        robot = arm_robot(scenarios.load("water_tank"))
        q0 = robot.joint_stream(np.zeros(1), np.array([[0.5, 0.0, 0.3]]), np.zeros(1))[0]
        return robot.open_world(q0, 1e-3)


class TestUpuWorld(PlantContract):
    def make_plant(self):
        return UpuRobot(settle=0.5).open_world(inverse_kinematics(UPU_START), 1e-3)

    def delta(self, q0: np.ndarray) -> np.ndarray:
        """A 10 mm move of the platform in x, as leg lengths (a closed loop moves its legs
        together)."""
        return inverse_kinematics(forward_kinematics(q0) + np.array([0.01, 0.0, 0.0, 0.0])) - q0


class TestStageWorld(PlantContract):
    """The carriage 10 mm along the rail (the contract's default delta) from the linear_stage
    scenario's start."""

    # Nothing loads the rail's axis (it is horizontal) and the ramp (10 mm in 0.4 s, peak 0.36
    # m/s^2) asks 1.5 N of the 200 N motor: the velocity motor makes each cycle's velocity in full,
    # so every cycle ends on its target to rounding (measured: 1.4e-17 m off the target, held 0.0 m;
    # 1e-12 m leaves room for the float sums' order).
    reach_tolerance = 1e-12

    def make_plant(self):
        return stage_robot().open_world(STAGE_START, 1e-3)
