"""The level sensor on the bus: a measuring device in the manner of CiA 404, sending both liquid
levels on SYNC.

Two analogue input channels, INTEGER32 process values in 0x9130 sub 1 and 2, physical unit m
(0x6131, CiA 303-2 code 0x00010000) with 6 decimal digits (0x6132): the integer is the level in um.
TPDO1 (0x180 + id) maps both and is sent on every SYNC as the bench configures it (any CiA 301
transmission type: drivers/can/pdo/timing.py). The object dictionary is built here (both ends use
it), not shipped as an EDS.
"""

from __future__ import annotations

import canopen
from canopen import objectdictionary as od
from canopen.sdo import SdoAbortedError

from drivers.can.pdo.codec import PdoCodec, codec_or_none, write_mapped
from drivers.can.pdo.timing import TPDO_TYPES, TpdoClock, transmit_due
from drivers.plant import LevelSource

LEVEL_PV = 0x9130  # AI input process value, INTEGER32
LEVEL_UNIT = 0x6131  # AI physical unit process value
LEVEL_DECIMALS = 0x6132  # AI decimal digits process value
DECIMAL_DIGITS = 6
SENSOR_NODE_ID = 0x20
LEVEL_RANGE = (-2.0, 2.0)  # m: what an INTEGER32 in um must hold, with room


class SensorError(ValueError):
    """A level the sensor cannot represent (not finite or outside LEVEL_RANGE)."""


def _var(
    name: str, index: int, sub: int, dtype: int, access: str, default: int, pdo: bool = False
) -> od.ODVariable:
    v = od.ODVariable(name, index, sub)
    v.data_type, v.access_type, v.default, v.pdo_mappable = dtype, access, default, pdo
    return v


def _record(
    name: str, index: int, members: list[od.ODVariable], array: bool = False
) -> od.ODRecord | od.ODArray:
    rec = od.ODArray(name, index) if array else od.ODRecord(name, index)
    for m in members:
        rec.add_member(m)
    return rec


def sensor_object_dictionary(node_id: int = SENSOR_NODE_ID) -> od.ObjectDictionary:
    """The sensor's object dictionary (CiA 301 communication objects and the two CiA 404-style
    channels)."""
    d = od.ObjectDictionary()
    d.node_id = node_id
    d.add_object(_var("Device type", 0x1000, 0, od.UNSIGNED32, "ro", 0x00000194))
    d.add_object(_var("Error register", 0x1001, 0, od.UNSIGNED8, "ro", 0))
    d.add_object(_var("Producer heartbeat time", 0x1017, 0, od.UNSIGNED16, "rw", 0))
    d.add_object(
        _record(
            "Identity object",
            0x1018,
            [
                _var("Highest sub-index supported", 0x1018, 0, od.UNSIGNED8, "ro", 1),
                _var("Vendor-ID", 0x1018, 1, od.UNSIGNED32, "ro", 0),
            ],
        )
    )
    d.add_object(_var("Communication cycle period", 0x1006, 0, od.UNSIGNED32, "rw", 0))
    d.add_object(
        _record(
            "TPDO communication parameter 1",
            0x1800,
            [
                _var("Highest sub-index supported", 0x1800, 0, od.UNSIGNED8, "ro", 5),
                _var("COB-ID used by TPDO", 0x1800, 1, od.UNSIGNED32, "rw", 0x180 + node_id),
                _var("Transmission type", 0x1800, 2, od.UNSIGNED8, "rw", 1),
                _var("Inhibit time", 0x1800, 3, od.UNSIGNED16, "rw", 0),
                _var("Event timer", 0x1800, 5, od.UNSIGNED16, "rw", 0),
            ],
        )
    )
    d.add_object(
        _record(
            "TPDO mapping parameter 1",
            0x1A00,
            [
                _var(
                    "Number of mapped application objects in PDO", 0x1A00, 0, od.UNSIGNED8, "rw", 2
                ),
                _var(
                    "Application object 1",
                    0x1A00,
                    1,
                    od.UNSIGNED32,
                    "rw",
                    (LEVEL_PV << 16) | 0x0120,
                ),
                _var(
                    "Application object 2",
                    0x1A00,
                    2,
                    od.UNSIGNED32,
                    "rw",
                    (LEVEL_PV << 16) | 0x0220,
                ),
            ],
        )
    )
    d.add_object(
        _record(
            "AI input PV",
            LEVEL_PV,
            [
                _var("Number of entries", LEVEL_PV, 0, od.UNSIGNED8, "ro", 2),
                _var("Level 1", LEVEL_PV, 1, od.INTEGER32, "ro", 0, pdo=True),
                _var("Level 2", LEVEL_PV, 2, od.INTEGER32, "ro", 0, pdo=True),
            ],
            array=True,
        )
    )
    d.add_object(
        _record(
            "AI physical unit PV",
            LEVEL_UNIT,
            [
                _var("Number of entries", LEVEL_UNIT, 0, od.UNSIGNED8, "ro", 2),
                _var("Unit 1", LEVEL_UNIT, 1, od.UNSIGNED32, "ro", 0x00010000),
                _var("Unit 2", LEVEL_UNIT, 2, od.UNSIGNED32, "ro", 0x00010000),
            ],
            array=True,
        )
    )
    d.add_object(
        _record(
            "AI decimal digits PV",
            LEVEL_DECIMALS,
            [
                _var("Number of entries", LEVEL_DECIMALS, 0, od.UNSIGNED8, "ro", 2),
                _var("Decimal digits 1", LEVEL_DECIMALS, 1, od.UNSIGNED8, "ro", DECIMAL_DIGITS),
                _var("Decimal digits 2", LEVEL_DECIMALS, 2, od.UNSIGNED8, "ro", DECIMAL_DIGITS),
            ],
            array=True,
        )
    )
    return d


