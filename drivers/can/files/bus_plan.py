"""A bus.yml (`drivers.can.files.bus_yml`) resolved against the robot and the run: which device
drives which axis, the PDOs every drive maps (entries sized from each device's own file), their
COB-IDs and transmission types, the SDO list, the position mode and the scaling, and the notes
that say what the bench assumed where the file is silent.

The rules follow lely's dcfgen, which turns the same file into the master's configuration:
`cob_id: auto` is the pre-defined connection set for PDOs 1-4 and the next free ID from 0x680 for
the others, a PDO key left out keeps the file's default, an `sdo` list is written after the PDOs.
Where the bench's cycle needs more than the file says, it is refused by name: every TPDO goes on
every SYNC (transmission 1), all drives map their PDOs alike (one layout decodes the bus), and
SYNC runs at the scenario's control period.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import canopen

from drivers.base import AxisLimits
from drivers.can import cia402 as c
from drivers.can.files.bus_yml import BusDevice, BusFile, BusFileError, PdoConfig, SdoWrite
from drivers.can.files.eds import TYPE_BITS, default_mapping, fixed_mapping, load_eds
from drivers.can.files.od_access import variable, where
from drivers.can.pdo.layout import MASTER_ID, SETPOINTS, TPDO_REQUIRED, PdoSpec, entry_of

#: ros2_canopen's Cia402Driver scale_pos_to_dev when a device gives none (device units per SI)
ROS2_SCALE_DEFAULT = 1000.0
_COM = {"rx": 0x1400, "tx": 0x1800}
_REL = 1e-9


@dataclass(frozen=True)
class DrivePlan:
    """One drive as the bus.yml configures it."""

    name: str  # the device's name in the file
    node_id: int
    dcf: Path
    counts_per_unit: float  # scale_pos_to_dev, or ros2_canopen's default
    sdo: tuple[SdoWrite, ...]
    #: (direction, number) -> (COB-ID, transmission type) of every PDO the master writes; a PDO
    #: absent here is disabled
    com: dict[tuple[str, int], tuple[int, int]]
    source: Path | None = None  # the bus file, for messages


@dataclass(frozen=True)
class BusPlan:
    source: Path
    master_id: int
    mode: str  # "csp" | "ip" | "auto"
    rpdos: tuple[PdoSpec, ...]
    tpdos: tuple[PdoSpec, ...]
    drives: tuple[DrivePlan, ...]  # in the robot's axis order
    notes: tuple[str, ...] = field(default=())

    @property
    def node_ids(self) -> list[int]:
        return [d.node_id for d in self.drives]

    @property
    def dcfs(self) -> list[Path]:
        return [d.dcf for d in self.drives]

    @property
    def scales(self) -> list[float]:
        return [d.counts_per_unit for d in self.drives]

    def cob_ids(self) -> tuple[tuple[str, int, int, int], ...]:
        """(direction, number, node, COB-ID) of every PDO whose COB-ID is not the pre-defined
        one: what the bus layout records beside its mappings."""
        out = []
        for d in self.drives:
            for spec in self.rpdos + self.tpdos:
                cob = d.com[(spec.direction, spec.number)][0]
                if cob != spec.cob_id(d.node_id):
                    out.append((spec.direction, spec.number, d.node_id, cob))
        return tuple(out)


def _fail(path: Path, where_: str, text: str) -> BusFileError:
    return BusFileError(f"{path}: {where_}: {text}")


def _order(bus: BusFile, axes: Sequence[AxisLimits], notes: list[str]) -> list[BusDevice]:
    """The devices in axis order: by name where every device is named after an axis, else in the
    file's order (noted)."""
    names = [a.name for a in axes]
    if len(bus.devices) != len(axes):
        raise _fail(
            bus.path,
            "devices",
            f"{len(bus.devices)} ({', '.join(d.name for d in bus.devices)}); the robot has "
            f"{len(axes)} axes ({', '.join(names)}): one device per axis",
        )
    named = [d for d in bus.devices if d.name in names]
    if len(named) == len(names):
        return [next(d for d in bus.devices if d.name == n) for n in names]
    if named:
        odd = [d.name for d in bus.devices if d.name not in names]
        raise _fail(
            bus.path,
            "devices",
            f"{', '.join(odd)} name no axis while {', '.join(d.name for d in named)} do: name "
            f"every device after its axis ({', '.join(names)}) or none (then file order)",
        )
    notes.append(
        "devices mapped to axes in file order: "
        + ", ".join(f"{d.name} -> {a}" for d, a in zip(bus.devices, names, strict=True))
    )
    return list(bus.devices)


