"""Safety interlocks: no setpoint beyond the acceleration limit leaves any driver (checked every
cycle in the shared base), no 4-UPU path through the singular band starts and no cycle's setpoint
inside it is sent, and no drive is enabled when a node's SDO read-back differs from what was
written."""

from __future__ import annotations

import math

import numpy as np
import pytest

import scenarios
from bench.run.options import RunOptions
from bench.run.pipeline import run_scenario
from drivers.base import AxisLimits, DriverError, InterlockError, SetpointError
from drivers.can.bus.channel import open_bus
from drivers.can.devices.rack import run_drive_rack
from drivers.can.master.driver import CanDriver
from drivers.can.setup import open_local_pair
from drivers.sim.driver import SimDriver
from drivers.sim.servo_plant import ServoPlant
from robots.errors import SingularPoseError
from robots.upu.kinematics import inverse_kinematics
from robots.upu.robot import SingularBandGuard, UpuRobot, check_singular_band
from tests.drivers.can.conftest import AXES, CYCLE, START, Capture, fresh_channel
from tests.drivers.can.frames import texts

# two 4-UPU poses 2 mm apart at 40 deg tilt: margin 0.1003 just outside the 0.1 band, 0.0970 inside
# it
OUTSIDE = np.array([0.3, 0.0, -0.308, math.radians(40.0)])
INSIDE = np.array([0.3, 0.0, -0.306, math.radians(40.0)])


def _accel_violation(driver) -> None:
    """Ramp up at 0.25 rad/s (from standstill), hold the velocity, then reverse: 125 rad/s^2 >
    30."""
    q = driver.enable().position
    driver.write(q + [1e-3, 0.0])
    driver.sync()
    driver.write(q + [2e-3, 0.0])
    driver.sync()
    with pytest.raises(
        SetpointError, match=r"axis rot: .* changes the velocity by 125 rad/s\^2 > limit 30"
    ):
        driver.write(q + [1e-3, 0.0])


def test_sim_driver_refuses_a_step_beyond_the_acceleration_limit_and_keeps_the_last_target() -> (
    None
):
    sim = SimDriver(ServoPlant(2, 1e-3, initial=START.copy()), AXES, CYCLE)
    _accel_violation(sim)
    assert sim._target == pytest.approx(START + [2e-3, 0.0], abs=0), (
        "the refused setpoint must not be taken"
    )


def test_can_driver_sends_no_rpdo_for_a_setpoint_beyond_the_acceleration_limit() -> None:
    from drivers.can.setup import local_can_pair

    ch = fresh_channel()
    cap = Capture(ch)
    driver, _ = local_can_pair(
        2, ServoPlant(2, 1e-3, initial=START.copy()), AXES, CYCLE, channel=ch, heartbeat_ms=20
    )
    try:
        _accel_violation(driver)
        after = [f for f in texts(cap.drain()) if not f.startswith("7")]
        last_sync = len(after) - 1 - after[::-1].index("080#")
        assert not [f for f in after[last_sync + 1 :] if f[:3] in ("201", "202")], (
            "nothing sent after refusal"
        )
    finally:
        driver.close()
        cap.close()


def test_a_path_through_the_singular_band_is_refused_before_the_world_starts(monkeypatch) -> None:
    t = np.array([0.0, 0.004, 0.008])
    with pytest.raises(SingularPoseError, match=r"t = 0.0080 s .* margin 0.0970 < band 0.1"):
        check_singular_band(t, np.array([OUTSIDE, OUTSIDE, INSIDE]))
    pose = np.array([OUTSIDE, INSIDE, INSIDE])
    with pytest.raises(
        SingularPoseError, match=r"t = 0.0040 s .* inside the 4-UPU singular band; nothing was sent"
    ):
        UpuRobot().joint_stream(t, pose[:, :3], pose[:, 3])

    class Rig:  # the pouring rig with a plan through the band: the robot's joint stream refuses it
        robot = UpuRobot()
        has_level_sensors = False

        def plan(self):
            return self.robot.joint_stream(t, pose[:, :3], pose[:, 3])

        def open_plant(self, *_a):
            raise AssertionError("the world (and the drives) must not start")

    import bench.run.pipeline as pipeline

    monkeypatch.setattr(pipeline, "rig_for", lambda sc: Rig())
    with pytest.raises(
        SingularPoseError, match=r"inside the 4-UPU singular band; nothing was sent"
    ):
        run_scenario(scenarios.load("pouring"), RunOptions())


