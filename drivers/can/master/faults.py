"""Fault lines for `Feedback.faults`: one per EMCY of a drive in fault, in SI, naming axis and
node; and the master's bus monitor (missing, duplicated or late TPDOs, error frames, heartbeat
loss)."""

from __future__ import annotations

import collections
import threading
from collections.abc import Sequence

import can
import canopen

from drivers.base import AxisLimits, Diagnostics, DriveState
from drivers.can import cia402 as c
from drivers.fault_codes import Fault, FaultCode

#: the CiA 402 EMCY codes the simulated drives send, as the bench's fault codes
EMCY_FAULT_CODES = {
    c.EMCY_FOLLOWING_ERROR: FaultCode.FOLLOWING_ERROR,
    c.EMCY_POSITION_LIMIT: FaultCode.POSITION_LIMIT,
    c.EMCY_VELOCITY_LIMIT: FaultCode.VELOCITY_LIMIT,
    c.EMCY_HEARTBEAT: FaultCode.MASTER_HEARTBEAT_LOST,
}


def fault_lines(
    nodes: Sequence[canopen.RemoteNode],
    axes: Sequence[AxisLimits],
    states: Sequence[DriveState],
    counts_per_unit: Sequence[float],
    t: float,
) -> list[Fault]:
    out = []
    for node, ax, state, cpu in zip(nodes, axes, states, counts_per_unit, strict=True):
        if state not in (DriveState.FAULT, DriveState.FAULT_REACTION_ACTIVE):
            continue
        who = f"axis {ax.name} (node {node.id})"
        emcys = list(node.emcy.active)
        for e in emcys:
            detail = c.EMCY_DESCRIPTIONS.get(e.code, e.get_desc())
            if e.code == c.EMCY_FOLLOWING_ERROR:
                fe = int.from_bytes(e.data[:4], "little", signed=True) / cpu
                detail = (
                    f"following error {abs(fe):.4g} {ax.unit} > window "
                    f"{ax.following_error_window:.4g} {ax.unit}"
                )
            out.append(
                Fault(
                    EMCY_FAULT_CODES.get(e.code, FaultCode.DRIVE_FAULT),
                    f"{who}: EMCY 0x{e.code:04X}: {detail} (t = {t:.3f} s)",
                )
            )
        if not emcys:
            out.append(
                Fault(
                    FaultCode.DRIVE_FAULT,
                    f"{who}: statusword reports {state.value} (t = {t:.3f} s)",
                )
            )
    return out


