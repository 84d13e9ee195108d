"""The bus layout read back from a DBC (one `drivers.can.files.dbc_export` wrote, maybe edited by
hand), via cantools.

`bench replay LOG --dbc FILE` decodes a log with it instead of the `.layout.json`. The DBC must
describe what the replay decodes, as the bench's master maps it (`drivers.can.pdo.layout`): per
drive node N, RxPDO1 0x200+N with Controlword_N (0|16 unsigned) and TargetPosition_N (cyclic
synchronous position) or InterpolationData_N (interpolated position) (16|32 signed), TxPDO1 0x180+N
with Statusword_N and PositionActual_N (and ModesDisplay_N), TxPDO2 0x280+N where the drives map
it, with VelocityActual_N and FollowingErrorActual_N, all little-endian. Each position signal has
factor 1 / counts per unit and the axis's unit (rad or m; the velocity unit/s), offset 0; the
RPDO's comment names the axis, its counts per unit and its limits, and every factor must agree with
those counts.
The SYNC's comment gives the cycle (and the physics step, and whether SYNC was paced); the level
sensor (TxPDO1 with Level1_S, Level2_S) and the master's heartbeat are optional. Anything else - not
a DBC, a missing message or signal, a moved signal, inconsistent scaling - is one `DbcLayoutError`
naming the file, the message and the fault.
"""

from __future__ import annotations

import logging
import math
import re
from pathlib import Path

from drivers.base import AxisLimits
from drivers.can.devices.sensor import DECIMAL_DIGITS
from drivers.can.files.input_file import parse_quietly, read_text
from drivers.can.pdo.layout import (
    MASTER_ID,
    SETPOINTS,
    SYNC_ID,
    TPDO_LEVELS,
    TPDO_REQUIRED,
    AxisBus,
    BusLayout,
    PdoSpec,
    drive_rpdos,
    entry_named,
)
from drivers.can.tools.replay import ReplayError

NUM = r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|nan)"
AXIS_COMMENT = re.compile(
    rf"^axis (?P<name>.+): (?P<cpu>{NUM}) counts per (?P<unit>rad|m); limits \[(?P<lower>{NUM}), "
    rf"(?P<upper>{NUM})\] "
    rf"(?P=unit); max velocity (?P<v>{NUM}) (?P=unit)/s; max acceleration (?P<a>{NUM}) "
    r"(?P=unit)/s\^2; "
    rf"following error window (?P<w>{NUM}) (?P=unit)$"
)
CYCLE_COMMENT = re.compile(
    rf"cycle (?P<cycle>{NUM}) s(?:; physics step (?P<dt>{NUM}) s)?"
    r"(?:; (?P<pace>paced|unpaced))?"
)
_SCALED = {0x607A: "", 0x60C1: "", 0x6064: "", 0x606C: "/s", 0x60F4: ""}
_OPTIONAL = {
    0x6061,
    0x60F4,
}  # carried in the PDO, not read by the replay: checked only when present
REL_TOL = 1e-9  # factor * counts per unit == 1 (the DBC writes 17 digits)


_cantools_log = logging.getLogger("cantools")
# a signal's "start|length" in an SG_ line; CAN FD frames carry at most 64 bytes
_SG_BITS = re.compile(r"^\s*SG_\s+(\S+)[^:\n]*:\s*(\d+)\|(\d+)@", re.MULTILINE)
_MAX_BITS = 512


class DbcLayoutError(ReplayError):
    """A DBC the replay cannot decode a log with: names the file, the message (or signal) and
    what is wrong."""


def _msg_label(frame_id: int, name: str) -> str:
    return f"message 0x{frame_id:03X} ({name})"


def _load(path: Path):
    import cantools

    text = read_text(path, "DBC", DbcLayoutError)
    # cantools builds a Python list as long as a signal's start bit before it checks the signal fits
    # its frame: a start of 10**9 took minutes and gigabytes (found by
    # tests/bench/test_fuzz_inputs.py); refused here, by name
    for m in _SG_BITS.finditer(text):
        name, start, length = m.group(1), int(m.group(2)), int(m.group(3))
        if start >= _MAX_BITS or length > _MAX_BITS:
            raise DbcLayoutError(
                f"{path}: signal {name}: start bit {start}, length {length}: both must be below "
                f"{_MAX_BITS} (a CAN FD frame's 64 bytes)"
            )
    # cantools logs what it overwrites (a repeated message): here that is refused below, in one line
    db = parse_quietly(
        path,
        "DBC",
        DbcLayoutError,
        _cantools_log,
        lambda: cantools.database.load_string(text, database_format="dbc", strict=True),
    )
    for key, what in ((lambda m: m.frame_id, "frame ID"), (lambda m: m.name, "name")):
        seen: dict = {}
        for m in db.messages:
            if key(m) in seen:
                first = seen[key(m)]
                raise DbcLayoutError(
                    f"{path}: {_msg_label(m.frame_id, m.name)}: the same {what} as "
                    f"{_msg_label(first.frame_id, first.name)}"
                )
            seen[key(m)] = m
    return db


