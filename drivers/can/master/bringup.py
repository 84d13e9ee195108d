"""SDO bring-up of the drives and the level sensor, with every written value read back and compared.

Runs in NMT PRE-OPERATIONAL, one node at a time. A drive is refused (DriverError naming node, axis
and object) when it is not a CiA 402 drive, has no cyclic synchronous position mode, cannot
represent the axis's limits in counts, or reads back anything other than what was written.
"""

from __future__ import annotations

import logging
import math
from typing import TYPE_CHECKING

import canopen
from canopen.objectdictionary import ODVariable
from canopen.pdo import PdoMap
from canopen.sdo import SdoAbortedError, SdoCommunicationError

from drivers.base import AxisLimits, DriverError
from drivers.can import cia402 as c
from drivers.can.files.drive_file import master_skip, reference_value, usable, variable, where
from drivers.can.files.eds import file_rpdos, file_tpdos, fixed_mapping
from drivers.can.master.sdo_retry import read_paced
from drivers.can.pdo.layout import DRIVE_TPDOS, SENSOR_TPDOS, AxisBus, PdoSpec
from drivers.can.pdo.map import COB_VALID_BIT

if TYPE_CHECKING:
    from drivers.can.files.bus_plan import DrivePlan

INT32 = (-(2**31), 2**31 - 1)
UINT32 = (0, 2**32 - 1)


def _who(node: canopen.RemoteNode, axis: AxisLimits | None) -> str:
    return f"node {node.id}" + (f" (axis {axis.name})" if axis is not None else "")


def wait_for_node(node: canopen.RemoteNode, timeout: float, who: str) -> int:
    """The device type (0x1000) once the node gives it, asked at the paced rate
    (`drivers.can.master.sdo_retry`); `NodeAborts` or `NodeSilent` (DriverErrors) after
    `timeout` s."""
    return read_paced(node, 0x1000, None, timeout, who)


def _in_range(who: str, field: str, value: float, bounds: tuple[int, int]) -> int:
    if not (math.isfinite(value) and bounds[0] <= round(value) <= bounds[1]):
        raise DriverError(
            f"{who}: {field} = {value!r} counts: must be in [{bounds[0]}, {bounds[1]}]"
        )
    return round(value)


def axis_parameters(who: str, axis: AxisLimits, cpu: float) -> dict[tuple[int, int | None], int]:
    """The axis's limits in drive counts (0x607D, 0x6065, 0x607F, 0x6085), each checked against
    its data type: `DriverError` names the first that does not fit (a scaling too fine for the
    axis's travel, or one so coarse that a count exceeds the axis's following-error window)."""
    count = 1.0 / cpu
    if count > axis.following_error_window:
        raise DriverError(
            f"{who}: one count is {count:.4g} {axis.unit}, coarser than the axis's following-"
            f"error window {axis.following_error_window:.4g} {axis.unit}: the drive could not "
            "hold the axis within it (0x608F/0x6091/0x6092 give the scaling)"
        )
    return {
        (c.SOFTWARE_POSITION_LIMIT, 1): _in_range(
            who, "0x607D:1 min position limit", axis.lower * cpu, INT32
        ),
        (c.SOFTWARE_POSITION_LIMIT, 2): _in_range(
            who, "0x607D:2 max position limit", axis.upper * cpu, INT32
        ),
        (c.FOLLOWING_ERROR_WINDOW, None): max(
            1,
            _in_range(
                who, "0x6065 following error window", axis.following_error_window * cpu, UINT32
            ),
        ),
        (c.FOLLOWING_ERROR_TIMEOUT, None): 0,
        (c.MAX_PROFILE_VELOCITY, None): _in_range(
            who, "0x607F max profile velocity", axis.max_velocity * cpu, UINT32
        ),
        (c.QUICK_STOP_DECELERATION, None): _in_range(
            who, "0x6085 quick stop deceleration", axis.max_acceleration * cpu, UINT32
        ),
    }


class _OutsideFileLimits(logging.Filter):
    """canopen warns on stderr when a value is beyond a file's LowLimit/HighLimit; the master
    notes it instead (`_limit_notes`), once, where the run's notes go."""

    def filter(self, record: logging.LogRecord) -> bool:
        return not str(record.msg).startswith("Value %d is ")


_od_log = logging.getLogger("canopen.objectdictionary")
_od_log.addFilter(_OutsideFileLimits())


