"""A process that writes many recordings (a campaign's worker) does not grow with them: rerun
keeps a dropped stream's native side until it is cleaned, and its blueprint stream until it is
disconnected (0.7 MB a recording for this blueprint, 21 MB over 30, when neither is done)."""

from __future__ import annotations

import gc

import numpy as np
import psutil
import rerun.blueprint as rrb

from bench.record.recorder import RerunRecorder


def _blueprint() -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/"),
            rrb.Vertical(*[rrb.TimeSeriesView(origin=f"/plots/p{i}") for i in range(6)]),
        )
    )


def _one(path) -> None:
    rec = RerunRecorder(path, "pourbench")
    rec.log_blueprint(_blueprint())
    rec.log_scalars("plots/p0/x", np.arange(2000) * 1e-3, np.zeros(2000), name="x")
    rec.close()


def test_thirty_recordings_leave_the_process_as_it_was(tmp_path) -> None:
    proc = psutil.Process()
    for _ in range(5):
        _one(tmp_path / "warm.rrd")
    gc.collect()
    before = proc.memory_info().rss
    for i in range(30):
        _one(tmp_path / f"r{i}.rrd")
    gc.collect()
    grown = (proc.memory_info().rss - before) / 1e6
    assert grown < 6.0, f"{grown:.1f} MB more after 30 recordings"
    assert (tmp_path / "r29.rrd").stat().st_size > 1000
