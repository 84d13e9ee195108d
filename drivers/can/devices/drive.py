"""A simulated CiA 402 servo drive in cyclic synchronous position (CSP) or interpolated position
(IP) mode: a canopen `LocalNode` from the shipped EDS or a user's.

The two modes move the axis alike: each SYNC the demand runs linearly from the last point to the
new one over the interpolation period (CSP: the target 0x607A; IP with sub-mode 0, linear
interpolation: the data record 0x60C1:1, taken only while the controlword's enable-ip bit 4 is
set, the statusword's bit 12 saying so; with bit 4 clear the axis holds). They differ on the bus.

The drive keeps its own 402 state machine, checks the target against its software position limits
(0x607D) and its max profile velocity (0x607F), monitors the following error window (0x6065), ramps
down on quick stop (0x6085) and watches the master's heartbeat (0x1016); each fault sends an EMCY
before that cycle's TPDOs and runs the fault reaction 0x605E in FAULT REACTION ACTIVE before FAULT.
TPDOs go out by their CiA 301 transmission type on the drive's own clock
(drivers/can/pdo/timing.py). Bus quantities are encoder counts; the drive converts them once, with
its own scaling (0x608F, 0x6091, 0x6092, 0x60A8), to the SI units of the plant. The plant itself is
stepped by the `DriveRack`, which calls `begin_cycle` and `end_cycle` of every drive on each SYNC.
"""

from __future__ import annotations

import struct
import time
from collections.abc import Callable
from pathlib import Path

import canopen
from canopen.sdo import SdoAbortedError

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.files.drive_file import Assumption, twin_values
from drivers.can.files.eds import SHIPPED_EDS, file_modes, load_eds
from drivers.can.pdo.codec import PdoCodec, codec_or_none, read_mapped, write_mapped
from drivers.can.pdo.timing import RPDO_TYPES, TPDO_TYPES, TpdoClock, transmit_due

EDS_PATH = SHIPPED_EDS
ABORT_VALUE_RANGE = 0x06090030  # SDO abort: value range of parameter exceeded
_PARAMS = {
    c.SI_UNIT_POSITION,
    c.ENCODER_RESOLUTION,
    c.GEAR_RATIO,
    c.FEED_CONSTANT,
    c.FOLLOWING_ERROR_WINDOW,
    c.FOLLOWING_ERROR_TIMEOUT,
    c.SOFTWARE_POSITION_LIMIT,
    c.MAX_PROFILE_VELOCITY,
    c.QUICK_STOP_DECELERATION,
    c.QUICK_STOP_OPTION,
    c.FAULT_REACTION_OPTION,
    c.PROFILE_DECELERATION,
    c.MAX_DECELERATION,
}
_DECELERATIONS = (c.PROFILE_DECELERATION, c.QUICK_STOP_DECELERATION, c.MAX_DECELERATION)
_MOVING = (DriveState.OPERATION_ENABLED, DriveState.QUICK_STOP_ACTIVE)


