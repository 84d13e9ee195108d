"""A python-can bus wrapper that injects bus faults between the drive rack and the master,
deterministically.

It wraps the bus the drive rack sends on, so every fault is something the master sees on the wire
and the bus log records it as it happened. It passes everything through until the rack has received
`at_sync` SYNCs (the drives are enabled and moving by then); from that SYNC on the fault is armed.
Frames the rack sends while it handles a SYNC are buffered and released together when the rack calls
`end_cycle()`, so drops, duplicates, reordering and delays act on whole cycles, with one seeded
`numpy` generator: the same seed, the same frames.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import can
import numpy as np

SYNC_ID = 0x080
CAN_ERR_CRTL = 0x004  # SocketCAN error class: controller problems (data[1] says which)
CAN_ERR_BUSOFF = 0x040  # SocketCAN error class: bus off
DEFAULT_PARAMS = {
    "drop": 0.01,
    "delay": 5,
    "duplicate": 0.1,
    "reorder": 1.0,
    "heartbeat": 1,
    "emcy": 1,
    "error": 1,
    "busoff": 0,
}


class FaultSpecError(ValueError):
    """An --inject argument that names no known fault or has a parameter out of range."""


@dataclass(frozen=True)
class FaultSpec:
    kind: str
    # drop/duplicate/reorder: probability per frame; delay: max cycles; heartbeat/emcy: node
    param: float
    at_sync: int = 50  # armed from this SYNC (counted by the rack) on
    seed: int = 0

    @property
    def label(self) -> str:
        return self.kind if self.kind == "busoff" else f"{self.kind}:{self.param:g}"


def parse_fault(text: str, at_sync: int = 50, seed: int = 0) -> FaultSpec:
    """'drop:0.01', 'drop:1%', 'delay:5', 'duplicate:0.1', 'reorder', 'heartbeat:2', 'emcy:1',
    'error:3', 'busoff'; without a parameter the default of DEFAULT_PARAMS."""
    kind, _, raw = text.strip().partition(":")
    if kind not in DEFAULT_PARAMS:
        raise FaultSpecError(
            f"--inject {text!r}: unknown fault {kind!r}; one of {', '.join(DEFAULT_PARAMS)}"
        )
    try:
        param = (
            float(raw.rstrip("%")) / (100 if raw.endswith("%") else 1)
            if raw
            else float(DEFAULT_PARAMS[kind])
        )
    except ValueError:
        raise FaultSpecError(f"--inject {text!r}: parameter {raw!r} is not a number") from None
    if not np.isfinite(param):
        raise FaultSpecError(f"--inject {text!r}: parameter {raw!r} is not finite")
    if kind in ("drop", "duplicate", "reorder") and not 0.0 < param <= 1.0:
        raise FaultSpecError(f"--inject {text!r}: probability {param:g} must be in (0, 1]")
    if kind == "delay" and not (param == int(param) and 1 <= param <= 5):
        raise FaultSpecError(f"--inject {text!r}: delay {param:g} must be 1..5 cycles")
    if kind in ("heartbeat", "emcy") and not (param == int(param) and 1 <= param <= 127):
        raise FaultSpecError(f"--inject {text!r}: node {param:g} must be 1..127")
    if kind == "error" and not (param == int(param) and 1 <= param <= 1000):
        raise FaultSpecError(f"--inject {text!r}: error frame count {param:g} must be 1..1000")
    if at_sync < 1:
        raise FaultSpecError(f"at_sync = {at_sync}: must be >= 1")
    return FaultSpec(kind, param, at_sync, seed)


class FaultInjector(can.BusABC):
    """Wraps `bus`; `on_arm` runs once when the fault is armed (the rack makes a drive fault for
    'emcy')."""

    def __init__(
        self, bus: can.BusABC, spec: FaultSpec, on_arm: Callable[[FaultSpec], None] | None = None
    ) -> None:
        self._bus = bus
        self.spec = spec
        self.on_arm = on_arm
        self.channel_info = f"fault injector ({spec.label}) on {bus.channel_info}"
        self._rng = np.random.default_rng(spec.seed)  # cycle frames: the same every run
        self._rng_async = np.random.default_rng(
            spec.seed + 1
        )  # heartbeats, whose timing is the wall clock's
        self._lock = threading.RLock()
        self._in_cycle = False
        self._buffer: list[can.Message] = []
        self._delayed: list[tuple[int, can.Message]] = []
        self.syncs = 0
        self.armed = False
        self.injected_at: dict | None = None
        self.counts = {
            "dropped": 0,
            "delayed": 0,
            "duplicated": 0,
            "reordered_cycles": 0,
            "error_frames": 0,
        }
        super().__init__(channel=bus.channel_info)

    # --- receive: count SYNCs, arm on the chosen one ----------------------------------------------
    def recv(self, timeout: float | None = None) -> can.Message | None:
        msg = self._bus.recv(timeout)
        if msg is not None and msg.arbitration_id == SYNC_ID and not msg.is_error_frame:
            with self._lock:
                self.syncs += 1
                self._in_cycle = True
                if self.syncs == self.spec.at_sync:
                    self._arm()
        return msg

    def _arm(self) -> None:
        self.armed = True
        self.injected_at = {"sync": self.syncs, "unix_time": time.time()}
        if self.on_arm is not None:
            self.on_arm(self.spec)

    # --- send: pass, buffer for the cycle, or drop ------------------------------------------------
    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        with self._lock:
            if self.armed and self._swallowed(msg):
                self.counts["dropped"] += 1
                return
            heartbeat = 0x700 <= msg.arbitration_id <= 0x77F
            if self.armed and self._in_cycle and not heartbeat:
                self._buffer.append(msg)
                return
            if (
                self.armed
                and self.spec.kind == "drop"
                and self._rng_async.random() < self.spec.param
            ):
                self.counts["dropped"] += 1
                return
        self._bus.send(msg, timeout)

    def _swallowed(self, msg: can.Message) -> bool:
        """Frames that never reach the wire: all of them after bus-off, a drive's heartbeat once
        it 'stopped'."""
        if self.spec.kind == "busoff":
            return True
        return self.spec.kind == "heartbeat" and msg.arbitration_id == 0x700 + int(self.spec.param)

    def end_cycle(self) -> None:
        """The rack answered the SYNC: release this cycle's frames with the fault applied, late
        ones first."""
        with self._lock:
            self._in_cycle = False
            frames, self._buffer = self._buffer, []
            if not self.armed:
                return
            out = [m for _, m in self._delayed if _ <= self.syncs]
            self._delayed = [(k, m) for k, m in self._delayed if k > self.syncs]
            kind, p = self.spec.kind, self.spec.param
            if self.syncs == self.spec.at_sync and kind in ("error", "busoff"):
                out += [self._error_frame() for _ in range(int(p) if kind == "error" else 1)]
            if kind == "reorder" and len(frames) > 1 and self._rng.random() < p:
                frames = [frames[i] for i in self._rng.permutation(len(frames))]
                self.counts["reordered_cycles"] += 1
            for m in frames:
                if kind == "drop" and self._rng.random() < p:
                    self.counts["dropped"] += 1
                elif kind == "delay" and (d := int(self._rng.integers(0, int(p) + 1))) > 0:
                    self._delayed.append((self.syncs + d, m))
                    self.counts["delayed"] += 1
                else:
                    out.append(m)
                    if kind == "duplicate" and self._rng.random() < p:
                        out.append(m)
                        self.counts["duplicated"] += 1
        for m in out:
            self._bus.send(m)

    def _error_frame(self) -> can.Message:
        self.counts["error_frames"] += 1
        cls = CAN_ERR_BUSOFF if self.spec.kind == "busoff" else CAN_ERR_CRTL
        data = bytes(
            [0, 0x10 if cls == CAN_ERR_CRTL else 0, 0, 0, 0, 0, 0, 0]
        )  # 0x10: error passive (tx)
        return can.Message(arbitration_id=cls, is_error_frame=True, is_extended_id=False, data=data)

    def record(self) -> dict:
        """What was injected and when, for summary.json."""
        return {
            "fault": self.spec.label,
            "kind": self.spec.kind,
            "param": self.spec.param,
            "seed": self.spec.seed,
            "armed_at_sync": self.spec.at_sync,
            "injected": self.injected_at,
            "counts": dict(self.counts),
        }

    def shutdown(self) -> None:
        super().shutdown()
        self._bus.shutdown()
