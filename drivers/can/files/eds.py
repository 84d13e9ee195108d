"""A drive's EDS (CiA 306), imported with canopen and checked for everything the bench uses of it.

Both ends build their object dictionary here: the master's `BaseNode402`s (`CanDriver(eds=...)`) and
the simulated drives' `LocalNode`s (`DriveRack(eds=...)`), from the shipped `cia402_csp_drive.eds`
or a vendor's file (`bench drives --eds`, `bench run --driver can --eds`). What a streamable CiA 402
drive cannot do without must exist with a usable data type and access (`Need.required`: device
type, heartbeat, the mode objects, every object the PDO layout maps, the PDO communication and
mapping parameters); anything else the file gets wrong (not an INI file, a bad number, a sub-index
without its object), whatever canopen or configparser raise on it, is an `EdsError` naming the
file, the object and the fault, every fault of the file in one. The other objects the bench uses
(cycle period, limits, windows, ramps, scaling) are optional: the master skips what a drive lacks
and the simulated twin assumes the reference drive's value, each named
(`drivers.can.files.drive_file`).

For a simulated drive (`simulated=True`) the defaults of the device type, the heartbeat and the
supported modes must be present (they say what the twin is); the PDO defaults too (its mapping
until the master writes one).
"""

from __future__ import annotations

import functools
import io
import logging
import pickle
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import canopen
from canopen.objectdictionary import ODArray, ODRecord, ODVariable, datatypes
from canopen.objectdictionary.eds import import_eds

from drivers.base import DriverError
from drivers.can import cia402 as c
from drivers.can.files.input_file import parse_quietly, read_text
from drivers.can.files.od_access import assumed_modes, variable
from drivers.can.files.od_access import where as _where
from drivers.can.pdo.layout import (
    DRIVE_TPDOS,
    SETPOINTS,
    TPDO_REQUIRED,
    Entry,
    PdoSpec,
    drive_rpdos,
    drive_tpdos,
    entry_of,
)

SHIPPED_EDS = Path(__file__).with_name("cia402_csp_drive.eds")

U8, U16, U32 = datatypes.UNSIGNED8, datatypes.UNSIGNED16, datatypes.UNSIGNED32
I8, I16, I32 = datatypes.INTEGER8, datatypes.INTEGER16, datatypes.INTEGER32
_TYPE_NAMES = {
    U8: "UNSIGNED8",
    U16: "UNSIGNED16",
    U32: "UNSIGNED32",
    I8: "INTEGER8",
    I16: "INTEGER16",
    I32: "INTEGER32",
}
BITS_TYPE = {
    (8, False): U8,
    (16, False): U16,
    (32, False): U32,
    (8, True): I8,
    (16, True): I16,
    (32, True): I32,
}
TYPE_BITS = {t: k for k, t in BITS_TYPE.items()}  # data type -> (bits, signed)


class EdsError(DriverError):
    """An EDS the bench cannot use: the message names the file, the object (index:subindex) and
    what is wrong; a file with several faults lists every one, grouped by kind."""