def _node_id(bus: BusFile, dev: BusDevice, od: canopen.ObjectDictionary) -> int:
    nid = dev.node_id if dev.node_id is not None else od.node_id
    if not isinstance(nid, int) or not 1 <= nid <= 127:
        raise _fail(
            bus.path,
            f"device {dev.name}.node_id",
            f"{nid}: must be in 1..127 (or set in the DCF's [DeviceComissioning])",
        )
    return nid


def _scale(bus: BusFile, dev: BusDevice, axis: AxisLimits, notes: list[str]) -> float:
    """Counts per SI unit as ros2_canopen's Cia402Driver converts: scale_pos_to_dev, its default
    1000 where absent; the other scale_*/offset_* keys must agree with it."""
    at = f"device {dev.name}"
    s = dev.scaling
    to_dev = s.get("scale_pos_to_dev")
    if to_dev is None:
        to_dev = ROS2_SCALE_DEFAULT
        notes.append(
            f"{dev.name}: no scale_pos_to_dev: {ROS2_SCALE_DEFAULT:g} counts per {axis.unit} "
            "(ros2_canopen's Cia402Driver default), for master and simulated drive"
        )
    if not (math.isfinite(to_dev) and to_dev > 0):
        raise _fail(bus.path, f"{at}.scale_pos_to_dev", f"{to_dev}: must be > 0")
    checks = {
        "scale_pos_from_dev": 1.0 / to_dev,
        "scale_vel_to_dev": to_dev,
        "scale_vel_from_dev": 1.0 / to_dev,
    }
    for key, want in checks.items():
        if key in s and not math.isclose(s[key], want, rel_tol=_REL):
            raise _fail(
                bus.path,
                f"{at}.{key}",
                f"{s[key]:g}: must be {want:.9g} (the simulated drives count position in "
                f"1/scale_pos_to_dev {axis.unit} and velocity in those counts per s)",
            )
    for key in ("offset_pos_to_dev", "offset_pos_from_dev"):
        if s.get(key, 0.0) != 0.0:
            raise _fail(
                bus.path, f"{at}.{key}", f"{s[key]:g}: not supported (the bench counts from 0)"
            )
    return to_dev


def _entry(bus: BusFile, dev: BusDevice, od, at: str, index: int, sub: int):
    var = variable(od, index, sub)
    if var is None:
        raise _fail(bus.path, at, f"{where(index, sub)} is not in {dev.dcf.name}")
    if var.data_type not in TYPE_BITS:
        raise _fail(bus.path, at, f"{where(index, sub)}: not an integer object of the file")
    if not var.pdo_mappable:
        raise _fail(bus.path, at, f"{where(index, sub)}: {dev.dcf.name} does not let it be mapped")
    bits, signed = TYPE_BITS[var.data_type]
    return entry_of(index, sub, bits, signed)


def _default_com(od, direction: str, number: int, sub: int) -> int | None:
    var = variable(od, _COM[direction] + number - 1, sub)
    return var.default if var is not None and isinstance(var.default, int) else None


