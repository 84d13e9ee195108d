"""CiA 301 transmission types of the simulated drive, seen by canopen's own CiA 402 master
(`BaseNode402`) and on the bus: the shipped EDS's defaults (TPDO1/2 event-driven, 0xFF), the
bench's configuration (type 1), inhibit time and event timer on the drive's clock (one
interpolation period per SYNC), acyclic synchronous (0)."""

from __future__ import annotations

import time

import canopen
import numpy as np
import pytest
from canopen.sdo import SdoAbortedError

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.devices.sensor import SENSOR_NODE_ID, sensor_object_dictionary
from drivers.can.master.bringup import configure_pdos
from drivers.can.pdo.layout import DRIVE_RPDOS, DRIVE_TPDOS
from tests.drivers.can.master402 import PERIOD, SW, drive_and_master, statuswords, step, sync_index


def test_base_node_402_enables_a_drive_on_the_eds_defaults() -> None:
    with drive_and_master() as (net, node, rack, cap):
        node.setup_402_state_machine(read_pdos=True)  # the drive's PDO configuration, read over SDO
        assert [(node.tpdo[n].enabled, node.tpdo[n].trans_type) for n in (1, 2)] == [
            (True, 0xFF)
        ] * 2
        tpdo1 = node.tpdo[1]
        before = tpdo1.timestamp
        cap.drain()  # from here on: every frame NMT start causes
        node.nmt.state = "OPERATIONAL"
        net.sync.start(PERIOD)
        # the TPDO that NMT start triggers is sent once and may come before anyone waits
        # (wait_for_reception waits for the next one: under load it missed it), so wait for its
        # timestamp to change
        with tpdo1.receive_condition:
            got = tpdo1.receive_condition.wait_for(lambda: tpdo1.timestamp != before, 2.0)
        assert got, "event-driven: the first TPDO after NMT start"
        node.state = "OPERATION ENABLED"
        assert node.state == "OPERATION ENABLED"
        time.sleep(10 * PERIOD)
        net.sync.stop()
        frames = cap.drain()
    syncs = sum(m.arbitration_id == 0x80 for m in frames)
    # event-driven: one TPDO1 per change of the statusword (the axis stands at 0: nothing else
    # changes)
    assert statuswords(frames) == [
        SW[s]
        for s in (
            DriveState.SWITCH_ON_DISABLED,
            DriveState.READY_TO_SWITCH_ON,
            DriveState.SWITCHED_ON,
            DriveState.OPERATION_ENABLED,
        )
    ]
    assert sum(m.arbitration_id == 0x281 for m in frames) == 1 and syncs >= 13
    assert rack.errors == []


def test_base_node_402_enables_a_drive_on_the_bench_configuration() -> None:
    with drive_and_master() as (net, node, rack, cap):
        configure_pdos(
            node, "node 1", DRIVE_RPDOS, DRIVE_TPDOS
        )  # transmission type 1, as CanDriver sets it
        node.setup_402_state_machine(read_pdos=False)
        assert [node.tpdo[n].trans_type for n in (1, 2)] == [1, 1]
        node.nmt.state = "OPERATIONAL"
        cap.drain()
        net.sync.start(PERIOD)
        node.rpdo[1].start(PERIOD)  # a synchronous RPDO goes out periodically (canopen: start())
        node.state = "OPERATION ENABLED"
        assert node.state == "OPERATION ENABLED"
        node.rpdo[1].stop()
        net.sync.stop()
        time.sleep(3 * PERIOD)
        frames = cap.drain()
    ids = [m.arbitration_id for m in frames]
    syncs = ids.count(0x80)
    # cyclic synchronous, n = 1: one TPDO1 and one TPDO2 per SYNC. Counted, not placed: the SYNC
    # producer and the drive are two Python threads, and on a loaded host (the CI's qemu guest
    # beside) the next SYNC can go out before the drive's answer to the last one (seen: 0x181,
    # 0x080, 0x281); the answer to the final SYNC may still be on its way when the capture ends
    assert syncs >= 3
    assert syncs - 1 <= ids.count(0x181) <= syncs and syncs - 1 <= ids.count(0x281) <= syncs, (
        syncs,
        ids,
    )
    assert ids.index(0x181) > ids.index(0x80) and ids.index(0x281) > ids.index(
        0x80
    )  # none before a SYNC
    assert statuswords(frames)[-1] == SW[DriveState.OPERATION_ENABLED]


