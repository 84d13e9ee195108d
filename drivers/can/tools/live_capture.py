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
wrong clock. Where the capture knows the planned cycle, the log is restamped on the SYNC clock of
that cycle (`drivers.can.bus.bench_clock`, as the master's own log of an unpaced run is); the wall
stamps stay in `bus.wall.log` beside it (SYNC jitter, for a paced master).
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
) -> Capture:
    """Listen on `channel` into the candump log `path` until the master's NMT stop (after SYNC
    began), `duration` s, or Ctrl-C."""
    import can

    from drivers.can.bus.channel import ChannelError, open_bus

    check_live_channel(channel)
    try:
        bus = open_bus(channel, receive_buffer=8 << 20)  # a busy host must not drop frames
    except ChannelError as exc:
        raise LiveCaptureError(f"--live {channel}: {exc}") from None
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = can.Logger(str(path))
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
            writer.on_message_received(msg)
            frames += 1
            if msg.arbitration_id == SYNC_ID and not msg.is_error_frame:
                syncs, last_sync = syncs + 1, time.monotonic()
            elif msg.arbitration_id == NMT_ID and syncs and msg.data[:1] == bytes([NMT_STOP]):
                stopped = True
            if now - last_say >= PROGRESS_S:
                say(f"bench review --live: {frames} frames, {syncs} SYNCs on {channel}")
                last_say = now
    except KeyboardInterrupt:
        ended_by = "interrupt"
    finally:
        writer.stop()
        try:
            bus.shutdown()
        except (OSError, can.CanError):  # the far end is gone already
            pass
    return Capture(path, frames, syncs, ended_by)


def restamp_on_sync_clock(path: Path, cycle: float) -> str:
    """Put the log at `path` on the SYNC clock of `cycle` (the wall-stamped capture kept beside
    it); what was done, in a line."""
    import statistics

    import can

    from drivers.can.bus.bench_clock import BenchClock
    from drivers.can.files.bus_log import read_log

    stamps = [m.timestamp for m in read_log(path) if m.arbitration_id == SYNC_ID]
    gaps = [b - a for a, b in zip(stamps, stamps[1:], strict=False)]
    wall = path.with_name(path.stem + ".wall" + path.suffix)
    path.rename(wall)
    clock, writer = BenchClock(cycle), can.Logger(str(path))
    try:
        for msg in read_log(wall):
            for m in clock.take(msg):
                writer.on_message_received(m)
        for m in clock.flush():
            writer.on_message_received(m)
    finally:
        writer.stop()
    median = f"{statistics.median(gaps) * 1e3:.3g} ms" if gaps else "-"
    return (
        f"the log is on the SYNC clock of the planned {cycle * 1e3:g} ms cycle (SYNC every "
        f"{median} of wall time, median); the wall-stamped capture is {wall.name}"
    )