def _pdo(
    bus: BusFile, dev: BusDevice, od, nid: int, cfg: PdoConfig, auto: list[int], notes: list[str]
) -> tuple[PdoSpec, int, int] | None:
    """(spec, COB-ID, transmission) of an enabled PDO entry; None for a disabled one."""
    name = "rpdo" if cfg.direction == "rx" else "tpdo"
    at = f"device {dev.name}.{name}.{cfg.number}"
    if variable(od, _COM[cfg.direction] + cfg.number - 1, 1) is None:
        raise _fail(bus.path, at, f"{dev.dcf.name} has no {name.upper()} {cfg.number}")
    cob = cfg.cob_id
    if cob == "auto" and cfg.number <= 4:
        cob = PdoSpec(cfg.direction, cfg.number, ()).cob_id(nid)  # the pre-defined set
    elif cob == "auto":  # dcfgen: the next free ID from 0x680, in file order
        cob = auto[0]
        auto[0] += 1
    elif cob is None:
        cob = _default_com(od, cfg.direction, cfg.number, 1)
        if cob is None:
            raise _fail(bus.path, f"{at}.cob_id", f"absent, and {dev.dcf.name} gives no default")
    if cob & (1 << 31) or not cfg.enabled:
        return None
    cob &= 0x7FF
    if not 0x181 <= cob <= 0x57F and not 0x680 <= cob <= 0x6DF:
        raise _fail(
            bus.path,
            f"{at}.cob_id",
            f"0x{cob:03X}: a PDO goes in 0x181..0x57F or 0x680..0x6DF (the others are NMT, SYNC, "
            "EMCY, SDO and heartbeat IDs)",
        )
    mapping = cfg.mapping
    if mapping is None:
        defaults = default_mapping(od, cfg.direction, cfg.number)
        if defaults is None:
            raise _fail(bus.path, f"{at}.mapping", f"absent, and {dev.dcf.name} maps none")
        mapping = tuple((i, s) for i, s, _ in defaults)
    entries = tuple(
        _entry(bus, dev, od, f"{at}.mapping[{k}]", i, s) for k, (i, s) in enumerate(mapping)
    )
    if not entries:
        return None
    if sum(e.bits for e in entries) > 64:
        raise _fail(bus.path, f"{at}.mapping", "more than 64 bits: a CAN frame carries 8 bytes")
    spec = PdoSpec(cfg.direction, cfg.number, entries)
    fixed = fixed_mapping(od, cfg.direction, cfg.number)
    if fixed is not None and fixed.entries != spec.entries:
        raise _fail(
            bus.path,
            f"{at}.mapping",
            f"{dev.dcf.name} fixes this PDO's mapping (its sub 0 is read-only) to "
            f"{', '.join(where(e.index, e.subindex) for e in fixed.entries)}",
        )
    trans = cfg.transmission
    if cfg.direction == "tx":
        if trans is None:
            default = _default_com(od, "tx", cfg.number, 2)
            if default not in (None, 1):
                notes.append(
                    f"{dev.name}: tpdo {cfg.number} gives no transmission and {dev.dcf.name} "
                    f"defaults to {default}: 1 (every SYNC), which the master's cycle needs"
                )
            trans = 1
        elif trans != 1:
            raise _fail(
                bus.path,
                f"{at}.transmission",
                f"{trans}: the master reads every TPDO at every SYNC; give 1",
            )
    else:
        if trans is None:
            trans = _default_com(od, "rx", cfg.number, 2)
            trans = 1 if trans is None else trans
        if not (0 <= trans <= 240 or trans in (254, 255)):
            raise _fail(
                bus.path,
                f"{at}.transmission",
                f"{trans}: an RPDO is synchronous (0..240) or event-driven (254, 255)",
            )
    return spec, cob, trans


def _sdo_list(bus: BusFile, dev: BusDevice, od) -> tuple[SdoWrite, ...]:
    for k, w in enumerate(dev.sdo):
        at = f"device {dev.name}.sdo[{k}]"
        if 0x1400 <= w.index <= 0x1BFF:
            raise _fail(
                bus.path,
                at,
                f"{where(w.index, w.subindex)}: a PDO parameter; set it under "
                "rpdo/tpdo (the master writes those itself)",
            )
        var = variable(od, w.index, w.subindex)
        if var is None:
            raise _fail(bus.path, at, f"{where(w.index, w.subindex)} is not in {dev.dcf.name}")
        if not var.writable:
            raise _fail(bus.path, at, f"{where(w.index, w.subindex)} is read-only in the file")
        if var.data_type not in TYPE_BITS:
            raise _fail(bus.path, at, f"{where(w.index, w.subindex)}: not an integer object")
        bits, signed = TYPE_BITS[var.data_type]
        lo, hi = (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1) if signed else (0, 2**bits - 1)
        if not lo <= w.value <= hi:
            raise _fail(
                bus.path,
                f"{at}.value",
                f"{w.value}: {where(w.index, w.subindex)} holds [{lo}, {hi}]",
            )
    return dev.sdo


