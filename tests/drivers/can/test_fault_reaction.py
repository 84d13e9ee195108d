"""CiA 402 fault reaction of the simulated drive as canopen's own master sees it: on a fault the
statusword reports FAULT REACTION ACTIVE (xxxx xxxx x0xx 1111) while the drive executes its fault
reaction option code 0x605E, then FAULT (x0xx 1000); the ramp is the one the option names, and
option 0 stops at once."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from canopen.profiles.p402 import State402
from canopen.sdo import SdoAbortedError

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.master.bringup import configure_pdos
from drivers.can.pdo.layout import DRIVE_RPDOS, DRIVE_TPDOS
from tests.drivers.can.master402 import PERIOD, drive_and_master, statuswords, step

CPU = c.counts_per_unit("rad", 2**20, 1, 1, 1, 10000, 1)  # the shipped EDS's scaling, counts/rad
V0 = 0.5  # rad/s when the fault comes
CYCLES_AFTER = 40


def _canopen_state(sw: int) -> str:
    """The state canopen's BaseNode402 reads from a statusword (its own masks)."""
    return next(name for name, (mask, bits) in State402.SW_MASK.items() if sw & mask == bits)


def _fault_while_moving(option: int, decels: dict[int, float]):
    """Enable, move at V0 for 20 cycles, inject a fault, keep sending the last target:
    (statuswords of the cycles from the fault on, their positions in rad, the demand at the fault
    and the position the last TPDO before it reported, in rad, the master's EMCY codes)."""
    with drive_and_master() as (net, node, rack, cap):
        node.sdo[c.FAULT_REACTION_OPTION].raw = option
        for index, a in decels.items():
            node.sdo[index].raw = round(a * CPU)
        configure_pdos(node, "node 1", DRIVE_RPDOS, DRIVE_TPDOS)  # type 1: one TPDO1 per SYNC
        node.setup_402_state_machine(read_pdos=False)
        node.nmt.state = "OPERATIONAL"
        time.sleep(0.05)
        k = 0
        for cw in (c.CW_SHUTDOWN, c.CW_SWITCH_ON, c.CW_ENABLE_OPERATION):
            k += 1
            step(net, node, rack, cw, 0, k, None)
        target = 0
        for j in range(1, 21):
            k += 1
            target = round(j * V0 * PERIOD * CPU)
            step(net, node, rack, c.CW_ENABLE_OPERATION, target, k, None)
        time.sleep(0.02)
        before = [m for m in cap.drain() if m.arbitration_id == 0x181][-1]
        rack.drives[0].inject_fault()
        for _ in range(CYCLES_AFTER):
            k += 1
            step(
                net, node, rack, c.CW_ENABLE_OPERATION, target, k, None
            )  # a master that does not react
        time.sleep(0.02)
        frames = cap.drain()
        emcys = [e.code for e in node.emcy.active]
        assert node.state == "FAULT"
    pos = [
        int.from_bytes(m.data[2:6], "little", signed=True) / CPU
        for m in frames
        if m.arbitration_id == 0x181
    ]
    held = int.from_bytes(before.data[2:6], "little", signed=True) / CPU
    return statuswords(frames), np.array(pos), target / CPU, held, emcys


@pytest.mark.parametrize(
    ("option", "index", "decel"),
    [
        (1, c.PROFILE_DECELERATION, 2.4),  # slow down ramp
        (2, c.QUICK_STOP_DECELERATION, 4.8),  # quick stop ramp
        (3, c.MAX_DECELERATION, 9.6),  # current limit: the drive's max deceleration
    ],
)
def test_fault_reaction_ramps_at_its_options_deceleration_then_faults(
    option: int, index: int, decel: float
) -> None:
    fast = {
        i: 50.0 for i in (c.PROFILE_DECELERATION, c.QUICK_STOP_DECELERATION, c.MAX_DECELERATION)
    }
    sws, pos, demand, _, emcys = _fault_while_moving(option, fast | {index: decel})
    n = math.ceil(V0 / (decel * PERIOD))  # ramp cycles to rest; FAULT is reported in the n-th
    assert [_canopen_state(s) for s in sws] == ["FAULT REACTION ACTIVE"] * (n - 1) + ["FAULT"] * (
        CYCLES_AFTER - n + 1
    )
    assert {s & 0x4F for s in sws[: n - 1]} == {0x0F} and {s & 0x4F for s in sws[n - 1 :]} == {0x08}
    travel = V0**2 / (2 * decel)  # stopping distance of the demand from V0 at `decel`
    assert abs(pos[-1] - demand - travel) < 0.02 * travel + 0.5 * decel * PERIOD**2
    assert emcys == [0x2310]


def test_fault_reaction_0_switches_off_at_once_and_the_axis_stays() -> None:
    sws, pos, _, held, _ = _fault_while_moving(0, {})
    assert [_canopen_state(s) for s in sws] == ["FAULT REACTION ACTIVE"] + ["FAULT"] * (
        CYCLES_AFTER - 1
    )
    assert (
        abs(pos[-1] - held) <= 1 / CPU
    )  # power off: the plant settles where the drive last sampled it


@pytest.mark.parametrize(
    ("index", "value"),
    [
        (c.FAULT_REACTION_OPTION, 4),
        (c.FAULT_REACTION_OPTION, -1),
        (c.FAULT_REACTION_OPTION, 5),
        (c.QUICK_STOP_DECELERATION, 0),
        (c.PROFILE_DECELERATION, 0),
        (c.MAX_DECELERATION, 0),
    ],
)
def test_reactions_the_drive_does_not_have_are_refused(index: int, value: int) -> None:
    with drive_and_master() as (_net, node, _rack, _cap):
        with pytest.raises(SdoAbortedError) as err:
            node.sdo[index].raw = value
        assert err.value.code == 0x06090030


def test_a_fault_in_a_standing_state_still_shows_the_reaction_once() -> None:
    with drive_and_master() as (net, node, rack, cap):
        configure_pdos(node, "node 1", DRIVE_RPDOS, DRIVE_TPDOS)
        node.nmt.state = "OPERATIONAL"
        time.sleep(0.05)
        step(net, node, rack, c.CW_SHUTDOWN, 0, 1, None)
        cap.drain()
        rack.drives[0].inject_fault()
        for k in range(2, 5):
            step(net, node, rack, c.CW_SHUTDOWN, 0, k, None)
        time.sleep(0.02)
        sws = statuswords(cap.drain())
    assert (
        sws
        == [c.encode_statusword(DriveState.FAULT_REACTION_ACTIVE)]
        + [c.encode_statusword(DriveState.FAULT)] * 2
    )
