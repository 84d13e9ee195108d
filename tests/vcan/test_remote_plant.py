"""On a real SocketCAN vcan0 (the qemu guest, or a laptop): short water_tank and pouring runs
through CanDriver with the simulated drives and the plant in a second process (`bench drives
--scenario`, forked from a preloaded server: tests/bench_process.py), the master in this one,
with a start hold; water_tank as a first motion on hardware would go, at half speed
(`--speed-scale 0.5` on both sides). Their run folders (bus log, DBC, summary) go to the results
share, and the host checks them afterwards."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
from pathlib import Path

import pytest

from bench.cli import main
from scenarios.loader import SHIPPED
from tests.bench_process import BenchProcess

pytestmark = pytest.mark.vcan


def short_water_tank(path: Path) -> Path:
    """Segment 1 of the paper's path only, at 50 Hz control on a 250 Hz physics step: ~50 cycles,
    for TCG."""
    text = (SHIPPED / "water_tank.toml").read_text()
    for old, new in (
        ("duration = 5.0", "duration = 1.0"),
        ("physics_rate = 1000.0", "physics_rate = 250.0"),
        ("control_period = 4.0", "control_period = 20.0"),
        ("sensor_rate = 100.0", "sensor_rate = 50.0"),
        ("segment_lengths = [0.103, 0.014, 0.016, 0.044]", "segment_lengths = [0.103]"),
        ("segment_angles = [1.221, 1.954, 0.139, 0.872]", "segment_angles = [1.221]"),
        (
            "segment_peak_acceleration = [1.39, 1.07, 0.24, 0.36]",
            "segment_peak_acceleration = [1.39]",
        ),
        ('method = "paper_piecewise"', 'method = "quintic"'),
    ):
        assert old in text, old
        text = text.replace(old, new)
    path.write_text(text)
    return path


SCALE = ["--speed-scale", "0.5"]


def scaled_cycles(path: Path) -> int:
    """The cycles of the short scenario at half speed, from its plan (setpoint k+1 ends cycle k)."""
    import scenarios
    from bench.rigs.base import rig_for

    return len(rig_for(scenarios.load(str(path), ["bench.speed_scale=0.5"])).plan().q) - 1


# The pouring scenario shortened by overrides both processes take (the scenario's one validator): 25
# Hz control on a 250 Hz physics step, a 3 s window, a cheaper swarm (10 particles, 30 iterations):
# 75 cycles, for TCG. At 25 Hz the min-time plan's CSP steps (its velocity changes by a 40 ms x 3.7
# m/s^2 = 0.15 m/s per cycle) exceed the legs' 0.5 mm following window (measured on the host: the
# tracking gate fails, the replay's servo faults), so the short run times the path by the monotone
# unit profile at 0.5 m/s^2, the bus path being what this test is about.
POURING_OVERRIDES = [
    "bench.physics_rate=250",
    "bench.control_period=40",
    "bench.sensor_rate=25",
    "scenario.duration=3.0",
    "path_plan.max_iter=30",
    "path_plan.particles=10",
    "ladle.timing=paper_piecewise_corrected",
]
POURING_SET = [arg for o in POURING_OVERRIDES for arg in ("--set", o)]


def pouring_cycles() -> int:
    """The cycles of the short pouring run, from its plan."""
    import scenarios
    from bench.rigs.upu.plan import plan_upu

    return len(plan_upu(scenarios.load("pouring", POURING_OVERRIDES)).q) - 1


def _remote_run(
    scenario: str,
    results: Path,
    recording_id: str,
    scenario_args: list[str],
    master_args: tuple[str, ...] = (),
) -> None:
    """`bench drives --scenario` in a second process on vcan0, then `bench run --drives remote`
    here; both exit 0."""
    results.mkdir(parents=True, exist_ok=True)
    drives = BenchProcess(
        [
            "drives",
            "--channel",
            "vcan0",
            "--scenario",
            scenario,
            "--exit-on-stop",
            "--duration",
            "300",
            "--out",
            str(results / "plant"),
            "--recording-id",
            recording_id,
            *scenario_args,
        ],
        results / "drives.out",
    )
    try:
        seen = drives.wait_for("ready", 150.0)
        assert "ready" in seen, (
            f"bench drives --scenario did not come up within 150 s: {seen[-500:]!r}"
        )
        code = main(
            [
                "run",
                scenario,
                "--driver",
                "can",
                "--drives",
                "remote",
                "--channel",
                "vcan0",
                "--out",
                str(results),
                "--recording-id",
                recording_id,
                *scenario_args,
                "--hold",
                "0.2",
                *master_args,
            ]
        )
        assert code == 0
        assert drives.wait(60) == 0, drives.output()[-2000:]
    finally:
        drives.terminate()


def test_water_tank_through_vcan0_with_the_plant_in_a_second_process(tmp_path: Path) -> None:
    results = Path(os.environ.get("VCAN_RESULTS_DIR", tmp_path)) / "water_tank_remote"
    scenario = short_water_tank(tmp_path / "water_tank.toml")
    results.mkdir(parents=True, exist_ok=True)
    # can-utils' own candump beside the bench's bus log: a capture no code of the bench wrote (bench
    # review's data)
    candump = (
        subprocess.Popen(["candump", "-L", "vcan0"], stdout=(results / "candump.log").open("wb"))
        if shutil.which("candump")
        else None
    )
    try:
        _remote_run(str(scenario), results, "vcan-water-tank", SCALE, ("--no-plots",))
    finally:
        if candump is not None:
            candump.send_signal(signal.SIGINT)  # candump flushes and exits on SIGINT
            candump.wait(10)
    assert candump is not None, (
        "candump (can-utils) is not installed: tests/vcan/guest.py installs it on the host"
    )
    assert (results / "candump.log").stat().st_size > 0
    s = json.loads((results / "water_tank" / "latest" / "summary.json").read_text())
    assert s["cycles"] == scaled_cycles(scenario) > 50 and s["faults"] == []
    assert s["final_carried_frame_error_m"] < 1e-3
    assert s["speed_scale"] == 0.5 and s["options"]["hold_s"] == 0.2
    assert (results / "water_tank" / "latest" / "bus.log").stat().st_size > 0


def test_pouring_through_vcan0_with_the_plant_in_a_second_process(tmp_path: Path) -> None:
    """The 4-UPU's four linear drives behind vcan0 in `bench drives --scenario pouring`, the
    master here: the platform ends on its plan by FK of the leg lengths the drives reported (the
    host reads the log back)."""
    results = Path(os.environ.get("VCAN_RESULTS_DIR", tmp_path)) / "pouring_remote"
    _remote_run("pouring", results, "vcan-pouring", POURING_SET, ("--no-plots",))
    s = json.loads((results / "pouring" / "latest" / "summary.json").read_text())
    assert s["drives"] == "remote" and s["faults"] == [] and s["cycles"] == pouring_cycles() > 60
    assert len(s["dry_run"]["axes"]) == 4 and s["dry_run"]["incomplete_cycles"] == 0
    assert s["final_carried_frame_error_m"] < 1e-3 and s["verdict"]["passed"]
