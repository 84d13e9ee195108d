"""`CanDriver`: the `Driver` seam over a CANopen bus of CiA 402 drives in cyclic synchronous
position (CSP) or interpolated position (IP) mode.

Construction validates and builds the object dictionaries, nothing more. Bring-up (`configure()`):
NMT pre-operational, SDO configuration of every drive and the level sensor with read-back
(`drivers.can.master.bringup`), a heartbeat from every node, NMT start, first SYNC. `enable()` walks
the 402 state machine (Shutdown 0x06, Switch on 0x07, Enable operation 0x0F) one SYNC per step with
the statusword checked, after setting each setpoint (CSP: target 0x607A; IP: data record 0x60C1:1,
with the enable-ip bit 4 beside enable operation) to the drive's own 0x6064. Each cycle `write()`
sends one RPDO per axis (controlword + setpoint in counts) and `sync()` sends SYNC and
waits, bounded, for every node's TPDOs of that cycle. A fault anywhere sends quick stop (0x02) to
every other drive at once. SI inside; counts only in the PDOs. Real time (`realtime=True`): SYNC on
the kernel's timer on SocketCAN, `sync()` then waits for it instead of sending it
(`drivers/can/master/bus_sync.py`); the Python pacer on `virtual` (`drivers/can/master/pacing.py`);
the process pinned to one CPU for the run (`drivers/can/master/cpu_pin.py`).
"""

from __future__ import annotations

import collections
import math
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

import can
import canopen
import numpy as np
from canopen.profiles.p402 import BaseNode402

from drivers.base import AxisLimits, Diagnostics, Driver, DriverError, DriveState, Feedback
from drivers.can import cia402 as c
from drivers.can.bus.channel import is_python_virtual, open_bus
from drivers.can.devices.sensor import decode_level, sensor_object_dictionary
from drivers.can.files.bus_log import BusLog
from drivers.can.files.dbc_export import export_dbc
from drivers.can.files.eds import file_tpdos, fixed_mapping, load_eds, per_node
from drivers.can.master.bringup import configure_drive, configure_sensor, wait_for_node
from drivers.can.master.bus_sync import BusTimedSync
from drivers.can.master.cpu_pin import CpuPin
from drivers.can.master.faults import BusMonitor, fault_lines
from drivers.can.master.pacing import SyncPacer
from drivers.can.master.sdo_retry import NodeAborts
from drivers.can.master.survey import Survey, check_kinds, require_accepted, survey_nodes
from drivers.can.pdo.codec import PdoCodec, cache_tpdo_values, read_mapped
from drivers.can.pdo.layout import (
    MASTER_ID,
    RPDO_CONTROL,
    SYNC_ID,
    AxisBus,
    BusLayout,
    dbc_path,
    drive_rpdos,
    layout_path,
)
from robots.seam import SetpointGuard

SYNC_TIMERS = ("auto", "pacer", "bus")


class Closeable(Protocol):
    def close(self) -> None: ...