def _mode(bus: BusFile, devices: list[BusDevice], rpdos: tuple[PdoSpec, ...], asked: str) -> str:
    codes = {d.position_mode for d in devices}
    if len(codes) > 1:
        raise _fail(
            bus.path,
            "position_mode",
            f"{sorted(codes, key=str)} across devices: every drive streams in one mode",
        )
    code = codes.pop()
    mapped = {(e.index, e.subindex) for s in rpdos for e in s.entries}
    if code is None:
        mode = asked
    elif code in c.MODE_BY_CODE:
        mode = c.MODE_BY_CODE[code].name
        if asked not in ("auto", mode):
            raise _fail(
                bus.path,
                "position_mode",
                f"{code} ({mode}), while --position-mode {asked} was given",
            )
    else:
        raise _fail(
            bus.path,
            f"device {devices[0].name}.position_mode",
            f"{code}: the bench streams 8 (cyclic synchronous position) or 7 (interpolated "
            "position)",
        )
    fits = [m for m in ("csp", "ip") if (SETPOINTS[m].index, SETPOINTS[m].subindex) in mapped]
    if mode == "auto":
        if not fits:
            raise _fail(
                bus.path,
                "rpdo",
                "maps no setpoint: 0x607A (csp) or 0x60C1:1 (ip) must be in an RPDO",
            )
        return fits[0] if len(fits) == 1 else "auto"
    if mode not in fits:
        s = SETPOINTS[mode]
        raise _fail(
            bus.path, "rpdo", f"streams {mode} but maps no {where(s.index, s.subindex)} ({s.name})"
        )
    for d in devices:
        for w in d.sdo:
            if w.index == c.MODES_OF_OPERATION and w.value != c.POSITION_MODES[mode].code:
                raise _fail(
                    bus.path,
                    f"device {d.name}.sdo",
                    f"0x6060 = {w.value}, while the drives stream {mode} "
                    f"({c.POSITION_MODES[mode].code})",
                )
    return mode