def _message(db, path: Path, frame_id: int, what: str):
    try:
        return db.get_message_by_frame_id(frame_id)
    except KeyError:
        raise DbcLayoutError(f"{path}: no message 0x{frame_id:03X} ({what})") from None


def _check_pdo(
    msg,
    path: Path,
    spec: PdoSpec,
    node_id: int,
    scale: tuple[float, str] | None,
    level_factor: float | None = None,
) -> None:
    """`msg`, the message of `spec` for `node_id`, maps its entries exactly where the layout
    decodes them."""
    what = f"{'Rx' if spec.direction == 'rx' else 'Tx'}PDO{spec.number} of node {node_id}"
    label = f"{path}: {_msg_label(msg.frame_id, msg.name)}"
    if msg.length != spec.struct.size:
        raise DbcLayoutError(
            f"{label}: {msg.length} bytes, the layout's {what} has {spec.struct.size}"
        )
    signals = {s.name: s for s in msg.signals}
    start = 0
    for e in spec.entries:
        name = f"{e.name}_{node_id}"
        where, start = start, start + e.bits
        sig = signals.get(name)
        if sig is None:
            if e.index in _OPTIONAL:
                continue
            raise DbcLayoutError(
                f"{label}: no signal {name} (0x{e.index:04X}); it has {sorted(signals) or 'none'}"
            )
        got = (
            f"{sig.start}|{sig.length}@{'1' if sig.byte_order == 'little_endian' else '0'}"
            f"{'-' if sig.is_signed else '+'}"
        )
        want = f"{where}|{e.bits}@1{'-' if e.signed else '+'}"
        if got != want or sig.is_float:
            raise DbcLayoutError(
                f"{label}: signal {name} is {got}{' float' if sig.is_float else ''}, the layout "
                f"maps 0x{e.index:04X} at {want}"
            )
        factor, unit = 1.0, ""
        if level_factor is not None:
            factor, unit = level_factor, "m"
        elif scale is not None and e.index in _SCALED:
            factor, unit = 1.0 / scale[0], scale[1] + _SCALED[e.index]
        if sig.offset != 0:
            raise DbcLayoutError(f"{label}: signal {name} has offset {sig.offset}, must be 0")
        if not (math.isfinite(sig.scale) and math.isclose(sig.scale, factor, rel_tol=REL_TOL)):
            raise DbcLayoutError(
                f"{label}: signal {name} has factor {sig.scale!r}, its scaling needs {factor!r}"
                + (f" (1 / {scale[0]!r} counts per {scale[1]})" if factor != 1.0 and scale else "")
            )
        if (sig.unit or "") != unit:
            raise DbcLayoutError(
                f"{label}: signal {name} has unit {sig.unit or ''!r}, must be {unit!r}"
            )


def _number(label: str, field: str, text: str) -> float:
    v = float(text)
    if not math.isfinite(v):
        raise DbcLayoutError(f"{label}: {field} = {text}: must be finite")
    return v


def _mode(msg, node_id: int) -> str:
    """The position mode an RxPDO1 streams in: interpolated position where it carries the
    interpolation data record, else cyclic synchronous position."""
    names = {s.name for s in msg.signals}
    return "ip" if f"{SETPOINTS['ip'].name}_{node_id}" in names else "csp"


def _spec_of(db, path: Path, msg, direction: str, number: int, node_id: int) -> PdoSpec:
    """The PDO a message describes, its signals in bit order as entries (the bench's names, or
    Obj<index>s<sub> for an object a drive's fixed mapping adds)."""
    entries = []
    for sig in sorted(msg.signals, key=lambda s: s.start):
        base, sep, node = sig.name.rpartition("_")
        entry = (
            entry_named(base, sig.length, sig.is_signed) if sep and node == str(node_id) else None
        )
        if entry is None:
            raise DbcLayoutError(
                f"{path}: {_msg_label(msg.frame_id, msg.name)}: signal {sig.name} names no object "
                f"(the bench's names, or Obj<index>s<sub>, then _{node_id})"
            )
        entries.append(entry)
    return PdoSpec(direction, number, tuple(entries))


_PDO_NAME = re.compile(r"^(Rx|Tx)PDO(\d+)_node(\d+)$")


