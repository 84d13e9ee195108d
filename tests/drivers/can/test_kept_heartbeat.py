"""A simulated node's heartbeat goes out on time while it answers SYNC, even when its timer thread
gets no time (a loaded host): the rack beats it at every SYNC once its period has passed, once."""

from __future__ import annotations

import threading
import time

import can
import numpy as np

from drivers.can.devices import heartbeat
from drivers.can.devices.heartbeat import KeptHeartbeat
from tests.drivers.can.conftest import START, fresh_channel, servo_pair


def test_a_beat_is_sent_once_a_period_has_passed_and_not_sooner() -> None:
    channel = fresh_channel()
    tx, rx = can.Bus(channel, interface="virtual"), can.Bus(channel, interface="virtual")
    try:
        beat = KeptHeartbeat(tx, 0x705, b"\x7f", 0.2)
        assert rx.recv(0.5).arbitration_id == 0x705  # the timer's first beat, at once
        for _ in range(20):  # SYNCs within the period: nothing more
            beat.beat_if_due()
        assert rx.recv(0.05) is None
        time.sleep(0.21)
        beat.beat_if_due()
        got = [rx.recv(0.02) for _ in range(3)]
        assert sum(m is not None for m in got) == 1  # the SYNC's beat or the timer's, not both
        beat.stop()
        time.sleep(0.25)
        beat.beat_if_due()
        assert rx.recv(0.05) is None  # stopped: silent
    finally:
        tx.shutdown()
        rx.shutdown()


def test_a_starved_timer_does_not_lose_a_node_that_answers_sync(monkeypatch) -> None:
    """Once the drives are enabled no timer beats at all; 300 cycles at a 4 ms cycle pass several
    consumer times (60 ms), and every node is still heard, from its SYNC beats."""
    starve = threading.Event()

    def starved_run(self) -> None:
        while not starve.is_set() and not self._stop.is_set():
            self.beat_if_due()  # a timer at 5 ms resolution, until the host starves it
            self._stop.wait(0.005)
        self._stop.wait()  # the timer gets no time from here on

    monkeypatch.setattr(heartbeat.KeptHeartbeat, "_run", starved_run)
    driver, rack = servo_pair()
    try:
        driver.enable()
        starve.set()
        t0 = time.monotonic()
        for k in range(300):
            driver.write(START + 1e-4 * k)
            fb = driver.sync()
            assert not fb.faults, fb.faults
            if k % 25 == 0:
                time.sleep(0.02)  # wall time passes too: beyond the consumer time in all
        assert time.monotonic() - t0 > 0.3
        assert np.allclose(fb.position, START + 1e-4 * 298, atol=1e-3)
    finally:
        driver.close()