class _Problems:
    """Every fault of one file, collected so that a user learns all of them from one attempt."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.found: list[str] = []

    @contextmanager
    def each(self) -> Iterator[None]:
        """One check: its `EdsError` collected, the other checks go on."""
        try:
            yield
        except EdsError as exc:
            text = str(exc).removeprefix(f"{self.path}: ")
            if text not in self.found:
                self.found.append(text)

    def raise_any(self) -> None:
        """One `EdsError`, one line (as every error the CLI prints): the single fault as it reads
        alone, or the count and every fault grouped by kind (missing objects, data types,
        access, PDO mapping, defaults), the groups apart by ' | '."""
        if not self.found:
            return
        if len(self.found) == 1:
            raise EdsError(f"{self.path}: {self.found[0]}")
        kinds: dict[str, list[str]] = {}
        for text in self.found:
            kinds.setdefault(_kind(text), []).append(text)
        parts = [f"{kind}: " + "; ".join(texts) for kind, texts in kinds.items()]
        raise EdsError(f"{self.path}: {len(self.found)} faults | " + " | ".join(parts))


def _kind(text: str) -> str:
    """The kind of a fault, from the words every check writes."""
    for words, kind in (
        ("no position mode", "position mode"),
        ("is missing", "missing"),
        ("data type", "data type"),
        ("is not readable", "access"),
        ("is not writable", "access"),
        ("PDOMapping=0", "PDO mapping"),
        ("DefaultValue", "default"),
    ):
        if words in text:
            return kind
    return "other"


@dataclass(frozen=True)
class Need:
    index: int
    subindex: int
    data_type: int
    access: str  # "r", "w" or "rw": what the bench does with it
    what: str
    pdo: bool = False  # mapped into a PDO by the layout
    required: bool = False  # a streamable drive cannot do without it (else: skipped, assumed)


def _needs() -> tuple[Need, ...]:
    needs = [
        Need(0x1000, 0, U32, "r", "device type", required=True),
        Need(0x1006, 0, U32, "rw", "communication cycle period"),
        Need(0x1016, 1, U32, "rw", "consumer heartbeat time"),
        Need(0x1017, 0, U16, "rw", "producer heartbeat time", required=True),
        Need(c.QUICK_STOP_OPTION, 0, I16, "rw", "quick stop option code"),
        Need(c.MODES_OF_OPERATION, 0, I8, "rw", "modes of operation", required=True),
        # read over SDO at bring-up to confirm the mode, mapped into a TPDO where it can be
        Need(c.MODES_DISPLAY, 0, I8, "r", "modes of operation display", required=True),
        Need(c.FOLLOWING_ERROR_WINDOW, 0, U32, "rw", "following error window"),
        Need(c.FOLLOWING_ERROR_TIMEOUT, 0, U16, "rw", "following error time out"),
        Need(c.SOFTWARE_POSITION_LIMIT, 1, I32, "rw", "min position limit"),
        Need(c.SOFTWARE_POSITION_LIMIT, 2, I32, "rw", "max position limit"),
        Need(c.MAX_PROFILE_VELOCITY, 0, U32, "rw", "max profile velocity"),
        Need(c.QUICK_STOP_DECELERATION, 0, U32, "rw", "quick stop deceleration"),
        Need(c.ENCODER_RESOLUTION, 1, U32, "r", "encoder increments"),
        Need(c.ENCODER_RESOLUTION, 2, U32, "r", "motor revolutions"),
        Need(c.GEAR_RATIO, 1, U32, "r", "gear ratio motor revolutions"),
        Need(c.GEAR_RATIO, 2, U32, "r", "gear ratio shaft revolutions"),
        Need(c.FEED_CONSTANT, 1, U32, "r", "feed"),
        Need(c.FEED_CONSTANT, 2, U32, "r", "feed shaft revolutions"),
        Need(c.SI_UNIT_POSITION, 0, U32, "rw", "SI unit position"),
        Need(c.INTERPOLATION_SUBMODE, 0, I16, "rw", "interpolation sub mode select"),
        Need(c.INTERPOLATION_PERIOD, 1, U8, "rw", "interpolation time period value"),
        Need(c.INTERPOLATION_PERIOD, 2, I8, "rw", "interpolation time index"),
        Need(c.SUPPORTED_DRIVE_MODES, 0, U32, "r", "supported drive modes", required=True),
    ]
    for specs, access in ((drive_rpdos("csp") + drive_rpdos("ip"), "w"), (DRIVE_TPDOS, "r")):
        for spec in specs:
            needs += [
                Need(
                    e.index,
                    e.subindex,
                    BITS_TYPE[(e.bits, e.signed)],
                    access,
                    e.name,
                    pdo=True,
                    # a TPDO entry beyond status and position is mapped where the drive can;
                    # a setpoint is needed in one position mode (`_check_modes`)
                    required=e.index in (c.CONTROLWORD, *TPDO_REQUIRED),
                )
                for e in spec.entries
            ]
    return tuple(dict.fromkeys(needs))


NEEDS = _needs()
_eds_log = logging.getLogger("canopen")


def import_od(path: Path, node_id: int | None) -> canopen.ObjectDictionary:
    """canopen's EDS import with every failure of the file named: the root where malformed input
    is caught (canopen logs what it skips; the check below names what matters, in one line).
    Unchecked: for reading a foreign EDS's PDO defaults (drivers.can.pdo.map)."""
    return _parse(path, read_text(path, "EDS", EdsError), node_id)