def _limit_notes(
    od: canopen.ObjectDictionary, values: dict[tuple[int, int | None], int]
) -> list[str]:
    """The values the master writes beyond the range the drive's file declares for them (a
    drive that enforces the range aborts the write; bring-up then names it)."""
    notes = []
    for (index, sub), value in values.items():
        var = variable(od, index, sub or 0)
        lo, hi = (None, None) if var is None else (var.min, var.max)
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            notes.append(
                f"{where(index, sub or 0)} = {value} is outside the file's range [{lo}, {hi}]: "
                "written anyway"
                + (
                    " (CiA 301 puts the master's node ID in bits 16-23)"
                    if (index, sub) == (0x1016, 1)
                    else ""
                )
            )
    return notes


def _sdo_var(node: canopen.RemoteNode, index: int, sub: int | None):
    """The SDO variable at index:sub; a plain variable is index alone (sub None or 0)."""
    if sub is None or isinstance(node.object_dictionary[index], ODVariable):
        return node.sdo[index]
    return node.sdo[index][sub]


def _write_verified(
    node: canopen.RemoteNode, who: str, values: dict[tuple[int, int | None], int]
) -> None:
    for (index, sub), value in values.items():
        var = _sdo_var(node, index, sub)
        try:
            var.raw = value
        except SdoAbortedError as exc:
            raise DriverError(
                f"{who}: writing 0x{index:04X}:{sub or 0} = {value} refused: {exc}"
            ) from exc
    for (index, sub), value in values.items():
        got = _sdo_var(node, index, sub).raw
        if got != value:
            raise DriverError(f"{who}: 0x{index:04X}:{sub or 0} reads back {got}, written {value}")


def _pdo_snapshot(pdo_map: PdoMap) -> tuple:
    return (
        pdo_map.cob_id,
        pdo_map.enabled,
        pdo_map.trans_type,
        tuple((v.index, v.subindex, v.length) for v in pdo_map.map),
    )


def configure_pdos(
    node: canopen.RemoteNode,
    who: str,
    rx: tuple[PdoSpec, ...],
    tx: tuple[PdoSpec, ...],
    com: dict[tuple[str, int], tuple[int, int]] | None = None,
) -> None:
    """Map the layout's PDOs, disable every other PDO, read it all back. `com`: (direction,
    number) -> (COB-ID, transmission type) of each mapped PDO (a bus.yml's); without it the
    pre-defined COB-ID and type 1 (on every SYNC). A PDO whose mapping the drive fixes keeps it:
    only its COB-ID and transmission type are written."""
    wanted, fixed = {}, set()
    od = node.object_dictionary
    for maps, specs, direction in ((node.rpdo.map, rx, "rx"), (node.tpdo.map, tx, "tx")):
        for number, pdo_map in maps.items():
            spec = next((s for s in specs if s.number == number), None)
            cob, trans = (com or {}).get((direction, number), (pdo_map.predefined_cob_id, 1))
            if number <= 4 and fixed_mapping(od, direction, number) is not None:
                _fixed_com(pdo_map, who, spec is not None, cob, trans)
                fixed.add(id(pdo_map))
                wanted[(id(maps), number)] = _pdo_snapshot(pdo_map)
                continue
            if spec is None and cob is None:
                # beyond the pre-defined connection set (PDO 5 on): no COB-ID of the master's
                # own; it keeps the drive's, disabled
                try:
                    pdo_map.read()
                except (SdoAbortedError, SdoCommunicationError) as exc:
                    raise DriverError(f"{who}: reading {pdo_map.name} failed: {exc}") from exc
                pdo_map.enabled = False
                wanted[(id(maps), number)] = _pdo_snapshot(pdo_map)
                continue
            pdo_map.clear()
            pdo_map.cob_id = cob
            pdo_map.trans_type = trans
            pdo_map.enabled = spec is not None
            if spec is not None:
                for e in spec.entries:
                    pdo_map.add_variable(e.index, e.subindex, e.bits)
            wanted[(id(maps), number)] = _pdo_snapshot(pdo_map)
    try:
        for maps in (node.rpdo.map, node.tpdo.map):
            for pdo_map in maps.values():
                if id(pdo_map) not in fixed:
                    pdo_map.save()
        node.rpdo.read()
        node.tpdo.read()
    except (SdoAbortedError, SdoCommunicationError) as exc:
        raise DriverError(f"{who}: PDO configuration failed: {exc}") from exc
    for maps in (node.rpdo.map, node.tpdo.map):
        for number, pdo_map in maps.items():
            got = _pdo_snapshot(pdo_map)
            if got != wanted[(id(maps), number)]:
                raise DriverError(
                    f"{who}: {pdo_map.com_record.od.name} reads back {got}, "
                    f"written {wanted[(id(maps), number)]}"
                )


