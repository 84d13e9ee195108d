"""The bench's clock for the log of an unpaced run: the file shows the cycle that was planned, not
the host's speed.

An as-fast-as-possible dry run sends SYNC whenever the host is done with a cycle (every 1.4 ms for a
4 ms cycle on this machine, or slower on a loaded one). Stamped with wall time, its log shows a
cycle that was never planned to candump, cantools or a reviewer. Here SYNC k (k >= 1) is stamped at
the first SYNC's wall stamp + (k - 1) x cycle; the frames of cycle k (after SYNC k, before SYNC k+1)
keep their wall offset after SYNC k, compressed by FILL x cycle / (the cycle's wall duration) when
the host took longer than a cycle, so every frame stays before the next SYNC and the order of the
file is the order of the bus. Frames before the first SYNC (the bring-up) keep their wall stamps.
"""

from __future__ import annotations

import bisect

import can

from drivers.can.pdo.layout import SYNC_ID

#: a cycle that took longer than the bench cycle is compressed to this share of it
FILL = 0.999


class BenchClock:
    """Frames in wall order in (`take`), the same frames on the bench clock out, a cycle at a
    time."""

    def __init__(self, cycle: float) -> None:
        if not cycle > 0:
            raise ValueError(f"bench clock: cycle = {cycle!r} s: must be > 0")
        self.cycle = cycle
        self._held: list[can.Message] = []
        self._walls: list[
            float
        ] = []  # per SYNC: its wall stamp, its bench stamp, its cycle's compression
        self._benches: list[float] = []
        self._scales: list[float] = []

    def take(self, msg: can.Message) -> list[can.Message]:
        """One frame (wall order) -> the frames that can be written now, restamped."""
        if msg.arbitration_id != SYNC_ID or msg.is_error_frame or msg.is_remote_frame:
            if not self._walls:
                return [msg]
            self._held.append(msg)
            return []
        out = self._close_cycle(msg.timestamp)
        bench = (
            self._benches[0] + len(self._benches) * self.cycle if self._benches else msg.timestamp
        )
        self._walls.append(msg.timestamp)
        self._benches.append(bench)
        self._scales.append(1.0)
        msg.timestamp = bench
        return [*out, msg]

    def flush(self) -> list[can.Message]:
        """The frames after the last SYNC (at their wall offset after it), for the end of the
        log."""
        return self._close_cycle(None)

    def log_time(self, wall: float) -> float:
        """A wall time of the run (a fault's detection) on this log's clock."""
        k = bisect.bisect_right(self._walls, wall) - 1
        if k < 0:
            return wall
        return self._benches[k] + (wall - self._walls[k]) * self._scales[k]

    def _close_cycle(self, end_wall: float | None) -> list[can.Message]:
        if not self._walls:
            return []
        wall, bench = self._walls[-1], self._benches[-1]
        span = end_wall - wall if end_wall is not None else 0.0
        scale = min(1.0, FILL * self.cycle / span) if span > 0 else 1.0
        self._scales[-1] = scale
        out, self._held = self._held, []
        for m in out:
            m.timestamp = bench + (m.timestamp - wall) * scale
        return out
