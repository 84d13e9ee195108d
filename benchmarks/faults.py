"""Fault table: every injected bus fault on 6 drives + the level sensor (both ends in this process,
virtual bus), several seeds each; writes benchmarks/faults.md (fault, rule that detected it,
latency, reaction, frames after).

    python benchmarks/faults.py [--seeds 5] [--cycles 400] [--out benchmarks/faults.md]

Latency in cycles is counted on the bench clock (SYNCs): from the first cycle whose answers showed
the fault (a dropped or late TPDO, an error frame) and from the cycle the injector armed; heartbeat
loss in ms of wall time.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
from pathlib import Path

import can
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.run.loop import run_setpoints  # noqa: E402
from drivers.base import AxisLimits  # noqa: E402
from drivers.can.bus.channel import open_bus  # noqa: E402
from drivers.can.devices.injector import parse_fault
from drivers.can.setup import injected_can_pair  # noqa: E402
from drivers.sim.servo_plant import ServoPlant  # noqa: E402

AXES = tuple(
    AxisLimits(f"j{k + 1}", unit, -1.0, 1.0, 2.0, 20.0, 0.5)
    for k, unit in enumerate(("rad", "rad", "rad", "m", "m", "m"))
)
CYCLE, AT_SYNC = 0.004, 50
FAULTS = [
    "drop:0.01",
    "drop:0.1",
    "delay:1",
    "delay:5",
    "duplicate:0.1",
    "reorder",
    "heartbeat:3",
    "emcy:3",
    "error:1",
    "busoff",
]
TOLERATED = {"reorder": "tolerated by design: order inside one SYNC's answers carries no meaning"}
TESTS = {
    "heartbeat": "test_heartbeat_loss_is_detected_within_the_consumer_time",
    "emcy": "test_emcy_of_one_drive_is_detected_in_its_own_cycle_and_the_others_quick_stop",
}


class _Levels:
    def levels(self) -> tuple[float, float]:
        return 0.1, 0.1


def one(fault: str, seed: int, cycles: int) -> dict:
    channel = f"virtual:faults-bench-{fault}-{seed}"
    frames: list[can.Message] = []
    lock = threading.Lock()
    listen = open_bus(channel)
    notifier = can.Notifier(
        listen, [lambda m: (lock.acquire(), frames.append(m), lock.release())], timeout=0.05
    )
    plant = ServoPlant(len(AXES), 1e-3)
    driver, _rack, inj = injected_can_pair(
        parse_fault(fault, AT_SYNC, seed),
        plant,
        AXES,
        CYCLE,
        _Levels(),
        channel=channel,
        heartbeat_ms=50,
        realtime=fault.startswith("heartbeat"),
    )
    t = np.arange(1, cycles + 1) * CYCLE
    q = 0.05 * (1 - np.cos(2 * np.pi * t))[:, None] * np.ones(len(AXES))
    try:
        log = run_setpoints(driver, q)
    finally:
        driver.close()
        notifier.stop(1.0)
        listen.shutdown()
    det, rec = driver.detected, inj.record()
    out = {"fault": fault, "seed": seed, "cycles_run": len(log.t), "detected": det is not None}
    if det is None:
        out["tolerated_cycles"] = driver.monitor.tolerated_misses
        return out
    after = [m for m in frames if m.timestamp >= det["unix_time"]]
    cws: dict[int, list[int]] = {}
    for m in after:
        if 0x201 <= m.arbitration_id <= 0x206:
            cws.setdefault(m.arbitration_id - 0x200, []).append(
                int.from_bytes(m.data[:2], "little")
            )
    out |= {
        "rule": det["reason"].split(": ", 1)[1].split(" (")[0]
        if "EMCY" not in det["reason"]
        else "EMCY",
        "reason": det["reason"],
        "from_cause": det["sync"] - (driver.monitor.cause_sync or det["sync"]),
        "from_injection": det["sync"] - rec["injected"]["sync"],
        "ms": (det["unix_time"] - rec["injected"]["unix_time"]) * 1e3,
        "first_cw": {n: c[0] for n, c in cws.items()},
        "frames_after": len(after),
        "nmt_stop": sorted(m.data[1] for m in after if m.arbitration_id == 0 and m.data[0] == 0x02),
    }
    return out


def _rule(reason: str) -> str:
    for key, name in (
        ("EMCY", "EMCY + statusword FAULT"),
        ("heartbeat lost", "heartbeat older than consumer time"),
        ("bus-off", "bus-off error frame"),
        ("error frame", "error frame"),
        ("TPDOs expected", "TPDO loss over a window"),
        ("consecutive", "TPDO missing N SYNCs"),
        ("lost: missing", "TPDO lost (not there by the next SYNC)"),
        ("duplicated or late", "TPDO twice after one SYNC"),
    ):
        if key in reason:
            return name
    return reason


def table(rows: list[dict]) -> str:
    lines = [
        "| fault | outcome | detected by | latency from first sign (cycles, max) | from injection "
        "(cycles, max) | wall ms (max) | reaction | frames after detection (median) | test |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for fault in FAULTS:
        rs = [r for r in rows if r["fault"] == fault]
        det = [r for r in rs if r["detected"]]
        kind = fault.split(":")[0]
        test = TESTS.get(
            kind,
            "test_bus_fault_is_detected_within_three_cycles_and_every_drive_quick_stops"
            if fault not in TOLERATED
            else "test_reordering_inside_a_cycle_ends_the_run_normally",
        )
        if not det:
            lines.append(
                f"| `{fault}` | {TOLERATED.get(fault, 'NOT DETECTED')} ({len(rs)} of {len(rs)} "
                f"runs complete) | - | - | - | - | none needed | - | `{test}` |"
            )
            continue
        rules = sorted({_rule(r["reason"]) for r in det})
        qs = sorted({f"0x{c:04X}" for r in det for c in r["first_cw"].values()})
        outcome = f"detected in {len(det)} of {len(rs)} runs"
        if fault in TOLERATED:
            outcome = f"{TOLERATED[fault]}; yet detected in {len(det)} of {len(rs)} runs"
        lines.append(
            f"| `{fault}` | {outcome} | {'; '.join(rules)} | {max(r['from_cause'] for r in det)} | "
            f"{max(r['from_injection'] for r in det)} | {max(r['ms'] for r in det):.0f} | first "
            f"RPDO after: cw {'/'.join(qs)} to every drive, then 0x0000, NMT stop to all "
            f"{'(yes)' if all(len(r['nmt_stop']) == 7 for r in det) else '(MISSING)'} | "
            f"{statistics.median(r['frames_after'] for r in det):.0f} | `{test}` |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--cycles", type=int, default=400)
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("faults.md"))
    a = ap.parse_args()
    rows = [one(f, s, a.cycles) for f in FAULTS for s in range(a.seeds)]
    head = (
        f"# Injected bus faults ({len(AXES)} drives + level sensor, {CYCLE * 1e3:.0f} ms cycle, "
        f"armed at SYNC {AT_SYNC}, {a.seeds} seeds, {a.cycles} cycles each)\n\nWritten by `python "
        f"benchmarks/faults.py --seeds {a.seeds} --cycles {a.cycles}`; semantics in "
        "docs/faults.md. 'first sign' is the first cycle whose answers showed the fault; "
        "heartbeat runs are paced to the wall clock (consumer time 150 ms), the others run as "
        "fast as possible, where the master waits sync_timeout (1 s here) for a missing TPDO "
        "before the cycle is judged: hence the ~1000 wall ms of a lost frame (in real time it is "
        "the quiet gap, 20 ms or more).\n\n"
    )
    a.out.write_text(head + table(rows))
    print(a.out.read_text())


if __name__ == "__main__":
    main()
