"""Opening a CAN channel by name: 'vcan0' / 'can0' (SocketCAN), 'virtual' / 'virtual:NAME'
(in-process), or ws://HOST:PORT (a bridge to another process's bus: drivers/can/bus/bridge.py)."""

from __future__ import annotations

import socket
from typing import Any

import can

from drivers.base import DriverError


class ChannelError(DriverError):
    """The channel cannot be opened (no such interface, no SocketCAN on this kernel)."""


def is_virtual_channel(channel: str) -> bool:
    """vcan* (SocketCAN's virtual interface) or python-can's in-process 'virtual': no real drive
    can hear it."""
    return channel.startswith("vcan") or channel == "virtual" or channel.startswith("virtual:")


def is_python_virtual(channel: str) -> bool:
    """python-can's in-process bus ('virtual', 'virtual:NAME'): no kernel behind it, so no kernel
    timer either."""
    return channel == "virtual" or channel.startswith("virtual:")


def bus_kwargs(channel: str) -> dict[str, Any]:
    """python-can arguments for a channel name; 'virtual:NAME' keeps separate in-process buses
    apart."""
    if not channel:
        raise ChannelError("channel = '': must be 'vcanN', 'canN', 'virtual' or 'virtual:NAME'")
    if is_python_virtual(channel):
        return {"interface": "virtual", "channel": channel.partition(":")[2] or "pourbench"}
    from drivers.can.bus.bridge import is_bridge, parse_bridge

    if is_bridge(channel):
        parse_bridge(channel)  # BridgeError naming what is wrong
        return {"interface": "remote", "channel": channel}
    return {"interface": "socketcan", "channel": channel}


# a receive filter no frame of this bench matches (extended ID 0, exact): a send-only SocketCAN
# socket
_NOTHING = [{"can_id": 0, "can_mask": 0x1FFFFFFF, "extended": True}]


def open_bus(
    channel: str, *, receive_buffer: int | None = None, send_only: bool = False, **extra: Any
) -> can.BusABC:
    """`receive_buffer` (bytes) enlarges a SocketCAN socket's queue, for listeners that must not
    drop frames while busy (the bus log); python-can's virtual bus queues without bound anyway.
    `send_only`: a bus nobody reads (a SYNC timer's): it receives nothing (a kernel filter on
    SocketCAN, off the receivers on virtual)."""
    kwargs = bus_kwargs(channel) | extra
    try:
        if kwargs["interface"] == "virtual":
            from drivers.can.bus.virtual_bus import LeanVirtualBus

            bus = LeanVirtualBus(
                send_only=send_only, **{k: v for k, v in kwargs.items() if k != "interface"}
            )
        else:
            bus = can.Bus(**kwargs, **({"can_filters": _NOTHING} if send_only else {}))
    except (OSError, can.CanError, ValueError, ConnectionError) as exc:
        raise ChannelError(
            f"channel {channel!r}: cannot open {kwargs['interface']} bus: {exc}"
        ) from exc
    sock = getattr(bus, "socket", None)
    if receive_buffer and sock is not None:
        try:
            sock.setsockopt(
                socket.SOL_SOCKET, 33, receive_buffer
            )  # SO_RCVBUFFORCE (root: past rmem_max)
        except OSError:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, receive_buffer)
    return bus
