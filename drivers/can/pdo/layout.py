"""The bus layout: which objects travel in which PDO, and how each axis's counts map to SI.

One definition for the master's SDO configuration, the DBC export, the log decoder (replay, dry run)
and the tests, so the frame bytes are described once. All PDO payloads are little-endian (CiA 301).
"""

from __future__ import annotations

import json
import re
import struct
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

from drivers.base import AxisLimits

MASTER_ID = 0x7F
SYNC_ID = 0x80
NMT_ID = 0x000


@dataclass(frozen=True)
class Entry:
    index: int
    subindex: int
    bits: int
    signed: bool
    name: str

    @property
    def key(self) -> int:
        """This entry's key in `PdoSpec.decode`'s result: the index, or index*256+sub for a
        sub-index."""
        return self.index if self.subindex == 0 else self.index * 256 + self.subindex

    @property
    def mapping(self) -> int:
        """The 0x16xx / 0x1Axx mapping value: index << 16 | subindex << 8 | length."""
        return self.index << 16 | self.subindex << 8 | self.bits


@dataclass(frozen=True)
class PdoSpec:
    direction: str  # "rx" (master -> node) or "tx" (node -> master), seen from the node
    number: int  # 1..4
    entries: tuple[Entry, ...]

    def cob_id(self, node_id: int) -> int:
        """Pre-defined connection set: RPDOn 0x200 + 0x100 (n-1) + id, TPDOn 0x180 + 0x100 (n-1)
        + id."""
        return (0x200 if self.direction == "rx" else 0x180) + 0x100 * (self.number - 1) + node_id

    @property
    def struct(self) -> struct.Struct:
        codes = {
            (8, True): "b",
            (8, False): "B",
            (16, True): "h",
            (16, False): "H",
            (32, True): "i",
            (32, False): "I",
        }
        return struct.Struct("<" + "".join(codes[(e.bits, e.signed)] for e in self.entries))

    def decode(self, data: bytes) -> dict[int, int]:
        """Frame bytes -> {object index: raw value} (sub-indices of the same index get
        index*256+sub keys)."""
        st = self.struct
        if len(data) < st.size:  # a cut or corrupted frame: a named error, not struct.error
            raise ValueError(f"PDO frame has {len(data)} data bytes: its mapping needs {st.size}")
        values = st.unpack(bytes(data[: st.size]))
        return dict(zip((e.key for e in self.entries), values, strict=True))

    def encode(self, *values: int) -> bytes:
        return self.struct.pack(*values)


#: the setpoint entry of each position mode (`drivers.can.cia402.POSITION_MODES`)
SETPOINTS = {
    "csp": Entry(0x607A, 0, 32, True, "TargetPosition"),
    "ip": Entry(0x60C1, 1, 32, True, "InterpolationData"),
}


def drive_rpdos(mode: str = "csp") -> tuple[PdoSpec, ...]:
    """The drives' RxPDOs in a position mode: the controlword and the mode's setpoint."""
    return (PdoSpec("rx", 1, (Entry(0x6040, 0, 16, False, "Controlword"), SETPOINTS[mode])),)


DRIVE_RPDOS = drive_rpdos("csp")
DRIVE_TPDOS = (
    PdoSpec(
        "tx",
        1,
        (
            Entry(0x6041, 0, 16, False, "Statusword"),
            Entry(0x6064, 0, 32, True, "PositionActual"),
            Entry(0x6061, 0, 8, True, "ModesDisplay"),
        ),
    ),
    PdoSpec(
        "tx",
        2,
        (
            Entry(0x606C, 0, 32, True, "VelocityActual"),
            Entry(0x60F4, 0, 32, True, "FollowingErrorActual"),
        ),
    ),
)
SENSOR_TPDOS = (
    PdoSpec("tx", 1, (Entry(0x9130, 1, 32, True, "Level1"), Entry(0x9130, 2, 32, True, "Level2"))),
)
RPDO_CONTROL = DRIVE_RPDOS[0]
TPDO_STATUS, TPDO_MOTION = DRIVE_TPDOS
#: what every drive's TPDOs must carry; the rest of DRIVE_TPDOS only where the drive can map it
TPDO_REQUIRED = (0x6041, 0x6064)


def drive_tpdos(mappable: Callable[[Entry], bool]) -> tuple[PdoSpec, ...]:
    """The bench's drive TPDOs with the entries a drive cannot map left out (its file lacks
    0x6061, 0x606C or 0x60F4, or marks it not mappable); a TPDO left empty is not used."""
    out = []
    for spec in DRIVE_TPDOS:
        entries = tuple(e for e in spec.entries if e.index in TPDO_REQUIRED or mappable(e))
        if entries:
            out.append(PdoSpec(spec.direction, spec.number, entries))
    return tuple(out)


TPDO_LEVELS = SENSOR_TPDOS[0]

#: the entries the bench knows by name (a DBC signal is NAME_node); a drive's fixed mapping may
#: carry others, named Obj<index>s<sub> (`entry_of`)
KNOWN_ENTRIES: dict[tuple[int, int], Entry] = {
    (e.index, e.subindex): e
    for spec in DRIVE_TPDOS + drive_rpdos("csp") + drive_rpdos("ip")
    for e in spec.entries
} | {(0x6060, 0): Entry(0x6060, 0, 8, True, "ModesOfOperation")}
_FOREIGN = re.compile(r"^Obj([0-9A-F]{4})s(\d+)$")


def entry_of(index: int, subindex: int, bits: int, signed: bool) -> Entry:
    """The entry of a mapping value: the bench's own where it knows the object, else one named
    after its index and sub-index."""
    known = KNOWN_ENTRIES.get((index, subindex))
    if known is not None and known.bits == bits:
        return known
    return Entry(index, subindex, bits, signed, f"Obj{index:04X}s{subindex}")


