"""The bus's PDO layout as a DBC file, so cantools, SavvyCAN, Wireshark and friends decode a
recorded log.

Written from the same `PdoSpec`s the master configures over SDO, with each drive's counts-per-unit
as the signal factor: a decoded target or actual position reads in rad or m. Besides the PDOs: NMT,
SYNC, EMCY and heartbeats. SDO frames are left out (multiplexed by index, not useful as signals).
The comments carry the rest of the layout (cycle, physics step, each axis's limits), so
`drivers.can.files.dbc_import` reads the whole layout back.
"""

from __future__ import annotations

from pathlib import Path

from drivers.can.devices.sensor import DECIMAL_DIGITS
from drivers.can.pdo.layout import (
    NMT_ID,
    SENSOR_TPDOS,
    SYNC_ID,
    AxisBus,
    BusLayout,
    Entry,
    PdoSpec,
)

NMT_STATES = {0: "boot-up", 4: "stopped", 5: "operational", 127: "pre-operational"}
_SCALED = {
    0x607A: "",
    0x60C1: "",
    0x6064: "",
    0x60F4: "",
    0x606C: "/s",
}  # position-like: factor 1 / counts_per_unit


def _fmt(x: float) -> str:
    """A signal's factor or range: 17 significant digits, exactly the float cantools parses."""
    return f"{x:.17g}"