def _pdo_messages(db, direction: str, node_id: int) -> dict[int, object]:
    """PDO number -> message of one node: the messages named RxPDO<n>_node<N> / TxPDO<n>_node<N>
    (as the export writes them, on any COB-ID), else those on the pre-defined COB-IDs of PDOs
    1-4."""
    named = {}
    for m in db.messages:
        k = _PDO_NAME.match(m.name)
        if k and k[1].lower() == direction and int(k[3]) == node_id:
            named[int(k[2])] = m
    if named:
        return dict(sorted(named.items()))
    out = {}
    for n in range(1, 5):
        try:
            out[n] = db.get_message_by_frame_id(PdoSpec(direction, n, ()).cob_id(node_id))
        except KeyError:
            pass
    return out


def _axis(db, path: Path, node_id: int) -> tuple[AxisBus, str, tuple[PdoSpec, ...], list]:
    rx_msgs = _pdo_messages(db, "rx", node_id)
    control = next(
        (m for m in rx_msgs.values() if any(s.name == f"Controlword_{node_id}" for s in m.signals)),
        None,
    )
    if control is None:
        raise DbcLayoutError(f"{path}: no RxPDO of node {node_id} carries Controlword_{node_id}")
    msg = control
    label = f"{path}: {_msg_label(msg.frame_id, msg.name)}"
    comment = msg.comment if isinstance(msg.comment, str) else None
    m = AXIS_COMMENT.match(comment or "")
    if m is None:
        raise DbcLayoutError(
            f"{label}: comment {comment!r} must read 'axis NAME: C counts per UNIT; limits [LO, "
            "HI] UNIT; max velocity V UNIT/s; max acceleration A UNIT/s^2; following error window "
            "W UNIT' (as drivers/can/files/dbc_export.py writes it)"
        )
    cpu = _number(label, "counts per unit", m["cpu"])
    if not cpu > 0:
        raise DbcLayoutError(f"{label}: {m['cpu']} counts per {m['unit']}: must be > 0")
    try:
        axis = AxisLimits(
            m["name"],
            m["unit"],
            _number(label, "lower limit", m["lower"]),
            _number(label, "upper limit", m["upper"]),
            _number(label, "max velocity", m["v"]),
            _number(label, "max acceleration", m["a"]),
            _number(label, "following error window", m["w"]),
        )
    except ValueError as exc:
        raise DbcLayoutError(f"{label}: {exc}") from None
    rx = tuple(_spec_of(db, path, mm, "rx", n, node_id) for n, mm in rx_msgs.items())
    mapped = {e for spec in rx for e in spec.entries}
    modes = [k for k in ("csp", "ip") if SETPOINTS[k] in mapped]
    if not modes:
        raise DbcLayoutError(
            f"{label}: the RxPDOs of node {node_id} need TargetPosition_{node_id} or "
            f"InterpolationData_{node_id}"
        )
    for spec, mm in zip(rx, rx_msgs.values(), strict=True):
        _check_pdo(mm, path, spec, node_id, (cpu, axis.unit))
    tx, tx_msgs = _tpdos(db, path, node_id, (cpu, axis.unit))
    cobs = [
        (spec.direction, spec.number, node_id, mm.frame_id)
        for spec, mm in zip(rx + tx, list(rx_msgs.values()) + tx_msgs, strict=True)
        if mm.frame_id != spec.cob_id(node_id)
    ]
    return AxisBus(node_id, axis, cpu), modes[0], rx, cobs


def _tpdos(
    db, path: Path, node_id: int, scale: tuple[float, str]
) -> tuple[tuple[PdoSpec, ...], list]:
    """The node's drive TPDOs as the DBC maps them (status and position always), each checked
    where the layout decodes it; and their messages."""
    out, msgs = [], []
    for number, msg in _pdo_messages(db, "tx", node_id).items():
        mapped = _spec_of(db, path, msg, "tx", number, node_id)
        _check_pdo(msg, path, mapped, node_id, scale)
        out.append(mapped)
        msgs.append(msg)
    read = {e.index for s in out for e in s.entries}
    lacking = [f"0x{i:04X}" for i in TPDO_REQUIRED if i not in read]
    if lacking:
        raise DbcLayoutError(
            f"{path}: the TxPDOs of node {node_id} lack {', '.join(lacking)} "
            f"(Statusword_{node_id}, PositionActual_{node_id})"
        )
    return tuple(out), msgs


def _drive_nodes(db) -> list[int]:
    """The drives, in the DBC's order: every node with an RxPDO that carries a controlword
    (named RxPDO<n>_node<N>, or RxPDO1 on 0x201..0x27F)."""
    nodes = []
    for m in db.messages:
        k = _PDO_NAME.match(m.name)
        if k and k[1] == "Rx":
            node = int(k[3])
        elif 0x201 <= m.frame_id <= 0x27F:
            node = m.frame_id - 0x200
        else:
            continue
        if any(s.name.startswith("Controlword") for s in m.signals):
            nodes.append(node)
    return nodes


