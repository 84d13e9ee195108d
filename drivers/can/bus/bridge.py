"""The bus across processes: python-can's `virtual` bus lives inside one process, so drives
simulated here are out of reach of a master in another process unless a kernel carries the frames
(vcan). The bridge serves this process's virtual bus over a WebSocket with python-can-remote (by
canopen's author): every client that connects, `can.Bus("ws://HOST:PORT/", interface="remote")`,
gets a bus of its own on the same virtual channel, so its frames reach the simulated drives and
theirs reach it.

It listens on 127.0.0.1 unless the address names another host: an address other than loopback
lets anyone who reaches it send frames to the simulated drives and read the whole bus.
"""

from __future__ import annotations

import ipaddress
import logging
import os
import threading
import time
from dataclasses import dataclass
from urllib.parse import urlsplit

from drivers.base import DriverError

SCHEMES = ("ws", "wss")
_ids = iter(range(1, 1 << 30))


class BridgeError(DriverError):
    """A bridge address that cannot be served or reached."""


def is_bridge(channel: str) -> bool:
    """A channel that names a bridge: ws://HOST:PORT[/]."""
    return urlsplit(channel).scheme in SCHEMES


@dataclass(frozen=True)
class BridgeAddress:
    host: str
    port: int  # 0: any free port (serving only)

    @property
    def loopback(self) -> bool:
        try:
            return ipaddress.ip_address(self.host).is_loopback
        except ValueError:
            return self.host == "localhost"

    def url(self, port: int | None = None) -> str:
        return f"ws://{self.host}:{self.port if port is None else port}/"


def parse_bridge(channel: str, *, serving: bool = False) -> BridgeAddress:
    """ws://HOST:PORT[/] -> its host and port; `BridgeError` naming what is wrong."""
    parts = urlsplit(channel)
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme != "ws":
        raise BridgeError(f"--channel {channel}: a bridge is ws://HOST:PORT (wss is not served)")
    if not parts.hostname or port is None or (port == 0 and not serving):
        need = "0 (any free port) to " if serving else ""
        raise BridgeError(
            f"--channel {channel}: a bridge is ws://HOST:PORT with a port {need}in 1..65535"
        )
    if parts.path not in ("", "/") or parts.query:
        raise BridgeError(f"--channel {channel}: a bridge address has no path or query")
    return BridgeAddress(parts.hostname, port)


class Bridge:
    """The bridge server in this process, on its own virtual channel (`local_channel`: the
    simulated drives' bus); `url` is the address clients connect to."""

    def __init__(self, channel: str) -> None:
        from can_remote.server import RemoteServer

        address = parse_bridge(channel, serving=True)
        name = f"bridge-{os.getpid()}-{next(_ids)}"
        self.local_channel = f"virtual:{name}"
        logging.getLogger("can_remote").setLevel(logging.WARNING)
        try:
            self._server = RemoteServer(
                address.host, address.port, interface="virtual", channel=name
            )
        except OSError as exc:
            raise BridgeError(f"--channel {channel}: cannot listen there: {exc.strerror}") from None
        host, port = self._server.server_address[:2]
        self.address = BridgeAddress(str(host), int(port))
        self.url = self.address.url()
        self._thread = threading.Thread(
            target=self._server.serve_forever, name=f"bus bridge {self.url}", daemon=True
        )
        self._thread.start()

    @property
    def clients(self) -> int:
        return len(self._server.clients)

    def close(self, linger: float = 0.0) -> None:
        """Stop serving and close the listening socket (no listener is left). `linger` s: the
        clients still connected are given that long to leave first (closing under a client cuts
        its connection mid-frame, and its own close then fails)."""
        leave_by = time.monotonic() + linger
        while self.clients and time.monotonic() < leave_by:
            time.sleep(0.02)
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(2.0)


def far_end(channel: str, timeout: float = 2.0) -> str:
    """What a bridge serves (its python-can channel info), asked once; `BridgeError` within
    `timeout` when nothing answers there."""
    import socket

    address = parse_bridge(channel)
    try:
        with socket.create_connection((address.host, address.port), timeout=timeout):
            pass
    except OSError as exc:
        raise BridgeError(
            f"--channel {channel}: no bridge answers there ({exc.strerror or exc}); serve the "
            f"simulated drives on it with `bench drives --channel {channel} --scenario NAME`"
        ) from None
    import can

    bus = can.Bus(channel, interface="remote")
    try:
        return str(bus.channel_info)
    finally:
        bus.shutdown()
