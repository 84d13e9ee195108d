"""Facts of real SocketCAN on vcan0 (kernel CAN_RAW / CAN_BCM through python-can's socketcan bus).

These run wherever vcan0 exists: in the qemu guest of tests/vcan/guest.py, or natively on a
machine with `ip link add dev vcan0 type vcan`. Each test opens its own sockets, so frames of
one test never reach another.
"""

from __future__ import annotations

import json
import os
import re
import socket
import time
from pathlib import Path

import can
import pytest

pytestmark = pytest.mark.vcan

CHANNEL = "vcan0"


@pytest.fixture
def open_bus():
    buses: list[can.BusABC] = []

    def make(**kwargs) -> can.BusABC:
        bus = can.Bus(interface="socketcan", channel=CHANNEL, **kwargs)
        buses.append(bus)
        return bus

    yield make
    for bus in buses:
        bus.shutdown()


def drain(bus: can.BusABC, timeout: float = 0.2) -> list[can.Message]:
    out = []
    while (msg := bus.recv(timeout)) is not None:
        out.append(msg)
    return out


@pytest.mark.parametrize(
    ("arbitration_id", "extended", "data"),
    [(0x123, False, b"\xde\xad\xbe\xef"), (0x1ABCDEF0, True, bytes(range(8))), (0x7FF, False, b"")],
    ids=["std-4", "ext-8", "std-0"],
)
def test_frame_round_trips_between_two_sockets(open_bus, arbitration_id, extended, data):
    tx, rx = open_bus(), open_bus()
    before = time.time()
    tx.send(can.Message(arbitration_id=arbitration_id, is_extended_id=extended, data=data))
    msg = rx.recv(2.0)
    assert msg is not None, "frame sent on vcan0 never arrived on a second socket"
    assert (msg.arbitration_id, msg.is_extended_id, msg.dlc, bytes(msg.data)) == (
        arbitration_id,
        extended,
        len(data),
        data,
    )
    assert not (msg.is_fd or msg.is_remote_frame or msg.is_error_frame)
    assert msg.channel == CHANNEL
    assert (
        before - 0.5 <= msg.timestamp <= time.time() + 0.5
    )  # kernel receive timestamp (SO_TIMESTAMPNS)


def test_remote_frame_keeps_dlc_without_data(open_bus):
    tx, rx = open_bus(), open_bus()
    tx.send(can.Message(arbitration_id=0x601, is_extended_id=False, is_remote_frame=True, dlc=4))
    msg = rx.recv(2.0)
    assert msg is not None and msg.is_remote_frame
    assert (msg.arbitration_id, msg.dlc, bytes(msg.data)) == (0x601, 4, b"")


def test_own_frames_only_come_back_when_asked(open_bus):
    quiet, echoing, rx = open_bus(), open_bus(receive_own_messages=True), open_bus()
    quiet.send(can.Message(arbitration_id=0x10, is_extended_id=False, data=b"\x01"))
    echoing.send(can.Message(arbitration_id=0x11, is_extended_id=False, data=b"\x02"))
    assert [m.arbitration_id for m in drain(rx)] == [0x10, 0x11]
    assert [m.arbitration_id for m in drain(quiet)] == [
        0x11
    ]  # the other socket's frame, not its own
    assert [m.arbitration_id for m in drain(echoing)] == [0x10, 0x11]  # its own 0x11 too


def test_receive_filters_are_applied_in_the_kernel(open_bus):
    tx = open_bus()
    rx = open_bus(can_filters=[{"can_id": 0x100, "can_mask": 0x7F0, "extended": False}])
    assert rx._is_filtered, "python-can fell back to software filtering: CAN_RAW_FILTER was refused"
    for arb, ext in [(0x105, False), (0x205, False), (0x105, True), (0x10F, False)]:
        tx.send(can.Message(arbitration_id=arb, is_extended_id=ext, data=b"\x00"))
    time.sleep(0.2)
    # Read the raw socket itself, bypassing python-can: only what the kernel let through is queued.
    rx.socket.setblocking(False)
    ids = []
    while True:
        try:
            frame = rx.socket.recv(72)
        except BlockingIOError:
            break
        can_id = int.from_bytes(frame[:4], "little")
        ids.append((can_id & socket.CAN_EFF_MASK, bool(can_id & socket.CAN_EFF_FLAG)))
    assert ids == [(0x105, False), (0x10F, False)]


def test_can_fd_frames_reach_only_fd_sockets(open_bus):
    fd_tx, fd_rx, classic = open_bus(fd=True), open_bus(fd=True), open_bus()
    payload = bytes(range(64))
    fd_tx.send(
        can.Message(
            arbitration_id=0x321,
            is_extended_id=False,
            is_fd=True,
            bitrate_switch=True,
            data=payload,
        )
    )
    msg = fd_rx.recv(2.0)
    assert msg is not None and msg.is_fd and msg.bitrate_switch
    assert (msg.dlc, bytes(msg.data)) == (64, payload)
    assert classic.recv(0.3) is None, "a socket without CAN_RAW_FD_FRAMES must not see FD frames"
    assert int(Path(f"/sys/class/net/{CHANNEL}/mtu").read_text()) == 72  # CANFD_MTU
    with pytest.raises(can.CanOperationError):
        classic.send(
            can.Message(arbitration_id=0x321, is_extended_id=False, is_fd=True, data=payload)
        )


