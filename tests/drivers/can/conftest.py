"""Shared pieces of the CAN tests: the axes, the ideal plant behind the drives, a level source, a
frame capture."""

from __future__ import annotations

import itertools
import os
import threading
import time

import can
import numpy as np
import pytest

from drivers.base import AxisLimits

AXES = (
    AxisLimits(
        "rot", "rad", -3.0, 3.0, max_velocity=3.0, max_acceleration=30.0, following_error_window=0.5
    ),
    AxisLimits(
        "lin", "m", -0.2, 0.5, max_velocity=0.5, max_acceleration=5.0, following_error_window=0.5
    ),
)
START = np.array([0.1, 0.05])
CYCLE = 0.004
_names = itertools.count(1)


def axes_with_window(window: float) -> list[AxisLimits]:
    return [
        AxisLimits(a.name, a.unit, a.lower, a.upper, a.max_velocity, a.max_acceleration, window)
        for a in AXES
    ]


def heartbeat_ms(channel: str) -> int:
    """The node heartbeat period for a test on `channel` (the master's consumer time is three of
    them). 20 ms in-process; 100 ms on vcan0, in the qemu TCG guest, whose threads can sleep past
    60 ms when the host is busy (a CI run quick-stopped a contract test mid-move for a bus fault
    it did not name; a heartbeat loss is the one a stall of that length can cause there)."""
    return 100 if channel.startswith("vcan") else 20


def drives_command_in_thread(
    channel: str, capsys, *extra: str
) -> tuple[threading.Thread, list[int]]:
    """`bench drives` for nodes 1-2 on `channel` (plus `extra` arguments) in a thread, until NMT
    stop or 20 s; returned once it printed "ready" (at most 4 s); its exit code lands in the
    list."""
    from bench.cli import main

    result: list[int] = []
    args = [
        "drives",
        "--channel",
        channel,
        "--nodes",
        "1-2",
        *extra,
        "--exit-on-stop",
        "--duration",
        "20",
    ]
    t = threading.Thread(target=lambda: result.append(main(args)), daemon=True)
    t.start()
    for _ in range(200):
        if "ready" in capsys.readouterr().out:
            break
        t.join(0.02)
    return t, result


def servo_pair(**kw):
    """The two-axis local pair on ideal servos (fast heartbeats, its own channel): (driver,
    rack); `kw` go to `local_can_pair` (eds, position_mode, scales, ...)."""
    from drivers.can.setup import local_can_pair
    from drivers.sim.servo_plant import ServoPlant

    return local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        heartbeat_ms=20,
        **kw,
    )


def fresh_channel() -> str:
    """A virtual channel no other test hears."""
    return f"virtual:test-{os.getpid()}-{next(_names)}"


class Levels:
    """A LevelSource with known, changing values."""

    def __init__(self) -> None:
        self.calls = 0

    def levels(self) -> tuple[float, float]:
        self.calls += 1
        return 0.1 + 1e-6 * self.calls, 0.2 - 1e-6 * self.calls


class Capture:
    """Every frame on a channel, read continuously by a bus of its own opened before anything is
    sent."""

    def __init__(self, channel: str) -> None:
        from drivers.can.bus.channel import open_bus

        self.bus = open_bus(channel, receive_buffer=8 << 20)
        self.frames: list[can.Message] = []
        self._new: list[can.Message] = []
        self._lock = threading.Lock()
        self._notifier = can.Notifier(self.bus, [self._on_message], timeout=0.05)
        self.settle = 0.005 if channel.startswith("virtual") else 0.05

    def _on_message(self, msg: can.Message) -> None:
        with self._lock:
            self._new.append(msg)

    def drain(self) -> list[can.Message]:
        """The frames received since the last drain, after `settle` s for the ones still in the
        kernel queue (python-can's virtual bus queues a frame to every listener when it is sent);
        all stay in `.frames`.

        In the order they were sent: by receive timestamp, which SocketCAN (and python-can's
        virtual bus) takes in the sender's context before the frame is queued to anyone, so an
        answer is always stamped after the frame it answers. The order of arrival is not enough
        on vcan with two CPUs: each frame reaches the other sockets from its sender's CPU, and a
        capture can take in an answer just before its request (a real bus, serialised on the
        wire, never shows that)."""
        time.sleep(self.settle)
        with self._lock:
            new, self._new = self._new, []
        new.sort(key=lambda m: m.timestamp)  # stable: frames stamped alike keep their arrival order
        self.frames += new
        return new

    def close(self) -> None:
        self._notifier.stop(1.0)
        self.bus.shutdown()


@pytest.fixture(params=["virtual", pytest.param("vcan0", marks=pytest.mark.vcan)])
def capture_channel(request):
    """(channel, capture): a fresh virtual channel here; vcan0 in the guest, the same test code."""
    ch = fresh_channel() if request.param == "virtual" else request.param
    cap = Capture(ch)
    yield ch, cap
    cap.close()


def miss_next_sync(driver, timeout: float = 10.0) -> int:
    """Hold a bus-timed master until the SYNC after the last one it handled is received (so its
    next RPDOs are late by construction, whatever the host's or the emulated guest's timing);
    that SYNC's number."""
    bus_sync = driver.bus_sync
    want = bus_sync.handled + 1
    deadline = time.monotonic() + timeout
    while bus_sync.received < want:
        if time.monotonic() > deadline:
            raise AssertionError(f"no SYNC {want} within {timeout} s")
        time.sleep(0.001)
    return want
