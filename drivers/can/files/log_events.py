"""What happened on a bus, as events a reviewer reads: EMCY frames with their CiA 301/402
meaning, each drive's CiA 402 state changes (from its statusword per SYNC), and the SYNC period
with its jitter."""

from __future__ import annotations

import struct
from collections.abc import Iterable
from dataclasses import dataclass

import can
import numpy as np

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.cia402 import StatuswordError

EMCY_BASE = 0x080  # EMCY COB-ID = 0x80 + node id (pre-defined connection set; 0x80 itself is SYNC)

#: CiA 301 table 21 (emergency error code classes), by the code's high byte or high nibble
_EMCY_CLASSES = (
    (0xFF00, 0x0000, "error reset or no error"),
    (0xFF00, 0x1000, "generic error"),
    (0xF000, 0x2000, "current"),
    (0xF000, 0x3000, "voltage"),
    (0xF000, 0x4000, "temperature"),
    (0xFF00, 0x5000, "device hardware"),
    (0xF000, 0x6000, "device software"),
    (0xFF00, 0x7000, "additional modules"),
    (0xFF00, 0x8100, "communication"),
    (0xFF00, 0x8200, "protocol error"),
    (0xFF00, 0x8300, "external (torque control)"),
    (0xFF00, 0x8400, "velocity speed controller"),
    (0xFF00, 0x8500, "position controller"),
    (0xFF00, 0x8600, "positioning controller"),
    (0xF000, 0x8000, "monitoring"),
    (0xFF00, 0x9000, "external error"),
    (0xFF00, 0xF000, "additional functions"),
    (0xFF00, 0xFF00, "device specific"),
)
_EMCY_SPECIFIC = {
    0x2310: "continuous over-current (device output side)",
    0x8110: "CAN overrun (objects lost)",
    0x8120: "CAN in error passive mode",
    0x8140: "recovered from bus off",
    0x8210: "PDO not processed due to length error",
    **c.EMCY_DESCRIPTIONS,
}


def emcy_meaning(code: int) -> str:
    """The code's own meaning where CiA 301/402 (or this bench's drives) name it, and always its
    class."""
    cls = next(
        (name for mask, value, name in _EMCY_CLASSES if code & mask == value), "unknown class"
    )
    own = _EMCY_SPECIFIC.get(code)
    return f"{own} ({cls})" if own else cls


@dataclass(frozen=True)
class Emcy:
    time: float
    node_id: int
    code: int
    register: int
    vendor: bytes

    @property
    def meaning(self) -> str:
        return emcy_meaning(self.code)

    def text(self) -> str:
        return (
            f"node {self.node_id}: EMCY 0x{self.code:04X} {self.meaning}, error register "
            f"0x{self.register:02X}"
        )


@dataclass(frozen=True)
class StateChange:
    time: float
    node_id: int
    axis: str
    before: str | None  # None: the first statusword of the node in the log
    after: str
    statusword: int

    def text(self) -> str:
        was = "first seen" if self.before is None else f"{self.before} ->"
        return (
            f"node {self.node_id} ({self.axis}): {was} {self.after} (statusword "
            f"0x{self.statusword:04X})"
        )


def emcy_frames(frames: Iterable[can.Message], node_ids: Iterable[int]) -> list[Emcy]:
    ids = {EMCY_BASE + n: n for n in node_ids}
    out = []
    for m in frames:
        if m.is_error_frame or m.is_remote_frame or m.arbitration_id not in ids:
            continue
        data = bytes(m.data).ljust(8, b"\0")
        code, register = struct.unpack_from("<HB", data)
        out.append(Emcy(m.timestamp, ids[m.arbitration_id], code, register, data[3:8]))
    return out


def state_name(sw: int) -> str:
    try:
        return c.decode_statusword(int(sw)).value
    except StatuswordError:
        return f"invalid statusword 0x{int(sw):04X}"


def state_changes(
    t: np.ndarray, statusword: np.ndarray, node_ids: list[int], axes: list[str]
) -> list[StateChange]:
    """Each drive's CiA 402 state at each SYNC it answered, reduced to the instants it changed."""
    out = []
    for k, (nid, name) in enumerate(zip(node_ids, axes, strict=True)):
        before = None
        for i in np.flatnonzero(statusword[:, k] >= 0):
            now = state_name(statusword[i, k])
            if now != before:
                out.append(StateChange(float(t[i]), nid, name, before, now, int(statusword[i, k])))
                before = now
    return sorted(out, key=lambda e: (e.time, e.node_id))


STATE_LEVELS = {s.value: i for i, s in enumerate(DriveState)}  # a state's row in the timeline plot


def sync_stats(stamps: np.ndarray, nominal: float) -> dict:
    """Period, jitter (period - nominal) and missed cycles (a gap of n periods misses n - 1) of
    SYNC stamps."""
    if len(stamps) < 2:
        return {"count": int(len(stamps)), "nominal_period_s": nominal}
    period = np.diff(stamps)
    jitter = period - nominal
    missed = np.maximum(np.round(period / nominal) - 1, 0)
    return {
        "count": int(len(stamps)),
        "nominal_period_s": nominal,
        "mean_period_s": float(period.mean()),
        "median_period_s": float(np.median(period)),
        "jitter_p99_s": float(np.percentile(np.abs(jitter), 99)),
        "jitter_max_s": float(np.abs(jitter).max()),
        "missed_cycles": int(missed.sum()),
    }
