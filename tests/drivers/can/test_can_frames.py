"""Bring-up, PDO bytes, state transitions, quick stop and faults asserted frame by frame against CiA
301/402.

Every frame is captured by a second bus on the same virtual channel, opened before anything is sent.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from drivers.can.pdo.layout import TPDO_LEVELS, TPDO_MOTION, TPDO_STATUS
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can import frames as F
from tests.drivers.can.conftest import CYCLE, START, Levels, axes_with_window, heartbeat_ms


def _pair(channel: str, window: float = 0.5, levels: Levels | None = None):
    plant = ServoPlant(2, 1e-3, initial=START.copy())
    return local_can_pair(
        2,
        plant,
        axes_with_window(window),
        CYCLE,
        levels,
        channel=channel,
        heartbeat_ms=heartbeat_ms(channel),
    )


def _statuswords(cycle: list[str], node: int) -> list[int]:
    prefix = f"{0x180 + node:03X}#"
    return [TPDO_STATUS.decode(bytes.fromhex(f[4:]))[0x6041] for f in cycle if f.startswith(prefix)]


def test_bring_up_sequence(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel)
    hb = heartbeat_ms(channel)
    time.sleep(2.5 * hb / 1000)  # a heartbeat or two, operational
    driver.close()
    fr = F.texts(cap.drain())
    for node in (1, 2):
        boot = F.index_of(fr, f"{0x700 + node:03X}#00")  # boot-up before anything else
        preop = F.index_of(fr, f"000#80{node:02X}")  # NMT enter pre-operational
        first_sdo = next(i for i, f in enumerate(fr) if f.startswith(f"{0x600 + node:03X}#"))
        assert boot < preop < first_sdo
        writes = [
            F.sdo_write(
                node, 0x60A8, 0, 0x00100000 if node == 1 else 0x00010000, 4
            ),  # SI unit: rad / m
            F.sdo_write(node, 0x6060, 0, 8, 1),  # modes of operation = CSP
            F.sdo_write(node, 0x60C2, 1, 4, 1),
            F.sdo_write(node, 0x60C2, 2, -3, 1),  # 4 * 10**-3 s
            F.sdo_write(node, 0x1017, 0, hb, 2),  # heartbeat producer (ms)
            F.sdo_write(node, 0x1016, 1, 0x7F << 16 | 1000, 4),  # consume master 0x7F, 1000 ms
            F.sdo_write(node, 0x1400, 2, 1, 1),
            F.sdo_write(node, 0x1800, 2, 1, 1),
            F.sdo_write(node, 0x1801, 2, 1, 1),
            F.sdo_write(node, 0x1600, 1, 0x60400010, 4),
            F.sdo_write(node, 0x1600, 2, 0x607A0020, 4),
            F.sdo_write(node, 0x1A00, 1, 0x60410010, 4),
            F.sdo_write(node, 0x1A00, 2, 0x60640020, 4),
            F.sdo_write(node, 0x1A00, 3, 0x60610008, 4),
            F.sdo_write(node, 0x1A01, 1, 0x606C0020, 4),
            F.sdo_write(node, 0x1A01, 2, 0x60F40020, 4),
            F.sdo_write(node, 0x1401, 1, 0x80000300 + node, 4),  # RPDO2 invalid (bit 31)
        ]
        positions = [F.index_of(fr, w) for w in writes]
        for w, i in zip(writes, positions, strict=True):
            index, sub = int(w[8:10] + w[6:8], 16), int(w[10:12], 16)
            assert F.sdo_answer(fr, node, i) == F.sdo_write_ok(node, index, sub), (
                f"{w} not confirmed"
            )
        # read back after writing: 0x6061 shows CSP, the mapping is uploaded again
        assert F.index_of(fr, F.sdo_read(node, 0x6061, 0)) > positions[1]
        assert F.index_of(fr, F.sdo_read(node, 0x1A00, 1), max(positions)) > max(positions)
        read = F.index_of(fr, F.sdo_read(node, 0x6061, 0))
        assert F.sdo_answer(fr, node, read) == f"{0x580 + node:03X}#4F61600008000000"
        start = F.index_of(fr, f"000#01{node:02X}")  # NMT start
        heartbeat_preop = F.index_of(fr, f"{0x700 + node:03X}#7F", max(positions))
        assert max(positions) < heartbeat_preop < start < F.index_of(fr, "080#")
        assert F.index_of(fr, f"{0x700 + node:03X}#05", start) > start  # heartbeat: operational
        assert F.index_of(fr, f"000#02{node:02X}", start) > start  # NMT stop at the end


def test_enable_walks_the_state_machine_one_sync_per_step(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel)
    driver.enable()
    fr = F.texts(cap.drain())
    cyc = F.cycles(fr)
    actual = [
        TPDO_STATUS.decode(bytes.fromhex(f[4:]))[0x6064] for f in cyc[0] if f.startswith("181#")
    ][0]
    expected = [
        (0x06, 0x0231),
        (0x07, 0x0233),
        (0x0F, 0x1237),
    ]  # ready to switch on, switched on, enabled
    for k, (cw, sw) in enumerate(expected):
        before = cyc[k]  # the RPDO goes out before the SYNC
        assert F.rpdo1(1, cw, actual) in before, (
            f"controlword 0x{cw:02X} with target = 0x6064 = {actual}"
        )
        assert _statuswords(cyc[k + 1], 1) == [sw]
    assert driver.read().states[0].value == "operation_enabled"
    driver.close()


def test_cycle_pdo_bytes_in_counts(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel, levels=(levels := Levels()))
    start = driver.enable().position
    cap.drain()
    q = start + np.array([1e-3, -2e-4])
    driver.write(q)
    fb = driver.sync()
    cyc_frames = [
        f for f in F.texts(cap.drain()) if not f.startswith("7")
    ]  # heartbeats come when they come
    counts = np.rint(q * driver.counts_per_unit).astype(int)
    assert counts[0] == round(q[0] * 2**20 / (2 * np.pi))  # 2**20 counts per revolution
    assert counts[1] == round(q[1] * 2**20 / 0.01)  # 10 mm feed per revolution
    sync = cyc_frames.index("080#")
    assert cyc_frames[:sync] == [F.rpdo1(1, 0x0F, int(counts[0])), F.rpdo1(2, 0x0F, int(counts[1]))]
    after = cyc_frames[sync + 1 :]
    for k, node in enumerate((1, 2)):
        status = TPDO_STATUS.decode(
            bytes.fromhex(next(f for f in after if f.startswith(f"{0x180 + node:03X}#"))[4:])
        )
        motion = TPDO_MOTION.decode(
            bytes.fromhex(next(f for f in after if f.startswith(f"{0x280 + node:03X}#"))[4:])
        )
        assert status[0x6041] == 0x1237 and status[0x6061] == 8
        assert fb.position[k] == pytest.approx(status[0x6064] / driver.counts_per_unit[k], abs=0)
        assert fb.velocity[k] == pytest.approx(motion[0x606C] / driver.counts_per_unit[k], abs=0)
        assert driver.drive_following_error[k] == pytest.approx(
            motion[0x60F4] / driver.counts_per_unit[k], abs=0
        )
    level_frame = next(f for f in after if f.startswith("1A0#"))
    raw = TPDO_LEVELS.decode(bytes.fromhex(level_frame[4:]))
    a, b = 0.1 + 1e-6 * levels.calls, 0.2 - 1e-6 * levels.calls
    assert (raw[0x9130 * 256 + 1], raw[0x9130 * 256 + 2]) == (round(a * 1e6), round(b * 1e6))
    assert driver.read().levels == pytest.approx((a, b), abs=1e-12)
    driver.close()


def test_quick_stop_reaches_every_drive_before_the_next_sync(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel)
    start = driver.enable().position
    for k in range(1, 20):
        driver.write(start + 0.002 * k)
        driver.sync()
    cap.drain()
    driver.quick_stop()
    driver.sync()
    cyc_frames = F.texts(cap.drain())
    sync = cyc_frames.index("080#")
    burst = [f for f in cyc_frames[:sync] if f[:1] == "2"]
    assert [f[:8] for f in burst] == ["201#0200", "202#0200"]  # controlword 0x0002 to both, at once
    assert _statuswords(cyc_frames[sync + 1 :], 1) == [0x0217] and _statuswords(
        cyc_frames[sync + 1 :], 2
    ) == [0x0217]
    driver.close()


def test_following_error_fault_sends_emcy_then_quick_stops_the_others(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel, window=1e-5)
    start = driver.enable().position
    fb = None
    for k in range(1, 100):
        driver.write(start + np.array([0.004 * k, 0.0]))  # only axis rot moves, at 1 rad/s
        fb = driver.sync()
        if fb.faults:
            break
    assert (
        fb is not None
        and fb.states[0].value == "fault_reaction_active"
        and "axis rot" in fb.faults[0]
    )
    assert "EMCY 0x8611" in fb.faults[0]
    for _ in range(15):
        driver.sync()
    fr = F.texts(cap.drain())
    cyc = F.cycles(fr)
    faulted = next(i for i, c in enumerate(cyc) if any(f.startswith("081#") for f in c))
    emcy = next(f for f in cyc[faulted] if f.startswith("081#"))
    assert emcy.startswith("081#118621")  # code 0x8611 LE, error register 0x21
    assert cyc[faulted].index(emcy) < cyc[faulted].index(
        next(f for f in cyc[faulted] if f.startswith("181#"))
    )
    assert any(f.startswith("202#0200") for f in cyc[faulted])  # quick stop to the healthy drive
    assert _statuswords(cyc[faulted + 1], 2) == [0x0217]
    # node 1 reacts by 0x605E = 2 (the EDS default): its quick-stop ramp 0x6085 = 30 rad/s^2 from 1
    # rad/s takes 1 / (30 * 0.004) = 8.3 cycles, so 9 ramp cycles after the fault's own: FAULT
    # REACTION ACTIVE (0x021F) in the TPDOs of 9 cycles, FAULT (0x0208) from the 10th on
    sw = [_statuswords(c, 1)[0] for c in cyc[faulted : faulted + 15]]
    assert sw == [0x021F] * 9 + [0x0208] * 6
    pos = [
        int.from_bytes(bytes.fromhex(f[8:16]), "little", signed=True) / 166886.05
        for c in cyc[faulted : faulted + 15]
        for f in c
        if f.startswith("181#")
    ]
    steps = np.diff(pos)
    assert np.all(np.diff(steps[1:9]) < 0) and np.all(
        steps[:9] > 0
    )  # forward, slower each ramp cycle
    assert pos[-1] - pos[0] > 0.9 * 1.0**2 / (2 * 30.0)  # at least the ramp's v^2 / 2a
    driver.close()


def test_close_ramps_disables_and_stops(capture_channel) -> None:
    channel, cap = capture_channel
    driver, _ = _pair(channel)
    start = driver.enable().position
    for k in range(1, 30):
        driver.write(start + np.array([0.004, 0.0005]) * k)  # moving at 1 rad/s, 0.125 m/s
        driver.sync()
    cap.drain()
    driver.close()
    fr = F.texts(cap.drain())
    targets = [
        int.from_bytes(bytes.fromhex(f[8:16]), "little", signed=True)
        for f in fr
        if f.startswith("201#0F00")
    ]
    steps = np.diff(targets)
    assert len(steps) >= 8 and np.all(steps >= 0) and steps[-1] == 0  # ramp to rest:
    assert steps[-8] - steps[-2] > 400 and np.all(np.diff(steps) <= 1)  # decelerating (+-1 count)
    cws = [f[4:8] for f in fr if f.startswith("201#")]
    assert cws.index("0700") > cws.index("0F00") and cws.index("0000") > cws.index(
        "0700"
    )  # 0x07, then 0x00
    assert F.index_of(fr, "000#0201") > fr.index(next(f for f in fr if f.startswith("201#0000")))
    assert _statuswords(F.cycles(fr)[-1], 1) == [0x0240]  # switch on disabled
