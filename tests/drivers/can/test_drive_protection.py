"""The simulated drives protect themselves (limits, master heartbeat, refused modes) and the
master refuses a bus it cannot configure; each failure names the node, axis and object."""

from __future__ import annotations

import time

import numpy as np
import pytest
from canopen.sdo import SdoAbortedError

from drivers.base import AxisLimits, DriverError, DriveState
from drivers.can.bus.channel import open_bus
from drivers.can.devices.rack import run_drive_rack
from drivers.can.devices.sensor import SensorError, encode_level
from drivers.can.master.driver import CanDriver
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import (
    AXES,
    CYCLE,
    START,
    axes_with_window,
    fresh_channel,
    servo_pair,
)

_pair = servo_pair


def test_drive_faults_on_target_beyond_its_software_limit_and_resets() -> None:
    driver, rack = _pair()
    try:
        fb = driver.enable()
        q = fb.position.copy()
        q[1] = AXES[1].upper + 0.001  # past the master's check: what the drive does with it
        driver._write(q)
        fb = driver.sync()
        assert fb.states[1] is DriveState.FAULT_REACTION_ACTIVE and "EMCY 0x8612" in fb.faults[0]
        assert "axis lin" in fb.faults[0]
        fb = driver.sync()
        assert fb.states[0] is DriveState.QUICK_STOP_ACTIVE  # the others: quick stop, next SYNC
        assert fb.states[1] is DriveState.FAULT  # standing: the reaction took one cycle
        driver.fault_reset()
        assert driver.read().states[1] is DriveState.SWITCH_ON_DISABLED and not driver.read().faults
        assert driver.enable().enabled
    finally:
        driver.close()


def test_drive_faults_on_a_step_faster_than_its_max_profile_velocity() -> None:
    driver, _ = _pair()
    try:
        q = driver.enable().position.copy()
        q[0] += 2.0 * AXES[0].max_velocity * CYCLE
        driver._write(q)
        fb = driver.sync()
        assert fb.states[0] is DriveState.FAULT_REACTION_ACTIVE and "EMCY 0x8400" in fb.faults[0]
        assert driver.sync().states[0] is DriveState.FAULT
    finally:
        driver.close()


def test_drive_faults_when_the_master_heartbeat_stops() -> None:
    driver, _ = _pair(consumer_ms=100)
    try:
        driver.enable()
        driver._hb_task.stop()
        time.sleep(0.3)
        fb = driver.sync()
        assert all(s is DriveState.FAULT_REACTION_ACTIVE for s in fb.states)
        assert all("EMCY 0x8130" in f for f in fb.faults)
        assert all(s is DriveState.FAULT for s in driver.sync().states)
    finally:
        driver.close()


def test_drive_refuses_a_mode_it_does_not_have() -> None:
    driver, rack = _pair()
    try:
        with pytest.raises(SdoAbortedError):
            driver._nodes[0].sdo[0x6060].raw = 1  # profile position: not supported
        assert driver._nodes[0].sdo[0x6061].raw == 8
    finally:
        driver.close()


def test_bring_up_refuses_limits_beyond_int32_counts() -> None:
    wide = (AxisLimits("huge", "m", -30.0, 30.0, 0.5, 5.0, 0.5), AXES[1])  # 30 m = 3.1e9 counts
    with pytest.raises(DriverError, match=r"axis huge.*0x607D:1 min position limit"):
        local_can_pair(
            2, ServoPlant(2, 1e-3), wide, CYCLE, channel=fresh_channel(), heartbeat_ms=20
        )


def test_bring_up_names_a_node_that_does_not_answer() -> None:
    channel = fresh_channel()
    bus = open_bus(channel)
    rack = run_drive_rack(bus, [1, 2], ServoPlant(2, 1e-3))
    try:
        with pytest.raises(DriverError, match="node 9 .*no SDO answer"):
            CanDriver(
                AXES, CYCLE, channel=channel, node_ids=[1, 9], heartbeat_ms=20, boot_timeout=0.2
            ).configure()
    finally:
        rack.close()
        bus.shutdown()


def test_cycle_time_must_fit_the_plant_steps() -> None:
    with pytest.raises(DriverError, match="0x60C2"):
        local_can_pair(
            2, ServoPlant(2, 1e-3), AXES, 0.0025, channel=fresh_channel(), heartbeat_ms=20
        )


def test_level_outside_the_sensor_range_is_named() -> None:
    with pytest.raises(SensorError, match=r"level 2 = nan m"):
        encode_level(float("nan"), 2)
    assert encode_level(0.123456, 1) == 123456


def test_sync_without_tpdos_names_the_missing_nodes() -> None:
    driver, rack = _pair(sync_timeout=0.1)
    try:
        rack.close()  # the drives stop answering
        with pytest.raises(DriverError, match=r"no TPDO 0x181, 0x182, 0x281, 0x282"):
            driver.sync()
    finally:
        driver.close()
    assert np.isfinite(driver.read().position).all()


def test_fault_reset_during_the_fault_reaction_waits_for_fault_then_resets() -> None:
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        axes_with_window(1e-5),
        CYCLE,
        channel=fresh_channel(),
        heartbeat_ms=20,
    )
    try:
        start = driver.enable().position
        fb = None
        for k in range(1, 100):
            driver.write(
                start + np.array([0.004 * k, 0.0])
            )  # axis rot at 1 rad/s: a ramp of 9 cycles
            fb = driver.sync()
            if fb.faults:
                break
        assert fb is not None and fb.states[0] is DriveState.FAULT_REACTION_ACTIVE
        driver.fault_reset()
        assert driver.read().states[0] is DriveState.SWITCH_ON_DISABLED and not driver.read().faults
        assert ("fault_reaction_active", "fault") in {
            (a, b) for _, node, a, b in driver.transitions if node == 1
        }
    finally:
        driver.close()
