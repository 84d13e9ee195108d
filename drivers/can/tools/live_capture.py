"""`bench review --live CHANNEL`: what crosses a bus that another process drives, captured as it
happens, then reviewed like any log.

The capture only listens: it sends nothing, so it needs no `--hardware` on a real channel. Every
frame goes into a candump log with the stamps the channel gives it (wall clock). It ends when the
master has stopped the drives (an NMT stop after SYNC began, then no SYNC for `DRAIN_S`: a master
that stops one node and goes on is still listened to), when the channel closes (the bridge's
server went away), after `duration` s, or on Ctrl-C. The review then runs on that log, and the log
stays beside the review's folder.

The time of a CSP stream is its SYNC count: a drive interpolates one cycle per SYNC whenever the
SYNC comes. A master that is not paced (a dry run as fast as the host and the bridge let it) sends
SYNC at whatever wall time it gets to, and a log on wall time would put the plan's cycle on the
wrong clock. Where the capture knows the planned cycle, the log is stamped on the SYNC clock of
that cycle as the frames come (`drivers.can.bus.bench_clock`, as the master's own log of an unpaced
run is); the wall stamps go into `bus.wall.log` beside it (SYNC jitter, for a paced master).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from drivers.can.pdo.layout import NMT_ID, SYNC_ID

NMT_STOP = 0x02
DRAIN_S = 0.3  # after the stop: the frames still on their way
PROGRESS_S = 1.0


class LiveCaptureError(ValueError):
    """A channel the capture cannot listen on (one line: the channel and why)."""


@dataclass(frozen=True)
class Capture:
    path: Path
    frames: int
    syncs: int
    ended_by: str  # "nmt stop" | "channel closed" | "duration" | "interrupt"
    wall_path: Path | None = None  # the wall-stamped capture, where `path` is on the SYNC clock
    wall_period: float | None = None  # s: the median SYNC period on the wall

    def clock_note(self, cycle: float) -> str | None:
        """What the SYNC clock did to the stamps, in a line (None: wall stamps as captured)."""
        if self.wall_path is None:
            return None
        median = "-" if self.wall_period is None else f"{self.wall_period * 1e3:.3g} ms"
        return (
            f"the log is on the SYNC clock of the planned {cycle * 1e3:g} ms cycle (SYNC every "
            f"{median} of wall time, median); the wall-stamped capture is {self.wall_path.name}"
        )


def check_live_channel(channel: str) -> None:
    """`virtual` lives inside one process: nothing another process drives is on it."""
    from drivers.can.bus.channel import is_python_virtual

    if is_python_virtual(channel):
        raise LiveCaptureError(
            f"--live {channel}: python-can's virtual bus lives inside one process, so nothing "
            "another process drives is on it; give the bridge bench drives serves "
            "(ws://127.0.0.1:PORT) or a SocketCAN channel"
        )


def capture(
    channel: str,
    path: Path,
    duration: float | None = None,
    say: Callable[[str], None] = print,
    cycle: float | None = None,
) -> Capture:
    """Listen on `channel` into the candump log `path` until the master's NMT stop (after SYNC
    began), `duration` s, or Ctrl-C; on the SYNC clock of `cycle` s where given (the wall
    stamps beside it)."""
    import statistics

    import can

    from drivers.can.bus.bench_clock import BenchClock
    from drivers.can.bus.channel import ChannelError, open_bus

    check_live_channel(channel)
    try:
        bus = open_bus(channel, receive_buffer=8 << 20)  # a busy host must not drop frames
    except ChannelError as exc:
        raise LiveCaptureError(f"--live {channel}: {exc}") from None
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = can.Logger(str(path))
    wall_path = None if cycle is None else path.with_name(path.stem + ".wall" + path.suffix)
    wall = None if wall_path is None else can.Logger(str(wall_path))
    clock = None if cycle is None else BenchClock(cycle)
    sync_walls: list[float] = []
    say(
        f"bench review --live: listening on {channel} into {path} (until the master stops the "
        "drives" + (f" or {duration:g} s" if duration else "") + "; Ctrl-C ends it)"
    )
    frames = syncs = 0
    started = last_say = last_sync = time.monotonic()
    stopped, ended_by = False, "duration"
    try:
        while True:
            now = time.monotonic()
            if duration is not None and now - started >= duration:
                break
            if stopped and now - last_sync >= DRAIN_S:
                ended_by = "nmt stop"
                break
            try:
                msg = bus.recv(0.05)
            except (OSError, can.CanError):
                ended_by = "channel closed"
                break
            if msg is None:
                continue
            frames += 1
            if msg.arbitration_id == SYNC_ID and not msg.is_error_frame:
                syncs, last_sync = syncs + 1, time.monotonic()
                sync_walls.append(msg.timestamp)
            elif msg.arbitration_id == NMT_ID and syncs and msg.data[:1] == bytes([NMT_STOP]):
                stopped = True
            if clock is None:
                writer.on_message_received(msg)
            else:
                wall.on_message_received(msg)  # before the clock restamps it
                for m in clock.take(msg):
                    writer.on_message_received(m)
            if now - last_say >= PROGRESS_S:
                say(f"bench review --live: {frames} frames, {syncs} SYNCs on {channel}")
                last_say = now
    except KeyboardInterrupt:
        ended_by = "interrupt"
    finally:
        if clock is not None:
            for m in clock.flush():  # the frames after the last SYNC
                writer.on_message_received(m)
            wall.stop()
        writer.stop()
        try:
            bus.shutdown()
        except (OSError, can.CanError):  # the far end is gone already
            pass
    gaps = [b - a for a, b in zip(sync_walls, sync_walls[1:], strict=False)]
    period = statistics.median(gaps) if gaps else None
    return Capture(path, frames, syncs, ended_by, wall_path, period)
