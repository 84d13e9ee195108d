"""One short CAN run with a fault injected: two drives and the level sensor on a ServoPlant, a
smooth motion streamed through `bench.run.loop.run_setpoints`, every frame captured by a bus of
its own."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.run.loop import CycleLog, run_setpoints
from drivers.can.devices.injector import parse_fault
from drivers.can.master.driver import CanDriver
from drivers.can.setup import injected_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, CYCLE, START, Capture, Levels, fresh_channel
from tests.drivers.can.frames import texts

NODES = (1, 2)
SENSOR = 0x20


@dataclass
class FaultRun:
    log: CycleLog
    driver: CanDriver
    record: dict
    frames: list[str]  # candump text of every frame, in order
    frames_after: list[str]  # those sent after the master detected the fault

    @property
    def latency_cycles(self) -> int:
        """SYNCs from the first cycle that showed the fault to its detection."""
        cause = self.driver.monitor.cause_sync or self.driver.detected["sync"]
        return self.driver.detected["sync"] - cause


def motion(cycles: int) -> np.ndarray:
    """0.01 (1 - cos 2 pi t) rad / m from START: starts at rest, peak 0.4 rad/s^2 (limits 30 and
    5)."""
    t = np.arange(1, cycles + 1) * CYCLE
    return START + 0.01 * (1 - np.cos(2 * np.pi * t))[:, None]


def run_with_fault(
    fault: str,
    cycles: int = 150,
    at_sync: int = 20,
    seed: int = 0,
    heartbeat_ms: int = 20,
    realtime: bool = False,
    channel: str | None = None,
) -> FaultRun:
    """channel None: a fresh python-can virtual channel; else e.g. "vcan0" (SocketCAN)."""
    ch = channel or fresh_channel()
    cap = Capture(ch)
    try:
        driver, _rack, injector = injected_can_pair(
            parse_fault(fault, at_sync, seed),
            ServoPlant(2, 1e-3, initial=START.copy()),
            AXES,
            CYCLE,
            Levels(),
            channel=ch,
            heartbeat_ms=heartbeat_ms,
            realtime=realtime,
            sync_timeout=2.0,
        )
        try:
            log = run_setpoints(driver, motion(cycles))
        finally:
            driver.close()
        cap.drain()
        stamps = [m.timestamp for m in cap.frames]
        frames = texts(cap.frames)
    finally:
        cap.close()
    after: list[str] = []
    if driver.detected is not None:
        after = [
            f for f, t in zip(frames, stamps, strict=True) if t >= driver.detected["unix_time"]
        ]
    return FaultRun(log, driver, injector.record(), frames, after)


def controlwords(frames: list[str], node: int) -> list[int]:
    """The controlwords of node's RPDO1 frames, in order."""
    head = f"{0x200 + node:03X}#"
    return [int.from_bytes(bytes.fromhex(f[4:8]), "little") for f in frames if f.startswith(head)]
