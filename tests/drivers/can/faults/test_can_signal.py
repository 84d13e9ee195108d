"""SIGINT in the middle of `bench run --driver can --channel virtual --realtime`: the drives are
quick-stopped and disabled first, the exit code is 130, and the .rrd, bus.log and summary.json
are whole files afterwards."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

from rerun.chunk import RrdReader

from drivers.can.files.bus_log import read_log
from scenarios.loader import SHIPPED

NODES = range(1, 7)


def test_sigint_mid_can_run_stops_every_drive_and_keeps_every_file(tmp_path: Path) -> None:
    scenario = tmp_path / "water_tank.toml"
    scenario.write_text(
        (SHIPPED / "water_tank.toml").read_text().replace("duration = 5.0", "duration = 20.0")
    )
    # a 20 ms cycle: the drives share this process's GIL, and a loaded host (the vcan guest beside
    # the suite) once held them past a 4 ms cycle (TPDOs late: a bus fault, not the signal this test
    # sends)
    cmd = [
        sys.executable,
        "-m",
        "bench",
        "run",
        str(scenario),
        "--driver",
        "can",
        "--channel",
        "virtual",
        "--realtime",
        "--set",
        "bench.control_period=20",
        "--set",
        "bench.sensor_rate=50",
        "--out",
        str(tmp_path),
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    first = proc.stdout.readline()  # printed once the imports are done, before planning
    assert first.strip().endswith(": planning"), first
    second = proc.stdout.readline()  # printed once the plan passed its checks
    assert ": running (can driver) into " in second, second
    time.sleep(3.0)  # PyBullet, CAN bring-up: then well inside the 20 s run
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "stopped by SIGINT" in err and "Traceback" not in err
    run = tmp_path / "water_tank" / "latest"
    summary = json.loads((run / "summary.json").read_text())
    assert summary["interrupted_by"] == "SIGINT" and 0.0 < summary["duration_s"] < 20.0
    # who timed SYNC (no kernel timer on `virtual`) and the CPU the real-time run pinned itself to
    assert summary["pacing"]["sync_timer"] == "python pacer" and isinstance(
        summary["pacing"]["cpu"], int
    )
    assert RrdReader(run / summary["recording"]).recordings(), "the .rrd must open"
    frames = list(read_log(run / summary["bus_log"]))
    assert len(frames) > 1000
    # after the last enabled cycle: quick stop (0x02) to every drive, then disable voltage (0x00),
    # then NMT stop
    cws = {
        n: [int.from_bytes(m.data[:2], "little") for m in frames if m.arbitration_id == 0x200 + n]
        for n in NODES
    }
    for n, seq in cws.items():
        last_enable = max(i for i, cw in enumerate(seq) if cw == 0x000F)
        tail = seq[last_enable + 1 :]
        assert (
            tail and tail[0] == 0x0002 and tail[-1] == 0x0000 and set(tail) <= {0x0002, 0x0000}
        ), (n, tail)
    nmt = [bytes(m.data).hex() for m in frames if m.arbitration_id == 0]
    assert nmt[-7:] == [f"02{n:02x}" for n in (*NODES, 0x20)], nmt[-7:]