def _num(x: float) -> str:
    """A number in a comment: the shortest text that reads back as the same float (`repr`: 0.004,
    not 0.0040000000000000001), whole numbers without ".0"; `dbc_import` parses it exactly."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _signal(
    name: str, start: int, bits: int, signed: bool, factor: float, unit: str, receiver: str
) -> str:
    lo, hi = (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1) if signed else (0, 2**bits - 1)
    a, b = sorted((lo * factor, hi * factor))
    return (
        f" SG_ {name} : {start}|{bits}@1{'-' if signed else '+'} ({_fmt(factor)},0) "
        f"[{_fmt(a)}|{_fmt(b)}] "
        f'"{unit}" {receiver}'
    )


def _pdo_message(
    spec: PdoSpec,
    cob: int,
    node_id: int,
    sender: str,
    receiver: str,
    scale: tuple[float, str] | None,
    level_factor: float | None = None,
) -> list[str]:
    name = f"{'Rx' if spec.direction == 'rx' else 'Tx'}PDO{spec.number}_node{node_id}"
    lines = [f"BO_ {cob} {name}: {spec.struct.size} {sender}"]
    start = 0
    for e in spec.entries:
        factor, unit = _entry_scale(e, scale, level_factor)
        lines.append(
            _signal(f"{e.name}_{node_id}", start, e.bits, e.signed, factor, unit, receiver)
        )
        start += e.bits
    return lines


def _entry_scale(
    e: Entry, scale: tuple[float, str] | None, level_factor: float | None
) -> tuple[float, str]:
    if level_factor is not None:
        return level_factor, "m"
    if scale is not None and e.index in _SCALED:
        return 1.0 / scale[0], scale[1] + _SCALED[e.index]
    return 1.0, ""


def dbc_text(layout: BusLayout) -> str:
    """The DBC of a configured bus (drives, sensor, master) as text."""
    drives = [f"Drive{a.node_id}" for a in layout.axes]
    sensor = [f"Sensor{layout.sensor_id}"] if layout.sensor_id is not None else []
    out = [
        'VERSION ""',
        "",
        "",
        "NS_ :",
        "\tCM_",
        "\tVAL_",
        "",
        "BS_:",
        "",
        "BU_: Master " + " ".join(drives + sensor),
        "",
        "",
    ]
    out += [
        f"BO_ {NMT_ID} NMT: 2 Master",
        _signal("NmtCommand", 0, 8, False, 1.0, "", ",".join(drives + sensor)),
        _signal("NmtNodeId", 8, 8, False, 1.0, "", ",".join(drives + sensor)),
        "",
    ]
    out += [f"BO_ {SYNC_ID} SYNC: 0 Master", ""]
    physics = f"; physics step {_num(layout.physics_dt)} s" if layout.physics_dt is not None else ""
    pace = {None: "", True: "; paced", False: "; unpaced"}[
        layout.paced
    ]  # SYNC on the wall clock or not
    comments = [
        f'CM_ BO_ {SYNC_ID} "SYNC: every drive applies its RPDO and answers with its TPDOs; '
        f'cycle {_num(layout.cycle_time)} s{physics}{pace}";'
    ]
    values = []
    for a in layout.axes:
        nid, drive, unit = a.node_id, f"Drive{a.node_id}", a.axis.unit
        for spec in layout.rpdos:
            cob = layout.cob_id(spec, nid)
            out += _pdo_message(spec, cob, nid, "Master", drive, (a.counts_per_unit, unit)) + [""]
        for spec in layout.tpdos:
            cob = layout.cob_id(spec, nid)
            out += _pdo_message(spec, cob, nid, drive, "Master", (a.counts_per_unit, unit)) + [""]
        out += [
            f"BO_ {0x80 + nid} EMCY_node{nid}: 8 {drive}",
            _signal(f"EmcyErrorCode_{nid}", 0, 16, False, 1.0, "", "Master"),
            _signal(f"EmcyErrorRegister_{nid}", 16, 8, False, 1.0, "", "Master"),
            _signal(f"EmcyData_{nid}", 24, 32, True, 1.0, "", "Master"),
            "",
        ]
        out += [
            f"BO_ {0x700 + nid} Heartbeat_node{nid}: 1 {drive}",
            _signal(f"NmtState_{nid}", 0, 7, False, 1.0, "", "Master"),
            "",
        ]
        comments.append(f'CM_ BO_ {_axis_cob(layout, nid)} "{axis_comment(a)}";')
        values.append(
            f"VAL_ {0x700 + nid} NmtState_{nid} "
            + " ".join(f'{k} "{v}"' for k, v in NMT_STATES.items())
            + " ;"
        )
    if layout.sensor_id is not None:
        sid = layout.sensor_id
        for spec in SENSOR_TPDOS:
            out += _pdo_message(
                spec, spec.cob_id(sid), sid, f"Sensor{sid}", "Master", None, 10.0**-DECIMAL_DIGITS
            ) + [""]
        out += [
            f"BO_ {0x700 + sid} Heartbeat_node{sid}: 1 Sensor{sid}",
            _signal(f"NmtState_{sid}", 0, 7, False, 1.0, "", "Master"),
            "",
        ]
    mid = layout.master_id
    out += [
        f"BO_ {0x700 + mid} Heartbeat_master: 1 Master",
        _signal("NmtState_master", 0, 7, False, 1.0, "", ",".join(drives)),
        "",
    ]
    return "\n".join(out + [""] + comments + [""] + values) + "\n"


def axis_comment(a: AxisBus) -> str:
    """The RPDO's comment: the axis, its counts per unit and its limits
    (`drivers.can.files.dbc_import` reads it back)."""
    ax, u = a.axis, a.axis.unit
    return (
        f"axis {ax.name}: {_num(a.counts_per_unit)} counts per {u}; limits [{_num(ax.lower)}, "
        f"{_num(ax.upper)}] {u}; max velocity {_num(ax.max_velocity)} {u}/s; max acceleration "
        f"{_num(ax.max_acceleration)} {u}/s^2; following error window "
        f"{_num(ax.following_error_window)} {u}"
    )


def _axis_cob(layout: BusLayout, node_id: int) -> int:
    """The message that carries an axis's comment: the RPDO with the controlword."""
    spec = next(s for s in layout.rpdos if any(e.index == 0x6040 for e in s.entries))
    return layout.cob_id(spec, node_id)


def export_dbc(layout: BusLayout, path: str | Path) -> Path:
    p = Path(path)
    p.write_text(dbc_text(layout))
    return p
