"""The CAN driver held to the same driver contract as the simulator: both ends in one process over python-can's
virtual bus, the ideal servo plant behind the simulated drives; and over SocketCAN vcan0 in the guest."""

from __future__ import annotations

import pytest

from drivers.can.master.driver import CanDriver
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import CYCLE, START, axes_with_window, fresh_channel, heartbeat_ms
from tests.drivers.contract import DriverContract


class _CanContract(DriverContract):
    #: one encoder count of the coarser axis (2**20 counts per rev: 6e-6 rad), with margin
    position_tolerance = 1e-5
    tracking_tolerance = 2e-3
    channel: str | None = None

    def make_driver(self, following_error_window: float = 0.5) -> CanDriver:
        plant = ServoPlant(2, 1e-3, initial=START.copy())
        channel = self.channel or fresh_channel()
        driver, _ = local_can_pair(2, plant, axes_with_window(following_error_window), CYCLE,
                                   channel=channel, heartbeat_ms=heartbeat_ms(channel))
        return driver


class TestCanDriverVirtual(_CanContract):
    """Both ends in this process over `virtual`."""


@pytest.mark.vcan
class TestCanDriverVcan(_CanContract):
    """The same contract over SocketCAN vcan0 (run in the qemu guest; one pair at a time on the channel)."""

    channel = "vcan0"
