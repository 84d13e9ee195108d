"""Over SocketCAN vcan0 (the qemu guest): a real-time run whose SYNC the kernel's broadcast
manager sends on its own timer (python-can's `send_periodic`, a CAN_BCM socket), the master
running its cycle on each SYNC it receives. Checked: the run says which timer it used; the log's
SYNC periods are the timer's; a master late on purpose is counted at the SYNC its RPDOs missed,
by the master and from the log alike. The counts and the period statistics go to
`$VCAN_RESULTS_DIR/kernel_sync/` for the host and the docs; under TCG they are no real- time
figure (docs/can_bus.md)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import BusLayout, layout_path
from drivers.can.setup import local_can_pair
from drivers.can.tools.dry_run import dry_run_report, late_rpdo_syncs
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, START, miss_next_sync

pytestmark = pytest.mark.vcan
CYCLE = (
    0.1  # 10 Hz: the TCG guest runs Python ~50x slower; the simulated drives must answer in a cycle
)
LATE_AT = (10, 20)  # cycles after which the master waits for the next SYNC: its RPDOs miss it


def test_the_kernel_timer_sends_sync_and_late_rpdos_are_counted_at_their_sync(tmp_path) -> None:
    out_dir = Path(os.environ.get("VCAN_RESULTS_DIR", tmp_path)) / "kernel_sync"
    out_dir.mkdir(parents=True, exist_ok=True)
    log = out_dir / "bus.log"
    driver, rack = local_can_pair(
        2,
        ServoPlant(2, 1e-2, initial=START.copy()),
        AXES,
        CYCLE,
        channel="vcan0",
        log_path=log,
        heartbeat_ms=200,
        realtime=True,
        sync_timeout=2.0,
    )
    induced = []
    try:
        fb = driver.enable()
        for k in range(30):
            if k in LATE_AT:
                induced.append(
                    miss_next_sync(driver)
                )  # the master is late: its RPDOs go out after it
            driver.write(fb.position)
            fb = driver.sync()
            assert not fb.faults, fb.faults
        pacing = driver.diagnostics().pacing
    finally:
        driver.close()
    assert rack.errors == []
    assert pacing["sync_timer"].startswith("kernel broadcast manager (can.interfaces.socketcan")
    layout = BusLayout.load(layout_path(log))
    cycles = decode_cycles(read_log(log), layout)
    from_log = late_rpdo_syncs(cycles, layout)
    master = driver.bus_sync.late
    assert set(induced) <= set(master) & set(from_log)
    # beyond the induced ones (sent after their SYNC was received), a cycle that ends right at a
    # SYNC may be judged either way: the master sees the SYNC when its notifier has read it, the log
    # orders frames by their kernel stamps, which two vCPUs take; under an emulated CPU a cycle now
    # and then is late of itself, near an induced one or not (seen beside the host suite: master
    # {15, 25, 26}, log {15, 16, 25}; master {15, 25}, log {15, 25, 35}). The two views agree but
    # on such borderline cycles, a few of the 30
    disagree = set(master) ^ set(from_log)
    assert not disagree & set(induced) and len(disagree) <= 2, (master, from_log)
    periods = np.diff([cy.time for cy in cycles])
    assert np.median(periods) == pytest.approx(
        CYCLE, rel=0.05
    )  # the kernel's period, stamped by the kernel
    report = dry_run_report(log)
    assert report["rpdo_late"]["cycles"] == len(from_log)
    (out_dir / "result.json").write_text(
        json.dumps(
            {
                "cycle_s": CYCLE,
                "pacing": pacing,
                "induced_late_syncs": induced,
                "master_late_syncs": driver.bus_sync.late,
                "log_late_syncs": from_log,
                "sync": report["sync"],
                "period_p99_abs_dev_s": float(np.percentile(np.abs(periods - CYCLE), 99)),
            },
            indent=2,
        )
    )