def plan_bus(
    bus: BusFile,
    axes: Sequence[AxisLimits],
    cycle_time: float,
    *,
    asked_mode: str = "auto",
    sensor_id: int | None = None,
    simulated: bool = True,
) -> BusPlan:
    """The bus `bus` describes, for a robot with `axes` at `cycle_time` s; `BusFileError`
    naming file, device and key for what the bench cannot run as written."""
    notes: list[str] = []
    devices = _order(bus, axes, notes)
    ignored = list(bus.ignored)
    if len({d.ignored for d in devices}) == 1:
        ignored += [f"every device's {k}" for k in devices[0].ignored]
    else:
        ignored += [f"{d.name}.{k}" for d in devices for k in d.ignored]
    if ignored:
        notes.insert(0, f"{bus.path.name}: ignored (ROS-side only): {', '.join(ignored)}")
    if bus.sync_period_us is None:
        notes.append(
            f"no master.sync_period: SYNC every {cycle_time * 1e3:g} ms (the scenario's "
            "bench.control_period)"
        )
    elif abs(bus.sync_period_us * 1e-6 - cycle_time) > 0.5e-6:
        raise _fail(
            bus.path,
            "master.sync_period",
            f"{bus.sync_period_us} us, while the scenario's control cycle is "
            f"{cycle_time * 1e6:g} us: give sync_period: {round(cycle_time * 1e6)} or --set "
            f"bench.control_period={bus.sync_period_us / 1e3:g}ms",
        )
    master = bus.master_id
    if master is None:
        master = MASTER_ID
        notes.append(f"no master.node_id: the master is node {MASTER_ID}")
    elif not 1 <= master <= 127:
        raise _fail(bus.path, "master.node_id", f"{master}: must be in 1..127")
    auto = [0x680]
    per_drive = []
    for d, axis in zip(devices, axes, strict=True):
        od = load_eds(d.dcf, d.node_id, simulated=simulated)
        nid = _node_id(bus, d, od)
        if d.node_id is None:
            od = load_eds(d.dcf, nid, simulated=simulated)
        if d.period_ms is not None and abs(d.period_ms * 1e-3 - cycle_time) > 1e-9:
            notes.append(
                f"{d.name}: period {d.period_ms:g} ms (ROS's update of the drive): the bench "
                f"runs the drive's state machine on every SYNC ({cycle_time * 1e3:g} ms)"
            )
        pdos = {}
        for cfg in d.pdos:
            got = _pdo(bus, d, od, nid, cfg, auto, notes)
            if got is not None:
                pdos[(cfg.direction, cfg.number)] = got
        for direction in ("rx", "tx"):
            listed = {cfg.number for cfg in d.pdos if cfg.direction == direction}
            for n in range(1, 5):
                cob = _default_com(od, direction, n, 1)
                if n not in listed and cob is not None and not cob & (1 << 31):
                    notes.append(
                        f"{d.name}: {'rpdo' if direction == 'rx' else 'tpdo'} {n} is not in the "
                        f"file and {d.dcf.name} enables it by default: disabled (lely would "
                        "keep the file's default)"
                    )
        per_drive.append((d, nid, od, pdos, _scale(bus, d, axis, notes), _sdo_list(bus, d, od)))
    first, specs0 = per_drive[0][0], {k: v[0] for k, v in per_drive[0][3].items()}
    for d, _, _, pdos, _, _ in per_drive[1:]:
        specs = {k: v[0] for k, v in pdos.items()}
        if specs != specs0:
            differ = sorted(set(specs) ^ set(specs0)) or sorted(
                k for k in specs if specs[k] != specs0[k]
            )
            direction, number = differ[0]
            raise _fail(
                bus.path,
                f"device {d.name}.{'rpdo' if direction == 'rx' else 'tpdo'}.{number}",
                f"maps differently from device {first.name}: the bench maps every drive alike "
                "(one layout decodes the bus)",
            )
    rpdos = tuple(specs0[k] for k in sorted(specs0) if k[0] == "rx")
    tpdos = tuple(specs0[k] for k in sorted(specs0) if k[0] == "tx")
    has = {e.index for s in rpdos for e in s.entries}
    if c.CONTROLWORD not in has:
        raise _fail(bus.path, "rpdo", "no RPDO maps 0x6040 (Controlword)")
    lacking = [
        f"0x{i:04X}" for i in TPDO_REQUIRED if i not in {e.index for s in tpdos for e in s.entries}
    ]
    if lacking:
        raise _fail(
            bus.path,
            "tpdo",
            f"no TPDO maps {', '.join(lacking)}: the master reads status and position from them "
            "on every SYNC",
        )
    ids = [nid for _, nid, *_ in per_drive]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup or master in ids or (sensor_id is not None and sensor_id in ids + [master]):
        taken = sorted(dup) or [master if master in ids else sensor_id]
        raise _fail(
            bus.path,
            "node_id",
            f"node {taken[0]} used twice (drives {ids}, master {master}"
            + (f", level sensor {sensor_id}" if sensor_id is not None else "")
            + ")",
        )
    seen: dict[int, str] = {}
    if sensor_id is not None:
        seen[0x180 + sensor_id] = f"the level sensor's TPDO 1 (node {sensor_id})"
    drives = []
    for d, nid, _, pdos, scale, sdo in per_drive:
        com = {}
        for (direction, number), (_, cob, trans) in pdos.items():
            who = f"{d.name}'s {'rpdo' if direction == 'rx' else 'tpdo'} {number}"
            if cob in seen:
                raise _fail(
                    bus.path, f"device {d.name}", f"COB-ID 0x{cob:03X} of {who} is also {seen[cob]}"
                )
            seen[cob] = who
            com[(direction, number)] = (cob, trans)
        drives.append(DrivePlan(d.name, nid, d.dcf, scale, sdo, com, bus.path))
    mode = _mode(bus, devices, rpdos, asked_mode)
    return BusPlan(bus.path, master, mode, rpdos, tpdos, tuple(drives), tuple(notes))
