"""Which frame carries which object: a bus's PDOs by COB-ID, so a log is decoded by object index,
not by position.

The bench's own bus is described by its `BusLayout` (the master maps every drive alike). A log from
another master is described by the drives' EDS: the PDO communication (0x1400/0x1800 + n, sub 1
COB-ID with $NODEID) and mapping parameters (0x1600/0x1A00 + n) as their DefaultValue says, per
node. The decoder then looks up 0x6040, 0x607A, 0x6041, 0x6064, 0x606C, 0x60F4 wherever the mapping
put them.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from canopen.objectdictionary import datatypes

from drivers.can.files.eds import TYPE_BITS, EdsError, checked_default, import_od, od_variable
from drivers.can.pdo.layout import SENSOR_TPDOS, BusLayout, Entry, PdoSpec

COB_VALID_BIT = 1 << 31  # CiA 301 0x1400/0x1800 sub 1 bit 31: 1 = PDO does not exist (not valid)
#: CiA 301 data type -> (bits, signed) of a PDO entry: the integers `drivers.can.files.eds` knows,
#: and BOOLEAN
_SIZES = TYPE_BITS | {datatypes.BOOLEAN: (8, False)}


class PdoMapError(ValueError):
    """An EDS whose PDO description the decoder cannot use; names the file, the object and what
    is wrong."""


@dataclass(frozen=True)
class PdoFrame:
    node_id: int
    spec: PdoSpec


@dataclass(frozen=True)
class PdoMap:
    frames: dict[
        int, PdoFrame
    ]  # COB-ID -> the node that sends (tx) or receives (rx) it, and its mapping
    source: str  # what the map was read from, for the review's "assumed" notes

    @classmethod
    def from_layout(cls, layout: BusLayout) -> PdoMap:
        frames = {
            layout.cob_id(spec, a.node_id): PdoFrame(a.node_id, spec)
            for a in layout.axes
            for spec in layout.rpdos + layout.tpdos
        }
        if layout.sensor_id is not None:
            frames |= {
                spec.cob_id(layout.sensor_id): PdoFrame(layout.sensor_id, spec)
                for spec in SENSOR_TPDOS
            }
        return cls(frames, "the bench's PDO layout")

    @classmethod
    def from_eds(
        cls, eds: str | Path, node_ids: Iterable[int], also: PdoMap | None = None
    ) -> PdoMap:
        """Every valid PDO of each node as the EDS's defaults configure it (plus `also`'s, e.g. a
        sensor's)."""
        path, node_ids = Path(eds), list(node_ids)  # iterated twice: a generator must not run dry
        frames: dict[int, PdoFrame] = {}
        for nid in node_ids:
            od = import_od(path, nid)
            for spec, cob in _node_pdos(od, path):
                if cob in frames:
                    raise PdoMapError(
                        f"{path}: node {nid}'s {spec.direction.upper()}PDO{spec.number} uses "
                        "COB-ID "
                        f"0x{cob:03X}, as node {frames[cob].node_id} does (give distinct node ids)"
                    )
                frames[cob] = PdoFrame(nid, spec)
        if also is not None:
            frames |= also.frames
        return cls(frames, f"PDO defaults of {path.name} on nodes {sorted(set(node_ids))}")

    def rx(self, cob: int) -> PdoFrame | None:
        f = self.frames.get(cob)
        return f if f is not None and f.spec.direction == "rx" else None

    def tx(self, cob: int) -> PdoFrame | None:
        f = self.frames.get(cob)
        return f if f is not None and f.spec.direction == "tx" else None


def _node_pdos(od, path: Path) -> list[tuple[PdoSpec, int]]:
    out = []
    for direction, com, mapping in (("rx", 0x1400, 0x1600), ("tx", 0x1800, 0x1A00)):
        for n in range(4):
            if com + n not in od or mapping + n not in od:
                continue
            cob = _default(od, path, com + n, 1)
            if cob & COB_VALID_BIT:
                continue
            count = _default(od, path, mapping + n, 0)
            entries = []
            for sub in range(1, count + 1):
                value = _default(od, path, mapping + n, sub)
                index, subindex, bits = value >> 16, (value >> 8) & 0xFF, value & 0xFF
                entries.append(
                    Entry(
                        index,
                        subindex,
                        bits,
                        _signed(od, path, index, subindex, bits),
                        _name(od, path, index, subindex),
                    )
                )
            if entries:
                out.append((PdoSpec(direction, n + 1, tuple(entries)), cob & 0x7FF))
    return out


def _default(od, path: Path, index: int, sub: int) -> int:
    what = f"0x{index:04X}:{sub}"
    return checked_default(od_variable(od, path, index, sub, what), path, index, sub, what)


def _signed(od, path: Path, index: int, sub: int, bits: int) -> bool:
    """Signedness from the mapped object's data type; its size must be what the mapping says."""
    try:
        size = _SIZES[od_variable(od, path, index, sub, "a PDO-mapped object").data_type]
    except (EdsError, KeyError):
        raise PdoMapError(
            f"{path}: a PDO maps 0x{index:04X}:{sub}, which the EDS does not describe as an "
            "integer object"
        ) from None
    if size[0] != bits:
        raise PdoMapError(
            f"{path}: a PDO maps 0x{index:04X}:{sub} with {bits} bits, its data type has {size[0]}"
        )
    return size[1]


def _name(od, path: Path, index: int, sub: int) -> str:
    return str(od_variable(od, path, index, sub, "a PDO-mapped object").name)
