"""A real-time CAN run pins every thread of its process to one CPU and gives the affinity back
when it closes."""

from __future__ import annotations

import os
import re
import threading
from pathlib import Path

import pytest

from drivers.can.master.cpu_pin import CpuPin
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES

pytestmark = pytest.mark.skipif(
    not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2,
    reason="needs Linux affinity and two CPUs",
)


def _affinities() -> dict[int, set[int]]:
    out = {}
    for p in Path("/proc/self/task").iterdir():
        try:
            out[int(p.name)] = os.sched_getaffinity(int(p.name))
        except OSError:
            pass
    return out


def test_every_thread_is_pinned_and_the_affinity_comes_back() -> None:
    before = os.sched_getaffinity(0)
    stop = threading.Event()
    early = threading.Thread(target=stop.wait, daemon=True)
    early.start()  # a thread that exists before the pin
    pin = CpuPin.pin()
    try:
        assert pin.cpu == max(before)
        late = threading.Thread(target=stop.wait, daemon=True)
        late.start()  # one started after it inherits the pin
        assert set(map(frozenset, _affinities().values())) == {frozenset({pin.cpu})}
    finally:
        pin.restore()
    assert all(a == before for a in _affinities().values())
    stop.set()


def test_a_cpu_the_process_may_not_use_is_refused() -> None:
    """The message lists the CPUs this process may use (its affinity, whatever the machine), and
    nothing is pinned."""
    allowed = sorted(os.sched_getaffinity(0))
    bad = max(allowed) + 1
    with pytest.raises(
        ValueError, match=re.escape(f"cpu = {bad}: this process may run on CPUs {allowed} only")
    ):
        CpuPin.pin(bad)
    assert all(a == set(allowed) for a in _affinities().values())


def test_a_real_time_can_run_says_where_it_ran() -> None:
    before = os.sched_getaffinity(0)
    cpu = min(
        before
    )  # a CPU this process may use, and not the default (the highest): the one asked is kept
    driver, rack = local_can_pair(
        len(AXES), ServoPlant(len(AXES), physics_dt=1e-3), AXES, 4e-3, realtime=True, cpu=cpu
    )
    try:
        fb = driver.enable()
        for _ in range(25):
            driver.write(fb.position)
            fb = driver.sync()
        assert set(map(frozenset, _affinities().values())) == {frozenset({cpu})}
        assert driver.diagnostics().pacing == {"sync_timer": "python pacer", "cpu": cpu}
    finally:
        driver.close()
    assert all(a == before for a in _affinities().values())
