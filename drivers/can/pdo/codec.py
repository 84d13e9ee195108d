"""A PDO's mapped values packed and unpacked as one struct, where canopen encodes them variable by
variable.

canopen's `PdoVariable.raw` decodes or encodes one object per call and formats a debug line each
time (its getter builds the f-string, `pretty_index` included, even with debug logging off). With
six drives, a sensor and the master in one process that was ~20 % of a cycle's CPU (yappi,
`benchmarks/can_cycle.py fast`). The codec is built from canopen's own map (each variable's bit
offset, length and data type), writes into and reads from the map's own `data`, and the frame still
goes out through `PdoMap.transmit`. A map it cannot pack as whole bytes of struct types (bit fields,
24/40/48/56-bit integers, strings) gets no codec: `PdoCodec.of` returns None and the caller keeps
canopen's per-variable path.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence

from canopen.objectdictionary import INTEGER_TYPES, ODVariable
from canopen.pdo import PdoMap


class PdoCodec:
    """`unpack(data)` -> the mapped values in map order; `pack_into(pdo_map, values)` -> the
    map's data."""

    def __init__(self, keys: Sequence[tuple[int, int]], fmt: str, integer: Sequence[bool]) -> None:
        self.keys = tuple(keys)  # (index, subindex) per mapped variable, in map order
        self.indices = tuple(k[0] for k in self.keys)
        self._struct = struct.Struct(fmt)
        self._integer = tuple(integer)
        self.size = self._struct.size

    @classmethod
    def of(cls, pdo_map: PdoMap) -> PdoCodec | None:
        fmt, pos, keys, integer = "<", 0, [], []
        for var in pdo_map.map:
            byte, bit = divmod(var.offset, 8)
            st = ODVariable.STRUCT_TYPES.get(var.od.data_type)
            if bit or not isinstance(st, struct.Struct) or var.length != 8 * st.size or byte < pos:
                return None
            fmt += "x" * (byte - pos) + st.format.lstrip("<")
            pos = byte + st.size
            keys.append((var.index, var.subindex))
            integer.append(var.od.data_type in INTEGER_TYPES)
        fmt += "x" * (len(pdo_map.data) - pos)
        return cls(keys, fmt, integer) if keys else None

    def unpack(self, data: bytes | bytearray) -> tuple:
        """The values of a received frame; struct.error if the frame is shorter than the mapping
        (the caller falls back on canopen, which names it)."""
        return self._struct.unpack_from(data)

    def pack_into(self, pdo_map: PdoMap, values: Sequence) -> None:
        """As `var.raw = value` for every variable: integer types take int(value); a value that
        does not fit raises ValueError, as canopen's `encode_raw` does."""
        vals = [int(v) if i else v for v, i in zip(values, self._integer, strict=True)]
        try:
            self._struct.pack_into(pdo_map.data, 0, *vals)
        except struct.error as exc:
            raise ValueError(
                f"PDO 0x{pdo_map.cob_id:03X}: {vals} do not fit the mapping {self.keys}: {exc}"
            ) from exc
        pdo_map.update()  # as canopen's set_data: a periodic transmit task sends the new data

    def values_by_index(self, pdo_map: PdoMap, values: dict[int, int]) -> list:
        """The map's values with those of `values` (by object index) replaced: what `pack_into`
        takes when a caller sets some of the mapped objects and leaves the others as they are."""
        current = self._struct.unpack_from(pdo_map.data)
        return [values.get(i, v) for i, v in zip(self.indices, current, strict=True)]


def codec_or_none(cache: dict[int, PdoCodec | None], pdo_map: PdoMap) -> PdoCodec | None:
    """The codec of `pdo_map` from `cache` (built on first use; clear the cache when the mappings
    are read again)."""
    key = id(pdo_map)
    if key not in cache:
        cache[key] = PdoCodec.of(pdo_map)
    return cache[key]


def read_mapped(pdo_map: PdoMap, codec: PdoCodec | None) -> list[tuple[int, object]]:
    """(object index, value) of every variable of a received map, in map order: one unpack by the
    codec, or canopen's per-variable path without one or for a frame shorter than its mapping
    (canopen then names it)."""
    if codec is not None and len(pdo_map.data) >= codec.size:
        return list(zip(codec.indices, codec.unpack(pdo_map.data), strict=True))
    return [(var.index, var.raw) for var in pdo_map.map]


def write_mapped(
    pdo_map: PdoMap, codec: PdoCodec | None, value_of: Callable[[int, int], object]
) -> None:
    """Every variable of `pdo_map` set to `value_of(index, subindex)`: one pack by the codec, or
    canopen's per-variable path without one."""
    if codec is None:
        for var in pdo_map.map:
            var.raw = value_of(var.index, var.subindex)
    else:
        codec.pack_into(pdo_map, [value_of(i, s) for i, s in codec.keys])


def cache_tpdo_values(node, pdo_map: PdoMap) -> None:
    """canopen's `BaseNode402` keeps the last value of every TPDO object in `node.tpdo_values`
    through a per-variable callback; swap it, in place (callbacks keep their order), for one that
    unpacks the frame once. Same dict, same values; a frame shorter than its mapping takes
    canopen's per-variable path, which names it."""
    codec = PdoCodec.of(pdo_map)
    original = node.on_TPDOs_update_callback
    if codec is None or original not in pdo_map.callbacks:
        return

    def update(mapobject: PdoMap) -> None:
        node.tpdo_values.update(read_mapped(mapobject, codec))

    pdo_map.callbacks[pdo_map.callbacks.index(original)] = update