def _parse(path: Path, text: str, node_id: int | None) -> canopen.ObjectDictionary:
    return parse_quietly(
        path, "EDS", EdsError, _eds_log, lambda: import_eds(io.StringIO(text), node_id)
    )


def od_variable(
    od: canopen.ObjectDictionary, path: Path, index: int, subindex: int, what: str
) -> ODVariable:
    if index not in od:
        raise EdsError(f"{path}: object {_where(index, subindex)} ({what}) is missing")
    obj = od[index]
    if isinstance(obj, (ODRecord, ODArray)):
        if isinstance(obj, ODArray) and subindex not in obj.subindices:
            # canopen describes a missing array entry by sub-index 1; sub-index 0 says how many
            # there are
            count = obj.subindices[0].default if 0 in obj.subindices else None
            if 1 not in obj.subindices or not isinstance(count, int) or not 0 < subindex <= count:
                raise EdsError(
                    f"{path}: object {_where(index, subindex)} ({what}) is missing (array "
                    f"0x{index:04X} has sub-indices {sorted(obj.subindices)}, {count} entries)"
                )
        elif subindex not in obj.subindices:
            raise EdsError(
                f"{path}: object {_where(index, subindex)} ({what}) is missing (0x{index:04X} has "
                f"sub-indices {sorted(obj.subindices)})"
            )
        try:
            var = obj[subindex]
        except (KeyError, ValueError):
            raise EdsError(
                f"{path}: object {_where(index, subindex)} ({what}) is missing"
            ) from None
    elif subindex != 0:
        raise EdsError(
            f"{path}: object 0x{index:04X} is a variable, the bench needs sub-index {subindex} "
            f"({what})"
        )
    else:
        var = obj
    if not isinstance(var, ODVariable):
        raise EdsError(f"{path}: object {_where(index, subindex)} ({what}) is not a variable")
    return var


def _check_var(
    var: ODVariable,
    path: Path,
    index: int,
    subindex: int,
    what: str,
    types: set[int],
    access: str,
    pdo: bool = False,
) -> None:
    where = f"{path}: object {_where(index, subindex)} ({what})"
    if var.data_type not in types:
        want = " or ".join(_TYPE_NAMES.get(t, hex(t)) for t in sorted(types))
        got = _TYPE_NAMES.get(
            var.data_type, f"0x{var.data_type:04X}" if isinstance(var.data_type, int) else "?"
        )
        raise EdsError(f"{where}: data type {got}, the bench needs {want}")
    if "r" in access and not var.readable:
        raise EdsError(f"{where}: access {var.access_type!r} is not readable")
    if "w" in access and not var.writable:
        raise EdsError(f"{where}: access {var.access_type!r} is not writable")
    if pdo and not var.pdo_mappable:
        raise EdsError(f"{where}: PDOMapping=0, the bench maps it into a PDO")


def checked_default(var: ODVariable, path: Path, index: int, subindex: int, what: str) -> int:
    where = f"{path}: object {_where(index, subindex)} ({what})"
    if not isinstance(var.default, int) or isinstance(var.default, bool):
        raise EdsError(f"{where}: no usable DefaultValue (a simulated drive starts from it)")
    try:
        var.encode_raw(var.default)
    except Exception:  # noqa: BLE001 - struct.error, OverflowError, ValueError: out of the type's range
        raise EdsError(f"{where}: DefaultValue {var.default} does not fit its data type") from None
    return var.default


_SIGNED = {datatypes.INTEGER8, datatypes.INTEGER16, datatypes.INTEGER32}


def _mapping_record(od: canopen.ObjectDictionary, direction: str, number: int):
    record = od.get((0x1600 if direction == "rx" else 0x1A00) + number - 1)
    ok = isinstance(record, (ODRecord, ODArray)) and 0 in record.subindices
    return record if ok else None


def default_mapping(
    od: canopen.ObjectDictionary, direction: str, number: int
) -> tuple[tuple[int, int, int], ...] | None:
    """(index, sub-index, bits) of each object the file's defaults map into that PDO, in order
    (none where its count has no default); None where the file has no such mapping record, or
    a default that is no mapping value."""
    record = _mapping_record(od, direction, number)
    if record is None:
        return None
    count = record.subindices[0].default
    out = []
    for sub in range(1, (count if isinstance(count, int) else 0) + 1):
        var = record.subindices.get(sub)
        value = var.default if var is not None else None
        if not isinstance(value, int) or value == 0:
            return None
        out.append((value >> 16, (value >> 8) & 0xFF, value & 0xFF))
    return tuple(out)


