"""The robot contract (tests/robots/contract.py) over the three robots, each with its own rig's
planned motion: the UR5e arm with the water tank (water_tank), the 4-UPU with the ladle (pouring)
and the linear stage with the water tank (linear_stage)."""

from __future__ import annotations

import numpy as np
import pytest

from robots.errors import KinematicsError
from robots.seam import StreamError
from robots.upu.singularity import singularity_margin
from tests.robots.contract import RobotContract, time_named

# PyBullet hands link frames over in float32: float32(0.45 m) is 0.449999988 m (1.2e-8 off), one ulp
# below 1 m is at most 6e-8 m. The arm's and the stage's worlds are rigid chains reset exactly to q,
# so their carried frame differs from our FK by that rounding alone (measured: arm 3.0e-8 m, stage
# 7.4e-9 m, at rest and along the move).
FLOAT32_FRAME = (1e-7, 1e-7, 1e-7)


class TestArmRobot(RobotContract):
    """UR5e + water tank: analytic IK on the seed's branch."""

    scenario = "water_tank"
    tilt_sweep = 0.3  # rad: the plan is upright; +-17 deg along it (joint_path keeps the branch)
    rest_axis_tolerance = 0.0  # reset exactly (measured 0.0)
    rest_speed_tolerance = 0.0
    rest_link_speed_tolerance = 0.0
    frame_tolerance = FLOAT32_FRAME
    rotation_tolerance = 1e-10  # measured 7.0e-12 (the quaternion round trip)
    joint_value_tolerance = 0.0  # the world reads back its six axes (measured 0.0)
    # measured: 2.3e-4 of the 0.02 rad window (wrist 1, 4.6e-6 rad) at the worst cycle of the first
    # 0.4 s
    tracking_fraction = 1e-3

    def make_unreachable(self, position: np.ndarray, tilt: np.ndarray, k: int) -> str:
        position[k, 0] += 1.5  # 2 m from the base: beyond the UR5e's 0.85 m reach
        return "out of reach"


class TestUpuRobot(RobotContract):
    """4-UPU + ladle: closed-form IK, Newton FK; the world settles 2 s under gravity before its
    clock starts."""

    scenario = "pouring"
    tilt_sweep = 0.3  # rad about the plan's 20 deg: gamma in 2.8-37 deg, inside the workspace
    # The closed loops are held by welds, soft constraints in PyBullet: after the 2 s settle
    # (robots/upu/robot.py SETTLE) under the ladle's weight the actuators rest 1.5e-6 m from their
    # IK (tolerance 1e-5 m, 2 % of the legs' 0.5 mm window), still ringing at 3.8e-8 m/s (the ladle
    # frame at 1.5e-6 m/s); the platform gives way mostly along y, the direction the legs sense
    # weakly: the ladle frame sits (2.8e-6, 8.1e-5, 1.2e-6) m from FK at rest and at most (2.9e-6,
    # 1.1e-4, 4.6e-7) m from FK of the actual legs along the move, turned by up to 2.2e-5. The
    # tolerances are two to four times the worst of those, per world axis.
    rest_axis_tolerance = 1e-5
    rest_speed_tolerance = 1e-6
    rest_link_speed_tolerance = 1e-5
    frame_tolerance = (1e-5, 2.5e-4, 1e-5)
    rotation_tolerance = 5e-5
    joint_value_tolerance = (
        5e-4  # the same sag in the passive joints: measured 1.4e-4 rad (leg 3's r4)
    )
    # measured: 9.0e-3 of the 0.5 mm window (leg 2, 4.5e-6 m) at the worst cycle of the first 0.4 s
    tracking_fraction = 0.05

    def make_unreachable(self, position: np.ndarray, tilt: np.ndarray, k: int) -> str:
        position[
            k, 2
        ] = -0.30  # the platform 0.3 m below the base: leg 1 shorter than its 0.38 m stroke
        return r"leg1_p = \S+ outside its stroke \[0.38, 0.89\]"

    @staticmethod
    def _singular(position: np.ndarray, tilt: np.ndarray, k: int) -> None:
        """Sample k turned to the actuation singularity at its position: G = ox sin(gamma) + oz
        cos(gamma) = 0."""
        ox, oz = position[k, 0], position[k, 2]
        tilt[k] = np.arctan2(oz, -ox)  # sin = oz / r, cos = -ox / r: G = (ox oz - oz ox) / r = 0
        assert singularity_margin(ox, oz, tilt[k]) < 1e-12

    def test_a_singular_sample_names_its_time_and_the_band(self, rig, samples) -> None:
        t, position, tilt = samples[0], samples[1].copy(), samples[2].copy()
        k = len(t) // 2 + 1
        self._singular(position, tilt, k)
        with pytest.raises(KinematicsError, match=r"singularity margin 0.0000 < band 0.1") as exc:
            rig.robot.joint_stream(t, position, tilt)
        assert time_named(t[k]) in str(exc.value)

    def test_a_singular_sample_is_a_stream_error(self, rig, samples) -> None:
        t, position, tilt = samples[0], samples[1].copy(), samples[2].copy()
        self._singular(position, tilt, len(t) // 2 + 1)
        with pytest.raises(StreamError):
            rig.robot.joint_stream(t, position, tilt)


class TestStageRobot(RobotContract):
    """Linear stage + water tank: one prismatic axis along world x, the tank upright on the deck."""

    scenario = "linear_stage"
    tilt_sweep = 0.0  # a tilt is refused (tests/robots/test_stage.py)
    rest_axis_tolerance = 0.0  # reset exactly (measured 0.0)
    rest_speed_tolerance = 0.0
    rest_link_speed_tolerance = 0.0
    frame_tolerance = FLOAT32_FRAME
    rotation_tolerance = 0.0  # the carriage only translates: the identity, exactly (measured 0.0)
    joint_value_tolerance = 0.0
    # Nothing loads the horizontal rail and the move asks at most 4.07 kg x 5 m/s^2 = 20 N of the
    # 200 N motor: each cycle ends on its setpoint to rounding (measured 1.1e-16 m, 1.1e-13 of the 1
    # mm window).
    tracking_fraction = 1e-9

    def make_unreachable(self, position: np.ndarray, tilt: np.ndarray, k: int) -> str:
        position[k, 0] = 0.7  # the carriage at 0.7 m: past the 0.5 m end of its stroke
        return r"carriage position 0.7000 m is outside the stroke \[0, 0.5\] m"


class TestArmRobotMujoco(TestArmRobot):
    """The arm's world in MuJoCo: the same URDF, the motors' forces solved per step."""

    engine = "mujoco"


class TestUpuRobotMujoco(TestUpuRobot):
    """The 4-UPU's world in MuJoCo: the loops closed by weld equalities."""

    engine = "mujoco"


class TestStageRobotMujoco(TestStageRobot):
    """The stage's world in MuJoCo."""

    engine = "mujoco"
