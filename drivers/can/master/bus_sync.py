"""SYNC on the bus's own timer, and the master's cycle run on each SYNC it receives (real time on
SocketCAN).

The timer is python-can's `send_periodic` on a send-only bus: on SocketCAN a CAN_BCM socket, so the
kernel's broadcast manager sends SYNC whatever the Python process is doing (what canopen's
`SyncProducer.start(period)` would do); on `virtual`, python-can's timer thread. The master then
only has to place the RPDOs of cycle k before SYNC k+1: a cycle whose RPDOs go out after it is
counted at the SYNCs it missed (`late`), and SYNCs that came and went while the master was busy are
`skipped` (the drives stepped on them: the bench clock counts them).
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import can

from drivers.base import DriverError
from drivers.can.bus.channel import open_bus
from drivers.can.pdo.layout import SYNC_ID


class BusTimedSync:
    """`on_frame` is subscribed to SYNC on the master's network (its notifier thread, in bus
    order); `on_sync` (called under `cond`, with the frame's timestamp) opens the master's window
    for the cycle's TPDOs."""

    def __init__(
        self,
        channel: str,
        period: float,
        cond: threading.Condition,
        on_sync: Callable[[float], None],
    ) -> None:
        self.channel, self.period = channel, period
        self._cond, self._on_sync = cond, on_sync
        self.received = 0  # SYNCs received
        self.stamps: list[float] = []  # ... their receive timestamps (SocketCAN: the kernel's)
        self.handled = 0  # the last SYNC the cycle has handled
        self.late: list[int] = []  # SYNCs before which the cycle's RPDOs did not come
        self.skipped = 0  # SYNCs that came and went while the master was busy
        self._bus: can.BusABC | None = None
        self._task = None

    def on_frame(self, can_id: int, data: bytearray, timestamp: float) -> None:
        with self._cond:
            self.received += 1
            self.stamps.append(timestamp)
            self._on_sync(timestamp)
            self._cond.notify_all()

    def wait_next(self, timeout: float) -> None:
        """Start the timer (first call), then wait for the SYNC after the last one handled."""
        if self._task is None:
            self._bus = open_bus(self.channel, send_only=True)
            self._task = self._bus.send_periodic(
                can.Message(arbitration_id=SYNC_ID, data=b"", is_extended_id=False), self.period
            )
        wait = max(timeout, 3 * self.period)
        with self._cond:
            want = self.handled + 1
            if not self._cond.wait_for(lambda: self.received >= want, wait):
                raise DriverError(
                    f"SYNC {want}: the bus's timer ({self.name()}) sent no SYNC within {wait} s"
                )
            self.skipped += self.received - want  # those before the newest: never handled
            self.handled = self.received

    def settle(self) -> int:
        """After the cycle's TPDO wait: a SYNC that came during it is skipped too. The bus's SYNC
        count."""
        with self._cond:
            self.skipped += self.received - self.handled
            self.handled = self.received
            return self.handled

    def rpdos_sent(self) -> None:
        """The cycle's RPDOs are going out: if the next SYNC is on the bus already they act a
        cycle late, and every SYNC since had no fresh RPDO."""
        if (n := self.received) > self.handled:
            self.late.extend(range(self.handled + 1, n + 1))

    def name(self) -> str:
        if self._task is None:
            return "bus timer (not started)"
        cls = type(self._task)
        kind = "kernel broadcast manager" if "socketcan" in cls.__module__ else "python-can thread"
        return f"{kind} ({cls.__module__}.{cls.__qualname__})"

    def stop(self) -> None:
        if self._task is not None:
            self._task.stop()
        if self._bus is not None:
            self._bus.shutdown()