def fixed_mapping(od: canopen.ObjectDictionary, direction: str, number: int) -> PdoSpec | None:
    """A PDO whose mapping the drive does not let the master change (its mapping parameter's
    sub 0 not writable), as the file's defaults map it; None where the master maps it itself or
    the file has no such PDO. The bench then uses it as it is."""
    record = _mapping_record(od, direction, number)
    if record is None:
        return None
    count = record.subindices[0]
    if count.writable or not isinstance(count.default, int):
        return None
    mapped = default_mapping(od, direction, number)
    if mapped is None:
        return None  # not a mapping the bench can read: _check_pdo names it
    entries = []
    for index, subindex, bits in mapped:
        target = variable(od, index, subindex)
        signed = target is not None and target.data_type in _SIGNED
        entries.append(entry_of(index, subindex, bits, signed))
    return PdoSpec(direction, number, tuple(entries))


def file_rpdos(od: canopen.ObjectDictionary, mode: str = "csp") -> tuple[PdoSpec, ...]:
    """The drive RPDOs of a drive of this file in `mode`: its fixed RPDO1 as it is, else the
    bench's controlword and the mode's setpoint."""
    fixed = fixed_mapping(od, "rx", 1)
    return (fixed,) if fixed is not None else drive_rpdos(mode)


def file_tpdos(od: canopen.ObjectDictionary) -> tuple[PdoSpec, ...]:
    """The drive TPDOs a drive of this file can send: a fixed one as the file maps it, else the
    bench's, less the entries it cannot map (absent, not readable, PDOMapping=0, another data
    type)."""
    fixed = {n: fixed_mapping(od, "tx", n) for n in (1, 2)}

    def mappable(e: Entry) -> bool:
        var = od.get(e.index)
        return (
            isinstance(var, ODVariable)
            and var.readable
            and var.pdo_mappable
            and var.data_type == BITS_TYPE[(e.bits, e.signed)]
        )

    by_number = {s.number: s for s in drive_tpdos(mappable)}
    by_number |= {n: f for n, f in fixed.items() if f is not None}
    return tuple(by_number[n] for n in sorted(by_number))


def _check_pdos(
    od: canopen.ObjectDictionary, path: Path, simulated: bool, problems: _Problems
) -> None:
    """The communication (0x1400/0x1800 + n) and mapping (0x1600/0x1A00 + n) parameters canopen's
    PdoMap uses, for the PDOs the bench maps on a drive of this file."""
    used = {("rx", s.number): len(s.entries) for s in file_rpdos(od)} | {
        ("tx", s.number): len(s.entries) for s in file_tpdos(od)
    }
    with problems.each():
        _check_fixed(od, path)
    for direction, com, mapping in (("rx", 0x1400, 0x1600), ("tx", 0x1800, 0x1A00)):
        for n in range(512):
            with problems.each():
                _check_pdo(od, path, simulated, direction, com, mapping, n, used)


def _check_fixed(od: canopen.ObjectDictionary, path: Path) -> None:
    """Fixed mappings must carry what the bench streams: RPDO1 the controlword and a setpoint,
    the TPDOs the statusword and the position actual."""
    rx = fixed_mapping(od, "rx", 1)
    if rx is not None:
        keys = {(e.index, e.subindex) for e in rx.entries}
        setpoints = [m for m in c.POSITION_MODES.values() if m.setpoint in keys]
        if (c.CONTROLWORD, 0) not in keys or not setpoints:
            raise EdsError(
                f"{path}: object 0x1600 (RPDO1 mapping parameter) is fixed and maps "
                f"{_mapped(rx)}: the bench needs 0x6040 and 0x607A or 0x60C1:1 in it"
            )
    fixed_tx = [f for f in (fixed_mapping(od, "tx", n) for n in (1, 2)) if f is not None]
    if fixed_tx:
        keys = {(e.index, e.subindex) for spec in file_tpdos(od) for e in spec.entries}
        lacking = [f"0x{i:04X}" for i in TPDO_REQUIRED if (i, 0) not in keys]
        if lacking:
            raise EdsError(
                f"{path}: the fixed TPDO mapping ({'; '.join(_mapped(f) for f in fixed_tx)}) "
                f"lacks {', '.join(lacking)}, which the bench reads every cycle"
            )