class DriveNode:
    """One simulated drive; every method runs in the drive network's receive thread (one thread,
    no locks)."""

    def __init__(
        self,
        node_id: int,
        *,
        period_check: Callable[[float], bool] | None = None,
        eds: str | Path | None = None,
        unit: str | None = None,
        scale: float | None = None,
    ) -> None:
        """`unit`: the axis's ("rad" or "m"), for a file without a usable 0x60A8 (the twin
        converts counts to the plant's SI units with it). `scale`: counts per unit the user gave
        (--scale), in place of the scaling 0x608F/0x6091/0x6092 of the file."""
        self._scale = scale
        if not 1 <= node_id <= 127:
            raise ValueError(f"node_id = {node_id}: must be in 1..127")
        od = load_eds(eds or EDS_PATH, node_id, simulated=True)
        self.node = canopen.LocalNode(node_id, od)
        # the modes the file's drive streams in: 0x6060 takes these (and 0, no mode)
        self.modes = {m.code for m in file_modes(od)}
        # the file's defaults, else the reference drive's values: each assumption named
        self._values, assumed = twin_values(od)
        if unit is not None and any(a.index == c.SI_UNIT_POSITION for a in assumed):
            self._values[(c.SI_UNIT_POSITION, 0)] = c.SI_UNIT_CODES[unit]
            assumed = tuple(
                Assumption(
                    a.index, a.subindex, a.name, c.SI_UNIT_CODES[unit], a.why, f"the {unit} axis's"
                )
                if a.index == c.SI_UNIT_POSITION
                else a
                for a in assumed
            )
        self.assumptions: tuple[Assumption, ...] = assumed
        self._assumed = {(a.index, a.subindex) for a in assumed}
        self.id = node_id
        self._period_check = period_check
        self.faults: list[str] = []
        self._tpdo_clock = TpdoClock()
        self._codecs: dict[
            int, PdoCodec | None
        ] = {}  # per PDO map, rebuilt when the mappings are read
        self._reset_application()
        self.node.add_read_callback(self._on_read)
        self.node.add_write_callback(self._on_write)
        for pdo_map in self.node.rpdo.map.values():
            pdo_map.add_callback(self._on_rpdo)

    # --- life cycle -------------------------------------------------------------------------------
    def _reset_application(self) -> None:
        self.state = DriveState.SWITCH_ON_DISABLED
        self._cw = self._prev_cw = self._rx_cw = 0
        self._target = self._rx_target = 0
        self._mode = 0
        self._ip_enabled = False  # IP mode: the controlword's bit 4 this cycle
        self._demand = 0.0  # counts: position demand at the end of the last cycle
        self._v = 0.0  # counts/s: demand velocity of the last cycle
        self._hold_si: float | None = None
        self._actual_si = self._velocity_si = 0.0
        self._fe = 0
        self._fe_time = 0.0
        self._error_code = 0
        self._fault_shown_at = 0
        self._sync_count = 0
        self.clock = 0.0  # s: the drive's own clock, one interpolation period per SYNC (pdo_timing)
        self._hb_master: int | None = None
        self._hb_timeout = 0.0
        self._hb_last: float | None = None
        self._hb_lost = False
        self.faults.clear()
        self._refresh()

    def attach(self, network: canopen.Network) -> None:
        """Join the network and boot: boot-up message, then PRE-OPERATIONAL (CiA 301)."""
        network.add_node(self.node)
        network.subscribe(0, self._on_nmt)
        self.boot()

    def boot(self) -> None:
        self.node.nmt.send_command(0x81)  # INITIALISING: sends the boot-up frame 0x700+id [00]
        self.node.nmt.send_command(0x80)  # PRE-OPERATIONAL: starts the heartbeat with 0x1017

    def _on_nmt(self, can_id: int, data: bytearray, timestamp: float) -> None:
        cmd, node_id = data[0], data[1]
        if node_id not in (0, self.id):
            return
        if cmd == 0x01:  # start: take the PDO configuration written in PRE-OPERATIONAL
            self.node.rpdo.read()
            self.node.tpdo.read()
            self._codecs.clear()
            self._tpdo_clock.reset()
        elif cmd in (0x02, 0x80) and self.state in _MOVING:
            self.state = (
                DriveState.SWITCH_ON_DISABLED
            )  # the bus went away under a moving axis: stop there
        elif cmd in (0x81, 0x82):
            if cmd == 0x81:
                self.node.data_store.clear()
                self._reset_application()
            else:
                for index in [i for i in self.node.data_store if 0x1000 <= i < 0x2000]:
                    del self.node.data_store[index]
            self.boot()

    # --- object dictionary ------------------------------------------------------------------------
    def _param(self, index: int, subindex: int = 0) -> int:
        """A stored parameter (written over SDO, else the file's default or the twin's
        assumption), without the live-value callbacks."""
        stored = self.node.data_store.get(index, {}).get(subindex)
        if stored is not None:
            return self.node._find_object(index, subindex).decode_raw(stored)
        if (index, subindex) in self._values:
            return self._values[(index, subindex)]
        return self.node._find_object(index, subindex).default

    def _refresh(self) -> None:
        """Re-read the drive parameters after any of them was written (cheap enough: only when
        dirty)."""
        code = self._param(c.SI_UNIT_POSITION)
        self.unit = next(u for u, v in c.SI_UNIT_CODES.items() if v == code)
        self.counts_per_unit = (
            self._scale
            if self._scale is not None
            else c.counts_per_unit(self.unit, *(self._param(i, s) for i, s in c.POSITION_SCALING))
        )
        self._window = self._param(c.FOLLOWING_ERROR_WINDOW)
        self._fe_timeout = self._param(c.FOLLOWING_ERROR_TIMEOUT) * 1e-3
        self._limits = (
            self._param(c.SOFTWARE_POSITION_LIMIT, 1),
            self._param(c.SOFTWARE_POSITION_LIMIT, 2),
        )
        self._max_v = self._param(c.MAX_PROFILE_VELOCITY)
        self._qs_decel = self._param(c.QUICK_STOP_DECELERATION)
        self._qs_stays = self._param(c.QUICK_STOP_OPTION) in (5, 6, 7, 8)
        decel_index = c.FAULT_REACTIONS[self._param(c.FAULT_REACTION_OPTION)][1]
        self._fault_decel = None if decel_index is None else float(self._param(decel_index))
        self._dirty = False

    def interpolation_period(self) -> float:
        return c.interpolation_period(
            self._param(c.INTERPOLATION_PERIOD, 1), self._param(c.INTERPOLATION_PERIOD, 2)
        )

    def statusword(self) -> int:
        ip = self._mode == c.MODE_IP
        return c.encode_statusword(
            self.state,
            following_error=not ip  # bit 13 is reserved in IP mode
            and self.state is DriveState.OPERATION_ENABLED
            and self._window != 0xFFFFFFFF
            and abs(self._fe) > self._window,
            follows=not ip or self._ip_enabled,
        )

    def _live(self, index: int, subindex: int = 0) -> int | None:
        """The value of a live object (what the TPDOs carry and SDO reads return), None for
        stored ones."""
        if self._dirty:
            self._refresh()
        if index == c.STATUSWORD:
            return self.statusword()
        if index == c.POSITION_ACTUAL:
            return round(self._actual_si * self.counts_per_unit)
        if index == c.VELOCITY_ACTUAL:
            return round(self._velocity_si * self.counts_per_unit)
        if index == c.FOLLOWING_ERROR_ACTUAL:
            return self._fe
        if index in (c.MODES_DISPLAY, c.MODES_OF_OPERATION):
            return self._mode
        if index == c.POSITION_DEMAND:
            return round(self._demand)
        if index == c.CONTROLWORD:
            return self._cw
        if index == c.TARGET_POSITION and self._mode != c.MODE_IP:
            return self._target
        if index == c.INTERPOLATION_DATA and subindex == 1 and self._mode == c.MODE_IP:
            return self._target
        if index == 0x603F:
            return self._error_code
        if index == 0x1001:
            return 0x21 if self.faults else 0
        return None

    def _on_read(self, index: int, subindex: int, od: object) -> int | None:
        live = self._live(index, subindex)
        if (
            live is None
            and (index, subindex) in self._assumed
            and self.node.data_store.get(index, {}).get(subindex) is None
        ):  # a value the file lacks (no default): the twin answers its assumption
            return self._values[(index, subindex)]
        return live

    def _on_write(
        self, index: int, subindex: int, od: canopen.objectdictionary.ODVariable, data: bytes
    ) -> None:
        value = od.decode_raw(data)
        if index == c.MODES_OF_OPERATION:
            if value != 0 and value not in self.modes:
                raise SdoAbortedError(ABORT_VALUE_RANGE)
            self._mode = value
        elif index == c.INTERPOLATION_SUBMODE and value != 0:
            raise SdoAbortedError(ABORT_VALUE_RANGE)  # the twin interpolates linearly only
        elif index == c.SI_UNIT_POSITION and value not in c.SI_UNIT_CODES.values():
            raise SdoAbortedError(ABORT_VALUE_RANGE)
        elif index == c.FAULT_REACTION_OPTION and value not in c.FAULT_REACTIONS:
            raise SdoAbortedError(
                ABORT_VALUE_RANGE
            )  # manufacturer specific, voltage limit (4), reserved
        elif index in _DECELERATIONS and value == 0:
            raise SdoAbortedError(ABORT_VALUE_RANGE)  # a ramp at 0 counts/s^2 never stops
        elif index == c.INTERPOLATION_PERIOD and self._period_check is not None:
            sub = (
                {1: value, 2: self._param(c.INTERPOLATION_PERIOD, 2)}
                if subindex == 1
                else {1: self._param(c.INTERPOLATION_PERIOD, 1), 2: value}
            )
            if not self._period_check(c.interpolation_period(sub[1], sub[2])):
                raise SdoAbortedError(ABORT_VALUE_RANGE)
        elif subindex == 2 and (0x1400 <= index < 0x1600 or 0x1800 <= index < 0x1A00):
            if value not in (RPDO_TYPES if index < 0x1600 else TPDO_TYPES):  # reserved, or RTR-only
                raise SdoAbortedError(ABORT_VALUE_RANGE)
        elif index == 0x1016 and subindex == 1:
            if self._hb_master is not None:
                self.node.network.unsubscribe(0x700 + self._hb_master, self._on_master_heartbeat)
            self._hb_master = (value >> 16) & 0x7F if value & 0xFFFF else None
            self._hb_timeout, self._hb_last, self._hb_lost = (value & 0xFFFF) * 1e-3, None, False
            if self._hb_master is not None:
                self.node.network.subscribe(0x700 + self._hb_master, self._on_master_heartbeat)
        if index in _PARAMS:
            self._dirty = True

    def _on_master_heartbeat(self, can_id: int, data: bytearray, timestamp: float) -> None:
        self._hb_last = time.monotonic()

    def _on_rpdo(self, pdo_map: canopen.pdo.PdoMap) -> None:
        """Keep the values; they take effect at the next SYNC. For a synchronous RPDO (type
        0-240) that is CiA 301's rule; an asynchronous one (254/255) is passed to the application
        at once, and the application of this CSP drive runs once per SYNC, so it too acts at the
        next SYNC."""
        if self.node.nmt.state != "OPERATIONAL":
            return
        for index, value in read_mapped(pdo_map, codec_or_none(self._codecs, pdo_map)):
            if index == c.CONTROLWORD:
                self._rx_cw = value
            elif index == (c.INTERPOLATION_DATA if self._mode == c.MODE_IP else c.TARGET_POSITION):
                self._rx_target = value  # the setpoint of the mode the drive is in
            elif index == c.MODES_OF_OPERATION and (value == 0 or value in self.modes):
                self._mode = value

    # --- the cycle --------------------------------------------------------------------------------
    @property
    def operational(self) -> bool:
        return self.node.nmt.state == "OPERATIONAL"

    def hold_at(self, position: float) -> None:
        """Where the axis is held while not moving (SI); the rack sets it to the plant's start."""
        self._hold_si = self._actual_si = position

    def _fault(
        self,
        code: int,
        text: str,
        actual_si: float,
        data: bytes = b"",
        *,
        shown_at: int | None = None,
    ) -> None:
        """Enter FAULT REACTION ACTIVE (CiA 402 transition 13) and send the EMCY. The reaction
        (0x605E) runs from the next cycle on, or from this one for a fault found at its start;
        FAULT follows once the axis is at rest, never before the TPDO of SYNC `shown_at` (default
        this one) has reported the reaction."""
        if self.state not in _MOVING or self._fault_decel is None:
            self._demand, self._v = (
                actual_si * self.counts_per_unit,
                0.0,
            )  # at rest, or power off: it stays
            self._hold_si = actual_si
        self.state = DriveState.FAULT_REACTION_ACTIVE
        self._fault_shown_at = self._sync_count if shown_at is None else shown_at
        self._error_code = code
        self.faults.append(f"node {self.id}: {text}")
        self.node.emcy.send(code, 0x21, data)

    def inject_fault(self, code: int = 0x2310) -> None:
        """Fault injection: fault as on an internal drive error (default EMCY 0x2310,
        over-current), wherever the drive is; the EMCY goes out at once, the statusword says
        FAULT REACTION ACTIVE from the next TPDO on, then FAULT when the reaction is over."""
        self._fault(
            code,
            f"injected fault, EMCY 0x{code:04X}",
            self._actual_si,
            shown_at=self._sync_count + 1,
        )

    def _ramp(self, decel: float, cycle_time: float) -> tuple[float, float]:
        """One cycle of a stop ramp at `decel` counts/s^2 from the demand velocity: (start, end)
        in counts."""
        v_new = max(abs(self._v) - decel * cycle_time, 0.0) * (1.0 if self._v >= 0 else -1.0)
        start = self._demand
        self._demand += 0.5 * (self._v + v_new) * cycle_time
        self._v = v_new
        return start, self._demand

    def _react(self, cycle_time: float) -> tuple[float, float, float]:
        """One cycle of FAULT REACTION ACTIVE: the 0x605E ramp (or none); FAULT at rest (CiA 402
        transition 14)."""
        cpu = self.counts_per_unit
        start, end = (
            self._ramp(self._fault_decel, cycle_time)
            if self._fault_decel is not None
            else (self._demand, self._demand)
        )
        if self._v == 0.0 and self._sync_count > self._fault_shown_at:
            self.state = DriveState.FAULT
        self._hold_si = end / cpu
        return start / cpu, end / cpu, self._v / cpu

    def begin_cycle(self, actual_si: float, cycle_time: float) -> tuple[float, float, float]:
        """Apply what the RPDOs brought since the last SYNC; the cycle's (start, end, velocity)
        in SI."""
        if self._dirty:
            self._refresh()
        self.clock += cycle_time
        cpu = self.counts_per_unit
        if not self.operational:
            if (
                self.state is DriveState.FAULT_REACTION_ACTIVE
            ):  # no bus to report it on: the reaction ends
                self.state = DriveState.FAULT
            hold = actual_si if self._hold_si is None else self._hold_si
            return hold, hold, 0.0
        self._sync_count += 1
        self._cw, self._target = self._rx_cw, self._rx_target
        prev = self.state
        if (
            prev is DriveState.FAULT_REACTION_ACTIVE
        ):  # automatic transitions only: the controlword waits
            self._prev_cw = self._cw
            return self._react(cycle_time)
        new = c.next_state(prev, self._cw, self._prev_cw, quick_stop_stays=self._qs_stays)
        if new is DriveState.OPERATION_ENABLED and prev is not new and self._mode not in self.modes:
            new = prev  # enabling needs a position mode the drive streams in (0x6060 = 8 or 7)
        # IP mode follows the data record only while bit 4 is set; else the demand holds
        self._ip_enabled = self._mode == c.MODE_IP and bool(self._cw & c.CW_ENABLE_IP)
        if prev is DriveState.FAULT and new is not DriveState.FAULT:
            self.faults.clear()
            self._error_code = 0
            self.node.emcy.reset()
        self._prev_cw = self._cw
        self.state = new
        if new is DriveState.OPERATION_ENABLED:
            if (
                prev is not DriveState.OPERATION_ENABLED
                and prev is not DriveState.QUICK_STOP_ACTIVE
            ):
                self._demand, self._v = (
                    actual_si * cpu,
                    0.0,
                )  # enter where the axis is: nothing jumps
            if self._mode == c.MODE_IP and not self._ip_enabled:
                self._target = round(self._demand)  # interpolation off: the axis holds
            target, (lo, hi) = self._target, self._limits
            if not lo <= target <= hi:
                self._fault(
                    c.EMCY_POSITION_LIMIT,
                    f"target {target} counts outside [{lo}, {hi}] counts",
                    actual_si,
                    struct.pack("<i", target),
                )
                return self._react(cycle_time)
            if abs(target - self._demand) > 1.02 * self._max_v * cycle_time + 2:
                self._fault(
                    c.EMCY_VELOCITY_LIMIT,
                    f"target step {target - self._demand:+.0f} counts in one cycle "
                    f"> {self._max_v} counts/s",
                    actual_si,
                    struct.pack("<i", target),
                )
                return self._react(cycle_time)
            else:
                start = self._demand
                self._v = (target - start) / cycle_time
                self._demand = float(target)
                return start / cpu, target / cpu, self._v / cpu
        elif new is DriveState.QUICK_STOP_ACTIVE:
            start, end = self._ramp(self._qs_decel, cycle_time)
            if self._v == 0.0 and not self._qs_stays:
                self.state = (
                    DriveState.SWITCH_ON_DISABLED
                )  # quick stop option 1..4: ramp, then disabled
                self._hold_si = end / cpu
            return start / cpu, end / cpu, self._v / cpu
        if prev in _MOVING and new not in _MOVING:  # just stopped: hold where it stands
            self._hold_si = (
                self._demand / cpu if prev is DriveState.QUICK_STOP_ACTIVE else actual_si
            )
        if self._hold_si is None:
            self._hold_si = actual_si
        return self._hold_si, self._hold_si, 0.0

    def end_cycle(self, actual_si: float, velocity_si: float, cycle_time: float) -> None:
        """Sample the plant, monitor, and send this cycle's EMCY (if any) and TPDOs."""
        cpu = self.counts_per_unit
        actual = actual_si * cpu
        self._actual_si, self._velocity_si = actual_si, velocity_si
        if not self.operational:
            return
        if self.state in _MOVING:
            fe = self._demand - actual
            self._fe = round(fe)
            exceeded = self._window != 0xFFFFFFFF and abs(fe) > self._window
            self._fe_time = self._fe_time + cycle_time if exceeded else 0.0
            if (
                self.state is DriveState.OPERATION_ENABLED
                and exceeded
                and self._fe_time > self._fe_timeout
            ):
                self._fault(
                    c.EMCY_FOLLOWING_ERROR,
                    f"following error {fe:.0f} counts > window {self._window} counts",
                    actual_si,
                    struct.pack("<i", round(fe)),
                )
        else:
            self._fe = round((self._hold_si or 0.0) * cpu - actual)
        if (
            self._hb_master is not None
            and self._hb_last is not None
            and not self._hb_lost
            and time.monotonic() - self._hb_last > self._hb_timeout
        ):
            self._hb_lost = True
            if self.state in _MOVING:
                self._fault(
                    c.EMCY_HEARTBEAT, f"heartbeat of node {self._hb_master} lost", actual_si
                )
        self.transmit_tpdos()

    def _tpdo_value(self, index: int, subindex: int) -> int:
        """What a TPDO carries of an object: its live value, else (an object a fixed mapping
        adds, which the twin does not simulate) its stored value or default, else 0."""
        live = self._live(index, subindex)
        if live is not None:
            return live
        try:
            value = self._param(index, subindex)
        except KeyError:
            return 0
        return value if isinstance(value, int) else 0

    def transmit_tpdos(self) -> None:
        """This SYNC's TPDOs, by their transmission type (0, 1-240, 254/255) on the drive's
        clock."""
        maps = [m for m in self.node.tpdo.map.values() if m.enabled]
        for pdo_map in maps:
            write_mapped(pdo_map, codec_or_none(self._codecs, pdo_map), self._tpdo_value)
        transmit_due(self._tpdo_clock, maps, self.clock, self._sync_count)
