"""The whole-frame PDO codec against canopen's own per-variable encoding, and the lean virtual
bus against python-can's: the same bytes, the same values, the same frames."""

from __future__ import annotations

import struct

import can
import canopen
import numpy as np
import pytest
from can.interfaces.virtual import VirtualBus
from canopen.objectdictionary import ODVariable
from canopen.profiles.p402 import BaseNode402

from drivers.can.bus.virtual_bus import LeanVirtualBus
from drivers.can.devices.drive import DriveNode
from drivers.can.files.eds import load_eds
from drivers.can.pdo.codec import PdoCodec, cache_tpdo_values


def _drive_maps() -> list[canopen.pdo.PdoMap]:
    """The shipped EDS's enabled PDO maps of a simulated drive, as it reads them at NMT start."""
    net = canopen.Network()
    drive = DriveNode(1)
    net.add_node(drive.node)
    drive.node.tpdo.read()
    drive.node.rpdo.read()
    return [m for m in [*drive.node.tpdo.map.values(), *drive.node.rpdo.map.values()] if m.enabled]


def _random_values(pdo_map, rng) -> list[int]:
    out = []
    for var in pdo_map.map:
        bits = 8 * ODVariable.STRUCT_TYPES[var.od.data_type].size
        signed = ODVariable.STRUCT_TYPES[var.od.data_type].format.lstrip("<").islower()
        lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
        out.append(int(rng.integers(lo, hi, endpoint=True)))
    return out


def test_the_codec_packs_and_unpacks_the_bytes_canopen_does() -> None:
    rng = np.random.default_rng(7)
    maps = _drive_maps()
    assert {len(m.map) for m in maps} == {2, 3}  # TPDO1 carries 0x6061, an INTEGER8, after 6 bytes
    for pdo_map in maps:
        codec = PdoCodec.of(pdo_map)
        assert codec is not None and codec.size == len(pdo_map.data)
        for _ in range(200):
            values = _random_values(pdo_map, rng)
            for var, v in zip(pdo_map.map, values, strict=True):
                var.raw = v  # canopen, one variable at a time
            by_canopen = bytes(pdo_map.data)
            pdo_map.data[:] = bytes(len(pdo_map.data))
            codec.pack_into(pdo_map, values)
            assert bytes(pdo_map.data) == by_canopen
            assert list(codec.unpack(pdo_map.data)) == [var.raw for var in pdo_map.map] == values


def test_a_value_outside_its_type_is_refused_as_canopen_refuses_it() -> None:
    tpdo1 = _drive_maps()[0]
    codec = PdoCodec.of(tpdo1)
    with pytest.raises(ValueError, match="do not fit"):
        codec.pack_into(tpdo1, [0x1_0000, 0, 0])  # the statusword is UNSIGNED16
    with pytest.raises(ValueError):
        tpdo1.map[0].raw = 0x1_0000


def test_values_by_index_keeps_the_objects_not_given() -> None:
    rpdo1 = _drive_maps()[-1]
    codec = PdoCodec.of(rpdo1)
    codec.pack_into(rpdo1, [0x0F, -123456])
    codec.pack_into(rpdo1, codec.values_by_index(rpdo1, {0x607A: 98765}))
    assert codec.unpack(rpdo1.data) == (0x0F, 98765)


def test_a_map_that_is_not_whole_struct_bytes_gets_no_codec() -> None:
    tpdo1 = _drive_maps()[0]
    tpdo1.map[2].length = 4  # a 4-bit field: canopen's bit path, not the codec's
    assert PdoCodec.of(tpdo1) is None
    net = canopen.Network()
    drive = DriveNode(2)
    net.add_node(drive.node)
    drive.node.tpdo.read()
    odd = drive.node.tpdo[1]
    odd.map[1].offset = 20  # not on a byte boundary
    assert PdoCodec.of(odd) is None


def test_the_tpdo_cache_holds_what_base_node_402_would_hold() -> None:
    rng = np.random.default_rng(3)
    ours, theirs = (BaseNode402(1, load_eds(None, 1)) for _ in range(2))
    for node in (ours, theirs):
        canopen.Network().add_node(node)
        for pdo_map, src in zip(list(node.tpdo.map.values())[:2], _drive_maps()[:2], strict=True):
            pdo_map.map.clear()
            for var in src.map:
                pdo_map.add_variable(var.index, var.subindex)
            pdo_map.enabled = True
        node._init_tpdo_values()  # what setup_pdos does: canopen's per-variable callback
    for pdo_map in ours.tpdo.map.values():
        if pdo_map.enabled:
            cache_tpdo_values(ours, pdo_map)
            assert ours.on_TPDOs_update_callback not in pdo_map.callbacks
    for _ in range(100):
        for k in (1, 2):
            values = _random_values(ours.tpdo[k], rng)
            frame = bytearray(struct.pack(PdoCodec.of(ours.tpdo[k])._struct.format, *values))
            for node in (ours, theirs):
                node.tpdo[k].on_message(node.tpdo[k].cob_id, bytearray(frame), 0.0)
        assert ours.tpdo_values == theirs.tpdo_values
    short = bytearray(3)  # shorter than TPDO1: canopen's callback names it
    with pytest.raises(Exception) as ours_error:
        ours.tpdo[1].on_message(ours.tpdo[1].cob_id, short, 0.0)
    with pytest.raises(Exception) as theirs_error:
        theirs.tpdo[1].on_message(theirs.tpdo[1].cob_id, short, 0.0)
    assert type(ours_error.value) is type(theirs_error.value)


@pytest.mark.parametrize("sender", ["lean", "plain"])
def test_the_lean_virtual_bus_delivers_what_python_cans_does(sender: str) -> None:
    channel = f"codec-test-{sender}"
    lean, plain, other = (
        LeanVirtualBus(channel=channel),
        VirtualBus(channel=channel),
        VirtualBus(channel=channel),
    )
    try:
        src = lean if sender == "lean" else plain
        msg = can.Message(
            arbitration_id=0x181,
            data=bytearray(b"\x37\x12\x00\x01\x02\x03\x08"),
            is_extended_id=False,
        )
        src.send(msg)
        receivers = [b for b in (lean, plain, other) if b is not src]
        got = [b.recv(1.0) for b in receivers]
        assert src.recv(0.05) is None  # no own messages, as python-can's default
        for m in got:
            assert m.arbitration_id == 0x181 and bytes(m.data) == bytes(msg.data) and m.dlc == 7
            assert m.is_rx and m.channel == channel and not m.is_extended_id
        assert got[0].timestamp == got[1].timestamp
        got[0].data[0] = 0xFF  # every receiver has its own bytes, the sender too
        assert got[1].data[0] == 0x37 and msg.data[0] == 0x37
    finally:
        for b in (lean, plain, other):
            b.shutdown()
