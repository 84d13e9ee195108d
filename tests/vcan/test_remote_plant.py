"""On a real SocketCAN vcan0 (the qemu guest, or a laptop): a short water_tank run through CanDriver with the
simulated drives and the plant in a second process (`bench drives --scenario`), the master in this one, as a
first motion on hardware would go: at half speed (`--speed-scale 0.5` on both sides) with a start hold. Its
run folder (bus log, summary) goes to the results share, and the host checks the log afterwards."""

from __future__ import annotations

import json
import os
import queue
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from bench.cli import main
from scenarios.loader import SHIPPED

pytestmark = pytest.mark.vcan


def short_water_tank(path: Path) -> Path:
    """Segment 1 of the paper's path only, at 50 Hz control on a 250 Hz physics step: ~50 cycles, for TCG."""
    text = (SHIPPED / "water_tank.toml").read_text()
    for old, new in (("duration = 5.0", "duration = 1.0"), ("physics_rate = 1000.0", "physics_rate = 250.0"),
                     ("control_period = 4.0", "control_period = 20.0"), ("sensor_rate = 100.0", "sensor_rate = 50.0"),
                     ("segment_lengths = [0.103, 0.014, 0.016, 0.044]", "segment_lengths = [0.103]"),
                     ("segment_angles = [1.221, 1.954, 0.139, 0.872]", "segment_angles = [1.221]"),
                     ("segment_peak_acceleration = [1.39, 1.07, 0.24, 0.36]", "segment_peak_acceleration = [1.39]"),
                     ('method = "paper_piecewise"', 'method = "quintic"')):
        assert old in text, old
        text = text.replace(old, new)
    path.write_text(text)
    return path


SCALE = ["--speed-scale", "0.5"]


def _line_with(proc: subprocess.Popen, word: str, timeout: float) -> str:
    """The first stdout line of `proc` containing `word`, or the last line read when `timeout` s pass or the
    process ends (a blocking readline in the test would hang the whole session on a silent process)."""
    lines: queue.Queue[str] = queue.Queue()

    def pump() -> None:
        for text in proc.stdout:
            lines.put(text)
            if word in text:
                return
        lines.put("")

    threading.Thread(target=pump, daemon=True).start()
    deadline, line = time.monotonic() + timeout, ""
    while (left := deadline - time.monotonic()) > 0:
        try:
            line = lines.get(timeout=left)
        except queue.Empty:
            break
        if word in line or line == "":
            return line
    return line


def scaled_cycles(path: Path) -> int:
    """The cycles of the short scenario at half speed, from its plan (setpoint k+1 ends cycle k)."""
    import scenarios
    from bench.planning.arm_plan import plan_arm

    return len(plan_arm(scenarios.load(str(path), ["bench.speed_scale=0.5"])).q) - 1


def test_water_tank_through_vcan0_with_the_plant_in_a_second_process(tmp_path: Path) -> None:
    results = Path(os.environ.get("VCAN_RESULTS_DIR", tmp_path)) / "water_tank_remote"
    scenario = short_water_tank(tmp_path / "water_tank.toml")
    results.mkdir(parents=True, exist_ok=True)
    # can-utils' own candump beside the bench's bus log: a capture no code of the bench wrote (bench review's data)
    candump = subprocess.Popen(["candump", "-L", "vcan0"], stdout=(results / "candump.log").open("wb")) \
        if shutil.which("candump") else None
    drives = subprocess.Popen([sys.executable, "-m", "bench", "drives", "--channel", "vcan0", "--scenario",
                               str(scenario), "--exit-on-stop", "--duration", "170", "--out", str(results / "plant"),
                               "--recording-id", "vcan-water-tank", *SCALE], stdout=subprocess.PIPE, text=True)
    try:
        line = _line_with(drives, "ready", 150.0)
        assert "ready" in line, f"bench drives --scenario did not come up within 150 s: {line!r}"
        code = main(["run", str(scenario), "--driver", "can", "--drives", "remote", "--channel", "vcan0",
                     "--out", str(results), "--recording-id", "vcan-water-tank", *SCALE, "--hold", "0.2"])
        assert code == 0
        assert drives.wait(60) == 0
    finally:
        if drives.poll() is None:
            drives.terminate()
            drives.wait(10)
        if candump is not None:
            candump.send_signal(signal.SIGINT)      # candump flushes and exits on SIGINT
            candump.wait(10)
    assert candump is not None, "candump (can-utils) is not installed: tests/vcan/guest.py installs it on the host"
    assert (results / "candump.log").stat().st_size > 0
    s = json.loads((results / "water_tank" / "latest" / "summary.json").read_text())
    assert s["cycles"] == scaled_cycles(scenario) > 50 and s["faults"] == []
    assert s["final_carried_frame_error_m"] < 1e-3
    assert s["speed_scale"] == 0.5 and s["options"]["hold_s"] == 0.2
    assert (results / "water_tank" / "latest" / "bus.log").stat().st_size > 0
