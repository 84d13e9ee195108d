"""Real time with SYNC on the bus's own timer: the master runs its cycle on each SYNC it receives,
and a cycle whose RPDOs reach the bus after the next SYNC is counted, by the master and from the
log, at the same SYNCs.

On this host the timer is python-can's thread on the virtual bus (`sync_timer="bus"`); in the
vcan guest it is the kernel's broadcast manager (tests/vcan, `auto` on SocketCAN)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import BusLayout, layout_path
from drivers.can.setup import local_can_pair
from drivers.can.tools.dry_run import dry_run_report, late_rpdo_syncs
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, START, fresh_channel, miss_next_sync

# a cycle long enough that the simulated drives, Python threads of this (test) process beside the
# python-can timer's, answer within it on a loaded host: a TPDO after the next SYNC is a bus fault
# here, as on a real bus
CYCLE = 0.02


def _bus_timed(tmp_path, **kwargs):
    log = tmp_path / "bus.log"
    driver, rack = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        log_path=log,
        heartbeat_ms=20,
        realtime=True,
        sync_timer="bus",
        cpu=None,
        **kwargs,
    )
    return driver, rack, log


def test_every_sync_of_the_timer_is_a_cycle_and_late_rpdos_are_counted_where_the_log_shows_them(
    tmp_path,
) -> None:
    driver, rack, log = _bus_timed(tmp_path)
    induced = []
    try:
        fb = driver.enable()
        assert "python-can thread" in driver.diagnostics().pacing["sync_timer"]
        for k in range(60):
            if k in (15, 30, 45):
                induced.append(
                    miss_next_sync(driver)
                )  # the master is late: its RPDOs go out after it
            driver.write(fb.position)
            fb = driver.sync()
            assert fb.time == pytest.approx(
                driver.sync_count * CYCLE
            )  # every SYNC on the bus is a cycle
        pacing = driver.diagnostics().pacing
    finally:
        driver.close()
    assert rack.errors == []
    assert set(induced) <= set(driver.bus_sync.late)
    assert pacing["late_rpdo_cycles"] == len(driver.bus_sync.late) == driver.missed_cycles
    layout = BusLayout.load(layout_path(log))
    cycles = decode_cycles(read_log(log), layout)
    from_log = late_rpdo_syncs(cycles, layout)
    assert set(induced) <= set(from_log)  # the bus's own order says the same
    # a cycle that ends right at a SYNC may be judged either way (the master when its notifier read
    # the SYNC, the log by the frames' stamps): the two counts agree to a SYNC
    late = driver.bus_sync.late
    assert all(min(abs(k - j) for j in from_log) <= 1 for k in late), (late, from_log)
    assert (
        len(cycles) >= driver.sync_count
    )  # the timer ran on until close: SYNCs after the last cycle
    report = dry_run_report(log)
    assert report["rpdo_late"]["cycles"] == len(from_log)
    periods = np.diff([cy.time for cy in cycles])
    assert np.median(periods) == pytest.approx(
        CYCLE, rel=0.1
    )  # the timer's period, not the master's


def test_a_master_stalled_for_several_cycles_skips_those_syncs_and_its_clock_counts_them(
    tmp_path,
) -> None:
    driver, rack, log = _bus_timed(tmp_path)
    try:
        fb = driver.enable()
        for _ in range(10):
            driver.write(fb.position)
            fb = driver.sync()
        before = driver.sync_count
        driver.write(fb.position)
        time.sleep(4.5 * CYCLE)
        fb = driver.sync()
        skipped, count = driver.bus_sync.skipped, driver.sync_count
    finally:
        driver.close()
    assert skipped >= 3 and count - before >= 4  # the plant stepped on every one of them
    assert fb.time == pytest.approx(count * CYCLE)


def test_an_unknown_sync_timer_is_refused_by_name() -> None:
    with pytest.raises(
        ValueError, match=r"sync_timer = 'kernel': must be one of \('auto', 'pacer', 'bus'\)"
    ):
        local_can_pair(
            2,
            ServoPlant(2, 1e-3, initial=START.copy()),
            AXES,
            CYCLE,
            channel=fresh_channel(),
            realtime=True,
            sync_timer="kernel",
        )