def _sensor(db, path: Path, drives: list[int]) -> int | None:
    ids = [
        m.frame_id - 0x180
        for m in db.messages
        if 0x181 <= m.frame_id <= 0x1FF and any(s.name.startswith("Level1") for s in m.signals)
    ]
    ids = [i for i in ids if i not in drives]
    if len(ids) > 1:
        raise DbcLayoutError(
            f"{path}: level sensor TPDOs of nodes {ids}: the layout has at most one sensor"
        )
    if ids:
        msg = _message(db, path, TPDO_LEVELS.cob_id(ids[0]), f"TxPDO1 of node {ids[0]}")
        _check_pdo(msg, path, TPDO_LEVELS, ids[0], None, 10.0**-DECIMAL_DIGITS)
    return ids[0] if ids else None


def layout_from_dbc(path: str | Path) -> BusLayout:
    """Read and check the layout of `path`; `DbcLayoutError` (a `ReplayError`) unless it is
    complete."""
    path = Path(path)
    db = _load(path)
    sync = _message(db, path, SYNC_ID, "SYNC")
    label = f"{path}: {_msg_label(sync.frame_id, sync.name)}"
    m = CYCLE_COMMENT.search(sync.comment if isinstance(sync.comment, str) else "")
    if m is None:
        raise DbcLayoutError(
            f"{label}: its comment must give the cycle, 'cycle T s' (as "
            "drivers/can/files/dbc_export.py writes it)"
        )
    cycle = _number(label, "cycle", m["cycle"])
    physics_dt = _number(label, "physics step", m["dt"]) if m["dt"] is not None else None
    if not cycle > 0 or (physics_dt is not None and not 0 < physics_dt <= cycle):
        raise DbcLayoutError(
            f"{label}: cycle {cycle} s, physics step {physics_dt} s: need 0 < physics step <= cycle"
        )
    drives = _drive_nodes(db)
    if not drives:
        raise DbcLayoutError(
            f"{path}: no drive: no RxPDO1 message (0x201..0x27F) with a Controlword signal"
        )
    if len(set(drives)) != len(drives):
        raise DbcLayoutError(f"{path}: drive nodes {drives}: each node once")
    axes_modes = [_axis(db, path, n) for n in drives]
    axes = tuple(a for a, _, _, _ in axes_modes)
    modes = {mode for _, mode, _, _ in axes_modes}
    if len(modes) > 1:  # before the mappings: two modes map two setpoints
        raise DbcLayoutError(
            f"{path}: the drives' RxPDOs stream in {' and '.join(sorted(modes))}: the layout "
            "streams every drive in one position mode"
        )
    rx_maps = {
        tuple((s.number, tuple(e.key for e in s.entries)) for s in rx) for *_, rx, _ in axes_modes
    }
    if len(rx_maps) > 1:
        raise DbcLayoutError(
            f"{path}: the drives' RxPDOs map different objects; the layout maps every drive alike"
        )
    sensor = _sensor(db, path, drives)
    masters = [m.frame_id - 0x700 for m in db.messages if m.name == "Heartbeat_master"]
    master = masters[0] if masters else MASTER_ID
    if not 1 <= master <= 127 or master in drives or master == sensor:
        raise DbcLayoutError(
            f"{path}: master heartbeat 0x{0x700 + master:03X}: node {master} must be in 1..127 "
            "and not a drive or the sensor"
        )
    first = axes[0]
    tpdos = {
        a.node_id: _tpdos(db, path, a.node_id, (a.counts_per_unit, a.axis.unit))[0] for a in axes
    }
    for a in axes[1:]:
        if [(s.number, [e.index for e in s.entries]) for s in tpdos[a.node_id]] != [
            (s.number, [e.index for e in s.entries]) for s in tpdos[first.node_id]
        ]:
            raise DbcLayoutError(
                f"{path}: nodes {first.node_id} and {a.node_id} map their TxPDOs differently; the "
                "layout maps every drive alike"
            )
    mode = modes.pop()
    rx0 = axes_modes[0][2]
    return BusLayout(
        cycle,
        axes,
        sensor,
        master,
        physics_dt,
        {"paced": True, "unpaced": False}.get(m["pace"]),
        tpdos[first.node_id],
        mode,
        None if rx0 == drive_rpdos(mode) else rx0,
        tuple(cob for *_, cobs in axes_modes for cob in cobs),
    )
