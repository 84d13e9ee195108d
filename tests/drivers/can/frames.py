"""Reading captured frames the way candump prints them, so assertions state exact bytes."""

from __future__ import annotations

from collections.abc import Iterable

import can


def text(msg: can.Message) -> str:
    """'601#2F60600008000000' (COB-ID in hex, data bytes in hex)."""
    return f"{msg.arbitration_id:03X}#{bytes(msg.data).hex().upper()}"


def texts(frames: Iterable[can.Message]) -> list[str]:
    return [text(m) for m in frames]


def index_of(frames: list[str], wanted: str, start: int = 0) -> int:
    """Position of the first frame equal to `wanted` at or after `start` (AssertionError naming
    it if none)."""
    for i in range(start, len(frames)):
        if frames[i] == wanted:
            return i
    raise AssertionError(f"frame {wanted} not found after position {start}")


def sdo_answer(frames: list[str], node: int, request_at: int) -> str:
    """The server's answer to the SDO request at `frames[request_at]`: the first response of
    `node` after it (a client has one transfer outstanding: CiA 301). Frames in send order
    (`Capture.drain`)."""
    for f in frames[request_at + 1 :]:
        if f.startswith(f"{0x580 + node:03X}#"):
            return f
    raise AssertionError(f"SDO request {frames[request_at]} has no answer after it")


def sdo_write(node: int, index: int, sub: int, value: int, size: int) -> str:
    """The expedited SDO download request: ccs 1, e = s = 1, n = 4 - size."""
    cmd = {1: 0x2F, 2: 0x2B, 4: 0x23}[size]
    body = value.to_bytes(size, "little", signed=value < 0).ljust(4, b"\0")
    head = f"{0x600 + node:03X}#{cmd:02X}"
    return f"{head}{index & 0xFF:02X}{index >> 8:02X}{sub:02X}{body.hex().upper()}"


def sdo_write_ok(node: int, index: int, sub: int) -> str:
    return f"{0x580 + node:03X}#60{index & 0xFF:02X}{index >> 8:02X}{sub:02X}00000000"


def sdo_read(node: int, index: int, sub: int) -> str:
    return f"{0x600 + node:03X}#40{index & 0xFF:02X}{index >> 8:02X}{sub:02X}00000000"


def rpdo1(node: int, cw: int, target: int) -> str:
    data = cw.to_bytes(2, "little") + target.to_bytes(4, "little", signed=True)
    return f"{0x200 + node:03X}#{data.hex().upper()}"


def cycles(frames: list[str]) -> list[list[str]]:
    """The frames split at every SYNC ('080#'): cycles[k] is what followed the k-th SYNC up to
    the next."""
    out: list[list[str]] = [[]]
    for f in frames:
        if f == "080#":
            out.append([])
        else:
            out[-1].append(f)
    return out[1:]
