"""Recording the whole bus: a listening socket of its own on the channel, every frame to a log file.

The writer is python-can's (`can.Logger` picks it by extension: .log candump format via
`CanutilsLogWriter`, .asc, .blf, .csv). A separate bus instance sees every node's frames, the
master's too (SocketCAN delivers other sockets' frames; python-can's virtual bus copies each frame
to every other instance on the channel).
"""

from __future__ import annotations

import heapq
import itertools
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import can

from drivers.can.bus.bench_clock import BenchClock
from drivers.can.bus.channel import open_bus

#: s a frame is held before it is written, so that frames reach the file in the order of their
#: timestamps
REORDER_WINDOW = 0.25


class BusLog:
    """Start before the bring-up so the log holds it; `stop()` drains what is queued, then closes
    the file.

    Frames are written in the order of their timestamps (send order: SocketCAN stamps a frame in its
    sender's context, python-can's virtual bus in `send`), not of their arrival at this socket: two
    senders (the master, the drives' thread) can be preempted between stamping a frame and queueing
    it, and a frame then arrives up to a GIL switch later than a newer one. A reorder buffer of
    `REORDER_WINDOW` s puts them back in order; equal stamps keep their arrival order.

    `bench_cycle` (an unpaced run): the file is stamped on the bench's clock
    (`drivers.can.bus.bench_clock`), so the log shows the planned cycle; the run's bus layout
    says so (`paced` false)."""

    def __init__(self, channel: str, path: str | Path, bench_cycle: float | None = None) -> None:
        self.path = Path(path)
        self.bench = BenchClock(bench_cycle) if bench_cycle is not None else None
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._bus = open_bus(channel, receive_buffer=8 << 20)
        self._writer = can.Logger(str(self.path))
        self.count = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(
            target=self._run, name=f"bus-log {self.path.name}", daemon=True
        )
        self._thread.start()

    @classmethod
    def for_run(cls, channel: str, path: str | Path, cycle_time: float, realtime: bool) -> BusLog:
        """A run's log: wall time for a paced (real-time) run, the bench clock of its cycle
        otherwise."""
        return cls(channel, path, bench_cycle=None if realtime else cycle_time)

    def _run(self) -> None:
        deadline = None
        held: list[tuple[float, int, can.Message]] = []
        arrivals = itertools.count()
        try:
            while True:
                msg = self._bus.recv(0.05)
                if msg is not None:
                    heapq.heappush(held, (msg.timestamp, next(arrivals), msg))
                    newest = msg.timestamp
                    while held and held[0][0] < newest - REORDER_WINDOW:
                        self._write(heapq.heappop(held)[2])
                if self._stop.is_set():
                    deadline = deadline or time.monotonic() + 0.5
                    if msg is None or time.monotonic() > deadline:
                        return  # stop asked: what was queued is written (a busy bus gets 0.5 s)
        finally:
            while held:
                self._write(heapq.heappop(held)[2])
            for m in self.bench.flush() if self.bench is not None else ():
                self._emit(m)

    def _write(self, msg: can.Message) -> None:
        """A frame in wall-stamp order: onto the bench clock if the log keeps one, then to the
        file."""
        for m in self.bench.take(msg) if self.bench is not None else (msg,):
            self._emit(m)

    def _emit(self, msg: can.Message) -> None:
        self._writer.on_message_received(msg)
        self.count += 1

    def log_time(self, wall: float) -> float:
        """A wall time (`time.time()`) of the run on this log's clock (complete after `stop()`)."""
        return wall if self.bench is None else self.bench.log_time(wall)

    def stop(self) -> None:
        if self._stop.is_set():
            return
        self._stop.set()
        self._thread.join(5.0)
        self._writer.stop()
        self._bus.shutdown()

    def __enter__(self) -> BusLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def read_log(path: str | Path) -> Iterator[can.Message]:
    """Frames of a log in recorded order (any format python-can reads: .log, .asc, .blf, .csv)."""
    yield from can.LogReader(str(path))
