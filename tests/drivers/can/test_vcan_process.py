"""Over SocketCAN vcan0 (the qemu guest): the simulated drives in a second process (`bench
drives`), the master here, a short real-time run, and the candump log of it checked afterwards:
every SYNC has its RPDOs and TPDOs."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.master.driver import CanDriver
from drivers.can.pdo.layout import BusLayout, layout_path
from drivers.can.tools.dry_run import dry_run_report
from drivers.can.tools.replay import replay_log
from tests.bench_process import BenchProcess
from tests.drivers.can.conftest import AXES

pytestmark = pytest.mark.vcan
CYCLE = (
    0.05  # 20 Hz real time: the TCG guest runs Python ~50x slower than a host (see docs/can_bus.md)
)
PHYSICS_DT = 0.01  # of `bench drives`' ServoPlant: 5 steps per cycle


@pytest.fixture
def drives_process(tmp_path):
    proc = BenchProcess(
        [
            "drives",
            "--channel",
            "vcan0",
            "--nodes",
            "1-2",
            "--physics-dt",
            str(PHYSICS_DT),
            "--exit-on-stop",
            "--duration",
            "120",
        ],
        tmp_path / "drives.out",
    )
    seen = proc.wait_for("ready", 150)
    assert "ready" in seen, f"bench drives did not come up: {seen[-500:]!r}"
    yield proc
    proc.terminate()


def test_drives_in_a_second_process_and_the_log_of_the_run(drives_process, tmp_path) -> None:
    out_dir = (
        Path(os.environ.get("VCAN_RESULTS_DIR", tmp_path)) / "can_drives_process"
    )  # kept by the guest
    out_dir.mkdir(parents=True, exist_ok=True)
    log = out_dir / "bus.log"
    driver = CanDriver(
        AXES,
        CYCLE,
        channel="vcan0",
        node_ids=[1, 2],
        sensor_id=0x20,
        realtime=True,
        log_path=log,
        boot_timeout=10.0,
        sync_timeout=2.0,
        physics_dt=PHYSICS_DT,
        sync_timer="pacer",
    )  # the pacer's invariants, checked below (kernel timer: test_kernel_sync)
    driver.configure()
    start = driver.enable().position
    n = 40  # 2 s move
    for k in range(1, n + 1):
        u = k / n
        driver.write(start + u**3 * (10 - 15 * u + 6 * u * u) * np.array([0.2, 0.05]))
        fb = driver.sync()
        assert not fb.faults
    driver.close()
    assert drives_process.wait(10) == 0, "bench drives must exit 0 after NMT stop"
    out = drives_process.output()
    assert f"{driver.sync_count} SYNCs handled" in out

    layout = BusLayout.load(layout_path(log))
    cycles = decode_cycles(read_log(log), layout)
    assert len(cycles) == driver.sync_count
    assert all(cy.complete(layout) for cy in cycles), (
        "a SYNC without its RPDOs before or its TPDOs after"
    )
    report = dry_run_report(log)
    (out_dir / "dry_run.json").write_text(json.dumps(report, indent=2))
    assert report["incomplete_cycles"] == 0
    # kernel timestamps are taken at each sender: frames of two processes may be logged out of
    # order, by ~2 ms in the emulated guest (a sender descheduled between stamping and queueing);
    # never by a sizeable part of a cycle, which is what would confuse the per-SYNC decode checked
    # above
    assert report["timestamps"]["max_backward_s"] <= CYCLE / 4, report["timestamps"]
    # the master's own count and the log's tell the same story. The pacer
    # (drivers/can/master/pacing.py) sends SYNC k at its grid deadline plus a lateness in [0, one
    # period) and moves the grid on by the periods it skipped, so the first-to-last SYNC span in the
    # log is (SYNCs - 1 + missed) periods within one period (plus the kernel's stamping delay: 0.2
    # periods allowed). A per-gap rounding of the log's periods is no such invariant: it differed
    # from the pacer's count by 3 of 35 and by 5 of 8 under TCG.
    sync = report["sync"]
    span_periods = sync["period_mean"] * (sync["count"] - 1) / CYCLE
    expected = driver.sync_count - 1 + driver.missed_cycles
    assert sync["count"] == driver.sync_count
    assert abs(span_periods - expected) <= 1.2, (sync, driver.missed_cycles)
    replay = replay_log(log, bandwidth_hz=30.0)  # bench drives' ServoPlant: 30 Hz, 1 ms
    assert np.all(replay.max_abs <= np.array([0.51 / a.counts_per_unit for a in layout.axes]))
