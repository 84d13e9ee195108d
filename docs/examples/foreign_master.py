"""A CiA 402 master that is not the bench: plain canopen and python-can, no bench code. It brings
up the simulated drives that `bench drives --channel ws://127.0.0.1:PORT --scenario water_tank`
serves, streams a cyclic synchronous position (CSP) ramp on the first axis, then a target beyond
the drive's software limit, which the drive refuses as a real one does: EMCY and FAULT.

    python docs/examples/foreign_master.py ws://127.0.0.1:PORT [NODES] [EDS]

Prints one line per step; exits 0 when the axis followed the ramp and the drive faulted on the
limit.
"""

from __future__ import annotations

import sys
import threading
import time

import can
import canopen
from canopen.profiles.p402 import BaseNode402

PERIOD = 0.004  # s: SYNC period, told to each drive as its interpolation period 0x60C2


def bring_up(net: canopen.Network, node_id: int, eds: str) -> BaseNode402:
    """Pre-operational, CSP, the interpolation period, RPDO1 = controlword + target and TPDO1 =
    statusword + position actual on every SYNC, then operational and enabled."""
    node = BaseNode402(node_id, eds)
    net.add_node(node)
    node.nmt.state = "PRE-OPERATIONAL"
    node.sdo[0x6060].raw = 8  # cyclic synchronous position
    node.sdo[0x60C2][1].raw = round(PERIOD * 1e3)
    node.sdo[0x60C2][2].raw = -3
    here = node.sdo[0x6064].raw  # software limits 1e6 counts either side of where it stands
    node.sdo[0x607D][1].raw = here - 1_000_000
    node.sdo[0x607D][2].raw = here + 1_000_000
    node.pdo.read()
    for maps, objects in ((node.rpdo, (0x6040, 0x607A)), (node.tpdo, (0x6041, 0x6064))):
        for number, pdo in maps.map.items():
            pdo.clear()
            pdo.enabled = number == 1
            if number == 1:
                for index in objects:
                    pdo.add_variable(index)
                pdo.trans_type = 1
        maps.save()
    node.setup_402_state_machine(read_pdos=False)
    node.nmt.state = "OPERATIONAL"
    return node


def cycle(net: canopen.Network, drives: list[BaseNode402], stop: threading.Event) -> None:
    """The master's cycle: each drive's RPDO1 as it stands, then SYNC, every PERIOD (the drives
    act on the RPDO at the SYNC, and answer with their TPDOs)."""
    next_t = time.monotonic()
    while not stop.is_set():
        for d in drives:
            d.rpdo[1].transmit()
        net.sync.transmit()
        next_t += PERIOD
        time.sleep(max(0.0, next_t - time.monotonic()))


def main() -> int:
    url = sys.argv[1]
    nodes = int(sys.argv[2]) if len(sys.argv) > 2 else 6
    eds = sys.argv[3] if len(sys.argv) > 3 else "drivers/can/files/cia402_csp_drive.eds"
    net = canopen.Network(can.Bus(url, interface="remote"))
    net.connect()
    emcy: list[int] = []
    stop = threading.Event()
    try:
        drives = [bring_up(net, i, eds) for i in range(1, nodes + 1)]
        drives[0].emcy.add_callback(lambda e: emcy.append(e.code))
        for d in drives:
            d.rpdo[1].period = PERIOD  # sent by the cycle below: canopen then waits for it
        threading.Thread(target=cycle, args=(net, drives, stop), daemon=True).start()
        time.sleep(10 * PERIOD)
        for d in drives:
            d.rpdo[1][0x607A].raw = d.tpdo_values[0x6064]  # hold where each axis stands
            d.state = "OPERATION ENABLED"
        print("operation enabled on", [d.id for d in drives], flush=True)
        first = drives[0]
        start = first.tpdo_values[0x6064]
        step, steps = 300, 250  # a 1 s ramp of 300 counts per cycle (0.45 rad/s on the arm)
        for k in range(1, steps + 1):
            first.rpdo[1][0x607A].raw = start + step * k
            time.sleep(PERIOD)
        time.sleep(50 * PERIOD)
        moved = first.tpdo_values[0x6064] - start
        print(f"axis 1 moved {moved} counts of {step * steps}", flush=True)
        limit = first.sdo[0x607D][2].raw
        first.rpdo[1][0x607A].raw = limit + 1000  # beyond the software limit
        deadline = time.monotonic() + 2.0
        while time.monotonic() < deadline and first.state != "FAULT":
            time.sleep(PERIOD)
        print(f"beyond the limit: state {first.state}, EMCY {[hex(c) for c in emcy]}", flush=True)
        ok = abs(moved - step * steps) <= 0.01 * step * steps
        ok = ok and first.state == "FAULT" and bool(emcy)
        stop.set()
        time.sleep(2 * PERIOD)
        net.nmt.send_command(0x02)  # NMT stop to every node: bench drives --exit-on-stop ends
        return 0 if ok else 1
    finally:
        stop.set()
        net.disconnect()  # before the drives' process ends on the NMT stop and closes the bridge


if __name__ == "__main__":
    raise SystemExit(main())