def _mapped(spec: PdoSpec) -> str:
    return " ".join(_where(e.index, e.subindex) for e in spec.entries) or "nothing"


def _check_pdo(
    od: canopen.ObjectDictionary,
    path: Path,
    simulated: bool,
    direction: str,
    com: int,
    mapping: int,
    n: int,
    used: dict,
) -> None:
    """One PDO's communication and mapping parameters."""
    entries = used.get((direction, n + 1))
    name = f"{'R' if direction == 'rx' else 'T'}PDO{n + 1}"
    if com + n not in od:
        if entries is not None:
            raise EdsError(
                f"{path}: object 0x{com + n:04X} ({name} communication parameter) is missing"
            )
        return
    if mapping + n not in od:
        raise EdsError(
            f"{path}: object 0x{mapping + n:04X} ({name} mapping parameter) is missing "
            f"(0x{com + n:04X} is there)"
        )
    if n >= 4 and entries is None:
        return  # no pre-defined COB-ID: the master leaves these alone
    for sub, types, what in ((1, {U32}, "COB-ID"), (2, {U8}, "transmission type")):
        var = od_variable(od, path, com + n, sub, f"{name} {what}")
        _check_var(var, path, com + n, sub, f"{name} {what}", types, "rw")
    # a fixed mapping is read as it is (fixed_mapping), the master writes only its own
    access = "r" if fixed_mapping(od, direction, n + 1) is not None else "rw"
    var = od_variable(od, path, mapping + n, 0, f"{name} number of mapped objects")
    _check_var(var, path, mapping + n, 0, f"{name} number of mapped objects", {U8}, access)
    for sub in range(1, (entries or 0) + 1):
        what = f"{name} mapped object {sub}"
        var = od_variable(od, path, mapping + n, sub, what)
        _check_var(var, path, mapping + n, sub, what, {U32}, access)
    if simulated:
        for sub, what in ((1, f"{name} COB-ID"), (2, f"{name} transmission type")):
            checked_default(od_variable(od, path, com + n, sub, what), path, com + n, sub, what)


def _setpoint_fault(od: canopen.ObjectDictionary, path: Path, mode: str) -> str | None:
    """Why a drive of this file cannot take `mode`'s setpoint in an RxPDO (None: it can)."""
    e = SETPOINTS[mode]
    fixed = fixed_mapping(od, "rx", 1)
    if fixed is not None and (e.index, e.subindex) not in {
        (f.index, f.subindex) for f in fixed.entries
    }:
        return f"the fixed RPDO1 mapping ({_mapped(fixed)}) lacks {_where(e.index, e.subindex)}"
    need = Need(e.index, e.subindex, BITS_TYPE[(e.bits, e.signed)], "w", e.name, pdo=fixed is None)
    try:
        _check_need(od, path, need)
    except EdsError as exc:
        return str(exc).removeprefix(f"{path}: ")
    return None


def file_modes(od: canopen.ObjectDictionary) -> tuple[c.PositionMode, ...]:
    """The position modes a drive of this file can be streamed in, as far as the file says: its
    setpoint object can be mapped, and 0x6502's default (where it has one) offers the mode. The
    master asks the drive's 0x6502 itself at bring-up."""
    supported = _offered(od)
    return tuple(
        m
        for m in c.POSITION_MODES.values()
        if _setpoint_fault(od, Path("-"), m.name) is None
        and (supported is None or supported & m.supported_bit)
    )


def _offered(od: canopen.ObjectDictionary) -> int | None:
    """0x6502 as the file gives it: its default, else the twin's assumption (the mode of the
    file's own setpoint object), else None."""
    var = od.get(c.SUPPORTED_DRIVE_MODES)
    default = var.default if isinstance(var, ODVariable) else None
    if isinstance(default, int) and not isinstance(default, bool):
        return default
    assumed = assumed_modes(od)
    return None if assumed is None else assumed.value


