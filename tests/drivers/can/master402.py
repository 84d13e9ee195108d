"""canopen's own CiA 402 master (`BaseNode402`, object dictionary from the shipped EDS) beside
one simulated drive (node 1 on a `ServoPlant` at 0, with the level sensor), and a cycle stepped
by hand: the standard master's view of the simulated drives, for the PDO and fault-reaction
tests."""

from __future__ import annotations

import time
from contextlib import contextmanager

import canopen
import numpy as np
from canopen.profiles.p402 import BaseNode402

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.bus.channel import open_bus
from drivers.can.devices.rack import run_drive_rack
from drivers.can.files.eds import load_eds
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import Capture, Levels, fresh_channel

PERIOD = 0.010  # s: SYNC period, and the drive's interpolation period 0x60C2 = 10 * 10^-3 s
SW = {s: c.encode_statusword(s) for s in DriveState}


@contextmanager
def drive_and_master():
    """One simulated drive (node 1, plant at 0) and a BaseNode402 master built from the shipped
    EDS."""
    channel = fresh_channel()
    cap = Capture(channel)
    rack_bus = open_bus(channel)
    rack = run_drive_rack(
        rack_bus, [1], ServoPlant(1, 1e-3, initial=np.zeros(1)), level_source=Levels()
    )
    net = canopen.Network(open_bus(channel))
    net.connect()
    node = BaseNode402(1, load_eds(None, 1))
    net.add_node(node)
    try:
        node.nmt.state = "PRE-OPERATIONAL"
        node.sdo[c.MODES_OF_OPERATION].raw = c.MODE_CSP
        node.sdo[c.INTERPOLATION_PERIOD][1].raw = round(PERIOD * 1e3)
        node.sdo[c.INTERPOLATION_PERIOD][2].raw = -3
        yield net, node, rack, cap
    finally:
        net.sync.stop()
        net.disconnect()
        rack.close()
        rack_bus.shutdown()
        cap.close()


def statuswords(frames, cob: int = 0x181) -> list[int]:
    return [int.from_bytes(m.data[:2], "little") for m in frames if m.arbitration_id == cob]


def step(net, node, rack, cw: int, target: int, k: int, t0: float | None) -> None:
    """One cycle by hand: RPDO1, SYNC k, wait until the rack handled it; paced to t0 + k * PERIOD
    if t0."""
    if t0 is not None:
        while (left := t0 + k * PERIOD - time.perf_counter()) > 0:
            time.sleep(min(left, 2e-3))
    node.rpdo[1][c.CONTROLWORD].raw = cw
    node.rpdo[1][c.TARGET_POSITION].raw = target
    node.rpdo[1].transmit()
    net.sync.transmit()
    assert rack.wait_syncs(k, 2.0)


def sync_index(frames, cob: int) -> list[int]:
    """For each frame `cob`, the number of the SYNC it answers (SYNCs counted from 1 in
    `frames`)."""
    k, out = 0, []
    for m in frames:
        if m.arbitration_id == 0x80:
            k += 1
        elif m.arbitration_id == cob:
            out.append(k)
    return out