class BusMonitor:
    """The master's watch on the bus, frame by frame (a listener of its own on the master's
    notifier).

    Per SYNC window it counts every frame by COB-ID and every error frame. `check()` at the end of a
    cycle turns them into fault lines: an error frame or bus-off; an expected TPDO received more
    than once after one SYNC (duplicated or late: a synchronous PDO comes exactly once per SYNC); a
    TPDO missing; a node whose heartbeat is older than the consumer time. Heartbeat age is measured
    on the bus's own clock, the receive timestamps of the frames: the newest frame the master has
    taken in against the node's newest heartbeat. A master that was itself late to read its queue (a
    GIL-holding collection, a slow host) has the heartbeats that are in the queue read by the time
    the cycle's TPDOs are, so it does not mistake its own stall for a dead node.

    A TPDO missing after its SYNC is pending until the next SYNC goes out: if it arrived by then it
    was late (counted in `late_tpdos`, no fault: the host or the rack was slow, and the dry-run
    report shows the missed deadlines), if not it was lost, and the next `check()` names it (one
    cycle after the first sign). The bench dry-runs a command stream before any motor moves, and a
    cyclic exchange that loses frames is a defect of the bus to be fixed, not averaged away: one
    lost TPDO is a fault (`miss_limit` = 1). A monitor for a bus known to be lossy may instead
    tolerate `miss_limit` - 1 consecutive misses per TPDO (its values are held) and up to
    `loss_limit` of the TPDOs of the last `loss_window` SYNCs; `tolerated_misses` counts them.
    """

    def __init__(
        self,
        tpdo_nodes: dict[int, int],
        consumer_s: float,
        miss_limit: int = 1,
        loss_window: int = 20,
        loss_limit: float = 0.05,
    ) -> None:
        self.tpdo_nodes = tpdo_nodes  # COB-ID -> node ID of every expected TPDO
        self.consumer_s = consumer_s
        if miss_limit < 1 or not 0.0 <= loss_limit < 1.0:
            raise ValueError(
                f"miss_limit = {miss_limit} (>= 1), loss_limit = {loss_limit} (in [0, 1))"
            )
        self.miss_limit = miss_limit
        self.loss_limit = loss_limit  # share of the expected TPDOs of the last `loss_window` SYNCs
        self._losses: collections.deque[tuple[int, int]] = collections.deque(maxlen=loss_window)
        self.counts: dict[int, int] = {}
        self.errors: list[int] = []
        self.misses = {cob: 0 for cob in tpdo_nodes}
        self.tolerated_misses = 0  # cycles in which a TPDO was missing once, values held
        self._checked: dict[int, int] = {}
        self.cause_sync: int | None = None  # the SYNC whose answers first showed the fault detected
        self._late: list[tuple[int, int]] = []
        self._pending: dict[int, int] = {}  # strict: COB-ID -> the SYNC after which it was missing
        self._lost: list[
            tuple[int, int]
        ] = []  # strict: (COB-ID, SYNC) still missing when the next SYNC went out
        self.late_tpdos = 0  # strict: TPDOs that came after their cycle was judged
        self._closing: tuple[dict, dict, dict] | None = (
            None  # (counts, checked, pending) of the window before
        )
        self._window_start: float | None = None  # its SYNC's send time (time.time())
        self._hb_nodes = {0x700 + node: node for node in set(tpdo_nodes.values())}
        self.heartbeats: dict[
            int, float
        ] = {}  # node ID -> receive timestamp (s) of its newest heartbeat
        self.bus_time: float | None = None  # receive timestamp of the newest frame taken in
        self._first: float | None = (
            None  # ... of the first one: a node silent since then is timed from it
        )
        self._lock = threading.Lock()

    def on_frame(self, msg: can.Message) -> None:
        with self._lock:
            if msg.is_error_frame:
                self.errors.append(msg.arbitration_id)
            else:
                cob = msg.arbitration_id
                # a frame stamped before this window's SYNC went out belongs to the window before,
                # whenever this process got to read it (a starved notifier thread is the host's
                # delay, not the bus's)
                into = (
                    self._closing[0]
                    if self._closing is not None
                    and self._window_start is not None
                    and msg.timestamp < self._window_start
                    and cob in self.tpdo_nodes
                    else self.counts
                )
                into[cob] = into.get(cob, 0) + 1
                if (node := self._hb_nodes.get(msg.arbitration_id)) is not None:
                    self.heartbeats[node] = msg.timestamp
            self.bus_time = (
                msg.timestamp if self.bus_time is None else max(self.bus_time, msg.timestamp)
            )
            if self._first is None:
                self._first = msg.timestamp

    def new_window(self, sync_time: float | None = None) -> None:
        """Called just before a SYNC goes out (`sync_time`: its send time on the frames' clock,
        time.time()). The window it closes is judged at the next `check()`, with every frame
        stamped before `sync_time` that is read by then: a TPDO that came again after its cycle
        was checked was late (duplicated or late, a fault); one missing at the check and there by
        the next SYNC was late; one still missing, lost."""
        with self._lock:
            self._judge_closing()  # a window before, if no check() came in between
            self._closing = (self.counts, self._checked, self._pending)
            self.counts, self._checked, self._pending = {}, {}, {}
            self._window_start = sync_time

    def _judge_closing(self) -> None:
        if self._closing is None:
            return
        counts, checked, pending = self._closing
        self._closing = None
        for cob, n in counts.items():
            if n > 1 and checked.get(cob, 0) <= 1 and cob in self.tpdo_nodes:
                self._late.append((cob, n))
        for cob, sync in pending.items():
            if counts.get(cob, 0) == 1:
                self.late_tpdos += 1
            elif counts.get(cob, 0) == 0:
                self._lost.append((cob, sync))

    def check(self, sync: int) -> list[Fault]:
        """Fault lines of the cycle just closed (SYNC number `sync`); empty when the bus is
        healthy."""
        with self._lock:
            self._judge_closing()
            counts, errors, late, gone = dict(self.counts), self.errors, self._late, self._lost
            now, heard = (
                self.bus_time,
                {n: self.heartbeats.get(n, self._first) for n in self._hb_nodes.values()},
            )
            self.errors, self._late, self._lost, self._checked = [], [], [], counts
            if self.miss_limit == 1:
                self._pending = {cob: sync for cob in self.tpdo_nodes if counts.get(cob, 0) == 0}
        out: list[Fault] = []
        causes: list[int] = []
        for cls in sorted(set(errors)):
            what = "bus-off" if cls & 0x040 else f"error frame (class 0x{cls:03X})"
            out.append(Fault(FaultCode.BUS_ERROR, f"bus: {what} received around SYNC {sync}"))
            causes.append(sync)
        for cob, n in late:
            out.append(
                Fault(
                    FaultCode.TPDO_DUPLICATED,
                    f"node {self.tpdo_nodes[cob]}: TPDO 0x{cob:03X} received "
                    f"{n} times after SYNC {sync - 1}: duplicated or late",
                )
            )
            causes.append(sync - 1)
        for cob, node in self.tpdo_nodes.items():
            if (n := counts.get(cob, 0)) > 1:
                out.append(
                    Fault(
                        FaultCode.TPDO_DUPLICATED,
                        f"node {node}: TPDO 0x{cob:03X} received {n} times "
                        f"after SYNC {sync}: duplicated or late",
                    )
                )
                causes.append(sync)
        for cob, k in gone:
            out.append(
                Fault(
                    FaultCode.TPDO_LOST,
                    f"node {self.tpdo_nodes[cob]}: TPDO 0x{cob:03X} of SYNC {k} "
                    "lost: missing after it and not received before the next SYNC",
                )
            )
            causes.append(k)
        if self.miss_limit > 1:
            self._tolerant_lines(counts, sync, out, causes)
        for node, last in sorted(heard.items()):
            if now is not None and last is not None and now - last > self.consumer_s:
                out.append(
                    Fault(
                        FaultCode.HEARTBEAT_LOST,
                        f"node {node}: heartbeat lost: none for {(now - last) * 1e3:.0f} ms ≥ "
                        f"consumer time {self.consumer_s * 1e3:.0f} ms",
                    )
                )
                causes.append(sync)
        if causes and self.cause_sync is None:
            self.cause_sync = min(causes)
        return out

    def _tolerant_lines(
        self, counts: dict[int, int], sync: int, out: list[Fault], causes: list[int]
    ) -> None:
        """The tolerant monitor's rules (`miss_limit` > 1): consecutive misses per TPDO, the loss
        share over the window, and the cycles it held values for."""
        for cob, node in self.tpdo_nodes.items():
            self.misses[cob] = self.misses[cob] + 1 if counts.get(cob, 0) == 0 else 0
            if self.misses[cob] >= self.miss_limit:
                out.append(
                    Fault(
                        FaultCode.TPDO_LOST,
                        f"node {node}: TPDO 0x{cob:03X} missing for "
                        f"{self.misses[cob]} consecutive SYNCs (up to SYNC {sync})",
                    )
                )
                causes.append(sync - self.misses[cob] + 1)
        lost = sum(1 for cob in self.tpdo_nodes if counts.get(cob, 0) == 0)
        self._losses.append((sync, lost))
        expected = self._losses.maxlen * len(self.tpdo_nodes)
        if (total := sum(n for _, n in self._losses)) > self.loss_limit * expected:
            out.append(
                Fault(
                    FaultCode.TPDO_LOSS_RATE,
                    f"bus: {total} of the {expected} TPDOs expected in the last "
                    f"{self._losses.maxlen} SYNCs missing (> {self.loss_limit:.0%}, up to SYNC "
                    f"{sync})",
                )
            )
            causes.append(next(k for k, n in self._losses if n))
        if lost and not out:
            self.tolerated_misses += 1