def encode_level(level: float, channel: int) -> int:
    """m -> the INTEGER32 process value (um); refuses what does not fit."""
    lo, hi = LEVEL_RANGE
    if not (lo <= level <= hi):  # also false for NaN
        raise SensorError(f"level {channel} = {level!r} m: must be finite and in [{lo}, {hi}] m")
    return round(level * 10**DECIMAL_DIGITS)


def decode_level(value: int) -> float:
    return value / 10**DECIMAL_DIGITS


class SensorNode:
    """The sensor as a canopen `LocalNode`; `on_sync` samples the source and sends TPDO1 when
    OPERATIONAL and its transmission type says so (drivers/can/pdo/timing.py). Its clock: one
    cycle per SYNC, the communication cycle period 0x1006 if a master wrote it, else the cycle
    the rack passes."""

    def __init__(self, source: LevelSource, node_id: int = SENSOR_NODE_ID) -> None:
        self.source = source
        self.id = node_id
        self.node = canopen.LocalNode(node_id, sensor_object_dictionary(node_id))
        self._values = (0, 0)
        self.node.add_read_callback(self._on_read)
        self.node.add_write_callback(self._on_write)
        self._sync_count = 0
        self.clock = 0.0
        self._period_us = 0
        self._tpdo_clock = TpdoClock()
        self._codecs: dict[
            int, PdoCodec | None
        ] = {}  # per PDO map, rebuilt when the mapping is read

    def attach(self, network: canopen.Network) -> None:
        network.add_node(self.node)
        network.subscribe(0, self._on_nmt)
        self.node.nmt.send_command(0x81)
        self.node.nmt.send_command(0x80)

    def _on_nmt(self, can_id: int, data: bytearray, timestamp: float) -> None:
        if data[1] in (0, self.id) and data[0] == 0x01:
            self.node.tpdo.read()
            self._codecs.clear()
            self._tpdo_clock.reset()
        elif data[1] in (0, self.id) and data[0] in (0x81, 0x82):
            self.node.nmt.send_command(0x81)
            self.node.nmt.send_command(0x80)

    def _on_read(self, index: int, subindex: int, od: object) -> int | None:
        if index == LEVEL_PV and subindex in (1, 2):
            return self._values[subindex - 1]
        return None

    def _on_write(self, index: int, subindex: int, od: object, data: bytes) -> None:
        if index == 0x1800 and subindex == 2 and data[0] not in TPDO_TYPES:  # reserved, or RTR-only
            raise SdoAbortedError(0x06090030)
        if index == 0x1006:
            self._period_us = int.from_bytes(data[:4], "little")

    def on_sync(self, cycle_time: float = 0.0) -> None:
        """One SYNC: advance the clock (0x1006, else `cycle_time`), sample, send what is due."""
        self.clock += self._period_us * 1e-6 if self._period_us else cycle_time
        if self.node.nmt.state != "OPERATIONAL":
            return
        a, b = self.source.levels()
        self._values = (encode_level(a, 1), encode_level(b, 2))
        self._sync_count += 1
        maps = [m for m in self.node.tpdo.map.values() if m.enabled]
        for pdo_map in maps:
            write_mapped(
                pdo_map,
                codec_or_none(self._codecs, pdo_map),
                lambda i, s: self._on_read(i, s, None) or 0,
            )
        transmit_due(self._tpdo_clock, maps, self.clock, self._sync_count)