class CanDriver(Driver):
    """`owned`: what this driver closes after the bus (a local drive rack, its bus, a fault
    injector); `injector`: a fault injector whose record `diagnostics()` reports."""

    name = "can"

    def __init__(
        self,
        axes: Sequence[AxisLimits],
        cycle_time: float,
        *,
        channel: str = "vcan0",
        node_ids: Sequence[int] | None = None,
        sensor_id: int | None = None,
        master_id: int = MASTER_ID,
        heartbeat_ms: int = 100,
        consumer_ms: int = 1000,
        realtime: bool = False,
        sync_timeout: float = 0.5,
        boot_timeout: float = 2.0,
        physics_dt: float | None = None,
        log_path: str | Path | None = None,
        bus_log: BusLog | None = None,
        sdo_timeout: float = 1.0,
        burst_gap: float = 0.02,
        eds: str | Path | None = None,
        guard: SetpointGuard | None = None,
        owned: Sequence[Closeable] = (),
        injector=None,
        survey: Sequence[str] | None = None,
        cpu: int | str | None = "auto",
        sync_timer: str = "auto",
        position_mode: str = "auto",
        scales: Sequence[float | None] | None = None,
        bus_plan=None,
    ) -> None:
        """`eds`: one file for every drive, or one per axis. `bus_plan`: a bus.yml's
        (`drivers.can.files.bus_plan.BusPlan`): its nodes, files, master ID, scaling, position
        mode, PDOs and SDO lists."""
        super().__init__(axes, cycle_time, guard)
        self.bus_plan = bus_plan
        if bus_plan is not None:
            node_ids, master_id, eds = bus_plan.node_ids, bus_plan.master_id, bus_plan.dcfs
            scales, position_mode = bus_plan.scales, bus_plan.mode
        ids = list(node_ids) if node_ids is not None else list(range(1, self.n_axes + 1))
        if (
            len(ids) != self.n_axes
            or len(set(ids)) != len(ids)
            or not all(1 <= i <= 127 for i in ids)
        ):
            raise ValueError(
                f"node_ids = {ids}: must be {self.n_axes} distinct IDs in 1..127, one per axis"
            )
        # the drives' object dictionaries (the shipped EDS, or `eds`, a vendor's), checked before
        # the bus opens
        drive_ods = [load_eds(f, i) for f, i in zip(per_node(eds, len(ids)), ids, strict=True)]
        self.channel, self.realtime, self.sync_timeout = channel, realtime, sync_timeout
        self.sync_count = 0
        self.sync_times: list[float] = []  # perf_counter of every SYNC sent (jitter statistics)
        self.transitions: list[tuple[float, int, str, str]] = []  # (bench time, node, from, to)
        self._owned = list(owned)
        self.injector = injector
        # a drive survey before the bring-up writes anything (drivers.can.master.survey): None, or
        # the accepted kinds
        self._survey_accept = None if survey is None else check_kinds(survey)
        self.survey: Survey | None = None
        if position_mode not in c.MODE_CHOICES:
            raise ValueError(
                f"position_mode = {position_mode!r}: must be one of {', '.join(c.MODE_CHOICES)}"
            )
        self.position_mode = position_mode  # asked: "auto", "csp" or "ip"
        self.scales = [None] * self.n_axes if scales is None else list(scales)  # --scale
        self.mode: c.PositionMode | None = None  # streamed in: set at bring-up
        self.drive_notes: tuple[str, ...] = ()  # set at bring-up (configure_drive)
        self.twin_notes: tuple[str, ...] = ()  # a local pair's simulated drives' assumptions
        self._closed = False
        self._configured = False
        self._stopping = False
        self._running = False  # enabled and streaming: bus faults become fault lines
        self.burst_gap = burst_gap  # s without a new TPDO after which a cycle's answers are over
        self._answer_times: collections.deque[float] = collections.deque(
            maxlen=200
        )  # SYNC -> last TPDO, s
        self.hb_consumer_s = (
            3 * heartbeat_ms / 1000
        )  # the master's heartbeat consumer time for every node
        self.detected: dict | None = None  # the first fault seen while running: when, and why
        self._bus_faults: list[str] = []
        self._rx_frames = 0
        self._bus_error = False
        self.monitor: BusMonitor | None = None
        if sync_timer not in SYNC_TIMERS:
            raise ValueError(f"sync_timer = {sync_timer!r}: must be one of {SYNC_TIMERS}")
        self._rx = threading.Condition()
        # real time: SYNC on the bus's own timer (the kernel's broadcast manager on SocketCAN) and
        # the cycle run on each SYNC received (drivers/can/master/bus_sync.py), or on the Python
        # pacer; 'auto': the bus's timer where it is the kernel's
        bus_timed = realtime and (
            sync_timer == "bus" or (sync_timer == "auto" and not is_python_virtual(channel))
        )
        self._pacer = SyncPacer(cycle_time) if realtime and not bus_timed else None
        self.bus_sync = (
            BusTimedSync(channel, cycle_time, self._rx, self._open_window) if bus_timed else None
        )
        # ... its counts: `bus_sync.late` (SYNCs whose cycle's RPDOs came after them), `.skipped`,
        # `.stamps`
        self.paces_itself = realtime
        if not (cpu is None or cpu == "auto" or (isinstance(cpu, int) and cpu >= 0)):
            raise ValueError(
                f"cpu = {cpu!r}: must be 'auto', a CPU number >= 0, or None (no pinning)"
            )
        self._cpu = cpu  # real time: the CPU to pin to ('auto': the highest allowed)
        self._cpu_pin: CpuPin | None = None
        self._received: set[int] = set()
        self.bus_log = bus_log
        self._log_path = log_path
        self._nodes = [BaseNode402(i, od) for i, od in zip(ids, drive_ods, strict=True)]
        self._sensor = (
            canopen.RemoteNode(sensor_id, sensor_object_dictionary(sensor_id))
            if sensor_id
            else None
        )
        self._hb: dict[int, tuple[float, int]] = {}
        self._bring_up_args = (
            master_id,
            heartbeat_ms,
            consumer_ms,
            boot_timeout,
            physics_dt,
            sdo_timeout,
        )
        self._net: canopen.Network | None = None
        self._hb_task = None

    def configure(self) -> None:
        """Open the bus and bring every node up: NMT pre-operational, SDO configuration with
        read-back, heartbeats, NMT start, first SYNC. On any failure the bus is released and the
        error raised."""
        if self._configured:
            raise DriverError("configure: the drives are already configured")
        if self._closed:
            raise DriverError("configure: driver is closed")
        self._configured = True
        master_id, heartbeat_ms, consumer_ms, boot_timeout, physics_dt, sdo_timeout = (
            self._bring_up_args
        )
        try:
            if (
                self.realtime and self._cpu is not None
            ):  # before the bus's threads start: they inherit it
                self._cpu_pin = CpuPin.pin(None if self._cpu == "auto" else self._cpu)
            # the log starts before any frame is sent (or is handed in, started before the drives
            # booted)
            if self.bus_log is None and self._log_path is not None:
                self.bus_log = BusLog.for_run(
                    self.channel, self._log_path, self.cycle_time, self.realtime
                )
            self._net = canopen.Network(open_bus(self.channel))
            self._net.NOTIFIER_CYCLE = (
                0.05  # receive timeout: bounds how long close() waits for the thread
            )
            self._net.connect()
            if self.bus_sync is not None:
                self._net.subscribe(SYNC_ID, self.bus_sync.on_frame)
            for node in self._all_nodes:
                node.sdo.RESPONSE_TIMEOUT = (
                    sdo_timeout  # canopen's 0.3 s is short for a loaded (emulated) host
                )
                self._net.add_node(node)
                node.nmt.add_heartbeat_callback(
                    lambda state, nid=node.id: self._on_heartbeat(nid, state)
                )
            self._hb_task = self._net.send_periodic(
                0x700 + master_id, bytes([0x05]), heartbeat_ms / 1000
            )
            self._bring_up(master_id, heartbeat_ms, consumer_ms, boot_timeout, physics_dt)
        except BaseException:
            self.close()
            raise

    # --- bring-up ---------------------------------------------------------------------------------
    @property
    def _all_nodes(self) -> list[canopen.RemoteNode]:
        return [*self._nodes, *([self._sensor] if self._sensor is not None else [])]

    def _on_heartbeat(self, node_id: int, state: int) -> None:
        with self._rx:
            self._hb[node_id] = (time.monotonic(), state)
            self._rx.notify_all()

    def _wait_heartbeats(self, since: float, state: int, timeout: float) -> None:
        def fresh() -> list[int]:
            return [
                n.id
                for n in self._all_nodes
                if not (
                    n.id in self._hb and self._hb[n.id][0] > since and self._hb[n.id][1] == state
                )
            ]

        with self._rx:
            if not self._rx.wait_for(lambda: not fresh(), timeout):
                raise DriverError(
                    f"node(s) {fresh()}: no heartbeat in NMT state {state} within {timeout} s"
                )

    def _bring_up(
        self,
        master_id: int,
        heartbeat_ms: int,
        consumer_ms: int,
        boot_timeout: float,
        physics_dt: float | None,
    ) -> None:
        plan = self.bus_plan
        for node in self._all_nodes:
            node.nmt.state = "PRE-OPERATIONAL"
        if self._survey_accept is not None:  # read only; refuse before the first SDO write
            for node in self._nodes:
                try:
                    wait_for_node(node, boot_timeout, f"node {node.id}")
                except NodeAborts:  # up, and refusing 0x1000: the survey names the abort
                    pass
            self.survey = survey_nodes(
                self._nodes, self.axes, self.position_mode, None if plan is None else plan.scales
            )
            require_accepted(self.survey, self._survey_accept)
        configured_axes = []
        mode = self.position_mode  # "auto": the first drive's choice, then every drive in it
        for k, (node, ax, scale) in enumerate(
            zip(self._nodes, self.axes, self.scales, strict=True)
        ):
            axis_bus, notes, chosen = configure_drive(
                node,
                ax,
                self.cycle_time,
                master_id,
                heartbeat_ms,
                consumer_ms,
                boot_timeout,
                mode,
                scale,
                None if plan is None else (plan.rpdos, plan.tpdos, plan.drives[k]),
            )
            configured_axes.append((axis_bus, notes))
            mode = chosen.name
        self.mode = c.POSITION_MODES[mode]
        axes = tuple(a for a, _ in configured_axes)
        # what each drive lacked that the master would have written or read, and what it means
        self.drive_notes = tuple(n for _, notes in configured_axes for n in notes)
        if self._sensor is not None:
            configure_sensor(self._sensor, heartbeat_ms, boot_timeout)
        configured = time.monotonic()
        self._wait_heartbeats(configured, 127, 3 * heartbeat_ms / 1000 + boot_timeout)
        start_q = [node.sdo[c.POSITION_ACTUAL].raw for node in self._nodes]
        for node in self._all_nodes:
            if isinstance(node, BaseNode402):
                node.setup_pdos(
                    upload=False
                )  # BaseNode402 caches every TPDO value in node.tpdo_values
            else:
                node.pdo.subscribe()
            for pdo_map in node.tpdo.map.values():
                if pdo_map.enabled:
                    if isinstance(node, BaseNode402):
                        cache_tpdo_values(node, pdo_map)
                    pdo_map.add_callback(self._on_tpdo)
            node.nmt.state = "OPERATIONAL"
        self._expected = {
            m.cob_id for n in self._all_nodes for m in n.tpdo.map.values() if m.enabled
        }
        self.monitor = BusMonitor(
            {m.cob_id: n.id for n in self._all_nodes for m in n.tpdo.map.values() if m.enabled},
            self.hb_consumer_s,
        )
        self._net.notifier.add_listener(self.monitor.on_frame)
        self._net.notifier.add_listener(self._on_error_frame)
        self._cw = [c.CW_DISABLE_VOLTAGE] * self.n_axes
        self._targets = np.array(start_q, dtype=np.int64)
        self._states = [DriveState.NOT_READY_TO_SWITCH_ON] * self.n_axes
        self._levels = (math.nan, math.nan)
        self._rpdo_sent = False
        fixed_rx = fixed_mapping(self._nodes[0].object_dictionary, "rx", 1)
        rx_numbers = (
            [RPDO_CONTROL.number] if plan is None else [s.number for s in plan.rpdos]
        )  # every drive's RPDOs, each with its codec
        self._rpdo_out = [
            [(m, PdoCodec.of(m)) for m in (n.rpdo[k] for k in rx_numbers)] for n in self._nodes
        ]
        for pdo_map, _ in (p for node_maps in self._rpdo_out for p in node_maps):
            for var in pdo_map.map:  # what the master does not stream: set once
                if var.index in (c.CONTROLWORD, self.mode.setpoint[0]):
                    continue
                default = var.od.default if isinstance(var.od.default, int) else 0
                var.raw = self.mode.code if var.index == c.MODES_OF_OPERATION else default
        self._sensor_codec = PdoCodec.of(self._sensor.tpdo[1]) if self._sensor is not None else None
        self.layout = BusLayout(
            self.cycle_time,
            axes,
            self._sensor.id if self._sensor else None,
            master_id,
            physics_dt,
            paced=self.realtime,
            # every drive maps alike: one file's, or the bus.yml's
            tpdos=file_tpdos(self._nodes[0].object_dictionary) if plan is None else plan.tpdos,
            mode=self.mode.name,
            rpdo_map=(None if fixed_rx is None else (fixed_rx,))
            if plan is None or plan.rpdos == drive_rpdos(self.mode.name)
            else plan.rpdos,
            cob_ids=() if plan is None else plan.cob_ids(),
        )
        self._prev_position: np.ndarray | None = None
        self.counts_per_unit = np.array([a.counts_per_unit for a in axes])
        if self.bus_log is not None:
            self.layout.save(layout_path(self.bus_log.path))
            export_dbc(self.layout, dbc_path(self.bus_log.path))
        self._fb = self.sync()

    # --- the cycle --------------------------------------------------------------------------------
    def _on_tpdo(self, pdo_map: canopen.pdo.PdoMap) -> None:
        with self._rx:
            self._received.add(pdo_map.cob_id)
            self._rx_frames += 1
            if self._received >= self._expected:
                self._rx.notify_all()

    def _open_window(self, sync_time: float) -> None:
        """A SYNC opens the window of its cycle's TPDOs (the monitor's, and the wait's); under
        `_rx`."""
        if self.monitor is not None:
            self.monitor.new_window(sync_time)
        self._received = set()
        self._rx_frames = 0

    def _timer_name(self) -> str:
        return "python pacer" if self.bus_sync is None else self.bus_sync.name()

    def _on_error_frame(self, msg: can.Message) -> None:
        """An error frame ends the wait for this cycle's TPDOs at once (the monitor names it)."""
        if msg.is_error_frame:
            with self._rx:
                self._bus_error = True
                self._rx.notify_all()

    def _send_rpdos(self) -> None:
        if self.bus_sync is not None and self._running:
            self.bus_sync.rpdos_sent()
        setpoint, follow = self.mode.setpoint[0], self.mode.follow_bits
        for node_maps, cw, target in zip(self._rpdo_out, self._cw, self._targets, strict=True):
            if c.commands_enable(cw):
                cw |= follow  # IP: enable ip mode with enable operation
            values = {c.CONTROLWORD: cw, setpoint: int(target)}
            for pdo_map, codec in node_maps:
                if codec is None:
                    for var in pdo_map.map:
                        if var.index in values:
                            var.raw = values[var.index]
                else:
                    codec.pack_into(pdo_map, codec.values_by_index(pdo_map, values))
                pdo_map.transmit()
        self._rpdo_sent = True

    def sync(self) -> Feedback:
        if self._closed:
            raise DriverError("driver is closed")
        if self._net is None:
            raise DriverError("sync: configure() first (the bus is not up)")
        if not self._rpdo_sent:
            self._send_rpdos()  # every SYNC has its RPDOs: hold the last targets
        if self.bus_sync is not None:
            self.bus_sync.wait_next(self.sync_timeout)
        else:
            if self._pacer is not None:
                self._pacer.wait()
            with self._rx:  # the frames' clock: virtual and SocketCAN stamp time.time()
                self._open_window(time.time())
            self._net.sync.transmit()
        self.sync_times.append(time.perf_counter())
        ok, missing = self._wait_tpdos(tolerant=self._running or self._stopping)
        if not ok and not (self._running or self._stopping):
            raise DriverError(
                f"SYNC {self.sync_count + 1}: no TPDO 0x{', 0x'.join(f'{m:03X}' for m in missing)} "
                f"within {self.sync_timeout} s"
            )
        if self.bus_sync is not None:
            self.sync_count = (
                self.bus_sync.settle()
            )  # every SYNC on the bus stepped the plant: the bench clock
        else:
            self.sync_count += 1
        self._rpdo_sent = False
        if (
            self.monitor is not None
            and self._running
            and self.detected is None
            and not self._bus_faults
        ):
            self._bus_faults = self.monitor.check(self.sync_count)
        self._fb = self._feedback()
        return self._fb

    def _wait_tpdos(self, tolerant: bool) -> tuple[bool, list[int]]:
        """Wait (at most sync_timeout) for every TPDO of this SYNC. While running (`tolerant`)
        the cycle goes on without them, and the monitor judges it: as fast as possible, only
        after sync_timeout (a stalled host is no lost frame, and the wait costs time only when a
        frame really is lost); in real time, or while stopping, once the burst went quiet with
        TPDOs still missing. Quiet means no new TPDO for `burst_gap` or three times the longest
        complete answer of the last 200 cycles, whichever is longer (a slow host or a remote rack
        answers slowly, and that is no fault)."""
        sent = time.monotonic()
        deadline = sent + self.sync_timeout
        gap = max(self.burst_gap, 3 * max(self._answer_times, default=0.0))
        by_quiet = tolerant and (self.realtime or self._stopping or self.detected is not None)
        seen = -1

        def complete() -> bool:
            return self._received >= self._expected or (tolerant and self._bus_error)

        with self._rx:
            while not complete():
                left = deadline - time.monotonic()
                quiet = self._rx_frames == seen and (self._rx_frames > 0 or self._stopping)
                if left <= 0 or (by_quiet and quiet):
                    break
                seen = self._rx_frames
                self._rx.wait_for(complete, min(left, gap) if by_quiet else left)
            ok = self._received >= self._expected
            if ok:
                self._answer_times.append(time.monotonic() - sent)
            return ok, sorted(self._expected - self._received)

    def _feedback(self) -> Feedback:
        t = self.sync_count * self.cycle_time
        raw = [n.tpdo_values for n in self._nodes]
        states = []
        for k, (node, values) in enumerate(zip(self._nodes, raw, strict=True)):
            state = c.decode_statusword(values[c.STATUSWORD])
            if state is not self._states[k]:
                self.transitions.append((t, node.id, self._states[k].value, state.value))
            states.append(state)
        self._states = states
        cpu = self.counts_per_unit
        position = np.array([v[c.POSITION_ACTUAL] for v in raw], dtype=float) / cpu
        if c.VELOCITY_ACTUAL in raw[0]:
            velocity = np.array([v[c.VELOCITY_ACTUAL] for v in raw], dtype=float) / cpu
        else:  # a drive that cannot map 0x606C: the position's change over the cycle
            prev = position if self._prev_position is None else self._prev_position
            velocity = (position - prev) / self.cycle_time
        self._prev_position = position
        self.drive_following_error = (
            np.array([v[c.FOLLOWING_ERROR_ACTUAL] for v in raw], dtype=float) / cpu
            if c.FOLLOWING_ERROR_ACTUAL in raw[0]
            else np.full(len(raw), np.nan)
        )
        if self._sensor is not None:
            m = self._sensor.tpdo[1]
            self._levels = tuple(decode_level(v) for _, v in read_mapped(m, self._sensor_codec))
        faults = (
            fault_lines(self._nodes, self.axes, states, self.counts_per_unit, t) + self._bus_faults
        )
        if faults and self._running and self.detected is None:
            self.detected = {
                "sync": self.sync_count,
                "bench_time_s": t,
                "unix_time": time.time(),
                "reason": faults[0],
                "lines": list(faults),
            }
        if faults and not self._stopping:
            self._quick_stop_others()
        return Feedback(
            time=t,
            position=position,
            velocity=velocity,
            demand=self._targets / cpu,
            states=tuple(states),
            faults=tuple(faults),
            levels=self._levels if self._sensor is not None else None,
        )

    def _quick_stop_others(self) -> None:
        """On a fault: quick stop (controlword 0x02) to every drive not in fault, all in one
        burst of RPDOs."""
        self._stopping = True
        self._cw = [
            c.CW_DISABLE_VOLTAGE if s in c.FAULTED else c.CW_QUICK_STOP for s in self._states
        ]
        self._send_rpdos()

    def read(self) -> Feedback:
        if not hasattr(self, "_fb"):
            raise DriverError("read: configure() first (no feedback before the bus is up)")
        return self._fb

    @property
    def missed_cycles(self) -> int:
        """Real-time mode: SYNC deadlines passed by more than a cycle (Python pacer), or cycles
        whose RPDOs came after the next SYNC (bus-timed); 0 otherwise."""
        if self.bus_sync is not None:
            return len(self.bus_sync.late)
        return self._pacer.missed if self._pacer is not None else 0

    def diagnostics(self) -> Diagnostics:
        m = self.monitor
        bus = (
            None
            if m is None
            else {
                "cause_sync": m.cause_sync,
                "tolerated_misses": m.tolerated_misses,
                "late_tpdos": m.late_tpdos,
            }
        )
        return Diagnostics(
            driver=self.name,
            detected=self.detected,
            transitions=tuple(self.transitions),
            missed_cycles=self.missed_cycles if self.realtime else None,
            bus=bus,
            injected=None if self.injector is None else self.injector.record(),
            bus_log=None if self.bus_log is None else self.bus_log.path,
            pacing=self._pacing(),
            survey=None if self.survey is None else self.survey.as_dict(),
            notes=(() if self.bus_plan is None else self.bus_plan.notes)
            + self.drive_notes
            + self.twin_notes,
        )

    def _pacing(self) -> dict | None:
        """How a real-time run timed its SYNCs, and on which CPU it ran (None: unpaced)."""
        if not self.realtime:
            return None
        out = {
            "sync_timer": self._timer_name(),
            "cpu": None if self._cpu_pin is None else self._cpu_pin.cpu,
        }
        if self.bus_sync is not None:
            out |= {
                "late_rpdo_cycles": len(self.bus_sync.late),
                "skipped_syncs": self.bus_sync.skipped,
            }
        return out

    def _write(self, setpoints: np.ndarray) -> None:
        if self._stopping or not all(s is DriveState.OPERATION_ENABLED for s in self._states):
            why = ""
            if self._stopping:
                cause = self.detected["reason"] if self.detected is not None else "by the caller"
                why = f", quick stop commanded ({cause})"
            raise DriverError(
                f"setpoints refused: drives are {sorted({s.value for s in self._states})}{why}"
                ", not operation_enabled"
            )
        self._prev_setpoints = self._last
        self._targets = np.rint(setpoints * self.counts_per_unit).astype(np.int64)
        self._cw = [c.CW_ENABLE_OPERATION] * self.n_axes
        self._send_rpdos()

    # --- state machine ----------------------------------------------------------------------------
    def _step_all(
        self,
        cw: int,
        expected: DriveState,
        nodes: Sequence[int],
        max_cycles: int = 5,
        strict: bool = True,
    ) -> None:
        """Send `cw` to the drives `nodes` (indices) until each statusword reports `expected`,
        one SYNC per try; not `strict` (stopping after a fault): send it anyway, whatever the
        drives or the bus answer."""
        for k in nodes:
            self._cw[k] = cw
        for _ in range(max_cycles):
            self._send_rpdos()
            fb = self.sync()
            if not strict:
                if all(self._states[k] is expected for k in nodes):
                    return
                continue
            if fb.faults:
                raise DriverError(f"controlword 0x{cw:04X}: drive fault: {'; '.join(fb.faults)}")
            if all(self._states[k] is expected for k in nodes):
                return
        if not strict:
            return
        wrong = [
            f"node {self._nodes[k].id} (axis {self.axes[k].name}) is {self._states[k].value}"
            for k in nodes
            if self._states[k] is not expected
        ]
        raise DriverError(
            f"controlword 0x{cw:04X} did not reach {expected.value}: {'; '.join(wrong)}"
        )

    def enable(self) -> Feedback:
        if self._net is None:
            raise DriverError("enable: configure() first (the bus is not up)")
        if any(s in c.FAULTED for s in self._states):
            raise DriverError(f"cannot enable: drives in fault: {'; '.join(self._fb.faults)}")
        every = range(self.n_axes)
        if any(s is not DriveState.SWITCH_ON_DISABLED for s in self._states):
            self._step_all(c.CW_DISABLE_VOLTAGE, DriveState.SWITCH_ON_DISABLED, every)
        self._targets = np.array(
            [n.tpdo_values[c.POSITION_ACTUAL] for n in self._nodes], dtype=np.int64
        )
        self._step_all(c.CW_SHUTDOWN, DriveState.READY_TO_SWITCH_ON, every)
        self._step_all(c.CW_SWITCH_ON, DriveState.SWITCHED_ON, every)
        self._targets = np.array(
            [n.tpdo_values[c.POSITION_ACTUAL] for n in self._nodes], dtype=np.int64
        )
        self._step_all(c.CW_ENABLE_OPERATION, DriveState.OPERATION_ENABLED, every)
        if self.mode.follow_bits:
            self._wait_ip_active()
        self._stopping = False
        self._running = True
        self._remember_actual(self._targets / self.counts_per_unit)
        self._prev_setpoints = self._last
        return self._fb

    def _wait_ip_active(self, syncs: int = 2) -> None:
        """IP mode: the drives say with statusword bit 12 that they take the interpolation data
        (the enable-ip bit went out with enable operation); judged at enable and after each of
        the next `syncs` SYNCs, holding, else named."""
        for k in range(syncs + 1):
            idle = [
                n.id for n in self._nodes if not n.tpdo_values[c.STATUSWORD] & c.SW_FOLLOWS_COMMAND
            ]
            if not idle:
                return
            if k < syncs:
                self._send_rpdos()
                self.sync()
        raise DriverError(
            f"nodes {idle}: statusword bit 12 (ip mode active) still clear {syncs} SYNCs after "
            "enable operation with the enable-ip bit 4: the drives would not follow the "
            "interpolation data"
        )

    def quick_stop(self) -> None:
        """Quick stop (0x02) to every drive in one burst of RPDOs; they act on it at the next
        SYNC."""
        self._quick_stop_others()
        self._remember_actual(self._fb.position)

    def fault_reset(self) -> None:
        """CiA 402 fault reset (rising edge of controlword bit 7): FAULT -> SWITCH_ON_DISABLED."""
        faulted = [k for k, s in enumerate(self._states) if s in c.FAULTED]
        for k in faulted:
            self._cw[k] = c.CW_DISABLE_VOLTAGE
        self._send_rpdos()
        self.sync()
        # a fault reaction (0x605E) still ramping ends in FAULT: at most a stop from max velocity at
        # 0x6085
        ramp = max(ax.max_velocity / ax.max_acceleration for ax in self.axes) / self.cycle_time
        for _ in range(math.ceil(ramp) + 2):
            if not any(self._states[k] is DriveState.FAULT_REACTION_ACTIVE for k in faulted):
                break
            self.sync()
        self._step_all(c.CW_FAULT_RESET, DriveState.SWITCH_ON_DISABLED, faulted)
        self._cw = [c.CW_DISABLE_VOLTAGE] * self.n_axes
        self._stopping = False
        self._bus_faults = []

    def _answering(self) -> bool:
        return self._rx_frames > 0

    def _ramp_to_rest(self) -> None:
        """Decelerate from the last commanded velocity at each axis's max acceleration, then
        hold."""
        if self._last is None or getattr(self, "_prev_setpoints", None) is None:
            return
        q = self._last.copy()
        v = (self._last - self._prev_setpoints) / self.cycle_time
        lo, hi = np.array([ax.lower for ax in self.axes]), np.array([ax.upper for ax in self.axes])
        dv = self.decel_per_cycle
        for _ in range(int(np.max(np.abs(v) / dv)) + 2):
            if not np.any(v):
                return
            v = np.sign(v) * np.maximum(np.abs(v) - dv, 0.0)
            q = np.clip(q + v * self.cycle_time, lo, hi)
            self.write(q)
            self.sync()

    def disable(self) -> None:
        """Ramp to rest, disable operation (0x07), disable voltage (0x00); drives in fault stay
        there."""
        enabled = [k for k, s in enumerate(self._states) if s is DriveState.OPERATION_ENABLED]
        faulted = self.detected is not None or bool(self._bus_faults)
        if enabled and len(enabled) == self.n_axes and not self._stopping:
            self._ramp_to_rest()
            self._step_all(c.CW_DISABLE_OPERATION, DriveState.SWITCHED_ON, enabled)
        self._stopping = True
        healthy = [k for k, s in enumerate(self._states) if s not in c.FAULTED]
        if healthy:
            self._step_all(
                c.CW_DISABLE_VOLTAGE, DriveState.SWITCH_ON_DISABLED, healthy, strict=not faulted
            )
        self._running = False

    def close(self) -> None:
        """Disable if enabled, NMT stop every node, stop the heartbeat, release the bus; safe to
        call twice."""
        if self._closed:
            return
        try:
            if hasattr(self, "_fb") and any(
                s is DriveState.OPERATION_ENABLED for s in self._states
            ):
                self.disable()
        except DriverError:
            pass
        finally:
            self._closed = True
            if self.bus_sync is not None:
                self.bus_sync.stop()
            if self._net is not None:
                for node in self._all_nodes:
                    node.nmt.state = "STOPPED"
                self._hb_task.stop()
                self._net.disconnect()
            if self.bus_log is not None:
                self.bus_log.stop()
                if (
                    self.detected is not None
                ):  # the detection on the log's clock, for the fault report
                    self.detected["log_time"] = self.bus_log.log_time(self.detected["unix_time"])
            for thing in self._owned:
                thing.close()
            if self._cpu_pin is not None:
                self._cpu_pin.restore()

    def save_layout(self, path: str | Path) -> None:
        """The bus layout (axes, node IDs, counts per unit, cycle) as JSON, for replay and
        dry-run reports."""
        self.layout.save(path)


__all__ = ["CanDriver", "AxisBus", "BusLayout"]