def _fixed_com(pdo_map: PdoMap, who: str, used: bool, cob: int, trans: int) -> None:
    """A PDO with a fixed mapping: read it as the drive has it, then write only its
    communication parameters (its COB-ID, enabled if used; its transmission type)."""
    try:
        pdo_map.read()
        pdo_map.com_record[1].raw = cob | COB_VALID_BIT
        if used:
            pdo_map.com_record[2].raw = trans
            pdo_map.com_record[1].raw = cob
        pdo_map.read()
    except (SdoAbortedError, SdoCommunicationError) as exc:
        raise DriverError(
            f"{who}: configuring {pdo_map.name} (fixed mapping) failed: {exc}"
        ) from exc


def configure_drive(
    node: canopen.RemoteNode,
    axis: AxisLimits,
    cycle_time: float,
    master_id: int,
    heartbeat_ms: int,
    consumer_ms: int,
    boot_timeout: float,
    mode: str = "auto",
    scale: float | None = None,
    bus: tuple[tuple[PdoSpec, ...], tuple[PdoSpec, ...], DrivePlan] | None = None,
) -> tuple[AxisBus, tuple[str, ...], c.PositionMode]:
    """CiA 402 configuration of one drive in a position mode (`mode`: "csp", "ip", or "auto":
    the first of those its 0x6502 offers); returns the axis with the drive's counts per SI unit,
    the notes of what it skipped, and the mode. `scale`: the user's counts per unit (--scale, a
    bus.yml's scale_pos_to_dev), in place of the drive's 0x608F/0x6091/0x6092. `bus`: (RPDOs,
    TPDOs, `DrivePlan`) of a bus.yml: its mappings, COB-IDs and transmission types, then its SDO
    list, in place of the bench's PDOs."""
    who = _who(node, axis)
    device_type = wait_for_node(node, boot_timeout, who)
    if device_type & 0xFFFF != 402:
        raise DriverError(
            f"{who}: device type 0x{device_type:08X} is not a CiA 402 drive (low word must be 402)"
        )
    try:
        chosen = c.choose_mode(node.sdo[c.SUPPORTED_DRIVE_MODES].raw, mode)
    except ValueError as exc:
        raise DriverError(f"{who}: {exc}") from None
    od, notes = node.object_dictionary, []
    _write_verified(
        node, who, _present(od, {(c.SI_UNIT_POSITION, None): c.SI_UNIT_CODES[axis.unit]}, notes)
    )
    if scale is None:
        cpu = c.counts_per_unit(axis.unit, *_scaling(node, notes))
    else:
        drive_says = _drive_scale(node, axis.unit)
        cpu = scale
        notes.append(
            f"counts per {axis.unit} {scale:.9g} from "
            + ("the bus file" if bus is not None else "--scale")
            + (
                ""
                if drive_says is None
                else f" (the drive's 0x608F/0x6091/0x6092 give {drive_says:.9g})"
            )
        )
    value, index = c.interpolation_period_code(cycle_time)
    params = {
        (c.MODES_OF_OPERATION, None): chosen.code,
        **({(c.INTERPOLATION_SUBMODE, None): 0} if chosen.code == c.MODE_IP else {}),
        (c.INTERPOLATION_PERIOD, 1): value,
        (c.INTERPOLATION_PERIOD, 2): index,
        **axis_parameters(who, axis, cpu),
        (c.QUICK_STOP_OPTION, None): 6,  # quick stop ramp, then stay in QUICK STOP ACTIVE
        (0x1006, None): round(cycle_time * 1e6),  # communication cycle period, us
        (0x1017, None): heartbeat_ms,
        (0x1016, 1): (master_id << 16) | consumer_ms,
    }
    present = _present(od, params, notes)
    notes += _limit_notes(od, present)
    if bus is not None:
        _check_sdo_list(
            who, bus[2], {(c.SI_UNIT_POSITION, None): c.SI_UNIT_CODES[axis.unit]} | present
        )
    _write_verified(node, who, present)
    shown = node.sdo[c.MODES_DISPLAY].raw
    if shown != chosen.code:
        raise DriverError(
            f"{who}: 0x6061 modes of operation display = {shown}, expected {chosen.code} "
            f"({chosen.label})"
        )
    rpdos, tpdos = (file_rpdos(od, chosen.name), file_tpdos(od)) if bus is None else bus[:2]
    mapped = {e.index for spec in tpdos for e in spec.entries}
    for e in (e for spec in DRIVE_TPDOS for e in spec.entries if e.index not in mapped):
        why = "not mapped" if bus is not None else "cannot be mapped"  # the file's, or the drive's
        notes.append(f"{where(e.index, e.subindex)} ({e.name}) {why}: {TPDO_LEFT_OUT[e.index]}")
    configure_pdos(node, who, rpdos, tpdos, None if bus is None else bus[2].com)
    if bus is not None and bus[2].sdo:
        _write_verified(node, who, {(w.index, w.subindex): w.value for w in bus[2].sdo})
    return AxisBus(node.id, axis, cpu), tuple(f"{who}: {n}" for n in notes), chosen