def _check_modes(
    od: canopen.ObjectDictionary, path: Path, simulated: bool, problems: _Problems
) -> None:
    """A streamable drive takes the setpoint of one position mode it offers (CSP: 0x607A, IP:
    0x60C1:1); where none, every mode's reason in one fault."""
    supported = _offered(od) if simulated else None
    reasons = []
    for mode in c.POSITION_MODES.values():
        fault = _setpoint_fault(od, path, mode.name)
        if fault is None and supported is not None and not supported & mode.supported_bit:
            bit = mode.supported_bit.bit_length() - 1
            fault = f"0x6502 DefaultValue 0x{supported:08X} lacks bit {bit}"
        if fault is None:
            return
        reasons.append(f"{mode.name} ({mode.label}): {fault}")
    with problems.each():
        raise EdsError(f"{path}: no position mode to stream in: " + "; ".join(reasons))


def _check_simulated(od: canopen.ObjectDictionary, path: Path, problems: _Problems) -> None:
    """What says what a simulated drive is: its device type, heartbeat and supported modes, from
    their defaults; every fault collected. Its other parameters come from the file or are assumed
    (`drivers.can.files.drive_file.twin_values`)."""

    def default(index: int, sub: int, what: str) -> int:
        return checked_default(od_variable(od, path, index, sub, what), path, index, sub, what)

    with problems.each():
        default(0x1017, 0, "producer heartbeat time")
    with problems.each():
        device = default(0x1000, 0, "device type")
        if device & 0xFFFF != 402:
            raise EdsError(
                f"{path}: object 0x1000 (device type) DefaultValue 0x{device:08X}: the low word "
                "must be 402"
            )


def _check_need(od: canopen.ObjectDictionary, path: Path, need: Need) -> None:
    obj = od.get(need.index)
    if need.subindex == 0 and isinstance(obj, (ODRecord, ODArray)):
        kind = "a record" if isinstance(obj, ODRecord) else "an array"
        raise EdsError(
            f"{path}: object 0x{need.index:04X} ({need.what}) is {kind}, the bench needs a variable"
        )
    var = od_variable(od, path, need.index, need.subindex, need.what)
    _check_var(
        var, path, need.index, need.subindex, need.what, {need.data_type}, need.access, need.pdo
    )


def check_od(od: canopen.ObjectDictionary, path: str | Path, *, simulated: bool = False) -> None:
    """Raise `EdsError` unless `od` has every object the bench uses, with a usable data type and
    access."""
    path = Path(path)
    problems = _Problems(path)
    for need in NEEDS:
        if not need.required:
            continue  # optional: skipped by the master, assumed by the twin (drive_file)
        with problems.each():
            _check_need(od, path, need)
    _check_modes(od, path, simulated, problems)
    _check_pdos(od, path, simulated, problems)
    if simulated:
        _check_simulated(od, path, problems)
    problems.raise_any()


def load_eds(
    path: str | Path | None = None, node_id: int | None = None, *, simulated: bool = False
) -> canopen.ObjectDictionary:
    """The object dictionary of one node from `path` (default: the shipped EDS), checked; `EdsError`
    otherwise.

    `node_id` resolves `$NODEID` in the file's values (COB-IDs), as canopen's own import does."""
    p = Path(path) if path is not None else SHIPPED_EDS
    return pickle.loads(_checked_od(p, read_text(p, "EDS", EdsError), node_id, simulated))


@functools.lru_cache(maxsize=32)
def _checked_od(path: Path, text: str, node_id: int | None, simulated: bool) -> bytes:
    """The parsed and checked dictionary, pickled: each node gets its own copy (1 ms) of one
    parse (40-70 ms; a bring-up parses the file twice per drive, master and drive side, ~60 % of
    a local pair's set-up time). Keyed by the file's text, so an edited file is parsed again; a
    file that fails is never kept."""
    od = _parse(path, text, node_id)
    check_od(od, path, simulated=simulated)
    return pickle.dumps(od)


def check_eds(path: str | Path, *, simulated: bool = False) -> None:
    """Check a file once, before anything is started (the CLI: one line and exit 2 on
    `EdsError`)."""
    load_eds(path, 1, simulated=simulated)


def per_node(eds, n: int) -> list:
    """One file (or None: the shipped EDS) per node: a sequence as it is, one file for all."""
    if isinstance(eds, (list, tuple)):
        if len(eds) != n:
            raise ValueError(f"{len(eds)} drive files for {n} nodes: one per node")
        return list(eds)
    return [eds] * n
