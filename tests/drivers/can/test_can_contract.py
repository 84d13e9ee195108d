"""The CAN driver held to the same driver contract as the simulator: both ends in one process
over python-can's virtual bus, the ideal servo plant behind the simulated drives; over SocketCAN
vcan0 in the guest; and over `virtual` with the linear stage's PyBullet world behind its one
drive (the plant of `bench run linear_stage --driver can`)."""

from __future__ import annotations

import pytest

from drivers.base import AxisLimits
from drivers.can.master.driver import CanDriver
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from robots.stage.robot import StageRobot
from tests.drivers.can.conftest import CYCLE, START, axes_with_window, fresh_channel, heartbeat_ms
from tests.drivers.contract import DriverContract
from tests.drivers.stage_plant import STAGE_START, WEAK_STAGE, stage_robot


class _CanContract(DriverContract):
    #: one encoder count of the coarser axis (2**20 counts per rev: 6e-6 rad), with margin
    position_tolerance = 1e-5
    tracking_tolerance = 2e-3
    channel: str | None = None
    position_mode = "auto"  # the shipped drive offers CSP and IP: auto streams in CSP

    def make_driver(self, following_error_window: float = 0.5) -> CanDriver:
        plant = ServoPlant(2, 1e-3, initial=START.copy())
        channel = self.channel or fresh_channel()
        driver, _ = local_can_pair(
            2,
            plant,
            axes_with_window(following_error_window),
            CYCLE,
            channel=channel,
            heartbeat_ms=heartbeat_ms(channel),
            position_mode=self.position_mode,
        )
        return driver


class TestCanDriverVirtual(_CanContract):
    """Both ends in this process over `virtual`."""


class TestCanDriverInterpolatedPositionVirtual(_CanContract):
    """The same contract in interpolated position mode (0x6060 = 7, setpoints in 0x60C1:1, the
    enable-ip bit 4 beside enable operation)."""

    position_mode = "ip"

    def test_it_streams_in_interpolated_position(self) -> None:
        d = self.make_driver()
        try:
            d.enable()
            assert d.mode.name == "ip" and d.layout.mode == "ip"
            assert all(n.sdo[0x6061].raw == 7 for n in d._nodes)
            assert all(n.tpdo_values[0x6041] & 0x1000 for n in d._nodes)  # ip mode active
        finally:
            d.close()


@pytest.mark.vcan
class TestCanDriverVcan(_CanContract):
    """The same contract over SocketCAN vcan0 (run in the qemu guest; one pair at a time on the
    channel)."""

    channel = "vcan0"


class TestCanDriverOnTheStageVirtual(_CanContract):
    """The stage's world as the plant of one simulated CiA 402 drive (node 1, axis `rail` in m)."""

    # one count of the linear axis is 10 mm / 2**20 = 9.5e-9 m (the shipped EDS's feed and encoder):
    # 10 counts
    position_tolerance = 1e-7
    tight_window = (
        WEAK_STAGE.following_error_window
    )  # the stage's 1 mm, exceeded by the 1 N drive (WEAK_STAGE)
    robot = stage_robot()

    def make_driver(
        self, following_error_window: float = 0.5, robot: StageRobot | None = None
    ) -> CanDriver:
        robot = robot or self.robot
        world = robot.open_world(STAGE_START, 1e-3)
        axes = [
            AxisLimits(
                a.name,
                a.unit,
                a.lower,
                a.upper,
                a.max_velocity,
                a.max_acceleration,
                following_error_window,
            )
            for a in robot.axes
        ]
        channel = fresh_channel()
        try:
            driver, _ = local_can_pair(
                1, world, axes, CYCLE, channel=channel, heartbeat_ms=heartbeat_ms(channel)
            )
        except BaseException:
            world.close()
            raise
        close_driver = driver.close

        def close() -> None:  # the drives step the world: the world goes after the rack
            close_driver()
            world.close()

        driver.close = close
        return driver

    def make_lagging_driver(self) -> CanDriver:
        return self.make_driver(self.tight_window, stage_robot(WEAK_STAGE))
