"""The simulated nodes' heartbeat producers, kept by the SYNC as well as by their own timer.

canopen's NMT slave sends its heartbeat through `Network.send_periodic`, one timer thread per
node. In one process with the master's loop and the plant, a timer thread can wait for the
interpreter long after its period on a loaded host (seen: 400 ms, a 100 ms period, the master's
300 ms consumer time passed, a dry run failed for a node that was answering every SYNC). A real
drive's heartbeat does not depend on its host's scheduler. Here each producer also beats from the
rack's SYNC handling whenever its period has passed since its last frame: a node that answers SYNC
beats on time (within one cycle), a node that is silent (NMT stopped, or an injected heartbeat
loss downstream) stays silent, and between SYNCs (bring-up) the timer keeps it alone.
"""

from __future__ import annotations

import threading
import time

import can


class KeptHeartbeat:
    """canopen's `PeriodicMessageTask` interface (`update`, `stop`) on a timer thread of its own,
    plus `beat_if_due()` for the SYNC handler; one lock, so a beat never goes out twice."""

    def __init__(self, bus: can.BusABC, can_id: int, data: bytes, period: float) -> None:
        if not period > 0:
            raise ValueError(f"heartbeat period = {period!r} s: must be > 0")
        self.bus, self.period = bus, float(period)
        self.msg = can.Message(arbitration_id=can_id, data=bytes(data), is_extended_id=False)
        self._lock = threading.Lock()
        self._last = -float("inf")
        self._stop = threading.Event()
        self._thread = threading.Thread(
            target=self._run, name=f"heartbeat 0x{can_id:03X}", daemon=True
        )
        self._thread.start()

    def _send_locked(self, now: float) -> None:
        self._last = now
        try:
            self.bus.send(self.msg)
        except can.CanError:  # a bus going away under a closing rack
            pass

    def beat_if_due(self) -> None:
        """Send now if a period has passed since the last beat (called at every SYNC)."""
        with self._lock:
            now = time.monotonic()
            if not self._stop.is_set() and now - self._last >= self.period:
                self._send_locked(now)

    def _run(self) -> None:
        while not self._stop.is_set():
            self.beat_if_due()
            with self._lock:
                wait = self._last + self.period - time.monotonic()
            if self._stop.wait(max(wait, 0.0)):
                return

    def update(self, data: bytes) -> None:
        """The NMT state changed: the next beat carries it."""
        with self._lock:
            self.msg = can.Message(
                arbitration_id=self.msg.arbitration_id, data=bytes(data), is_extended_id=False
            )

    @property
    def stopped(self) -> bool:
        return self._stop.is_set()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not threading.current_thread():
            self._thread.join(1.0)