WIDE = [
    AxisLimits(f"a{k}", u, -3.0, 3.0, 1.0, 10.0, 0.5) for k, u in enumerate(("m", "m", "m", "rad"))
]


def test_a_cycle_setpoint_inside_the_singular_band_is_refused_and_not_sent_by_the_simulator() -> (
    None
):
    q_out, q_in = inverse_kinematics(np.array([OUTSIDE, INSIDE]), limits=False)
    driver = SimDriver(
        ServoPlant(4, 1e-3, initial=q_out), WIDE, CYCLE, guard=SingularBandGuard(OUTSIDE)
    )
    driver.enable()
    driver.write(q_out)  # outside: accepted
    driver.sync()
    with pytest.raises(
        InterlockError, match=r"singularity margin 0.0970 < band 0.1: refused, nothing sent"
    ):
        driver.write(q_in)
    assert driver._target == pytest.approx(q_out, abs=0)


def test_a_cycle_setpoint_inside_the_singular_band_is_refused_and_no_rpdo_is_sent_over_can() -> (
    None
):
    """Over the bus the stream walks from OUTSIDE toward INSIDE within the axis limits; the first
    setpoint whose pose is inside the band is refused by the same guard, and no RPDO leaves for
    it."""
    poses = OUTSIDE + np.linspace(0.0, 1.0, 41)[:, None] * (INSIDE - OUTSIDE)
    q = inverse_kinematics(poses, limits=False)
    ch = fresh_channel()
    cap = Capture(ch)
    driver = open_local_pair(
        ServoPlant(4, 1e-3, initial=q[0]),
        WIDE,
        CYCLE,
        channel=ch,
        heartbeat_ms=20,
        guard=SingularBandGuard(OUTSIDE),
    )
    try:
        driver.enable()
        refused = None
        for k in range(1, len(q)):
            cap.drain()
            try:
                driver.write(q[k])
            except InterlockError as exc:
                refused = k
                assert "< band 0.1: refused, nothing sent" in str(exc)
                break
            driver.sync()
        assert refused is not None, "a pose inside the band must be refused"
        from robots.upu.singularity import singularity_margin

        margins = singularity_margin(poses[:, 0], poses[:, 2], poses[:, 3])
        assert margins[refused] < 0.1 <= margins[refused - 1]
        assert not [f for f in texts(cap.drain()) if f[:3] in ("201", "202", "203", "204")], (
            "no RPDO sent"
        )
    finally:
        driver.close()
        cap.close()


def test_a_node_whose_read_back_differs_is_refused_and_nothing_is_enabled() -> None:
    ch = fresh_channel()
    cap = Capture(ch)
    rack_bus = open_bus(ch)
    rack = run_drive_rack(rack_bus, [1, 2], ServoPlant(2, 1e-3, initial=START.copy()))
    # drive 2 answers a following error window one count off whatever was written
    node = rack.drives[1].node
    node.add_read_callback(
        lambda index, subindex, od: (
            (
                node.data_store.get(0x6065, {}).get(0)
                and int.from_bytes(node.data_store[0x6065][0], "little") + 1
            )
            if index == 0x6065
            else None
        )
    )
    try:
        with pytest.raises(DriverError, match=r"node 2.*0x6065:0 reads back \d+, written \d+"):
            CanDriver(
                AXES, CYCLE, channel=ch, node_ids=[1, 2], heartbeat_ms=20, physics_dt=1e-3
            ).configure()
        frames = texts(cap.drain())
    finally:
        rack.close()
        rack_bus.shutdown()
        cap.close()
    assert not [f for f in frames if f.startswith("000#01")], "no node may be started (NMT start)"
    assert "080#" not in frames, "no SYNC"
    assert not [f for f in frames if f[:3] in ("201", "202")], (
        "no RPDO: no controlword reached a drive"
    )
