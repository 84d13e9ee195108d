"""SIGINT or SIGTERM in the middle of `bench run`: the drives stop first, the run ends with the
signal's exit code, and the recording, the CSV and summary.json are complete files that open
afterwards."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from scenarios.loader import SHIPPED


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_mid_run_stops_the_drives_and_keeps_every_file(
    tmp_path: Path, sig: int, code: int
) -> None:
    # water_tank with 20 s of free sloshing, paced to the wall clock: a signal 5 s after the start
    # lands in the loop even on a loaded machine (imports and planning take 1-2 s quiet)
    scenario = tmp_path / "water_tank.toml"
    scenario.write_text(
        (SHIPPED / "water_tank.toml").read_text().replace("duration = 5.0", "duration = 20.0")
    )
    cmd = [
        sys.executable,
        "-m",
        "bench",
        "run",
        str(scenario),
        "--realtime",
        "--out",
        str(tmp_path),
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = proc.stdout.readline()  # printed once the imports are done, before planning
    assert first.strip().endswith(": planning"), first
    second = proc.stdout.readline()  # printed once the plan passed its checks
    assert ": running (sim driver) into " in second, second
    time.sleep(2.0)  # the world opens, the loop runs 20 s
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert f"stopped by {signal.Signals(sig).name}" in err and "Traceback" not in err
    run = tmp_path / "water_tank" / "latest"
    summary = json.loads((run / "summary.json").read_text())
    assert summary["interrupted_by"] == signal.Signals(sig).name
    assert 0.0 < summary["duration_s"] < 20.0, "the signal must have arrived during the run"
    data = np.loadtxt(run / "joint_trajectory.csv", delimiter=",", skiprows=1)
    assert len(data) == summary["cycles"] < 5000
    rrd = run / summary["recording"]
    assert RrdReader(rrd).recordings(), "the .rrd must open"
    verify = subprocess.run(
        [str(Path(sys.executable).parent / "rerun"), "rrd", "verify", str(rrd)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert verify.returncode == 0, verify.stderr
    # drives stopped first: after the signal the joints stop moving (quick stop holds the actual
    # position)
    assert np.max(np.abs(data[-1, 7:13] - data[-2, 7:13])) < np.radians(0.05)


@pytest.mark.parametrize("delay", [0.3, 0.5, 0.8, 1.2, 1.8, 2.6])
def test_ctrl_c_at_any_instant_is_one_line_and_never_half_a_run(
    tmp_path: Path, delay: float
) -> None:
    """SIGINT at instants spread over the imports, planning, the loop and the writing: exit 130
    (or 0 if the run was already done), no traceback, and either no run folder at all or a
    complete one. (The interpreter's own start-up, before any bench code runs, is Python's: a
    signal there prints Python's own message.)"""
    cmd = [sys.executable, "-m", "bench", "run", "water_tank", "--out", str(tmp_path)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _out, err = proc.communicate(timeout=120)
    assert proc.returncode in (130, 0), err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    if proc.returncode == 130:
        assert any("SIGINT" in line for line in err.splitlines()), err
    runs = [p for p in (tmp_path / "water_tank").glob("*") if not p.is_symlink()]
    assert not [p for p in runs if p.name.startswith(".staging")], "a staging folder was left"
    for run in runs:  # whatever was kept is whole
        summary = json.loads((run / "summary.json").read_text())
        assert (run / summary["recording"]).is_file() and (run / "joint_trajectory.csv").is_file()
