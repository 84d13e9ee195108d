"""Real-time pacing of SYNC: on a wall-clock grid, with missed deadlines counted rather than
caught up."""

from __future__ import annotations

import time


class SyncPacer:
    """`wait()` returns at the next deadline of a `period` grid (sleep, then spin the last 1.5
    ms); a deadline passed by more than a period counts as missed and the grid moves on."""

    def __init__(self, period: float) -> None:
        self.period = period
        self.missed = 0
        self._deadline: float | None = None

    def wait(self) -> None:
        now = time.perf_counter()
        if self._deadline is None:
            self._deadline = now
            return
        self._deadline += self.period
        late = now - self._deadline
        if late > self.period:
            skipped = int(late // self.period)
            self.missed += skipped
            self._deadline += skipped * self.period
            return
        while (left := self._deadline - time.perf_counter()) > 0:
            time.sleep(left - 1.5e-3 if left > 2e-3 else 0)