#: what each object the master writes itself stands for: an SDO list must not contradict it
_BENCH_WRITES = {
    c.MODES_OF_OPERATION: "the position mode",
    c.INTERPOLATION_SUBMODE: "linear interpolation",
    c.INTERPOLATION_PERIOD: "the control cycle",
    0x1006: "the control cycle",
    0x1017: "the heartbeat the master watches",
    0x1016: "the master's heartbeat the drive watches",
    c.SOFTWARE_POSITION_LIMIT: "the axis's limits",
    c.FOLLOWING_ERROR_WINDOW: "the axis's following-error window",
    c.FOLLOWING_ERROR_TIMEOUT: "the following-error check on every cycle",
    c.MAX_PROFILE_VELOCITY: "the axis's velocity limit",
    c.QUICK_STOP_DECELERATION: "the axis's acceleration limit",
    c.QUICK_STOP_OPTION: "the quick-stop reaction the master relies on",
    c.SI_UNIT_POSITION: "the axis's unit",
}


def _check_sdo_list(who: str, drive: DrivePlan, bench: dict[tuple[int, int | None], int]) -> None:
    """A bus.yml SDO write that would undo a value the bench derived from the scenario: named
    before the drive's limits, cycle and PDOs are written."""
    for w in drive.sdo:
        mine = bench.get((w.index, w.subindex or None))  # the bench's keys: (index, None) or sub
        if mine is not None and mine != w.value:
            raise DriverError(
                f"{who}: {drive.source}: device {drive.name}.sdo: {where(w.index, w.subindex)} = "
                f"{w.value} contradicts {_BENCH_WRITES.get(w.index, 'the bench')}: the bench "
                f"writes {mine}"
            )


#: what the master does without each TPDO entry a drive cannot map
TPDO_LEFT_OUT = {
    c.MODES_DISPLAY: "the mode is read once over SDO at bring-up",
    c.VELOCITY_ACTUAL: "the velocity is the difference of 0x6064 over a cycle",
    c.FOLLOWING_ERROR_ACTUAL: "the following error is demand minus 0x6064",
}


def _present(
    od: canopen.ObjectDictionary, values: dict[tuple[int, int | None], int], notes: list[str]
) -> dict[tuple[int, int | None], int]:
    """The values whose objects the drive has writable; each skip noted with its consequence."""
    kept = {}
    for (index, sub), value in values.items():
        skip = master_skip(od, index, sub or 0)
        if skip is None:
            kept[(index, sub)] = value
        elif skip not in notes:
            notes.append(skip)
    return kept


def _scaling(node: canopen.RemoteNode, notes: list[str]) -> list[int]:
    """0x608F/0x6091/0x6092 as the drive says them over SDO; the reference drive's value for
    each the drive does not have (noted)."""
    out = []
    for index, sub in c.POSITION_SCALING:
        why = usable(node.object_dictionary, index, sub, "r")
        if why is None:
            out.append(node.sdo[index][sub].raw)
        else:
            ref = reference_value(index, sub)
            out.append(ref)
            notes.append(
                f"{where(index, sub)} {why}: the position scaling uses the reference drive's {ref}"
            )
    return out


def _drive_scale(node: canopen.RemoteNode, unit: str) -> float | None:
    """The counts per unit the drive's own scaling objects give, where it has them all."""
    lacking: list[str] = []
    values = _scaling(node, lacking)
    if lacking:
        return None
    try:
        return c.counts_per_unit(unit, *values)
    except ValueError:
        return None


def configure_sensor(node: canopen.RemoteNode, heartbeat_ms: int, boot_timeout: float) -> None:
    who = f"node {node.id} (level sensor)"
    device_type = wait_for_node(node, boot_timeout, who)
    if device_type & 0xFFFF != 404:
        raise DriverError(
            f"{who}: device type 0x{device_type:08X} is not a CiA 404 measuring device"
        )
    _write_verified(node, who, {(0x1017, None): heartbeat_ms})
    configure_pdos(node, who, (), SENSOR_TPDOS)