def test_error_frames_reach_only_sockets_with_an_error_mask(open_bus):
    tx, rx = open_bus(), open_bus()  # python-can sets CAN_RAW_ERR_FILTER to all classes
    plain = socket.socket(
        socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW
    )  # no error mask: default 0
    plain.bind((CHANNEL,))
    plain.settimeout(0.3)
    try:
        tx.send(
            can.Message(
                is_error_frame=True, arbitration_id=0x040, is_extended_id=False, data=bytes(8)
            )
        )
        msg = rx.recv(2.0)
        assert (
            msg is not None and msg.is_error_frame and msg.arbitration_id == 0x040
        )  # CAN_ERR_BUSOFF
        with pytest.raises(TimeoutError):
            plain.recv(16)
        quiet = open_bus(ignore_rx_error_frames=True)
        tx.send(
            can.Message(
                is_error_frame=True, arbitration_id=0x040, is_extended_id=False, data=bytes(8)
            )
        )
        assert quiet.recv(0.3) is None
    finally:
        plain.close()


def test_periodic_send_uses_the_kernel_broadcast_manager(open_bus):
    tx, rx = open_bus(), open_bus()
    task = tx.send_periodic(
        can.Message(arbitration_id=0x700, is_extended_id=False, data=b"\x05"), 0.01
    )
    try:
        assert type(task).__name__ == "CyclicSendTask" and task.bcm_socket.type == socket.SOCK_DGRAM
        time.sleep(0.3)
    finally:
        task.stop()
    got = drain(rx, 0.1)
    assert len(got) >= 10 and {m.arbitration_id for m in got} == {0x700}
    assert drain(rx, 0.2) == [], "frames kept coming after the BCM task was stopped"


def _candump_frames() -> list[can.Message]:
    return [
        can.Message(arbitration_id=0x080, is_extended_id=False, data=b""),
        can.Message(
            arbitration_id=0x181, is_extended_id=False, data=bytes([0x37, 0x06, 0x10, 0x27, 0, 0])
        ),
        can.Message(arbitration_id=0x18FF50E5, is_extended_id=True, data=bytes(range(8))),
        can.Message(arbitration_id=0x601, is_extended_id=False, is_remote_frame=True, dlc=8),
        can.Message(
            arbitration_id=0x123,
            is_extended_id=False,
            is_fd=True,
            bitrate_switch=True,
            data=bytes(range(12)),
        ),
    ]


def _frame_record(msg: can.Message) -> dict:
    # python-can's candump writer puts no length after "#R", so a remote frame's DLC is not kept.
    return {
        "id": msg.arbitration_id,
        "ext": msg.is_extended_id,
        "rtr": msg.is_remote_frame,
        "fd": msg.is_fd,
        "brs": msg.bitrate_switch,
        "dlc": None if msg.is_remote_frame else msg.dlc,
        "data": bytes(msg.data).hex(),
    }


# (timestamp) vcan0 ID#DATA | ID#R | ID##<flags>DATA, then the direction (R/T) python-can appends.
CANDUMP_LINE = re.compile(
    r"^\(\d+\.\d{6}\) vcan0 [0-9A-F]{3}(?:[0-9A-F]{5})?#(?:R|#[0-9A-F]+|[0-9A-F]*)(?: [RT])?$"
)


def check_candump_log(log: Path, expected: list[dict]) -> None:
    """A candump -L file written on vcan0 parses back (python-can's reader) to `expected`."""
    lines = log.read_text().splitlines()
    assert lines and all(CANDUMP_LINE.match(ln) for ln in lines), lines
    got = [_frame_record(m) for m in can.LogReader(str(log))]
    assert got == expected
    stamps = [float(ln[1 : ln.index(")")]) for ln in lines]
    assert stamps == sorted(stamps)


def test_candump_log_of_received_frames(open_bus, tmp_path):
    """Log what a second socket receives with can.Logger (candump -L format). In the guest the log
    goes to the results share and tests/vcan/test_guest.py checks it again on the host."""
    out = Path(os.environ.get("VCAN_RESULTS_DIR") or tmp_path)
    tx, rx = open_bus(fd=True), open_bus(fd=True)
    frames = _candump_frames()
    logger = can.Logger(str(out / "candump-vcan0.log"))
    try:
        for frame in frames:
            tx.send(frame)
            msg = rx.recv(2.0)
            assert msg is not None
            logger(msg)
    finally:
        logger.stop()
    expected = [_frame_record(m) for m in frames]
    (out / "candump-vcan0.json").write_text(json.dumps(expected, indent=1) + "\n")
    check_candump_log(out / "candump-vcan0.log", expected)