def entry_named(name: str, bits: int, signed: bool) -> Entry | None:
    """The entry a DBC signal name (without its _node suffix) stands for, None if unknown."""
    for e in KNOWN_ENTRIES.values():
        if e.name == name:
            return e
    m = _FOREIGN.match(name)
    return None if m is None else Entry(int(m[1], 16), int(m[2]), bits, signed, name)


@dataclass(frozen=True)
class AxisBus:
    """One axis as configured on the bus: its limits (SI), its node and its drive's counts per SI
    unit."""

    node_id: int
    axis: AxisLimits
    counts_per_unit: float

    def to_counts(self, value: float) -> int:
        return round(value * self.counts_per_unit)

    def to_si(self, counts: float) -> float:
        return counts / self.counts_per_unit


@dataclass(frozen=True)
class BusLayout:
    """What a log needs beside its frames to be decoded and replayed (written next to it as
    JSON)."""

    cycle_time: float
    axes: tuple[AxisBus, ...]
    sensor_id: int | None = None
    master_id: int = MASTER_ID
    physics_dt: float | None = (
        None  # of the plant behind the drives, when the master knows it (local pair)
    )
    paced: bool | None = (
        None  # SYNC on the wall clock (True), as fast as possible (False), unknown (None)
    )
    tpdos: tuple[PdoSpec, ...] = DRIVE_TPDOS  # the drives' TPDOs as mapped (`drive_tpdos`)
    mode: str = "csp"  # the position mode streamed in (drivers.can.cia402.POSITION_MODES)
    rpdo_map: tuple[PdoSpec, ...] | None = None  # a drive's fixed RPDO mapping, or a bus.yml's
    #: (direction, number, node, COB-ID) of every PDO not on its pre-defined COB-ID (a bus.yml's)
    cob_ids: tuple[tuple[str, int, int, int], ...] = ()

    def __post_init__(self) -> None:
        if self.mode not in SETPOINTS:
            raise ValueError(f"mode = {self.mode!r}: must be one of {', '.join(SETPOINTS)}")
        object.__setattr__(self, "cob_ids", tuple(tuple(x) for x in self.cob_ids))

    def cob_id(self, spec: PdoSpec, node_id: int) -> int:
        """The COB-ID `spec` travels on for `node_id`: the layout's own, else the pre-defined."""
        for direction, number, node, cob in self.cob_ids:
            if (direction, number, node) == (spec.direction, spec.number, node_id):
                return cob
        return spec.cob_id(node_id)

    @property
    def rpdos(self) -> tuple[PdoSpec, ...]:
        """The drives' RxPDOs: their fixed mapping, else the bench's in this layout's mode."""
        return self.rpdo_map if self.rpdo_map is not None else drive_rpdos(self.mode)

    @property
    def clock(self) -> str:
        """Whose time the log's stamps are: "wall" (paced), "bench" (unpaced:
        drivers.can.bus.bench_clock), "unknown"."""
        return {True: "wall", False: "bench", None: "unknown"}[self.paced]

    def node(self, node_id: int) -> AxisBus:
        for a in self.axes:
            if a.node_id == node_id:
                return a
        raise KeyError(
            f"node {node_id} is not a drive of this layout (drives "
            f"{[a.node_id for a in self.axes]})"
        )

    def to_json(self) -> str:
        return json.dumps(asdict(self), indent=2) + "\n"

    @classmethod
    def from_json(cls, text: str) -> BusLayout:
        """Parse a layout file; anything malformed (missing or extra fields, wrong types) is one
        ValueError."""
        try:
            d = json.loads(text)
            axes = tuple(
                AxisBus(a["node_id"], AxisLimits(**a["axis"]), a["counts_per_unit"])
                for a in d["axes"]
            )
            paced = d.get("paced")
            if paced is not None and not isinstance(paced, bool):
                raise TypeError(f"paced = {paced!r}: true, false or absent")

            def specs(key: str) -> tuple[PdoSpec, ...]:
                return tuple(
                    PdoSpec(t["direction"], t["number"], tuple(Entry(**e) for e in t["entries"]))
                    for t in d[key]
                )

            tpdos = DRIVE_TPDOS if "tpdos" not in d else specs("tpdos")
            rpdo_map = None if d.get("rpdo_map") is None else specs("rpdo_map")
            return cls(
                d["cycle_time"],
                axes,
                d.get("sensor_id"),
                d.get("master_id", MASTER_ID),
                d.get("physics_dt"),
                paced,
                tpdos,
                d.get("mode", "csp"),
                rpdo_map,
                d.get("cob_ids", ()),  # lists in JSON: __post_init__ makes them tuples
            )
        except (
            json.JSONDecodeError,
            KeyError,
            TypeError,
            AttributeError,
            IndexError,
            ValueError,
        ) as exc:
            raise ValueError(f"bus layout: malformed ({type(exc).__name__}: {exc})") from None

    def save(self, path: str | Path) -> None:
        Path(path).write_text(self.to_json())

    @classmethod
    def load(cls, path: str | Path) -> BusLayout:
        return cls.from_json(Path(path).read_text())


def layout_path(log_path: str | Path) -> Path:
    """The layout file that belongs to a bus log: bus.log -> bus.layout.json."""
    p = Path(log_path)
    return p.with_name(p.stem + ".layout.json")


def dbc_path(log_path: str | Path) -> Path:
    p = Path(log_path)
    return p.with_name(p.stem + ".dbc")