@pytest.mark.parametrize("paced", [True, False], ids=["real-time", "as-fast-as-possible"])
def test_inhibit_time_and_event_timer_count_on_the_drive_clock(paced: bool) -> None:
    inhibit, timer = 0.025, 0.045  # TPDO1: inhibit 25 ms (250 x 100 us); TPDO2: event timer 45 ms
    with drive_and_master() as (net, node, rack, cap):
        node.pdo.read()
        node.tpdo[1].trans_type, node.tpdo[1].inhibit_time, node.tpdo[1].event_timer = 255, 250, 0
        node.tpdo[2].trans_type, node.tpdo[2].inhibit_time, node.tpdo[2].event_timer = 254, 0, 45
        node.tpdo.save()
        node.nmt.state = "OPERATIONAL"
        time.sleep(0.05)
        cap.drain()
        t0 = time.perf_counter() if paced else None
        k = 0
        for _ in range(30):  # standing, not enabled: nothing changes
            k += 1
            step(net, node, rack, 0, 0, k, t0)
        standing = cap.drain()
        for cw in (c.CW_SHUTDOWN, c.CW_SWITCH_ON, c.CW_ENABLE_OPERATION):
            k += 1
            step(net, node, rack, cw, 0, k, t0)
        for j in range(1, 31):  # moving at 0.5 rad/s: position changes each cycle
            k += 1
            step(net, node, rack, c.CW_ENABLE_OPERATION, round(j * 0.5 * PERIOD * 166886.05), k, t0)
        moving = cap.drain()
    ks1, ks2 = sync_index(standing, 0x181), sync_index(standing, 0x281)
    assert ks1 == [1]  # sent once (the first), then no change: silent
    assert ks2 == list(range(1, 31, 5))  # 45 ms event timer: every 5th 10 ms cycle
    kmove = sync_index(moving, 0x181)[4:]  # from the first cycles of motion on
    assert len(kmove) >= 6 and set(np.diff(kmove)) == {
        3
    }  # change every cycle, inhibit 25 ms: every 3rd
    assert np.all(np.diff(kmove) * PERIOD >= inhibit) and 5 * PERIOD >= timer
    if paced:  # ... and so on the frames' own timestamps
        t1 = np.array([m.timestamp for m in moving if m.arbitration_id == 0x181])[4:]
        t2 = np.array([m.timestamp for m in standing if m.arbitration_id == 0x281])
        # wall-clock stamps carry the Python pacer's jitter (ms under load): the median is the
        # drive's 3 cycles, and no two frames are closer than two cycles
        assert np.min(np.diff(t1)) >= 2 * PERIOD and abs(np.median(np.diff(t1)) - 3 * PERIOD) < 3e-3
        assert abs(np.median(np.diff(t2)) - 5 * PERIOD) < 3e-3
    assert abs(rack.drives[0].clock - k * PERIOD) < 1e-9
    assert rack.errors == []


def test_acyclic_synchronous_sends_at_the_sync_after_a_change_only() -> None:
    with drive_and_master() as (net, node, rack, cap):
        node.pdo.read()
        node.tpdo[1].trans_type = 0
        node.tpdo.save()
        node.nmt.state = "OPERATIONAL"
        time.sleep(0.05)
        cap.drain()
        cws = [
            0,
            0,
            0,
            c.CW_SHUTDOWN,
            c.CW_SHUTDOWN,
            c.CW_SWITCH_ON,
            c.CW_SWITCH_ON,
            c.CW_SWITCH_ON,
        ]
        for k, cw in enumerate(cws, 1):
            step(net, node, rack, cw, 0, k, None)
        frames = cap.drain()
    assert sync_index(frames, 0x181) == [1, 4, 6]  # first, then each change of the statusword
    assert statuswords(frames) == [
        SW[DriveState.SWITCH_ON_DISABLED],
        SW[DriveState.READY_TO_SWITCH_ON],
        SW[DriveState.SWITCHED_ON],
    ]


@pytest.mark.parametrize("value", [241, 251, 252, 253])
def test_reserved_and_rtr_only_transmission_types_are_refused(value: int) -> None:
    with drive_and_master() as (_net, node, _rack, _cap):
        with pytest.raises(SdoAbortedError) as err:
            node.sdo[0x1800][2].raw = value
        assert err.value.code == 0x06090030
        node.sdo[0x1800][2].raw = 254  # a valid one is taken
        assert node.sdo[0x1800][2].raw == 254


def test_sensor_event_driven_with_inhibit_time_on_its_clock() -> None:
    with drive_and_master() as (net, node, rack, cap):
        sensor = canopen.RemoteNode(SENSOR_NODE_ID, sensor_object_dictionary())
        net.add_node(sensor)
        sensor.nmt.state = "PRE-OPERATIONAL"
        sensor.tpdo.read()
        sensor.tpdo[1].trans_type, sensor.tpdo[1].inhibit_time, sensor.tpdo[1].event_timer = (
            254,
            300,
            0,
        )
        sensor.tpdo.save()
        node.pdo.read()
        node.nmt.state = "OPERATIONAL"
        sensor.nmt.state = "OPERATIONAL"
        time.sleep(0.05)
        cap.drain()
        for k in range(1, 21):  # the levels change at every sample; inhibit 30 ms
            step(net, node, rack, 0, 0, k, None)
        ks = sync_index(cap.drain(), 0x180 + SENSOR_NODE_ID)
    assert ks == list(range(1, 21, 3)) and abs(rack.sensor.clock - 20 * PERIOD) < 1e-9