def fault_report(diag: Diagnostics) -> dict | None:
    """The "fault" block of summary.json for a run with an injected fault: the injector's record
    and the master's, with detection latency and every frame the bus carried after the detection
    (from the log), per kind."""
    if diag.injected is None:
        return None
    bus = diag.bus or {}
    rec = dict(diag.injected) | {
        "detected": diag.detected,
        "cause_sync": bus.get("cause_sync"),
        "tolerated_missing_cycles": bus.get("tolerated_misses"),
        "late_tpdos": bus.get("late_tpdos"),
    }
    det, inj = rec.get("detected"), rec.get("injected") or {}
    if det is not None and inj:
        rec["latency_cycles"] = det["sync"] - inj["sync"]
        rec["latency_ms"] = (det["unix_time"] - inj["unix_time"]) * 1e3
        # from the cycle that first showed it (a drop run or a late frame may start after the
        # injector armed)
        rec["latency_from_cause_cycles"] = det["sync"] - (rec.get("cause_sync") or det["sync"])
    bus_log = diag.bus_log
    if det is None or bus_log is None or not bus_log.exists():
        rec["after_detection"] = None
        return rec
    controlwords: dict[str, list[str]] = {}
    nmt, n = [], 0
    since = det.get(
        "log_time", det["unix_time"]
    )  # on the log's clock (the bench's in an unpaced run)
    for msg in can.LogReader(str(bus_log)):
        if msg.timestamp < since:
            continue
        n += 1
        cob = msg.arbitration_id
        if 0x201 <= cob <= 0x27F and len(msg.data) >= 2:
            cws = controlwords.setdefault(str(cob - 0x200), [])
            cw = f"0x{int.from_bytes(msg.data[:2], 'little'):04X}"
            if not cws or cws[-1] != cw:
                cws.append(cw)
        elif cob == 0 and len(msg.data) == 2:
            nmt.append(f"000#{bytes(msg.data).hex().upper()}")
    rec["after_detection"] = {"frames": n, "rpdo_controlwords_by_node": controlwords, "nmt": nmt}
    return rec
