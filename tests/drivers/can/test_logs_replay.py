"""A recorded run: the candump log holds every cycle, replays through the simulator to within
rounding, and the dry-run report states its timing, setpoint dynamics and state transitions."""

from __future__ import annotations

import numpy as np
import pytest

from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import BusLayout, layout_path
from drivers.can.setup import local_can_pair
from drivers.can.tools.dry_run import dry_run_report
from drivers.can.tools.replay import ReplayError, replay_log
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, CYCLE, START, Levels, fresh_channel

DELTA = np.array([0.3, 0.1])
N = 250  # 1 s quintic move at 4 ms


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    log = tmp_path_factory.mktemp("run") / "bus.log"
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        Levels(),
        channel=fresh_channel(),
        log_path=log,
        heartbeat_ms=20,
    )
    start = driver.enable().position
    for k in range(1, N + 1):
        u = k / N
        driver.write(start + u**3 * (10 - 15 * u + 6 * u * u) * DELTA)
        driver.sync()
    driver.close()  # ramp, disable: more SYNCs
    return log, driver.sync_count, driver.layout


def test_log_is_candump_and_every_sync_has_its_pdos(recorded) -> None:
    log, syncs, layout = recorded
    first = log.read_text().splitlines()[0]
    assert (
        first.startswith("(") and ") " in first and "#" in first
    )  # "(1712345678.123456) ch 701#00"
    cycles = decode_cycles(read_log(log), BusLayout.load(layout_path(log)))
    assert len(cycles) == syncs
    assert all(cy.complete(layout) for cy in cycles), (
        "a SYNC without an RPDO before or a TPDO after"
    )
    assert all(cy.levels is not None for cy in cycles)


def test_replay_matches_the_recorded_drives_to_rounding(recorded) -> None:
    log, _, layout = recorded
    report = replay_log(log)
    half_count = np.array([0.5 / a.counts_per_unit for a in layout.axes])
    assert report.cycles >= N + 1  # the enabling cycle and the move
    assert np.all(report.max_abs <= half_count * 1.01), (report.max_abs, half_count)
    assert set(report.as_dict()["axes"]) == {"rot", "lin"}
    assert report.clock == "bench" and "bench clock (an unpaced run)" in report.table()


def test_replay_refuses_a_log_without_layout(tmp_path) -> None:
    (tmp_path / "x.log").write_text("(0.000000) vcan0 080#\n")
    with pytest.raises(ReplayError, match="no layout file"):
        replay_log(tmp_path / "x.log")


def test_a_stream_the_replay_servo_cannot_follow_is_a_named_error(recorded) -> None:
    """The same log through a 0.2 Hz servo with 0.01-unit following windows: it lags the move by
    ~0.1 rad, and the replay names the axis that faulted and when, instead of failing on the next
    write to a faulted drive."""
    from dataclasses import replace

    log, _, _ = recorded
    layout = BusLayout.load(layout_path(log))
    tight = replace(
        layout,
        axes=tuple(
            replace(a, axis=replace(a.axis, following_error_window=0.01)) for a in layout.axes
        ),
    )
    with pytest.raises(
        ReplayError,
        match=r"the replay's 0.2 Hz servo faulted: axis rot: following error "
        r"0\.01\d* rad > window 0\.01 rad at t = ",
    ):
        replay_log(log, tight, bandwidth_hz=0.2)
    assert replay_log(log, tight).cycles >= N + 1  # the bench's 30 Hz servo follows it within 0.01


def test_dry_run_report(recorded) -> None:
    log, syncs, _ = recorded
    rep = dry_run_report(log)
    assert rep["timestamps"] == {"monotone": True, "backward_steps": 0, "max_backward_s": 0.0}
    assert rep["sync"]["count"] == syncs and rep["incomplete_cycles"] == 0
    # an unpaced run: the log on the bench clock, no timing figures (they would be the host's speed)
    assert (
        rep["sync"]["clock"] == "bench"
        and "jitter_p99" not in rep["sync"]
        and "missed_cycles" not in rep["sync"]
    )
    for k, name in enumerate(("rot", "lin")):
        ax = rep["axes"][name]
        peak = 1.875 * DELTA[k]  # quintic: 15/8 * delta / 1 s
        assert ax["max_speed"] == pytest.approx(peak, rel=0.01) and ax["speed_ok"]
        assert (
            ax["max_acceleration"] <= 5.78 * DELTA[k] + ax["acceleration_quantum"]
            and ax["acceleration_ok"]
        )
    for node in (1, 2):
        path = [t["to"] for t in rep["transitions"] if t["node"] == node]
        assert path == [
            "switch_on_disabled",
            "ready_to_switch_on",
            "switched_on",
            "operation_enabled",
            "switched_on",
            "switch_on_disabled",
        ]
    times = [t["time"] for t in rep["transitions"]]
    assert times == sorted(times)
    assert rep["levels"]["samples"] == syncs


def test_a_paced_runs_log_keeps_wall_time_and_its_timing_is_measured(tmp_path) -> None:
    log = tmp_path / "bus.log"
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        log_path=log,
        heartbeat_ms=20,
        realtime=True,
    )
    driver.enable()
    for _ in range(50):
        driver.sync()
    driver.close()
    assert BusLayout.load(layout_path(log)).paced is True
    sync = dry_run_report(log)["sync"]
    assert "clock" not in sync and sync["count"] == driver.sync_count
    # wall-clock stamps of a paced run, on the pacer's grid: SYNC k goes out at its deadline plus a
    # lateness of less than a period, and the grid moves on by the periods it skipped, so the log's
    # first-to-last span is (SYNCs - 1 + missed) periods within one (plus the stamping delay). A
    # stall of the host (one made the plain mean period 25 % long once) is counted as missed, not
    # hidden
    span_periods = sync["period_mean"] * (sync["count"] - 1) / CYCLE
    assert abs(span_periods - (driver.sync_count - 1 + driver.missed_cycles)) <= 1.2, (
        sync,
        driver.missed_cycles,
    )
    assert sync["jitter_p99"] >= 0 and sync["missed_cycles"] >= 0
    assert replay_log(log).clock == "wall"


@pytest.mark.parametrize("ext", ["asc", "blf"])
def test_other_log_formats_by_extension(tmp_path, ext: str) -> None:
    log = tmp_path / f"bus.{ext}"
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        log_path=log,
        heartbeat_ms=20,
    )
    driver.enable()
    for _ in range(5):
        driver.sync()
    driver.close()
    assert sum(m.arbitration_id == 0x80 for m in read_log(log)) == driver.sync_count
