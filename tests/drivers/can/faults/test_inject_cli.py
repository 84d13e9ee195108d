"""`bench run --inject` end to end: exit code 1, one line on stderr naming the fault, and a
summary (with the fault block: injected, detected, latency, frames after), a bus log and a
recording that open."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import can

from tests.run_checks import assert_run_folder, verify_rrd


def test_bench_run_with_an_injected_fault_ends_with_the_fault_named_and_its_outputs_open(
    tmp_path: Path,
) -> None:
    out = tmp_path / "runs"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "bench",
            "run",
            "water_tank",
            "--driver",
            "can",
            "--channel",
            "virtual",
            "--inject",
            "drop:0.1",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 1, proc.stderr[-2000:]
    err = [ln for ln in proc.stderr.splitlines() if ln.startswith("bench run:")]
    # the reason is whatever the master saw first: a dropped TPDO ("missing after SYNC"), normally
    assert len(err) == 1 and "injected drop:0.1" in err[0] and "quick-stopped" in err[0], (
        proc.stderr[-2000:]
    )
    run_dir = out / "water_tank" / "latest"
    summary = json.loads((run_dir / "summary.json").read_text())
    fault = summary["fault"]
    assert fault["fault"].startswith("drop") and fault["latency_from_cause_cycles"] <= 3
    assert fault["after_detection"]["frames"] > 0
    assert_run_folder(run_dir, {"summary.json", "bus.log", "bus.dbc", "bus.layout.json"})
    assert not (run_dir / "bus.fault.json").exists(), (
        "the fault record is in summary.json, not a side file"
    )
    frames = list(can.LogReader(str(run_dir / "bus.log")))
    stops = [k for k, m in enumerate(frames) if m.arbitration_id == 0x000 and m.data[0] == 0x02]
    assert len(frames) > 100 and stops, "NMT stop is on the bus"
    # stopped nodes only send their heartbeat, in state 0x04 (stopped); a heartbeat a node's timer
    # queued as the NMT stop went out may still carry the old state (seen on a loaded host: 0x705
    # just after the stop), so the state is judged from each node's heartbeats more than two
    # heartbeat periods (0.2 s) after the stop
    t_stop = frames[stops[-1]].timestamp
    after = frames[stops[-1] + 1 :]
    assert all(0x701 <= m.arbitration_id <= 0x77F for m in after), after[:5]
    settled = [m for m in after if m.timestamp > t_stop + 0.2]
    assert all(m.data[0] == 0x04 for m in settled), [m for m in settled if m.data[0] != 0x04][:5]
    verify_rrd(run_dir / summary["recording"])
