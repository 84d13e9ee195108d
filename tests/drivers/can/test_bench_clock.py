"""An unpaced run's log is stamped on the bench clock: SYNC k at the first SYNC + (k - 1) cycles,
each cycle's frames between its SYNC and the next in bus order, the bring-up on the wall clock;
the whole run's log shows the planned cycle to any tool that reads its stamps."""

from __future__ import annotations

import can
import numpy as np
import pytest

from drivers.can.bus.bench_clock import FILL, BenchClock
from drivers.can.files.bus_log import read_log
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import SYNC_ID, BusLayout
from drivers.can.tools.dry_run import dry_run_report

CYCLE = 0.004


def _frame(cob: int, t: float) -> can.Message:
    return can.Message(
        arbitration_id=cob,
        timestamp=t,
        data=b"\x00" * (0 if cob == SYNC_ID else 2),
        is_extended_id=False,
    )


def test_syncs_land_on_the_cycle_and_each_cycles_frames_stay_inside_it() -> None:
    # wall: a bring-up frame, then SYNCs after 1.4 ms, 9 ms (a slow cycle), 1.4 ms; two frames in
    # each cycle
    walls = [
        (0x701, 99.0),
        (SYNC_ID, 100.0),
        (0x181, 100.0003),
        (0x201, 100.0012),
        (SYNC_ID, 100.0014),
        (0x181, 100.0020),
        (0x201, 100.0090),
        (SYNC_ID, 100.0104),
        (0x181, 100.0106),
        (SYNC_ID, 100.0118),
        (0x181, 100.0121),
    ]
    clock, out = BenchClock(CYCLE), []
    for cob, t in walls:
        out += clock.take(_frame(cob, t))
    out += clock.flush()
    assert [m.arbitration_id for m in out] == [cob for cob, _ in walls], "bus order kept"
    assert out[0].timestamp == 99.0  # the bring-up keeps its wall stamp
    syncs = [m.timestamp for m in out if m.arbitration_id == SYNC_ID]
    assert syncs == pytest.approx(100.0 + CYCLE * np.arange(4), abs=1e-12)
    stamps = np.array([m.timestamp for m in out])
    assert np.all(np.diff(stamps) > 0)
    # cycle 1 took 1.4 ms of wall time: its frames keep their offsets; cycle 2 took 9 ms: compressed
    # into FILL
    assert out[2].timestamp == pytest.approx(100.0003, abs=1e-12) and out[
        3
    ].timestamp == pytest.approx(100.0012)
    scale = FILL * CYCLE / 0.0090
    assert (
        out[6].timestamp == pytest.approx(100.004 + 0.0076 * scale, abs=1e-12)
        and out[6].timestamp < 100.008
    )
    assert out[-1].timestamp == pytest.approx(
        100.012 + 0.0003, abs=1e-12
    )  # after the last SYNC: its offset
    # a wall time inside cycle 2 maps as that cycle's frames did
    assert clock.log_time(100.0090) == pytest.approx(out[6].timestamp, abs=1e-12)
    assert clock.log_time(50.0) == 50.0


def test_a_bad_cycle_is_refused() -> None:
    with pytest.raises(ValueError, match="cycle = 0"):
        BenchClock(0)


def test_the_log_of_an_unpaced_run_shows_the_planned_cycle(run_of) -> None:
    run = run_of("water_tank", "can").folder
    layout = BusLayout.load(run / "bus.layout.json")
    assert layout.paced is False
    frames = list(read_log(run / "bus.log"))
    syncs = np.array([m.timestamp for m in frames if m.arbitration_id == SYNC_ID])
    assert len(syncs) > 1000 and np.allclose(
        np.diff(syncs), layout.cycle_time, atol=2e-6
    )  # candump keeps us
    assert np.all(np.diff([m.timestamp for m in frames]) >= 0)
    cycles = decode_cycles(frames, layout)
    assert all(
        cy.complete(layout) for cy in cycles
    )  # every SYNC with its RPDOs before, TPDOs after
    sync = dry_run_report(run / "bus.log")["sync"]
    assert sync["clock"] == "bench" and "jitter_p99" not in sync and "period_mean" not in sync
